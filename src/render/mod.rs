//! Rendering, knowing only the GPU: the context (`gpu`), the Pod data the shaders read
//! (`gpu_data`), per-frame draw data (`draw_data`), the long-lived `SceneRenderer`, the key
//! light's shadow map (`shadow`), the offscreen target (`offscreen`) and text drawn over an
//! image (`text`). It names no skeleton, camera or file: `stage` turns motion
//! into `DrawData`, and the window, `kinema render` and the tests hand that in.

mod body;
mod buffers;
pub(crate) use buffers::unmapped_buffer;
pub mod draw_data;
pub mod gpu;
pub mod gpu_data;
pub mod mesh;
pub mod offscreen;
mod pipelines;
pub mod scene;
pub mod shadow;
pub mod text;

pub use draw_data::{
    BodyDraw, BodyWorlds, BoneMesh, ContactShadow, DrawData, Floor, GpuInstances, InstanceCount,
    Parts, SphereDetail, View,
};
pub use gpu::{AdapterPreference, Gpu, GpuError};
pub use gpu_data::{LineVertex, MeshInstance, SkinMatrix};
pub use scene::{FrameBuffers, RenderTargets, SceneRenderer};
pub use shadow::ShadowMap;

/// WGSL has no includes: the shared uniforms (scene.wgsl) are put in front of each shader.
/// These exact strings are what the renderer compiles and what the shader tests validate.
pub const SKELETON_WGSL: &str = concat!(
    include_str!("../../shaders/scene.wgsl"),
    include_str!("../../shaders/skeleton.wgsl")
);
/// Skinned bodies: after the skeleton shader, whose vertex output and lighting they share.
pub const BODY_WGSL: &str = concat!(
    include_str!("../../shaders/scene.wgsl"),
    include_str!("../../shaders/skeleton.wgsl"),
    include_str!("../../shaders/body.wgsl")
);
pub const GRID_WGSL: &str = concat!(
    include_str!("../../shaders/scene.wgsl"),
    include_str!("../../shaders/grid.wgsl")
);
pub const LINES_WGSL: &str = concat!(
    include_str!("../../shaders/scene.wgsl"),
    include_str!("../../shaders/lines.wgsl")
);

/// The forward-kinematics compute shader (`crate::gpu_fk`): no scene uniforms, but the
/// structs both FK kernels share (fk_shared.wgsl) in front.
pub const FK_WGSL: &str = concat!(
    include_str!("../../shaders/fk_shared.wgsl"),
    include_str!("../../shaders/fk.wgsl")
);

/// The second kernel of GPU FK: bone and joint instances and contact shadows from its world
/// transforms; the shared structs in front too.
pub const FK_DRAW_WGSL: &str = concat!(
    include_str!("../../shaders/fk_shared.wgsl"),
    include_str!("../../shaders/fk_draw.wgsl")
);

/// Every shader the renderer compiles: its file name and the exact source.
pub const SHADERS: [(&str, &str); 6] = [
    ("skeleton.wgsl", SKELETON_WGSL),
    ("body.wgsl", BODY_WGSL),
    ("grid.wgsl", GRID_WGSL),
    ("lines.wgsl", LINES_WGSL),
    ("fk.wgsl", FK_WGSL),
    ("fk_draw.wgsl", FK_DRAW_WGSL),
];
