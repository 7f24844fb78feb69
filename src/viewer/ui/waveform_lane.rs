//! The sound's lane under the timeline: its waveform, where the playhead is, its offset and
//! mute.

use crate::viewer::Viewer;
use crate::viewer::playback::waveform::Columns;
use egui::{Color32, Sense};

/// The lane's height, in points.
pub const LANE_HEIGHT: f32 = 28.0;

/// The lane, under a slider whose values lie along `rail` (x, in points): nothing when the
/// motion shown has no sound.
pub(super) fn lane(ui: &mut egui::Ui, viewer: &mut Viewer, rail: std::ops::RangeInclusive<f32>) {
    let Some(track) = viewer.playback.sound.track.clone() else {
        if viewer.playback.sound.decoding() {
            ui.label("Reading the sound…");
        }
        return;
    };
    ui.horizontal(|ui| {
        let left = ui.cursor().left();
        ui.add_space((*rail.start() - left).max(0.0));
        let width = (*rail.end() - *rail.start()).max(1.0);
        let (rect, response) =
            ui.allocate_exact_size(egui::vec2(width, LANE_HEIGHT), Sense::click_and_drag());
        let response = response.on_hover_text("The sound: click or drag to seek");
        let clock = &mut viewer.playback.clock;
        let duration = clock.duration().max(1e-9);
        if (response.clicked() || response.dragged())
            && let Some(pointer) = response.interact_pointer_pos()
        {
            clock.playing &= !response.dragged();
            clock.seek(f64::from((pointer.x - rect.left()) / width) * duration);
        }
        let offset = viewer.playback.sound.offset_ms / 1000.0;
        let rate = f64::from(track.rate);
        // One column per physical pixel, as the curves are drawn.
        let columns = (rect.width() * ui.ctx().pixels_per_point())
            .round()
            .max(1.0) as usize;
        let start = offset * rate;
        let end = (duration + offset) * rate;
        let key = (columns, start.to_bits(), end.to_bits());
        let cache = &mut viewer.playback.sound.waveform;
        if cache.as_ref().is_none_or(|c| c.key != key) {
            let values = track.peaks.columns(start, end, columns);
            *cache = Some(Columns { key, values });
        }
        let values = cache.as_ref().map_or(&[][..], |c| &c.values[..]);
        let visuals = ui.visuals();
        let color = if viewer.playback.sound.muted {
            visuals.weak_text_color()
        } else {
            visuals.selection.bg_fill
        };
        ui.painter()
            .rect_filled(rect, 2.0, visuals.extreme_bg_color);
        ui.painter().add(columns_mesh(rect, values, color));
        let x = egui::lerp(rect.x_range(), (clock.time() / duration) as f32);
        ui.painter().vline(
            x,
            rect.y_range(),
            egui::Stroke::new(1.5, visuals.strong_text_color()),
        );
        controls(ui, viewer, &track);
    });
}

/// Mute, the offset and the sound's name, right of the lane.
fn controls(ui: &mut egui::Ui, viewer: &mut Viewer, track: &crate::sound::Sound) {
    let sound = &mut viewer.playback.sound;
    let mut muted = sound.muted;
    if ui
        .checkbox(&mut muted, "Mute")
        .on_hover_text("M. Sound plays at 1×; at other speeds it is muted.")
        .changed()
    {
        sound.toggle_mute();
    }
    let mut offset = sound.offset_ms;
    if ui
        .add(
            egui::DragValue::new(&mut offset)
                .range(-crate::sound::MAX_OFFSET_MS..=crate::sound::MAX_OFFSET_MS)
                .speed(1.0)
                .suffix(" ms")
                .max_decimals(0),
        )
        .on_hover_text(
            "Sound offset: where the motion's first frame is in the sound (kept for this file)",
        )
        .changed()
    {
        sound.set_offset_ms(offset.round());
    }
    ui.label(track.name())
        .on_hover_text(track.path.display().to_string());
}

/// One quad per column, from its lowest to its highest value (at least a pixel tall).
fn columns_mesh(rect: egui::Rect, values: &[(f32, f32)], color: Color32) -> egui::Shape {
    let mut mesh = egui::Mesh::default();
    let middle = rect.center().y;
    let half = rect.height() / 2.0 - 1.0;
    let step = rect.width() / values.len().max(1) as f32;
    for (i, &(low, high)) in values.iter().enumerate() {
        let x = rect.left() + i as f32 * step;
        let top = middle - high.max(low) * half;
        let bottom = (middle - low * half).max(top + 1.0);
        let quad = egui::Rect::from_min_max(egui::pos2(x, top), egui::pos2(x + step, bottom));
        mesh.add_colored_rect(quad, color);
    }
    egui::Shape::mesh(mesh)
}
