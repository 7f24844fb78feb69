//! The Save as window for a fixed motion.

use crate::viewer::Viewer;
use std::path::PathBuf;

/// The Save as… window, while open: the path, Overwrite, Save and Cancel.
pub fn save_as_window(ctx: &egui::Context, viewer: &mut Viewer) {
    let Some(mut dialog) = viewer.documents.edits.save_as.take() else {
        return;
    };
    let mut open = true;
    let (mut save, mut cancel) = (false, false);
    egui::Window::new("Save as")
        .open(&mut open)
        .collapsible(false)
        .resizable(false)
        .show(ctx, |ui| {
            ui.label("The fixed motion, through the writer, to:");
            ui.add(egui::TextEdit::singleline(&mut dialog.path).desired_width(360.0));
            ui.checkbox(
                &mut dialog.overwrite,
                "Overwrite if it exists (even the original)",
            );
            if let Some(error) = &dialog.error {
                ui.colored_label(egui::Color32::from_rgb(255, 120, 100), error);
            }
            ui.horizontal(|ui| {
                save = ui.button("Save").clicked();
                cancel = ui.button("Cancel").clicked();
            });
        });
    if save {
        let path = PathBuf::from(dialog.path.trim());
        match viewer.save_motion(dialog.character, &path, dialog.overwrite) {
            Ok(()) => return,
            Err(error) => dialog.error = Some(error),
        }
    }
    if open && !cancel {
        viewer.documents.edits.save_as = Some(dialog);
    }
}
