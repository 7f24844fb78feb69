//! Where the tests' real BVH files are, for every test and bench in the workspace.
//!
//! Two sets exist. The **full** set is `../shared` beside the repository (CI lays it there;
//! `KINEMA_SHARED` points elsewhere): `corpus/` and `wild/` (valid files), `malformed/` and
//! `wild/malformed/` (broken ones). The **vendored** set is `tests/data/` in the repository: a
//! small subset under MIT, BSD or CMU's free-use terms (`tests/data/LICENSES.md`), so that a
//! clone passes its own tests. Tests of every file use the full set when it is there and the
//! vendored one otherwise; tests of one particular file look for it in both and, when neither
//! has it, say so and skip.
//!
//! Besides: the sets' manifests ([`manifest`]) and large inputs made from real files for
//! benches ([`synthetic`]). Golden images are the app's tests' own (`tests/common/golden.rs`),
//! on the app's image type.

pub mod manifest;
pub mod measure;
pub mod synthetic;

use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `tests/data`: the vendored subset.
pub fn vendored_dir() -> PathBuf {
    repo_dir().join("tests/data")
}

/// Corpus files the repository ships elsewhere, byte for byte: the viewer's embedded sample.
const SHIPPED: [(&str, &str); 1] = [(
    "cmu_jumping_jacks_animdraw.bvh",
    "assets/sample/jumping_jacks.bvh",
)];

/// Where the full set is looked for: `KINEMA_SHARED`, else `../shared` beside the repository.
fn shared_location() -> PathBuf {
    std::env::var_os("KINEMA_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_dir().join("../shared"))
}

/// The full set, when it is present.
pub fn shared_dir() -> Option<PathBuf> {
    let dir = shared_location();
    dir.join("corpus/MANIFEST.tsv").is_file().then_some(dir)
}

/// The full set, or `None` after printing that `test` was skipped: for tests that need the
/// full set and have no vendored files to fall back on.
pub fn shared_or_skip(test: &str) -> Option<PathBuf> {
    let dir = shared_dir();
    if dir.is_none() {
        println!(
            "skipped {test}: no shared corpus at {} (set KINEMA_SHARED)",
            shared_location().display()
        );
    }
    dir
}

/// Which set the corpus-wide tests read, for their output and `scripts/test`.
pub fn set_name() -> &'static str {
    if shared_dir().is_some() {
        "full (../shared: corpus + wild)"
    } else {
        "vendored subset (tests/data)"
    }
}

/// Every valid BVH file of the set in use, sorted by name within each folder: the full
/// set's `corpus/` then `wild/`, or the vendored `tests/data/`.
pub fn valid_files() -> Vec<PathBuf> {
    let files = match shared_dir() {
        Some(shared) => [
            bvh_files_in(&shared.join("corpus")),
            bvh_files_in(&shared.join("wild")),
        ]
        .concat(),
        None => {
            let mut files = bvh_files_in(&vendored_dir());
            files.extend(SHIPPED.iter().map(|(_, path)| repo_dir().join(path)));
            files
        }
    };
    assert!(!files.is_empty(), "no BVH files in the {} set", set_name());
    eprintln!(
        "testkit: {} valid files from the {} set",
        files.len(),
        set_name()
    );
    files
}

/// The FBX files of ../shared/fbx, sorted, or `None` after printing that `test` was skipped
/// (the full set is not here; none of them is vendored).
pub fn fbx_files(test: &str) -> Option<Vec<PathBuf>> {
    let shared = shared_or_skip(test)?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(shared.join("fbx"))
        .expect("../shared/fbx")
        .map(|entry| entry.expect("an entry of ../shared/fbx").path())
        .filter(|path| path.extension().is_some_and(|e| e == "fbx"))
        .collect();
    files.sort();
    Some(files)
}

/// Every broken BVH file of the set in use: `malformed/` and `wild/malformed/`, or the
/// vendored `tests/data/malformed/`.
pub fn malformed_files() -> Vec<PathBuf> {
    match shared_dir() {
        Some(shared) => [
            bvh_files_in(&shared.join("malformed")),
            bvh_files_in(&shared.join("wild/malformed")),
        ]
        .concat(),
        None => bvh_files_in(&vendored_dir().join("malformed")),
    }
}

/// One named file, as a path relative to the full set (`corpus/x.bvh`, `wild/malformed/y.bvh`):
/// the vendored copy when there is one, else the full set's, else `None` (then the caller
/// skips; see [`require_file!`]).
pub fn file(relative: &str) -> Option<PathBuf> {
    let relative = Path::new(relative);
    let name = relative.file_name()?;
    let in_malformed = relative
        .parent()
        .is_some_and(|parent| parent.ends_with("malformed"));
    let vendored = if in_malformed {
        vendored_dir().join("malformed").join(name)
    } else {
        vendored_dir().join(name)
    };
    if vendored.is_file() {
        return Some(vendored);
    }
    if let Some((_, shipped)) = SHIPPED.iter().find(|(corpus_name, _)| *corpus_name == name) {
        return Some(repo_dir().join(shipped));
    }
    shared_dir()
        .map(|shared| shared.join(relative))
        .filter(|path| path.is_file())
}

/// The file's name, for messages.
pub fn file_name(path: &Path) -> String {
    path.file_name()
        .map_or_else(String::new, |name| name.to_string_lossy().into_owned())
}

/// `let path = require_file!("corpus/x.bvh");` in a test: the file's path, or a line on
/// stderr and an early return when neither set has it.
#[macro_export]
macro_rules! require_file {
    ($relative:expr) => {
        match $crate::file($relative) {
            Some(path) => path,
            None => {
                eprintln!(
                    "skipped: {} is only in ../shared, which is not here",
                    $relative
                );
                return;
            }
        }
    };
}

fn bvh_files_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|entry| entry.ok().map(|entry| entry.path()))
        .filter(|path| {
            path.is_file()
                && path
                    .extension()
                    .is_some_and(|ext| ext.eq_ignore_ascii_case("bvh"))
        })
        .collect();
    files.sort();
    files
}

/// `dir`, made anew and empty (what a previous run left there removed): a test's scratch folder.
pub fn fresh_dir(dir: PathBuf) -> PathBuf {
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// A fresh scratch folder `kinema-NAME-PID` in the system's temporary directory, for unit
/// tests, which have no `CARGO_TARGET_TMPDIR`.
pub fn temp_scratch(name: &str) -> PathBuf {
    fresh_dir(std::env::temp_dir().join(format!("kinema-{name}-{}", std::process::id())))
}

/// The names of what is in `dir`, sorted.
pub fn file_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}
