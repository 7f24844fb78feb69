//! Rigged characters for the front ends: opening one (`--character`, Look ▸ Character…,
//! `convert --onto`) with anyhow's context, and the joint-map fixes a user saved for it,
//! kept in the config folder keyed by the character's file.

use std::path::{Path, PathBuf};

use anyhow::Context;
use kinema_core::retarget::{MapFixes, RiggedCharacter, Slot, all_slots};

pub fn open(path: &Path) -> anyhow::Result<RiggedCharacter> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    RiggedCharacter::from_bytes(bytes).with_context(|| format!("{}", path.display()))
}

/// Where the fixes for `character` are kept: `<file stem>-<hash of its path>.json` in
/// `maps_dir` (the front ends pass `crate::config::character_maps_dir`).
fn fixes_file(character: &Path, maps_dir: &Path) -> Option<PathBuf> {
    use std::hash::{Hash, Hasher};
    let absolute = std::fs::canonicalize(character).unwrap_or_else(|_| character.to_owned());
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    absolute.hash(&mut hasher);
    let stem = character.file_stem()?.to_string_lossy().into_owned();
    Some(maps_dir.join(format!("{stem}-{:016x}.json", hasher.finish())))
}

#[derive(serde::Serialize, serde::Deserialize, Default)]
struct SavedFixes {
    /// Slot name → joint name, or null for an empty slot.
    character: std::collections::BTreeMap<String, Option<String>>,
    motion: std::collections::BTreeMap<String, Option<String>>,
}

fn slot_named(name: &str) -> Option<Slot> {
    all_slots()
        .into_iter()
        .find(|slot| slot.to_string() == name)
}

/// The fixes saved for `character` in `maps_dir`; none when nothing was saved, there is no
/// folder, or the file is unreadable.
pub fn saved_fixes(character: &Path, maps_dir: Option<&Path>) -> MapFixes {
    let saved: SavedFixes = (maps_dir.and_then(|dir| fixes_file(character, dir)))
        .and_then(|file| std::fs::read(file).ok())
        .and_then(|bytes| serde_json::from_slice(&bytes).ok())
        .unwrap_or_default();
    let table = |entries: std::collections::BTreeMap<String, Option<String>>| {
        entries
            .into_iter()
            .filter_map(|(slot, joint)| Some((slot_named(&slot)?, joint)))
            .collect()
    };
    MapFixes {
        character: table(saved.character),
        motion: table(saved.motion),
    }
}

/// Keeps `fixes` for `character` in `maps_dir`, written whole.
pub fn save_fixes(
    character: &Path,
    maps_dir: Option<&Path>,
    fixes: &MapFixes,
) -> anyhow::Result<()> {
    let file = (maps_dir.and_then(|dir| fixes_file(character, dir)))
        .context("no config folder to keep the joint map in")?;
    let table = |entries: &std::collections::BTreeMap<Slot, Option<String>>| {
        entries
            .iter()
            .map(|(slot, joint)| (slot.to_string(), joint.clone()))
            .collect()
    };
    let saved = SavedFixes {
        character: table(&fixes.character),
        motion: table(&fixes.motion),
    };
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let text = serde_json::to_vec_pretty(&saved)?;
    kinema_core::files::write_whole(&file, &text)
        .with_context(|| format!("cannot write {}", file.display()))
}

/// A rigged character the motions shown are retargeted onto: its file, what was read of it,
/// its mesh ready to draw and the joint-map fixes saved for it.
pub struct OnCharacter {
    pub path: PathBuf,
    pub rigged: std::sync::Arc<RiggedCharacter>,
    pub body: std::sync::Arc<crate::stage::BodyModel>,
    pub fixes: MapFixes,
    /// The folder its fixes are read from and kept in (`None`: not kept).
    pub maps_dir: Option<PathBuf>,
}

impl OnCharacter {
    /// Opens the character at `path`, with the fixes kept for it in `maps_dir`.
    pub fn open(path: &Path, maps_dir: Option<&Path>) -> anyhow::Result<OnCharacter> {
        let rigged = open(path)?;
        let body = crate::stage::BodyModel::of_character(&rigged);
        Ok(OnCharacter {
            path: path.to_owned(),
            rigged: std::sync::Arc::new(rigged),
            body: std::sync::Arc::new(body),
            fixes: saved_fixes(path, maps_dir),
            maps_dir: maps_dir.map(Path::to_owned),
        })
    }

    pub fn name(&self) -> String {
        self.path.file_name().map_or_else(
            || "character".to_owned(),
            |name| name.to_string_lossy().into_owned(),
        )
    }

    /// `file`'s motion on the character, as a stage character drawn with the character's
    /// mesh, and the joint map it was retargeted by. `up`: the motion's up axis (`Auto`:
    /// guessed).
    pub fn retarget(
        &self,
        file: &crate::motion_file::MotionFile,
        index: usize,
        up: crate::stage::UpChoice,
        mode: crate::pose::TranslationMode,
    ) -> anyhow::Result<(crate::stage::Character, kinema_core::retarget::JointMap)> {
        // Always from the motion as opened: never a retargeted one retargeted again.
        let file = file.as_opened();
        let up = match up {
            crate::stage::UpChoice::Auto => None,
            crate::stage::UpChoice::Fixed(axis) => Some(axis),
        };
        let source = (kinema_core::gltf::SourceLengths::Guess, up);
        let retargeted =
            kinema_core::retarget::retarget_from(&file.bvh, source, &self.rigged, &self.fixes)
                .with_context(|| format!("{} onto {}", file.name, self.name()))?;
        let name = format!("{} on {}", file.name, self.name());
        let mut motion =
            crate::motion_file::MotionFile::new(file.path.clone(), name, retargeted.bvh);
        motion.retargeted_from = Some(std::sync::Arc::new(file.clone()));
        // The retargeted motion is in the character's space: metres, Y up.
        let up = crate::stage::UpChoice::Fixed(crate::analysis::UpAxis::Y);
        let character = crate::stage::Character::new(motion, index, up, mode)
            .context("the retargeted skeleton")?
            .with_body(self.body.clone());
        Ok((character, retargeted.map))
    }
}
