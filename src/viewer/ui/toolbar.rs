//! The toolbar along the top: files, the view toggles, the Look and View menus, recent files
//! and the translation mode.

use crate::camera::ViewPreset;
use crate::pose::{TranslationMode, TranslationRule};
use crate::stage::{BoneStyle, Character, Theme};
use crate::viewer::{Framing, Request, Viewer};

pub(super) fn toolbar(ui: &mut egui::Ui, viewer: &mut Viewer) {
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Open…")
            .on_hover_text("Open BVH files (Ctrl+O)")
            .clicked()
        {
            viewer.request(Request::OpenDialog);
        }
        recent_menu(ui, viewer);
        ui.separator();
        ui.checkbox(&mut viewer.toggles.bones, "Bones");
        ui.checkbox(&mut viewer.toggles.joints, "Joints");
        ui.checkbox(&mut viewer.toggles.names, "Names");
        ui.checkbox(&mut viewer.toggles.grid, "Grid");
        follow_toggle(ui, viewer);
        look_menu(ui, viewer);
        view_menu(ui, viewer);
        super::overlays_menu::menu(ui, viewer);
        ui.separator();
        translation_toggle(ui, viewer);
        ui.checkbox(&mut viewer.toggles.stats, "Stats");
        if ui
            .button("Export…")
            .on_hover_text("Video or GIF of the motion, in the background")
            .clicked()
        {
            viewer.panels.export_open = true;
        }
        if ui
            .button("Screenshot")
            .on_hover_text("The 3D view to a PNG beside the file (F12)")
            .clicked()
        {
            viewer.request(Request::Screenshot);
        }
        if ui.button("Help").on_hover_text("Keys (F1 or ?)").clicked() {
            viewer.panels.help_open = !viewer.panels.help_open;
        }
    });
}

/// Look ▾: how figures are drawn, as `kinema render --shadows --bones --theme` draws them.
fn look_menu(ui: &mut egui::Ui, viewer: &mut Viewer) {
    ui.menu_button("Look", |ui| {
        ui.checkbox(&mut viewer.toggles.shadows, "Shadows")
            .on_hover_text("Soft shadows from the key light");
        ui.separator();
        let style = &mut viewer.toggles.bone_style;
        ui.radio_value(style, BoneStyle::Octahedron, "Octahedra")
            .on_hover_text("Tapered bones that show which way each points");
        ui.radio_value(style, BoneStyle::Capsule, "Capsules")
            .on_hover_text("Bones as capsules: a smooth, even figure");
        ui.radio_value(style, BoneStyle::Body, "Body")
            .on_hover_text("A smooth mannequin made from the skeleton, skinned to its joints");
        ui.separator();
        let theme = &mut viewer.toggles.theme;
        ui.radio_value(theme, Theme::Dark, "Dark theme")
            .on_hover_text("Light figures on a dark blue-grey");
        ui.radio_value(theme, Theme::Light, "Light theme")
            .on_hover_text("Dark figures on white, for papers");
        ui.separator();
        if ui
            .button("Character…")
            .on_hover_text("Retarget the motion onto a rigged character (.glb)")
            .clicked()
        {
            viewer.request(Request::PickCharacter);
            ui.close();
        }
        if viewer.documents.character.on.is_some() {
            ui.checkbox(&mut viewer.documents.character.window_open, "Joint map")
                .on_hover_text("How the character's joints were matched, to change");
        }
    })
    .response
    .on_hover_text("Shadows, bone style, body, theme");
}

/// View ▾: the fixed views of Blender's numpad, orthographic, following the root.
fn view_menu(ui: &mut egui::Ui, viewer: &mut Viewer) {
    ui.menu_button("View", |ui| {
        for (preset, key) in [
            (ViewPreset::Front, "1"),
            (ViewPreset::Right, "3"),
            (ViewPreset::Top, "7"),
            (ViewPreset::Back, "Ctrl+1"),
            (ViewPreset::Left, "Ctrl+3"),
            (ViewPreset::Bottom, "Ctrl+7"),
        ] {
            if ui
                .button(preset.name())
                .on_hover_text(format!(
                    "Orthographic, from the {} ({key})",
                    preset.name().to_lowercase()
                ))
                .clicked()
            {
                viewer.views.camera.set_view(preset);
            }
        }
        ui.separator();
        let mut orthographic = viewer.views.camera.orthographic;
        if ui
            .checkbox(&mut orthographic, "Orthographic")
            .on_hover_text("No perspective: sizes and arcs as they are (5)")
            .changed()
        {
            viewer.views.camera.toggle_orthographic();
        }
        let mut match_sizes = viewer.toggles.match_sizes;
        if ui
            .checkbox(&mut match_sizes, "Match sizes")
            .on_hover_text(
                "Files in different units at one size: each in metres where its units are guessed",
            )
            .changed()
        {
            viewer.set_match_sizes(match_sizes);
        }
        if ui.button("Frame the figure").on_hover_text("F").clicked() {
            viewer.views.framing = Some(Framing::Figure);
        }
        if ui.button("Frame the whole clip").on_hover_text("Shift+F").clicked() {
            viewer.views.framing = Some(Framing::WholeClip);
        }
        ui.separator();
        let hint = match viewer.posing().fallback() {
            Some(reason) => format!("On, but the CPU poses: FK on the GPU {reason}"),
            None => "Pose the figures and build their instances in a compute shader: the CPU's work per frame stays the same however many figures".to_owned(),
        };
        if ui
            .checkbox(&mut viewer.toggles.fk_on_gpu, "FK on the GPU")
            .on_hover_text(hint)
            .changed()
        {
            // Tried again: a GPU that failed once may have been a file too large for it.
            viewer.views.gpu_fk_error = None;
        }
    })
    .response
    .on_hover_text("Front, side and top views; orthographic; FK on the GPU");
}

/// Recent ▾: the files opened lately that still exist; a click opens one again.
fn recent_menu(ui: &mut egui::Ui, viewer: &mut Viewer) {
    ui.add_enabled_ui(!viewer.documents.recent.is_empty(), |ui| {
        ui.menu_button("Recent", |ui| {
            let mut chosen = None;
            for path in &viewer.documents.recent {
                let name = path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into(),
                );
                if ui
                    .button(name)
                    .on_hover_text(path.display().to_string())
                    .clicked()
                {
                    chosen = Some(path.clone());
                }
            }
            if let Some(path) = chosen {
                viewer.request(Request::Open(vec![path]));
                ui.close();
            }
        })
        .response
        .on_hover_text("Files opened lately")
        .on_disabled_hover_text("No files opened yet");
    });
}

/// `replace 1, add 143` under the current mode, or `none`.
pub(super) fn translation_counts(character: &Character, mode: TranslationMode) -> String {
    let (mut replace, mut add) = (0, 0);
    for (_, rule) in character.evaluator.rig().translation_rules(mode) {
        match rule {
            TranslationRule::Replace => replace += 1,
            TranslationRule::Add => add += 1,
        }
    }
    match (replace, add) {
        (0, 0) => "none".to_owned(),
        (replace, 0) => format!("replace OFFSET ({replace})"),
        (0, add) => format!("add to OFFSET ({add})"),
        (replace, add) => format!("replace {replace}, add {add}"),
    }
}

/// Auto / Replace / Add: how position channels combine with OFFSET.
fn translation_toggle(ui: &mut egui::Ui, viewer: &mut Viewer) {
    ui.label("Position channels:");
    for mode in TranslationMode::ALL {
        let (label, hover) = match mode {
            TranslationMode::Auto => (
                "Auto",
                "Per joint, what its data shows: values near OFFSET replace it, values near zero are added",
            ),
            TranslationMode::Replace => {
                ("Replace", "Position channels replace OFFSET on every joint")
            }
            TranslationMode::Add => ("Add", "OFFSET + position channels on every joint"),
        };
        let selected = viewer.toggles.translation == mode;
        if ui
            .selectable_label(selected, label)
            .on_hover_text(hover)
            .clicked()
            && !selected
        {
            viewer.set_translation_mode(mode);
        }
    }
}

/// Follow root: shows whether the camera follows now; a click makes that the user's choice,
/// remembered, and "auto" hands it back to the rule (on when the motion travels further than
/// the figure is tall).
fn follow_toggle(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let mut on = viewer.follows_root();
    let hint = match viewer.toggles.follow_override {
        None => "Automatic: on when the motion travels further than the figure is tall",
        Some(_) => "Set by you, remembered; right-click for automatic",
    };
    let label = match viewer.toggles.follow_override {
        None => "Follow root (auto)",
        Some(_) => "Follow root",
    };
    let response = ui.checkbox(&mut on, label).on_hover_text(hint);
    if response.changed() {
        viewer.toggles.follow_override = Some(on);
        viewer.views.follow_paused = false;
    }
    response.context_menu(|ui| {
        if ui.button("Automatic").clicked() {
            viewer.toggles.follow_override = None;
            viewer.views.follow_paused = false;
            ui.close();
        }
    });
}
