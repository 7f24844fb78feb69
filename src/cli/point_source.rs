//! Where `kinema positions` gets its poses: the CPU (`Rig::evaluate_values`, straight from
//! the motion values with one reused pose, so a huge file needs no cache) or the GPU's FK
//! pass (`crate::gpu_fk`, read back). The writers ask for frames in chunks and never know
//! which one answered.

use anyhow::Context;
use glam::{Mat3, Vec3};
use kinema_bvh::Motion;

use crate::gpu_fk::{self, CharacterAt, FkPipeline, GpuMotion, MotionTables, SkeletonId};
use crate::pose::{FramePosition, Pose, Rig, TranslationMode};
use crate::posing::Posing;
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
        /// What the CPU poses from if GPU FK fails while it runs (`kinema::posing`'s
        /// policy: the CPU, with a warning saying why).
        fallback: (&'a Rig, &'a Motion, TranslationMode),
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
    pub fn gpu(rig: &'a Rig, motion: &'a Motion, mode: TranslationMode) -> anyhow::Result<Self> {
        let gpu = Gpu::headless(AdapterPreference::Hardware).context("--fk gpu needs a GPU")?;
        log::info!("GPU FK on {}", gpu.describe());
        let mut tables = MotionTables::new();
        let slot = tables.add_motion(motion).context("uploading the motion")?;
        let skeleton = tables
            .add_skeleton(rig, mode, slot)
            .context("uploading the skeleton")?;
        let fallback = (rig, motion, mode);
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
                fallback,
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
                fallback: (rig, cpu_motion, mode),
                ..
            } => {
                let characters: Vec<CharacterAt> = frames
                    .iter()
                    .map(|&frame| CharacterAt {
                        skeleton: *skeleton,
                        at: FramePosition::on_frame(frame),
                    })
                    .collect();
                let evaluated = match gpu_fk::evaluate(gpu, pipeline, motion, &characters) {
                    Ok(evaluated) => evaluated,
                    Err(error) => {
                        log::warn!("{}", Posing::CpuInstead(format!("failed: {error}")));
                        *self = PointSource {
                            turn: self.turn,
                            ..PointSource::cpu(rig, cpu_motion, *mode)
                        };
                        return self.positions(frames, positions);
                    }
                };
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gpu_that_fails_while_it_runs_leaves_the_cpu_posing_the_same_points() {
        let bvh = kinema_bvh::parse(include_bytes!("../../assets/sample/jumping_jacks.bvh"))
            .expect("the sample parses");
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
        let mode = TranslationMode::Auto;
        let Ok(mut gpu_source) = PointSource::gpu(&rig, bvh.motion(), mode) else {
            eprintln!("skipped: no adapter runs GPU FK here");
            return;
        };
        let frames = [0, 40, 99];
        let (mut on_gpu, mut on_cpu, mut after_loss) = (Vec::new(), Vec::new(), Vec::new());
        gpu_source.positions(&frames, &mut on_gpu).unwrap();
        PointSource::cpu(&rig, bvh.motion(), mode)
            .positions(&frames, &mut on_cpu)
            .unwrap();
        // The device goes (a reset driver, a removed GPU): the next chunk is the CPU's.
        if let Poser::Gpu { gpu, .. } = &gpu_source.poser {
            gpu.device.destroy();
            let _ = gpu.device.poll(wgpu::PollType::Poll);
            assert!(gpu.is_lost());
        }
        gpu_source.positions(&frames, &mut after_loss).unwrap();
        assert!(
            matches!(gpu_source.poser, Poser::Cpu { .. }),
            "the CPU poses now"
        );
        assert_eq!(after_loss, on_cpu);
        // And before the loss the GPU's were the same points, to FK's tolerance (1e-5 of the
        // figure's height).
        let (low, high) =
            (on_cpu.iter()).fold((f32::MAX, f32::MIN), |(l, h), p| (l.min(p.y), h.max(p.y)));
        assert_eq!(on_gpu.len(), on_cpu.len());
        for (gpu, cpu) in on_gpu.iter().zip(&on_cpu) {
            assert!(gpu.distance(*cpu) < 1e-5 * (high - low), "{gpu} vs {cpu}");
        }
    }
}
