//! Rendering: the GPU context, the scene renderer, per-frame instance data and the offscreen
//! path (`kinema render`, tests).

pub mod gpu;
pub mod instances;
pub mod mesh;
pub mod offscreen;
pub mod scene;

pub use gpu::{AdapterPreference, Gpu, GpuError};
pub use scene::{ContactShadow, Floor, RenderTargets, SceneFrame, SceneRenderer};

/// WGSL has no includes: the shared uniforms (scene.wgsl) are put in front of each shader.
pub const SKELETON_WGSL: &str = concat!(
    include_str!("../../shaders/scene.wgsl"),
    include_str!("../../shaders/skeleton.wgsl")
);
pub const GRID_WGSL: &str = concat!(
    include_str!("../../shaders/scene.wgsl"),
    include_str!("../../shaders/grid.wgsl")
);
