//! The viewer: state and logic shared by the window (`app`) and the UI tests. Nothing here
//! touches the GPU or the window system: `panels` draws the egui UI from a `Viewer`, and the
//! window renders the 3D scene under it into the rect the UI left free.

pub mod app;
pub mod document;
pub mod panels;
pub mod settings;

use std::path::PathBuf;
use std::time::Duration;

use glam::{Vec2, Vec3};

use crate::camera::OrbitCamera;
use crate::playback::Clock;
use crate::pose::{Pose, TranslationMode};
use crate::stage::{Character, Stage, StageOptions, UpChoice};
use document::{Document, Loading};

/// What the view shows besides the motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewToggles {
    pub bones: bool,
    pub joints: bool,
    pub names: bool,
    pub grid: bool,
    pub follow_root: bool,
    pub translation: TranslationMode,
    pub stats: bool,
}

impl Default for ViewToggles {
    fn default() -> ViewToggles {
        ViewToggles {
            bones: true,
            joints: true,
            names: false,
            grid: true,
            follow_root: false,
            translation: TranslationMode::Auto,
            stats: false,
        }
    }
}

/// Time spent per frame, for the stats overlay.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameStats {
    /// CPU time of the last frame, excluding the wait for vsync.
    pub cpu: Duration,
    pub fps: f32,
}

pub struct Viewer {
    pub documents: Vec<Document>,
    pub stage: Stage,
    pub clock: Clock,
    pub camera: OrbitCamera,
    pub view: ViewToggles,
    pub copies: usize,
    /// (document, point) selected in the tree or the 3D view.
    pub selected: Option<(usize, usize)>,
    /// The last load error, shown until dismissed; the motion shown stays.
    pub error: Option<String>,
    /// A message about the file dialog (none available, say).
    pub notice: Option<String>,
    pub help_open: bool,
    pub loading: Vec<Loading>,
    pub stats: FrameStats,
    /// Where the 3D view is, in points; set by `panels::show`.
    pub viewport: egui::Rect,
    /// Set when files should be chosen in a dialog (Ctrl+O, the Open button).
    pub open_requested: bool,
    /// Set when the camera should be fitted to the motion before the next frame.
    pub frame_requested: bool,
    /// World positions of the shown pose, display space, for names and picking.
    pose_positions: Vec<Vec<Vec3>>,
    pose_scratch: Vec<Pose>,
}

impl Viewer {
    pub fn new(documents: Vec<Document>, copies: usize) -> Viewer {
        let mut viewer = Viewer {
            documents: Vec::new(),
            stage: Stage::new(Vec::new()),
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
            viewport: egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0)),
            open_requested: false,
            frame_requested: true,
            pose_positions: Vec::new(),
            pose_scratch: Vec::new(),
        };
        viewer.replace_documents(documents);
        viewer
    }

    /// Shows `documents` instead of what was shown, side by side on one timeline. The clock
    /// keeps its time when the motion stays the same length (a reload).
    pub fn replace_documents(&mut self, documents: Vec<Document>) {
        let mut characters = Vec::new();
        let mut kept = Vec::new();
        for document in documents {
            let index = characters.len();
            match Character::new(
                document.name.clone(),
                &document.bvh,
                index,
                UpChoice::Auto,
                self.view.translation,
            ) {
                Ok(character) => {
                    characters.push(character);
                    kept.push(document);
                }
                Err(error) => {
                    self.error = Some(format!("{}: inconsistent skeleton: {error}", document.name))
                }
            }
        }
        if kept.is_empty() {
            return;
        }
        let reload = kept.len() == self.documents.len()
            && kept
                .iter()
                .zip(&self.documents)
                .all(|(a, b)| a.path == b.path);
        self.documents = kept;
        self.stage = Stage::new(characters);
        let (frames, frame_time) = self.longest_clip();
        if reload {
            self.clock.retime(frames, frame_time);
        } else {
            let playing = self.clock.playing || self.clock.duration() == 0.0;
            self.clock.retime(frames, frame_time);
            self.clock.to_start();
            self.clock.playing = playing;
            self.selected = None;
            self.frame_requested = true;
        }
        self.pose_scratch.clear();
    }

    /// Frame count and frame time of the longest motion: the shared timeline.
    fn longest_clip(&self) -> (usize, f64) {
        self.stage
            .characters
            .iter()
            .max_by(|a, b| a.evaluator.duration().total_cmp(&b.evaluator.duration()))
            .map_or((0, 1.0 / 30.0), |c| {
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
        let mut documents = Vec::new();
        let mut errors = Vec::new();
        for load in loads {
            let path = load.path.clone();
            match load.take() {
                Some(Ok(bvh)) => {
                    let name = path.file_name().map_or_else(
                        || path.display().to_string(),
                        |n| n.to_string_lossy().into_owned(),
                    );
                    documents.push(Document::new(Some(path), name, bvh));
                }
                Some(Err(error)) => errors.push(error.to_string()),
                None => {}
            }
        }
        self.error = (!errors.is_empty()).then(|| errors.join("\n"));
        if !documents.is_empty() {
            self.replace_documents(documents);
        }
        true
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
        }
    }

    /// Advances the clock by real time and rebuilds what the renderer draws. Returns whether
    /// another frame should follow (playing or loading).
    pub fn update(&mut self, elapsed: Duration) -> bool {
        self.clock.advance(elapsed);
        let options = self.stage_options();
        self.stage.build(self.clock.time(), &options);
        self.update_pose_positions();
        let aspect = (self.viewport.width() / self.viewport.height().max(1.0)).max(1e-3);
        if self.frame_requested {
            self.camera.frame(&self.stage.bounds(self.copies), aspect);
            self.frame_requested = false;
        }
        if self.view.follow_root
            && let Some(root) = self
                .pose_positions
                .first()
                .and_then(|points| points.first())
        {
            self.camera.target = *root;
        }
        self.clock.playing || !self.loading.is_empty()
    }

    /// Display-space positions of every point of each character (first copy).
    fn update_pose_positions(&mut self) {
        if self.pose_scratch.len() != self.stage.characters.len() {
            self.pose_scratch = self
                .stage
                .characters
                .iter()
                .map(|c| c.evaluator.new_pose())
                .collect();
        }
        self.pose_positions
            .resize(self.stage.characters.len(), Vec::new());
        let (time, wrap, sampling) = (self.clock.time(), self.clock.wrap(), self.clock.sampling);
        for (index, character) in self.stage.characters.iter().enumerate() {
            let (pose, points) = (
                &mut self.pose_scratch[index],
                &mut self.pose_positions[index],
            );
            character.display_positions(time, wrap, sampling, pose, points);
        }
    }

    pub fn pose_positions(&self, document: usize) -> &[Vec3] {
        self.pose_positions.get(document).map_or(&[], Vec::as_slice)
    }

    /// Radius of the scene, for the depth range and projections.
    pub fn scene_radius(&self) -> f32 {
        (self.stage.bounds(self.copies).size().length() * 0.5).max(self.camera.distance * 0.1)
    }

    /// Where a display-space point lands in the viewport, in points.
    pub fn project(&self, point: Vec3) -> Option<egui::Pos2> {
        let size = Vec2::new(self.viewport.width(), self.viewport.height());
        let pixel = self.camera.project(point, size, self.scene_radius())?;
        Some(self.viewport.min + egui::vec2(pixel.x, pixel.y))
    }

    /// The point drawn nearest to `pointer` (within 12 points), if any.
    pub fn pick(&self, pointer: egui::Pos2) -> Option<(usize, usize)> {
        let mut best: Option<((usize, usize), f32)> = None;
        for (document, points) in self.pose_positions.iter().enumerate() {
            let joints = self.stage.characters[document]
                .evaluator
                .rig()
                .joint_count();
            for (point, &position) in points.iter().enumerate().take(joints) {
                if let Some(screen) = self.project(position) {
                    let distance = screen.distance(pointer);
                    if distance < 12.0 && best.is_none_or(|(_, d)| distance < d) {
                        best = Some(((document, point), distance));
                    }
                }
            }
        }
        best.map(|(hit, _)| hit)
    }

    /// The files shown, for reloading and watching (the sample has none).
    pub fn document_paths(&self) -> Vec<PathBuf> {
        self.documents
            .iter()
            .filter_map(|d| d.path.clone())
            .collect()
    }

    pub fn title(&self) -> String {
        match self.documents.as_slice() {
            [] => "Kinema".to_owned(),
            [one] => format!("{} — Kinema", one.name),
            [first, rest @ ..] => format!("{} (+{}) — Kinema", first.name, rest.len()),
        }
    }
}
