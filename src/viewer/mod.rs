//! The viewer: state and logic shared by the window (`app`) and the UI tests. Nothing here
//! touches the GPU or the window system: `panels` draws the egui UI from a `Viewer`, and the
//! window renders the 3D scene under it into the rect the UI left free.

pub mod app;
pub mod character_panel;
pub mod column_curve;
pub mod compare_panel;
pub mod curve_data;
pub mod curves;
pub mod document;
pub mod edits;
pub mod export_dialog;
pub mod glitches;
pub mod gpu_posing;
pub mod library_view;
pub mod overlays_menu;
pub mod panels;
pub mod scene_view;
pub mod screenshot;
pub mod settings;
pub mod sound;
mod startup;
pub mod surface;
mod timeline;
mod toolbar;
pub mod views;
mod waveform;
mod window;

use std::path::PathBuf;
use std::time::Duration;

use glam::Vec3;

use crate::camera::OrbitCamera;
use crate::motion_file::MotionFile;
use crate::playback::Clock;
use crate::pose::TranslationMode;
use crate::posing::Posing;
use crate::stage::{BoneStyle, Figures, Look, Stage, StageOptions, Theme, UpChoice};
use document::Loading;
pub use views::{Pane, Shown};

/// What the view shows besides the motion: every toggle, declared, defaulted and saved once
/// (`Settings` holds one, flattened into its JSON; what is per session is not saved).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct ViewToggles {
    pub bones: bool,
    pub joints: bool,
    pub names: bool,
    pub grid: bool,
    /// The Follow root toggle once the user set it, remembered; `None`: automatic, on when
    /// the motion travels further than the figure is tall (`Stage::travels`). (A file from
    /// before it has a plain `follow_root`, passed over: automatic.)
    #[serde(rename = "follow_root_override")]
    pub follow_override: Option<bool>,
    /// Saved as its name, so a mode this version does not know (from a newer one) reads as
    /// `Auto` instead of breaking the whole file.
    #[serde(with = "settings::translation_name")]
    pub translation: TranslationMode,
    pub stats: bool,
    /// The figure's look (the Look menu): shadows, capsule bones, a body, the light theme.
    pub shadows: bool,
    pub capsules: bool,
    pub body: bool,
    pub light_theme: bool,
    /// Onion skin and trails (the Overlays menu).
    pub overlays: overlays_menu::Overlays,
    /// Files of different units at one size: each in metres where its units are guessed.
    /// Per session.
    #[serde(skip)]
    pub match_sizes: bool,
    /// Pose the figures and build their instances in the GPU's compute pass (`--fk gpu`,
    /// View ▸ FK on the GPU) unless the GPU cannot (`Viewer::posing`).
    pub fk_on_gpu: bool,
    /// Which file axis is up for files opened (`--up`); the side panel sets it per file.
    /// Per session.
    #[serde(skip)]
    pub up: UpChoice,
}

impl Default for ViewToggles {
    fn default() -> ViewToggles {
        ViewToggles {
            bones: true,
            joints: true,
            names: false,
            grid: true,
            follow_override: None,
            translation: TranslationMode::Auto,
            stats: false,
            shadows: true,
            capsules: false,
            body: false,
            light_theme: false,
            overlays: overlays_menu::Overlays::default(),
            match_sizes: false,
            fk_on_gpu: false,
            up: UpChoice::Auto,
        }
    }
}

/// What the UI asks of the window, which only the window can do: panels and keys `request`
/// them, and the window carries them out after the frame (`take_requests`).
#[derive(Clone, Debug, PartialEq)]
pub enum Request {
    /// A file dialog to open motions (Ctrl+O, Open…).
    OpenDialog,
    /// Open these files (the Recent menu).
    Open(Vec<PathBuf>),
    /// The 3D view to a PNG beside the file (F12, Screenshot), by `screenshot::take`.
    Screenshot,
    /// A file dialog to choose the rigged character (Look ▸ Character…, Change…).
    PickCharacter,
}

/// How the camera is fitted to what is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Framing {
    /// The figure as it stands now (`Stage::default_framing`), followed if it travels.
    Figure,
    /// All of the clip, held there (the follow paused).
    WholeClip,
}

/// Time spent per frame, for the stats overlay.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameStats {
    /// CPU time of the last frame, excluding the wait for vsync.
    pub cpu: Duration,
    pub fps: f32,
}

pub struct Viewer {
    pub stage: Stage,
    /// What this frame shows of the stage (`update` builds it; the views draw it).
    pub figures: Figures,
    pub clock: Clock,
    pub camera: OrbitCamera,
    pub view: ViewToggles,
    pub copies: usize,
    /// (character, point) selected in the tree or the 3D view.
    pub selected: Option<(usize, usize)>,
    /// The last load error, shown until dismissed; the motion shown stays.
    pub error: Option<String>,
    /// A message about the file dialog (none available, say).
    pub notice: Option<String>,
    help_open: bool,
    loading: Vec<Loading>,
    stats: FrameStats,
    /// The 3D views (`views::Pane`), the main one first; laid out by `panels::show`.
    panes: Vec<views::Pane>,
    /// Look ▸ Character…: the rigged character the motions are retargeted onto.
    pub character: character_panel::CharacterPanel,
    /// Recently opened files that still exist, most recent first, for the Recent menu.
    recent: Vec<PathBuf>,
    /// What the UI asked of the window this frame (`request`, `take_requests`).
    requests: Vec<Request>,
    /// The Export window: shown, its settings, and the export running in the background.
    export_open: bool,
    pub export_settings: export_dialog::ExportSettings,
    pub export: Option<export_dialog::RunningExport>,
    /// How the camera is to be fitted before the next frame, when it is (F, Shift+F, a file
    /// opened, the library's grid shown).
    pub framing: Option<Framing>,
    /// Set by panning the view: the camera stops following until it is framed again.
    follow_paused: bool,
    /// The curves panel under the 3D view: what it shows and its computed series.
    pub curves: curves::CurvesPanel,
    /// The glitch finder: its thresholds and each file's findings.
    pub glitches: glitches::GlitchPanel,
    /// Fixes made in the viewer, to undo and redo.
    pub edits: edits::EditHistory,
    /// The sound beside the motion, its waveform and its device.
    pub sound: sound::SoundPanel,
    /// Compare: B against a reference A, with two or more files open.
    pub compare: compare_panel::ComparePanel,
    /// The library view (`kinema DIR`): every clip under some folders as tiles.
    pub library: Option<library_view::Library>,
    /// Why FK on the GPU could not run on this window's GPU ("cannot run: …", "failed: …"),
    /// once it was tried; FK then stays on the CPU until the View menu turns it on again.
    gpu_fk_error: Option<String>,
}

impl Viewer {
    pub fn new(files: Vec<MotionFile>, copies: usize) -> Viewer {
        let mut viewer = Viewer {
            stage: Stage::new(Vec::new()),
            figures: Figures::default(),
            clock: Clock::new(0, 1.0 / 30.0),
            camera: OrbitCamera::default(),
            view: ViewToggles::default(),
            copies: copies.max(1),
            selected: None,
            error: None,
            notice: None,
            help_open: false,
            loading: Vec::new(),
            stats: FrameStats::default(),
            panes: vec![views::Pane::new(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(800.0, 600.0),
            ))],
            recent: Vec::new(),
            requests: Vec::new(),
            export_open: false,
            export_settings: export_dialog::ExportSettings::default(),
            export: None,
            character: character_panel::CharacterPanel::default(),
            framing: Some(Framing::Figure),
            follow_paused: false,
            curves: curves::CurvesPanel::default(),
            glitches: glitches::GlitchPanel::default(),
            edits: edits::EditHistory::default(),
            sound: sound::SoundPanel::default(),
            compare: compare_panel::ComparePanel::default(),
            library: None,
            gpu_fk_error: None,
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
        self.library = Some(library);
        self.stage = Stage::new(Vec::new());
        self.figures.clear();
        self.clock.playing = true;
        self.framing = Some(Framing::Figure);
        Ok(())
    }

    /// Shows `files` instead of what was shown, side by side on one timeline. The clock
    /// keeps its time when the same files come back (a reload).
    pub fn replace_files(&mut self, files: Vec<MotionFile>) {
        // Files read again (opened, or changed on disk) start a new history; files opened
        // from the library view (Ctrl+O, a drop) leave it.
        self.edits.clear();
        if !files.is_empty() {
            self.library = None;
        }
        let up = self.view.up;
        self.show_files(files.into_iter().map(|file| (file, up)).collect());
    }

    /// Stands the `index`th file along `up` instead: the motion, the clock and the
    /// selection stay; the camera frames it again.
    pub fn set_up_choice(&mut self, index: usize, up: UpChoice) {
        self.show_changed(index, |character| (character.file.clone(), up));
        self.framing = Some(Framing::Figure);
    }

    /// `replace_files`, each file with its own up axis choice (on the rigged character, when
    /// one is chosen).
    fn show_files(&mut self, files: Vec<(MotionFile, UpChoice)>) {
        self.files_shown(&files);
        let mut characters = Vec::new();
        for (file, up) in files {
            match self.stage_character(file, characters.len(), up) {
                Ok(character) => characters.push(character),
                Err(error) => self.error = Some(error),
            }
        }
        if characters.is_empty() {
            return;
        }
        let shown = &self.stage.characters;
        let reload = characters.len() == shown.len()
            && characters
                .iter()
                .zip(shown)
                .all(|(a, b)| a.file.path == b.file.path);
        self.stage = Stage::new(characters);
        self.figures.clear();
        if self.view.match_sizes {
            self.stage.match_sizes(true);
        }
        let span = self.curves.span;
        self.curves.invalidate();
        self.glitches.invalidate();
        self.compare.invalidate();
        let (frames, frame_time) = self.longest_clip();
        if reload {
            self.clock.retime(frames, frame_time);
            self.curves.span = span;
        } else {
            let playing = self.clock.playing || self.clock.duration() == 0.0;
            self.clock.retime(frames, frame_time);
            self.clock.clear_range();
            self.clock.to_start();
            self.clock.playing = playing;
            self.selected = None;
            self.framing = Some(Framing::Figure);
            let first = self.stage.characters.first();
            self.sound
                .motion_shown(first.and_then(|c| c.file.path.as_deref()));
        }
    }

    /// Whether a motion is shown and nothing is loading: a launch's first frame is the first
    /// one drawn so.
    pub fn shows_motion(&self) -> bool {
        !self.stage.characters.is_empty() && self.loading.is_empty()
    }

    /// Frame count and frame time of the longest motion: the shared timeline.
    fn longest_clip(&self) -> (usize, f64) {
        self.stage.longest().map_or((0, 1.0 / 30.0), |c| {
            (c.evaluator.frame_count(), c.evaluator.frame_time())
        })
    }

    /// Starts reading files on background threads; `wake` runs when each is done.
    pub fn open_paths(&mut self, paths: Vec<PathBuf>, wake: impl Fn() + Clone + Send + 'static) {
        for path in paths {
            self.loading.push(Loading::start(path, wake.clone()));
        }
    }

    /// Takes in finished loads. When all have finished, the files that parsed replace what is
    /// shown; any that failed leave their error in the banner (and, if none parsed, the old
    /// motion stays). Returns whether anything changed.
    pub fn poll_loading(&mut self) -> bool {
        let mut all_done = !self.loading.is_empty();
        for load in &mut self.loading {
            all_done &= load.poll();
        }
        if !all_done {
            return false;
        }
        let loads = std::mem::take(&mut self.loading);
        let mut files = Vec::new();
        let mut errors = Vec::new();
        for load in loads {
            let path = load.path.clone();
            match load.take() {
                Some(Ok(bvh)) => files.push(MotionFile::from_path(path, bvh)),
                Some(Err(error)) => errors.push(error.to_string()),
                None => {}
            }
        }
        self.error = (!errors.is_empty()).then(|| errors.join("\n"));
        if files.is_empty() {
            // A sound meant for these files does not go with the next ones instead.
            self.sound.cancel_request();
        } else {
            self.replace_files(files);
        }
        true
    }

    /// Turns "match sizes" on or off, and frames the figures at their new sizes.
    pub fn set_match_sizes(&mut self, on: bool) {
        self.view.match_sizes = on;
        self.stage.match_sizes(on);
        self.compare.reapply();
        self.framing = Some(Framing::Figure);
    }

    pub fn set_translation_mode(&mut self, mode: TranslationMode) {
        self.view.translation = mode;
        for character in &mut self.stage.characters {
            character.set_translation_mode(mode);
        }
    }

    pub fn stage_options(&self) -> StageOptions {
        StageOptions {
            copies: self.copies,
            wrap: self.clock.wrap(),
            sampling: self.clock.sampling,
            show_bones: self.view.bones,
            show_joints: self.view.joints,
            selected: self.selected,
            look: self.look(),
            onion: self.view.overlays.onion_skin(),
            trails: self.view.overlays.trails(self.selected),
        }
    }

    /// The look the Look menu chose, as `kinema render` takes it from its flags.
    pub fn look(&self) -> Look {
        Look {
            theme: if self.view.light_theme {
                Theme::Light
            } else {
                Theme::Dark
            },
            bones: if self.view.body {
                BoneStyle::Body
            } else if self.view.capsules {
                BoneStyle::Capsule
            } else {
                BoneStyle::Octahedron
            },
            shadows: self.view.shadows,
            transparent: false,
        }
    }

    /// Advances the clock by real time and rebuilds what the renderer draws. Returns whether
    /// another frame should follow (playing or loading).
    pub fn update(&mut self, elapsed: Duration) -> bool {
        self.clock.advance(elapsed);
        if let Some(note) = self.sound.poll(&self.clock) {
            self.notice = Some(note);
        }
        self.sound.step(&mut self.clock);
        let library_loading = library_view::update(self);
        compare_panel::update(self);
        let options = self.stage_options();
        if self.posing().on_gpu() {
            // The window's `GpuStage` poses and draws the figures; the CPU only what it
            // labels, picks and follows (nothing for the library's tiles, picked by cell) and
            // the overlays around them.
            if self.shown() == Shown::LibraryGrid {
                self.figures.clear();
            } else {
                self.stage
                    .build_shown_positions(self.clock.time(), &options, &mut self.figures);
            }
            self.stage
                .build_overlays(self.clock.time(), &options, &mut self.figures);
        } else {
            self.stage
                .build(self.clock.time(), &options, &mut self.figures);
        }
        let viewport = self.viewport();
        let aspect = (viewport.width() / viewport.height().max(1.0)).max(1e-3);
        match self.framing.take() {
            Some(_)
                if self.shown() == Shown::LibraryGrid
                    && let Some(library) = &self.library =>
            {
                // The browser's own framing: its first rows, from the front.
                crate::library::grid::frame(
                    &mut self.camera,
                    &library.cells(),
                    aspect,
                    crate::library::grid::ROWS_IN_VIEW,
                );
            }
            Some(framing) => {
                let whole_clip = framing == Framing::WholeClip;
                let bounds = match self.two_views() {
                    // Each view holds its own figure: both framed as if standing at A's place.
                    Some((a, b)) => self.stage.bounds_of_views(self.copies, a, &[a, b]),
                    None if whole_clip => self.stage.bounds(self.copies),
                    None => self
                        .stage
                        .default_framing(self.copies, self.figures.shown_positions(0)),
                };
                self.camera.fit(&bounds, aspect);
                self.follow_paused = whole_clip;
            }
            None => {}
        }
        // Following A in compare's two views (B's view is A's moved by B's place).
        let followed = self.two_views().map_or(0, |(a, _)| a);
        if self.follows_root()
            && let Some(root) = self.figures.shown_positions(followed).first()
        {
            self.camera.target = *root;
        }
        let exporting = export_dialog::poll(self);
        self.clock.playing
            || !self.loading.is_empty()
            || exporting
            || library_loading
            || self.sound.decoding()
    }

    /// Whether the camera follows the first figure's root now: as the user set Follow root,
    /// else when the motion travels further than the figure is tall; not while a pan or
    /// "the whole clip" holds it, and never over the library's grid.
    pub fn follows_root(&self) -> bool {
        !self.follow_paused
            && self.shown() != Shown::LibraryGrid
            && self
                .view
                .follow_override
                .unwrap_or_else(|| self.stage.travels(self.copies))
    }

    /// Where this frame's figures are posed (`posing::decide`, as everywhere): on the GPU
    /// with View ▸ FK on the GPU, unless it failed to start or to run here.
    pub fn posing(&self) -> Posing {
        let has_figures = !self.stage.characters.is_empty();
        crate::posing::decide(
            self.view.fk_on_gpu,
            self.gpu_fk_error.as_deref(),
            has_figures,
        )
    }

    /// FK on the GPU failed to start: says why and draws this frame on the CPU instead.
    pub fn gpu_fk_failed(&mut self, error: String) {
        self.gpu_fk_error = Some(error);
        let options = self.stage_options();
        self.stage
            .build(self.clock.time(), &options, &mut self.figures);
    }

    /// Display-space positions of every point of character `index` (its first copy) as
    /// the last `update` drew them: the stage's own, so FK runs once per frame.
    pub fn pose_positions(&self, index: usize) -> &[Vec3] {
        self.figures.shown_positions(index)
    }

    /// Asks the window for what only it can do (see `Request`).
    pub fn request(&mut self, request: Request) {
        self.requests.push(request);
    }

    /// What the UI asked since the last call, in order, for the window to carry out.
    pub fn take_requests(&mut self) -> Vec<Request> {
        std::mem::take(&mut self.requests)
    }

    /// What the UI asked and the window has not taken yet.
    pub fn requests(&self) -> &[Request] {
        &self.requests
    }

    /// Puts a GPU error no one captured in the error banner (it is logged where it happens).
    pub fn show_gpu_error(&mut self, error: &str) {
        self.error = Some(format!("GPU error: {error}"));
    }

    /// Where files made from what is shown go (screenshots, exports): the first file's
    /// directory and stem, or the working directory and `kinema` for the embedded sample.
    pub fn output_place(&self) -> (PathBuf, String) {
        let first = self.stage.characters.first();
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
        for document in 0..self.stage.characters.len() {
            let points = self.figures.shown_positions(document);
            let joints = self.stage.characters[document]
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
        if let Some(library) = &self.library {
            return library.entries.iter().map(|e| e.path.clone()).collect();
        }
        self.stage
            .characters
            .iter()
            .filter_map(|c| c.file.path.clone())
            .collect()
    }

    pub fn title(&self) -> String {
        if let Some(library) = &self.library {
            return format!("Library ({} clips) — Kinema", library.entries.len());
        }
        match self.stage.characters.as_slice() {
            [] => "Kinema".to_owned(),
            [one] => format!("{} — Kinema", one.name()),
            [first, rest @ ..] => format!("{} (+{}) — Kinema", first.name(), rest.len()),
        }
    }
}
