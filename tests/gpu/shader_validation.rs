//! Every shader the GPU compiles (`all_shaders()`: the exact strings, each its owner's
//! constants, shared files and own file) parses and validates with naga, on the CPU. All
//! failures are reported together, not just the first. Every .wgsl file beside the shaders'
//! owners (src/render, src/gpu_fk) is one of them, each prelude carries exactly the
//! constants its shader uses, and each reads back from the compiled shader as the Rust
//! constant's value.

use std::path::{Path, PathBuf};

use kinema::wgsl::{Shader, Value, prelude_of};

/// Every shader the GPU compiles, as its owner assembles it: the scene's and GPU FK's.
pub fn all_shaders() -> Vec<&'static Shader> {
    let mut shaders = kinema::render::scene_shaders::shaders().to_vec();
    shaders.extend(kinema::gpu_fk::fk_shaders::shaders());
    shaders
}

/// The folders whose modules own shaders, each with its .wgsl files beside it.
fn shader_folders() -> [PathBuf; 2] {
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src");
    [src.join("render"), src.join("gpu_fk")]
}

fn wgsl_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "wgsl"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_shader_the_renderer_compiles_validates() {
    let shaders = all_shaders();
    let mut failures = Vec::new();
    for shader in &shaders {
        let (name, source) = (shader.own.name, shader.source.as_str());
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
    assert_eq!(shaders.len(), 6);
    assert!(
        failures.is_empty(),
        "{} of {} shaders failed:\n\n{}",
        failures.len(),
        shaders.len(),
        failures.join("\n\n")
    );
}

#[test]
fn every_wgsl_file_is_a_shader_or_shared_and_compiles_as_its_parts() {
    let shaders = all_shaders();
    let mut seen = 0;
    for dir in shader_folders() {
        for path in wgsl_files(&dir) {
            seen += 1;
            let name = path.file_name().unwrap().to_str().unwrap();
            let text = std::fs::read_to_string(&path).unwrap();
            let own = shaders.iter().find(|shader| shader.own.name == name);
            let shared = shaders
                .iter()
                .any(|shader| shader.shared.iter().any(|file| file.name == name));
            assert!(
                own.is_some() || shared,
                "{}: neither a shader nor shared by one",
                path.display()
            );
            for shader in &shaders {
                let parts = std::iter::once(&shader.own).chain(&shader.shared);
                for part in parts.filter(|part| part.name == name) {
                    assert_eq!(part.text, text, "{name}: the binary carries another text");
                }
            }
        }
    }
    assert_eq!(seen, 8, "eight .wgsl files: six shaders and two shared");
    for shader in &shaders {
        let mut expected = prelude_of(&shader.constants);
        expected.extend(shader.shared.iter().map(|file| file.text));
        expected.push_str(shader.own.text);
        assert!(
            shader.source == expected,
            "{}: the compiled text is not its constants, shared files and own file",
            shader.own.name
        );
    }
}

/// The names `text` uses as whole words.
fn uses_word(text: &str, word: &str) -> bool {
    text.match_indices(word).any(|(at, _)| {
        let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
        let before = text[..at].chars().next_back().is_none_or(|c| !is_ident(c));
        let after = text[at + word.len()..]
            .chars()
            .next()
            .is_none_or(|c| !is_ident(c));
        before && after
    })
}

#[test]
fn each_prelude_carries_exactly_the_constants_its_shader_uses() {
    // Every constant any shader gets from Rust: one that its shader's WGSL uses but its
    // prelude lacks would fail to compile, so the check here is the other way: a prelude
    // carries none its shader does not use.
    for shader in all_shaders() {
        let wgsl: String = shader
            .shared
            .iter()
            .map(|file| file.text)
            .collect::<String>()
            + shader.own.text;
        for (name, _) in &shader.constants {
            assert!(
                uses_word(&wgsl, name),
                "{}: its prelude declares {name}, which it does not use",
                shader.own.name
            );
        }
    }
    let grid = &kinema::render::scene_shaders::GRID;
    assert!(uses_word(grid.own.text, "FLOOR_GRID"));
    assert!(!uses_word("FLOOR_GRIDS", "FLOOR_GRID"));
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

fn constants_read_back(shader: &Shader) -> Vec<String> {
    let module = naga::front::wgsl::parse_str(&shader.source).expect("parses (tested above)");
    let mut problems = Vec::new();
    for &(name, value) in &shader.constants {
        let read = constant_value(&module, name);
        let same = match (value, read) {
            (Value::U32(rust), Some(naga::Literal::U32(wgsl))) => rust == wgsl,
            // To the bit: the prelude's text must read back as exactly the Rust f32.
            (Value::F32(rust), Some(naga::Literal::F32(wgsl))) => rust.to_bits() == wgsl.to_bits(),
            _ => false,
        };
        if !same {
            problems.push(format!(
                "{}: {name} is {read:?} in WGSL, {value:?} in Rust",
                shader.own.name
            ));
        }
    }
    problems
}

#[test]
fn every_shared_constant_reads_back_from_each_compiled_shader_as_its_rust_value() {
    let shaders = all_shaders();
    let constants: usize = shaders.iter().map(|shader| shader.constants.len()).sum();
    assert!(constants >= 25, "only {constants} constants written");
    let problems: Vec<String> = shaders
        .iter()
        .flat_map(|s| constants_read_back(s))
        .collect();
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn no_shader_file_declares_a_shared_constant_itself() {
    // A second declaration would be a second copy to keep in step (naga would also refuse
    // the redefinition, but this names the file).
    let shaders = all_shaders();
    for dir in shader_folders() {
        for path in wgsl_files(&dir) {
            let text = std::fs::read_to_string(&path).unwrap();
            for (name, _) in shaders.iter().flat_map(|shader| &shader.constants) {
                let declared = text.lines().any(|line| {
                    let line = line.trim_start();
                    line.starts_with(&format!("const {name}:"))
                        || line.starts_with(&format!("const {name} "))
                });
                assert!(
                    !declared,
                    "{} declares {name}, which Rust writes (src/wgsl.rs)",
                    path.display()
                );
            }
        }
    }
}

#[test]
fn the_prelude_writes_each_value_so_that_it_reads_back_exactly() {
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
