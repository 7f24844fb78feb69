//! The Pod structs the CPU uploads (`kinema::render::gpu_data`, `kinema::gpu_fk::fk_data`)
//! against the structs the WGSL declares, read with naga from the exact shader strings the GPU
//! compiles: uniform and storage structs by size and member offsets, vertex inputs by
//! location, type and byte offset. And the other way round: every struct a shader shares with
//! the CPU (a uniform's, a storage buffer's, a vertex input's) has its Rust twin here.

use kinema::render::gpu_data::StructLayout;
use kinema::render::scene_shaders::layouts;
use naga::{ScalarKind, TypeInner, VectorSize};

use crate::shader_validation::all_shaders;

fn module(source: &str) -> naga::Module {
    naga::front::wgsl::parse_str(source).expect("the shader parses (see shader_validation)")
}

/// One member of a WGSL struct: name, byte offset, `@location` and type.
type Member = (String, u32, Option<u32>, TypeInner);

/// The WGSL struct `name`: its span and members.
fn wgsl_struct(module: &naga::Module, name: &str) -> (u32, Vec<Member>) {
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, ty)| ty.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no struct {name} in the shader"));
    let TypeInner::Struct { members, span } = &ty.inner else {
        panic!("{name} is not a struct");
    };
    let members = members
        .iter()
        .map(|member| {
            let location = match member.binding {
                Some(naga::Binding::Location { location, .. }) => Some(location),
                _ => None,
            };
            (
                member.name.clone().unwrap_or_default(),
                member.offset,
                location,
                module.types[member.ty].inner.clone(),
            )
        })
        .collect();
    (*span, members)
}

/// The WGSL type a vertex format arrives as.
fn matches(format: wgpu::VertexFormat, inner: &TypeInner) -> bool {
    let float_vector = |size| matches!(inner, TypeInner::Vector { size: s, scalar } if *s == size && scalar.kind == ScalarKind::Float && scalar.width == 4);
    match format {
        wgpu::VertexFormat::Float32 => {
            matches!(inner, TypeInner::Scalar(scalar) if scalar.kind == ScalarKind::Float && scalar.width == 4)
        }
        wgpu::VertexFormat::Float32x3 => float_vector(VectorSize::Tri),
        wgpu::VertexFormat::Float32x4 | wgpu::VertexFormat::Unorm8x4 => {
            float_vector(VectorSize::Quad)
        }
        wgpu::VertexFormat::Uint16x4 => {
            matches!(inner, TypeInner::Vector { size: VectorSize::Quad, scalar } if scalar.kind == ScalarKind::Uint && scalar.width == 4)
        }
        wgpu::VertexFormat::Uint32 => {
            matches!(inner, TypeInner::Scalar(scalar) if scalar.kind == ScalarKind::Uint && scalar.width == 4)
        }
        other => panic!("add {other:?} to this test"),
    }
}

fn check(layout: &StructLayout) -> Vec<String> {
    let module = module(layout.wgsl_source);
    let (span, members) = wgsl_struct(&module, layout.wgsl_name);
    let name = layout.wgsl_name;
    let mut problems = Vec::new();
    match layout.attributes {
        None => {
            if span as usize != layout.size {
                problems.push(format!("{name}: WGSL size {span}, Rust {}", layout.size));
            }
            let wgsl: Vec<(&str, u32)> = members
                .iter()
                .map(|(field, offset, _, _)| (field.as_str(), *offset))
                .collect();
            let rust: Vec<(&str, u32)> = layout
                .fields
                .iter()
                .map(|(field, offset)| (*field, *offset as u32))
                .collect();
            if wgsl != rust {
                problems.push(format!("{name}: WGSL members {wgsl:?}, Rust {rust:?}"));
            }
        }
        Some(attributes) => {
            for attribute in attributes {
                let Some((field, _, _, inner)) = members
                    .iter()
                    .find(|(_, _, location, _)| *location == Some(attribute.shader_location))
                else {
                    problems.push(format!(
                        "{name}: no member at @location({})",
                        attribute.shader_location
                    ));
                    continue;
                };
                if !matches(attribute.format, inner) {
                    problems.push(format!(
                        "{name}.{field}: {:?} does not arrive as {inner:?}",
                        attribute.format
                    ));
                }
                let rust_offset = layout
                    .fields
                    .iter()
                    .find(|(rust_field, _)| rust_field == field)
                    .map(|(_, offset)| *offset as u64);
                if rust_offset != Some(attribute.offset) {
                    problems.push(format!(
                        "{name}.{field}: the attribute reads offset {}, the Rust field is at {rust_offset:?}",
                        attribute.offset
                    ));
                }
            }
            let end = attributes
                .iter()
                .map(|a| a.offset + a.format.size())
                .max()
                .unwrap_or(0);
            if end as usize > layout.size {
                problems.push(format!(
                    "{name}: attributes reach byte {end}, the struct has {}",
                    layout.size
                ));
            }
        }
    }
    problems
}

fn all_layouts() -> Vec<StructLayout> {
    let mut layouts = layouts();
    layouts.extend(kinema::gpu_fk::fk_shaders::layouts());
    layouts
}

#[test]
fn every_pod_struct_matches_its_wgsl_struct() {
    let layouts = all_layouts();
    assert!(layouts.len() >= 21);
    let problems: Vec<String> = layouts.iter().flat_map(check).collect();
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_check_notices_a_wrong_offset() {
    // The test itself can fail: shift one field of the uniforms and it must say so.
    let mut layout = layouts().remove(0);
    layout.fields[2].1 += 4;
    let problems = check(&layout);
    assert_eq!(problems.len(), 1, "{problems:?}");
}

/// The structs of `module` that hold what the CPU writes or reads: those of its uniform and
/// storage buffers (and the structs inside them) and its vertex shaders' inputs. A vertex
/// shader's output, read only by its fragment shader, stays inside the GPU.
fn shared_with_the_cpu(module: &naga::Module) -> Vec<String> {
    fn add(module: &naga::Module, ty: naga::Handle<naga::Type>, names: &mut Vec<String>) {
        match &module.types[ty].inner {
            TypeInner::Struct { members, .. } => {
                let name = module.types[ty].name.clone().unwrap_or_default();
                if !names.contains(&name) {
                    names.push(name);
                }
                for member in members {
                    add(module, member.ty, names);
                }
            }
            TypeInner::Array { base, .. } => add(module, *base, names),
            _ => {}
        }
    }
    let mut names = Vec::new();
    for (_, global) in module.global_variables.iter() {
        if matches!(
            global.space,
            naga::AddressSpace::Uniform | naga::AddressSpace::Storage { .. }
        ) {
            add(module, global.ty, &mut names);
        }
    }
    for entry in &module.entry_points {
        if entry.stage == naga::ShaderStage::Vertex {
            for argument in &entry.function.arguments {
                add(module, argument.ty, &mut names);
            }
        }
    }
    names
}

#[test]
fn every_struct_a_shader_shares_with_the_cpu_has_a_rust_twin() {
    let layouts = all_layouts();
    let mut missing = Vec::new();
    let mut checked = 0;
    for shader in all_shaders() {
        let (file, source) = (shader.own.name, shader.source.as_str());
        for name in shared_with_the_cpu(&module(source)) {
            checked += 1;
            let twin = layouts
                .iter()
                .any(|layout| layout.wgsl_name == name && layout.wgsl_source == source);
            if !twin {
                missing.push(format!("{file}: {name}"));
            }
        }
    }
    // Scene, VertexIn, FloorIn, LineIn, BodyVertexIn, SkinMatrix and the FK kernels' ten.
    assert!(checked >= 18, "only {checked} shared structs found");
    assert!(
        missing.is_empty(),
        "no Rust layout (gpu_struct!) checks these WGSL structs:\n{}",
        missing.join("\n")
    );
}

#[test]
fn the_instance_words_gpu_fk_writes_are_the_rust_structs() {
    // GPU FK writes `MeshInstance`s and `FloorInstance`s as arrays of words; the renderer
    // reads them back as vertex buffers of those structs. The word counts and field starts
    // the kernel uses are the prelude's, written from the structs.
    use kinema::render::MeshInstance;
    use kinema::render::gpu_data::FloorInstance;
    use kinema::wgsl::Value;
    let constants = &kinema::gpu_fk::fk_shaders::FK_DRAW.constants;
    let word = |name: &str| match constants.iter().find(|(n, _)| *n == name) {
        Some((_, Value::U32(value))) => *value as usize * 4,
        other => panic!("{name}: {other:?}"),
    };
    assert_eq!(word("INSTANCE_WORDS"), size_of::<MeshInstance>());
    assert_eq!(
        word("INSTANCE_ROWS_WORD"),
        std::mem::offset_of!(MeshInstance, rows)
    );
    assert_eq!(
        word("INSTANCE_COLOR_WORD"),
        std::mem::offset_of!(MeshInstance, color)
    );
    assert_eq!(word("SHADOW_WORDS"), size_of::<FloorInstance>());
    assert_eq!(
        word("SHADOW_STRENGTH_WORD"),
        std::mem::offset_of!(FloorInstance, strength)
    );
}
