//! The MANIFEST.tsv files that describe the sets: what each valid file holds, for the
//! parser's corpus and wild tests.

use std::path::PathBuf;

use crate::{set_name, shared_dir, vendored_dir};

/// Where the corpus tests read from: the full set's `corpus/MANIFEST.tsv` (rows under
/// `corpus/` and `malformed/`) or, without ../shared, the vendored `tests/data/MANIFEST.tsv`
/// (rows under `.` and `malformed/`). Paths are `base/dir/file` either way.
fn manifest_base() -> PathBuf {
    shared_dir().unwrap_or_else(vendored_dir)
}

fn manifest_path() -> PathBuf {
    match shared_dir() {
        Some(shared) => shared.join("corpus/MANIFEST.tsv"),
        None => vendored_dir().join("MANIFEST.tsv"),
    }
}

/// One row of a corpus manifest.
pub struct ManifestRow {
    pub file: String,
    /// `corpus`, `malformed` or (vendored) `.`.
    pub dir: String,
    pub joints: usize,
    pub end_sites: usize,
    pub data_rows: Option<usize>,
    pub frame_time: Option<f64>,
}

impl ManifestRow {
    pub fn path(&self) -> PathBuf {
        manifest_base().join(&self.dir).join(&self.file)
    }
}

/// The manifest of the set in use (see `manifest_base`).
pub fn manifest() -> Vec<ManifestRow> {
    eprintln!("corpus tests on the {} set", set_name());
    let text = std::fs::read_to_string(manifest_path()).unwrap();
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

/// The valid files of the manifest in use.
pub fn corpus() -> Vec<ManifestRow> {
    manifest()
        .into_iter()
        .filter(|row| row.dir != "malformed")
        .collect()
}

/// One row of ../shared/wild/MANIFEST.tsv. `joints` counts ROOT and JOINT lines (End Sites
/// not included); `frames` is the file's `Frames:` line.
pub struct WildRow {
    /// Relative to `wild/`: `name.bvh` or `malformed/name.bvh`.
    pub file: String,
    pub joints: Option<usize>,
    pub frames: Option<usize>,
    pub frame_time: Option<f64>,
}

impl WildRow {
    pub fn path(&self) -> PathBuf {
        full_set().join("wild").join(&self.file)
    }

    pub fn is_malformed(&self) -> bool {
        self.file.starts_with("malformed/")
    }
}

/// The rows of ../shared/wild/MANIFEST.tsv; only for tests that have found the full set
/// with [`shared_or_skip`](crate::shared_or_skip).
pub fn wild_manifest() -> Vec<WildRow> {
    let text = std::fs::read_to_string(full_set().join("wild/MANIFEST.tsv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (file, joints, frames, time) = (
        column("file"),
        column("joints"),
        column("frames"),
        column("frame_time"),
    );
    lines
        .filter(|line| !line.trim().is_empty())
        .map(|line| {
            let fields: Vec<&str> = line.split('\t').collect();
            let field = |index: usize| fields.get(index).map_or("", |f| f.trim());
            WildRow {
                file: field(file).to_owned(),
                joints: field(joints).parse().ok(),
                frames: field(frames).parse().ok(),
                frame_time: field(time).parse().ok(),
            }
        })
        .collect()
}

fn full_set() -> PathBuf {
    shared_dir().expect("the full set (../shared): check shared_or_skip first")
}
