//! Forward kinematics on the GPU: every character of many motions posed by one compute pass,
//! each at its own time, with the rules of docs/fk.md that `src/pose` implements on the CPU.
//!
//! How it works: `MotionTables` (`tables`) flattens motions (every channel value, f32,
//! frame-major) and rigs (per point: parent, OFFSET, the motion columns of its rotation
//! channels in CHANNELS order with their axes, of its X/Y/Z position channels, and its
//! translation rule, decided on the CPU) into plain tables; `GpuMotion` (`buffers`) uploads
//! them once. `pass::evaluate` takes a frame position per character (made on the CPU by
//! `FramePosition::at_time`, exactly as the CPU evaluator places a time) and runs
//! gpu_fk/fk.wgsl: one invocation per character builds each joint's local rotation from
//! its Euler channels, slerps and lerps between two frames as `src/pose` does, and composes
//! parent before child into `world_from_point`, which is read back. tests/gpu/gpu_fk.rs checks
//! it against the CPU on every corpus and wild file.
//!
//! Drawing (`draw`): `GpuFigures` runs the same pass into a buffer that stays on the GPU and
//! a second kernel (gpu_fk/fk_draw.wgsl) that writes bone and joint instances and contact
//! shadows from it, which the renderer draws from directly (`render::GpuInstances`).

mod compute;
mod draw;
pub mod fk_data;
pub mod fk_shaders;
mod motion_buffers;
mod pass;
mod tables;

pub use draw::{FigureLayout, FigurePipeline, GpuFigures};
pub use fk_data::WorldTransform;
pub use motion_buffers::GpuMotion;
pub use pass::{CharacterAt, Evaluated, FkPipeline, evaluate};
pub use tables::{MotionSlot, MotionTables, SkeletonId};

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum GpuFkError {
    #[error("the GPU `{adapter}` runs no compute shaders")]
    NoCompute { adapter: String },
    #[error("the GPU `{adapter}` binds {available} storage buffers per shader; FK needs {needed}")]
    TooFewStorageBuffers {
        adapter: String,
        available: u32,
        needed: u32,
    },
    #[error("the motions hold {values} values; GPU FK indexes at most 2^32")]
    TooManyValues { values: usize },
    #[error("a dispatch writes {points} points; GPU FK indexes at most 2^32")]
    TooManyPoints { points: usize },
    #[error("the rig reads {rig} channels per frame, the motion has {motion}")]
    ChannelCountMismatch { rig: usize, motion: usize },
    #[error("{what} needs {bytes} bytes, more than this GPU binds ({limit})")]
    BufferTooLarge {
        what: String,
        bytes: u64,
        limit: u64,
    },
    #[error("{characters} characters in one dispatch; this GPU runs at most {limit}")]
    TooManyCharacters { characters: usize, limit: usize },
    #[error("skeleton {skeleton} is not in the uploaded tables")]
    UnknownSkeleton { skeleton: u32 },
    #[error("character {character} asks for frame {frame} of a motion with {frame_count}")]
    FrameOutOfRange {
        character: usize,
        frame: usize,
        frame_count: usize,
    },
    #[error("waiting for the GPU: {0}")]
    Wait(String),
    #[error("reading the GPU's results back: {0}")]
    Map(String),
    #[error("the GPU reported an error: {0}")]
    Device(String),
    #[error("the GPU device was lost")]
    DeviceLost,
}
