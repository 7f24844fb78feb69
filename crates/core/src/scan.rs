//! Finding a library's files: every motion file (`.bvh`, `.fbx`) under the folders given
//! (any case of the extension), recursively, each once. (glTF files are left out: a folder's
//! `.glb` files are more often characters than motions.) Symbolic links are followed, but a folder reached twice
//! (a link loop, or two links to one place) is read once; folders that cannot be read are
//! reported and skipped, never a stall.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ScanError {
    #[error("no motion files (.bvh, .fbx) under {}", list(.0))]
    NoFiles(Vec<PathBuf>),
}

fn list(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// What a scan found: the files, sorted by path, and what it could not read.
#[derive(Debug, Default, PartialEq)]
pub struct Found {
    pub files: Vec<PathBuf>,
    /// `path: reason` for each folder or entry that could not be read.
    pub skipped: Vec<String>,
}

/// The extensions of the files a library holds.
const LIBRARY_EXTENSIONS: [&str; 2] = ["bvh", "fbx"];

pub fn is_motion_file(path: &Path) -> bool {
    path.extension().is_some_and(|extension| {
        (LIBRARY_EXTENSIONS.iter()).any(|known| extension.eq_ignore_ascii_case(known))
    })
}

/// Every motion file under `roots` (a root that is a file is taken as it is).
pub fn find_motion_files(roots: &[PathBuf]) -> Result<Found, ScanError> {
    let mut found = Found::default();
    let mut seen_folders = HashSet::new();
    let mut seen_files = HashSet::new();
    let mut pending: Vec<PathBuf> = roots.to_vec();
    while let Some(path) = pending.pop() {
        let canonical = match path.canonicalize() {
            Ok(canonical) => canonical,
            Err(error) => {
                found.skipped.push(format!("{}: {error}", path.display()));
                continue;
            }
        };
        if canonical.is_dir() {
            if !seen_folders.insert(canonical) {
                continue;
            }
            match std::fs::read_dir(&path) {
                Ok(entries) => {
                    for entry in entries {
                        match entry {
                            Ok(entry) => pending.push(entry.path()),
                            Err(error) => {
                                found.skipped.push(format!("{}: {error}", path.display()))
                            }
                        }
                    }
                }
                Err(error) => found.skipped.push(format!("{}: {error}", path.display())),
            }
        } else if is_motion_file(&path) && seen_files.insert(canonical) {
            found.files.push(path);
        }
    }
    if found.files.is_empty() {
        return Err(ScanError::NoFiles(roots.to_vec()));
    }
    found.files.sort();
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        kinema_testkit::temp_scratch(&format!("scan-{name}"))
    }

    #[test]
    fn every_motion_file_under_the_folders_once_sorted_whatever_the_case() {
        let dir = scratch("nested");
        std::fs::create_dir_all(dir.join("a/b")).unwrap();
        for file in [
            "one.bvh",
            "a/TWO.BVH",
            "a/b/three.Bvh",
            "a/b/take.FBX",
            "a/hero.glb",
            "a/notes.txt",
            "a/b/bvh",
        ] {
            std::fs::write(dir.join(file), "x").unwrap();
        }
        let found = find_motion_files(std::slice::from_ref(&dir)).unwrap();
        let names: Vec<String> = found
            .files
            .iter()
            .map(|p| p.strip_prefix(&dir).unwrap().display().to_string())
            .collect();
        assert_eq!(
            names,
            ["a/TWO.BVH", "a/b/take.FBX", "a/b/three.Bvh", "one.bvh"]
        );
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn link_loops_are_read_once_and_never_stall() {
        let dir = scratch("loop");
        std::fs::create_dir_all(dir.join("a")).unwrap();
        std::fs::write(dir.join("a/walk.bvh"), "x").unwrap();
        std::os::unix::fs::symlink(&dir, dir.join("a/back_to_top")).unwrap();
        std::os::unix::fs::symlink(dir.join("a/walk.bvh"), dir.join("same_walk.bvh")).unwrap();
        std::os::unix::fs::symlink(dir.join("gone"), dir.join("dangling.bvh")).unwrap();
        let found = find_motion_files(std::slice::from_ref(&dir)).unwrap();
        assert_eq!(found.files.len(), 1, "{found:?}");
        assert_eq!(found.skipped.len(), 1, "the dangling link: {found:?}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_folder_without_motion_files_says_so() {
        let dir = scratch("empty");
        std::fs::write(dir.join("readme.txt"), "x").unwrap();
        let error = find_motion_files(std::slice::from_ref(&dir)).unwrap_err();
        assert!(
            error
                .to_string()
                .starts_with("no motion files (.bvh, .fbx) under "),
            "{error}"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}
