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
    // Shared text put in front of other shaders: the scene's uniforms, the FK kernels' structs.
    let preludes = ["scene.wgsl", "fk_shared.wgsl"]
        .map(|name| std::fs::read_to_string(dir.join(name)).unwrap());
    for file in files
        .iter()
        .filter(|file| !["scene.wgsl", "fk_shared.wgsl"].contains(&file.as_str()))
    {
        let (_, source) = kinema::render::SHADERS
            .iter()
            .find(|(name, _)| name == file)
            .unwrap_or_else(|| panic!("shaders/{file} is not in kinema::render::SHADERS"));
        let own = std::fs::read_to_string(dir.join(file)).unwrap();
        // The scene's shaders get scene.wgsl in front, the FK kernels fk_shared.wgsl.
        assert!(
            preludes
                .iter()
                .any(|prelude| *source == prelude.clone() + &own)
                || *source == own,
            "{file}: the compiled text is neither the file nor a prelude and the file"
        );
    }
}
