//! `kinema fix IN -o OUT.bvh`: what lint finds, repaired (`edit::fix`), checked by FK and
//! by lint before anything is written. With no fix named, the safe ones (unroll, fill,
//! despike); naming any applies only those named. It prints what changed, frame by frame and
//! joint by joint (`--json`: the same as data), and what lint still finds.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use serde::Serialize;

use crate::analysis::UpAxis;
use crate::analysis::lint::{Thresholds, lint};
use crate::edit::{self, Change, FixOptions};
use crate::pose::Rig;

#[derive(clap::Args, Debug)]
pub struct FixArgs {
    pub input: PathBuf,
    /// The fixed file.
    #[arg(short = 'o', long = "output", value_name = "OUT.bvh")]
    pub output: PathBuf,
    /// Euler continuity: each frame's angles rewritten to the equivalent set nearest the
    /// frame before (no ±360° wraps or gimbal flips); positions do not move.
    #[arg(long)]
    pub unroll: bool,
    /// Frozen runs inside motion, and values the parser held for NaN or inf, bridged by
    /// slerp and lerp between the good frames on either side.
    #[arg(long)]
    pub fill: bool,
    /// Rotation and root pops that return within 4 frames (a spike, not a step), bridged.
    #[arg(long)]
    pub despike: bool,
    /// Planted feet pinned with two-bone IK (hip, knee, ankle), blending in and out.
    #[arg(long)]
    pub foot_lock: bool,
    /// Where the lowest point dips under the floor, the root raised so it stays on it.
    #[arg(long)]
    pub lift: bool,
    /// The root's travel across the floor removed, and its turns unless --keep-facing.
    #[arg(long)]
    pub in_place: bool,
    #[arg(long, requires = "in_place")]
    pub keep_facing: bool,
    /// The floor (where the figure stands most of the time) moved to height 0.
    #[arg(long)]
    pub ground: bool,
    /// The first frame faces this horizontal axis (for a Y-up file: z, -z, x or -x).
    #[arg(long, value_name = "AXIS", value_parser = super::args::up_axis_arg, allow_hyphen_values = true)]
    pub face: Option<UpAxis>,
    /// Print the changes as JSON instead of lines.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct ChangeJson<'a> {
    fix: &'static str,
    joint: &'a str,
    first_frame: usize,
    last_frame: usize,
    detail: &'a str,
}

pub fn run(args: &FixArgs) -> anyhow::Result<ExitCode> {
    super::args::known_extension(&args.output, &["bvh"])?;
    let Some(bvh) = super::args::open_or_report(&args.input) else {
        return Ok(ExitCode::FAILURE);
    };
    let options = FixOptions {
        unroll: args.unroll,
        fill: args.fill,
        despike: args.despike,
        foot_lock: args.foot_lock,
        lift: args.lift,
        in_place: args.in_place,
        keep_facing: args.keep_facing,
        ground: args.ground,
        face: args.face,
    }
    .or_safe_fixes();
    let fixed = edit::fix(&bvh, &options).map_err(|error| {
        anyhow::anyhow!("{}: {error}; nothing was written", args.input.display())
    })?;
    kinema_core::files::write_whole(&args.output, fixed.text.as_bytes())
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    report(args, &fixed.changes)?;
    let rig = Rig::new(fixed.bvh.skeleton(), fixed.bvh.motion())
        .with_context(|| format!("{}: inconsistent skeleton", args.output.display()))?;
    let left = lint(&fixed.bvh, &rig, &Thresholds::default());
    eprintln!(
        "kinema fix: {} ({} changes; lint still finds {}: `kinema lint {}`)",
        args.output.display(),
        fixed.changes.len(),
        left.len(),
        args.output.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn report(args: &FixArgs, changes: &[Change]) -> anyhow::Result<()> {
    if args.json {
        let list: Vec<ChangeJson> = changes
            .iter()
            .map(|change| ChangeJson {
                fix: change.fix,
                joint: &change.joint,
                first_frame: *change.frames.start(),
                last_frame: *change.frames.end(),
                detail: &change.detail,
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&list)?);
        return Ok(());
    }
    for change in changes {
        let (first, last) = (change.frames.start(), change.frames.end());
        let frames = if first == last {
            format!("frame {first}")
        } else {
            format!("frames {first}–{last}")
        };
        let joint = if change.joint.is_empty() {
            "every joint"
        } else {
            &change.joint
        };
        println!(
            "{}: {frames}: {joint}: {}: {}",
            args.input.display(),
            change.fix,
            change.detail
        );
    }
    Ok(())
}
