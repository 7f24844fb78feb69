//! The egui UI: the toolbar (`toolbar.rs`) and timeline (`timeline.rs`) around a side panel
//! (file info, warnings, the joint tree, the selected joint's channels), overlays for help,
//! stats, errors and loading, the keys, and the 3D view (`SceneWidget`, whose response it
//! applies). Draws from and writes to a `Viewer`; knows nothing of windows or GPUs, so tests
//! drive it through egui_kittest.

use egui::{Align2, Color32, Key, Modifiers, RichText};

use super::{
    compare_section, curves, export_dialog, glitches, joint_map, library_bar, overlays_menu,
    save_as, timeline, toolbar,
};
use crate::analysis::{UpAxis, guess_units};
use crate::camera::ViewPreset;
use crate::stage::{Character, UpChoice};
use crate::viewer::browsing;
use crate::viewer::views::scene_widget::{SceneResponse, SceneWidget};
use crate::viewer::{Framing, Request, Shown, Viewer};

/// Draws the whole UI and handles its keys. Lays the 3D views out in the free area
/// (`Viewer::lay_out_panes`).
pub fn show(ui: &mut egui::Ui, viewer: &mut Viewer) {
    handle_keys(ui.ctx(), viewer);
    egui::Panel::top("toolbar").show(ui, |ui| toolbar::toolbar(ui, viewer));
    if viewer.documents.library.is_some() {
        egui::Panel::top("library").show(ui, |ui| library_bar::bar(ui, viewer));
    }
    egui::Panel::bottom("timeline").show(ui, |ui| timeline::timeline(ui, viewer));
    if viewer.shown() == Shown::LibraryGrid {
        // Every clip at once: no inspector or curves (they are for one clip, opened by a
        // click), and no lint of thousands of files.
        egui::CentralPanel::no_frame().show(ui, |ui| viewport(ui, viewer));
        overlays(ui.ctx(), viewer);
        export_dialog::window(ui.ctx(), viewer);
        return;
    }
    egui::Panel::left("inspector")
        .default_size(280.0)
        .resizable(true)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| inspector(ui, viewer));
        });
    if curves::wanted(viewer) {
        egui::Panel::bottom("curves")
            .default_size(260.0)
            .resizable(true)
            .show(ui, |ui| curves::show(ui, viewer));
    }
    egui::CentralPanel::no_frame().show(ui, |ui| viewport(ui, viewer));
    overlays(ui.ctx(), viewer);
    export_dialog::window(ui.ctx(), viewer);
    save_as::save_as_window(ui.ctx(), viewer);
    joint_map::window(ui.ctx(), viewer);
}

fn handle_keys(ctx: &egui::Context, viewer: &mut Viewer) {
    // Keys go to text fields when one has focus.
    if ctx.egui_wants_keyboard_input() {
        return;
    }
    let mut back_to_library = false;
    let (mut undo, mut redo) = (false, false);
    ctx.input_mut(|input| {
        // Ctrl+Shift+Z before Ctrl+Z, which matches it too (egui ignores an extra Shift).
        redo = input.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)
            || input.consume_key(Modifiers::COMMAND, Key::Y);
        undo = input.consume_key(Modifiers::COMMAND, Key::Z);
        let clock = &mut viewer.playback.clock;
        if input.consume_key(Modifiers::NONE, Key::Space) {
            clock.toggle_play();
        }
        if input.consume_key(Modifiers::NONE, Key::ArrowLeft) {
            clock.step(false);
        }
        if input.consume_key(Modifiers::NONE, Key::ArrowRight) {
            clock.step(true);
        }
        if input.consume_key(Modifiers::NONE, Key::Home) {
            clock.to_start();
        }
        if input.consume_key(Modifiers::NONE, Key::End) {
            clock.to_end();
        }
        if input.consume_key(Modifiers::NONE, Key::OpenBracket) {
            clock.step_speed(false);
        }
        if input.consume_key(Modifiers::NONE, Key::CloseBracket) {
            clock.step_speed(true);
        }
        if input.consume_key(Modifiers::NONE, Key::L) {
            clock.looping = !clock.looping;
        }
        if input.consume_key(Modifiers::NONE, Key::M) {
            viewer.playback.sound.toggle_mute();
        }
        if input.consume_key(Modifiers::NONE, Key::A) {
            clock.set_range_end_here(true);
        }
        if input.consume_key(Modifiers::NONE, Key::B) {
            clock.set_range_end_here(false);
        }
        if input.consume_key(Modifiers::NONE, Key::X) {
            clock.clear_range();
        }
        // Shift+F first: the plain F matches it too (egui ignores an extra Shift).
        if input.consume_key(Modifiers::SHIFT, Key::F) {
            viewer.views.framing = Some(Framing::WholeClip);
        }
        if input.consume_key(Modifiers::NONE, Key::F) {
            viewer.views.framing = Some(Framing::Figure);
        }
        for (key, view, opposite) in [
            (Key::Num1, ViewPreset::Front, ViewPreset::Back),
            (Key::Num3, ViewPreset::Right, ViewPreset::Left),
            (Key::Num7, ViewPreset::Top, ViewPreset::Bottom),
        ] {
            if input.consume_key(Modifiers::NONE, key) {
                viewer.views.camera.set_view(view);
            }
            // Ctrl as in Blender, on every platform (⌘ on a Mac too).
            if input.consume_key(Modifiers::CTRL, key) || input.consume_key(Modifiers::COMMAND, key)
            {
                viewer.views.camera.set_view(opposite);
            }
        }
        if input.consume_key(Modifiers::NONE, Key::Num5) {
            viewer.views.camera.toggle_orthographic();
        }
        if input.consume_key(Modifiers::NONE, Key::Backspace)
            && matches!(viewer.shown(), Shown::LibraryTile(_))
        {
            back_to_library = true;
        }
        if input.consume_key(Modifiers::NONE, Key::G) {
            viewer.panels.curves.open = !viewer.panels.curves.open;
        }
        if input.consume_key(Modifiers::COMMAND, Key::O) {
            viewer.request(Request::OpenDialog);
        }
        if input.consume_key(Modifiers::NONE, Key::F12) {
            viewer.request(Request::Screenshot);
        }
        if input.consume_key(Modifiers::NONE, Key::F1)
            || input.consume_key(Modifiers::SHIFT, Key::Questionmark)
            || input.consume_key(Modifiers::NONE, Key::Questionmark)
        {
            viewer.panels.help_open = !viewer.panels.help_open;
        }
        if input.consume_key(Modifiers::NONE, Key::Escape) {
            // Overlays first; with none open, Esc clears the selection (and its curves).
            if !(viewer.panels.help_open
                || viewer.panels.error.is_some()
                || viewer.panels.notice.is_some())
            {
                viewer.documents.selected = None;
            }
            viewer.panels.help_open = false;
            viewer.panels.error = None;
            viewer.panels.notice = None;
        }
        overlays_menu::handle_keys(input, &mut viewer.toggles.overlays);
    });
    if back_to_library {
        browsing::focus(viewer, None);
    }
    if undo {
        viewer.undo();
    }
    if redo {
        viewer.redo();
    }
}

fn inspector(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let mut up_request = None;
    for (index, character) in viewer.documents.stage.characters.iter().enumerate() {
        let bvh = &character.file.bvh;
        let motion = bvh.motion();
        egui::CollapsingHeader::new(RichText::new(character.name()).strong())
            .id_salt(("file", index))
            .default_open(true)
            .show(ui, |ui| {
                egui::Grid::new(("info", index))
                    .num_columns(2)
                    .show(ui, |ui| {
                        let rows = [
                            ("Joints", bvh.skeleton().joints().len().to_string()),
                            ("End Sites", bvh.skeleton().end_sites().len().to_string()),
                            ("Channels", motion.channel_count().to_string()),
                            ("Frames", motion.frame_count().to_string()),
                            (
                                "Frame rate",
                                format!("{:.2} fps", motion.frames_per_second()),
                            ),
                            ("Duration", format!("{:.2} s", motion.duration_seconds())),
                            // The same guess as `kinema info`: the figure's height along its up axis.
                            (
                                "Units",
                                guess_units(character.figure_size.y / character.scale())
                                    .name()
                                    .to_owned(),
                            ),
                            (
                                "Position channels",
                                toolbar::translation_counts(character, viewer.toggles.translation),
                            ),
                        ];
                        for (name, value) in rows {
                            ui.label(name);
                            ui.label(value);
                            ui.end_row();
                        }
                        ui.label("Up axis");
                        if let Some(choice) = up_axis_menu(ui, index, character) {
                            up_request = Some((index, choice));
                        }
                        ui.end_row();
                    });
                let warnings: Vec<&String> = character
                    .file
                    .warnings
                    .iter()
                    .chain(&character.motion_notes)
                    .collect();
                if !warnings.is_empty() {
                    ui.label(
                        RichText::new(format!("{} warnings", warnings.len()))
                            .color(Color32::YELLOW),
                    );
                    for warning in warnings {
                        ui.label(RichText::new(warning).small());
                    }
                }
            });
    }
    if let Some((index, choice)) = up_request {
        viewer.set_up_choice(index, choice);
    }
    ui.separator();
    glitches::section(ui, viewer);
    compare_section::section(ui, viewer);
    ui.separator();
    ui.heading("Joints");
    let mut clicked = None;
    // Rows scrolled out of sight only take their space: a 165-joint tree costs what the rows
    // on screen cost. The first row laid out gives the height every row takes.
    let mut row_height: Option<f32> = None;
    for (index, character) in viewer.documents.stage.characters.iter().enumerate() {
        let skeleton = character.file.bvh.skeleton();
        let depths = skeleton.depths();
        for (joint, (data, depth)) in skeleton.joints().iter().zip(depths).enumerate() {
            if let Some(height) = row_height {
                let row = egui::Rect::from_min_size(
                    ui.cursor().min,
                    egui::vec2(ui.available_width(), height),
                );
                if !ui.is_rect_visible(row) {
                    ui.allocate_space(row.size());
                    continue;
                }
            }
            let shown = ui.horizontal(|ui| {
                ui.add_space(12.0 * depth.min(24) as f32);
                let selected = viewer.documents.selected == Some((index, joint));
                if ui.selectable_label(selected, data.name()).clicked() {
                    clicked = Some((index, joint));
                }
            });
            row_height.get_or_insert(shown.response.rect.height());
        }
    }
    if let Some(selection) = clicked {
        viewer.documents.selected = Some(selection);
    }
    if let Some((index, joint)) = viewer.documents.selected {
        selected_joint(ui, viewer, index, joint);
    }
}

/// The selected joint's channels with their values at the current frame.
fn selected_joint(ui: &mut egui::Ui, viewer: &Viewer, index: usize, joint: usize) {
    let Some(character) = viewer.documents.stage.characters.get(index) else {
        return;
    };
    let Some(data) = character.file.bvh.skeleton().joints().get(joint) else {
        return;
    };
    let motion = character.file.bvh.motion();
    ui.separator();
    ui.heading(format!("Selected: {}", data.name()));
    let offset = data.offset();
    ui.label(format!(
        "OFFSET {:.3} {:.3} {:.3}",
        offset[0], offset[1], offset[2]
    ));
    // The clock's frame, held to the last one; `None` only without frames.
    let last = motion.frame_count().saturating_sub(1);
    let Some(values) = motion.frame(viewer.playback.clock.frame().min(last)) else {
        return;
    };
    egui::Grid::new("channels").num_columns(2).show(ui, |ui| {
        for channel in data.channels() {
            ui.label(channel.kind().name());
            ui.label(format!("{:.4}", values[channel.motion_index()]));
            ui.end_row();
        }
    });
    if let Some(position) = viewer.pose_positions(index).get(joint) {
        ui.label(format!(
            "World {:.3} {:.3} {:.3}",
            position.x, position.y, position.z
        ));
    }
}

/// The 3D view's area: its panes laid out, the scene widget over them (orbit, pan, zoom,
/// scroll, a click), and what the view says about itself (compare's labels, joint names, the
/// library's tiles).
fn viewport(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let rect = ui.max_rect();
    let two_views = viewer.two_views();
    lay_out_panes(viewer, rect, two_views);
    let library_grid = viewer.shown() == Shown::LibraryGrid;
    let scene = SceneWidget::new(viewer.panes(), viewer.look().theme)
        .wheel_scrolls(library_grid)
        .show(ui, rect);
    if let Some((a, b)) = two_views {
        view_labels(ui, viewer, [a, b]);
    }
    steer_camera(viewer, &scene, rect.height().max(1.0));
    if library_grid {
        library_bar::labels(ui, viewer, rect);
        let response = &scene.response;
        if let Some(pointer) = response.hover_pos()
            && let Some(entry) = browsing::tile_at(viewer, pointer)
        {
            response
                .clone()
                .on_hover_ui_at_pointer(|ui| library_bar::details(ui, viewer, entry));
        }
        if let Some(pointer) = scene.clicked_at
            && let Some(entry) = browsing::tile_at(viewer, pointer)
            && browsing::opens(viewer, entry)
        {
            browsing::focus(viewer, Some(entry));
        }
        return;
    }
    if let Some(pointer) = scene.clicked_at {
        viewer.documents.selected = viewer.pick(pointer).or(viewer.documents.selected);
    }
    if viewer.toggles.names {
        joint_names(ui, viewer, rect);
    }
}

/// One pane filling `rect`, or compare's two views: A on the left, B on the right, a thin
/// gap between.
fn lay_out_panes(viewer: &mut Viewer, rect: egui::Rect, two_views: Option<(usize, usize)>) {
    match two_views {
        Some((a, b)) => {
            let half = (rect.width() - 2.0).max(2.0) * 0.5;
            let left = egui::Rect::from_min_size(rect.min, egui::vec2(half, rect.height()));
            let right = egui::Rect::from_min_size(
                egui::pos2(rect.right() - half, rect.top()),
                egui::vec2(half, rect.height()),
            );
            viewer.lay_out_panes(&[(left, Some(a)), (right, Some(b))]);
        }
        None => viewer.lay_out_panes(&[(rect, None)]),
    }
}

/// "A: name" and "B: name" in the corners of compare's two views.
fn view_labels(ui: &egui::Ui, viewer: &Viewer, characters: [usize; 2]) {
    let painter = ui.painter();
    for ((pane, character), label) in viewer.panes().iter().zip(characters).zip(["A", "B"]) {
        let characters = &viewer.documents.stage.characters;
        let name = characters.get(character).map_or("", |c| c.name());
        painter.text(
            pane.rect.left_top() + egui::vec2(8.0, 6.0),
            Align2::LEFT_TOP,
            format!("{label}: {name}"),
            egui::FontId::proportional(13.0),
            Color32::from_gray(230),
        );
    }
}

/// The camera as the scene widget's drags and wheel ask; the wheel scrolls the library's
/// rows instead where the view is its grid.
fn steer_camera(viewer: &mut Viewer, scene: &SceneResponse, height: f32) {
    if let Some((yaw, pitch)) = scene.orbit {
        viewer.views.camera.orbit(yaw, pitch);
    }
    if let Some((right, up)) = scene.pan {
        viewer.views.camera.pan(right, up);
        viewer.views.follow_paused = true;
    }
    if scene.scroll != 0.0 {
        browsing::scroll(viewer, scene.scroll, height);
    }
    if let Some(zoom) = scene.zoom {
        // Over compare's second view, towards the target: the point under the pointer
        // is B's, and the camera is A's.
        let toward = zoom.toward.map_or(viewer.views.camera.target, |pointer| {
            point_under(viewer, pointer)
        });
        viewer.views.camera.zoom_toward(zoom.factor, toward);
    }
}

/// Each joint's name beside it (View ▸ Names).
fn joint_names(ui: &egui::Ui, viewer: &Viewer, rect: egui::Rect) {
    let painter = ui.painter_at(rect);
    for (index, character) in viewer.documents.stage.characters.iter().enumerate() {
        let joints = character.file.bvh.skeleton().joints();
        for (joint, position) in joints.iter().zip(viewer.pose_positions(index)) {
            if let Some(at) = viewer.project_for(index, *position) {
                painter.text(
                    at + egui::vec2(6.0, -6.0),
                    Align2::LEFT_BOTTOM,
                    joint.name(),
                    egui::FontId::proportional(11.0),
                    Color32::from_gray(220),
                );
            }
        }
    }
}

/// The point on the plane through the camera target, facing the camera, under `pointer`:
/// what zooming towards the cursor moves towards.
fn point_under(viewer: &Viewer, pointer: egui::Pos2) -> glam::Vec3 {
    let camera = &viewer.views.camera;
    let rect = viewer.viewport();
    let ndc = glam::Vec2::new(
        (pointer.x - rect.min.x) / rect.width().max(1.0) * 2.0 - 1.0,
        1.0 - (pointer.y - rect.min.y) / rect.height().max(1.0) * 2.0,
    );
    let half_height = camera.distance * (camera.fov_y * 0.5).tan();
    let half_width = half_height * rect.width() / rect.height().max(1.0);
    let inverse_view = camera.view_from_world().inverse();
    let right = inverse_view.x_axis.truncate();
    let up = inverse_view.y_axis.truncate();
    camera.target + right * ndc.x * half_width + up * ndc.y * half_height
}

fn overlays(ctx: &egui::Context, viewer: &mut Viewer) {
    if let Some(error) = viewer.panels.error.clone() {
        egui::Window::new("Could not open")
            .anchor(Align2::CENTER_TOP, [0.0, 40.0])
            .collapsible(false)
            .resizable(false)
            .show(ctx, |ui| {
                ui.label(
                    RichText::new(error)
                        .color(Color32::from_rgb(255, 140, 120))
                        .monospace(),
                );
                ui.label("The motion shown before stays open.");
                if ui.button("Dismiss").clicked() {
                    viewer.panels.error = None;
                }
            });
    }
    if let Some(notice) = viewer.panels.notice.clone() {
        // In the corner, not over the figure: a fix's notice comes with the figure to look at.
        egui::Window::new("Note")
            .anchor(Align2::RIGHT_TOP, [-12.0, 96.0])
            .collapsible(false)
            .show(ctx, |ui| {
                ui.label(notice);
                if ui.button("OK").clicked() {
                    viewer.panels.notice = None;
                }
            });
    }
    if !viewer.documents.loading.is_empty() {
        egui::Window::new("Loading")
            .anchor(Align2::CENTER_CENTER, [0.0, 0.0])
            .collapsible(false)
            .show(ctx, |ui| {
                for load in &viewer.documents.loading {
                    ui.label(load.path.display().to_string());
                    ui.add(egui::ProgressBar::new(load.progress()).show_percentage());
                }
            });
    }
    if viewer.panels.help_open {
        egui::Window::new("Keys")
            .anchor(Align2::RIGHT_TOP, [-12.0, 40.0])
            .collapsible(false)
            .show(ctx, |ui| {
                egui::Grid::new("keys").num_columns(2).show(ui, |ui| {
                    for (key, action) in KEYS {
                        ui.label(RichText::new(*key).monospace());
                        ui.label(*action);
                        ui.end_row();
                    }
                });
            });
    }
    if viewer.toggles.stats {
        egui::Area::new(egui::Id::unique("kinema stats"))
            .anchor(Align2::RIGHT_BOTTOM, [-12.0, -48.0])
            .show(ctx, |ui| {
                let figures = if viewer.posing().on_gpu() {
                    let characters = viewer.documents.stage.characters.len();
                    format!(
                        "{} figures, FK on the GPU",
                        characters * viewer.views.copies
                    )
                } else {
                    format!(
                        "{} bones + {} joints, FK on the CPU",
                        viewer.views.figures.bone_instance_count(),
                        viewer.views.figures.joint_instance_count()
                    )
                };
                ui.label(
                    RichText::new(format!(
                        "{:.1} fps   CPU {:.2} ms/frame   {figures}",
                        viewer.views.stats.fps,
                        viewer.views.stats.cpu.as_secs_f64() * 1e3,
                    ))
                    .monospace()
                    .background_color(Color32::from_black_alpha(160)),
                );
            });
    }
}

/// The keyboard help, as the overlay and docs/viewer.md list it.
pub const KEYS: &[(&str, &str)] = &[
    ("Space", "play / pause"),
    ("← / →", "one frame back / forward"),
    ("Home / End", "first / last frame"),
    ("[ / ]", "slower / faster"),
    ("L", "loop on / off"),
    ("M", "mute the sound (it plays at 1× only)"),
    ("A / B", "A–B loop: start / end at the current time"),
    ("X", "clear the A–B loop"),
    ("G", "curves of the selected joint on / off"),
    (
        "1 / 3 / 7",
        "front / right / top view (Ctrl: back / left / bottom)",
    ),
    ("5", "orthographic / perspective"),
    ("F", "frame the figure (followed when it travels)"),
    ("Shift+F", "frame the whole clip, camera still"),
    ("Ctrl+Z / Ctrl+Shift+Z", "undo / redo a fix"),
    ("O", "onion skin on / off"),
    ("T", "trails on / off"),
    ("Ctrl+O", "open files"),
    ("F12", "screenshot of the 3D view"),
    ("F1 or ?", "this help"),
    ("Esc", "close overlays, then clear the selection"),
    ("Left drag", "orbit"),
    ("Right / middle drag, Shift+left", "pan"),
    ("Wheel or pinch", "zoom towards the cursor"),
    ("Click a joint", "select it"),
];

/// The Up axis row's menu: "auto (y)" with the guess, or one of the six axis directions.
/// Returns the choice when the user picks another.
fn up_axis_menu(ui: &mut egui::Ui, index: usize, character: &Character) -> Option<UpChoice> {
    let describe = |choice: UpChoice| match choice {
        UpChoice::Auto => "auto".to_owned(),
        UpChoice::Fixed(axis) => axis.name().to_owned(),
    };
    let current = character.up_choice;
    let shown = match current {
        UpChoice::Auto => format!("auto ({})", character.up.name()),
        UpChoice::Fixed(axis) => axis.name().to_owned(),
    };
    let mut picked = None;
    let menu = egui::ComboBox::from_id_salt(("up axis", index))
        .selected_text(shown)
        .show_ui(ui, |ui| {
            let choices = std::iter::once(UpChoice::Auto).chain(UpAxis::ALL.map(UpChoice::Fixed));
            for choice in choices {
                if ui
                    .selectable_label(choice == current, describe(choice))
                    .clicked()
                    && choice != current
                {
                    picked = Some(choice);
                }
            }
        });
    // The row's label is the grid cell beside it; screen readers (and kittest) need it on
    // the menu itself.
    menu.response
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::ComboBox, true, "Up axis"));
    picked
}
