//! Real GPU work on lavapipe: golden images, the body, video export, FK on the GPU, the Pod
//! layouts and every shader through naga.
//! Each file of this folder is one module, so that the app's tests link into a few binaries
//! (cli, gpu, viewer) rather than one each.

#[path = "../common/mod.rs"]
mod common;

mod body;
mod export;
mod gpu_fk;
mod gpu_fk_images;
mod gpu_layout;
mod render;
mod shader_validation;
