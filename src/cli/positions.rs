//! `kinema positions FILE`: world positions of every joint and End Site, as CSV, JSON or a
//! NumPy array (`npy`).

use std::io::{self, BufWriter, Write};
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;

use super::Format;
use crate::pose::{PoseEvaluator, Rig, TranslationMode};

/// Which frames: `--frame N`… or `--all`; neither means frame 0 (every frame for `npy`).
pub struct Selection {
    pub frames: Vec<usize>,
    pub all: bool,
}

pub fn run(
    path: &Path,
    selection: &Selection,
    format: Format,
    mode: TranslationMode,
    output: Option<&Path>,
) -> anyhow::Result<ExitCode> {
    let Some(bvh) = super::open_or_report(path) else {
        return Ok(ExitCode::FAILURE);
    };
    let frame_count = bvh.motion().frame_count();
    let everything = selection.all || (format == Format::Npy && selection.frames.is_empty());
    let frames: Vec<usize> = if everything {
        (0..frame_count.max(1)).collect()
    } else if selection.frames.is_empty() {
        vec![0]
    } else {
        selection.frames.clone()
    };
    if let Some(&bad) = frames.iter().find(|&&frame| frame >= frame_count.max(1)) {
        eprintln!(
            "{}: error: frame {bad} does not exist: the motion has {frame_count} frames (0 to {})",
            path.display(),
            frame_count.saturating_sub(1)
        );
        return Ok(ExitCode::FAILURE);
    }
    if format == Format::Npy {
        let Some(output) = output else {
            eprintln!("kinema positions: --format npy needs -o OUT.npy");
            return Ok(ExitCode::FAILURE);
        };
        // Straight from the values, one pose reused: no per-frame cache for a big file.
        let rig = Rig::new(bvh.skeleton(), bvh.motion())
            .with_context(|| format!("{}: inconsistent skeleton", path.display()))?;
        let names = super::npy::write(output, &rig, bvh.motion(), &frames, mode)
            .with_context(|| format!("cannot write {}", output.display()))?;
        eprintln!(
            "kinema positions: {} ({} frames × {} points × 3, float32) and {}",
            output.display(),
            frames.len(),
            rig.point_count(),
            names.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let evaluator = PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode)
        .with_context(|| format!("{}: inconsistent skeleton", path.display()))?;
    let mut out: BufWriter<Box<dyn Write>> = BufWriter::new(match output {
        Some(output) => Box::new(
            std::fs::File::create(output)
                .with_context(|| format!("cannot write {}", output.display()))?,
        ),
        None => Box::new(io::stdout().lock()),
    });
    let written = match format {
        Format::Csv => write_csv(&evaluator, &frames, &mut out),
        Format::Json => write_json(path, &evaluator, &frames, &mut out),
        // Written and returned above.
        Format::Npy => Ok(()),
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
