//! The Khronos glTF-Validator (npm `gltf-validator`, installed by scripts/test with `npm ci
//! --prefix tests/gltf-validator`), run with Node on files the tests wrote.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The Khronos validator's report on each file: `(errors, warnings, codes of the messages)`.
pub fn validate(files: &[PathBuf]) -> Vec<(PathBuf, u64, u64, Vec<String>)> {
    let validator = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf-validator");
    assert!(
        validator.join("node_modules/gltf-validator").is_dir(),
        "the Khronos glTF-Validator is not installed: `npm ci --prefix tests/gltf-validator` \
         (scripts/test does it)"
    );
    let output = Command::new("node")
        .arg(validator.join("validate.mjs"))
        .args(files)
        .output()
        .expect("node (Debian's nodejs; scripts/test checks for it)");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let reports: Vec<_> = String::from_utf8(output.stdout)
        .unwrap()
        .lines()
        .map(|line| {
            let report: serde_json::Value = serde_json::from_str(line).unwrap();
            let codes = report["messages"]
                .as_array()
                .unwrap()
                .iter()
                .map(|m| {
                    format!(
                        "{} {} at {}: {}",
                        m["severity"], m["code"], m["pointer"], m["message"]
                    )
                })
                .collect();
            (
                PathBuf::from(report["file"].as_str().unwrap()),
                report["errors"].as_u64().unwrap(),
                report["warnings"].as_u64().unwrap(),
                codes,
            )
        })
        .collect();
    assert_eq!(reports.len(), files.len(), "one report per file");
    reports
}

/// No errors, and no warnings or notes but End Sites' empty nodes and the codes in `also`.
pub fn assert_valid(files: &[PathBuf], also: &[&str]) {
    for (file, errors, _, messages) in validate(files) {
        assert!(
            errors == 0,
            "{}: {errors} errors:\n{}",
            file.display(),
            messages.join("\n")
        );
        // The End Sites are nodes with nothing on them, which the validator notes; nothing
        // else may be noted, at any severity.
        for message in &messages {
            let noted = |code: &&str| message.contains(code);
            assert!(
                ["NODE_EMPTY"].iter().chain(also).any(noted),
                "{}: {message}",
                file.display()
            );
        }
    }
}
