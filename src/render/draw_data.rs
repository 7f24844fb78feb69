//! What one frame draws, as plain data the caller builds: a `View` and instance lists. The
//! renderer knows nothing else about the frame (no skeleton, camera or file), so the window,
//! `kinema render`, the benches and the tests all hand it the same thing.

use glam::{Mat4, Vec3, Vec4};

use super::gpu_data::{LineVertex, MeshInstance, SkinMatrix};
use super::shadow::ShadowMap;

/// Where the frame is seen from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub clip_from_world: Mat4,
    /// The eye, for specular highlights.
    pub eye: Vec3,
    /// Unit vector towards the key light.
    pub light_direction: Vec3,
    /// The part of the target drawn into, in pixels (x, y, width, height); `None`: all of it.
    pub viewport: Option<[f32; 4]>,
}

/// The floor: where it is, how its grid is spaced and its colours.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Floor {
    pub height: f32,
    pub spacing: f32,
    /// Distance from `center_xz` at which the grid has faded out.
    pub fade_distance: f32,
    pub center_xz: [f32; 2],
    /// The floor's own tone under the lines: linear RGB and opacity.
    pub tone: Vec4,
    /// The grid lines, linear RGB (drawn more opaque than the tone).
    pub line: Vec3,
}

impl Floor {
    /// The dark theme's floor: a faint blue-grey tone with lighter lines.
    pub const DARK_TONE: Vec4 = Vec4::new(0.11, 0.12, 0.14, 0.55);
    pub const DARK_LINE: Vec3 = Vec3::new(0.42, 0.45, 0.5);
}

impl Floor {
    /// A grid in round numbers of the scene's units (1, 10, 100…), about a quarter of the
    /// figure's height, reaching well past what is shown.
    pub fn around(
        height: f32,
        figure_height: f32,
        center_xz: [f32; 2],
        scene_radius: f32,
    ) -> Floor {
        let spacing = 10f32.powf((figure_height.max(1e-6) / 4.0).log10().round());
        Floor {
            height,
            spacing,
            fade_distance: (scene_radius * 2.5).max(figure_height * 3.0),
            center_xz,
            ..Floor::default()
        }
    }
}

/// A soft dark disc on the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactShadow {
    pub center_xz: [f32; 2],
    pub radius: f32,
    pub strength: f32,
}

/// How finely spheres are tessellated: 20, 80 or 320 triangles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SphereDetail {
    Low,
    #[default]
    Medium,
    High,
}

impl SphereDetail {
    /// Enough triangles to look round at `radius_pixels` on screen: a crowd's joints are a
    /// few pixels across and need no more than an icosahedron; a close-up gets 320.
    pub fn for_radius_pixels(radius_pixels: f32) -> SphereDetail {
        if radius_pixels < 3.0 {
            SphereDetail::Low
        } else if radius_pixels < 12.0 {
            SphereDetail::Medium
        } else {
            SphereDetail::High
        }
    }

    pub(crate) fn index(self) -> usize {
        match self {
            SphereDetail::Low => 0,
            SphereDetail::Medium => 1,
            SphereDetail::High => 2,
        }
    }
}

/// The mesh bone instances are drawn with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BoneMesh {
    /// The tapered octahedron.
    #[default]
    Octahedron,
    /// An open cylinder (capsule bones: the caller adds spheres at the ends).
    Cylinder,
}

/// One skinned body: its mesh (kept on the GPU under `key` while frames draw it) with one
/// bind matrix per joint, where it stands, and this frame's world matrices of its joints.
#[derive(Clone, Copy, Debug)]
pub struct BodyDraw<'a> {
    /// Which mesh this is, from frame to frame: uploaded once per key.
    pub key: u64,
    pub mesh: &'a kinema_core::body::BodyMesh,
    /// Per joint, joint_from_bind.
    pub binds: &'a [SkinMatrix],
    /// display_from_file, rows.
    pub display: [[f32; 4]; 3],
    pub worlds: BodyWorlds<'a>,
    /// Linear RGB as unorm8.
    pub color: [u8; 4],
}

/// Where a body's joints' world matrices (file space, joints in order) are.
#[derive(Clone, Copy, Debug)]
pub enum BodyWorlds<'a> {
    /// Posed on the CPU: uploaded with the frame.
    Listed(&'a [SkinMatrix]),
    /// Posed by GPU FK: from this index of `GpuInstances::worlds`.
    OnGpu(u32),
}

/// Instances in draw order, in as many pieces as they were built in (one per thread).
pub type Parts<'a, T> = Vec<&'a [T]>;

/// Opaque bone and joint instances and contact shadows that are already on the GPU (written
/// by a compute pass: GPU FK), drawn with the frame's own lists. The buffers hold
/// `MeshInstance`s and `FloorInstance`s (src/render/gpu_data.rs) and have VERTEX usage;
/// whoever wrote them must have submitted that work before the frame.
#[derive(Clone, Copy, Debug)]
pub struct GpuInstances<'a> {
    pub bones: &'a wgpu::Buffer,
    pub bone_count: InstanceCount<'a>,
    pub joints: &'a wgpu::Buffer,
    pub joint_count: InstanceCount<'a>,
    pub shadows: &'a wgpu::Buffer,
    pub shadow_count: u32,
    /// FK's world matrices (`WorldTransform` rows, STORAGE usage), which bodies posed on the
    /// GPU (`BodyWorlds::OnGpu`) read.
    pub worlds: &'a wgpu::Buffer,
}

/// How many instances a GPU-written list holds.
#[derive(Clone, Copy, Debug)]
pub enum InstanceCount<'a> {
    /// Known on the CPU.
    Known(u32),
    /// A u32 at `offset` in `buffer` (COPY_SRC usage), written by the GPU before the frame:
    /// drawn with an indirect draw, never read back.
    OnGpu {
        buffer: &'a wgpu::Buffer,
        offset: u64,
    },
}

/// Everything one frame draws.
#[derive(Clone, Debug)]
pub struct DrawData<'a> {
    pub view: View,
    /// Linear RGB and opacity: 0 leaves a transparent image where nothing is drawn.
    pub background: Vec4,
    pub floor: Floor,
    pub show_grid: bool,
    /// Opaque bone meshes (the unit bone from y = 0 to 1, `bone_mesh`) and joint spheres
    /// (radius 1).
    pub bones: Parts<'a, MeshInstance>,
    pub bone_mesh: BoneMesh,
    pub joints: Parts<'a, MeshInstance>,
    /// Translucent bones and joints (colour alpha below 255), blended after the opaque ones
    /// without writing depth: onion-skin ghosts.
    pub ghost_bones: Parts<'a, MeshInstance>,
    pub ghost_joints: Parts<'a, MeshInstance>,
    /// Line segments: vertices in pairs.
    pub lines: Parts<'a, LineVertex>,
    /// Soft discs on the floor under each figure.
    pub shadows: Parts<'a, ContactShadow>,
    /// The key light's shadow map: the opaque bones and joints cast shadows on the floor and
    /// on each other. `None`: no shadow pass, and shading exactly as without one.
    pub shadow_map: Option<ShadowMap>,
    pub sphere_detail: SphereDetail,
    /// More opaque figures, already on the GPU; they cast and receive shadows as `bones`
    /// and `joints` do.
    pub gpu_instances: Option<GpuInstances<'a>>,
    /// Opaque skinned bodies; they cast and receive shadows as the bones do. Those posed on
    /// the GPU read `gpu_instances`' world matrices.
    pub bodies: Vec<BodyDraw<'a>>,
}

impl Default for DrawData<'_> {
    fn default() -> Self {
        DrawData {
            view: View::default(),
            background: Vec4::W,
            floor: Floor::default(),
            show_grid: false,
            bones: Vec::new(),
            bone_mesh: BoneMesh::default(),
            joints: Vec::new(),
            ghost_bones: Vec::new(),
            ghost_joints: Vec::new(),
            lines: Vec::new(),
            shadows: Vec::new(),
            shadow_map: None,
            sphere_detail: SphereDetail::default(),
            gpu_instances: None,
            bodies: Vec::new(),
        }
    }
}

impl Default for View {
    fn default() -> View {
        View {
            clip_from_world: Mat4::IDENTITY,
            eye: Vec3::Z,
            light_direction: Vec3::Y,
            viewport: None,
        }
    }
}

impl Default for Floor {
    fn default() -> Floor {
        Floor {
            height: 0.0,
            spacing: 1.0,
            fade_distance: 10.0,
            center_xz: [0.0, 0.0],
            tone: Floor::DARK_TONE,
            line: Floor::DARK_LINE,
        }
    }
}
