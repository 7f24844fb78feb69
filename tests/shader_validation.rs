//! Every shader the GPU compiles (`kinema::shaders::all()`: the exact strings, the generated
//! prelude and scene.wgsl or fk_shared.wgsl in front of each file) parses and validates with
//! naga, on the CPU. All failures are reported together, not just the first. Every .wgsl file
//! in shaders/ is one of them, and every constant the prelude writes from Rust reads back from
//! each compiled shader as the Rust constant's value.

use std::path::PathBuf;

#[test]
fn every_shader_the_renderer_compiles_validates() {
    let mut failures = Vec::new();
    for (name, source) in kinema::shaders::all() {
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
        kinema::shaders::all().len(),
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
        let (_, source) = kinema::shaders::all()
            .into_iter()
            .find(|(name, _)| name == file)
            .unwrap_or_else(|| panic!("shaders/{file} is not in kinema::shaders::all()"));
        let own = std::fs::read_to_string(dir.join(file)).unwrap();
        let prelude: String = (prelude_of(file).iter())
            .map(|prelude| std::fs::read_to_string(dir.join(prelude)).unwrap())
            .collect();
        let constants = kinema::shaders::prelude_of(&kinema::shaders::shared_constants());
        assert!(
            source == constants + &prelude + &own,
            "{file}: the compiled text is not the shared constants, {} and the file",
            prelude_of(file).join(" and ")
        );
    }
}

/// The value of the module-scope constant `name`, as naga evaluated it.
fn constant_value(module: &naga::Module, name: &str) -> Option<naga::Literal> {
    let (_, constant) = module
        .constants
        .iter()
        .find(|(_, constant)| constant.name.as_deref() == Some(name))?;
    match module.global_expressions[constant.init] {
        naga::Expression::Literal(literal) => Some(literal),
        ref other => panic!("{name} is not a literal once evaluated: {other:?}"),
    }
}

#[test]
fn every_shared_constant_reads_back_from_each_compiled_shader_as_its_rust_value() {
    use kinema::shaders::Value;
    let constants = kinema::shaders::shared_constants();
    assert!(constants.len() >= 20, "{constants:?}");
    let mut problems = Vec::new();
    for (file, source) in kinema::shaders::all() {
        let module = naga::front::wgsl::parse_str(source).expect("parses (tested above)");
        for &(name, value) in &constants {
            let read = constant_value(&module, name);
            let same = match (value, read) {
                (Value::U32(rust), Some(naga::Literal::U32(wgsl))) => rust == wgsl,
                // To the bit: the prelude's text must read back as exactly the Rust f32.
                (Value::F32(rust), Some(naga::Literal::F32(wgsl))) => {
                    rust.to_bits() == wgsl.to_bits()
                }
                _ => false,
            };
            if !same {
                problems.push(format!(
                    "{file}: {name} is {read:?} in WGSL, {value:?} in Rust"
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn no_shader_file_declares_a_shared_constant_itself() {
    // A second declaration would be a second copy to keep in step (naga would also refuse
    // the redefinition, but this names the file).
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("shaders");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        for (name, _) in kinema::shaders::shared_constants() {
            let declared = text.lines().any(|line| {
                let line = line.trim_start();
                line.starts_with(&format!("const {name}:"))
                    || line.starts_with(&format!("const {name} "))
            });
            assert!(
                !declared,
                "{} declares {name}, which src/shaders.rs writes from Rust",
                path.display()
            );
        }
    }
}

#[test]
fn the_prelude_writes_each_value_so_that_it_reads_back_exactly() {
    use kinema::shaders::{Value, prelude_of};
    // Values whose shortest text needs an exponent or many digits; a changed rule's value
    // goes through the same writer.
    let values = [
        1e-8_f32,
        0.1,
        1.0 / 3.0,
        -0.15,
        3.4e38,
        7.0,
        f32::MIN_POSITIVE,
    ];
    let constants: Vec<(&str, Value)> = ["A", "B", "C", "D", "E", "F", "G"]
        .into_iter()
        .zip(values.map(Value::F32))
        .collect();
    let module = naga::front::wgsl::parse_str(&prelude_of(&constants)).unwrap();
    for (name, value) in constants {
        let Value::F32(rust) = value else {
            unreachable!()
        };
        match constant_value(&module, name) {
            Some(naga::Literal::F32(wgsl)) => assert_eq!(wgsl.to_bits(), rust.to_bits(), "{name}"),
            other => panic!("{name}: {other:?}"),
        }
    }
}
