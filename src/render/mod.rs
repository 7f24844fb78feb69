//! Rendering, knowing only the GPU: the context (`gpu`), the Pod data the shaders read
//! (`gpu_data`), per-frame draw data (`draw_data`), the long-lived `SceneRenderer`, the key
//! light's shadow map (`shadow`), the offscreen target (`offscreen`) and text drawn over an
//! image (`text`). It names no skeleton, camera or file: `stage` turns motion
//! into `DrawData`, and the window, `kinema render` and the tests hand that in.

mod body_draw;
mod buffers;
pub(crate) use buffers::unmapped_buffer;
pub mod draw_data;
pub mod gpu;
pub mod gpu_data;
pub mod mesh;
pub mod offscreen;
pub mod pipeline_cache;
mod pipelines;
pub mod scene;
pub mod scene_shaders;
pub mod shadow;
pub mod text;

pub use draw_data::{
    BodyDraw, BodyWorlds, BoneMesh, ContactShadow, DrawData, Floor, GpuInstances, InstanceCount,
    Parts, SphereDetail, View,
};
pub use gpu::{AdapterPreference, Gpu, GpuError};
pub use gpu_data::{LineVertex, MeshInstance, SkinMatrix};
pub use scene::{FrameBuffers, RenderTargets, SceneRenderer, ShadowMaps};
pub use shadow::ShadowMap;
