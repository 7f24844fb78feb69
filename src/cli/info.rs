//! `kinema info FILE [--json]`: what a file holds, in text or JSON.

use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use serde::Serialize;

use crate::analysis::{Stature, Units, motion_bounds, motion_notes, stature};
use crate::pose::{Rig, TranslationMode, TranslationRule};

#[derive(Serialize)]
struct Info {
    file: String,
    /// What the file is: BVH, glTF or FBX.
    format: &'static str,
    /// The units and up axis the file says it is in (an FBX scene's settings, a glTF's
    /// metres and Y up); null where it says none (a BVH: see the guesses).
    file_unit_metres: Option<f32>,
    file_up_axis: Option<&'static str>,
    /// The file's takes (an FBX file's animation stacks) and the one read (`--take`).
    takes: Vec<String>,
    take: Option<String>,
    /// What the reader said of the file (an FBX without animation, say).
    notes: Vec<String>,
    joints: usize,
    end_sites: usize,
    channels: usize,
    frames: usize,
    frame_time: f64,
    fps: f64,
    duration_seconds: f64,
    roots: Vec<String>,
    bounds: BoundsJson,
    /// Height of the figure along the up axis, in file units.
    height: f32,
    units_guess: &'static str,
    up_axis_guess: &'static str,
    translation: TranslationJson,
    warnings: Vec<WarningJson>,
    /// What FK found odd in the motion (no line: it is about values, not text).
    motion_warnings: Vec<String>,
}

/// How each joint with position channels combines them with OFFSET.
#[derive(Serialize)]
struct TranslationJson {
    mode: &'static str,
    /// Joints whose position channels replace OFFSET, in file order.
    replace: Vec<String>,
    /// Joints whose position channels are added to OFFSET, in file order.
    add: Vec<String>,
}

impl TranslationJson {
    fn new(rig: &Rig, mode: TranslationMode) -> TranslationJson {
        let mut translation = TranslationJson {
            mode: mode.name(),
            replace: Vec::new(),
            add: Vec::new(),
        };
        for (joint, rule) in rig.translation_rules(mode) {
            let name = rig.point_names()[joint].clone();
            match rule {
                TranslationRule::Replace => translation.replace.push(name),
                TranslationRule::Add => translation.add.push(name),
            }
        }
        translation
    }
}

#[derive(Serialize)]
struct BoundsJson {
    min: [f32; 3],
    max: [f32; 3],
}

#[derive(Serialize)]
struct WarningJson {
    line: usize,
    column: usize,
    message: String,
}

pub fn run(
    path: &Path,
    json: bool,
    mode: TranslationMode,
    take: Option<&str>,
) -> anyhow::Result<ExitCode> {
    let Some(imported) = super::args::import_or_report(path, take) else {
        return Ok(ExitCode::FAILURE);
    };
    let bvh = &imported.bvh;
    let rig = Rig::new(bvh.skeleton(), bvh.motion())
        .with_context(|| format!("{}: inconsistent skeleton", path.display()))?;
    let bounds = motion_bounds(&rig, bvh.motion(), mode);
    let Stature {
        up, height, units, ..
    } = stature(&rig, bvh.motion(), mode);
    let motion = bvh.motion();
    let info = Info {
        file: path.display().to_string(),
        format: imported.format.name(),
        file_unit_metres: imported.source.metres_per_unit,
        file_up_axis: imported.source.up.map(|up| up.name()),
        take: imported.take.map(|take| imported.takes[take].clone()),
        takes: imported.takes.clone(),
        notes: imported.notes.clone(),
        joints: bvh.skeleton().joints().len(),
        end_sites: bvh.skeleton().end_sites().len(),
        channels: motion.channel_count(),
        frames: motion.frame_count(),
        frame_time: motion.frame_time(),
        fps: motion.frames_per_second(),
        duration_seconds: motion.duration_seconds(),
        roots: bvh
            .skeleton()
            .roots()
            .map(|root| bvh.skeleton().joints()[root].name().to_owned())
            .collect(),
        bounds: BoundsJson {
            min: bounds.min.to_array(),
            max: bounds.max.to_array(),
        },
        height,
        units_guess: units.name(),
        up_axis_guess: up.name(),
        translation: TranslationJson::new(&rig, mode),
        motion_warnings: motion_notes(&rig, bvh.motion()),
        warnings: bvh
            .warnings()
            .iter()
            .map(|warning| WarningJson {
                line: warning.line(),
                column: warning.column(),
                message: warning.kind().to_string(),
            })
            .collect(),
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&info)?);
    } else {
        print_text(&info, units);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_text(info: &Info, units: Units) {
    let [x0, y0, z0] = info.bounds.min;
    let [x1, y1, z1] = info.bounds.max;
    println!("file:        {} ({})", info.file, info.format);
    if let (Some(metres), Some(up)) = (info.file_unit_metres, info.file_up_axis) {
        println!("file space:  1 unit = {metres} m, {up} up (as the file says)");
    }
    if !info.takes.is_empty() {
        let shown = info.take.as_deref().unwrap_or("none");
        println!(
            "takes:       {} (this is {shown:?}; --take NAME|N)",
            kinema_core::import::list_takes(&info.takes)
        );
    }
    for note in &info.notes {
        println!("note:        {note}");
    }
    println!(
        "joints:      {} ({} End Sites)",
        info.joints, info.end_sites
    );
    println!("channels:    {}", info.channels);
    println!(
        "frames:      {} at {:.4} fps (frame time {} s), {:.3} s",
        info.frames, info.fps, info.frame_time, info.duration_seconds
    );
    println!("roots:       {}", info.roots.join(", "));
    println!(
        "bounds:      ({x0:.3}, {y0:.3}, {z0:.3}) to ({x1:.3}, {y1:.3}, {z1:.3}) over all frames"
    );
    let units = match units {
        Units::Unknown => "unknown".to_owned(),
        known => format!("probably {}", known.name()),
    };
    println!("height:      {:.3} file units; units: {units}", info.height);
    println!(
        "up axis:     {} (guessed from the pose)",
        info.up_axis_guess
    );
    println!(
        "translation: {} ({})",
        info.translation.mode,
        translation_summary(&info.translation)
    );
    let count = info.warnings.len() + info.motion_warnings.len();
    if count == 0 {
        println!("warnings:    none");
    } else {
        println!("warnings:    {count}");
        for warning in &info.warnings {
            println!("  {}:{}: {}", warning.line, warning.column, warning.message);
        }
        for warning in &info.motion_warnings {
            println!("  {warning}");
        }
    }
}

/// `replace: Hips; add: 143 joints (upperleg01.R, …)`, or `no position channels`.
fn translation_summary(translation: &TranslationJson) -> String {
    const NAMED: usize = 4;
    let mut parts = Vec::new();
    for (rule, joints) in [
        (TranslationRule::Replace, &translation.replace),
        (TranslationRule::Add, &translation.add),
    ] {
        let part = match joints.len() {
            0 => continue,
            1..=NAMED => format!("{}: {}", rule.name(), joints.join(", ")),
            count => format!(
                "{}: {count} joints ({}, …)",
                rule.name(),
                joints[..NAMED].join(", ")
            ),
        };
        parts.push(part);
    }
    if parts.is_empty() {
        "no position channels".to_owned()
    } else {
        parts.join("; ")
    }
}
