//! Kinema: a fast, real-time viewer for BVH motion capture.
//!
//! The library holds everything the `kinema` binary runs, so that tests drive the same code.

pub mod camera;
pub mod cli;
pub mod config;
pub mod desktop;
pub mod export;
pub mod figure_rules;
pub mod gpu_fk;
pub mod headless;
pub mod library;
pub mod motion_file;
pub mod on_character;
pub mod posing;
pub mod render;
pub mod sound;
pub mod stage;
pub mod viewer;
pub mod wgsl;

// The GPU-free core, under the names the app's modules have always used.
pub use kinema_core::{analysis, edit, playback, pose};

/// A number no other call in this process returns: what the stage, its characters and the
/// library view are told apart by (what GPU FK uploaded is kept per character and library).
pub(crate) fn unique_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}
