//! The numbers that decide how a posed figure is drawn, read by both builders of its
//! instances: the CPU's (`skeleton::append_instances`, `figures::contact_shadow`) and GPU FK's
//! (shaders/fk_draw.wgsl, through the prelude `crate::shaders` writes from these very
//! constants). Change one here and both paths change.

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
