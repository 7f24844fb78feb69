//! What one frame shows of a stage, as a value the caller keeps (the window, a headless
//! renderer) and hands to `draw_data`: the figures `Stage::build` and its kin made (instance
//! lists, bodies, contact shadows, split between two threads), the ghosts and trails around
//! them, and copy 0's points of each character (what the viewer labels, picks and follows).
//! The stage itself holds no frame; kept from frame to frame, these buffers only grow.

use glam::Vec3;

use super::trails::TrailBuilder;
use super::{CharacterParts, Stage, ThreadOutput};
use crate::analysis::Bounds;
use crate::render::{BodyDraw, BodyWorlds, ContactShadow, LineVertex, MeshInstance};

pub struct Figures {
    /// The stage (`Stage::id`) these were built from: a frame of another starts afresh.
    stage: Option<u64>,
    /// Two halves of the crowd, built on two threads; drawn in order, as if one list.
    pub(super) per_thread: [ThreadOutput; 2],
    /// The translucent poses of a strobe or an onion skin, and the ghost of a fix.
    pub(super) ghosts: ThreadOutput,
    /// Where ghosts are built before they are faded into `ghosts` (`skeletons_only`).
    pub(super) ghost_scratch: ThreadOutput,
    /// The trails of the last build, and the samples they are kept from.
    pub(super) trails: TrailBuilder,
    /// The first figure the second thread built in the last build, and the copies then.
    pub(super) split: usize,
    pub(super) copies: usize,
    /// The smallest and largest shift of the poses of the last build (a strobe's sideways
    /// steps; zero otherwise), for fitting the shadow map around all of them.
    pub(super) shift_range: (Vec3, Vec3),
}

impl Default for Figures {
    fn default() -> Figures {
        Figures {
            stage: None,
            per_thread: Default::default(),
            ghosts: ThreadOutput::default(),
            ghost_scratch: ThreadOutput {
                skeletons_only: true,
                ..ThreadOutput::default()
            },
            trails: TrailBuilder::default(),
            split: 0,
            copies: 1,
            shift_range: (Vec3::ZERO, Vec3::ZERO),
        }
    }
}

impl Figures {
    /// Starts afresh for a frame of a stage not built into these before: the poses kept
    /// per character (sized for another skeleton) and the trails' samples are another
    /// stage's.
    pub(super) fn adopt(&mut self, stage: &Stage) {
        if self.stage != Some(stage.id()) {
            *self = Figures {
                stage: Some(stage.id()),
                ..Figures::default()
            };
        }
    }

    /// The instances built by the last `build`, in draw order (one slice per thread).
    pub fn bones(&self) -> [&[MeshInstance]; 2] {
        [&self.per_thread[0].bones, &self.per_thread[1].bones]
    }

    pub fn joints(&self) -> [&[MeshInstance]; 2] {
        [&self.per_thread[0].joints, &self.per_thread[1].joints]
    }

    /// The instances of `character` alone (a view of one of several files).
    pub fn character_parts<'a>(&'a self, stage: &'a Stage, character: usize) -> CharacterParts<'a> {
        let mut parts = CharacterParts {
            bones: Vec::new(),
            joints: Vec::new(),
            shadows: Vec::new(),
            bodies: Vec::new(),
        };
        for output in &self.per_thread {
            let starts = &output.figure_starts;
            let Some(first) = starts.iter().position(|s| s.character == character) else {
                continue;
            };
            let last = starts[first..]
                .iter()
                .position(|s| s.character != character)
                .map_or(starts.len(), |n| first + n);
            let end = starts.get(last);
            let (from, to) = (starts[first], end);
            parts
                .bones
                .push(&output.bones[from.bones..to.map_or(output.bones.len(), |e| e.bones)]);
            parts
                .joints
                .push(&output.joints[from.joints..to.map_or(output.joints.len(), |e| e.joints)]);
            parts.shadows.push(
                &output.shadows[from.shadows..to.map_or(output.shadows.len(), |e| e.shadows)],
            );
            let bodies = from.bodies..to.map_or(output.bodies.len(), |e| e.bodies);
            parts.bodies.extend(body_draws(stage, output, bodies));
        }
        parts
    }

    /// The bodies the last build drew (every copy of every character drawn as one).
    pub fn bodies<'a>(&'a self, stage: &'a Stage) -> Vec<BodyDraw<'a>> {
        (self.per_thread.iter())
            .flat_map(|output| body_draws(stage, output, 0..output.bodies.len()))
            .collect()
    }

    pub fn shadows(&self) -> [&[ContactShadow]; 3] {
        [
            &self.ghosts.shadows,
            &self.per_thread[0].shadows,
            &self.per_thread[1].shadows,
        ]
    }

    /// The translucent poses of a strobe (oldest first) or an onion skin (farthest first).
    pub fn ghost_bones(&self) -> &[MeshInstance] {
        &self.ghosts.bones
    }

    pub fn ghost_joints(&self) -> &[MeshInstance] {
        &self.ghosts.joints
    }

    /// The trails of the last build: line segments, vertices in pairs.
    pub fn lines(&self) -> &[LineVertex] {
        self.trails.lines()
    }

    /// Frames the last build evaluated for its trails (the rest were kept from before).
    pub fn trail_frames_evaluated(&self) -> usize {
        self.trails.evaluated()
    }

    /// A box around everything the stage can show over all frames, shifted as the poses of
    /// the last build were: what the shadow map must cover.
    pub fn shadow_bounds(&self, stage: &Stage, copies: usize) -> Bounds {
        let bounds = stage.bounds(copies);
        Bounds {
            min: bounds.min + self.shift_range.0,
            max: bounds.max + self.shift_range.1,
        }
    }

    /// Forgets the figures of the last build, so that a frame drawn from the GPU's figures
    /// (`GpuStage`) draws no CPU ones beside them.
    pub fn clear(&mut self) {
        for output in &mut self.per_thread {
            output.clear_figures();
            output.first_copy_positions.clear();
        }
        self.clear_ghosts();
        self.trails.clear();
        self.shift_range = (Vec3::ZERO, Vec3::ZERO);
    }

    /// Joint instances built by the last `build` (every copy of every character).
    pub fn joint_instance_count(&self) -> usize {
        self.per_thread.iter().map(|w| w.joints.len()).sum()
    }

    /// Bone instances built by the last `build`.
    pub fn bone_instance_count(&self) -> usize {
        self.per_thread.iter().map(|w| w.bones.len()).sum()
    }

    /// Display-space positions of every point (joints, then End Sites) of copy 0 of
    /// `character` as the last `build` drew it; empty before the first build.
    pub fn shown_positions(&self, character: usize) -> &[Vec3] {
        shown_in(&self.per_thread, self.copies, self.split, character)
    }

    /// Forgets the ghosts (a strobe's, an onion skin's, a fix's).
    pub(super) fn clear_ghosts(&mut self) {
        self.ghosts.bones.clear();
        self.ghosts.joints.clear();
        self.ghosts.shadows.clear();
    }
}

fn body_draws<'a>(
    stage: &'a Stage,
    output: &'a ThreadOutput,
    range: std::ops::Range<usize>,
) -> impl Iterator<Item = BodyDraw<'a>> + 'a {
    range.map(move |index| {
        let figure = output.bodies[index];
        let end =
            (output.bodies.get(index + 1)).map_or(output.worlds.len(), |next| next.first_world);
        let worlds = BodyWorlds::Listed(&output.worlds[figure.first_world..end]);
        (stage.characters[figure.character].body()).draw(figure.display, worlds, figure.color)
    })
}

/// `Figures::shown_positions` from the fields it reads (the trails read them while their own
/// field is being written).
pub(super) fn shown_in(
    per_thread: &[ThreadOutput; 2],
    copies: usize,
    split: usize,
    character: usize,
) -> &[Vec3] {
    let figure = character * copies;
    let output = &per_thread[usize::from(figure >= split)];
    output
        .first_copy_positions
        .get(character)
        .map_or(&[], Vec::as_slice)
}
