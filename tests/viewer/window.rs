//! The real window under Xvfb: start `kinema` on a corpus file, take screenshots, press keys
//! with xdotool, and check that the skeleton moves while playing, stands still while paused,
//! and that → steps exactly one frame. The test starts its own Xvfb (package `xvfb`; the
//! test command installs it with `xdotool` and `x11-apps` for `xwd`).

use crate::common;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

use common::Xvfb;
use std::sync::mpsc;
use std::time::Duration;

struct Kinema {
    process: Child,
    frames: mpsc::Receiver<usize>,
    /// Everything it wrote to stderr but its frame reports.
    said: std::sync::Arc<std::sync::Mutex<Vec<String>>>,
}

impl Drop for Kinema {
    fn drop(&mut self) {
        let _ = self.process.kill();
        let _ = self.process.wait();
    }
}

fn xdotool(display: &str, args: &[&str]) -> String {
    let output = Command::new("xdotool")
        .args(args)
        .env("DISPLAY", display)
        .output()
        .expect("xdotool (package xdotool)");
    assert!(
        output.status.success(),
        "xdotool {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).trim().to_owned()
}

/// The screen as RGB rows, from `xwd -root` (ZPixmap, 32 bits per pixel, as Xvfb gives).
fn screenshot(display: &str) -> (u32, u32, Vec<u8>) {
    let output = Command::new("xwd")
        .args(["-root", "-silent"])
        .env("DISPLAY", display)
        .output()
        .expect("xwd (package x11-apps)");
    assert!(output.status.success());
    let data = output.stdout;
    let field =
        |index: usize| u32::from_be_bytes(data[index * 4..index * 4 + 4].try_into().unwrap());
    let header_size = field(0) as usize;
    let (width, height) = (field(4), field(5));
    let byte_order = field(7);
    let bits_per_pixel = field(11);
    let bytes_per_line = field(12) as usize;
    let colormap_entries = field(19) as usize;
    assert_eq!(bits_per_pixel, 32, "expected a 32-bit screen");
    let pixels_start = header_size + colormap_entries * 12;
    let mut rgb = Vec::with_capacity((width * height * 3) as usize);
    for y in 0..height as usize {
        let row = &data[pixels_start + y * bytes_per_line..];
        for x in 0..width as usize {
            let p = &row[x * 4..x * 4 + 4];
            let value = if byte_order == 0 {
                u32::from_le_bytes(p.try_into().unwrap())
            } else {
                u32::from_be_bytes(p.try_into().unwrap())
            };
            rgb.extend_from_slice(&[(value >> 16) as u8, (value >> 8) as u8, value as u8]);
        }
    }
    (width, height, rgb)
}

/// Keeps the last screenshot as target/tmp/NAME for a look (the README's comes from it).
fn save_screenshot(rgb: &[u8], width: u32, height: u32, name: &str) {
    let pixels = rgb
        .chunks(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    let image = kinema::render::offscreen::Image {
        width,
        height,
        pixels,
    };
    image
        .save_png(&std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name))
        .unwrap();
}

fn differing_pixels(a: &[u8], b: &[u8]) -> usize {
    a.chunks(3)
        .zip(b.chunks(3))
        .filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 8))
        .count()
}

/// The latest frame number kinema reported, waiting up to `timeout` for one to arrive.
fn latest_frame(kinema: &Kinema, timeout: Duration) -> Option<usize> {
    let mut latest = kinema.frames.recv_timeout(timeout).ok();
    while let Ok(frame) = kinema.frames.try_recv() {
        latest = Some(frame);
    }
    latest
}

/// Starts `kinema ARGS` on `display`, reporting its frames; `config`: a settings folder of
/// its own (else the user's), with its caches in `config/cache` (else in one folder the
/// window tests share, never the user's).
fn launch(display: &str, args: &[&std::ffi::OsStr], config: Option<&std::path::Path>) -> Kinema {
    let mut command = Command::new(env!("CARGO_BIN_EXE_kinema"));
    command
        .args(args)
        .env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY")
        .env("KINEMA_LOG_FRAMES", "1")
        // The default log level, as a user launches it.
        .env_remove("RUST_LOG")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    match config {
        Some(config) => command
            .env("XDG_CONFIG_HOME", config)
            .env("XDG_CACHE_HOME", config.join("cache")),
        None => command.env(
            "XDG_CACHE_HOME",
            std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("window-cache"),
        ),
    };
    let mut process = command.spawn().unwrap();
    let stderr = process.stderr.take().unwrap();
    let (sender, frames) = mpsc::channel();
    let said = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let heard = said.clone();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if let Some(frame) = line
                .strip_prefix("kinema: frame ")
                .and_then(|rest| rest.split_whitespace().next()?.parse().ok())
            {
                let _ = sender.send(frame);
            } else {
                eprintln!("kinema: {line}");
                heard.lock().unwrap().push(line);
            }
        }
    });
    Kinema {
        process,
        frames,
        said,
    }
}

#[test]
fn the_window_plays_pauses_and_steps() {
    let xvfb = Xvfb::start();
    let display = xvfb.display.clone();
    let file = common::require_file!("corpus/cmu_jumping_jacks_animdraw.bvh");
    let kinema = launch(&display, &[file.as_os_str()], None);

    // xdotool matches WM_NAME, where the em dash may not survive: match around it.
    let title = format!(
        "^{} .+ Kinema$",
        common::file_name(&file).replace('.', "\\.")
    );
    let window = common::find_window(&display, &title, Duration::from_secs(60));
    xdotool(&display, &["windowfocus", "--sync", &window]);
    // A file opens playing. Let the first frames settle (load, layout).
    std::thread::sleep(Duration::from_millis(1000));
    let first_frame =
        latest_frame(&kinema, Duration::from_secs(10)).expect("kinema reports its frame");
    let (width, height, playing_a) = screenshot(&display);
    std::thread::sleep(Duration::from_millis(400));
    let (_, _, playing_b) = screenshot(&display);
    let moved = differing_pixels(&playing_a, &playing_b);
    assert!(
        moved > 200,
        "playing, the skeleton moves ({moved} pixels changed)"
    );

    xdotool(&display, &["key", "space"]);
    std::thread::sleep(Duration::from_millis(500));
    let paused_frame = latest_frame(&kinema, Duration::from_secs(5)).unwrap();
    assert!(paused_frame != first_frame, "time advanced while playing");
    let (_, _, stopped_a) = screenshot(&display);
    std::thread::sleep(Duration::from_millis(400));
    let (_, _, stopped_b) = screenshot(&display);
    assert_eq!(
        differing_pixels(&stopped_a, &stopped_b),
        0,
        "paused, nothing moves"
    );

    xdotool(&display, &["key", "Right"]);
    let stepped = latest_frame(&kinema, Duration::from_secs(5)).unwrap();
    assert_eq!(stepped, (paused_frame + 1) % 125, "→ steps one frame");
    std::thread::sleep(Duration::from_millis(400));
    let (_, _, after_step) = screenshot(&display);
    assert!(
        differing_pixels(&stopped_b, &after_step) > 20,
        "the step shows a different pose"
    );
    save_screenshot(&after_step, width, height, "window.png");
    drop(kinema);
    drop(xvfb);
}

/// A crowd drawn by FK on the GPU (`--fk gpu`) in the window: the same picture as FK on the
/// CPU at the same frame, and it moves when stepped.
#[test]
fn the_window_draws_a_crowd_with_fk_on_the_gpu_as_with_fk_on_the_cpu() {
    let xvfb = Xvfb::start();
    let display = xvfb.display.clone();
    let file = common::require_file!("corpus/cmu_jumping_jacks_animdraw.bvh");
    let config = kinema_testkit::fresh_dir(
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("window-fk-config"),
    );
    let title = format!(
        "^{} .+ Kinema$",
        common::file_name(&file).replace('.', "\\.")
    );
    // Paused on frame 6: the picture of one frame, whichever FK drew it.
    let shot = |fk: &str, steps: usize| {
        let kinema = launch(
            &display,
            &[
                file.as_os_str(),
                "--copies".as_ref(),
                "9".as_ref(),
                "--fk".as_ref(),
                fk.as_ref(),
            ],
            Some(&config),
        );
        let window = common::find_window(&display, &title, Duration::from_secs(60));
        xdotool(&display, &["windowfocus", "--sync", &window]);
        std::thread::sleep(Duration::from_millis(1000));
        // The frame shown, from kinema's reports (it reports each change).
        let mut frame =
            latest_frame(&kinema, Duration::from_secs(10)).expect("kinema reports its frame");
        let follow = |frame: &mut usize, wait: Duration| {
            let reported = latest_frame(&kinema, wait);
            *frame = reported.unwrap_or(*frame);
            reported.is_some()
        };
        // Paused once no frame comes for half a second; a key the X server lost (it happens
        // on a busy machine) is pressed again, here and below.
        for _attempt in 0..3 {
            xdotool(&display, &["key", "space"]);
            std::thread::sleep(Duration::from_millis(300));
            follow(&mut frame, Duration::from_millis(100));
            if !follow(&mut frame, Duration::from_millis(500)) {
                break;
            }
        }
        for _attempt in 0..3 {
            xdotool(&display, &["key", "Home"]);
            let deadline = std::time::Instant::now() + Duration::from_secs(4);
            while frame != 0 && std::time::Instant::now() < deadline {
                follow(&mut frame, Duration::from_millis(500));
            }
            if frame == 0 {
                break;
            }
        }
        // Each key once its frame is shown: egui counts a key pressed twice in one frame once.
        for step in 1..=steps {
            for _attempt in 0..3 {
                std::thread::sleep(Duration::from_millis(200));
                xdotool(&display, &["key", "Right"]);
                let deadline = std::time::Instant::now() + Duration::from_secs(4);
                while frame < step && std::time::Instant::now() < deadline {
                    follow(&mut frame, Duration::from_millis(500));
                }
                if frame >= step {
                    break;
                }
            }
        }
        std::thread::sleep(Duration::from_millis(800));
        follow(&mut frame, Duration::from_millis(500));
        let frame = Some(frame);
        let shot = screenshot(&display);
        drop(kinema);
        // Wait until the window is gone before the next one looks for its title.
        std::thread::sleep(Duration::from_millis(500));
        (frame, shot)
    };
    let (cpu_frame, (width, height, cpu)) = shot("cpu", 6);
    let (gpu_frame, (_, _, gpu)) = shot("gpu", 6);
    assert_eq!(cpu_frame, Some(6));
    assert_eq!(gpu_frame, Some(6));
    let allowed = (width as f64 * height as f64 * 0.002) as usize;
    let differing = differing_pixels(&cpu, &gpu);
    save_screenshot(&gpu, width, height, "window-fk-gpu.png");
    assert!(
        differing <= allowed,
        "--fk gpu differs from --fk cpu in {differing} pixels (at most {allowed}); see target/tmp/window-fk-gpu.png"
    );
    let (later_frame, (_, _, later)) = shot("gpu", 16);
    assert_eq!(later_frame, Some(16));
    let moved = differing_pixels(&gpu, &later);
    assert!(
        moved > allowed,
        "frame 16 on the GPU moved only {moved} pixels"
    );
    drop(xvfb);
}

#[test]
fn a_clean_launch_prints_nothing() {
    let xvfb = Xvfb::start();
    let display = xvfb.display.clone();
    let file = common::require_file!("corpus/cmu_jumping_jacks_animdraw.bvh");
    let config = kinema_testkit::fresh_dir(
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("window-quiet-config"),
    );
    let kinema = launch(&display, &[file.as_os_str()], Some(&config));
    let title = format!(
        "^{} .+ Kinema$",
        common::file_name(&file).replace('.', "\\.")
    );
    common::find_window(&display, &title, Duration::from_secs(60));
    // Playing for a while: the first frames, the surface, egui's renderer, FK.
    latest_frame(&kinema, Duration::from_secs(10)).expect("kinema reports its frame");
    std::thread::sleep(Duration::from_millis(1500));
    latest_frame(&kinema, Duration::from_secs(5)).expect("still playing");
    let said = kinema.said.lock().unwrap().clone();
    assert!(
        said.is_empty(),
        "a launch with nothing wrong prints nothing at the default log level, but: {said:#?}"
    );
    // Once the view drew with all its pipelines, they were kept for the next launch.
    let kept = config.join("cache/kinema");
    let names = kinema_testkit::file_names(&kept);
    assert!(
        names
            .iter()
            .any(|name| name.starts_with("wgpu_pipeline_cache_vulkan")),
        "the pipeline cache in {}: {names:?}",
        kept.display()
    );
}
