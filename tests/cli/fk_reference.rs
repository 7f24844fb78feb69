//! FK checked against a second, independent implementation: plain f64 4×4 matrices written
//! from the rules in docs/fk.md, on every corpus and wild file at many frames, in every
//! translation mode, through the library and through `kinema positions`. In `auto` mode the
//! reference takes the per-joint rule the library decided (that decision has tests of its own)
//! and checks that it is applied.

use crate::common;

use std::process::Command;

use kinema::pose::{PoseEvaluator, Rig, TranslationMode, TranslationRule};
use kinema_bvh::{Bvh, ChannelKind};

type Matrix = [[f64; 4]; 4];

const IDENTITY: Matrix = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];
const TOLERANCE: f64 = 1e-3;

fn multiply(a: &Matrix, b: &Matrix) -> Matrix {
    let mut product = [[0.0; 4]; 4];
    for row in 0..4 {
        for column in 0..4 {
            product[row][column] = (0..4).map(|k| a[row][k] * b[k][column]).sum();
        }
    }
    product
}

fn translation(t: [f64; 3]) -> Matrix {
    let mut m = IDENTITY;
    m[0][3] = t[0];
    m[1][3] = t[1];
    m[2][3] = t[2];
    m
}

/// Rotation about a principal axis, column-vector convention, right-handed.
fn rotation(kind: ChannelKind, degrees: f64) -> Matrix {
    let (s, c) = degrees.to_radians().sin_cos();
    let mut m = IDENTITY;
    let (i, j) = match kind {
        ChannelKind::Xrotation => (1, 2),
        ChannelKind::Yrotation => (2, 0),
        ChannelKind::Zrotation => (0, 1),
        _ => unreachable!(),
    };
    m[i][i] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m[j][j] = c;
    m
}

/// Per joint, whether its position channels are added to OFFSET under `mode`.
fn adds_under(bvh: &Bvh, mode: TranslationMode) -> Vec<bool> {
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
    let mut adds = vec![false; bvh.skeleton().joints().len()];
    for (joint, rule) in rig.translation_rules(mode) {
        adds[joint] = rule == TranslationRule::Add;
    }
    adds
}

/// Positions of joints then End Sites at `frame`; `adds[j]`: joint j adds its position
/// channels to OFFSET instead of replacing it.
fn reference_positions(bvh: &Bvh, frame: usize, adds: &[bool]) -> Vec<[f64; 3]> {
    let values = bvh.motion().frame(frame).expect("a frame of the file");
    let mut world: Vec<Matrix> = Vec::new();
    for (joint, add) in bvh.skeleton().joints().iter().zip(adds) {
        let add = *add;
        let offset = joint.offset().map(f64::from);
        let mut t = offset;
        let mut rotation_matrix = IDENTITY;
        for channel in joint.channels() {
            let value = f64::from(values[channel.motion_index()]);
            let axis = match channel.kind() {
                ChannelKind::Xposition => Some(0),
                ChannelKind::Yposition => Some(1),
                ChannelKind::Zposition => Some(2),
                _ => None,
            };
            match axis {
                Some(axis) if add => t[axis] = offset[axis] + value,
                Some(axis) => t[axis] = value,
                None => {
                    rotation_matrix = multiply(&rotation_matrix, &rotation(channel.kind(), value))
                }
            }
        }
        let local = multiply(&translation(t), &rotation_matrix);
        let parent = joint.parent().map_or(IDENTITY, |p| world[p]);
        world.push(multiply(&parent, &local));
    }
    let mut positions: Vec<[f64; 3]> = world.iter().map(|m| [m[0][3], m[1][3], m[2][3]]).collect();
    for site in bvh.skeleton().end_sites() {
        let m = multiply(
            &world[site.parent()],
            &translation(site.offset().map(f64::from)),
        );
        positions.push([m[0][3], m[1][3], m[2][3]]);
    }
    positions
}

fn sample_frames(frame_count: usize) -> Vec<usize> {
    let mut frames: Vec<usize> = (0..frame_count)
        .step_by((frame_count / 40).max(1))
        .collect();
    frames.push(frame_count - 1);
    frames
}

#[test]
fn library_fk_matches_the_reference_on_every_file() {
    for path in common::valid_files() {
        let name = common::file_name(&path);
        let bvh = kinema_bvh::load(&path).unwrap();
        if bvh.motion().frame_count() == 0 {
            continue;
        }
        for mode in TranslationMode::ALL {
            let adds = adds_under(&bvh, mode);
            let evaluator = PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode).unwrap();
            let mut pose = evaluator.new_pose();
            let mut worst: f64 = 0.0;
            for frame in sample_frames(bvh.motion().frame_count()) {
                evaluator.evaluate_frame(frame, &mut pose);
                for (got, expected) in pose
                    .positions()
                    .zip(reference_positions(&bvh, frame, &adds))
                {
                    let error = (0..3)
                        .map(|i| (f64::from(got[i]) - expected[i]).abs())
                        .fold(0.0, f64::max);
                    worst = worst.max(error);
                }
            }
            assert!(worst < TOLERANCE, "{name} ({mode:?}): worst error {worst}");
        }
    }
}

#[test]
fn kinema_positions_csv_matches_the_reference_on_every_file() {
    for path in common::valid_files() {
        let name = common::file_name(&path);
        let bvh = kinema_bvh::load(&path).unwrap();
        if bvh.motion().frame_count() == 0 {
            continue;
        }
        let last = bvh.motion().frame_count() - 1;
        let middle = last / 2;
        let output = Command::new(env!("CARGO_BIN_EXE_kinema"))
            .args([
                "positions",
                path.to_str().unwrap(),
                "--frame",
                "0",
                "--frame",
                &middle.to_string(),
                "--frame",
                &last.to_string(),
            ])
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let csv = String::from_utf8(output.stdout).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("frame,joint,x,y,z"), "{name}");
        let rows: Vec<&str> = lines.collect();
        let points = bvh.skeleton().joints().len() + bvh.skeleton().end_sites().len();
        assert_eq!(
            rows.len(),
            3 * points,
            "{name}: one row per point per frame"
        );
        // `positions` defaults to `--translation auto`.
        let adds = adds_under(&bvh, TranslationMode::Auto);
        for (block, frame) in [0, middle, last].into_iter().enumerate() {
            let expected = reference_positions(&bvh, frame, &adds);
            for (point, expected) in expected.iter().enumerate() {
                let row = rows[block * points + point];
                // Names may hold commas (then quoted): the numbers are the last three fields.
                let fields: Vec<&str> = row.rsplitn(4, ',').collect();
                assert_eq!(
                    fields[3].split(',').next().unwrap(),
                    frame.to_string(),
                    "{name}: {row}"
                );
                for axis in 0..3 {
                    let got: f64 = fields[2 - axis].parse().unwrap();
                    assert!(
                        (got - expected[axis]).abs() < TOLERANCE,
                        "{name} frame {frame}: {row} vs {expected:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn end_sites_are_named_after_their_parent() {
    let path = common::require_file!("corpus/bvh_anim_test_simple.bvh");
    let output = Command::new(env!("CARGO_BIN_EXE_kinema"))
        .args(["positions", path.to_str().unwrap()])
        .output()
        .unwrap();
    let csv = String::from_utf8(output.stdout).unwrap();
    let joints: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|line| line.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(joints, ["Base", "End", "End_End"]);
}
