//! Everything the CPU hands the GPU byte for byte: `#[repr(C)]` Pod structs that a WGSL file
//! declares too, each with its vertex buffer layout.
//!
//! The WGSL side is checked, not trusted: `tests/gpu_layout.rs` reads every struct below from
//! the shaders the renderer compiles (with naga) and compares sizes, field offsets and
//! vertex-attribute types with [`layouts`]. Change one side and the test says which field.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use std::mem::{offset_of, size_of};

/// `Scene` in shaders/scene.wgsl: the per-frame uniforms every scene shader reads.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct SceneUniforms {
    pub clip_from_world: [[f32; 4]; 4],
    pub eye: [f32; 4],
    /// xyz: unit vector towards the key light.
    pub light_direction: [f32; 4],
    pub key_color: [f32; 4],
    pub sky_color: [f32; 4],
    pub ground_color: [f32; 4],
    /// x: floor height, y: grid spacing, z: grid fade distance.
    pub floor: [f32; 4],
    /// xz: where the grid is centred.
    pub grid_center: [f32; 4],
    /// The floor's own tone (linear RGB, opacity) and its grid lines' colour (linear RGB).
    pub floor_tone: [f32; 4],
    pub floor_line: [f32; 4],
    /// World to the key light's shadow-map clip space (orthographic, depth 0..1).
    pub light_clip_from_world: [[f32; 4]; 4],
    /// x: 1 with the shadow map, 0 without; y: how dark a full shadow makes the floor;
    /// zw: the PCF tap step in shadow-map uv.
    pub shadow: [f32; 4],
    /// x: how far receivers move along their normal before the lookup (world units);
    /// y: depth bias (light clip units).
    pub shadow_bias: [f32; 4],
}

const _: () = assert!(size_of::<SceneUniforms>() == 304);

/// `VertexIn` locations 0 and 1 in shaders/skeleton.wgsl: one vertex of the bone or joint mesh.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

impl Vertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

    pub fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        buffer_layout::<Vertex>(&Self::ATTRIBUTES, wgpu::VertexStepMode::Vertex)
    }
}

/// `VertexIn` locations 2 to 5 in shaders/skeleton.wgsl: one bone or joint (or ghost) mesh
/// placed in the world. 52 bytes: a 1000-character crowd uploads about 3 MB a frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MeshInstance {
    /// Rows of the 3x4 `world_from_mesh` matrix; `w` is the translation.
    pub rows: [[f32; 4]; 3],
    /// Linear RGB as unorm8; alpha is the opacity of translucent (ghost) instances.
    pub color: [u8; 4],
}

const _: () = assert!(size_of::<MeshInstance>() == 52);

impl MeshInstance {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 4] = wgpu::vertex_attr_array![
        2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Unorm8x4
    ];

    /// From the three columns of the linear part and the translation.
    #[inline]
    pub fn from_columns(x: Vec3, y: Vec3, z: Vec3, translation: Vec3, color: [u8; 4]) -> Self {
        MeshInstance {
            rows: [
                [x.x, y.x, z.x, translation.x],
                [x.y, y.y, z.y, translation.y],
                [x.z, y.z, z.z, translation.z],
            ],
            color,
        }
    }

    /// The mesh's origin in the world (a joint's centre, a bone's start).
    pub fn origin(&self) -> Vec3 {
        Vec3::new(self.rows[0][3], self.rows[1][3], self.rows[2][3])
    }

    pub fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        buffer_layout::<MeshInstance>(&Self::ATTRIBUTES, wgpu::VertexStepMode::Instance)
    }
}

/// `FloorIn` in shaders/grid.wgsl: the grid (kind 0) or one contact shadow (kind 1).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FloorInstance {
    /// x, z: centre; half size (grid) or radius (shadow); kind.
    pub center_size_kind: [f32; 4],
    pub strength: f32,
}

const _: () = assert!(size_of::<FloorInstance>() == 20);

impl FloorInstance {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32];

    pub fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        buffer_layout::<FloorInstance>(&Self::ATTRIBUTES, wgpu::VertexStepMode::Instance)
    }
}

/// `LineIn` in shaders/lines.wgsl: one end of a world-space line segment (trails, guides).
/// Segments are consecutive pairs.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LineVertex {
    pub position: [f32; 3],
    /// Linear RGB and opacity, unorm8.
    pub color: [u8; 4],
}

const _: () = assert!(size_of::<LineVertex>() == 16);

impl LineVertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Unorm8x4];

    pub fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        buffer_layout::<LineVertex>(&Self::ATTRIBUTES, wgpu::VertexStepMode::Vertex)
    }
}

/// `BodyVertexIn` locations 0 to 3 in shaders/body.wgsl: one vertex of a skinned body.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct BodyVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// Indices into the body's skin matrices.
    pub joints: [u16; 4],
    pub weights: [f32; 4],
    /// Linear RGB as unorm8, times the body's colour: white for the mannequin.
    pub color: [u8; 4],
}

const _: () = assert!(size_of::<BodyVertex>() == 52);

impl BodyVertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32x3, 2 => Uint16x4, 3 => Float32x4, 6 => Unorm8x4
    ];

    pub fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        buffer_layout::<BodyVertex>(&Self::ATTRIBUTES, wgpu::VertexStepMode::Vertex)
    }
}

/// `BodyVertexIn` locations 4, 5 and 7 to 10 in shaders/body.wgsl: one body drawn (an
/// instance).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct BodyInstance {
    /// Linear RGB as unorm8.
    pub color: [u8; 4],
    /// Where its joints' world matrices start in the frame's list (or GPU FK's output).
    pub first_world: u32,
    /// Where its mesh's bind matrices start in the frame's list.
    pub first_bind: u32,
    /// display_from_file, rows of 3x4.
    pub display: [[f32; 4]; 3],
}

const _: () = assert!(size_of::<BodyInstance>() == 60);

impl BodyInstance {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 6] = wgpu::vertex_attr_array![
        4 => Unorm8x4, 5 => Uint32, 7 => Uint32, 8 => Float32x4, 9 => Float32x4, 10 => Float32x4
    ];

    pub fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        buffer_layout::<BodyInstance>(&Self::ATTRIBUTES, wgpu::VertexStepMode::Instance)
    }
}

/// `SkinMatrix` in shaders/body.wgsl: rows of a 3x4 affine matrix, a joint's world matrix or a
/// mesh's bind matrix (laid out as GPU FK's `WorldTransform`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SkinMatrix {
    pub rows: [[f32; 4]; 3],
}

impl SkinMatrix {
    pub fn from_affine(transform: &glam::Affine3A) -> SkinMatrix {
        SkinMatrix::from_mat4(&glam::Mat4::from(*transform))
    }

    /// The top three rows of `matrix` (an affine one).
    pub fn from_mat4(matrix: &glam::Mat4) -> SkinMatrix {
        SkinMatrix {
            rows: [
                matrix.row(0).to_array(),
                matrix.row(1).to_array(),
                matrix.row(2).to_array(),
            ],
        }
    }

    pub const IDENTITY: SkinMatrix = SkinMatrix {
        rows: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ],
    };
}

/// A vertex buffer of `T`s read through `attributes`.
fn buffer_layout<T>(
    attributes: &'static [wgpu::VertexAttribute],
    step_mode: wgpu::VertexStepMode,
) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<T>() as wgpu::BufferAddress,
        step_mode,
        attributes,
    }
}

/// How one Rust struct is laid out, for comparing with the WGSL struct of the same role.
pub struct StructLayout {
    /// The WGSL struct's name.
    pub wgsl_name: &'static str,
    /// The shader that declares it, as the renderer compiles it.
    pub wgsl_source: &'static str,
    pub size: usize,
    /// Field name and byte offset, in order.
    pub fields: Vec<(&'static str, usize)>,
    /// For vertex inputs: the attributes the pipeline declares; `None` for uniforms, whose
    /// WGSL member offsets must equal `fields`.
    pub attributes: Option<&'static [wgpu::VertexAttribute]>,
}

/// Every struct above, as the layout test reads them.
pub fn layouts() -> Vec<StructLayout> {
    use super::{BODY_WGSL, GRID_WGSL, LINES_WGSL, SKELETON_WGSL};
    vec![
        StructLayout {
            wgsl_name: "Scene",
            wgsl_source: SKELETON_WGSL,
            size: size_of::<SceneUniforms>(),
            fields: vec![
                (
                    "clip_from_world",
                    offset_of!(SceneUniforms, clip_from_world),
                ),
                ("eye", offset_of!(SceneUniforms, eye)),
                (
                    "light_direction",
                    offset_of!(SceneUniforms, light_direction),
                ),
                ("key_color", offset_of!(SceneUniforms, key_color)),
                ("sky_color", offset_of!(SceneUniforms, sky_color)),
                ("ground_color", offset_of!(SceneUniforms, ground_color)),
                ("floor", offset_of!(SceneUniforms, floor)),
                ("grid_center", offset_of!(SceneUniforms, grid_center)),
                ("floor_tone", offset_of!(SceneUniforms, floor_tone)),
                ("floor_line", offset_of!(SceneUniforms, floor_line)),
                (
                    "light_clip_from_world",
                    offset_of!(SceneUniforms, light_clip_from_world),
                ),
                ("shadow", offset_of!(SceneUniforms, shadow)),
                ("shadow_bias", offset_of!(SceneUniforms, shadow_bias)),
            ],
            attributes: None,
        },
        StructLayout {
            wgsl_name: "VertexIn",
            wgsl_source: SKELETON_WGSL,
            size: size_of::<Vertex>(),
            fields: vec![
                ("position", offset_of!(Vertex, position)),
                ("normal", offset_of!(Vertex, normal)),
            ],
            attributes: Some(&Vertex::ATTRIBUTES),
        },
        StructLayout {
            wgsl_name: "VertexIn",
            wgsl_source: SKELETON_WGSL,
            size: size_of::<MeshInstance>(),
            fields: vec![
                ("row_0", offset_of!(MeshInstance, rows)),
                ("row_1", offset_of!(MeshInstance, rows) + 16),
                ("row_2", offset_of!(MeshInstance, rows) + 32),
                ("color", offset_of!(MeshInstance, color)),
            ],
            attributes: Some(&MeshInstance::ATTRIBUTES),
        },
        StructLayout {
            wgsl_name: "FloorIn",
            wgsl_source: GRID_WGSL,
            size: size_of::<FloorInstance>(),
            fields: vec![
                (
                    "center_size_kind",
                    offset_of!(FloorInstance, center_size_kind),
                ),
                ("strength", offset_of!(FloorInstance, strength)),
            ],
            attributes: Some(&FloorInstance::ATTRIBUTES),
        },
        StructLayout {
            wgsl_name: "LineIn",
            wgsl_source: LINES_WGSL,
            size: size_of::<LineVertex>(),
            fields: vec![
                ("position", offset_of!(LineVertex, position)),
                ("color", offset_of!(LineVertex, color)),
            ],
            attributes: Some(&LineVertex::ATTRIBUTES),
        },
        StructLayout {
            wgsl_name: "BodyVertexIn",
            wgsl_source: BODY_WGSL,
            size: size_of::<BodyVertex>(),
            fields: vec![
                ("position", offset_of!(BodyVertex, position)),
                ("normal", offset_of!(BodyVertex, normal)),
                ("joints", offset_of!(BodyVertex, joints)),
                ("weights", offset_of!(BodyVertex, weights)),
                ("vertex_color", offset_of!(BodyVertex, color)),
            ],
            attributes: Some(&BodyVertex::ATTRIBUTES),
        },
        StructLayout {
            wgsl_name: "BodyVertexIn",
            wgsl_source: BODY_WGSL,
            size: size_of::<BodyInstance>(),
            fields: vec![
                ("color", offset_of!(BodyInstance, color)),
                ("first_world", offset_of!(BodyInstance, first_world)),
                ("first_bind", offset_of!(BodyInstance, first_bind)),
                ("display_0", offset_of!(BodyInstance, display)),
                ("display_1", offset_of!(BodyInstance, display) + 16),
                ("display_2", offset_of!(BodyInstance, display) + 32),
            ],
            attributes: Some(&BodyInstance::ATTRIBUTES),
        },
        StructLayout {
            wgsl_name: "SkinMatrix",
            wgsl_source: BODY_WGSL,
            size: size_of::<SkinMatrix>(),
            fields: vec![
                ("row_0", offset_of!(SkinMatrix, rows)),
                ("row_1", offset_of!(SkinMatrix, rows) + 16),
                ("row_2", offset_of!(SkinMatrix, rows) + 32),
            ],
            attributes: None,
        },
    ]
}
