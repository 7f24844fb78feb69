//! The viewer: its egui UI through egui_kittest (clicks, drags, keys, snapshots), sound, and
//! the real window under Xvfb.
//! Each file of this folder is one module, so that the app's tests link into a few binaries
//! (cli, gpu, viewer) rather than one each.

#[path = "../common/mod.rs"]
mod common;

mod snapshot_tolerance;
mod sound;
mod viewer_camera;
mod viewer_character;
mod viewer_compare;
mod viewer_curves;
mod viewer_export;
mod viewer_fbx;
mod viewer_fix;
mod viewer_library;
mod viewer_ui;
mod window;
