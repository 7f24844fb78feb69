//! `kinema render`: the viewer's renderer, offscreen. What it makes is decided once
//! (`Rendering`): a PNG of one moment, a strobe, a video, GIF or PNG sequence
//! (`super::export`), a library's contact sheet (`super::contact_sheet`) or the timing
//! table (`--bench`).

use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;

use super::render_args::{
    DEFAULT_SIZE, RenderArgs, apply_camera, apply_view, check_frame, medians, moment_text,
    write_image,
};
use super::rendering::{Moment, Rendering};

use crate::headless::Headless;
use crate::motion_file::MotionFile;
use crate::pose::TranslationMode;
use crate::render::AdapterPreference;
use crate::stage::{BoneStyle, Character, Stage, StageOptions};

pub fn run(args: &RenderArgs) -> anyhow::Result<ExitCode> {
    match Rendering::decide(args)? {
        Rendering::Grid(output) => super::contact_sheet::run(args, output),
        Rendering::Bench => with_motion(args, |character| bench(character, args)),
        Rendering::Export { format, output } => with_motion(args, |character| {
            super::export::run(character, args, output, format)
        }),
        Rendering::Strobe { count, output } => with_motion(args, |character| {
            if let Some(range) = args.frames {
                let frame_count = character.evaluator.frame_count();
                check_frame(range.end_exclusive - 1, frame_count, &args.file)?;
            }
            let headless = headless_for(character, args)?;
            super::render_strobe::render_strobe(headless, args, count, output)
        }),
        Rendering::Image { moment, output } => {
            with_motion(args, |character| image(character, args, moment, output))
        }
    }
}

/// `render` on the motion of `args.file`; a failure to exit with when the file does not
/// open (its error printed the compiler way).
fn with_motion(
    args: &RenderArgs,
    render: impl FnOnce(Character) -> anyhow::Result<ExitCode>,
) -> anyhow::Result<ExitCode> {
    match open_character(args)? {
        Some(character) => render(character),
        None => Ok(ExitCode::FAILURE),
    }
}

/// The motion to render, on its character when `--character` names one; `None` when the
/// file did not open (the error is printed).
fn open_character(args: &RenderArgs) -> anyhow::Result<Option<Character>> {
    let Some(bvh) = super::args::take_or_report(&args.file, args.take.take.as_deref()) else {
        return Ok(None);
    };
    let mode: TranslationMode = args.translation.into();
    let file = MotionFile::from_path(args.file.clone(), bvh);
    let character = match &args.character {
        Some(path) => {
            crate::on_character::OnCharacter::open(
                path,
                crate::config::character_maps_dir().as_deref(),
            )?
            .retarget(&file, 0, args.up, mode)?
            .0
        }
        None => Character::new(file, 0, args.up, mode)
            .with_context(|| format!("{}: inconsistent skeleton", args.file.display()))?,
    };
    Ok(Some(character))
}

/// The offscreen renderer of a single image or a strobe: the look, overlays and crowd asked
/// for, the view preset applied.
fn headless_for(character: Character, args: &RenderArgs) -> anyhow::Result<Headless> {
    let size = args.size.unwrap_or(DEFAULT_SIZE);
    let options = StageOptions {
        copies: args.copies as usize,
        // A single image at a frame or time shows exactly that moment; past the end clamps.
        wrap: crate::pose::Wrap::Clamp,
        look: args.look.look(),
        onion: args.overlays.onion(),
        trails: args.overlays.trails(character.evaluator.rig())?,
        ..StageOptions::default()
    };
    let mut headless = Headless::new(
        AdapterPreference::Hardware,
        Stage::new(vec![character]),
        options,
        size.width,
        size.height,
        args.msaa,
    )?;
    apply_view(&mut headless.camera, args);
    headless.fk_on_gpu = args.fk == super::args::Fk::Gpu;
    Ok(headless)
}

/// One PNG of `moment`, framed around what it shows (the ghosts and trails too).
fn image(
    character: Character,
    args: &RenderArgs,
    moment: Moment,
    output: &Path,
) -> anyhow::Result<ExitCode> {
    let frame_time = character.evaluator.frame_time();
    let (seconds, frame) = match moment {
        Moment::Time(seconds) => (seconds, None),
        Moment::Frame(frame) => {
            check_frame(frame, character.evaluator.frame_count(), &args.file)?;
            (frame as f64 * frame_time, Some(frame))
        }
    };
    let name = character.name().to_owned();
    let mut headless = headless_for(character, args)?;
    let shown = headless.stage.times_shown(seconds, &headless.options);
    headless.fit_moments(&shown);
    apply_camera(&mut headless, args.camera);
    headless.label = args.look.label(&name, &moment_text(seconds, frame));
    let image = headless.render(seconds)?;
    write_image(&image, output, &headless)
}

/// Times frames at 1, 100, 1,000 and 10,000 copies with FK on the CPU and on the GPU, side by
/// side: CPU time (posing and instances, or with GPU FK writing the frame positions and
/// recording the compute pass; then upload and encoding) and GPU time (submission to
/// completion), as medians.
fn bench(character: Character, args: &RenderArgs) -> anyhow::Result<ExitCode> {
    let name = character.name().to_owned();
    let joints = character.evaluator.rig().joint_count();
    let duration = character.evaluator.duration().max(1e-3);
    let size = args.size.unwrap_or(DEFAULT_SIZE);
    let look = args.look.look();
    let mut headless = Headless::new(
        AdapterPreference::Hardware,
        Stage::new(vec![character]),
        StageOptions {
            look,
            ..StageOptions::default()
        },
        size.width,
        size.height,
        args.msaa,
    )?;
    println!(
        "kinema render --bench: {name} ({joints} joints, {:?}), {}x{}, {}",
        look.bones,
        size.width,
        size.height,
        headless.gpu.describe()
    );
    println!(
        "{:>7} {:>10} | {:>9} {:>9} {:>9} {:>9} | {:>9} {:>9} {:>9} {:>9}",
        "", "", "CPU FK", "", "", "", "GPU FK", "", "", ""
    );
    println!(
        "{:>7} {:>10} | {:>9} {:>9} {:>9} {:>9} | {:>9} {:>9} {:>9} {:>9}",
        "copies",
        "instances",
        "pose ms",
        "encode ms",
        "CPU ms",
        "GPU ms",
        "pose ms",
        "encode ms",
        "CPU ms",
        "GPU ms"
    );
    // Lavapipe takes seconds for one frame of 10,000 bodies (30 million vertices).
    let most = if look.bones == BoneStyle::Body {
        1000
    } else {
        10_000
    };
    for copies in [1usize, 100, 1000, 10_000]
        .into_iter()
        .filter(|&c| c <= most)
    {
        headless.options.copies = copies;
        let bounds = headless.stage.bounds(copies);
        headless
            .camera
            .fit(&bounds, size.width as f32 / size.height as f32);
        apply_camera(&mut headless, args.camera);
        // Fewer frames where lavapipe takes seconds for one.
        let frames = if copies >= 10_000 { 13 } else { 33 };
        let mut columns = Vec::new();
        let mut instances = 0;
        for fk_on_gpu in [false, true] {
            headless.fk_on_gpu = fk_on_gpu;
            let mut samples = Vec::new();
            for i in 0..frames {
                let timing = headless.draw(i as f64 * duration / frames as f64);
                let timing = match timing {
                    Ok(timing) => timing,
                    Err(error) if fk_on_gpu => {
                        println!("GPU FK: {error}");
                        break;
                    }
                    Err(error) => return Err(error.into()),
                };
                if i >= 3 {
                    samples.push(timing);
                }
            }
            if fk_on_gpu && let Some(reason) = headless.posing().fallback() {
                // The CPU posed these frames: they are not the GPU's column.
                println!("GPU FK {reason}");
                samples.clear();
            }
            if !fk_on_gpu {
                instances = headless.figures.bone_instance_count()
                    + headless.figures.joint_instance_count();
            }
            columns.push(medians(&samples));
        }
        let cell = |column: &Option<[f64; 4]>, i: usize| match column {
            Some(values) => format!("{:>9.3}", values[i]),
            None => format!("{:>9}", "-"),
        };
        let row = |column: &Option<[f64; 4]>| {
            (0..4)
                .map(|i| cell(column, i))
                .collect::<Vec<_>>()
                .join(" ")
        };
        println!(
            "{copies:>7} {instances:>10} | {} | {}",
            row(&columns[0]),
            row(&columns[1])
        );
    }
    Ok(ExitCode::SUCCESS)
}
