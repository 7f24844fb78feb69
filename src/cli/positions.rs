//! `kinema positions FILE`: world positions of every joint and End Site, as CSV, JSON or a
//! NumPy array (`npy`), posed on the CPU or, with `--fk gpu`, by the GPU's FK pass.

use std::io::{self, BufWriter, Write};
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use glam::Vec3;

use super::args::{Fk, Format};
use super::point_source::PointSource;
use crate::analysis::{UpAxis, guess_up_axis};
use crate::pose::{Rig, TranslationMode};

/// Which frames: `--frame N`… or `--all`; neither means frame 0 (every frame for `npy`).
pub struct Selection {
    /// Which take of a file that has several (`--take`; `None`: the first).
    pub take: Option<String>,
    pub frames: Vec<usize>,
    pub all: bool,
}

pub fn run(
    path: &Path,
    selection: &Selection,
    format: Format,
    mode: TranslationMode,
    fk: Fk,
    output: Option<&Path>,
    up: Option<UpAxis>,
) -> anyhow::Result<ExitCode> {
    let Some(bvh) = super::args::take_or_report(path, selection.take.as_deref()) else {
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
    if format == Format::Npy && output.is_none() {
        eprintln!("kinema positions: --format npy needs -o OUT.npy");
        return Ok(ExitCode::FAILURE);
    }
    let rig = Rig::new(bvh.skeleton(), bvh.motion())
        .with_context(|| format!("{}: inconsistent skeleton", path.display()))?;
    // The one policy (`kinema::posing`): the GPU when asked, the CPU with a warning saying
    // why when GPU FK cannot run here.
    let gpu = (fk == Fk::Gpu).then(|| PointSource::gpu(&rig, bvh.motion(), mode));
    let failure = match &gpu {
        Some(Err(error)) => Some(format!("cannot run: {error:#}")),
        _ => None,
    };
    let posing = crate::posing::decide(fk == Fk::Gpu, failure.as_deref(), true);
    let mut source = match gpu {
        Some(Ok(source)) if posing.on_gpu() => source,
        _ => {
            if posing.fallback().is_some() {
                log::warn!("{posing}");
            }
            PointSource::cpu(&rig, bvh.motion(), mode)
        }
    };
    if let Some(to) = up {
        let from = guess_up_axis(&rig, bvh.motion(), mode);
        source = source.turned(glam::Mat3::from_quat(from.turn_to(to).as_quat()));
    }
    if let (Format::Npy, Some(output)) = (format, output) {
        let names = super::npy::write(output, rig.point_names(), &mut source, &frames)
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
    let mut out: BufWriter<Box<dyn Write>> = BufWriter::new(match output {
        Some(output) => Box::new(
            std::fs::File::create(output)
                .with_context(|| format!("cannot write {}", output.display()))?,
        ),
        None => Box::new(io::stdout().lock()),
    });
    let names = rig.point_names();
    let written = match format {
        Format::Csv => write_csv(names, &mut source, &frames, &mut out),
        Format::Json => write_json(
            path,
            bvh.motion().frame_time(),
            names,
            &mut source,
            &frames,
            &mut out,
        ),
        // Written and returned above.
        Format::Npy => Ok(()),
    };
    match written.and_then(|()| out.flush().map_err(anyhow::Error::from)) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        // `kinema positions big.bvh | head` is not an error.
        Err(error)
            if error
                .downcast_ref::<io::Error>()
                .is_some_and(|error| error.kind() == io::ErrorKind::BrokenPipe) =>
        {
            Ok(ExitCode::SUCCESS)
        }
        Err(error) => Err(error).context("writing positions"),
    }
}

/// Calls `write_frame` with each frame and its points' positions, asking `source` for as
/// many frames at once as suits it.
fn for_each_frame(
    source: &mut PointSource,
    frames: &[usize],
    point_count: usize,
    mut write_frame: impl FnMut(usize, &[Vec3]) -> io::Result<()>,
) -> anyhow::Result<()> {
    let mut positions = Vec::new();
    for chunk in frames.chunks(source.frames_per_chunk()) {
        source.positions(chunk, &mut positions)?;
        for (&frame, points) in chunk.iter().zip(positions.chunks(point_count.max(1))) {
            write_frame(frame, points)?;
        }
    }
    Ok(())
}

fn write_csv(
    names: &[String],
    source: &mut PointSource,
    frames: &[usize],
    out: &mut impl Write,
) -> anyhow::Result<()> {
    let names: Vec<String> = names.iter().map(|name| csv_field(name)).collect();
    writeln!(out, "frame,joint,x,y,z")?;
    for_each_frame(source, frames, names.len(), |frame, positions| {
        for (name, position) in names.iter().zip(positions) {
            writeln!(
                out,
                "{frame},{name},{},{},{}",
                position.x, position.y, position.z
            )?;
        }
        Ok(())
    })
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
    frame_time: f64,
    names: &[String],
    source: &mut PointSource,
    frames: &[usize],
    out: &mut impl Write,
) -> anyhow::Result<()> {
    let file = serde_json::to_string(&path.display().to_string())?;
    let point_count = names.len();
    let names = serde_json::to_string(names)?;
    write!(
        out,
        "{{\"file\":{file},\"frame_time\":{frame_time},\"joints\":{names},\"frames\":["
    )?;
    let mut first = true;
    for_each_frame(source, frames, point_count, |frame, positions| {
        let separator = if first { "" } else { "," };
        first = false;
        write!(out, "{separator}\n{{\"frame\":{frame},\"positions\":[")?;
        for (point, position) in positions.iter().enumerate() {
            let separator = if point == 0 { "" } else { "," };
            write!(
                out,
                "{separator}[{},{},{}]",
                position.x, position.y, position.z
            )?;
        }
        write!(out, "]}}")
    })?;
    writeln!(out, "\n]}}")?;
    Ok(())
}
