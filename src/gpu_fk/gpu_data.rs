//! The `#[repr(C)]` structs the FK compute pass reads and writes, each the twin of the WGSL
//! struct of the same name in shaders/fk.wgsl. The size assertions catch a changed field here;
//! tests/gpu_layout.rs compares every member offset with the shader's, read by naga.

use std::mem::offset_of;

use bytemuck::{Pod, Zeroable};

use crate::render::gpu_data::StructLayout;

/// "No column" in a channel table, "no parent" for a root (`NONE` in the shader).
pub const NONE: u32 = u32::MAX;

/// `FkPoint::flags`: the joint's position channels are added to OFFSET, not replacing it.
pub const FLAG_ADD: u32 = 1;

/// `FkPoint::flags`: the joint's rotation is a quaternion (x, y, z, w) stored from
/// `rotation_columns[0]` on, and its position columns hold its whole local translation: a
/// motion uploaded from the CPU evaluator's caches (`MotionTables::add_evaluated`).
pub const FLAG_QUATERNION: u32 = 2;

/// One skeleton (a rig under one translation mode) and the motion it reads.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FkSkeleton {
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
const _: () = assert!(size_of::<FkSkeleton>() == 28);

/// A joint or an End Site, in `Rig` order.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FkPoint {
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
const _: () = assert!(size_of::<FkPoint>() == 48);

/// One character to evaluate: which skeleton, at which frames, and where its output goes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FkCharacter {
    pub skeleton: u32,
    pub frame: u32,
    pub next: u32,
    /// 0 shows `frame`; towards 1, `next`.
    pub blend: f32,
    /// Index of the character's first point in the output.
    pub first_output: u32,
}
const _: () = assert!(size_of::<FkCharacter>() == 20);

/// `world_from_point` of one point: three rows, the rotation in xyz and the translation in
/// w (the layout of `render::MeshInstance::rows`, so bone instances can be built from it).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct WorldTransform {
    pub rows: [[f32; 4]; 3],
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

/// `DrawFigure` in shaders/fk_draw.wgsl: one figure as drawn, where it stands and where its
/// instance slots are.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct DrawFigure {
    /// Rows of display_from_file with the figure's placement; `w` is the translation.
    pub rows: [[f32; 4]; 3],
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
    /// The WGSL struct's size is a multiple of its 16-byte alignment.
    pub padding: u32,
}
const _: () = assert!(size_of::<DrawFigure>() == 80);

/// `Cull` in shaders/fk_draw.wgsl (a uniform): the view a frame is drawn with, so that
/// figures out of it write no instances.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Cull {
    pub clip_from_world: [[f32; 4]; 4],
    /// 0: draw every figure.
    pub enabled: u32,
    pub padding: [u32; 3],
}
const _: () = assert!(size_of::<Cull>() == 80);

/// `PointLook` in shaders/fk_draw.wgsl: how one point of a skeleton is drawn.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct PointLook {
    /// Its parent point, or `NONE`.
    pub parent: u32,
    /// The radius of the bone that ends at this point.
    pub bone_radius: f32,
    pub joint_radius: f32,
    /// Linear RGB and alpha, unorm8, as `MeshInstance::color` (`u32::from_le_bytes`).
    pub bone_color: u32,
    pub joint_color: u32,
}
const _: () = assert!(size_of::<PointLook>() == 20);

/// `FigureClock` in shaders/fk_draw.wgsl: a figure's row of `FkCharacter` but the frames,
/// which the `place` kernel fills in from its character's `Clock`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FigureClock {
    pub skeleton: u32,
    pub first_output: u32,
    /// Its character's row in the clocks.
    pub clock: u32,
    pub frame_count: u32,
    /// How far (in frames) this copy runs ahead of its character.
    pub copy_frames: f32,
}
const _: () = assert!(size_of::<FigureClock>() == 20);

/// `Clock::flags`: the clip loops (else it holds its ends).
pub const CLOCK_LOOP: u32 = 1;
/// `Clock::flags`: frames snap to the nearest.
pub const CLOCK_NEAREST: u32 = 2;
/// `Clock::flags`: the time is not a number; figures show frame 0.
pub const CLOCK_STILL: u32 = 4;

/// `Clock` in shaders/fk_draw.wgsl: where a character is in its clip, in frames.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Clock {
    pub frames: f32,
    pub flags: u32,
}
const _: () = assert!(size_of::<Clock>() == 8);

/// Every struct above against its WGSL struct, for tests/gpu_layout.rs.
pub fn layouts() -> Vec<StructLayout> {
    let source = crate::render::FK_WGSL;
    vec![
        StructLayout {
            wgsl_name: "FkSkeleton",
            wgsl_source: source,
            size: size_of::<FkSkeleton>(),
            fields: vec![
                ("first_point", offset_of!(FkSkeleton, first_point)),
                ("joint_count", offset_of!(FkSkeleton, joint_count)),
                ("point_count", offset_of!(FkSkeleton, point_count)),
                ("motion_first", offset_of!(FkSkeleton, motion_first)),
                ("channel_count", offset_of!(FkSkeleton, channel_count)),
                ("frame_count", offset_of!(FkSkeleton, frame_count)),
                ("page", offset_of!(FkSkeleton, page)),
            ],
            attributes: None,
        },
        StructLayout {
            wgsl_name: "FkPoint",
            wgsl_source: source,
            size: size_of::<FkPoint>(),
            fields: vec![
                ("offset", offset_of!(FkPoint, offset)),
                ("parent", offset_of!(FkPoint, parent)),
                ("rotation_columns", offset_of!(FkPoint, rotation_columns)),
                ("rotation_axes", offset_of!(FkPoint, rotation_axes)),
                ("position_columns", offset_of!(FkPoint, position_columns)),
                ("flags", offset_of!(FkPoint, flags)),
            ],
            attributes: None,
        },
        StructLayout {
            wgsl_name: "FkCharacter",
            wgsl_source: source,
            size: size_of::<FkCharacter>(),
            fields: vec![
                ("skeleton", offset_of!(FkCharacter, skeleton)),
                ("frame", offset_of!(FkCharacter, frame)),
                ("next", offset_of!(FkCharacter, next)),
                ("blend", offset_of!(FkCharacter, blend)),
                ("first_output", offset_of!(FkCharacter, first_output)),
            ],
            attributes: None,
        },
        StructLayout {
            wgsl_name: "WorldTransform",
            wgsl_source: source,
            size: size_of::<WorldTransform>(),
            fields: vec![
                ("row_0", offset_of!(WorldTransform, rows)),
                ("row_1", offset_of!(WorldTransform, rows) + 16),
                ("row_2", offset_of!(WorldTransform, rows) + 32),
            ],
            attributes: None,
        },
        StructLayout {
            wgsl_name: "DrawFigure",
            wgsl_source: crate::render::FK_DRAW_WGSL,
            size: size_of::<DrawFigure>(),
            fields: vec![
                ("row_0", offset_of!(DrawFigure, rows)),
                ("row_1", offset_of!(DrawFigure, rows) + 16),
                ("row_2", offset_of!(DrawFigure, rows) + 32),
                ("first_look", offset_of!(DrawFigure, first_look)),
                ("joint_count", offset_of!(DrawFigure, joint_count)),
                ("point_count", offset_of!(DrawFigure, point_count)),
                ("cull_margin", offset_of!(DrawFigure, cull_margin)),
                ("floor", offset_of!(DrawFigure, floor)),
                ("figure_height", offset_of!(DrawFigure, figure_height)),
                ("shadow_scale", offset_of!(DrawFigure, shadow_scale)),
            ],
            attributes: None,
        },
        StructLayout {
            wgsl_name: "Cull",
            wgsl_source: crate::render::FK_DRAW_WGSL,
            size: size_of::<Cull>(),
            fields: vec![
                ("clip_from_world", offset_of!(Cull, clip_from_world)),
                ("enabled", offset_of!(Cull, enabled)),
            ],
            attributes: None,
        },
        StructLayout {
            wgsl_name: "FigureClock",
            wgsl_source: crate::render::FK_DRAW_WGSL,
            size: size_of::<FigureClock>(),
            fields: vec![
                ("skeleton", offset_of!(FigureClock, skeleton)),
                ("first_output", offset_of!(FigureClock, first_output)),
                ("clock", offset_of!(FigureClock, clock)),
                ("frame_count", offset_of!(FigureClock, frame_count)),
                ("copy_frames", offset_of!(FigureClock, copy_frames)),
            ],
            attributes: None,
        },
        StructLayout {
            wgsl_name: "Clock",
            wgsl_source: crate::render::FK_DRAW_WGSL,
            size: size_of::<Clock>(),
            fields: vec![
                ("frames", offset_of!(Clock, frames)),
                ("flags", offset_of!(Clock, flags)),
            ],
            attributes: None,
        },
        StructLayout {
            wgsl_name: "PointLook",
            wgsl_source: crate::render::FK_DRAW_WGSL,
            size: size_of::<PointLook>(),
            fields: vec![
                ("parent", offset_of!(PointLook, parent)),
                ("bone_radius", offset_of!(PointLook, bone_radius)),
                ("joint_radius", offset_of!(PointLook, joint_radius)),
                ("bone_color", offset_of!(PointLook, bone_color)),
                ("joint_color", offset_of!(PointLook, joint_color)),
            ],
            attributes: None,
        },
    ]
}
