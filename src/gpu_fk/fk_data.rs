//! The `#[repr(C)]` structs the FK compute passes read and write, each declared through
//! `gpu_struct!` as the twin of the WGSL struct of the same name in gpu_fk/fk*.wgsl. The size
//! assertions catch a changed field here; tests/gpu/gpu_layout.rs compares every member offset
//! with the shader's, read by naga.

pub use crate::figure_rules::{FIGURE_BONES, FIGURE_CAPSULES, FIGURE_JOINTS, NONE, PointLook};
use crate::render::gpu_data::gpu_struct;

/// `FkPoint::flags`: the joint's position channels are added to OFFSET, not replacing it.
pub const FLAG_ADD: u32 = 1;

/// `FkPoint::flags`: the joint's rotation is a quaternion (x, y, z, w) stored from
/// `rotation_columns[0]` on, and its position columns hold its whole local translation: a
/// motion uploaded from the CPU evaluator's caches (`MotionTables::add_evaluated`).
pub const FLAG_QUATERNION: u32 = 2;

gpu_struct! {
    /// One skeleton (a rig under one translation mode) and the motion it reads.
    #[derive(Default, PartialEq)]
    pub struct FkSkeleton as "FkSkeleton" {
        pub first_point: u32,
        pub joint_count: u32,
        /// Joints and End Sites.
        pub point_count: u32,
        /// Index in the motion values of frame 0's first channel.
        pub motion_first: u32,
        pub channel_count: u32,
        pub frame_count: u32,
        /// Which page of motion values holds its motion (`MotionTables`).
        pub page: u32,
    }
}
const _: () = assert!(size_of::<FkSkeleton>() == 28);

gpu_struct! {
    /// A joint or an End Site, in `Rig` order.
    #[derive(Default, PartialEq)]
    pub struct FkPoint as "FkPoint" {
        pub offset: [f32; 3],
        /// Index within the skeleton, or `NONE` for a root.
        pub parent: u32,
        /// Motion columns of the rotation channels in CHANNELS order; `NONE` past the last.
        pub rotation_columns: [u32; 3],
        /// The axis (0 = X, 1 = Y, 2 = Z) of rotation channel i in bits 8i..8i+7.
        pub rotation_axes: u32,
        /// Motion column of the X, Y and Z position channels, or `NONE`.
        pub position_columns: [u32; 3],
        pub flags: u32,
    }
}
const _: () = assert!(size_of::<FkPoint>() == 48);

gpu_struct! {
    /// One character to evaluate: which skeleton, at which frames, and where its output goes.
    #[derive(Default, PartialEq)]
    pub struct FkCharacter as "FkCharacter" {
        pub skeleton: u32,
        pub frame: u32,
        pub next: u32,
        /// 0 shows `frame`; towards 1, `next`.
        pub blend: f32,
        /// Index of the character's first point in the output.
        pub first_output: u32,
    }
}
const _: () = assert!(size_of::<FkCharacter>() == 20);

gpu_struct! {
    /// `world_from_point` of one point: three rows, the rotation in xyz and the translation in
    /// w (the layout of `render::MeshInstance::rows`, so bone instances can be built from it).
    #[derive(Default, PartialEq)]
    pub struct WorldTransform as "WorldTransform" {
        pub rows: [[f32; 4]; 3] => [row_0, row_1, row_2],
    }
}
const _: () = assert!(size_of::<WorldTransform>() == 48);

impl WorldTransform {
    pub fn translation(&self) -> glam::Vec3 {
        glam::Vec3::new(self.rows[0][3], self.rows[1][3], self.rows[2][3])
    }

    /// The rotation part, column-major as glam keeps it.
    pub fn rotation(&self) -> glam::Mat3 {
        let [r0, r1, r2] = self.rows;
        glam::Mat3::from_cols(
            glam::Vec3::new(r0[0], r1[0], r2[0]),
            glam::Vec3::new(r0[1], r1[1], r2[1]),
            glam::Vec3::new(r0[2], r1[2], r2[2]),
        )
    }
}

gpu_struct! {
    /// `DrawFigure` in gpu_fk/fk_draw.wgsl: one figure as drawn, where it stands and where its
    /// instance slots are.
    #[derive(Default, PartialEq)]
    pub struct DrawFigure as "DrawFigure" {
        /// Rows of display_from_file with the figure's placement; `w` is the translation.
        pub rows: [[f32; 4]; 3] => [row_0, row_1, row_2],
        /// Its skeleton's first row in the `PointLook` table.
        pub first_look: u32,
        pub joint_count: u32,
        pub point_count: u32,
        /// How far outside the view its box may be and it still shows (joint and bone radii,
        /// the shadow it casts), in display units.
        pub cull_margin: f32,
        /// The floor's height and the figure's, for its contact shadow.
        pub floor: f32,
        pub figure_height: f32,
        /// The contact shadow's strength against a figure alone.
        pub shadow_scale: f32,
        /// What it draws: `FIGURE_BONES`, `FIGURE_JOINTS`, `FIGURE_CAPSULES`.
        pub flags: u32,
    }
}
const _: () = assert!(size_of::<DrawFigure>() == 80);

gpu_struct! {
    /// `Cull` in gpu_fk/fk_draw.wgsl (a uniform): the view a frame is drawn with, so that
    /// figures out of it write no instances.
    #[derive(Default, PartialEq)]
    pub struct Cull as "Cull" {
        pub clip_from_world: [[f32; 4]; 4],
        /// 0: draw every figure.
        pub enabled: u32,
        pub padding: [u32; 3] => [],
    }
}
const _: () = assert!(size_of::<Cull>() == 80);

gpu_struct! {
    /// `FigureClock` in gpu_fk/fk_draw.wgsl: a figure's row of `FkCharacter` but the frames,
    /// which the `place` kernel fills in from its character's `Clock`.
    #[derive(Default, PartialEq)]
    pub struct FigureClock as "FigureClock" {
        pub skeleton: u32,
        pub first_output: u32,
        /// Its character's row in the clocks.
        pub clock: u32,
        pub frame_count: u32,
        /// How far (in frames) this copy runs ahead of its character.
        pub copy_frames: f32,
    }
}
const _: () = assert!(size_of::<FigureClock>() == 20);

/// `Clock::flags`: the clip loops (else it holds its ends).
pub const CLOCK_LOOP: u32 = 1;
/// `Clock::flags`: frames snap to the nearest.
pub const CLOCK_NEAREST: u32 = 2;
/// `Clock::flags`: the time is not a number; figures show frame 0.
pub const CLOCK_STILL: u32 = 4;

gpu_struct! {
    /// `Clock` in gpu_fk/fk_draw.wgsl: where a character is in its clip, in frames.
    #[derive(Default, PartialEq)]
    pub struct Clock as "Clock" {
        pub frames: f32,
        pub flags: u32,
    }
}
const _: () = assert!(size_of::<Clock>() == 8);

gpu_struct! {
    /// `FkPage` in gpu_fk/fk.wgsl (a uniform per page of motion values): the page's number,
    /// which FK compares with each skeleton's `page`.
    #[derive(Default, PartialEq)]
    pub struct FkPage as "FkPage" {
        /// x: the number; yzw: the uniform's 16-byte size.
        pub number: [u32; 4],
    }
}

gpu_struct! {
    /// `Drawn` in gpu_fk/fk_draw.wgsl: how many bone and joint instances the `instances`
    /// kernel wrote, the instance counts of the indirect draws.
    #[derive(Default, PartialEq)]
    pub struct Drawn as "Drawn" {
        pub bones: u32,
        pub joints: u32,
    }
}
