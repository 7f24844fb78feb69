//! Every WGSL file in shaders/ parses and validates with naga, on the CPU, as the renderer
//! compiles it (after scene.wgsl, the shared uniforms). All failures are reported together,
//! not just the first.

use std::path::PathBuf;

#[test]
fn every_shader_validates() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "wgsl"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 2,
        "expected the skeleton and grid shaders in {}",
        dir.display()
    );
    let prelude = std::fs::read_to_string(dir.join("scene.wgsl")).expect("shaders/scene.wgsl");
    let mut failures = Vec::new();
    for path in &files {
        let name = path.file_name().unwrap().to_string_lossy();
        let own = std::fs::read_to_string(path).unwrap();
        let source = if name == "scene.wgsl" {
            own
        } else {
            format!("{prelude}{own}")
        };
        let module = match naga::front::wgsl::parse_str(&source) {
            Ok(module) => module,
            Err(error) => {
                failures.push(format!(
                    "{name}: parse error:\n{}",
                    error.emit_to_string(&source)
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
                error.emit_to_string(&source)
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} shaders failed:\n\n{}",
        failures.len(),
        files.len(),
        failures.join("\n\n")
    );
}

#[test]
fn the_renderer_embeds_the_files_in_shaders() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    assert_eq!(
        kinema::render::SKELETON_WGSL,
        read("scene.wgsl") + &read("skeleton.wgsl")
    );
    assert_eq!(
        kinema::render::GRID_WGSL,
        read("scene.wgsl") + &read("grid.wgsl")
    );
}
