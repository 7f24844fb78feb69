//! The glitch finder's state (`ui::glitches` draws it): its thresholds and each file's
//! findings, found once per file.

use crate::analysis::lint::{Finding, Thresholds, lint};

#[derive(Debug, Default)]
pub struct GlitchPanel {
    pub thresholds: Thresholds,
    /// Per character shown: its findings under `thresholds`, computed when first needed.
    pub(in crate::viewer) findings: Vec<Option<Vec<Finding>>>,
    /// The timeline's marks of those findings, sorted for drawing.
    pub(in crate::viewer) marks: Option<Vec<(f64, bool)>>,
    /// Thresholds moved since the findings were made (applied when a drag ends).
    pub(in crate::viewer) thresholds_changed: bool,
}

impl GlitchPanel {
    /// Forgets the findings (other files, or new thresholds).
    pub fn invalidate(&mut self) {
        self.findings.clear();
        self.marks = None;
    }

    /// The findings of every character, computing those not yet known.
    pub fn findings(
        &mut self,
        viewer_characters: &[crate::stage::Character],
    ) -> &[Option<Vec<Finding>>] {
        if self.findings.len() != viewer_characters.len() {
            self.findings.resize(viewer_characters.len(), None);
            self.marks = None;
        }
        for (slot, character) in self.findings.iter_mut().zip(viewer_characters) {
            if slot.is_none() {
                self.marks = None;
                *slot = Some(lint(
                    &character.file.bvh,
                    character.evaluator.rig(),
                    &self.thresholds,
                ));
            }
        }
        &self.findings
    }

    /// Where the timeline marks findings: (seconds, error-class), errors last so they are
    /// drawn on top.
    pub fn marks(&mut self, characters: &[crate::stage::Character]) -> &[(f64, bool)] {
        self.findings(characters);
        if self.marks.is_none() {
            let mut marks: Vec<(f64, bool)> = self
                .findings
                .iter()
                .flatten()
                .flatten()
                .map(|f| (f.time, f.kind.is_error()))
                .collect();
            marks.sort_by(|a, b| a.1.cmp(&b.1).then(a.0.total_cmp(&b.0)));
            self.marks = Some(marks);
        }
        self.marks.as_deref().unwrap_or_default()
    }
}
