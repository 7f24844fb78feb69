//! The glitch finder in the viewer: `analysis::lint` on every file shown, its findings as a
//! list in the side panel (a click jumps to the frame and selects the joint) and as marks on
//! the timeline, and its thresholds to tune. The same findings `kinema lint` prints.

use egui::{Color32, RichText};

use crate::analysis::lint::{Finding, FindingKind, Thresholds};
use crate::viewer::Viewer;

/// Error-class findings (pops, non-finite values) and warnings (the rest), as the timeline
/// and the list colour them.
pub const ERROR_COLOR: Color32 = Color32::from_rgb(255, 95, 80);
pub const WARNING_COLOR: Color32 = Color32::from_rgb(240, 190, 70);

/// Rows the list shows per file before it scrolls.
const LIST_HEIGHT: f32 = 180.0;

fn color(kind: FindingKind) -> Color32 {
    if kind.is_error() {
        ERROR_COLOR
    } else {
        WARNING_COLOR
    }
}

/// The side panel's section: per file, a count and the list; the thresholds below.
pub fn section(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let mut jump: Option<(usize, Finding)> = None;
    let mut fix: Option<(usize, Vec<Finding>)> = None;
    let mut history = None;
    let mut save_as = None;
    let characters = &viewer.documents.stage.characters;
    let edits = &viewer.documents.edits;
    let all = viewer.panels.glitches.findings(characters);
    egui::CollapsingHeader::new(RichText::new("Glitches").heading())
        .id_salt("glitches")
        .default_open(true)
        .show(ui, |ui| {
            history = undo_redo(ui, edits);
            for (index, (character, findings)) in characters.iter().zip(all).enumerate() {
                let Some(findings) = findings else { continue };
                let errors = findings.iter().filter(|f| f.kind.is_error()).count();
                let summary = match (errors, findings.len() - errors) {
                    (0, 0) => "nothing found".to_owned(),
                    (e, w) => format!("{e} errors, {w} warnings"),
                };
                if characters.len() > 1 {
                    ui.label(RichText::new(character.name()).strong());
                }
                ui.horizontal(|ui| {
                    ui.label(summary);
                    if edits.edited(index)
                        && ui
                            .small_button("Save as…")
                            .on_hover_text("Write the fixed motion to a new file")
                            .clicked()
                    {
                        save_as = Some(index);
                    }
                });
                if let Some(kind) = fix_all_buttons(ui, findings) {
                    let of_kind = findings
                        .iter()
                        .filter(|f| f.kind == kind)
                        .cloned()
                        .collect();
                    fix = Some((index, of_kind));
                }
                egui::ScrollArea::vertical()
                    .id_salt(("glitch list", index))
                    .max_height(LIST_HEIGHT)
                    .show_rows(ui, 18.0, findings.len(), |ui, rows| {
                        for finding in &findings[rows] {
                            let text = format!(
                                "{} · {:.2} s · {} · {}",
                                finding.frame,
                                finding.time,
                                finding.joint,
                                finding.kind.name()
                            );
                            ui.horizontal(|ui| {
                                let row = ui
                                    .selectable_label(
                                        false,
                                        RichText::new(text).color(color(finding.kind)),
                                    )
                                    .on_hover_text(&finding.detail);
                                if row.clicked() {
                                    jump = Some((index, finding.clone()));
                                }
                                if crate::edit::fixable(finding.kind)
                                    && ui
                                        .small_button("Fix")
                                        .on_hover_text(fix_hint(finding.kind))
                                        .clicked()
                                {
                                    fix = Some((index, vec![finding.clone()]));
                                }
                            });
                        }
                    });
            }
        });
    if let Some((character, finding)) = jump {
        go_to(viewer, character, &finding);
    }
    if let Some((character, findings)) = fix {
        viewer.fix_findings(character, &findings);
    }
    match history {
        Some(History::Undo) => viewer.undo(),
        Some(History::Redo) => viewer.redo(),
        None => {}
    }
    if let Some(index) = save_as {
        viewer
            .documents
            .edits
            .open_save_as(index, &viewer.documents.stage.characters[index].file);
    }
    thresholds(ui, viewer);
}

enum History {
    Undo,
    Redo,
}

/// Undo and Redo, shown once there is an edit.
fn undo_redo(
    ui: &mut egui::Ui,
    edits: &crate::viewer::documents::edits::EditHistory,
) -> Option<History> {
    let (undo, redo) = (edits.can_undo(), edits.can_redo());
    if undo.is_none() && redo.is_none() {
        return None;
    }
    let mut chosen = None;
    ui.horizontal(|ui| {
        let button = ui
            .add_enabled(undo.is_some(), egui::Button::new("Undo"))
            .on_hover_text(format!("Ctrl+Z: {}", undo.unwrap_or("nothing to undo")));
        if button.clicked() {
            chosen = Some(History::Undo);
        }
        let button = ui
            .add_enabled(redo.is_some(), egui::Button::new("Redo"))
            .on_hover_text(format!(
                "Ctrl+Shift+Z: {}",
                redo.unwrap_or("nothing to redo")
            ));
        if button.clicked() {
            chosen = Some(History::Redo);
        }
    });
    chosen
}

/// "Fix all N …" for each kind with a fix that has more than one finding; the kind clicked.
fn fix_all_buttons(ui: &mut egui::Ui, findings: &[Finding]) -> Option<FindingKind> {
    let counts: Vec<(FindingKind, usize)> = FindingKind::ALL
        .into_iter()
        .filter(|&kind| crate::edit::fixable(kind))
        .map(|kind| (kind, findings.iter().filter(|f| f.kind == kind).count()))
        .filter(|&(_, count)| count > 1)
        .collect();
    if counts.is_empty() {
        return None;
    }
    let mut clicked = None;
    ui.horizontal_wrapped(|ui| {
        for (kind, count) in counts {
            let button = ui
                .small_button(format!("Fix all {count} ({})", kind.name()))
                .on_hover_text(fix_hint(kind));
            if button.clicked() {
                clicked = Some(kind);
            }
        }
    });
    clicked
}

fn fix_hint(kind: FindingKind) -> &'static str {
    match kind {
        FindingKind::RotationPop | FindingKind::RootPop => {
            "Bridge the frames from the pop to its return (if it returns within 4 frames)"
        }
        FindingKind::Frozen => "Bridge the frozen run from the good frames on either side",
        _ => "Bridge the values written as NaN or inf",
    }
}

/// Shows a finding: its frame, paused, with its joint selected (so the curves show it).
pub fn go_to(viewer: &mut Viewer, character: usize, finding: &Finding) {
    viewer.playback.clock.playing = false;
    viewer.playback.clock.seek(finding.time);
    // Findings name rig points: a joint, or an End Site (`LeftToe_End`), whose joint is its
    // parent (End Sites have no channels to plot).
    let joint = viewer
        .documents
        .stage
        .characters
        .get(character)
        .and_then(|c| {
            let rig = c.evaluator.rig();
            let point = rig.point_names().iter().position(|n| *n == finding.joint)?;
            if point < rig.joint_count() {
                Some(point)
            } else {
                rig.parent(point)
            }
        });
    if let Some(joint) = joint {
        viewer.documents.selected = Some((character, joint));
    }
}

fn thresholds(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let t = &mut viewer.panels.glitches.thresholds;
    let before = *t;
    // Findings follow a threshold when it is let go (or typed), not on every step of a
    // drag: each change lints every file again.
    let mut settled = true;
    egui::CollapsingHeader::new("Thresholds")
        .id_salt("glitch thresholds")
        .show(ui, |ui| {
            egui::Grid::new("thresholds").num_columns(2).show(ui, |ui| {
                let mut row = |ui: &mut egui::Ui,
                               label: &str,
                               hover: &str,
                               value: &mut f32,
                               range,
                               suffix: &str| {
                    ui.label(label).on_hover_text(hover);
                    let drag = ui.add(
                        egui::DragValue::new(value)
                            .range(range)
                            .speed(0.01)
                            .max_decimals(3)
                            .suffix(suffix),
                    );
                    settled &= !drag.dragged();
                    ui.end_row();
                };
                row(
                    ui,
                    "Pop: turn",
                    "A rotation pop turns at least this far in one frame",
                    &mut t.pop_degrees,
                    1.0..=360.0,
                    "°",
                );
                row(
                    ui,
                    "Pop: × neighbours",
                    "…and this many times the median turn around it (also for root pops)",
                    &mut t.pop_ratio,
                    1.0..=100.0,
                    "×",
                );
                row(
                    ui,
                    "Root pop",
                    "A root pop moves at least this fraction of the figure's height in one frame",
                    &mut t.root_pop_height_fraction,
                    0.001..=1.0,
                    " × height",
                );
                row(
                    ui,
                    "Foot contact",
                    "A foot is on the floor below this fraction of the height",
                    &mut t.contact_height_fraction,
                    0.001..=0.5,
                    " × height",
                );
                row(
                    ui,
                    "Sliding",
                    "A foot in contact slides faster than this fraction of the height per second",
                    &mut t.sliding_height_per_second,
                    0.01..=5.0,
                    " × height/s",
                );
                row(
                    ui,
                    "Below floor",
                    "The lowest point is this fraction of the height under the floor",
                    &mut t.below_floor_fraction,
                    0.001..=1.0,
                    " × height",
                );
                row(
                    ui,
                    "Bone length",
                    "A bone's length changes by more than this fraction",
                    &mut t.bone_length_fraction,
                    0.001..=1.0,
                    " × length",
                );
                ui.label("Frozen run").on_hover_text(
                    "Identical rows for at least this long while the figure moves just \
                         before and after (at the clip's ends, 0.25 s or more)",
                );
                settled &= !ui
                    .add(
                        egui::DragValue::new(&mut t.frozen_seconds)
                            .range(0.01..=10.0)
                            .speed(0.01)
                            .suffix(" s"),
                    )
                    .dragged();
                ui.end_row();
            });
            if ui.button("Defaults").clicked() {
                *t = Thresholds::default();
            }
        });
    let panel = &mut viewer.panels.glitches;
    panel.thresholds_changed |= panel.thresholds != before;
    if panel.thresholds_changed && settled {
        panel.thresholds_changed = false;
        panel.invalidate();
    }
}
