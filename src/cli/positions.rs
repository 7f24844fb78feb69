//! `kinema positions FILE`: world positions of every joint and End Site, as CSV or JSON.

use std::io::{self, BufWriter, Write};
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;

use super::Format;
use crate::pose::{PoseEvaluator, TranslationMode};

pub fn run(
    path: &Path,
    frames: &[usize],
    all: bool,
    format: Format,
    mode: TranslationMode,
) -> anyhow::Result<ExitCode> {
    let Some(bvh) = super::open_or_report(path) else {
        return Ok(ExitCode::FAILURE);
    };
    let evaluator = PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode)
        .with_context(|| format!("{}: inconsistent skeleton", path.display()))?;
    let frame_count = evaluator.frame_count();
    let frames: Vec<usize> = if all {
        (0..frame_count).collect()
    } else if frames.is_empty() {
        vec![0]
    } else {
        frames.to_vec()
    };
    if let Some(&bad) = frames.iter().find(|&&frame| frame >= frame_count.max(1)) {
        eprintln!(
            "{}: error: frame {bad} does not exist: the motion has {frame_count} frames (0 to {})",
            path.display(),
            frame_count.saturating_sub(1)
        );
        return Ok(ExitCode::FAILURE);
    }
    let stdout = io::stdout().lock();
    let mut out = BufWriter::new(stdout);
    let written = match format {
        Format::Csv => write_csv(&evaluator, &frames, &mut out),
        Format::Json => write_json(path, &evaluator, &frames, &mut out),
    };
    match written.and_then(|()| out.flush()) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        // `kinema positions big.bvh | head` is not an error.
        Err(error) if error.kind() == io::ErrorKind::BrokenPipe => Ok(ExitCode::SUCCESS),
        Err(error) => Err(error).context("writing positions"),
    }
}

fn write_csv(evaluator: &PoseEvaluator, frames: &[usize], out: &mut impl Write) -> io::Result<()> {
    let names: Vec<String> = evaluator
        .rig()
        .point_names()
        .iter()
        .map(|name| csv_field(name))
        .collect();
    let mut pose = evaluator.new_pose();
    writeln!(out, "frame,joint,x,y,z")?;
    for &frame in frames {
        evaluator.evaluate_frame(frame, &mut pose);
        for (name, position) in names.iter().zip(pose.positions()) {
            writeln!(
                out,
                "{frame},{name},{},{},{}",
                position.x, position.y, position.z
            )?;
        }
    }
    Ok(())
}

/// Quotes a CSV field when it holds a comma, quote or line break (RFC 4180).
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

fn write_json(
    path: &Path,
    evaluator: &PoseEvaluator,
    frames: &[usize],
    out: &mut impl Write,
) -> io::Result<()> {
    let names = serde_json::to_string(evaluator.rig().point_names()).map_err(io::Error::other)?;
    let file = serde_json::to_string(&path.display().to_string()).map_err(io::Error::other)?;
    write!(
        out,
        "{{\"file\":{file},\"frame_time\":{},\"joints\":{names},\"frames\":[",
        evaluator.frame_time()
    )?;
    let mut pose = evaluator.new_pose();
    for (index, &frame) in frames.iter().enumerate() {
        evaluator.evaluate_frame(frame, &mut pose);
        let separator = if index == 0 { "" } else { "," };
        write!(out, "{separator}\n{{\"frame\":{frame},\"positions\":[")?;
        for (point, position) in pose.positions().enumerate() {
            let separator = if point == 0 { "" } else { "," };
            write!(
                out,
                "{separator}[{},{},{}]",
                position.x, position.y, position.z
            )?;
        }
        write!(out, "]}}")?;
    }
    writeln!(out, "\n]}}")
}
