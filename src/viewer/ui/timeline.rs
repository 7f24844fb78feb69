//! The timeline along the bottom: transport buttons, the scrub slider with its glitch marks
//! and A–B loop range, frame and time, speed, loop and snap.

use egui::Color32;

use crate::playback::{MAX_SPEED, MIN_SPEED};
use crate::pose::Sampling;
use crate::viewer::{Shown, Viewer};

pub(in crate::viewer) fn timeline(ui: &mut egui::Ui, viewer: &mut Viewer) {
    // The glitch finder is for clips opened on their own, not thousands of tiles.
    let marks = if viewer.shown() == Shown::LibraryGrid {
        Vec::new()
    } else {
        viewer.glitch_marks().to_vec()
    };
    let clock = &mut viewer.playback.clock;
    let rail = ui.horizontal(|ui| {
        if ui.button("Start").on_hover_text("Home").clicked() {
            clock.to_start();
        }
        if ui
            .button("Back")
            .on_hover_text("One frame back (Left arrow)")
            .clicked()
        {
            clock.step(false);
        }
        let play_label = if clock.playing { "Pause" } else { "Play" };
        if ui.button(play_label).on_hover_text("Space").clicked() {
            clock.toggle_play();
        }
        if ui
            .button("Forward")
            .on_hover_text("One frame forward (Right arrow)")
            .clicked()
        {
            clock.step(true);
        }
        if ui.button("End").on_hover_text("End").clicked() {
            clock.to_end();
        }
        ui.separator();
        let last = clock.frame_count().saturating_sub(1);
        let mut frame = clock.frame();
        let slider = egui::Slider::new(&mut frame, 0..=last)
            .text("frame")
            .show_value(false);
        ui.spacing_mut().slider_width = (ui.available_width() - 470.0).max(120.0);
        let slider = ui.add(slider);
        if slider.changed() {
            clock.playing = false;
            clock.seek_frame(frame);
        }
        let rail = slider_rail(&slider);
        let to_x =
            |seconds: f64| egui::lerp(rail.clone(), (seconds / clock.duration().max(1e-9)) as f32);
        if let Some((a, b)) = clock.range() {
            let band = egui::Rect::from_x_y_ranges(to_x(a)..=to_x(b), slider.rect.y_range());
            ui.painter().rect_filled(
                band,
                2.0,
                Color32::from_rgba_unmultiplied(120, 160, 255, 60),
            );
        }
        glitch_marks(ui, &slider.rect, &marks, &to_x);
        ui.label(format!("{} / {}", clock.frame(), last));
        loop_range_buttons(ui, clock);
        ui.label(format!("{:.2} s / {:.2} s", clock.time(), clock.duration()));
        ui.separator();
        let mut speed = clock.speed();
        if ui
            .add(
                egui::DragValue::new(&mut speed)
                    .range(MIN_SPEED..=MAX_SPEED)
                    .speed(0.01)
                    .suffix("×")
                    .max_decimals(2),
            )
            .on_hover_text("Speed ([ and ])")
            .changed()
        {
            clock.set_speed(speed);
        }
        ui.checkbox(&mut clock.looping, "Loop").on_hover_text("L");
        let mut nearest = clock.sampling == Sampling::Nearest;
        if ui
            .checkbox(&mut nearest, "Snap")
            .on_hover_text("Show the nearest frame instead of interpolating")
            .changed()
        {
            clock.sampling = if nearest {
                Sampling::Nearest
            } else {
                Sampling::Interpolate
            };
        }
        rail
    });
    super::waveform_lane::lane(ui, viewer, rail.inner);
}

/// Where a slider's values lie along x: egui insets the rail by the handle's radius.
fn slider_rail(slider: &egui::Response) -> std::ops::RangeInclusive<f32> {
    let inset = slider.rect.height() / 2.5;
    slider.rect.left() + inset..=slider.rect.right() - inset
}

/// A tick under the slider at each finding of the glitch finder, red for errors.
fn glitch_marks(
    ui: &egui::Ui,
    rect: &egui::Rect,
    marks: &[(f64, bool)],
    to_x: &impl Fn(f64) -> f32,
) {
    let painter = ui.painter();
    let mut last: Option<(f32, bool)> = None;
    for &(time, error) in marks {
        let x = to_x(time).round();
        // One tick per pixel is all that shows.
        if last == Some((x, error)) {
            continue;
        }
        last = Some((x, error));
        let color = if error {
            super::glitches::ERROR_COLOR
        } else {
            super::glitches::WARNING_COLOR
        };
        painter.line_segment(
            [
                egui::pos2(x, rect.bottom() - 5.0),
                egui::pos2(x, rect.bottom()),
            ],
            egui::Stroke::new(2.0, color),
        );
    }
}

/// A / B set the loop's ends at the current time; the label shows the loop and clears it.
fn loop_range_buttons(ui: &mut egui::Ui, clock: &mut crate::playback::Clock) {
    if ui
        .small_button("A")
        .on_hover_text("A–B loop starts here (A)")
        .clicked()
    {
        clock.set_range_end_here(true);
    }
    if ui
        .small_button("B")
        .on_hover_text("A–B loop ends here (B)")
        .clicked()
    {
        clock.set_range_end_here(false);
    }
    if let Some((a, b)) = clock.range()
        && ui
            .small_button(format!("{a:.2}–{b:.2} s ×"))
            .on_hover_text("Clear the A–B loop (X)")
            .clicked()
    {
        clock.clear_range();
    }
}
