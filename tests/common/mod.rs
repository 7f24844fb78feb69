//! Helpers shared by the application's integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// `../shared` beside the repository (CI lays it there); `KINEMA_SHARED` overrides.
pub fn shared_dir() -> PathBuf {
    let dir = std::env::var_os("KINEMA_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"));
    assert!(
        dir.join("corpus/MANIFEST.tsv").is_file(),
        "the shared corpus is missing at {}: these tests read real BVH files from it",
        dir.display()
    );
    dir
}

/// Every `.bvh` in ../shared/corpus, sorted.
pub fn corpus_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(shared_dir().join("corpus"))
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "bvh"))
        .collect();
    files.sort();
    assert!(files.len() >= 29, "expected the whole corpus");
    files
}

pub fn file_name(path: &std::path::Path) -> String {
    path.file_name().unwrap().to_string_lossy().into_owned()
}
