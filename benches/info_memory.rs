//! Peak memory and time of `kinema info` on a ~100 MB file of real CMU frames, against the
//! target of 1.5× the motion's f32 data plus 30 MB. `cargo bench --bench info_memory`.
//!
//! Peak resident memory is the child's `ru_maxrss`, read with getrusage(RUSAGE_CHILDREN)
//! after it exits: the same number `/usr/bin/time -v` prints. A forked child starts with its
//! parent's peak, so the measuring parent is a fresh, small copy of this program, not the
//! one that held the 100 MB file in memory.

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

const MEASURE_ENV: &str = "KINEMA_MEASURE_INFO";

fn main() {
    if let Some(path) = std::env::var_os(MEASURE_ENV) {
        measure(&PathBuf::from(path));
        return;
    }
    // `cargo bench` passes `--bench`; a filter that does not match this bench skips it.
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if !filter.is_empty() && !filter.iter().any(|f| "info_memory".contains(f.as_str())) {
        return;
    }
    const SOURCE: &str = "corpus/cmu_14_14_animdraw.bvh";
    let Some(source) = kinema_testkit::file(SOURCE) else {
        println!("skipped info_memory: {SOURCE} is only in ../shared, which is not here");
        return;
    };
    let source = std::fs::read(source).unwrap();
    let big = kinema_testkit::synthetic::repeat_motion_rows(&source, 100_000_000);
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cmu_repeated_100mb.bvh");
    std::fs::write(&path, &big).unwrap();
    let bvh = kinema_bvh::parse(&big).unwrap();
    let motion_mb = (bvh.motion().values().len() * 4) as f64 / 1e6;
    drop(bvh);
    drop(big);

    let numbers = kinema_testkit::measure::numbers_from_child(MEASURE_ENV, &path);
    let [peak_kb, seconds] = numbers[..] else {
        panic!("unexpected output: {numbers:?}");
    };
    let peak_mb = peak_kb * 1024.0 / 1e6;
    let target_mb = 1.5 * motion_mb + 30.0;
    let file_mb = std::fs::metadata(&path).unwrap().len() as f64 / 1e6;
    println!("kinema info on {file_mb:.1} MB ({motion_mb:.1} MB of f32 motion):");
    println!(
        "  peak RSS  {peak_mb:8.1} MB   target <= {target_mb:.1} MB   ({:.2}x motion)",
        peak_mb / motion_mb
    );
    println!("  wall time {seconds:8.3} s");
    println!(
        "  {}",
        if peak_mb <= target_mb {
            "within target"
        } else {
            "OVER TARGET"
        }
    );
    std::fs::remove_file(&path).ok();
}

/// Runs `kinema info` and prints its peak RSS in KB and its wall time in seconds.
fn measure(path: &std::path::Path) {
    let started = Instant::now();
    let status = Command::new(env!("CARGO_BIN_EXE_kinema"))
        .args(["info", path.to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap();
    let seconds = started.elapsed().as_secs_f64();
    assert!(status.success());
    println!(
        "{} {seconds}",
        kinema_testkit::measure::peak_rss_kb(kinema_testkit::measure::Whose::Children)
    );
}
