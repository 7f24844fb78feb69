//! Every shader the renderer compiles (`kinema::render::SHADERS`: the exact strings, scene.wgsl
//! in front of each file) parses and validates with naga, on the CPU. All failures are
//! reported together, not just the first. And every .wgsl file in shaders/ is one of them
//! (the FK compute shader, which reads no scene uniforms, without scene.wgsl in front).

use std::path::PathBuf;

#[test]
fn every_shader_the_renderer_compiles_validates() {
    let mut failures = Vec::new();
    for (name, source) in kinema::render::SHADERS {
        let module = match naga::front::wgsl::parse_str(source) {
            Ok(module) => module,
            Err(error) => {
                failures.push(format!(
                    "{name}: parse error:\n{}",
                    error.emit_to_string(source)
                ));
                continue;
            }
        };
        let mut validator = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        );
        if let Err(error) = validator.validate(&module) {
            failures.push(format!(
                "{name}: validation error:\n{}",
                error.emit_to_string(source)
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} shaders failed:\n\n{}",
        failures.len(),
        kinema::render::SHADERS.len(),
        failures.join("\n\n")
    );
}

#[test]
fn every_file_in_shaders_is_compiled() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".wgsl"))
        .collect();
    files.sort();
    // Shared text put in front of other shaders: the scene's uniforms before the scene's
    // shaders (and the skeleton's vertex output and lighting before the body's), the FK
    // kernels' structs before the FK kernels. Every shader has its prelude: one compiled
    // without it (or with another) fails here.
    let prelude_of = |file: &str| -> &[&str] {
        if file.starts_with("fk") {
            &["fk_shared.wgsl"]
        } else if file == "body.wgsl" {
            &["scene.wgsl", "skeleton.wgsl"]
        } else {
            &["scene.wgsl"]
        }
    };
    let preludes = ["scene.wgsl", "fk_shared.wgsl"];
    for file in files
        .iter()
        .filter(|file| !preludes.contains(&file.as_str()))
    {
        let (_, source) = kinema::render::SHADERS
            .iter()
            .find(|(name, _)| name == file)
            .unwrap_or_else(|| panic!("shaders/{file} is not in kinema::render::SHADERS"));
        let own = std::fs::read_to_string(dir.join(file)).unwrap();
        let prelude: String = (prelude_of(file).iter())
            .map(|prelude| std::fs::read_to_string(dir.join(prelude)).unwrap())
            .collect();
        assert!(
            *source == prelude + &own,
            "{file}: the compiled text is not {} followed by the file",
            prelude_of(file).join(" and ")
        );
    }
}
