//! The window: winit 0.30's `ApplicationHandler`, the surface (`surface`), egui through
//! egui-winit and egui-wgpu on the renderer's device, and the 3D view as an egui widget
//! (`scene_view`). A frame is a short list of steps (`redraw`): take in files, run the UI,
//! advance the clock and stage, paint the 3D view and egui, present, report.
//!
//! Idle and paused, the window only redraws on input (no busy loop); playing, it redraws
//! every vsync (Fifo presentation).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::WindowId;

use super::startup::Startup;
use super::window_state::WindowState;
use crate::viewer::settings::{self, Settings};
use crate::viewer::{Request, Viewer};

/// Wakes the event loop from other threads (a load finished, a file changed on disk).
#[derive(Debug, Clone)]
pub enum Wake {
    Loaded,
    /// These files changed on disk.
    FileChanged(Vec<PathBuf>),
}

/// What a background load calls when done: wake the event loop to take the result in.
fn waker(proxy: &EventLoopProxy<Wake>) -> impl Fn() + Clone + Send + 'static {
    let proxy = proxy.clone();
    move || {
        // The event loop may already be gone (the window closed mid-load); nothing to wake.
        let _ = proxy.send_event(Wake::Loaded);
    }
}

/// Opens the window on `files` (none: the embedded sample) and runs until it is closed.
/// `fk_on_gpu`: FK on the GPU or the CPU (`--fk`); `None` keeps the saved choice.
/// `up`: the up axis of the files opened (`--up`; the library guesses each clip's own).
/// `audio`: the sound to play with them (`--audio`; else the one beside the first file).
pub fn run(
    files: Vec<PathBuf>,
    copies: usize,
    fk_on_gpu: Option<bool>,
    up: crate::stage::UpChoice,
    audio: Option<PathBuf>,
    character: Option<PathBuf>,
) -> anyhow::Result<()> {
    let launched = Instant::now();
    if files.iter().any(|path| path.is_dir()) {
        // A folder with nothing to show is said before any window opens.
        crate::library::find_motion_files(&files)?;
        if audio.is_some() {
            eprintln!("kinema: note: --audio goes with a motion, not a library: it is not used");
        }
    }
    let event_loop = EventLoop::<Wake>::with_user_event()
        .build()
        .context("cannot open a window: no display?")?;
    let mut startup = Startup::new(launched);
    startup.mark("event loop (display connection)");
    let proxy = event_loop.create_proxy();
    let settings_path = crate::config::settings_path();
    let loaded = settings_path
        .as_deref()
        .map(settings::load)
        .unwrap_or_else(|| settings::Loaded {
            settings: Settings::default(),
            notice: None,
        });
    let shown = if files.is_empty() {
        vec![crate::viewer::documents::loading::sample()]
    } else {
        Vec::new()
    };
    let mut viewer = Viewer::new(Vec::new(), copies);
    viewer.toggles.up = up;
    // Before the files are shown, so their offsets are known when the sound arrives.
    viewer.apply_settings(&loaded.settings);
    if let Some(audio) = audio {
        viewer.playback.sound.request(audio);
    }
    if let Some(character) = &character {
        // Before the files are shown: they are retargeted as they arrive.
        viewer.set_character(Some(character));
    }
    viewer.replace_files(shown);
    // `--fk` holds for this session; what is remembered is only changed in the View menu.
    if let Some(on) = fk_on_gpu {
        viewer.toggles.fk_on_gpu = on;
    }
    viewer.panels.notice = loaded.notice;
    if files.iter().any(|path| path.is_dir()) {
        // A folder: the library view of every .bvh under what was given.
        viewer.open_library(&files, waker(&proxy))?;
    } else if !files.is_empty() {
        viewer.open_paths(files, waker(&proxy));
    }
    startup.mark("settings read, files sent to the loading thread");
    let mut app = App {
        viewer,
        settings: loaded.settings,
        settings_path,
        proxy,
        window: None,
        last_frame: Instant::now(),
        startup,
        watcher: None,
        watched: Vec::new(),
        dropped: Vec::new(),
        failure: None,
        log_frames: std::env::var_os("KINEMA_LOG_FRAMES").is_some(),
        logged_frame: None,
        fk_flag: fk_on_gpu,
    };
    event_loop
        .run_app(&mut app)
        .context("the window's event loop failed")?;
    app.save_settings();
    match app.failure {
        Some(error) => Err(error),
        None => Ok(()),
    }
}

struct App {
    viewer: Viewer,
    /// What is saved at exit: the viewer's toggles, speed and loop, the window size and the
    /// recent files.
    settings: Settings,
    settings_path: Option<PathBuf>,
    proxy: EventLoopProxy<Wake>,
    window: Option<WindowState>,
    last_frame: Instant,
    startup: Startup,
    watcher: Option<notify::RecommendedWatcher>,
    watched: Vec<PathBuf>,
    /// Files dropped since the last frame: opened together.
    dropped: Vec<PathBuf>,
    failure: Option<anyhow::Error>,
    /// `KINEMA_LOG_FRAMES`: print `kinema: frame N` when the shown frame changes (the window
    /// test reads it).
    log_frames: bool,
    logged_frame: Option<usize>,
    /// `--fk`, when given: not saved as the remembered choice unless changed since.
    fk_flag: Option<bool>,
}

impl ApplicationHandler<Wake> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let title = self.viewer.title();
        let size = self.settings.window_size;
        match WindowState::new(event_loop, &title, size, &mut self.startup) {
            Ok(state) => {
                state.window.request_redraw();
                self.window = Some(state);
            }
            Err(error) => {
                self.failure = Some(error);
                event_loop.exit();
            }
        }
    }

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, event: Wake) {
        if let Wake::FileChanged(changed) = event {
            if self.viewer.documents.library.is_some() {
                // In the library, only the tiles of the files that changed reload.
                crate::viewer::browsing::reload(&mut self.viewer, &changed);
            } else {
                let paths = self.viewer.file_paths();
                if !paths.is_empty() && self.viewer.documents.loading.is_empty() {
                    self.viewer.open_paths(paths, waker(&self.proxy));
                }
            }
        }
        if let Some(state) = &self.window {
            state.window.request_redraw();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(state) = &mut self.window else {
            return;
        };
        // A redraw is ours to do, not input for egui (whose answer would ask for another).
        let repaint = !matches!(event, WindowEvent::RedrawRequested)
            && state
                .egui_state
                .on_window_event(&state.window, &event)
                .repaint;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                state
                    .surface
                    .resize(&state.gpu.device, size.width, size.height);
                if size.width > 0 && size.height > 0 {
                    let logical = size.to_logical::<f64>(state.window.scale_factor());
                    self.settings.window_size =
                        Some([logical.width.round() as u32, logical.height.round() as u32]);
                }
                state.window.request_redraw();
            }
            WindowEvent::DroppedFile(path) => {
                self.dropped.push(path);
                state.window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => {}
        }
        if repaint && let Some(state) = &self.window {
            state.window.request_redraw();
        }
    }
}

impl App {
    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let started = Instant::now();
        let elapsed = started - self.last_frame;
        self.last_frame = started;
        self.take_in_files();
        self.open_sound_device();
        let Some(state) = &mut self.window else {
            return;
        };
        let size = state.window.inner_size();
        if size.width == 0 || size.height == 0 {
            return;
        }
        state.window.set_title(&self.viewer.title());
        // The first frame's own steps, once it shows the motion (as `report_frame` counts).
        let showing = self.viewer.shows_motion();
        let ui = state.run_ui(&mut self.viewer);
        // And its UI pass showed the 3D view's texture, not an empty pane.
        let showing = showing
            && self
                .viewer
                .panes()
                .iter()
                .all(|pane| pane.texture.is_some());
        if showing {
            self.startup
                .mark("UI laid out (the first pass builds the font atlas)");
        }
        let wants_repaint = ui.wants_repaint;
        let pixels_per_point = ui.pixels_per_point;
        let keep_going = self.viewer.update(elapsed.min(Duration::from_millis(250)));
        let posed = state.gpu_posing.pose(&state.gpu, &mut self.viewer);
        let drawn = state.paint(&self.viewer, ui, posed);
        state.keep_pipeline_cache();
        if showing {
            self.startup.mark("frame encoded, submitted and presented");
        }
        for request in self.viewer.take_requests() {
            match request {
                Request::Screenshot => self.take_screenshot(pixels_per_point),
                Request::OpenDialog => self.open_dialog(),
                Request::PickCharacter => self.character_dialog(),
                // Opened with the files dropped, at the start of the next frame.
                Request::Open(paths) => {
                    self.dropped.extend(paths);
                    if let Some(state) = &self.window {
                        state.window.request_redraw();
                    }
                }
            }
        }
        self.viewer.views.stats.cpu = started.elapsed();
        self.viewer.views.stats.fps = if elapsed.as_secs_f32() > 0.0 {
            1.0 / elapsed.as_secs_f32()
        } else {
            0.0
        };
        if drawn {
            self.report_frame(showing);
        }
        if !self.check_gpu(event_loop) {
            return;
        }
        let Some(state) = &self.window else { return };
        if keep_going || wants_repaint {
            state.window.request_redraw();
            event_loop.set_control_flow(ControlFlow::Poll);
        } else {
            event_loop.set_control_flow(ControlFlow::Wait);
        }
    }

    /// Opens the sound device once a motion has sound (never before: with no sound card,
    /// ALSA writes to stderr as it looks for one). Without one the motion plays silently.
    fn open_sound_device(&mut self) {
        let Some(sound) = self.viewer.playback.sound.output_wanted() else {
            return;
        };
        let opened = crate::sound::device::DeviceOutput::open(sound).map(|device| {
            log::info!("sound: {}", device.description);
            Box::new(device) as Box<dyn kinema_core::sound_sync::SoundOutput>
        });
        if let Some(note) = self.viewer.playback.sound.set_output(opened) {
            self.viewer.panels.notice = Some(note);
        }
    }

    /// Dropped files and those the Recent menu or the Open dialog asked for, and finished
    /// loads (then watched, and remembered as recent).
    fn take_in_files(&mut self) {
        let requested = std::mem::take(&mut self.dropped);
        // A sound dropped (or opened) goes with the motion shown; the rest are motions.
        let (sounds, motions): (Vec<PathBuf>, Vec<PathBuf>) = requested
            .into_iter()
            .partition(|path| crate::sound::is_audio(path));
        if let Some(sound) = sounds.into_iter().last() {
            // With motions dropped too, it goes with them once they are shown.
            if motions.is_empty() {
                self.viewer.playback.sound.attach(sound);
            } else {
                self.viewer.playback.sound.request(sound);
            }
        }
        let requested = motions;
        if !requested.is_empty() {
            self.viewer.open_paths(requested, waker(&self.proxy));
        }
        if self.viewer.poll_loading() {
            self.startup
                .mark("motion parsed (loading thread) and staged");
            for path in self.viewer.file_paths() {
                self.settings.add_recent(&path);
            }
            self.viewer.documents.recent =
                self.settings.recent_existing().map(Into::into).collect();
            self.watch_files();
        }
        if let Some(library) = &mut self.viewer.documents.library
            && std::mem::take(&mut library.just_finished)
        {
            self.watch_files();
        }
    }

    /// F12 or the Screenshot button: the 3D view at its size on screen, to a PNG; the path
    /// (or what went wrong) is shown.
    fn take_screenshot(&mut self, pixels_per_point: f32) {
        let Some(state) = &mut self.window else {
            return;
        };
        // A screenshot has the view's whole look, even in the launch's first frames.
        let device = state.gpu.device.clone();
        state.scenes()[0].finish_starting(&device);
        let size = self.viewer.pane_pixels(0, pixels_per_point);
        match super::screenshot::take(
            &state.gpu,
            state.scenes[0].renderer(),
            &self.viewer,
            state.gpu_posing.posed(&self.viewer, 0),
            size,
        ) {
            Ok(path) => {
                self.viewer.panels.notice = Some(format!("Screenshot saved: {}", path.display()))
            }
            Err(error) => self.viewer.panels.error = Some(format!("{error:#}")),
        }
    }

    /// `KINEMA_LOG_FRAMES` and `KINEMA_REPORT_STARTUP`, for the window test and the
    /// start-up measurement.
    /// `showing`: this frame showed the motion in every 3D view.
    fn report_frame(&mut self, showing: bool) {
        if self.log_frames && !self.viewer.documents.stage.characters.is_empty() {
            let frame = self.viewer.playback.clock.frame();
            if self.logged_frame != Some(frame) {
                self.logged_frame = Some(frame);
                eprintln!("kinema: frame {frame}");
            }
        }
        if showing {
            self.startup.first_frame();
        }
    }

    /// Shows a GPU error no one captured in the UI (it is logged too, by `Gpu`); a lost
    /// device ends the session with an error. Returns whether to go on.
    fn check_gpu(&mut self, event_loop: &ActiveEventLoop) -> bool {
        let Some(state) = &self.window else {
            return false;
        };
        if let Some(error) = state.gpu.take_error() {
            if self.viewer.posing().on_gpu() {
                // It may be the GPU's FK (a table this GPU cannot bind): pose on the CPU.
                self.viewer.views.gpu_fk_error = Some(format!("a GPU error while it ran: {error}"));
            }
            self.viewer.show_gpu_error(&error);
            state.window.request_redraw();
        }
        if state.gpu.is_lost() {
            self.failure = Some(anyhow::anyhow!("the GPU device was lost"));
            event_loop.exit();
            return false;
        }
        true
    }

    /// Writes the settings back, where there is a place for them; a failure is logged, never
    /// fatal.
    fn save_settings(&mut self) {
        let remembered_fk = self.settings.view.fk_on_gpu;
        self.viewer.store_settings(&mut self.settings);
        if self.fk_flag == Some(self.viewer.toggles.fk_on_gpu) {
            // As `--fk` set it: a choice for that session, not a new default.
            self.settings.view.fk_on_gpu = remembered_fk;
        }
        if let Some(path) = &self.settings_path
            && let Err(error) = self.settings.save(path)
        {
            log::warn!("cannot save settings to {}: {error}", path.display());
        }
    }

    /// Ctrl+O and the Open button: a native dialog where one can be shown.
    fn open_dialog(&mut self) {
        let has_portal = std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some();
        if !has_portal {
            self.viewer.panels.notice = Some(
                "No file dialog can be shown here (no desktop session bus). Drag .bvh files onto \
                 the window, or name them on the command line."
                    .into(),
            );
            return;
        }
        // Every format the import reads, each extension in both cases (the filter matches
        // case-sensitively on some desktops).
        let formats = kinema_core::import::Format::ALL;
        let names: Vec<&str> = formats.iter().map(|format| format.name()).collect();
        let extensions: Vec<String> = (formats.iter())
            .flat_map(|format| format.extensions())
            .flat_map(|extension| [extension.to_string(), extension.to_ascii_uppercase()])
            .collect();
        let picked = rfd::FileDialog::new()
            .add_filter(format!("Motion ({})", names.join(", ")), &extensions)
            .set_title("Open motion files")
            .pick_files();
        if let Some(paths) = picked.filter(|p| !p.is_empty()) {
            self.viewer.open_paths(paths, waker(&self.proxy));
        }
    }

    /// Look ▸ Character…: a rigged character to retarget onto, in a native dialog.
    fn character_dialog(&mut self) {
        if std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_none() {
            self.viewer.panels.notice = Some(
                "No file dialog can be shown here (no desktop session bus): name the character \
                 with --character on the command line."
                    .into(),
            );
            return;
        }
        let picked = rfd::FileDialog::new()
            .add_filter("Rigged character (glTF binary)", &["glb", "GLB"])
            .set_title("Retarget onto a character")
            .pick_file();
        if let Some(path) = picked {
            self.viewer.set_character(Some(&path));
        }
    }

    /// Watches the open files so that a change on disk reloads them, keeping the time.
    fn watch_files(&mut self) {
        use notify::Watcher as _;
        let paths = self.viewer.file_paths();
        if paths == self.watched {
            return;
        }
        let proxy = self.proxy.clone();
        let watcher = notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
            if let Ok(event) = event
                && (event.kind.is_modify() || event.kind.is_create())
            {
                let _ = proxy.send_event(Wake::FileChanged(event.paths));
            }
        });
        let Ok(mut watcher) = watcher else { return };
        for path in &paths {
            // A file that cannot be watched is still shown; it just will not reload.
            let _ = watcher.watch(path, notify::RecursiveMode::NonRecursive);
        }
        self.watcher = Some(watcher);
        self.watched = paths;
    }
}
