//! Forward kinematics on the GPU (shaders/fk.wgsl) against the CPU (`kinema::pose`), on
//! lavapipe: every corpus and wild file at 20 times spread over its clip (on frames and
//! between them), in every translation mode, positions within 1e-5 of the figure's height;
//! world rotations within 1e-5 too. Prints the worst error and where it was.

mod common;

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
        let skeleton = tables.add_skeleton(&rig, mode, slot).unwrap();
        let evaluator = PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode).unwrap();
        let height = figure_height(&rig, bvh.motion(), mode);
        for at in spread_positions(&evaluator) {
            cases.push((mode, height, CharacterAt { skeleton, at }));
        }
    }
    let motion = GpuMotion::upload(gpu, &tables).unwrap();
    let characters: Vec<CharacterAt> = cases.iter().map(|(_, _, c)| *c).collect();
    let evaluated = gpu_fk::evaluate(gpu, pipeline, &motion, &characters).unwrap();
    assert_eq!(evaluated.character_count(), characters.len());

    let mut worst = Worst::default();
    let mut evaluators = MODES.map(|mode| {
        let evaluator = PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode).unwrap();
        let pose = evaluator.new_pose();
        (evaluator, pose)
    });
    for (index, (mode, height, character)) in cases.iter().enumerate() {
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
                    "{name}: {mode:?}, frame {} → {} blend {}, {}: CPU {} GPU {}",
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
    let pipeline = FkPipeline::new(&gpu.device);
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
