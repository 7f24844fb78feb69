//! Kinema: a fast, real-time viewer for BVH motion capture.
//!
//! The library holds everything the `kinema` binary runs, so that tests drive the same code.

pub mod analysis;
pub mod camera;
pub mod cli;
pub mod desktop;
pub mod export;
pub mod gpu_fk;
pub mod headless;
pub mod library;
pub mod motion_file;
pub mod playback;
pub mod pose;
pub mod render;
pub mod stage;
pub mod viewer;
