//! Compare, applied: the comparison computed when what is compared changes, and its overlay,
//! heat and offset put on the stage.

use crate::analysis::compare::{Comparison, compare};
use crate::stage::heat_color;
use crate::viewer::Viewer;
use crate::viewer::panels::compare_panel::{CompareLayout, Key};
use crate::viewer::panels::curve_data::{Curve, CurveGroup};

/// Computes the comparison if what is compared changed, and applies overlay and heat to the
/// stage. Runs every frame before the stage is built (cheap when nothing changed).
pub fn update(viewer: &mut Viewer) {
    let count = viewer.documents.stage.characters.len();
    let panel = &mut viewer.panels.compare;
    if !panel.enabled || count < 2 {
        if panel.applied.is_some() {
            panel.invalidate();
            viewer.documents.stage.set_overlay(None);
            for character in &mut viewer.documents.stage.characters {
                character.joint_colors = None;
                character.time_offset = 0.0;
            }
        }
        return;
    }
    panel.reference = panel.reference.min(count - 1);
    panel.other = panel.other.min(count - 1);
    if panel.reference == panel.other {
        panel.other = (panel.reference + 1) % count;
    }
    let key = Key {
        reference: panel.reference,
        other: panel.other,
        align: panel.align,
        offset: panel.offset,
        translation: viewer.toggles.translation,
    };
    if panel.computed.as_ref().is_none_or(|(k, _)| *k != key) {
        let a = &viewer.documents.stage.characters[key.reference];
        let b = &viewer.documents.stage.characters[key.other];
        let result = compare(&a.evaluator, &b.evaluator, a.up, key.align, key.offset)
            .map_err(|e| e.to_string());
        panel.curve = result.as_ref().ok().map(|c| {
            let mut values = vec![f32::NAN; a.evaluator.frame_count().max(1)];
            for &(frame, _, error) in &c.per_frame {
                values[frame] = error;
            }
            Curve::new("MPJPE".into(), CurveGroup::Position, 3, values)
        });
        panel.heat_colors = result
            .as_ref()
            .ok()
            .map(|result| heat_colors(result, b.evaluator.rig().joint_count(), b.colors.joint));
        panel.computed = Some((key, result));
    }
    // The stage changes only when what is shown changes, not every frame.
    let shown = (key, panel.layout, panel.heat);
    if panel.applied == Some(shown) {
        return;
    }
    panel.applied = Some(shown);
    let overlay = (panel.layout == CompareLayout::Overlay).then_some((key.reference, key.other));
    viewer.documents.stage.set_overlay(overlay);
    let heat = panel.heat.then(|| panel.heat_colors.clone()).flatten();
    for (index, character) in viewer.documents.stage.characters.iter_mut().enumerate() {
        let is_b = index == key.other;
        character.joint_colors = if is_b { heat.clone() } else { None };
        // B is drawn at its own time as compared: A's time − offset.
        character.time_offset = if is_b { key.offset } else { 0.0 };
    }
}

/// B's joints by their mean error, from cold (none) to hot (the worst joint); joints with no
/// match keep `unmatched`.
fn heat_colors(result: &Comparison, joints: usize, unmatched: [u8; 4]) -> Vec<[u8; 4]> {
    let worst = result.per_joint.iter().copied().fold(0.0f32, f32::max);
    let mut colors = vec![unmatched; joints];
    for ((_, b, _), &error) in result.matched.iter().zip(&result.per_joint) {
        if let Some(color) = colors.get_mut(*b) {
            *color = heat_color(if worst > 0.0 { error / worst } else { 0.0 });
        }
    }
    colors
}

impl Viewer {
    /// `update` for the frame.
    pub(super) fn update_comparison(&mut self) {
        update(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_runs_from_cold_to_the_worst_joint_and_leaves_unmatched_ones() {
        let result = Comparison {
            matched: vec![(0, 2, "a".into()), (1, 0, "b".into())],
            unmatched_a: vec![],
            unmatched_b: vec!["c".into()],
            per_frame: vec![(0, 0.0, 1.0)],
            per_joint: vec![0.0, 4.0],
            mean: 2.0,
            max: 2.0,
        };
        let grey = [9, 9, 9, 255];
        let colors = heat_colors(&result, 3, grey);
        assert_eq!(colors[1], grey, "unmatched keeps its colour");
        assert_eq!(colors[2], heat_color(0.0));
        assert_eq!(colors[0], heat_color(1.0));
        assert_ne!(heat_color(0.0), heat_color(1.0));
    }
}
