//! Kinema: a fast, real-time viewer for BVH motion capture.
//!
//! The library holds everything the `kinema` binary runs, so that tests drive the same code.

pub mod analysis;
pub mod cli;
pub mod motion_file;
pub mod pose;
