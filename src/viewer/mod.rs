//! The viewer: state and logic shared by the window and the UI tests. Nothing here touches
//! the GPU or the window system: `panels` draws the egui UI from a `Viewer`, and the window
//! renders the 3D scene under it into the rect the UI left free.
//!
//! A `Viewer` is five parts, each in its own folder with one job: the `documents` (the motions
//! open and what belongs to them), `playback` (the clock and the sound), the `views` (the 3D
//! panes, their camera and what they draw), the `panels` (what the UI keeps between frames)
//! and the `settings` (the toggles, saved). Its fields are private: what crosses parts goes
//! through its methods, so that, say, opening a file also resets the curves and the camera.

pub mod documents;
pub mod panels;
pub mod playback;
pub mod settings;
pub mod ui;
pub mod views;
pub mod window;

// The methods that cross parts, by what they do (each an `impl Viewer` of its own).
mod browsing;
mod comparing;
mod editing;
mod exporting;
mod remembering;
mod rigging;
mod showing;

use std::path::PathBuf;
use std::time::Duration;

use glam::Vec3;

use crate::camera::OrbitCamera;
use crate::motion_file::MotionFile;
use crate::playback::Clock;
use crate::pose::TranslationMode;
use crate::posing::Posing;
use crate::stage::{Figures, Look, Stage, StageOptions, UpChoice};
use documents::Documents;
use documents::loading::Loading;
use documents::{character_panel, edits, library_view};
pub use panels::Request;
use panels::{Panels, compare_panel, curves_panel, export_settings, glitch_panel};
use playback::{Playback, sound};
pub use settings::ViewToggles;
pub use views::Framing;
use views::Views;
pub use views::panes::{Pane, Shown};

pub struct Viewer {
    documents: Documents,
    playback: Playback,
    views: Views,
    panels: Panels,
    toggles: ViewToggles,
}

impl Viewer {
    pub fn new(files: Vec<MotionFile>, copies: usize) -> Viewer {
        let mut viewer = Viewer {
            documents: Documents::default(),
            playback: Playback::default(),
            views: Views::new(copies),
            panels: Panels::default(),
            toggles: ViewToggles::default(),
        };
        viewer.replace_files(files);
        viewer
    }

    /// Opens every .bvh under `roots` (folders, or files) as the library view; files load
    /// on worker threads, `wake` runs after each.
    pub fn open_library(
        &mut self,
        roots: &[PathBuf],
        wake: impl Fn() + Clone + Send + 'static,
    ) -> Result<(), crate::library::ScanError> {
        let library =
            library_view::Library::open(roots, crate::library::load::default_workers(), wake)?;
        self.documents.library = Some(library);
        self.documents.stage = Stage::new(Vec::new());
        self.views.figures.clear();
        self.playback.clock.playing = true;
        self.views.framing = Some(Framing::Figure);
        Ok(())
    }

    /// Shows `files` instead of what was shown, side by side on one timeline. The clock
    /// keeps its time when the same files come back (a reload).
    pub fn replace_files(&mut self, files: Vec<MotionFile>) {
        // Files read again (opened, or changed on disk) start a new history; files opened
        // from the library view (Ctrl+O, a drop) leave it.
        self.documents.edits.clear();
        if !files.is_empty() {
            self.documents.library = None;
        }
        let up = self.toggles.up;
        self.show_files(files.into_iter().map(|file| (file, up)).collect());
    }

    /// Stands the `index`th file along `up` instead: the motion, the clock and the
    /// selection stay; the camera frames it again.
    pub fn set_up_choice(&mut self, index: usize, up: UpChoice) {
        self.show_changed(index, |character| (character.file.clone(), up));
        self.views.framing = Some(Framing::Figure);
    }

    /// `replace_files`, each file with its own up axis choice (on the rigged character, when
    /// one is chosen).
    fn show_files(&mut self, files: Vec<(MotionFile, UpChoice)>) {
        self.files_shown(&files);
        let mut characters = Vec::new();
        for (file, up) in files {
            match self.stage_character(file, characters.len(), up) {
                Ok(character) => characters.push(character),
                Err(error) => self.panels.error = Some(error),
            }
        }
        if characters.is_empty() {
            return;
        }
        let shown = &self.documents.stage.characters;
        let reload = characters.len() == shown.len()
            && characters
                .iter()
                .zip(shown)
                .all(|(a, b)| a.file.path == b.file.path);
        self.documents.stage = Stage::new(characters);
        self.views.figures.clear();
        if self.toggles.match_sizes {
            self.documents.stage.match_sizes(true);
        }
        let span = self.panels.curves.span;
        self.panels.curves.invalidate();
        self.panels.glitches.invalidate();
        self.panels.compare.invalidate();
        let (frames, frame_time) = self.longest_clip();
        if reload {
            self.playback.clock.retime(frames, frame_time);
            self.panels.curves.span = span;
        } else {
            let playing = self.playback.clock.playing || self.playback.clock.duration() == 0.0;
            self.playback.clock.retime(frames, frame_time);
            self.playback.clock.clear_range();
            self.playback.clock.to_start();
            self.playback.clock.playing = playing;
            self.documents.selected = None;
            self.views.framing = Some(Framing::Figure);
            let first = self.documents.stage.characters.first();
            self.playback
                .sound
                .motion_shown(first.and_then(|c| c.file.path.as_deref()));
        }
    }

    /// Whether a motion is shown and nothing is loading: a launch's first frame is the first
    /// one drawn so.
    pub fn shows_motion(&self) -> bool {
        !self.documents.stage.characters.is_empty() && self.documents.loading.is_empty()
    }

    /// Frame count and frame time of the longest motion: the shared timeline.
    fn longest_clip(&self) -> (usize, f64) {
        self.documents.stage.longest().map_or((0, 1.0 / 30.0), |c| {
            (c.evaluator.frame_count(), c.evaluator.frame_time())
        })
    }

    /// Starts reading files on background threads; `wake` runs when each is done.
    pub fn open_paths(&mut self, paths: Vec<PathBuf>, wake: impl Fn() + Clone + Send + 'static) {
        for path in paths {
            self.documents
                .loading
                .push(Loading::start(path, wake.clone()));
        }
    }

    /// Takes in finished loads. When all have finished, the files that parsed replace what is
    /// shown; any that failed leave their error in the banner (and, if none parsed, the old
    /// motion stays). Returns whether anything changed.
    pub fn poll_loading(&mut self) -> bool {
        let mut all_done = !self.documents.loading.is_empty();
        for load in &mut self.documents.loading {
            all_done &= load.poll();
        }
        if !all_done {
            return false;
        }
        let loads = std::mem::take(&mut self.documents.loading);
        let mut files = Vec::new();
        let mut errors = Vec::new();
        let mut notes = Vec::new();
        for load in loads {
            let path = load.path.clone();
            match load.take() {
                Some(Ok(loaded)) => {
                    files.push(MotionFile::from_path(path, loaded.bvh));
                    notes.extend(loaded.notes);
                }
                Some(Err(error)) => errors.push(error.to_string()),
                None => {}
            }
        }
        self.panels.error = (!errors.is_empty()).then(|| errors.join("\n"));
        if !notes.is_empty() {
            self.panels.notice = Some(notes.join("\n"));
        }
        if files.is_empty() {
            // A sound meant for these files does not go with the next ones instead.
            self.playback.sound.cancel_request();
        } else {
            self.replace_files(files);
        }
        true
    }

    /// Turns "match sizes" on or off, and frames the figures at their new sizes.
    pub fn set_match_sizes(&mut self, on: bool) {
        self.toggles.match_sizes = on;
        self.documents.stage.match_sizes(on);
        self.panels.compare.reapply();
        self.views.framing = Some(Framing::Figure);
    }

    pub fn set_translation_mode(&mut self, mode: TranslationMode) {
        self.toggles.translation = mode;
        for character in &mut self.documents.stage.characters {
            character.set_translation_mode(mode);
        }
    }

    pub fn stage_options(&self) -> StageOptions {
        StageOptions {
            copies: self.views.copies,
            wrap: self.playback.clock.wrap(),
            sampling: self.playback.clock.sampling,
            show_bones: self.toggles.bones,
            show_joints: self.toggles.joints,
            selected: self.documents.selected,
            look: self.look(),
            onion: self.toggles.overlays.onion_skin(),
            trails: self.toggles.overlays.trails(self.documents.selected),
        }
    }

    /// The look the Look menu chose, as `kinema render` takes it from its flags.
    pub fn look(&self) -> Look {
        Look {
            theme: self.toggles.theme,
            bones: self.toggles.bone_style,
            shadows: self.toggles.shadows,
            transparent: false,
        }
    }

    /// Advances the clock by real time and rebuilds what the renderer draws. Returns whether
    /// another frame should follow (playing or loading).
    pub fn update(&mut self, elapsed: Duration) -> bool {
        self.playback.clock.advance(elapsed);
        if let Some(note) = self.playback.sound.poll(&self.playback.clock) {
            self.panels.notice = Some(note);
        }
        self.playback.sound.step(&mut self.playback.clock);
        let library_loading = self.update_library();
        self.update_comparison();
        let options = self.stage_options();
        if self.posing().on_gpu() {
            // The window's `GpuStage` poses and draws the figures; the CPU only what it
            // labels, picks and follows (nothing for the library's tiles, picked by cell) and
            // the overlays around them.
            if self.shown() == Shown::LibraryGrid {
                self.views.figures.clear();
            } else {
                self.documents.stage.build_shown_positions(
                    self.playback.clock.time(),
                    &options,
                    &mut self.views.figures,
                );
            }
            self.documents.stage.build_overlays(
                self.playback.clock.time(),
                &options,
                &mut self.views.figures,
            );
        } else {
            self.documents.stage.build(
                self.playback.clock.time(),
                &options,
                &mut self.views.figures,
            );
        }
        let viewport = self.viewport();
        let aspect = (viewport.width() / viewport.height().max(1.0)).max(1e-3);
        match self.views.framing.take() {
            Some(_)
                if self.shown() == Shown::LibraryGrid
                    && let Some(library) = &self.documents.library =>
            {
                // The browser's own framing: its first rows, from the front.
                crate::library::grid::frame(
                    &mut self.views.camera,
                    &library.cells(),
                    aspect,
                    crate::library::grid::ROWS_IN_VIEW,
                );
            }
            Some(framing) => {
                let whole_clip = framing == Framing::WholeClip;
                let bounds = match self.two_views() {
                    // Each view holds its own figure: both framed as if standing at A's place.
                    Some((a, b)) => {
                        self.documents
                            .stage
                            .bounds_of_views(self.views.copies, a, &[a, b])
                    }
                    None if whole_clip => self.documents.stage.bounds(self.views.copies),
                    None => self
                        .documents
                        .stage
                        .default_framing(self.views.copies, self.views.figures.shown_positions(0)),
                };
                self.views.camera.fit(&bounds, aspect);
                self.views.follow_paused = whole_clip;
            }
            None => {}
        }
        // Following A in compare's two views (B's view is A's moved by B's place).
        let followed = self.two_views().map_or(0, |(a, _)| a);
        if self.follows_root()
            && let Some(root) = self.views.figures.shown_positions(followed).first()
        {
            self.views.camera.target = *root;
        }
        let exporting = self.poll_export();
        self.playback.clock.playing
            || !self.documents.loading.is_empty()
            || exporting
            || library_loading
            || self.playback.sound.decoding()
    }

    /// Whether the camera follows the first figure's root now: as the user set Follow root,
    /// else when the motion travels further than the figure is tall; not while a pan or
    /// "the whole clip" holds it, and never over the library's grid.
    pub fn follows_root(&self) -> bool {
        !self.views.follow_paused
            && self.shown() != Shown::LibraryGrid
            && self
                .toggles
                .follow_override
                .unwrap_or_else(|| self.documents.stage.travels(self.views.copies))
    }

    /// Where this frame's figures are posed (`posing::decide`, as everywhere): on the GPU
    /// with View ▸ FK on the GPU, unless it failed to start or to run here.
    pub fn posing(&self) -> Posing {
        let has_figures = !self.documents.stage.characters.is_empty();
        crate::posing::decide(
            self.toggles.fk_on_gpu,
            self.views.gpu_fk_error.as_deref(),
            has_figures,
        )
    }

    /// FK on the GPU failed to start: says why and draws this frame on the CPU instead.
    pub fn gpu_fk_failed(&mut self, error: String) {
        self.views.gpu_fk_error = Some(error);
        let options = self.stage_options();
        self.documents.stage.build(
            self.playback.clock.time(),
            &options,
            &mut self.views.figures,
        );
    }

    /// Display-space positions of every point of character `index` (its first copy) as
    /// the last `update` drew them: the stage's own, so FK runs once per frame.
    pub fn pose_positions(&self, index: usize) -> &[Vec3] {
        self.views.figures.shown_positions(index)
    }

    /// Asks the window for what only it can do (see `Request`).
    pub fn request(&mut self, request: Request) {
        self.panels.requests.push(request);
    }

    /// What the UI asked since the last call, in order, for the window to carry out.
    pub fn take_requests(&mut self) -> Vec<Request> {
        std::mem::take(&mut self.panels.requests)
    }

    /// What the UI asked and the window has not taken yet.
    pub fn requests(&self) -> &[Request] {
        &self.panels.requests
    }

    /// Puts a GPU error no one captured in the error banner (it is logged where it happens).
    pub fn show_gpu_error(&mut self, error: &str) {
        self.panels.error = Some(format!("GPU error: {error}"));
    }

    /// Where files made from what is shown go (screenshots, exports): the first file's
    /// directory and stem, or the working directory and `kinema` for the embedded sample.
    pub fn output_place(&self) -> (PathBuf, String) {
        let first = self.documents.stage.characters.first();
        match first.and_then(|c| c.file.path.as_deref()) {
            Some(path) => (
                path.parent()
                    .map(std::path::Path::to_path_buf)
                    .unwrap_or_default(),
                path.file_stem()
                    .map_or_else(|| "kinema".into(), |s| s.to_string_lossy().into_owned()),
            ),
            None => (PathBuf::new(), "kinema".to_owned()),
        }
    }

    /// The point drawn nearest to `pointer` (within 12 points), if any.
    pub fn pick(&self, pointer: egui::Pos2) -> Option<(usize, usize)> {
        let mut best: Option<((usize, usize), f32)> = None;
        for document in 0..self.documents.stage.characters.len() {
            let points = self.views.figures.shown_positions(document);
            let joints = self.documents.stage.characters[document]
                .evaluator
                .rig()
                .joint_count();
            for (point, &position) in points.iter().enumerate().take(joints) {
                if let Some(screen) = self.project_for(document, position) {
                    let distance = screen.distance(pointer);
                    if distance < 12.0 && best.is_none_or(|(_, d)| distance < d) {
                        best = Some(((document, point), distance));
                    }
                }
            }
        }
        best.map(|(hit, _)| hit)
    }

    /// The files shown, for reloading and watching (the sample has none); in the library
    /// view, every file of the library.
    pub fn file_paths(&self) -> Vec<PathBuf> {
        if let Some(library) = &self.documents.library {
            return library.entries.iter().map(|e| e.path.clone()).collect();
        }
        self.documents
            .stage
            .characters
            .iter()
            .filter_map(|c| c.file.path.clone())
            .collect()
    }

    pub fn title(&self) -> String {
        if let Some(library) = &self.documents.library {
            return format!("Library ({} clips) — Kinema", library.entries.len());
        }
        match self.documents.stage.characters.as_slice() {
            [] => "Kinema".to_owned(),
            [one] => format!("{} — Kinema", one.name()),
            [first, rest @ ..] => format!("{} (+{}) — Kinema", first.name(), rest.len()),
        }
    }

    // What the window, the tests and the benches read, and the parts they may change
    // directly: each keeps its own invariants; what crosses parts has its own method above.

    pub fn stage(&self) -> &Stage {
        &self.documents.stage
    }

    /// What this frame draws (`update` builds it).
    pub fn figures(&self) -> &Figures {
        &self.views.figures
    }

    pub fn clock(&self) -> &Clock {
        &self.playback.clock
    }

    /// The clock, to play, pause or seek; the sound and the views follow at the next `update`.
    pub fn clock_mut(&mut self) -> &mut Clock {
        &mut self.playback.clock
    }

    pub fn camera(&self) -> &OrbitCamera {
        &self.views.camera
    }

    pub fn toggles(&self) -> &ViewToggles {
        &self.toggles
    }

    /// The toggles, taken at the next `update` (those that reshape the stage have their own
    /// methods: `set_match_sizes`, `set_translation_mode`).
    pub fn toggles_mut(&mut self) -> &mut ViewToggles {
        &mut self.toggles
    }

    /// The (character, point) selected in the tree or the 3D view.
    pub fn selected(&self) -> Option<(usize, usize)> {
        self.documents.selected
    }

    pub fn select(&mut self, point: Option<(usize, usize)>) {
        self.documents.selected = point;
    }

    /// Fits the camera before the next frame.
    pub fn frame(&mut self, framing: Framing) {
        self.views.framing = Some(framing);
    }

    /// The error banner: the last load error, shown until dismissed.
    pub fn error(&self) -> Option<&str> {
        self.panels.error.as_deref()
    }

    /// The notice banner (a file dialog missing, a sound that did not open, an export done).
    pub fn notice(&self) -> Option<&str> {
        self.panels.notice.as_deref()
    }

    pub fn tell(&mut self, notice: String) {
        self.panels.notice = Some(notice);
    }

    pub fn curves(&self) -> &curves_panel::CurvesPanel {
        &self.panels.curves
    }

    pub fn curves_mut(&mut self) -> &mut curves_panel::CurvesPanel {
        &mut self.panels.curves
    }

    /// The glitch finder's marks on the timeline: (time, whether an error) per finding.
    pub fn glitch_marks(&mut self) -> &[(f64, bool)] {
        self.panels.glitches.marks(&self.documents.stage.characters)
    }

    pub fn glitches_mut(&mut self) -> &mut glitch_panel::GlitchPanel {
        &mut self.panels.glitches
    }

    pub fn compare(&self) -> &compare_panel::ComparePanel {
        &self.panels.compare
    }

    pub fn compare_mut(&mut self) -> &mut compare_panel::ComparePanel {
        &mut self.panels.compare
    }

    /// The settings the Export window starts an export with.
    pub fn export_settings_mut(&mut self) -> &mut export_settings::ExportSettings {
        &mut self.panels.export_settings
    }

    /// Whether an export runs in the background.
    pub fn exporting(&self) -> bool {
        self.panels.export.is_some()
    }

    pub fn edits(&self) -> &edits::EditHistory {
        &self.documents.edits
    }

    pub fn sound(&self) -> &sound::SoundPanel {
        &self.playback.sound
    }

    pub fn sound_mut(&mut self) -> &mut sound::SoundPanel {
        &mut self.playback.sound
    }

    pub fn library(&self) -> Option<&library_view::Library> {
        self.documents.library.as_ref()
    }

    pub fn library_mut(&mut self) -> Option<&mut library_view::Library> {
        self.documents.library.as_mut()
    }

    /// Look ▸ Character…: the rigged character chosen, its joint map.
    pub fn character(&self) -> &character_panel::CharacterPanel {
        &self.documents.character
    }
}
