//! Helpers shared by the parser's integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// `../shared` beside the repository (CI lays it there); `KINEMA_SHARED` overrides.
fn shared_location() -> PathBuf {
    std::env::var_os("KINEMA_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared"))
}

/// The shared folder of real BVH files, or `None` (after printing that `test` was skipped)
/// when it is not there: the crate's tests must pass without it.
pub fn shared_or_skip(test: &str) -> Option<PathBuf> {
    let dir = shared_location();
    if dir.join("corpus/MANIFEST.tsv").is_file() {
        Some(dir)
    } else {
        println!(
            "skipped {test}: no shared corpus at {} (set KINEMA_SHARED)",
            dir.display()
        );
        None
    }
}

/// The shared folder; only for tests that have checked `shared_or_skip` first.
pub fn shared_dir() -> PathBuf {
    let dir = shared_location();
    assert!(
        dir.join("corpus/MANIFEST.tsv").is_file(),
        "the shared corpus is missing at {}: these tests read real BVH files from it",
        dir.display()
    );
    dir
}

/// Where the corpus tests read from: the full set's `corpus/MANIFEST.tsv` (rows under
/// `corpus/` and `malformed/`) or, without ../shared, the vendored `tests/data/MANIFEST.tsv`
/// (rows under `.` and `malformed/`). Paths are `base/dir/file` either way.
fn manifest_base() -> PathBuf {
    match kinema_testkit::shared_dir() {
        Some(shared) => shared,
        None => kinema_testkit::vendored_dir(),
    }
}

fn manifest_path() -> PathBuf {
    match kinema_testkit::shared_dir() {
        Some(shared) => shared.join("corpus/MANIFEST.tsv"),
        None => kinema_testkit::vendored_dir().join("MANIFEST.tsv"),
    }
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
        manifest_base().join(&self.dir).join(&self.file)
    }
}

/// The manifest of the set in use (see `manifest_base`).
pub fn manifest() -> Vec<ManifestRow> {
    eprintln!("corpus tests on the {} set", kinema_testkit::set_name());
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
        shared_dir().join("wild").join(&self.file)
    }

    pub fn is_malformed(&self) -> bool {
        self.file.starts_with("malformed/")
    }
}

pub fn wild_manifest() -> Vec<WildRow> {
    let text = std::fs::read_to_string(shared_dir().join("wild/MANIFEST.tsv")).unwrap();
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

/// `parse` and the streaming reader at several odd chunk sizes give the same result (the
/// same error, too).
pub fn assert_streaming_agrees(name: &str, bytes: &[u8]) {
    let whole = kinema_bvh::parse(bytes);
    for (first, motion) in [(1, 1), (7, 13), (64, 4096), (1000, 100_000)] {
        let streamed = kinema_bvh::read_in_chunks(bytes, Some(bytes.len() as u64), first, motion);
        match (&whole, streamed) {
            (Ok(a), Ok(b)) => assert!(*a == b, "{name} in chunks of {first}/{motion} differs"),
            (Err(a), Err(kinema_bvh::LoadError::Parse(b))) => {
                assert_eq!(*a, b, "{name} in chunks of {first}/{motion}")
            }
            (a, b) => panic!("{name} in chunks of {first}/{motion}: {a:?} but {b:?}"),
        }
    }
}
