//! Everything the CPU hands the GPU byte for byte: `#[repr(C)]` Pod structs that a WGSL file
//! declares too, each with its vertex buffer layout.
//!
//! The WGSL side is checked, not trusted: each struct is declared through [`gpu_struct!`],
//! which reads its member names and offsets from the struct itself, and `tests/gpu/gpu_layout.rs`
//! compares them (sizes, offsets, vertex-attribute types) with the struct of the same name in
//! the shader the renderer compiles, read with naga. Every struct a shader shares with the CPU
//! must have its twin here or in `gpu_fk::fk_data`: the test lists any without one.

use glam::Vec3;
use std::mem::size_of;

/// Declares a `#[repr(C)]` Pod struct that WGSL declares too (`as "WgslName"`) and its
/// [`GpuStruct`] impl, whose members are read from the fields themselves, so a layout is
/// written once. A field WGSL spells as several members (a matrix's rows in a vertex input,
/// which cannot hold arrays) names them after `=>`; one WGSL lacks (padding), `=> []`.
macro_rules! gpu_struct {
    (
        $(#[$meta:meta])*
        pub struct $name:ident as $wgsl:literal {
            $(
                $(#[$field_meta:meta])*
                pub $field:ident : $field_ty:ty $(=> [$($member:ident),*])?
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
        pub struct $name {
            $( $(#[$field_meta])* pub $field: $field_ty, )*
        }

        impl $crate::render::gpu_data::GpuStruct for $name {
            const WGSL_NAME: &'static str = $wgsl;

            fn members() -> Vec<(&'static str, usize)> {
                let mut members = Vec::new();
                $(
                    let names: &[&'static str] =
                        $crate::render::gpu_data::gpu_struct!(@names $field $(, [$($member),*])?);
                    // The members of one field split its bytes evenly (rows of a matrix).
                    let stride = size_of::<$field_ty>() / names.len().max(1);
                    for (i, name) in names.iter().enumerate() {
                        members.push((*name, std::mem::offset_of!($name, $field) + i * stride));
                    }
                )*
                members
            }
        }
    };
    (@names $field:ident) => { &[stringify!($field)] };
    (@names $field:ident, [$($member:ident),*]) => { &[$(stringify!($member)),*] };
}
pub(crate) use gpu_struct;

/// A Pod struct with a WGSL twin: its WGSL name and its members as WGSL names them, with
/// their byte offsets, in order. Made by [`gpu_struct!`].
pub trait GpuStruct: bytemuck::Pod {
    const WGSL_NAME: &'static str;
    fn members() -> Vec<(&'static str, usize)>;
}

/// `FloorInstance` kinds (`center_size_kind[3]`, shared with grid.wgsl and fk_draw.wgsl
/// through the prelude `render::scene_shaders` writes): the grid, a contact shadow, and the bare
/// floor that catches the shadow map's shadows when the grid is off.
pub const FLOOR_GRID: f32 = 0.0;
pub const FLOOR_CONTACT_SHADOW: f32 = 1.0;
pub const FLOOR_SHADOW_ONLY: f32 = 2.0;

gpu_struct! {
    /// `Scene` in render/scene.wgsl: the per-frame uniforms every scene shader reads.
    pub struct SceneUniforms as "Scene" {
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
}

const _: () = assert!(size_of::<SceneUniforms>() == 304);

gpu_struct! {
    /// `VertexIn` locations 0 and 1 in render/skeleton.wgsl: one vertex of the bone or joint mesh.
    pub struct Vertex as "VertexIn" {
        pub position: [f32; 3],
        pub normal: [f32; 3],
    }
}

impl Vertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

    pub fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        buffer_layout::<Vertex>(&Self::ATTRIBUTES, wgpu::VertexStepMode::Vertex)
    }
}

gpu_struct! {
    /// `VertexIn` locations 2 to 5 in render/skeleton.wgsl: one bone or joint (or ghost) mesh
    /// placed in the world. 52 bytes: a 1000-character crowd uploads about 3 MB a frame.
    #[derive(PartialEq)]
    pub struct MeshInstance as "VertexIn" {
        /// Rows of the 3x4 `world_from_mesh` matrix; `w` is the translation.
        pub rows: [[f32; 4]; 3] => [row_0, row_1, row_2],
        /// Linear RGB as unorm8; alpha is the opacity of translucent (ghost) instances.
        pub color: [u8; 4],
    }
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

gpu_struct! {
    /// `FloorIn` in render/grid.wgsl: the grid (kind 0) or one contact shadow (kind 1).
    pub struct FloorInstance as "FloorIn" {
        /// x, z: centre; half size (grid) or radius (shadow); kind.
        pub center_size_kind: [f32; 4],
        pub strength: f32,
    }
}

const _: () = assert!(size_of::<FloorInstance>() == 20);

impl FloorInstance {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32];

    pub fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        buffer_layout::<FloorInstance>(&Self::ATTRIBUTES, wgpu::VertexStepMode::Instance)
    }
}

gpu_struct! {
    /// `LineIn` in render/lines.wgsl: one end of a world-space line segment (trails, guides).
    /// Segments are consecutive pairs.
    #[derive(PartialEq)]
    pub struct LineVertex as "LineIn" {
        pub position: [f32; 3],
        /// Linear RGB and opacity, unorm8.
        pub color: [u8; 4],
    }
}

const _: () = assert!(size_of::<LineVertex>() == 16);

impl LineVertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Unorm8x4];

    pub fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        buffer_layout::<LineVertex>(&Self::ATTRIBUTES, wgpu::VertexStepMode::Vertex)
    }
}

gpu_struct! {
    /// `BodyVertexIn` locations 0 to 3 in render/body.wgsl: one vertex of a skinned body.
    #[derive(PartialEq)]
    pub struct BodyVertex as "BodyVertexIn" {
        pub position: [f32; 3],
        pub normal: [f32; 3],
        /// Indices into the body's skin matrices.
        pub joints: [u16; 4],
        pub weights: [f32; 4],
        /// Linear RGB as unorm8, times the body's colour: white for the mannequin.
        pub color: [u8; 4] => [vertex_color],
    }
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

gpu_struct! {
    /// `BodyVertexIn` locations 4, 5 and 7 to 10 in render/body.wgsl: one body drawn (an
    /// instance).
    #[derive(PartialEq)]
    pub struct BodyInstance as "BodyVertexIn" {
        /// Linear RGB as unorm8.
        pub color: [u8; 4],
        /// Where its joints' world matrices start in the frame's list (or GPU FK's output).
        pub first_world: u32,
        /// Where its mesh's bind matrices start in the frame's list.
        pub first_bind: u32,
        /// display_from_file, rows of 3x4.
        pub display: [[f32; 4]; 3] => [display_0, display_1, display_2],
    }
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

gpu_struct! {
    /// `SkinMatrix` in render/body.wgsl: rows of a 3x4 affine matrix, a joint's world matrix or a
    /// mesh's bind matrix (laid out as GPU FK's `WorldTransform`).
    #[derive(PartialEq)]
    pub struct SkinMatrix as "SkinMatrix" {
        pub rows: [[f32; 4]; 3] => [row_0, row_1, row_2],
    }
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

/// How one Rust struct is laid out, for comparing with the WGSL struct of the same name.
pub struct StructLayout {
    /// The WGSL struct's name.
    pub wgsl_name: &'static str,
    /// The shader that declares it, as the renderer compiles it.
    pub wgsl_source: &'static str,
    pub size: usize,
    /// Member name (as WGSL names it) and byte offset, in order.
    pub fields: Vec<(&'static str, usize)>,
    /// For vertex inputs: the attributes the pipeline declares; `None` for uniform and
    /// storage structs, whose WGSL member offsets must equal `fields`.
    pub attributes: Option<&'static [wgpu::VertexAttribute]>,
}

impl StructLayout {
    /// A uniform or storage struct `T` as the shader `wgsl_source` declares it.
    pub fn of<T: GpuStruct>(wgsl_source: &'static str) -> StructLayout {
        StructLayout {
            wgsl_name: T::WGSL_NAME,
            wgsl_source,
            size: size_of::<T>(),
            fields: T::members(),
            attributes: None,
        }
    }

    /// A vertex buffer of `T`s read through `attributes`.
    pub fn vertex<T: GpuStruct>(
        wgsl_source: &'static str,
        attributes: &'static [wgpu::VertexAttribute],
    ) -> StructLayout {
        StructLayout {
            attributes: Some(attributes),
            ..StructLayout::of::<T>(wgsl_source)
        }
    }
}
