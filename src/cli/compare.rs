//! `kinema compare A B`: MPJPE of B against A (see `analysis::compare`): mean, max and the
//! per-joint means as text, per-frame rows as CSV (`frame,time,mpjpe`), or all of it as JSON.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use serde_json::json;

use crate::analysis::compare::{Align, best_offset, compare};
use crate::analysis::{Stature, Units, stature};
use crate::pose::{PoseEvaluator, TranslationMode};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum AlignArg {
    None,
    Root,
    Yaw,
}

#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// The reference.
    pub a: PathBuf,
    /// The motion compared with it.
    pub b: PathBuf,
    #[arg(long, value_enum, default_value_t = AlignArg::None)]
    pub align: AlignArg,
    /// B's time offset in seconds (B at A's time t − S), or `auto` (the best within ±2 s).
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    pub offset: String,
    /// Per-frame rows `frame,time,mpjpe`.
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,
    /// Everything as JSON: mean, max, units, per_joint, per_frame.
    #[arg(long)]
    pub json: bool,
    #[arg(long, value_enum, default_value_t = super::args::Translation::Auto)]
    pub translation: super::args::Translation,
}

pub fn run(args: &CompareArgs) -> anyhow::Result<ExitCode> {
    let (Some(a), Some(b)) = (
        super::args::open_or_report(&args.a),
        super::args::open_or_report(&args.b),
    ) else {
        return Ok(ExitCode::FAILURE);
    };
    let mode: TranslationMode = args.translation.into();
    let evaluator = |bvh: &kinema_bvh::Bvh, path: &std::path::Path| {
        PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode)
            .with_context(|| format!("{}: inconsistent skeleton", path.display()))
    };
    let (eval_a, eval_b) = (evaluator(&a, &args.a)?, evaluator(&b, &args.b)?);
    let Stature { up, units, .. } = stature(eval_a.rig(), a.motion(), mode);
    let align = match args.align {
        AlignArg::None => Align::None,
        AlignArg::Root => Align::Root,
        AlignArg::Yaw => Align::Yaw,
    };
    let offset = if args.offset == "auto" {
        best_offset(&eval_a, &eval_b, up, align, 2.0)
    } else {
        match args.offset.parse::<f64>() {
            Ok(offset) if offset.is_finite() => offset,
            _ => {
                eprintln!(
                    "kinema compare: --offset {}: expected seconds or `auto`",
                    args.offset
                );
                return Ok(ExitCode::FAILURE);
            }
        }
    };
    let result = match compare(&eval_a, &eval_b, up, align, offset) {
        Ok(result) => result,
        Err(error) => {
            eprintln!("kinema compare: {error}");
            return Ok(ExitCode::FAILURE);
        }
    };
    let metres = units.metres();
    if args.csv {
        println!("frame,time,mpjpe");
        for (frame, time, error) in &result.per_frame {
            println!("{frame},{time},{error}");
        }
    } else if args.json {
        let per_joint: serde_json::Map<String, serde_json::Value> = result
            .matched
            .iter()
            .zip(&result.per_joint)
            .map(|((_, _, name), mean)| (name.clone(), json!(mean)))
            .collect();
        let per_frame: Vec<serde_json::Value> = result
            .per_frame
            .iter()
            .map(|(frame, time, error)| json!({"frame": frame, "time": time, "mpjpe": error}))
            .collect();
        let report = json!({
            "mean": result.mean,
            "max": result.max,
            "units": units.name(),
            "mean_m": metres.map(|m| f64::from(result.mean) * m),
            "max_m": metres.map(|m| f64::from(result.max) * m),
            "offset": offset,
            "matched": result.matched.len(),
            "unmatched_a": result.unmatched_a,
            "unmatched_b": result.unmatched_b,
            "per_joint": per_joint,
            "per_frame": per_frame,
        });
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_text(args, &result, units, metres, offset);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_text(
    args: &CompareArgs,
    result: &crate::analysis::compare::Comparison,
    units: Units,
    metres: Option<f64>,
    offset: f64,
) {
    let in_metres = |value: f32| {
        metres.map_or_else(String::new, |m| format!(" ({:.4} m)", f64::from(value) * m))
    };
    println!("reference:   {}", args.a.display());
    println!("compared:    {} (offset {offset:.4} s)", args.b.display());
    println!(
        "joints:      {} matched, {} only in A, {} only in B",
        result.matched.len(),
        result.unmatched_a.len(),
        result.unmatched_b.len()
    );
    if !result.unmatched_a.is_empty() {
        println!("  only in A: {}", result.unmatched_a.join(", "));
    }
    if !result.unmatched_b.is_empty() {
        println!("  only in B: {}", result.unmatched_b.join(", "));
    }
    println!("frames:      {}", result.per_frame.len());
    println!(
        "MPJPE:       mean {:.4}{}, max {:.4}{} ({} units)",
        result.mean,
        in_metres(result.mean),
        result.max,
        in_metres(result.max),
        units.name()
    );
    let mut worst: Vec<(&str, f32)> = result
        .matched
        .iter()
        .zip(&result.per_joint)
        .map(|((_, _, name), mean)| (name.as_str(), *mean))
        .collect();
    worst.sort_by(|x, y| y.1.total_cmp(&x.1));
    println!("per joint (mean, worst first):");
    for (name, mean) in worst {
        println!("  {name}: {mean:.4}");
    }
}
