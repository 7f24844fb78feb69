//! Every WGSL file in shaders/ parses and validates with naga, on the CPU. All failures are
//! reported together, not just the first.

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
    let mut failures = Vec::new();
    for path in &files {
        let source = std::fs::read_to_string(path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy();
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
    assert_eq!(
        kinema::render::SKELETON_WGSL,
        std::fs::read_to_string(dir.join("skeleton.wgsl")).unwrap()
    );
    assert_eq!(
        kinema::render::GRID_WGSL,
        std::fs::read_to_string(dir.join("grid.wgsl")).unwrap()
    );
}
