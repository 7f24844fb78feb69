//! `kinema render DIR --grid -o sheet.png`: a library's overview, every clip under the folder
//! at one moment in one image, laid out as the library view lays out its tiles; with `-o
//! sheet.mp4|.webm|.gif`, the same playing, through the export. Files that fail are listed on
//! stderr (`path:line:col: error: …`) and left out of the sheet. Each clip carries its name
//! under its cell, as in the library view; `--label` adds a caption in the corner.

use std::path::Path;
use std::process::ExitCode;

use anyhow::bail;

use super::render_args::{DEFAULT_SIZE, RenderArgs, apply_camera, apply_view, write_image};
use super::rendering::SheetOutput;
use crate::export::{Format, Job, TimeRange};
use crate::headless::Headless;
use crate::library::grid::{self, arrange};
use crate::library::{LibraryLoader, find_motion_files, load::default_workers};
use crate::render::AdapterPreference;
use crate::render::text::{Label, PlacedName};
use crate::stage::{Stage, StageOptions};

pub fn run(args: &RenderArgs, made: SheetOutput<'_>) -> anyhow::Result<ExitCode> {
    let found = find_motion_files(std::slice::from_ref(&args.file))?;
    for skipped in &found.skipped {
        eprintln!("kinema render: skipped {skipped}");
    }
    let count = found.files.len();
    let mut loader = LibraryLoader::start(found.files, default_workers(), || {});
    let mut slots: Vec<Option<crate::stage::Character>> = (0..count).map(|_| None).collect();
    let mut failed = 0;
    while !loader.finished() {
        for (index, loaded) in loader.poll() {
            match loaded {
                Ok(character) => slots[index] = Some(character),
                Err(error) => {
                    eprintln!("{error}");
                    failed += 1;
                }
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    // In the order of the paths, whatever order they finished in: the same sheet each run.
    let characters: Vec<_> = slots.into_iter().flatten().collect();
    if characters.is_empty() {
        bail!(
            "none of the {count} files under {} could be read",
            args.file.display()
        );
    }
    let shown = characters.len();
    let names: Vec<String> = characters.iter().map(|c| c.name().to_owned()).collect();
    let mut stage = Stage::new(characters);
    let cells = arrange(&mut stage, 0);
    let seconds = args.time.unwrap_or(0.0);
    if !seconds.is_finite() {
        bail!("--time must be a finite number of seconds");
    }
    let options = StageOptions {
        wrap: crate::pose::Wrap::Loop,
        look: args.look.look(),
        ..StageOptions::default()
    };
    if let SheetOutput::Video(output, format) = made {
        return video(stage, options, args, output, format);
    }
    let size = args.size.unwrap_or(DEFAULT_SIZE);
    let mut headless = Headless::new(
        AdapterPreference::Hardware,
        stage,
        options,
        size.width,
        size.height,
        args.msaa,
    )?;
    // The library view's grid, seen as it sees it, every row in the picture.
    let aspect = size.width as f32 / size.height.max(1) as f32;
    grid::frame(&mut headless.camera, &cells, aspect, usize::MAX);
    if args.view.is_some() {
        apply_view(&mut headless.camera, args);
        headless.fit_moments(&[seconds]);
    }
    apply_camera(&mut headless, args.camera);
    headless.label = Some(names_under_cells(&headless, &cells, &names, args, seconds));
    let SheetOutput::Sheet(output) = made else {
        return bench(headless, shown);
    };
    headless.fk_on_gpu = args.fk == super::args::Fk::Gpu;
    let image = headless.render(seconds)?;
    eprintln!(
        "kinema render: {shown} clips{}",
        if failed > 0 {
            format!(", {failed} left out (errors above)")
        } else {
            String::new()
        }
    );
    write_image(&image, output, &headless)
}

/// Each clip's name under its cell, as the library view writes it, and `--label`'s text in
/// the corner if given.
fn names_under_cells(
    headless: &Headless,
    cells: &[grid::Cell],
    names: &[String],
    args: &RenderArgs,
    seconds: f64,
) -> Label {
    let size = glam::Vec2::new(headless.width() as f32, headless.height() as f32);
    let radius = headless.stage.scene_radius(1, &headless.camera);
    let floor = headless.stage.floor_height();
    let placed = cells
        .iter()
        .zip(names)
        .filter_map(|(cell, name)| {
            let (middle, width) =
                cell.name_on_screen(floor, |point| headless.camera.project(point, size, radius))?;
            Some(PlacedName {
                text: name.clone(),
                at: [middle.x, middle.y + 2.0],
                width,
            })
        })
        .collect();
    let caption = args.look.label(
        &args.file.display().to_string(),
        &super::render_args::moment_text(seconds, None),
    );
    Label {
        text: caption
            .as_ref()
            .map_or_else(String::new, |c| c.text.clone()),
        color: args.look.look().theme.text_color(),
        names: placed,
    }
}

/// `--grid --bench`: a frame of the whole library playing, as the library view draws it, with
/// FK on the CPU and on the GPU side by side (medians of 30 frames over the longest clip).
fn bench(mut headless: Headless, clips: usize) -> anyhow::Result<ExitCode> {
    let duration = headless.stage.duration().max(1e-3);
    println!(
        "kinema render --grid --bench: {clips} clips, {}x{}, {}",
        headless.width(),
        headless.height(),
        headless.gpu.describe()
    );
    println!(
        "{:>6} | {:>9} {:>9} {:>9} {:>9}",
        "FK", "pose ms", "encode ms", "CPU ms", "GPU ms"
    );
    const FRAMES: usize = 33;
    for fk_on_gpu in [false, true] {
        headless.fk_on_gpu = fk_on_gpu;
        let mut samples = Vec::new();
        for i in 0..FRAMES {
            let timing = headless.draw(i as f64 * duration / FRAMES as f64)?;
            // The first frames warm up (the GPU's tables go up on the first).
            if i >= 3 {
                samples.push(timing);
            }
        }
        if fk_on_gpu && let Some(reason) = headless.posing().fallback() {
            // The CPU posed these frames: they are not the GPU's row.
            println!("GPU FK {reason}");
            continue;
        }
        let name = if fk_on_gpu { "GPU" } else { "CPU" };
        if let Some(values) = super::render_args::medians(&samples) {
            println!(
                "{name:>6} | {:>9.3} {:>9.3} {:>9.3} {:>9.3}",
                values[0], values[1], values[2], values[3]
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The library playing as a video: every tile on one clock from `--start` to `--end` (default
/// the longest clip), from the sheet's camera, still or turning (`--turntable`).
fn video(
    stage: Stage,
    options: StageOptions,
    args: &RenderArgs,
    output: &Path,
    format: Format,
) -> anyhow::Result<ExitCode> {
    let frame_time = stage
        .longest()
        .map_or(1.0 / 30.0, |c| c.evaluator.frame_time());
    let range = TimeRange::new(
        args.start.unwrap_or(0.0),
        args.end.unwrap_or(stage.duration().max(frame_time)),
    )?;
    let (fps, size) = super::export::rate_and_size(args, format, frame_time);
    // The sheet's angles: from higher up than for one clip.
    let mut camera = super::export::camera_settings(
        args,
        crate::camera::OrbitCamera {
            yaw: 0.0,
            pitch: grid::VIEW_PITCH_DEGREES.to_radians(),
            orthographic: true,
            ..Default::default()
        },
    )?;
    // A grid is held still: the rule that follows a travelling clip is for one clip.
    camera.follow_when_travelling = false;
    let job = Job {
        camera,
        fps,
        size: (size.width, size.height),
        samples: args.msaa,
        fk_on_gpu: args.fk == super::args::Fk::Gpu,
        ..Job::new(stage, options, range, format, output.to_owned())
    };
    super::export::run_job(job)
}
