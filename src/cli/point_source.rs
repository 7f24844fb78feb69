//! Where `kinema positions` gets its poses: the CPU (`Rig::evaluate_values`, straight from
//! the motion values with one reused pose, so a huge file needs no cache) or the GPU's FK
//! pass (`crate::gpu_fk`, read back). The writers ask for frames in chunks and never know
//! which one answered.

use anyhow::Context;
use glam::{Mat3, Vec3};
use kinema_bvh::Motion;

use crate::gpu_fk::{self, CharacterAt, FkPipeline, GpuMotion, MotionTables, SkeletonId};
use crate::pose::{FramePosition, Pose, Rig, TranslationMode};
use crate::render::{AdapterPreference, Gpu};

/// Output read back per GPU dispatch: big enough that dispatches are few, small enough that
/// `--all` on a long take does not hold the whole motion's poses twice.
const GPU_CHUNK_BYTES: usize = 16 << 20;

pub struct PointSource<'a> {
    poser: Poser<'a>,
    /// `--up`'s reorientation, applied to every point read back.
    turn: Option<Mat3>,
}

enum Poser<'a> {
    Cpu {
        rig: &'a Rig,
        motion: &'a Motion,
        mode: TranslationMode,
        pose: Pose,
    },
    Gpu {
        gpu: Box<Gpu>,
        pipeline: FkPipeline,
        motion: GpuMotion,
        skeleton: SkeletonId,
        frames_per_chunk: usize,
    },
}

impl<'a> PointSource<'a> {
    pub fn cpu(rig: &'a Rig, motion: &'a Motion, mode: TranslationMode) -> PointSource<'a> {
        PointSource {
            poser: Poser::Cpu {
                rig,
                motion,
                mode,
                pose: rig.new_pose(),
            },
            turn: None,
        }
    }

    /// Every point is turned by `turn` (file to output coordinates).
    pub fn turned(self, turn: Mat3) -> PointSource<'a> {
        PointSource {
            turn: Some(turn),
            ..self
        }
    }

    /// The motion uploaded to the GPU the rest of Kinema draws with (hardware first).
    pub fn gpu(rig: &Rig, motion: &Motion, mode: TranslationMode) -> anyhow::Result<Self> {
        let gpu = Gpu::headless(AdapterPreference::Hardware).context("--fk gpu needs a GPU")?;
        log::info!("GPU FK on {}", gpu.describe());
        let mut tables = MotionTables::new();
        let slot = tables.add_motion(motion).context("uploading the motion")?;
        let skeleton = tables
            .add_skeleton(rig, mode, slot)
            .context("uploading the skeleton")?;
        let motion = GpuMotion::upload(&gpu, &tables).context("uploading the motion")?;
        let pipeline = FkPipeline::new(&gpu).context("--fk gpu cannot run here; --fk cpu can")?;
        let bytes_per_frame = rig.point_count().max(1) * size_of::<gpu_fk::WorldTransform>();
        Ok(PointSource {
            poser: Poser::Gpu {
                gpu: Box::new(gpu),
                pipeline,
                motion,
                skeleton,
                frames_per_chunk: (GPU_CHUNK_BYTES / bytes_per_frame).max(1),
            },
            turn: None,
        })
    }

    /// How many frames to ask for at once.
    pub fn frames_per_chunk(&self) -> usize {
        match &self.poser {
            Poser::Cpu { .. } => 1,
            Poser::Gpu {
                frames_per_chunk, ..
            } => *frames_per_chunk,
        }
    }

    /// Replaces `positions` with every point of each of `frames`, frame after frame. Frames
    /// were checked against the motion; with none (a skeleton alone), the rest pose.
    pub fn positions(&mut self, frames: &[usize], positions: &mut Vec<Vec3>) -> anyhow::Result<()> {
        positions.clear();
        match &mut self.poser {
            Poser::Cpu {
                rig,
                motion,
                mode,
                pose,
            } => {
                for &frame in frames {
                    rig.evaluate_values(motion.frame(frame).unwrap_or(&[]), *mode, pose);
                    positions.extend(pose.positions());
                }
            }
            Poser::Gpu {
                gpu,
                pipeline,
                motion,
                skeleton,
                ..
            } => {
                let characters: Vec<CharacterAt> = frames
                    .iter()
                    .map(|&frame| CharacterAt {
                        skeleton: *skeleton,
                        at: FramePosition::on_frame(frame),
                    })
                    .collect();
                let evaluated = gpu_fk::evaluate(gpu, pipeline, motion, &characters)
                    .context("GPU forward kinematics")?;
                for character in 0..evaluated.character_count() {
                    positions.extend(
                        evaluated
                            .character(character)
                            .iter()
                            .map(|t| t.translation()),
                    );
                }
            }
        }
        if let Some(turn) = self.turn {
            for position in positions.iter_mut() {
                *position = turn * *position;
            }
        }
        Ok(())
    }
}
