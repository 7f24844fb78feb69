//! The documents: the motions open (the stage), what is selected in them, the files still
//! loading, the recent ones, their fixes to undo, the library they came from and the rigged
//! character they are shown on.

pub mod character_panel;
pub mod edits;
pub mod library_view;
pub mod loading;

use std::path::PathBuf;

use crate::stage::Stage;

pub struct Documents {
    pub stage: Stage,
    /// (character, point) selected in the tree or the 3D view.
    pub selected: Option<(usize, usize)>,
    /// Files being read on background threads (`Viewer::open_paths`).
    pub loading: Vec<loading::Loading>,
    /// Recently opened files that still exist, most recent first, for the Recent menu.
    pub recent: Vec<PathBuf>,
    /// Fixes made in the viewer, to undo and redo.
    pub edits: edits::EditHistory,
    /// The library view (`kinema DIR`): every clip under some folders as tiles.
    pub library: Option<library_view::Library>,
    /// Look ▸ Character…: the rigged character the motions are retargeted onto.
    pub character: character_panel::CharacterPanel,
}

impl Default for Documents {
    fn default() -> Documents {
        Documents {
            stage: Stage::new(Vec::new()),
            selected: None,
            loading: Vec::new(),
            recent: Vec::new(),
            edits: edits::EditHistory::default(),
            library: None,
            character: character_panel::CharacterPanel::default(),
        }
    }
}
