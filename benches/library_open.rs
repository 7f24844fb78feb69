//! Opening a library of 2,000 files (`scripts/make-library`: the corpus and wild files linked
//! again and again): the time from the first file queued to the last one's tile ready (parsed,
//! FK-cached, bounded, as the library view holds it), and the peak memory against the target
//! of 1.5× the motion data as f32 (#22; it was 1.5× + 100 MB), and the time against 1.5 s.
//! `cargo bench --bench library_open`.
//!
//! As in `info_memory`, the loading runs in a fresh child process so its peak RSS is its own.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

const MEASURE_ENV: &str = "KINEMA_MEASURE_LIBRARY";
const FILES: usize = 2000;

fn main() {
    if let Some(dir) = std::env::var_os(MEASURE_ENV) {
        measure(PathBuf::from(dir));
        return;
    }
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if !filter.is_empty() && !filter.iter().any(|f| "library_open".contains(f.as_str())) {
        return;
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("library-2000");
    let script = kinema_testkit::repo_dir().join("scripts/make-library");
    let made = Command::new("bash")
        .arg(&script)
        .arg(&dir)
        .arg(FILES.to_string())
        .status()
        .unwrap();
    assert!(made.success(), "scripts/make-library failed");
    let numbers = kinema_testkit::measure::numbers_from_child(MEASURE_ENV, &dir);
    let [seconds, motion_mb, files_mb, loaded, peak_kb, cpu] = numbers[..] else {
        panic!("unexpected output: {numbers:?}");
    };
    let peak_mb = peak_kb * 1024.0 / 1e6;
    let target_mb = 1.5 * motion_mb;
    let workers = kinema::library::load::default_workers();
    println!("library of {FILES} files ({files_mb:.0} MB of BVH text), {workers} workers:");
    println!(
        "  open      {seconds:8.2} s    target <= 1.5 s ({loaded} tiles; {cpu:.2} s of CPU on {workers} cores)"
    );
    println!(
        "  peak RSS  {peak_mb:8.1} MB   target <= {target_mb:.1} MB   ({motion_mb:.1} MB of f32 motion, {:.2}x)",
        peak_mb / motion_mb
    );
}

/// Loads every file of `dir` as the library view does; prints the seconds, the motion's f32
/// MB, the files' MB, the tiles loaded and this process's peak RSS in KB.
fn measure(dir: PathBuf) {
    let started = Instant::now();
    let found = kinema::library::find_motion_files(&[dir]).unwrap();
    let files_mb: u64 = found
        .files
        .iter()
        .map(|f| std::fs::metadata(f).map_or(0, |m| m.len()))
        .sum();
    let mut loader = kinema::library::LibraryLoader::start(
        found.files,
        kinema::library::load::default_workers(),
        || {},
    );
    let mut characters = Vec::new();
    while !loader.finished() {
        for (_, loaded) in loader.poll() {
            characters.extend(loaded.ok());
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let seconds = started.elapsed().as_secs_f64();
    let motion_bytes: usize = characters
        .iter()
        // The files' channel values as f32 (tiles let them go once the evaluator has its).
        .map(|c: &kinema::stage::Character| {
            c.evaluator.frame_count() * c.evaluator.rig().channel_count() * 4
        })
        .sum();
    let peak_kb = kinema_testkit::measure::peak_rss_kb(kinema_testkit::measure::Whose::Mine);
    let cpu = kinema_testkit::measure::cpu_seconds(kinema_testkit::measure::Whose::Mine);
    println!(
        "{seconds} {} {} {} {peak_kb} {cpu}",
        motion_bytes as f64 / 1e6,
        files_mb as f64 / 1e6,
        characters.len()
    );
}
