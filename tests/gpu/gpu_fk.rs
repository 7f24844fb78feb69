//! Forward kinematics on the GPU (gpu_fk/fk.wgsl) against the CPU (`kinema::pose`), on
//! lavapipe: every corpus and wild file at 20 times spread over its clip (on frames and
//! between them), in every translation mode, uploaded as channel values and as the CPU
//! evaluator's rotations and translations (library tiles), positions within 1e-5 of the
//! figure's height; world rotations within 1e-5 too. Prints the worst error and where it was.

use crate::common;

use std::path::Path;

use glam::Vec3;
use kinema::analysis;
use kinema::gpu_fk::{self, CharacterAt, FkPipeline, GpuMotion, MotionTables};
use kinema::pose::{FramePosition, PoseEvaluator, Rig, TranslationMode, Wrap};
use kinema::render::{AdapterPreference, Gpu};

const MODES: [TranslationMode; 3] = [
    TranslationMode::Auto,
    TranslationMode::Replace,
    TranslationMode::Add,
];

/// Positions may differ by this fraction of the figure's height.
const RELATIVE_TOLERANCE: f32 = 1e-5;

/// Columns of a world rotation are unit vectors: an absolute bound.
const ROTATION_TOLERANCE: f32 = 1e-5;

const TIMES_PER_CLIP: usize = 20;

fn gpu() -> Gpu {
    let gpu = Gpu::headless(AdapterPreference::Software)
        .expect("a Vulkan adapter: the test command installs mesa-vulkan-drivers (lavapipe)");
    eprintln!("adapter: {}", gpu.describe());
    gpu
}

/// 20 frame positions over the clip: both ends, every third one exactly on a frame, the
/// rest between frames.
fn spread_positions(evaluator: &PoseEvaluator) -> Vec<FramePosition> {
    let duration = evaluator.duration();
    (0..TIMES_PER_CLIP)
        .map(|k| {
            let mut seconds = duration * k as f64 / (TIMES_PER_CLIP - 1) as f64;
            if k % 3 == 0 {
                seconds = (seconds / evaluator.frame_time()).round() * evaluator.frame_time();
            }
            FramePosition::at_time(
                evaluator.frame_count(),
                evaluator.frame_time(),
                seconds,
                Wrap::Clamp,
            )
        })
        .collect()
}

/// The figure's height for the tolerance: its typical pose size, or the rest pose's for a
/// figure that never stands up (never zero: a one-point skeleton gets 1 file unit).
fn figure_height(rig: &Rig, motion: &kinema_bvh::Motion, mode: TranslationMode) -> f32 {
    let typical = analysis::typical_pose_size(rig, motion, mode).max_element();
    let rest = analysis::rest_pose_bounds(rig).size().max_element();
    let height = typical.max(rest);
    if height > 0.0 { height } else { 1.0 }
}

/// The worst difference found in one file.
#[derive(Clone, Debug, Default)]
struct Worst {
    absolute: f32,
    relative: f32,
    rotation: f32,
    place: String,
}

impl Worst {
    fn note(&mut self, absolute: f32, height: f32, rotation: f32, place: impl FnOnce() -> String) {
        let relative = absolute / height;
        if relative > self.relative || (self.place.is_empty() && relative >= self.relative) {
            self.absolute = absolute;
            self.relative = relative;
            self.place = place();
        }
        self.rotation = self.rotation.max(rotation);
    }
}

/// GPU against CPU for one motion: every mode, every position; the worst difference.
fn compare(gpu: &Gpu, pipeline: &FkPipeline, name: &str, bvh: &kinema_bvh::Bvh) -> Worst {
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
    let mut tables = MotionTables::new();
    let slot = tables.add_motion(bvh.motion()).unwrap();
    let mut cases = Vec::new();
    for mode in MODES {
        let evaluator = PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode).unwrap();
        // From the channel values, and from what the CPU evaluator made of them (as library
        // tiles, whose values are let go, are uploaded).
        let from_values = tables.add_skeleton(&rig, mode, slot).unwrap();
        let from_cache = tables.add_evaluated(&evaluator).unwrap();
        let height = figure_height(&rig, bvh.motion(), mode);
        for at in spread_positions(&evaluator) {
            for (source, skeleton) in [("values", from_values), ("cache", from_cache)] {
                cases.push((mode, height, source, CharacterAt { skeleton, at }));
            }
        }
    }
    let motion = GpuMotion::upload(gpu, &tables).unwrap();
    let characters: Vec<CharacterAt> = cases.iter().map(|(_, _, _, c)| *c).collect();
    let evaluated = gpu_fk::evaluate(gpu, pipeline, &motion, &characters).unwrap();
    assert_eq!(evaluated.character_count(), characters.len());

    let mut worst = Worst::default();
    let mut evaluators = MODES.map(|mode| {
        let evaluator = PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode).unwrap();
        let pose = evaluator.new_pose();
        (evaluator, pose)
    });
    for (index, (mode, height, source, character)) in cases.iter().enumerate() {
        let (evaluator, pose) = &mut evaluators[MODES.iter().position(|m| m == mode).unwrap()];
        evaluator.evaluate_position(character.at, pose);
        let on_gpu = evaluated.character(index);
        assert_eq!(on_gpu.len(), rig.point_count());
        for (point, (cpu, gpu)) in pose.world_from_point.iter().zip(on_gpu).enumerate() {
            let distance = Vec3::from(cpu.translation).distance(gpu.translation());
            let rotation = (glam::Mat3::from(cpu.matrix3) - gpu.rotation())
                .to_cols_array()
                .into_iter()
                .fold(0.0f32, |worst, value| worst.max(value.abs()));
            // NaN must fail, not slip past a comparison.
            let distance = if distance.is_finite() {
                distance
            } else {
                f32::INFINITY
            };
            let rotation = if rotation.is_finite() {
                rotation
            } else {
                f32::INFINITY
            };
            worst.note(distance, *height, rotation, || {
                format!(
                    "{name}: {mode:?} from the {source}, frame {} → {} blend {}, {}: CPU {} GPU {}",
                    character.at.frame,
                    character.at.next,
                    character.at.blend,
                    rig.point_names()[point],
                    Vec3::from(cpu.translation),
                    gpu.translation()
                )
            });
        }
    }
    worst
}

fn check_files(files: &[impl AsRef<Path>]) {
    let gpu = gpu();
    let pipeline = FkPipeline::new(&gpu).unwrap();
    let mut failures = Vec::new();
    let mut overall = Worst::default();
    for path in files {
        let path = path.as_ref();
        let name = common::file_name(path);
        let bvh = kinema_bvh::load(path).unwrap();
        let worst = compare(&gpu, &pipeline, &name, &bvh);
        if worst.relative > RELATIVE_TOLERANCE || worst.rotation > ROTATION_TOLERANCE {
            failures.push(format!(
                "{}: position {:.3e} ({:.3e} of the height), rotation {:.3e}",
                worst.place, worst.absolute, worst.relative, worst.rotation
            ));
        }
        if worst.relative >= overall.relative {
            overall.absolute = worst.absolute;
            overall.relative = worst.relative;
            overall.place = worst.place.clone();
        }
        overall.rotation = overall.rotation.max(worst.rotation);
    }
    eprintln!(
        "worst over {} files: {:.3e} file units, {:.3e} of the figure's height, at {}; worst rotation entry {:.3e}",
        files.len(),
        overall.absolute,
        overall.relative,
        overall.place,
        overall.rotation
    );
    assert!(
        failures.is_empty(),
        "{} files differ between GPU and CPU FK:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn gpu_positions_equal_cpu_positions_on_every_valid_file() {
    eprintln!("set: {}", common::set_name());
    check_files(&common::valid_files());
}

/// Every rotation order, position channels between rotations and on a single axis, angles
/// past ±360° and a jump between frames far enough for the exact slerp, plus End Sites. No
/// joint turns by exactly 180° between two frames: there both arcs are equally short, and
/// which one a rounding picks is not a difference between GPU and CPU worth a test.
const ODD_CHANNELS: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 1 2 3
  CHANNELS 6 Zrotation Xposition Yrotation Yposition Xrotation Zposition
  JOINT A
  {
    OFFSET 0 10 0
    CHANNELS 3 Xrotation Yrotation Zrotation
    JOINT B
    {
      OFFSET 0 8 1
      CHANNELS 4 Yrotation Zrotation Yposition Xrotation
      JOINT C
      {
        OFFSET 2 7 0
        CHANNELS 2 Zrotation Yrotation
        End Site
        {
          OFFSET 0 4 0
        }
        End Site
        {
          OFFSET 1 0 3
        }
      }
    }
  }
  JOINT D
  {
    OFFSET -3 0 1
    CHANNELS 1 Xrotation
  }
}
MOTION
Frames: 3
Frame Time: 0.1
10 1 725 2 -30 3 40 50 60 -70 80 0.5 -1000 90 -45 1
-141 2 -725 3 117 4 -140 100 -20 170 -100 0.6 999 -100 100 179
175 3 30 4 -160 5 110 -80 190 -175 95 0.7 -359.5 45 -225 -179
";

#[test]
fn gpu_matches_cpu_on_every_rotation_order_and_far_slerps() {
    let dir = std::env::temp_dir().join(format!("kinema-gpu-fk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("odd_channels.bvh");
    std::fs::write(&file, ODD_CHANNELS).unwrap();
    check_files(&[&file]);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn kinema(args: &[&str]) -> std::process::Output {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_kinema"))
        .args(args)
        // The CLI picks hardware first; the test wants the same lavapipe on every machine.
        .env("WGPU_ADAPTER_NAME", "llvmpipe")
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "kinema {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// `frame,joint,x,y,z` rows as (frame, joint, position).
fn csv_rows(output: &std::process::Output) -> Vec<(String, String, Vec3)> {
    let text = String::from_utf8(output.stdout.clone()).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("frame,joint,x,y,z"));
    lines
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            let [frame, joint, x, y, z] = fields[..] else {
                panic!("not a row: {line}");
            };
            let number = |text: &str| text.parse::<f32>().unwrap();
            (
                frame.to_owned(),
                joint.to_owned(),
                Vec3::new(number(x), number(y), number(z)),
            )
        })
        .collect()
}

/// float32 values of an `.npy` written by `kinema positions`, after its header.
fn npy_values(path: &Path) -> Vec<f32> {
    let bytes = std::fs::read(path).unwrap();
    let header = 10 + u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    bytes[header..]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect()
}

#[test]
fn positions_fk_gpu_prints_what_fk_cpu_prints() {
    let walk = common::file("corpus/cmu_12_01_walk_crlf.bvh").expect("vendored");
    // Its six-channel joints hold deltas: auto and add differ from replace there.
    let deltas = common::file("corpus/synthetic_add_deltas.bvh").expect("vendored");
    let sample = kinema_testkit::repo_dir().join("assets/sample/jumping_jacks.bvh");
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("gpu-fk-cli");
    std::fs::create_dir_all(&dir).unwrap();
    for path in [&walk, &deltas, &sample] {
        let file = path.to_str().unwrap();
        let bvh = kinema_bvh::load(path).unwrap();
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
        for (mode, flag) in MODES.iter().zip(["auto", "replace", "add"]) {
            let tolerance = RELATIVE_TOLERANCE * figure_height(&rig, bvh.motion(), *mode);
            let args = ["positions", file, "--all", "--translation", flag];
            let cpu = csv_rows(&kinema(&[&args[..], &["--fk", "cpu"]].concat()));
            let gpu = csv_rows(&kinema(&[&args[..], &["--fk", "gpu"]].concat()));
            assert_eq!(cpu.len(), bvh.motion().frame_count() * rig.point_count());
            assert_eq!(cpu.len(), gpu.len());
            let mut worst = 0.0f32;
            for ((frame, joint, on_cpu), (gpu_frame, gpu_joint, on_gpu)) in cpu.iter().zip(&gpu) {
                assert_eq!((frame, joint), (gpu_frame, gpu_joint));
                let distance = on_cpu.distance(*on_gpu);
                assert!(
                    distance <= tolerance,
                    "{file} {flag}: frame {frame} {joint}: CPU {on_cpu} GPU {on_gpu}"
                );
                worst = worst.max(distance);
            }
            eprintln!("{file} --translation {flag}: worst {worst:.3e} (tolerance {tolerance:.3e})");
        }
        // The NumPy array and JSON come from the same source as the CSV.
        let npy = |fk: &str| {
            let out = dir.join(format!("{fk}.npy"));
            kinema(&[
                "positions",
                file,
                "--format",
                "npy",
                "--fk",
                fk,
                "-o",
                out.to_str().unwrap(),
            ]);
            npy_values(&out)
        };
        let (cpu, gpu) = (npy("cpu"), npy("gpu"));
        assert_eq!(cpu.len(), gpu.len());
        let tolerance = RELATIVE_TOLERANCE * figure_height(&rig, bvh.motion(), MODES[0]);
        for (c, g) in cpu.iter().zip(&gpu) {
            assert!((c - g).abs() <= tolerance, "{file} npy: CPU {c} GPU {g}");
        }
        let json = |fk: &str| -> serde_json::Value {
            let output = kinema(&[
                "positions",
                file,
                "--frame",
                "3",
                "--format",
                "json",
                "--fk",
                fk,
            ]);
            serde_json::from_slice(&output.stdout).unwrap()
        };
        let (cpu, gpu) = (json("cpu"), json("gpu"));
        assert_eq!(cpu["joints"], gpu["joints"]);
        let points = |value: &serde_json::Value| -> Vec<f64> {
            value["frames"][0]["positions"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(|p| p.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()))
                .collect()
        };
        let (cpu, gpu) = (points(&cpu), points(&gpu));
        assert_eq!(cpu.len(), 3 * rig.point_count());
        for (c, g) in cpu.iter().zip(&gpu) {
            assert!(
                (c - g).abs() <= f64::from(tolerance),
                "{file} json: CPU {c} GPU {g}"
            );
        }
    }
}

#[test]
fn a_dispatch_outside_the_tables_is_refused_before_it_runs() {
    let gpu = gpu();
    let pipeline = FkPipeline::new(&gpu).unwrap();
    let path = common::file("corpus/synthetic_add_deltas.bvh").expect("vendored");
    let bvh = kinema_bvh::load(&path).unwrap();
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
    let mut tables = MotionTables::new();
    let slot = tables.add_motion(bvh.motion()).unwrap();
    let skeleton = tables
        .add_skeleton(&rig, TranslationMode::Auto, slot)
        .unwrap();
    let motion = GpuMotion::upload(&gpu, &tables).unwrap();
    let last = bvh.motion().frame_count() - 1;

    let between = FramePosition {
        frame: last - 1,
        next: last,
        blend: 0.5,
    };
    let fine = gpu_fk::evaluate(
        &gpu,
        &pipeline,
        &motion,
        &[CharacterAt {
            skeleton,
            at: between,
        }],
    );
    assert_eq!(fine.unwrap().character(0).len(), rig.point_count());

    // Past the last frame would read another motion's values (or past the buffer).
    let past = CharacterAt {
        skeleton,
        at: FramePosition::on_frame(last + 1),
    };
    assert_eq!(
        gpu_fk::evaluate(&gpu, &pipeline, &motion, &[past]).unwrap_err(),
        gpu_fk::GpuFkError::FrameOutOfRange {
            character: 0,
            frame: last + 1,
            frame_count: last + 1
        }
    );
    // A skeleton of other tables.
    let mut other = MotionTables::new();
    let other_slot = other.add_motion(bvh.motion()).unwrap();
    other
        .add_skeleton(&rig, TranslationMode::Add, other_slot)
        .unwrap();
    let unknown = other
        .add_skeleton(&rig, TranslationMode::Add, other_slot)
        .unwrap();
    let stranger = CharacterAt {
        skeleton: unknown,
        at: FramePosition::on_frame(0),
    };
    assert!(matches!(
        gpu_fk::evaluate(&gpu, &pipeline, &motion, &[stranger]),
        Err(gpu_fk::GpuFkError::UnknownSkeleton { skeleton: 1 })
    ));
    // Nothing asked, nothing dispatched.
    let none = gpu_fk::evaluate(&gpu, &pipeline, &motion, &[]).unwrap();
    assert_eq!(none.character_count(), 0);
}

/// A library's tables grow as its files arrive: motions appended after those on the GPU (the
/// buffers growing, what they held copied over, motions that do not fit starting a page of
/// their own) read their own rows, and the first ones still read theirs.
#[test]
fn tables_appended_to_those_on_the_gpu_read_their_own_rows() {
    let gpu = gpu();
    let pipeline = FkPipeline::new(&gpu).unwrap();
    let load = |file: &str| {
        let path = common::file(&format!("corpus/{file}")).expect("vendored");
        kinema_bvh::load(&path).unwrap()
    };
    let files = [
        load("synthetic_add_deltas.bvh"),
        load("cmu_jumping_jacks_animdraw.bvh"),
        load("mixamo_freebvh_bvhpython.bvh"),
    ];
    let evaluators: Vec<PoseEvaluator> = files
        .iter()
        .map(|bvh| PoseEvaluator::new(bvh.skeleton(), bvh.motion(), TranslationMode::Auto).unwrap())
        .collect();
    // Pages just large enough for the largest motion: most motions start a page of their
    // own, and each FK dispatch reads one page.
    let largest = files
        .iter()
        .zip(&evaluators)
        .map(|(bvh, evaluator)| {
            let cached = 4 * evaluator.rig().joint_count() + 3 * evaluator.translated_count();
            (bvh.motion().values().len()).max(evaluator.frame_count() * cached)
        })
        .max()
        .unwrap();
    let mut motion = GpuMotion::empty(&gpu, largest);
    let mut skeletons = Vec::new();
    for (bvh, evaluator) in files.iter().zip(&evaluators) {
        let mut tables = motion.next_tables();
        let slot = tables.add_motion(bvh.motion()).unwrap();
        let from_values = tables
            .add_skeleton(evaluator.rig(), TranslationMode::Auto, slot)
            .unwrap();
        let from_cache = tables.add_evaluated(evaluator).unwrap();
        let before = motion.bytes();
        motion.append(&gpu, &tables).unwrap();
        assert!(motion.bytes() > before);
        skeletons.push([from_values, from_cache]);
    }
    assert!(
        motion.page_count() >= 4,
        "{} pages of motion values",
        motion.page_count()
    );
    // Tables made before the last append would index the wrong rows: refused.
    let stale = MotionTables::new();
    assert!(motion.append(&gpu, &stale).is_err());

    let mut characters = Vec::new();
    let mut expected = Vec::new();
    for (evaluator, pair) in evaluators.iter().zip(&skeletons) {
        let at = FramePosition {
            frame: 1,
            next: 2,
            blend: 0.25,
        };
        let mut pose = evaluator.new_pose();
        evaluator.evaluate_position(at, &mut pose);
        let height = analysis::rest_pose_bounds(evaluator.rig())
            .size()
            .max_element()
            .max(1.0);
        for &skeleton in pair {
            characters.push(CharacterAt { skeleton, at });
            expected.push((pose.clone(), height));
        }
    }
    let evaluated = gpu_fk::evaluate(&gpu, &pipeline, &motion, &characters).unwrap();
    for (index, (pose, height)) in expected.iter().enumerate() {
        for (cpu, gpu) in pose.world_from_point.iter().zip(evaluated.character(index)) {
            let distance = Vec3::from(cpu.translation).distance(gpu.translation());
            assert!(
                distance <= RELATIVE_TOLERANCE * height * 4.0,
                "character {index}: CPU {} GPU {}",
                Vec3::from(cpu.translation),
                gpu.translation()
            );
        }
    }
}
