//! How a posed figure is drawn, for both builders of its instances: the CPU's
//! (`stage::append_instances`, the stage's contact shadows) and GPU FK's (gpu_fk/fk_draw.wgsl,
//! through the prelude `gpu_fk::fk_shaders` writes from these very constants and structs).
//! Below both `stage` and `gpu_fk`, so neither reaches into the other for a rule: change one
//! here and both paths change.

use crate::render::gpu_data::gpu_struct;

/// A bone shorter than this many of its radii is not drawn: it would show as a flat disc.
pub const SHORTEST_BONE_IN_RADII: f32 = 0.05;

/// A bone's roll comes from its parent joint's x axis; when what is left of that axis off the
/// bone has a squared length below this, the two are parallel and any perpendicular rolls it.
pub const PARALLEL_ROLL_SQUARED: f32 = 1e-8;

/// A capsule bone's radius against the octahedron's widest: as heavy a figure, not a thicker
/// one.
pub const CAPSULE_RADIUS: f32 = 0.62;

/// A contact shadow's radius: this share of the figure's widest spread over the floor…
pub const SHADOW_RADIUS_OF_SPREAD: f32 = 0.6;
/// …and at least this share of its height, so a figure seen standing still casts one.
pub const SHADOW_RADIUS_OF_HEIGHT: f32 = 0.22;

/// A contact shadow's strength with the figure on the floor…
pub const SHADOW_STRENGTH: f32 = 0.5;
/// …losing up to this share of it as the figure's lowest point rises…
pub const SHADOW_LIFT_FADE: f32 = 0.7;
/// …over this share of the figure's height (a jump fades its shadow).
pub const SHADOW_LIFT_OF_HEIGHT: f32 = 0.5;

/// How strong contact shadows are beside the shadow map, against alone (both paths scale
/// each figure's on the CPU).
pub const CONTACT_SHADOW_WITH_MAP: f32 = 0.5;

/// "No column" in a channel table, "no parent" for a root (`NONE` in the shader).
pub const NONE: u32 = u32::MAX;

/// `DrawFigure::flags`: the figure's bones are drawn; its joints are; its bones are capsules
/// (a cylinder and a sphere at each end) rather than octahedra.
pub const FIGURE_BONES: u32 = 1;
pub const FIGURE_JOINTS: u32 = 2;
pub const FIGURE_CAPSULES: u32 = 4;

gpu_struct! {
    /// `PointLook` in gpu_fk/fk_draw.wgsl: how one point of a skeleton is drawn.
    #[derive(Default, PartialEq)]
    pub struct PointLook as "PointLook" {
        /// Its parent point, or `NONE`.
        pub parent: u32,
        /// The radius of the bone that ends at this point.
        pub bone_radius: f32,
        pub joint_radius: f32,
        /// Linear RGB and alpha, unorm8, as `MeshInstance::color` (`u32::from_le_bytes`).
        pub bone_color: u32,
        pub joint_color: u32,
    }
}
const _: () = assert!(size_of::<PointLook>() == 20);
