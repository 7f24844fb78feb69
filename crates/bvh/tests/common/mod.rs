//! Helpers shared by the parser's integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// `../shared` beside the repository (CI lays it there); `KINEMA_SHARED` overrides.
pub fn shared_dir() -> PathBuf {
    let dir = std::env::var_os("KINEMA_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared"));
    assert!(
        dir.join("corpus/MANIFEST.tsv").is_file(),
        "the shared corpus is missing at {}: these tests read real BVH files from it",
        dir.display()
    );
    dir
}

pub struct ManifestRow {
    pub file: String,
    pub dir: String,
    pub joints: usize,
    pub end_sites: usize,
    pub data_rows: Option<usize>,
    pub frame_time: Option<f64>,
}

impl ManifestRow {
    pub fn path(&self) -> PathBuf {
        shared_dir().join(&self.dir).join(&self.file)
    }
}

pub fn manifest() -> Vec<ManifestRow> {
    let text = std::fs::read_to_string(shared_dir().join("corpus/MANIFEST.tsv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (file, dir, joints, end_sites, rows, time) = (
        column("file"),
        column("dir"),
        column("joints"),
        column("end_sites"),
        column("data_rows"),
        column("frame_time"),
    );
    lines
        .filter(|line| !line.trim().is_empty())
        .map(|line| {
            let fields: Vec<&str> = line.split('\t').collect();
            ManifestRow {
                file: fields[file].to_owned(),
                dir: fields[dir].to_owned(),
                joints: fields[joints].parse().unwrap(),
                end_sites: fields[end_sites].parse().unwrap(),
                data_rows: fields[rows].parse().ok(),
                frame_time: fields[time].parse().ok(),
            }
        })
        .collect()
}

pub fn corpus() -> Vec<ManifestRow> {
    manifest()
        .into_iter()
        .filter(|row| row.dir == "corpus")
        .collect()
}
