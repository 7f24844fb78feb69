//! Look ▸ Character…: the motions shown, retargeted onto a rigged character (`--character`
//! on the command line), and the Character window that shows how its joints were matched:
//! how many, which of the character's stayed unmatched, and per slot which joint of the
//! motion and of the character fills it, for the user to change. A change is saved for that
//! character (`crate::on_character::save_fixes`) and the motions are retargeted again.

use kinema_core::retarget::JointMap;

use crate::motion_file::MotionFile;
use crate::on_character::OnCharacter;
use crate::stage::UpChoice;

pub struct CharacterPanel {
    pub on: Option<OnCharacter>,
    /// Where joint-map fixes are kept (`crate::config::character_maps_dir` unless a test
    /// says otherwise through `Viewer::keep_joint_maps_in`).
    pub(in crate::viewer) maps_dir: Option<std::path::PathBuf>,
    pub window_open: bool,
    /// The motions shown, as opened: retargeting starts again from these.
    pub(in crate::viewer) sources: Vec<(MotionFile, UpChoice)>,
    /// Per motion shown: its name, its joints' names and how they were matched.
    pub maps: Vec<MotionMap>,
}

impl Default for CharacterPanel {
    fn default() -> CharacterPanel {
        CharacterPanel {
            on: None,
            maps_dir: crate::config::character_maps_dir(),
            window_open: false,
            sources: Vec::new(),
            maps: Vec::new(),
        }
    }
}

pub struct MotionMap {
    pub motion: String,
    pub motion_joints: Vec<String>,
    pub map: JointMap,
}

impl CharacterPanel {
    /// The character's joints no motion joint drives, by name (for the first motion).
    pub fn unmatched(&self) -> Vec<String> {
        let (Some(on), Some(first)) = (&self.on, self.maps.first()) else {
            return Vec::new();
        };
        (first
            .map
            .unmapped_targets(on.rigged.joint_count())
            .into_iter())
        .map(|joint| on.rigged.names[joint].clone())
        .collect()
    }
}
