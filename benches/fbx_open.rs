//! Opening an FBX file to its first frame (`kinema_core::import::open`, then the first pose
//! evaluated), on the largest files of ../shared/fbx, against the targets of ≤ 200 ms for the
//! 9 MB `blender34_cmu_14_14` file and a peak of ≤ 4× the file's size plus the sampled
//! motion. `cargo bench --bench fbx_open`.
//!
//! Time: the best of 7 opens in this process (the first warms the page cache). Memory: a
//! fresh child (this program again) opens the file once and reports its own peak RSS
//! (`ru_maxrss`), less the peak of a child that only started: what the open added.

use std::path::{Path, PathBuf};
use std::time::Instant;

use kinema_core::pose::{Rig, TranslationMode};

const MEASURE_ENV: &str = "KINEMA_MEASURE_FBX";
const FILES: [&str; 4] = [
    "blender34_cmu_14_14_animdraw_7400_binary.fbx",
    "blender34_cmu_01_01_fairmotion_7400_binary.fbx",
    "openfbx_max2014_skin_anim_7400_binary.fbx",
    "quaternius_blender279_male_casual_skin_multianim_7400_binary.fbx",
];

/// Opens `path` and poses its first frame; returns the motion's bytes (its f32 values).
fn open_to_first_frame(path: &Path) -> usize {
    let bvh = kinema_core::import::open(path).unwrap().bvh;
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
    let mut pose = rig.new_pose();
    rig.evaluate_values(
        bvh.motion().frame(0).unwrap_or(&[]),
        TranslationMode::Auto,
        &mut pose,
    );
    std::hint::black_box(&pose);
    bvh.motion().values().len() * 4
}

fn main() {
    if let Some(path) = std::env::var_os(MEASURE_ENV) {
        let path = PathBuf::from(path);
        let before = kinema_testkit::measure::peak_rss_kb(kinema_testkit::measure::Whose::Mine);
        let motion_bytes = if path.as_os_str().is_empty() {
            0
        } else {
            open_to_first_frame(&path)
        };
        let after = kinema_testkit::measure::peak_rss_kb(kinema_testkit::measure::Whose::Mine);
        println!("{before} {after} {motion_bytes}");
        return;
    }
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if !filter.is_empty() && !filter.iter().any(|f| "fbx_open".contains(f.as_str())) {
        return;
    }
    let Some(shared) = kinema_testkit::shared_dir() else {
        println!("skipped fbx_open: ../shared is not here");
        return;
    };
    println!(
        "{:<66} {:>8} {:>10} {:>10} {:>12}",
        "file", "MB", "open ms", "peak MB", "target MB"
    );
    // Memory first, while this process is small: a child starts with its parent's peak.
    let idle = kinema_testkit::measure::numbers_from_child(MEASURE_ENV, "");
    let peaks: Vec<Vec<f64>> = (FILES.iter())
        .map(|name| {
            kinema_testkit::measure::numbers_from_child(MEASURE_ENV, shared.join("fbx").join(name))
        })
        .collect();
    for (name, numbers) in FILES.iter().zip(peaks) {
        let path = shared.join("fbx").join(name);
        let file_mb = std::fs::metadata(&path).unwrap().len() as f64 / 1e6;
        let [_, peak_kb, motion_bytes] = numbers[..] else {
            panic!("unexpected output: {numbers:?}");
        };
        let added_mb = (peak_kb - idle[1]) * 1024.0 / 1e6;
        let best = (0..7)
            .map(|_| {
                let started = Instant::now();
                open_to_first_frame(&path);
                started.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min);
        let target_mb = 4.0 * file_mb + motion_bytes / 1e6;
        println!(
            "{name:<66} {file_mb:8.1} {:10.1} {added_mb:10.1} {target_mb:12.1}{}",
            best * 1e3,
            if added_mb <= target_mb { "" } else { "  OVER" }
        );
    }
}
