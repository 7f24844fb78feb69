//! The core crate stays free of the GPU and window stack: the Python package and batch
//! jobs build on it alone.

use std::process::Command;

#[test]
fn the_dependency_tree_has_no_gpu_or_window_crate() {
    let output = Command::new(env!("CARGO"))
        .args(["tree", "--offline", "--locked", "--edges", "normal,build"])
        .args(["--prefix", "none", "--format", "{p}"])
        .args(["--package", "kinema-core"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        output.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let tree = String::from_utf8_lossy(&output.stdout);
    let crates: Vec<&str> = tree
        .lines()
        .filter_map(|line| line.split_whitespace().next())
        .collect();
    assert!(crates.contains(&"kinema-bvh"), "tree read: {tree}");
    let forbidden = ["wgpu", "egui", "winit", "naga"];
    let found: Vec<&&str> = crates
        .iter()
        .filter(|name| forbidden.iter().any(|stack| name.starts_with(stack)))
        .collect();
    assert!(
        found.is_empty(),
        "GPU or window crates in kinema-core's tree: {found:?}"
    );
}
