//! `kinema fix`: what lint finds, repaired. The safe fixes (Euler continuity, frozen runs and
//! NaN bridged, spikes taken out) touch only the frames and joints at fault; the placing ones
//! (on the spot, on the floor, facing a way) move the roots. The result goes through the
//! writer, is parsed back and is checked by FK before it is handed over: frames no fix touched
//! keep their values (the same f32), Euler continuity leaves every position where it was, and
//! each placing fix is measured on the figure it made.

mod foot_lock;
mod lift;
mod place;
mod repair;

use std::ops::RangeInclusive;

use kinema_bvh::{Bvh, EndSite, Joint, Motion, Skeleton};

use crate::analysis::lint::{Finding, FindingKind, Thresholds, lint};
use crate::analysis::{UpAxis, stature};
use crate::pose::{Rig, RigError, TranslationMode};

/// Which fixes to apply. `FixOptions::default()` is the safe set: unroll, fill, despike.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FixOptions {
    pub unroll: bool,
    pub fill: bool,
    pub despike: bool,
    /// Planted feet pinned with two-bone IK.
    pub foot_lock: bool,
    /// Dips under the floor lifted out (lint's below-floor).
    pub lift: bool,
    /// Travel across the floor removed; with `keep_facing`, the turns kept.
    pub in_place: bool,
    pub keep_facing: bool,
    pub ground: bool,
    /// The first frame faces this horizontal axis.
    pub face: Option<UpAxis>,
}

impl Default for FixOptions {
    fn default() -> FixOptions {
        FixOptions {
            unroll: true,
            fill: true,
            despike: true,
            foot_lock: false,
            lift: false,
            in_place: false,
            keep_facing: false,
            ground: false,
            face: None,
        }
    }
}

impl FixOptions {
    /// Nothing at all: the start for naming fixes one by one.
    pub fn none() -> FixOptions {
        FixOptions {
            unroll: false,
            fill: false,
            despike: false,
            ..FixOptions::default()
        }
    }

    /// The rule of `kinema fix` and `Motion.fix`: with no fix named, the safe ones; naming
    /// any (a repair or a placing) applies only those named.
    pub fn or_safe_fixes(self) -> FixOptions {
        let named = self.unroll || self.fill || self.despike || self.lift;
        let placing = self.foot_lock || self.in_place || self.ground || self.face.is_some();
        if named || placing {
            self
        } else {
            FixOptions {
                keep_facing: self.keep_facing,
                ..FixOptions::default()
            }
        }
    }
}

/// One change a fix made: to `joint` (empty: every joint), over `frames`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Change {
    pub fix: &'static str,
    pub joint: String,
    pub frames: RangeInclusive<usize>,
    pub detail: String,
}

/// A checked fix: the new motion, its text as the writer wrote it, and what changed.
#[derive(Debug)]
pub struct Fixed {
    pub bvh: Bvh,
    pub text: String,
    pub changes: Vec<Change>,
}

#[derive(Debug, thiserror::Error)]
pub enum FixError {
    #[error("inconsistent skeleton: {0}")]
    Rig(#[from] RigError),
    #[error("face: {0}")]
    Face(String),
    #[error("foot-lock: {0}")]
    FootLock(String),
    #[error("lift: {0}")]
    Lift(String),
    #[error("the fixed file: {0}")]
    Model(#[from] kinema_bvh::ModelError),
    #[error("cannot write the fixed file: {0}")]
    Write(#[from] kinema_bvh::WriteError),
    #[error("the fixed file does not parse back (a bug): {0}")]
    Reparse(#[from] kinema_bvh::ParseError),
    #[error("the fixed file does not check out (a bug): {0}")]
    Check(String),
}

/// Applies `options` to `original` and checks the result.
pub fn fix(original: &Bvh, options: &FixOptions) -> Result<Fixed, FixError> {
    let rig = Rig::new(original.skeleton(), original.motion())?;
    let findings = lint(original, &rig, &Thresholds::default());
    fix_with(original, &rig, options, &findings)
}

/// Whether a finding of this kind has a fix: pops (when they return), frozen runs,
/// non-finite values, sliding feet (the foot lock, over the whole clip: a contact is only
/// found among the others) and dips below the floor (the lift). A bone-length change has
/// none: which length is right is not in the file.
pub fn fixable(kind: FindingKind) -> bool {
    matches!(
        kind,
        FindingKind::RotationPop
            | FindingKind::RootPop
            | FindingKind::Frozen
            | FindingKind::NonFinite
            | FindingKind::FootSliding
            | FindingKind::BelowFloor
    )
}

/// Repairs just `findings` (the viewer's Fix and "Fix all of this kind"), each with the fix
/// for its kind, checked as `fix` is.
pub fn fix_findings(original: &Bvh, findings: &[Finding]) -> Result<Fixed, FixError> {
    // The values the parser held for NaN are mended with any fix (`fill` mends them
    // wherever the warnings put them): the fixed motion is parsed back clean, and would no
    // longer say where they were.
    let held = original
        .warnings()
        .iter()
        .any(|w| matches!(w.kind(), kinema_bvh::WarningKind::NonFiniteValues { .. }));
    let kinds = |wanted: &[FindingKind]| findings.iter().any(|f| wanted.contains(&f.kind));
    let options = FixOptions {
        fill: held || kinds(&[FindingKind::Frozen, FindingKind::NonFinite]),
        despike: kinds(&[FindingKind::RotationPop, FindingKind::RootPop]),
        foot_lock: kinds(&[FindingKind::FootSliding]),
        lift: kinds(&[FindingKind::BelowFloor]),
        ..FixOptions::none()
    };
    let rig = Rig::new(original.skeleton(), original.motion())?;
    fix_with(original, &rig, &options, findings)
}

fn fix_with(
    original: &Bvh,
    rig: &Rig,
    options: &FixOptions,
    findings: &[Finding],
) -> Result<Fixed, FixError> {
    let motion = original.motion();
    let figure = stature(rig, motion, TranslationMode::Auto);
    let mut joints: Vec<Joint> = original.skeleton().joints().to_vec();
    let end_sites: Vec<EndSite> = original.skeleton().end_sites().to_vec();
    let width = motion.channel_count();
    // Frame by frame, so a skeleton without channels keeps its frame count.
    let mut rows: repair::Rows = (0..motion.frame_count())
        .map(|frame| motion.frame(frame).unwrap_or(&[]).to_vec())
        .collect();
    let mut changes = Vec::new();
    if options.fill {
        repair::fill(
            rig,
            &joints,
            &mut rows,
            findings,
            original.warnings(),
            &mut changes,
        );
    }
    if options.despike {
        repair::despike(
            rig,
            &joints,
            &mut rows,
            findings,
            figure.height,
            &mut changes,
        );
    }
    // After the repairs, so that bridged frames are unrolled with the rest.
    if options.unroll {
        repair::unroll(&joints, &mut rows, &mut changes);
    }
    // Before the foot lock, which pins the feet where the lift left them.
    if options.lift {
        let figure_up = (figure.up, figure.height);
        lift::lift(rig, &joints, &mut rows, figure_up, findings, &mut changes)?;
    }
    if options.foot_lock {
        foot_lock::foot_lock(
            rig,
            &joints,
            &mut rows,
            (figure.up, figure.height),
            motion.frame_time(),
            &mut changes,
        )
        .map_err(FixError::FootLock)?;
    }
    let repaired = rows.clone();
    if options.face.is_some() || options.in_place || options.ground {
        place_checked(
            rig,
            (&mut joints, &end_sites),
            &mut rows,
            (figure.up, figure.height),
            options,
            &mut changes,
        )?;
    }
    let values: Vec<f32> = rows.iter().flatten().copied().collect();
    let fixed = Bvh::new(
        Skeleton::new(joints, end_sites)?,
        Motion::new(motion.frame_time(), rows.len(), width, values)?,
    )?;
    let text = kinema_bvh::to_string(&fixed)?;
    let reparsed = kinema_bvh::parse(text.as_bytes())?;
    check_repairs(original, rig, &repaired, &changes, figure.height)?;
    Ok(Fixed {
        bvh: reparsed,
        text,
        changes,
    })
}

/// The placing fixes, each measured on the figure it made.
fn place_checked(
    rig: &Rig,
    (joints, end_sites): (&mut [Joint], &[EndSite]),
    rows: &mut repair::Rows,
    (up, height): (UpAxis, f32),
    options: &FixOptions,
    changes: &mut Vec<Change>,
) -> Result<(), FixError> {
    // The rig reads OFFSETs from the joints `ground` may move: measure with a fresh one.
    let measure = |joints: &[Joint], rows: &repair::Rows| -> Result<Rig, FixError> {
        let skeleton = Skeleton::new(joints.to_vec(), end_sites.to_vec())?;
        let width = skeleton.channel_count();
        let motion = Motion::new(
            1.0,
            rows.len(),
            width,
            rows.iter().flatten().copied().collect(),
        )?;
        Ok(Rig::new(&skeleton, &motion)?)
    };
    if let Some(toward) = options.face {
        place::face(rig, joints, rows, up, toward, changes)?;
        let facing = place::first_facing(&measure(joints, rows)?, rows, up);
        if facing.angle_between(toward.vector()).to_degrees() > 1.0 {
            return Err(FixError::Check(format!(
                "after --face the figure faces {facing}"
            )));
        }
    }
    if options.in_place {
        place::in_place(rig, joints, rows, up, options.keep_facing, changes);
        let placed = measure(joints, rows)?;
        let mut pose = placed.new_pose();
        // Each joint that carried the travel, flat on the floor, frame by frame.
        let carriers = crate::edit::convert::travelling_joints(joints);
        let mut carried = rows.iter().map(|row| {
            placed.evaluate_values(row, TranslationMode::Auto, &mut pose);
            carriers
                .iter()
                .map(|&joint| {
                    let mut at = pose.position(joint);
                    at[up.index()] = 0.0;
                    at
                })
                .collect::<Vec<_>>()
        });
        if let Some(first) = carried.next()
            && let Some(moved) = carried
                .flat_map(|now| {
                    now.iter()
                        .zip(&first)
                        .map(|(a, b)| a.distance(*b))
                        .collect::<Vec<_>>()
                })
                .find(|d| *d > 1e-3 * height)
        {
            return Err(FixError::Check(format!(
                "after --in-place the figure still travels {moved}"
            )));
        }
    }
    if options.ground {
        place::ground(rig, joints, rows, up, changes);
        let floor = place::floor_height(&measure(joints, rows)?, rows, up);
        if floor.abs() > 1e-3 * height {
            return Err(FixError::Check(format!(
                "after --ground the floor is at {floor}"
            )));
        }
    }
    Ok(())
}

/// Frames no repair touched keep their values exactly, and Euler continuity moved no point
/// further than 1e-4 of the figure's height.
fn check_repairs(
    original: &Bvh,
    rig: &Rig,
    repaired: &repair::Rows,
    changes: &[Change],
    height: f32,
) -> Result<(), FixError> {
    let motion = original.motion();
    let mut touched = vec![false; repaired.len()];
    for change in changes.iter().filter(|c| c.fix != "unroll") {
        for frame in change.frames.clone() {
            if let Some(slot) = touched.get_mut(frame) {
                *slot = true;
            }
        }
    }
    let unrolled: Vec<bool> = (0..repaired.len())
        .map(|frame| {
            changes
                .iter()
                .any(|c| c.fix == "unroll" && c.frames.contains(&frame))
        })
        .collect();
    let (mut before, mut after) = (rig.new_pose(), rig.new_pose());
    let tolerance = 1e-4 * height.max(1e-6);
    for (frame, row) in repaired.iter().enumerate() {
        if touched[frame] {
            continue;
        }
        let source = motion.frame(frame).unwrap_or(&[]);
        if !unrolled[frame] {
            if source != row.as_slice() {
                return Err(FixError::Check(format!(
                    "frame {frame} changed, though no fix touched it"
                )));
            }
            continue;
        }
        rig.evaluate_values(source, TranslationMode::Auto, &mut before);
        rig.evaluate_values(row, TranslationMode::Auto, &mut after);
        if let Some((point, error)) = before
            .positions()
            .zip(after.positions())
            .map(|(a, b)| a.distance(b))
            .enumerate()
            .find(|(_, error)| *error > tolerance)
        {
            return Err(FixError::Check(format!(
                "unrolling moved `{}` at frame {frame} by {error}",
                rig.point_names()[point]
            )));
        }
    }
    Ok(())
}
