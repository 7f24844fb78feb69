//! The UI snapshots' stated tolerance (`common::ui::SNAPSHOT_PIXEL_THRESHOLD`,
//! `SNAPSHOT_MAX_FAILED_PIXELS`) both ways: narrow enough that a missing label or a missing
//! figure fails, and wide enough that every snapshot recorded here passes when lavapipe
//! runs another of its CPU code paths: the snapshot tests run again in a child process with
//! `GALLIUM_OVERRIDE_CPU_CAPS=sse4.1`, which makes Mesa's llvmpipe (lavapipe's shader
//! compiler) believe the CPU has no AVX, AVX2, FMA or AVX-512, so it compiles every shader
//! for 128-bit SSE vectors without fused multiply-adds: another CPU's rounding.

use std::path::{Path, PathBuf};
use std::process::Command;

use egui_kittest::SnapshotError;
use egui_kittest::kittest::Queryable;

use crate::common;
use crate::common::ui::{SNAPSHOT_DIR, SNAPSHOT_MAX_FAILED_PIXELS, snapshot_options_in};

const PANELS: &str = "viewer_panels_frame40";

/// Every test that checks a UI snapshot, by its path in this binary.
const SNAPSHOT_TESTS: [&str; 6] = [
    "viewer_ui::snapshot_of_the_panels_at_frame_40",
    "viewer_library::snapshot_of_a_library_of_40_clips",
    "viewer_compare::snapshot_of_compare_in_two_views_with_error_heat",
    "viewer_fix::snapshot_of_the_glitch_list_with_its_fix_buttons",
    "viewer_fix::the_curves_show_the_fix_beside_the_motion_before_it",
    "sound::the_waveform_lane_draws_under_the_timeline",
];

/// Set in the child process that runs the snapshot tests on the other CPU path.
const OTHER_PATH: &str = "KINEMA_SNAPSHOTS_ON_ANOTHER_CPU_PATH";

/// A folder holding only a copy of the recorded `name`, so that a comparison meant to fail
/// writes its `.new` and `.diff` images there and never touches tests/snapshots.
fn recorded_copy(name: &str, group: &str) -> PathBuf {
    let dir = common::out_dir("snapshot_tolerance", group);
    let file = format!("{name}.png");
    let recorded = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(SNAPSHOT_DIR)
        .join(&file);
    std::fs::copy(&recorded, dir.join(&file)).unwrap();
    dir
}

/// How many pixels fail, when `image` is held against the recorded `name` under the stated
/// tolerance; 0 when it passes.
fn failing_pixels(image: &image::RgbaImage, name: &str, group: &str) -> i32 {
    let dir = recorded_copy(name, group);
    match egui_kittest::try_image_snapshot_options(image, name, &snapshot_options_in(&dir)) {
        Ok(()) => 0,
        Err(SnapshotError::Diff { diff, .. }) => diff,
        Err(other) => panic!("{name}: {other}"),
    }
}

/// `UPDATE_SNAPSHOTS` makes every comparison pass by recording it; these tests are about
/// the comparison, so they have nothing to say then.
fn recording() -> bool {
    std::env::var("UPDATE_SNAPSHOTS")
        .is_ok_and(|value| !matches!(value.as_str(), "0" | "false" | "no" | "off"))
}

#[test]
fn a_missing_label_fails_the_snapshot() {
    if recording() {
        return;
    }
    let mut harness = crate::viewer_ui::panels_at_frame_40(true);
    let image = harness.render().unwrap();
    assert_eq!(
        failing_pixels(&image, PANELS, "as_drawn"),
        0,
        "as drawn it passes"
    );
    // The toolbar's Export… button and its label, erased: its box filled with the panel
    // colour beside it.
    let label = harness.get_by_label("Export…").rect();
    let scale = harness.ctx.pixels_per_point();
    let (x0, y0) = ((label.min.x * scale) as u32, (label.min.y * scale) as u32);
    let (x1, y1) = (
        (label.max.x * scale).ceil() as u32,
        (label.max.y * scale).ceil() as u32,
    );
    assert!(
        x0 >= 2 && x1 <= image.width() && y1 <= image.height(),
        "{label:?} is in view"
    );
    let mut erased = image.clone();
    let panel = *image.get_pixel(x0.saturating_sub(2), y0);
    for y in y0..y1 {
        for x in x0..x1 {
            erased.put_pixel(x, y, panel);
        }
    }
    let failing = failing_pixels(&erased, PANELS, "missing_label");
    assert!(
        failing > SNAPSHOT_MAX_FAILED_PIXELS as i32,
        "a button of {}×{} pixels erased: only {failing} pixels fail",
        x1 - x0,
        y1 - y0
    );
}

#[test]
fn a_missing_figure_fails_the_snapshot() {
    if recording() {
        return;
    }
    let mut harness = crate::viewer_ui::panels_at_frame_40(false);
    let image = harness.render().unwrap();
    let failing = failing_pixels(&image, PANELS, "missing_figure");
    assert!(
        failing > 10 * SNAPSHOT_MAX_FAILED_PIXELS as i32,
        "the figure hidden: only {failing} pixels fail"
    );
}

#[test]
fn the_snapshots_recorded_here_pass_on_another_lavapipe_cpu_path() {
    if std::env::var_os(OTHER_PATH).is_some() || recording() {
        return;
    }
    let output = Command::new(std::env::current_exe().unwrap())
        .args(SNAPSHOT_TESTS)
        .args(["--exact", "--test-threads=1"])
        .env(OTHER_PATH, "1")
        .env("GALLIUM_OVERRIDE_CPU_CAPS", "sse4.1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}\n{}",
        stdout,
        String::from_utf8_lossy(&output.stderr)
    );
    let passed = format!("test result: ok. {} passed", SNAPSHOT_TESTS.len());
    assert!(
        stdout.contains(&passed),
        "not every snapshot test ran: {stdout}"
    );
}
