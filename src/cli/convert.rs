//! `kinema convert IN -o OUT.bvh`: trim, resample, scale, reorient, rewrite the position
//! channels in the other convention, rename joints — then write through the writer and check
//! by parsing the result back that its joint positions equal the original's, transformed.
//!
//! How it works: the motion becomes rows of channel values for the output frames (a trimmed
//! range; resampled at `--fps` with the slerp and lerp of playback, rotations written back
//! into each joint's own channel order by `pose::euler`), then each edit rewrites rows and
//! OFFSETs in place. The check runs FK on both files at every output frame; only a file that
//! passes is written (to a temporary file beside the output, renamed when complete).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use glam::{DQuat, DVec3};
use kinema_bvh::{Axis, Bvh, EndSite, Joint, Motion, Skeleton};

use super::Translation;
use super::render::FrameRange;
use crate::analysis::{Units, UpAxis, guess_units, guess_up_axis, typical_pose_size};
use crate::pose::{PoseEvaluator, Rig, TranslationMode, TranslationRule, Wrap, euler};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum UnitsArg {
    M,
    Cm,
    Mm,
    In,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum UpTarget {
    Y,
    Z,
}

#[derive(clap::Args, Debug)]
pub struct ConvertArgs {
    pub input: PathBuf,
    /// The converted file.
    #[arg(short = 'o', long = "output", value_name = "OUT.bvh")]
    pub output: PathBuf,
    /// Keep frames A..B (B excluded) or A..=B, 0-based.
    #[arg(long, value_name = "A..B")]
    pub trim: Option<FrameRange>,
    /// Resample to N frames per second (rotations slerp, positions lerp, as in playback).
    #[arg(long, value_name = "N")]
    pub fps: Option<f64>,
    /// Multiply every length (OFFSETs, position channels) by S.
    #[arg(long, value_name = "S", conflicts_with = "units")]
    pub scale: Option<f32>,
    /// Convert lengths to these units, from the units guessed from the figure's height.
    #[arg(long, value_enum)]
    pub units: Option<UnitsArg>,
    /// Reorient the file so that this axis is up (from the up axis guessed from the pose).
    #[arg(long, value_enum)]
    pub up: Option<UpTarget>,
    /// Rewrite position channels so that they mean this for every joint (read as `auto`).
    #[arg(long, value_enum)]
    pub translation: Option<Translation>,
    /// Rename a joint: FROM=TO (repeatable).
    #[arg(long, value_name = "FROM=TO")]
    pub rename: Vec<String>,
}

/// The edit a conversion makes to positions, for the check: `converted = up · scale · p`.
struct Transform {
    scale: f32,
    up: DQuat,
}

pub fn run(args: &ConvertArgs) -> anyhow::Result<ExitCode> {
    let Some(bvh) = super::open_or_report(&args.input) else {
        return Ok(ExitCode::FAILURE);
    };
    let original = bvh.clone();
    let input_rig = Rig::new(bvh.skeleton(), bvh.motion())
        .with_context(|| format!("{}: inconsistent skeleton", args.input.display()))?;
    let (skeleton, motion, _) = bvh.into_parts();
    let mut joints: Vec<Joint> = skeleton.joints().to_vec();
    let mut end_sites: Vec<EndSite> = skeleton.end_sites().to_vec();
    rename(&mut joints, &args.rename)?;

    let (first_frame, times) = output_times(&motion, args.trim, args.fps)?;
    let mut rows = resample(&input_rig, &joints, &motion, first_frame, &times)?;
    let frame_time = match args.fps {
        Some(fps) => 1.0 / fps,
        None => motion.frame_time(),
    };

    let output_mode = match args.translation {
        Some(Translation::Auto) => {
            bail!("--translation: convert rewrites to `replace` or `add` (auto is how it reads)")
        }
        Some(target) => {
            let target = TranslationMode::from(target);
            rewrite_translations(&input_rig, &mut joints, &mut rows, target);
            target
        }
        None => TranslationMode::Auto,
    };
    let scale = scale_factor(args, &input_rig, &motion)?;
    if scale != 1.0 {
        apply_scale(&mut joints, &mut end_sites, &mut rows, scale);
    }
    let up = match args.up {
        Some(target) => {
            let from = guess_up_axis(&input_rig, &motion, TranslationMode::Auto);
            let rotation = up_rotation(from, target);
            reorient(&mut joints, &mut rows, rotation)?;
            rotation
        }
        None => DQuat::IDENTITY,
    };

    let channel_count = motion.channel_count();
    let values: Vec<f32> = rows.into_iter().flatten().collect();
    let converted = Bvh::new(
        Skeleton::new(joints, end_sites).context("the converted skeleton")?,
        Motion::new(frame_time, times.len(), channel_count, values)
            .context("the converted motion")?,
    )
    .context("the converted file")?;
    let text = kinema_bvh::to_string(&converted).context("cannot write the converted file")?;
    let reparsed = kinema_bvh::parse(text.as_bytes())
        .context("the converted file does not parse back (a bug; nothing was written)")?;
    check(
        &original,
        &reparsed,
        first_frame,
        &times,
        output_mode,
        &Transform { scale, up },
    )?;
    write_beside(&args.output, text.as_bytes())
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    eprintln!(
        "kinema convert: {} ({} frames at {:.4} fps; checked against {})",
        args.output.display(),
        times.len(),
        1.0 / frame_time,
        args.input.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn rename(joints: &mut [Joint], renames: &[String]) -> anyhow::Result<()> {
    for rename in renames {
        let Some((from, to)) = rename.split_once('=') else {
            bail!("--rename {rename}: expected FROM=TO");
        };
        let to = to.trim();
        if to.is_empty() || to.contains(['\n', '\r']) {
            bail!("--rename {rename}: `{to}` is not a joint name");
        }
        if joints.iter().any(|joint| joint.name() == to) {
            bail!("--rename {rename}: a joint is already named `{to}`");
        }
        let Some(joint) = joints.iter_mut().find(|joint| joint.name() == from.trim()) else {
            bail!("--rename {rename}: no joint is named `{}`", from.trim());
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
    trim: Option<FrameRange>,
    fps: Option<f64>,
) -> anyhow::Result<(usize, Vec<f64>)> {
    let frame_count = motion.frame_count();
    let (first, end) = match trim {
        Some(range) => (range.start, range.end_exclusive),
        None => (0, frame_count),
    };
    if first >= frame_count || end > frame_count {
        bail!(
            "--trim {first}..{end}: the motion has {frame_count} frames (0 to {})",
            frame_count.saturating_sub(1)
        );
    }
    let kept = end - first;
    let times = match fps {
        None => (0..kept).map(|k| k as f64 * motion.frame_time()).collect(),
        Some(fps) if fps.is_finite() && fps > 0.0 && fps <= 10_000.0 => {
            let duration = (kept - 1) as f64 * motion.frame_time();
            let count = (duration * fps + 1e-9).floor() as usize + 1;
            (0..count).map(|k| k as f64 / fps).collect()
        }
        Some(fps) => bail!("--fps {fps}: expected a rate above 0 and at most 10000"),
    };
    Ok((first, times))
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
) -> anyhow::Result<Vec<Vec<f32>>> {
    let frame_time = motion.frame_time();
    let last = motion.frame_count() - 1;
    let mut rows = Vec::with_capacity(times.len());
    for &time in times {
        let exact = time / frame_time + first_frame as f64;
        let frame = (exact.floor() as usize).min(last);
        let next = (frame + 1).min(last);
        let blend = (exact - frame as f64).clamp(0.0, 1.0);
        let (a, b) = (frame_values(motion, frame)?, frame_values(motion, next)?);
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
    Ok(rows)
}

fn frame_values(motion: &Motion, frame: usize) -> anyhow::Result<&[f32]> {
    motion
        .frame(frame)
        .with_context(|| format!("frame {frame} is missing"))
}

/// A joint's rotation axes and their motion columns, in CHANNELS order.
fn rotation_channels(joint: &Joint) -> (Vec<Axis>, Vec<usize>) {
    joint
        .channels()
        .iter()
        .filter(|channel| channel.kind().is_rotation())
        .map(|channel| (channel.kind().axis(), channel.motion_index()))
        .unzip()
}

/// Each joint with position channels: its X, Y, Z columns where present.
fn position_columns(joint: &Joint) -> [Option<usize>; 3] {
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
    target: TranslationMode,
) {
    let target_rule = TranslationRule::under(target, TranslationRule::Replace);
    for (joint, rule) in rig.translation_rules(TranslationMode::Auto) {
        if rule == target_rule {
            continue;
        }
        let offset = joints[joint].offset();
        for (axis, column) in position_columns(&joints[joint]).iter().enumerate() {
            let Some(column) = column else { continue };
            for row in rows.iter_mut() {
                row[*column] = match target_rule {
                    // A delta becomes the whole translation.
                    TranslationRule::Replace => offset[axis] + row[*column],
                    TranslationRule::Add => row[*column] - offset[axis],
                };
            }
        }
    }
}

fn scale_factor(args: &ConvertArgs, rig: &Rig, motion: &Motion) -> anyhow::Result<f32> {
    if let Some(scale) = args.scale {
        if !(scale.is_finite() && scale > 0.0) {
            bail!("--scale {scale}: expected a positive number");
        }
        return Ok(scale);
    }
    let Some(target) = args.units else {
        return Ok(1.0);
    };
    let up = guess_up_axis(rig, motion, TranslationMode::Auto);
    let height = typical_pose_size(rig, motion, TranslationMode::Auto)[up.index()];
    let metres_per_unit = |units: Units| match units {
        Units::Meters => Some(1.0),
        Units::Centimeters => Some(0.01),
        Units::Millimeters => Some(0.001),
        Units::Inches => Some(0.0254),
        Units::Unknown => None,
    };
    let source = guess_units(height);
    let Some(from) = metres_per_unit(source) else {
        bail!(
            "--units: the file's units cannot be told from its figure ({height:.2} units tall); \
             give --scale instead"
        );
    };
    let to = match target {
        UnitsArg::M => 1.0,
        UnitsArg::Cm => 0.01,
        UnitsArg::Mm => 0.001,
        UnitsArg::In => 0.0254,
    };
    Ok(from / to)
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

/// The turn that stands a `from`-up figure `to`-up (a quarter turn about X, or none).
fn up_rotation(from: UpAxis, to: UpTarget) -> DQuat {
    match (from, to) {
        (UpAxis::Z, UpTarget::Y) => DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2),
        (UpAxis::Y, UpTarget::Z) => DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
        _ => DQuat::IDENTITY,
    }
}

/// Turns every root (its OFFSET, position channels and rotation) by `turn`; the joints below
/// follow through FK. A root needs three rotation channels, and all three position channels
/// or none, for the turn to be written exactly.
fn reorient(joints: &mut [Joint], rows: &mut [Vec<f32>], turn: DQuat) -> anyhow::Result<()> {
    if turn == DQuat::IDENTITY {
        return Ok(());
    }
    for joint in joints.iter_mut().filter(|joint| joint.parent().is_none()) {
        let (axes, columns) = rotation_channels(joint);
        if axes.len() != 3 {
            bail!(
                "--up: root `{}` has {} rotation channels; reorienting needs 3",
                joint.name(),
                axes.len()
            );
        }
        let positions = position_columns(joint);
        let present = positions.iter().filter(|c| c.is_some()).count();
        if present != 0 && present != 3 {
            bail!(
                "--up: root `{}` has {present} of 3 position channels; reorienting needs all or none",
                joint.name()
            );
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
/// transformed; errors name the worst point.
fn check(
    original: &Bvh,
    converted: &Bvh,
    first_frame: usize,
    times: &[f64],
    output_mode: TranslationMode,
    transform: &Transform,
) -> anyhow::Result<()> {
    let source = PoseEvaluator::new(
        original.skeleton(),
        original.motion(),
        TranslationMode::Auto,
    )?;
    let result = PoseEvaluator::new(converted.skeleton(), converted.motion(), output_mode)?;
    let (mut expected, mut got) = (source.new_pose(), result.new_pose());
    let start = first_frame as f64 * source.frame_time();
    let mut scale_of_figure = 0.0f32;
    let mut worst = (0.0f32, 0usize, 0usize);
    for (frame, &time) in times.iter().enumerate() {
        source.evaluate_time(
            start + time,
            Wrap::Clamp,
            crate::pose::Sampling::Interpolate,
            &mut expected,
        );
        result.evaluate_frame(frame, &mut got);
        for (point, (want, have)) in expected.positions().zip(got.positions()).enumerate() {
            let want = (transform.up * (want * transform.scale).as_dvec3()).as_vec3();
            scale_of_figure = scale_of_figure.max(want.abs().max_element());
            let error = want.distance(have);
            if error > worst.0 {
                worst = (error, frame, point);
            }
        }
    }
    let tolerance = 1e-4 * scale_of_figure.max(1.0);
    if worst.0 > tolerance {
        let (error, frame, point) = worst;
        let name = &result.rig().point_names()[point];
        bail!(
            "the converted file does not match: `{name}` at frame {frame} is {error} off \
             (tolerance {tolerance}); nothing was written"
        );
    }
    Ok(())
}

/// Writes to `.NAME.partial` beside `path`, then renames it into place.
fn write_beside(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().map_or_else(
        || "converted.bvh".into(),
        |n| n.to_string_lossy().into_owned(),
    );
    let temporary = path.with_file_name(format!(".{name}.partial"));
    let written =
        std::fs::write(&temporary, bytes).and_then(|()| std::fs::rename(&temporary, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    written
}
