//! `kinema fix`: glitches injected at known frames into a real take (a 180° flip, a +360° wrap,
//! a 0.3 s freeze inside motion, a NaN) are gone after the safe fixes, lint no longer finds
//! them, the frames away from them keep their values, and the fixed frames are near the clean
//! take; the placing fixes are checked by FK from outside (`kinema positions`).

use crate::common;

use std::path::PathBuf;

use kinema::analysis::lint::{FindingKind, Thresholds, lint};
use kinema::edit::{FixOptions, fix};
use kinema::pose::{Rig, TranslationMode};

use common::kinema;

/// `kinema fix INPUT FLAGS… -o OUTPUT`, which must succeed: what it printed.
fn fix_command(input: &std::path::Path, output: &std::path::Path, flags: &[&str]) -> String {
    let mut args = vec!["fix", input.to_str().unwrap()];
    args.extend(flags);
    args.extend(["-o", output.to_str().unwrap()]);
    let run = kinema(&args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    String::from_utf8_lossy(&run.stdout).into_owned()
}

fn out_dir(name: &str) -> PathBuf {
    common::out_dir("fix", name)
}

const FLIP_FRAME: usize = 40;
const WRAP_FROM: usize = 60;
const FREEZE: std::ops::RangeInclusive<usize> = 80..=89;
const NAN_FRAME: usize = 100;

/// The clean take, and the same with the four glitches written into its text (parsed, and
/// as text).
fn clean_and_broken() -> (kinema_bvh::Bvh, kinema_bvh::Bvh, String) {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let clean = kinema_bvh::load(&path).unwrap();
    let flip = common::column(&clean, "LeftElbow", "Zrotation");
    let wrap = common::column(&clean, "RightShoulder", "Xrotation");
    let nan = common::column(&clean, "LeftKnee", "Xrotation");
    let broken = common::with_values(&clean, |values, width| {
        values[FLIP_FRAME * width + flip] += 180.0;
        for frame in WRAP_FROM..values.len() / width {
            values[frame * width + wrap] += 360.0;
        }
        let held = values[*FREEZE.start() * width..(*FREEZE.start() + 1) * width].to_vec();
        for frame in FREEZE {
            values[frame * width..(frame + 1) * width].copy_from_slice(&held);
        }
    });
    // The NaN goes into the text, as an exporter writes it (the writer refuses one); the
    // parser reads it, holds the value before it, and says where.
    let text = kinema_bvh::to_string(&broken).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let first_row = lines
        .iter()
        .position(|l| l.starts_with("Frame Time:"))
        .unwrap()
        + 1;
    let row = &mut lines[first_row + NAN_FRAME];
    let mut values: Vec<&str> = row.split_whitespace().collect();
    values[nan] = "nan";
    *row = values.join(" ");
    let text = lines.join("\n") + "\n";
    let broken = kinema_bvh::parse(text.as_bytes()).unwrap();
    (clean, broken, text)
}

fn kinds(bvh: &kinema_bvh::Bvh) -> Vec<(FindingKind, usize)> {
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
    lint(bvh, &rig, &Thresholds::default())
        .into_iter()
        .map(|finding| (finding.kind, finding.frame))
        .collect()
}

#[test]
fn the_safe_fixes_mend_injected_glitches_and_leave_the_rest_alone() {
    let (clean, broken, _) = clean_and_broken();
    let before = kinds(&broken);
    for (kind, frame) in [
        (FindingKind::RotationPop, FLIP_FRAME),
        (FindingKind::Frozen, *FREEZE.start()),
        (FindingKind::NonFinite, 0),
    ] {
        assert!(
            before.contains(&(kind, frame)),
            "lint sees the {kind:?}: {before:?}"
        );
    }
    let fixed = fix(&broken, &FixOptions::default()).unwrap();
    let after = kinds(&fixed.bvh);
    assert!(
        !after
            .iter()
            .any(|(kind, _)| matches!(kind, FindingKind::RotationPop | FindingKind::Frozen)),
        "{after:?}"
    );
    let fixes: Vec<&str> = fixed.changes.iter().map(|change| change.fix).collect();
    // The flip's return is lint's second pop; bridging the first mends both, once.
    assert_eq!(
        fixes.iter().filter(|fix| **fix == "despike").count(),
        1,
        "{:?}",
        fixed.changes
    );
    for expected in ["unroll", "fill", "despike"] {
        assert!(fixes.contains(&expected), "{fixes:?}");
    }
    assert!(
        fixed.changes.iter().any(|change| change.fix == "fill"
            && change.joint == "LeftKnee"
            && change.frames.contains(&NAN_FRAME)),
        "the NaN is bridged: {:?}",
        fixed.changes
    );
    // The wrap is gone from the curve: no step of 180° or more between frames.
    let wrap = common::column(&fixed.bvh, "RightShoulder", "Xrotation");
    let motion = fixed.bvh.motion();
    for frame in 1..motion.frame_count() {
        let step = motion.frame(frame).unwrap()[wrap] - motion.frame(frame - 1).unwrap()[wrap];
        assert!(step.abs() < 180.0, "frame {frame}: {step}");
    }
    // Frames away from the glitches keep their values, the same f32.
    for frame in (0..FLIP_FRAME - 2).chain(FLIP_FRAME + 2..WRAP_FROM) {
        assert_eq!(
            motion.frame(frame),
            broken.motion().frame(frame),
            "frame {frame}"
        );
    }
    // The mended frames are near the clean take: a one-frame spike or NaN within 2% of the
    // figure's height, the unrolled ones where they were; inside the 0.33 s freeze over
    // jumping jacks (arms through 180° a second) a straight bridge cannot follow the swing, so
    // there: much nearer the clean take than the frozen frames were.
    let rig = Rig::new(clean.skeleton(), clean.motion()).unwrap();
    let height = kinema::analysis::stature(&rig, clean.motion(), TranslationMode::Auto).height;
    let (mut want, mut got) = (rig.new_pose(), rig.new_pose());
    let mut off = |frame: usize, values: &[f32]| {
        rig.evaluate_values(
            clean.motion().frame(frame).unwrap(),
            TranslationMode::Auto,
            &mut want,
        );
        rig.evaluate_values(values, TranslationMode::Auto, &mut got);
        want.positions()
            .zip(got.positions())
            .map(|(a, b)| a.distance(b))
            .fold(0.0, f32::max)
    };
    for (frame, tolerance) in [
        (FLIP_FRAME, 0.02),
        (NAN_FRAME, 0.02),
        (WRAP_FROM + 10, 1e-4),
    ] {
        let worst = off(frame, motion.frame(frame).unwrap());
        assert!(
            worst <= tolerance * height,
            "frame {frame}: {worst} off ({height} tall)"
        );
    }
    let frame = *FREEZE.start() + 4;
    let (bridged, frozen) = (
        off(frame, motion.frame(frame).unwrap()),
        off(frame, broken.motion().frame(frame).unwrap()),
    );
    assert!(
        bridged < 0.5 * frozen,
        "frame {frame}: {bridged} against {frozen} frozen"
    );
}

#[test]
fn the_command_writes_what_it_checked_and_reports_each_change() {
    let (_, _, text) = clean_and_broken();
    let dir = out_dir("command");
    let input = dir.join("broken.bvh");
    std::fs::write(&input, text).unwrap();
    let output = dir.join("fixed.bvh");
    let printed = fix_command(&input, &output, &[]);
    assert!(
        printed.contains(&format!("frame {FLIP_FRAME}: LeftElbow: despike")),
        "{printed}"
    );
    assert!(printed.contains("RightShoulder: unroll"), "{printed}");
    let lint_after = kinema(&["lint", output.to_str().unwrap()]);
    let findings = String::from_utf8_lossy(&lint_after.stdout);
    assert!(
        !findings.contains("rotation-pop") && !findings.contains("frozen"),
        "{findings}"
    );
    // Only what is named: --unroll alone mends the wrap and leaves the flip.
    let json = kinema(&[
        "fix",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
        "--unroll",
        "--json",
    ]);
    let changes: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let changes = changes.as_array().unwrap();
    assert!(!changes.is_empty());
    assert!(
        changes.iter().all(|change| change["fix"] == "unroll"),
        "{changes:?}"
    );
    // Refused: another format, and a face along the up axis; nothing is written.
    let refused = kinema(&["fix", input.to_str().unwrap(), "-o", "x.glb"]);
    assert!(!refused.status.success());
    let nowhere = dir.join("never.bvh");
    let refused = kinema(&[
        "fix",
        input.to_str().unwrap(),
        "-o",
        nowhere.to_str().unwrap(),
        "--face",
        "y",
    ]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("up axis"));
    assert!(!nowhere.exists());
}

/// Positions of every point at every frame, as `kinema positions --all --format json` prints.
fn positions(file: &str) -> Vec<Vec<[f32; 3]>> {
    let output = kinema(&["positions", file, "--all", "--format", "json"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    json["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|frame| serde_json::from_value(frame["positions"].clone()).unwrap())
        .collect()
}

#[test]
fn in_place_ground_and_face_are_checked_by_fk() {
    let path = common::require_file!("corpus/cmu_12_01_walk_crlf.bvh");
    let input = path.to_str().unwrap();
    let dir = out_dir("placing");
    let original = positions(input);
    let bone = |frame: &[[f32; 3]], a: usize, b: usize| {
        let (p, q) = (glam::Vec3::from(frame[a]), glam::Vec3::from(frame[b]));
        p.distance(q)
    };
    // On the spot, facing the first frame's way, on the floor, facing -x.
    let output = dir.join("placed.bvh");
    fix_command(
        std::path::Path::new(input),
        &output,
        &["--in-place", "--ground", "--face=-x"],
    );
    let placed = positions(output.to_str().unwrap());
    let root0 = placed[0][0];
    let mut lowest: Vec<f32> = Vec::new();
    for (frame, points) in placed.iter().enumerate() {
        let root = points[0];
        assert!(
            (root[0] - root0[0]).abs() < 1e-2 && (root[2] - root0[2]).abs() < 1e-2,
            "frame {frame}: the root travels to {root:?}"
        );
        lowest.push(points.iter().map(|p| p[1]).fold(f32::MAX, f32::min));
        // Bones keep their lengths (the figure is moved and turned, not bent).
        for point in 1..points.len().min(20) {
            let parent = 0;
            assert!(
                (bone(points, point, parent) - bone(&original[frame], point, parent)).abs() < 0.05
            );
        }
    }
    lowest.sort_by(f32::total_cmp);
    assert!(
        lowest[lowest.len() / 2].abs() < 1e-2,
        "the floor is at 0: {}",
        lowest[lowest.len() / 2]
    );
}

/// Each foot-lock change's ankle, over the middle half of its contact (the blends are at the
/// quarters): how far it strays from where it is on average there.
fn ankle_drift(bvh: &kinema_bvh::Bvh, ankle: &str, run: std::ops::RangeInclusive<usize>) -> f32 {
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
    let point = rig.point_names().iter().position(|n| n == ankle).unwrap();
    let mut pose = rig.new_pose();
    let (first, last) = (*run.start(), *run.end());
    let quarter = (last - first) / 4;
    let middle: Vec<glam::Vec3> = (first + quarter..=last - quarter)
        .map(|frame| {
            rig.evaluate_values(
                bvh.motion().frame(frame).unwrap(),
                TranslationMode::Auto,
                &mut pose,
            );
            pose.position(point)
        })
        .collect();
    let mean = middle.iter().sum::<glam::Vec3>() / middle.len() as f32;
    middle.iter().map(|p| p.distance(mean)).fold(0.0, f32::max)
}

#[test]
fn foot_lock_pins_planted_feet_and_keeps_the_legs_whole() {
    let path = common::require_file!("corpus/cmu_12_01_walk_crlf.bvh");
    let walk = kinema_bvh::load(&path).unwrap();
    let rig = Rig::new(walk.skeleton(), walk.motion()).unwrap();
    let height = kinema::analysis::stature(&rig, walk.motion(), TranslationMode::Auto).height;
    let options = FixOptions {
        foot_lock: true,
        ..FixOptions::none()
    };
    let fixed = fix(&walk, &options).unwrap();
    let locks: Vec<_> = fixed
        .changes
        .iter()
        .filter(|c| c.fix == "foot-lock")
        .collect();
    assert!(
        locks.len() >= 2,
        "a walk plants both feet: {:?}",
        fixed.changes
    );
    for lock in &locks {
        let before = ankle_drift(&walk, &lock.joint, lock.frames.clone());
        let after = ankle_drift(&fixed.bvh, &lock.joint, lock.frames.clone());
        eprintln!(
            "{} frames {:?}: strayed {before:.3}, now {after:.4} ({height:.1} tall)",
            lock.joint, lock.frames
        );
        assert!(
            after <= 0.2 * before + 1e-3 * height,
            "{} frames {:?}: strays {after} (was {before})",
            lock.joint,
            lock.frames
        );
    }
    // Bones keep their lengths, and frames outside every contact keep their values.
    let (mut a, mut b) = (rig.new_pose(), rig.new_pose());
    for frame in 0..walk.motion().frame_count() {
        rig.evaluate_values(
            walk.motion().frame(frame).unwrap(),
            TranslationMode::Auto,
            &mut a,
        );
        rig.evaluate_values(
            fixed.bvh.motion().frame(frame).unwrap(),
            TranslationMode::Auto,
            &mut b,
        );
        for point in 1..rig.point_count() {
            let Some(parent) = rig.parent(point) else {
                continue;
            };
            let (was, now) = (
                a.position(point).distance(a.position(parent)),
                b.position(point).distance(b.position(parent)),
            );
            assert!(
                (was - now).abs() < 1e-3 * height,
                "frame {frame} point {point}"
            );
        }
        if !locks.iter().any(|lock| lock.frames.contains(&frame)) {
            assert_eq!(walk.motion().frame(frame), fixed.bvh.motion().frame(frame));
        }
    }
    // A skeleton without legs says so, and nothing is fixed.
    let chain = kinema_bvh::load(common::file("corpus/bvh_anim_test_simple.bvh").unwrap()).unwrap();
    let error = fix(&chain, &options).unwrap_err().to_string();
    assert!(error.contains("no leg"), "{error}");
}

/// Foot-sliding findings of `bvh` (lint's defaults).
fn slides(bvh: &kinema_bvh::Bvh) -> Vec<kinema::analysis::lint::Finding> {
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
    lint(bvh, &rig, &Thresholds::default())
        .into_iter()
        .filter(|finding| finding.kind == FindingKind::FootSliding)
        .collect()
}

#[test]
fn sliding_feet_have_a_fix_in_the_viewer() {
    assert!(kinema::edit::fixable(FindingKind::FootSliding));
    // The viewer's Fix on one slide (`fix_findings`): the foot lock over the clip.
    let (mut before, mut after) = (0, 0);
    for file in [
        "corpus/cmu_12_01_walk_crlf.bvh",
        "corpus/fair1_dab.bvh",
        "corpus/mixamo_gangnam_style.bvh",
        "wild/makehuman_zombiewalk_xyz_24fps.bvh",
        "wild/truebones_chicken_walk_crlf_6ch.bvh",
    ] {
        let Some(path) = common::file(file) else {
            eprintln!("skipped: {file} is only in ../shared");
            continue;
        };
        let bvh = kinema_bvh::load(&path).unwrap();
        let found = slides(&bvh);
        assert!(!found.is_empty(), "{file} slides");
        let fixed = kinema::edit::fix_findings(&bvh, &found[..1]).unwrap();
        let left = slides(&fixed.bvh).len();
        eprintln!(
            "{file}: {} foot slides, {left} after the foot lock",
            found.len()
        );
        if file.contains("cmu_12_01") {
            assert_eq!(left, 0, "the walk's slide is pinned");
        }
        (before, after) = (before + found.len(), after + left);
    }
    assert!(after < before, "{before} slides, {after} after");
}

/// The jumping jacks with the root lowered in a smooth dip, `depth` of the figure's height
/// at its deepest, over `DIP`.
const DIP: std::ops::RangeInclusive<usize> = 50..=60;

fn dipped(depth: f32) -> (kinema_bvh::Bvh, kinema_bvh::Bvh, f32) {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let clean = kinema_bvh::load(&path).unwrap();
    let rig = Rig::new(clean.skeleton(), clean.motion()).unwrap();
    let height = kinema::analysis::stature(&rig, clean.motion(), TranslationMode::Auto).height;
    let column = common::column(&clean, "Hips", "Yposition");
    let broken = common::with_values(&clean, |values, width| {
        for frame in DIP {
            let phase = (frame - DIP.start() + 1) as f32 / (DIP.count() + 1) as f32;
            values[frame * width + column] -= depth * height * (std::f32::consts::PI * phase).sin();
        }
    });
    (clean, broken, height)
}

#[test]
fn a_dip_under_the_floor_is_lifted_out() {
    let (clean, broken, height) = dipped(0.2);
    let rig = Rig::new(broken.skeleton(), broken.motion()).unwrap();
    let dips: Vec<_> = lint(&broken, &rig, &Thresholds::default())
        .into_iter()
        .filter(|finding| finding.kind == FindingKind::BelowFloor)
        .collect();
    let injected: Vec<_> = dips
        .iter()
        .filter(|finding| DIP.contains(&finding.frame))
        .cloned()
        .collect();
    assert!(!injected.is_empty(), "{dips:?}");
    assert!(kinema::edit::fixable(FindingKind::BelowFloor));
    // The viewer's Fix: just that finding, its dip lifted whole.
    let fixed = kinema::edit::fix_findings(&broken, &injected[..1]).unwrap();
    assert!(
        fixed.changes.iter().all(|c| c.fix == "lift") && !fixed.changes.is_empty(),
        "{:?}",
        fixed.changes
    );
    let left = kinds(&fixed.bvh);
    assert!(
        !left
            .iter()
            .any(|&(kind, frame)| kind == FindingKind::BelowFloor && DIP.contains(&frame)),
        "{left:?}"
    );
    // Frames outside the dip keep their values; inside, the figure is back near the clean
    // take (lifted to the floor, where the clean take stood).
    let motion = |bvh: &kinema_bvh::Bvh, frame: usize| bvh.motion().frame(frame).unwrap().to_vec();
    let lifted: Vec<usize> = fixed
        .changes
        .iter()
        .flat_map(|c| c.frames.clone())
        .collect();
    for frame in 0..broken.motion().frame_count() {
        if !lifted.contains(&frame) {
            assert_eq!(
                motion(&fixed.bvh, frame),
                motion(&broken, frame),
                "frame {frame}"
            );
        }
    }
    let column = common::column(&clean, "Hips", "Yposition");
    let worst = DIP
        .map(|frame| (motion(&fixed.bvh, frame)[column] - motion(&clean, frame)[column]).abs())
        .fold(0.0, f32::max);
    eprintln!("dip of 0.2 × {height:.1}: lifted to within {worst:.3} of the clean take");
    assert!(worst < 0.05 * height, "{worst}");
    // From the command line too.
    let dir = out_dir("lift");
    let input = dir.join("dipped.bvh");
    std::fs::write(&input, kinema_bvh::to_string(&broken).unwrap()).unwrap();
    let output = dir.join("lifted.bvh");
    assert!(fix_command(&input, &output, &["--lift"]).contains("lift"));
}

#[test]
fn a_dip_is_lifted_along_any_up_axis() {
    let (_, broken, _) = dipped(0.2);
    for up in [
        kinema::analysis::UpAxis::NegY,
        kinema::analysis::UpAxis::Z,
        kinema::analysis::UpAxis::NegX,
    ] {
        let options = kinema::edit::ConvertOptions {
            up: Some(up),
            ..Default::default()
        };
        let turned = kinema::edit::convert(&broken, &options).unwrap().bvh;
        let in_dip = |bvh: &kinema_bvh::Bvh| {
            kinds(bvh)
                .into_iter()
                .filter(|&(kind, frame)| kind == FindingKind::BelowFloor && DIP.contains(&frame))
                .count()
        };
        assert!(in_dip(&turned) > 0, "{up}: the dip is found");
        let lift = FixOptions {
            lift: true,
            ..FixOptions::none()
        };
        let fixed = fix(&turned, &lift).unwrap_or_else(|e| panic!("{up}: {e}"));
        assert_eq!(in_dip(&fixed.bvh), 0, "{up}: lifted out");
    }
}
