//! Trim, resample, scale, reorient, rewrite the position channels in the other convention,
//! rename joints — then write through the writer and check, by parsing the result back, that
//! its joint positions equal the original's, transformed.
//!
//! How it works: the motion becomes rows of channel values for the output frames (a trimmed
//! range; resampled with the slerp and lerp of playback, rotations written back into each
//! joint's own channel order by `pose::euler`), then each edit rewrites rows and OFFSETs in
//! place. The check runs FK on both files at every output frame; only a result that passes
//! is returned.

use std::ops::Range;

use glam::{DQuat, DVec3};
use kinema_bvh::{Axis, Bvh, EndSite, Joint, Motion, Skeleton};

use super::miss::WorstMiss;
use crate::analysis::{Stature, Units, UpAxis, guess_up_axis, stature};
use crate::pose::{
    PoseEvaluator, Rig, RigError, Sampling, TranslationMode, TranslationRule, Wrap, euler,
};

/// How lengths change.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Lengths {
    #[default]
    Unchanged,
    /// Every length (OFFSETs, position channels) times this.
    Scale(f32),
    /// Into these units, from the units guessed from the figure's height.
    Units(Units),
}

/// What a conversion does; the default changes nothing (and still checks the round trip).
#[derive(Clone, Debug, Default)]
pub struct ConvertOptions {
    /// Source frames kept, 0-based, end excluded.
    pub trim: Option<Range<usize>>,
    /// Resample to this many frames per second.
    pub fps: Option<f64>,
    pub lengths: Lengths,
    /// Stand the figure with this axis up (from `source_up`).
    pub up: Option<UpAxis>,
    /// The input's units, for `Lengths::Units` (guessed from the figure's height when not
    /// given).
    pub source_units: Option<Units>,
    /// The input's up axis, for `up` (guessed from the pose when not given).
    pub source_up: Option<UpAxis>,
    /// Rewrite every joint's position channels to mean this (the source is read as `auto`).
    pub translation: Option<TranslationRule>,
    /// Joint renames, `(from, to)`, applied in order.
    pub renames: Vec<(String, String)>,
}

/// A checked conversion: the new motion, its BVH text as the writer wrote it, and the
/// translation mode it must be read with to mean what the original meant.
#[derive(Debug)]
pub struct Converted {
    pub bvh: Bvh,
    pub text: String,
    pub read_as: TranslationMode,
}

#[derive(Debug, thiserror::Error)]
pub enum ConvertError {
    #[error("inconsistent skeleton: {0}")]
    Rig(#[from] RigError),
    #[error("{0}")]
    Rename(String),
    #[error("trim {start}..{end}: the motion has {frames} frames (0 to {last})")]
    Trim {
        start: usize,
        end: usize,
        frames: usize,
        last: usize,
    },
    #[error("fps {0}: expected a rate above 0 and at most 10000")]
    Fps(f64),
    #[error("scale {0}: expected a positive number")]
    Scale(f32),
    #[error(
        "units: the file's units cannot be told from its figure ({0:.2} units tall); give its units or a scale instead"
    )]
    UnknownUnits(f32),
    #[error("units: `{0}` is not a unit to convert to (m, cm, mm or in)")]
    NotAUnit(&'static str),
    #[error("up: {0}")]
    Reorient(String),
    #[error("the converted file: {0}")]
    Model(#[from] kinema_bvh::ModelError),
    #[error("cannot write the converted file: {0}")]
    Write(#[from] kinema_bvh::WriteError),
    #[error("the converted file does not parse back (a bug): {0}")]
    Reparse(#[from] kinema_bvh::ParseError),
    #[error(
        "the converted file does not match: `{point}` at frame {frame} is {error} off (tolerance {tolerance})"
    )]
    Mismatch {
        point: String,
        frame: usize,
        error: f32,
        tolerance: f32,
    },
}

/// The edit a conversion makes to positions, for the check: `converted = up · scale · p`.
struct Transform {
    scale: f32,
    up: DQuat,
}

/// Applies `options` to `original` and checks the result by FK.
pub fn convert(original: &Bvh, options: &ConvertOptions) -> Result<Converted, ConvertError> {
    let input_rig = Rig::new(original.skeleton(), original.motion())?;
    let motion = original.motion();
    let mut joints: Vec<Joint> = original.skeleton().joints().to_vec();
    let mut end_sites: Vec<EndSite> = original.skeleton().end_sites().to_vec();
    rename(&mut joints, &options.renames)?;

    let (first_frame, times) = output_times(motion, options.trim.clone(), options.fps)?;
    let mut rows = resample(&input_rig, &joints, motion, first_frame, &times);
    let frame_time = options.fps.map_or(motion.frame_time(), |fps| 1.0 / fps);

    let read_as = match options.translation {
        Some(target) => {
            rewrite_translations(&input_rig, &mut joints, &mut rows, target);
            match target {
                TranslationRule::Replace => TranslationMode::Replace,
                TranslationRule::Add => TranslationMode::Add,
            }
        }
        None => TranslationMode::Auto,
    };
    let scale = scale_factor(options.lengths, options.source_units, &input_rig, motion)?;
    if scale != 1.0 {
        apply_scale(&mut joints, &mut end_sites, &mut rows, scale);
    }
    let up = match options.up {
        Some(target) => {
            let from = (options.source_up)
                .unwrap_or_else(|| guess_up_axis(&input_rig, motion, TranslationMode::Auto));
            let rotation = from.turn_to(target);
            reorient(&mut joints, &mut rows, rotation)?;
            rotation
        }
        None => DQuat::IDENTITY,
    };

    let values: Vec<f32> = rows.into_iter().flatten().collect();
    let converted = Bvh::new(
        Skeleton::new(joints, end_sites)?,
        Motion::new(frame_time, times.len(), motion.channel_count(), values)?,
    )?;
    let text = kinema_bvh::to_string(&converted)?;
    let reparsed = kinema_bvh::parse(text.as_bytes())?;
    check(
        original,
        &reparsed,
        first_frame,
        &times,
        read_as,
        &Transform { scale, up },
    )?;
    Ok(Converted {
        bvh: reparsed,
        text,
        read_as,
    })
}

fn rename(joints: &mut [Joint], renames: &[(String, String)]) -> Result<(), ConvertError> {
    for (from, to) in renames {
        let (from, to) = (from.trim(), to.trim());
        if to.is_empty() || to.contains(['\n', '\r']) || to.contains(char::is_whitespace) {
            return Err(ConvertError::Rename(format!(
                "rename {from}={to}: `{to}` is not a joint name"
            )));
        }
        if joints.iter().any(|joint| joint.name() == to) {
            return Err(ConvertError::Rename(format!(
                "rename {from}={to}: a joint is already named `{to}`"
            )));
        }
        let Some(joint) = joints.iter_mut().find(|joint| joint.name() == from) else {
            return Err(ConvertError::Rename(format!(
                "rename {from}={to}: no joint is named `{from}`"
            )));
        };
        *joint = Joint::new(
            to,
            joint.parent(),
            joint.offset(),
            joint.channels().to_vec(),
        );
    }
    Ok(())
}

/// The first source frame kept and the output frames' times in seconds after it.
fn output_times(
    motion: &Motion,
    trim: Option<Range<usize>>,
    fps: Option<f64>,
) -> Result<(usize, Vec<f64>), ConvertError> {
    let frame_count = motion.frame_count();
    let range = trim.unwrap_or(0..frame_count);
    if range.start >= frame_count || range.end > frame_count || range.is_empty() {
        return Err(ConvertError::Trim {
            start: range.start,
            end: range.end,
            frames: frame_count,
            last: frame_count.saturating_sub(1),
        });
    }
    let kept = range.len();
    let times = match fps {
        None => (0..kept).map(|k| k as f64 * motion.frame_time()).collect(),
        Some(fps) if fps.is_finite() && fps > 0.0 && fps <= 10_000.0 => {
            let duration = (kept - 1) as f64 * motion.frame_time();
            let count = (duration * fps + 1e-9).floor() as usize + 1;
            (0..count).map(|k| k as f64 / fps).collect()
        }
        Some(fps) => return Err(ConvertError::Fps(fps)),
    };
    Ok((range.start, times))
}

/// Channel values for each output time, from the source frames around it: rotations slerp
/// (written back in each joint's channel order, near the lerp of the source values), position
/// channels lerp — what playback shows at that time.
fn resample(
    rig: &Rig,
    joints: &[Joint],
    motion: &Motion,
    first_frame: usize,
    times: &[f64],
) -> Vec<Vec<f32>> {
    let frame_time = motion.frame_time();
    let last = motion.frame_count() - 1;
    // Every frame asked for is at most `last`, so `Motion::frame` always has it.
    let frame_values = |frame: usize| motion.frame(frame).unwrap_or(&[]);
    let mut rows = Vec::with_capacity(times.len());
    for &time in times {
        let mut exact = time / frame_time + first_frame as f64;
        // An output time on a source frame (every frame without `fps`, every other at half
        // the rate) keeps that frame's values exactly: `k * t / t` may come out a hair under k.
        if (exact - exact.round()).abs() < 1e-6 {
            exact = exact.round();
        }
        let frame = (exact.floor() as usize).min(last);
        let next = (frame + 1).min(last);
        let blend = (exact - frame as f64).clamp(0.0, 1.0);
        let (a, b) = (frame_values(frame), frame_values(next));
        if blend < 1e-9 || frame == next {
            rows.push(a.to_vec());
            continue;
        }
        let mut row: Vec<f32> = a
            .iter()
            .zip(b)
            .map(|(x, y)| x + (y - x) * blend as f32)
            .collect();
        for (index, joint) in joints.iter().enumerate() {
            let (axes, columns) = rotation_channels(joint);
            if axes.is_empty() {
                continue;
            }
            let rotation = rig
                .local_rotation(index, a)
                .slerp(rig.local_rotation(index, b), blend as f32);
            let near: Vec<f64> = columns.iter().map(|&c| f64::from(row[c])).collect();
            let angles = euler::angles_for(rotation.as_dquat(), &axes, &near);
            for (column, angle) in columns.iter().zip(angles) {
                row[*column] = angle as f32;
            }
        }
        rows.push(row);
    }
    rows
}

/// A joint's rotation axes and their motion columns, in CHANNELS order.
pub(super) fn rotation_channels(joint: &Joint) -> (Vec<Axis>, Vec<usize>) {
    joint
        .channels()
        .iter()
        .filter(|channel| channel.kind().is_rotation())
        .map(|channel| (channel.kind().axis(), channel.motion_index()))
        .unzip()
}

/// The joints that carry the figure's travel: each with position channels and none above it
/// (the root, or the hips under a root that does not move).
pub(super) fn travelling_joints(joints: &[Joint]) -> Vec<usize> {
    let moves = |joint: &Joint| position_columns(joint).iter().any(Option::is_some);
    let mut carried = vec![false; joints.len()];
    let mut travelling = Vec::new();
    for (index, joint) in joints.iter().enumerate() {
        // Pre-order: a parent comes before its children.
        let above = joint.parent().is_some_and(|parent| carried[parent]);
        if moves(joint) && !above {
            travelling.push(index);
        }
        carried[index] = above || moves(joint);
    }
    travelling
}

/// Each joint with position channels: its X, Y, Z columns where present.
pub(super) fn position_columns(joint: &Joint) -> [Option<usize>; 3] {
    let mut columns = [None; 3];
    for channel in joint.channels() {
        if !channel.kind().is_rotation() {
            columns[channel.kind().axis() as usize] = Some(channel.motion_index());
        }
    }
    columns
}

/// Makes every joint's position channels mean `target`, reading the source as `auto` does.
fn rewrite_translations(
    rig: &Rig,
    joints: &mut [Joint],
    rows: &mut [Vec<f32>],
    target: TranslationRule,
) {
    for (joint, rule) in rig.translation_rules(TranslationMode::Auto) {
        if rule == target {
            continue;
        }
        let offset = joints[joint].offset();
        for (axis, column) in position_columns(&joints[joint]).iter().enumerate() {
            let Some(column) = column else { continue };
            for row in rows.iter_mut() {
                row[*column] = match target {
                    // A delta becomes the whole translation.
                    TranslationRule::Replace => offset[axis] + row[*column],
                    TranslationRule::Add => row[*column] - offset[axis],
                };
            }
        }
    }
}

fn scale_factor(
    lengths: Lengths,
    source_units: Option<Units>,
    rig: &Rig,
    motion: &Motion,
) -> Result<f32, ConvertError> {
    let target = match lengths {
        Lengths::Unchanged => return Ok(1.0),
        Lengths::Scale(scale) if scale.is_finite() && scale > 0.0 => return Ok(scale),
        Lengths::Scale(scale) => return Err(ConvertError::Scale(scale)),
        Lengths::Units(units) => units,
    };
    let to = target
        .metres()
        .ok_or(ConvertError::NotAUnit(target.name()))?;
    let from = match source_units {
        Some(units) => units.metres().ok_or(ConvertError::NotAUnit(units.name()))?,
        None => {
            let Stature { height, units, .. } = stature(rig, motion, TranslationMode::Auto);
            units.metres().ok_or(ConvertError::UnknownUnits(height))?
        }
    };
    Ok((from / to) as f32)
}

fn apply_scale(joints: &mut [Joint], end_sites: &mut [EndSite], rows: &mut [Vec<f32>], s: f32) {
    for joint in joints.iter_mut() {
        for column in position_columns(joint).into_iter().flatten() {
            for row in rows.iter_mut() {
                row[column] *= s;
            }
        }
        let offset = joint.offset().map(|v| v * s);
        *joint = Joint::new(
            joint.name(),
            joint.parent(),
            offset,
            joint.channels().to_vec(),
        );
    }
    for site in end_sites.iter_mut() {
        *site = EndSite::new(
            site.parent(),
            site.offset().map(|v| v * s),
            site.joints_before(),
        );
    }
}

/// Turns every root (its OFFSET, position channels and rotation) by `turn`; the joints below
/// follow through FK. A root needs three rotation channels, and all three position channels
/// or none, for the turn to be written exactly.
pub(super) fn reorient(
    joints: &mut [Joint],
    rows: &mut [Vec<f32>],
    turn: DQuat,
) -> Result<(), ConvertError> {
    if turn == DQuat::IDENTITY {
        return Ok(());
    }
    for joint in joints.iter_mut().filter(|joint| joint.parent().is_none()) {
        let (axes, columns) = rotation_channels(joint);
        if axes.len() != 3 {
            return Err(ConvertError::Reorient(format!(
                "root `{}` has {} rotation channels; reorienting needs 3",
                joint.name(),
                axes.len()
            )));
        }
        let positions = position_columns(joint);
        let present = positions.iter().filter(|c| c.is_some()).count();
        if present != 0 && present != 3 {
            return Err(ConvertError::Reorient(format!(
                "root `{}` has {present} of 3 position channels; reorienting needs all or none",
                joint.name()
            )));
        }
        for row in rows.iter_mut() {
            if present == 3 {
                let [x, y, z] = positions.map(|c| c.map_or(0.0, |c| f64::from(row[c])));
                let turned = turn * DVec3::new(x, y, z);
                for (column, value) in positions.iter().flatten().zip(turned.to_array()) {
                    row[*column] = value as f32;
                }
            }
            let degrees: Vec<f64> = columns.iter().map(|&c| f64::from(row[c])).collect();
            let rotation = turn * euler::rotation_of(&axes, &degrees);
            let angles = euler::angles_for(rotation, &axes, &degrees);
            for (column, angle) in columns.iter().zip(angles) {
                row[*column] = angle as f32;
            }
        }
        let offset = turn * DVec3::from(joint.offset().map(f64::from));
        *joint = Joint::new(
            joint.name(),
            None,
            offset.as_vec3().to_array(),
            joint.channels().to_vec(),
        );
    }
    Ok(())
}

/// FK of the converted file at each output frame against the original's at the same time,
/// transformed; the error names the worst point.
fn check(
    original: &Bvh,
    converted: &Bvh,
    first_frame: usize,
    times: &[f64],
    output_mode: TranslationMode,
    transform: &Transform,
) -> Result<(), ConvertError> {
    let source = PoseEvaluator::new(
        original.skeleton(),
        original.motion(),
        TranslationMode::Auto,
    )?;
    let result = PoseEvaluator::new(converted.skeleton(), converted.motion(), output_mode)?;
    let (mut expected, mut got) = (source.new_pose(), result.new_pose());
    let start = first_frame as f64 * source.frame_time();
    let mut worst = WorstMiss::default();
    for (frame, &time) in times.iter().enumerate() {
        source.evaluate_time(
            start + time,
            Wrap::Clamp,
            Sampling::Interpolate,
            &mut expected,
        );
        result.evaluate_frame(frame, &mut got);
        for (point, (want, have)) in expected.positions().zip(got.positions()).enumerate() {
            let want = (transform.up * (want * transform.scale).as_dvec3()).as_vec3();
            worst.note(want, have, frame, point);
        }
    }
    if worst.fails() {
        return Err(ConvertError::Mismatch {
            point: result.rig().point_names()[worst.point].clone(),
            frame: worst.frame,
            error: worst.error,
            tolerance: worst.tolerance(),
        });
    }
    Ok(())
}
