//! Export speed: 300 frames of a CMU walk at 640x360 on the software adapter (lavapipe),
//! encoded as a GIF into memory, pipelined (readback ring + encoder thread, what `kinema
//! render -o clip.gif` does) against one frame at a time (render, wait, read, encode). Both
//! in one run, on one GPU context, so the ratio is fair; with the default look and without
//! shadows. Target: pipelined ≥ 1.8× faster.
//!
//! `cargo bench --bench export`; criterion reports frames/s (its "elem/s"). A plain pass of
//! each case first prints frames/s, the encoder's share and CPU time over wall time: on two
//! cores lavapipe's rasteriser threads and the encoder share the same CPUs, which bounds what
//! overlapping can gain.

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kinema::export::gif::{GifSink, Palette};
use kinema::export::{
    CameraSettings, ExportError, FrameSink, Pipelining, Shot, TimeRange, render_frames,
    sample_frames,
};
use kinema::headless::Headless;
use kinema::motion_file::MotionFile;
use kinema::pose::{TranslationMode, Wrap};
use kinema::render::AdapterPreference;
use kinema::render::offscreen::Image;
use kinema::stage::{Character, Stage, StageOptions, UpChoice};

const FRAMES: usize = 300;
const FPS: f64 = 60.0;
const SIZE: (u32, u32) = (640, 360);

/// Pipelined and sequential GIF export, and the pipeline with a sink that does nothing: how
/// fast rendering and readback alone go, the ceiling for any encoder.
const CASES: [(&str, Pipelining, bool); 3] = [
    ("pipelined", Pipelining::Overlapped, true),
    ("sequential", Pipelining::Sequential, true),
    ("render_only", Pipelining::Overlapped, false),
];

fn headless() -> Headless {
    let path = kinema_testkit::file("corpus/cmu_12_01_walk_crlf.bvh")
        .expect("cmu_12_01_walk_crlf.bvh is vendored in tests/data");
    let bvh = kinema_bvh::load(&path).expect("the vendored walk parses");
    let file = MotionFile::from_path(path, bvh);
    let character = Character::new(file, 0, UpChoice::Auto, TranslationMode::Auto)
        .expect("the vendored walk has a consistent skeleton");
    let options = StageOptions {
        // 300 frames at 60 fps is 5 s; the walk is 4.4 s, so it loops rather than stands.
        wrap: Wrap::Loop,
        ..StageOptions::default()
    };
    let headless = Headless::new(
        AdapterPreference::Software,
        Stage::new(vec![character]),
        options,
        SIZE.0,
        SIZE.1,
        1,
    )
    .expect("a Vulkan adapter: mesa-vulkan-drivers (lavapipe)");
    eprintln!("export bench on {}", headless.gpu.describe());
    headless
}

/// The looks measured: the default (shadows from a 5×5-filtered shadow map, which lavapipe
/// spends most of a frame on) and without shadows (the contact shadow only).
const LOOKS: [(&str, bool); 2] = [("shadows", true), ("no_shadows", false)];

fn export(c: &mut Criterion) {
    let mut headless = headless();
    let range = TimeRange::new(0.0, FRAMES as f64 / FPS).expect("a non-empty range");
    let shot = Shot::plan(&headless, &CameraSettings::default(), range, FPS);
    assert_eq!(shot.times.len(), FRAMES);
    let never = AtomicBool::new(false);

    for (look, shadows) in LOOKS {
        headless.options.look.shadows = shadows;
        let samples = sample_frames(&mut headless, &shot, 8, &never).expect("sample frames render");
        let palette = Palette::from_samples(&samples);
        // Returns the time the sink spent encoding.
        let mut run = |pipelining: Pipelining, encode: bool| {
            let sink: Box<dyn FrameSink> = if encode {
                Box::new(
                    GifSink::new(Vec::new(), SIZE.0, SIZE.1, FPS, palette.clone())
                        .expect("a GIF of this size"),
                )
            } else {
                Box::new(Discard)
            };
            let spent = Arc::new(Mutex::new(Duration::ZERO));
            let timed = Timed {
                sink,
                spent: spent.clone(),
            };
            render_frames(
                &mut headless,
                &shot,
                Box::new(timed),
                pipelining,
                &|_, _| {},
                &never,
            )
            .expect("the export runs");
            *spent.lock().expect("the sink is done with it")
        };
        // One pass of each outside criterion, for a plain frames/s line and where the time
        // goes: the sink's own share, and CPU time over wall time (2.0 is both cores busy).
        for (name, pipelining, encode) in CASES {
            let cpu_before = cpu_seconds();
            let started = Instant::now();
            let encoding = run(pipelining, encode);
            let seconds = started.elapsed().as_secs_f64();
            let cpu = cpu_seconds() - cpu_before;
            eprintln!(
                "{look}/{name}: {FRAMES} frames in {seconds:.2} s, {:.1} frames/s; encoding {:.2} ms/frame; CPU {:.2}x wall",
                FRAMES as f64 / seconds,
                encoding.as_secs_f64() * 1e3 / FRAMES as f64,
                cpu / seconds
            );
        }

        let mut group = c.benchmark_group(format!("export_300_frames_640x360_gif_{look}"));
        group
            .sample_size(10)
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(if shadows { 25 } else { 8 }))
            .throughput(Throughput::Elements(FRAMES as u64));
        for (name, pipelining, encode) in CASES {
            group.bench_function(name, |b| b.iter(|| run(pipelining, encode)));
        }
        group.finish();
    }
}

/// Takes frames and does nothing with them.
struct Discard;

impl FrameSink for Discard {
    fn frame(&mut self, _: &Image) -> Result<(), ExportError> {
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<(), ExportError> {
        Ok(())
    }
}

/// A sink that adds up the time another spends.
struct Timed {
    sink: Box<dyn FrameSink>,
    spent: Arc<Mutex<Duration>>,
}

impl FrameSink for Timed {
    fn frame(&mut self, image: &Image) -> Result<(), ExportError> {
        let started = Instant::now();
        let result = self.sink.frame(image);
        if let Ok(mut spent) = self.spent.lock() {
            *spent += started.elapsed();
        }
        result
    }

    fn finish(self: Box<Self>) -> Result<(), ExportError> {
        self.sink.finish()
    }
}

/// User plus system CPU time of this process so far.
fn cpu_seconds() -> f64 {
    // SAFETY: getrusage only writes the struct it is given.
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_SELF, &mut usage);
        usage
    };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

criterion_group!(benches, export);
criterion_main!(benches);
