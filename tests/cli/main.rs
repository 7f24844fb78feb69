//! The command line and the CPU-only library, end to end: every subcommand run as a user
//! runs it, FK against an independent implementation, glTF out and in, retargeting.
//! Each file of this folder is one module, so that the app's tests link into a few binaries
//! (cli, gpu, viewer) rather than one each.

#[path = "../common/mod.rs"]
mod common;

mod cli;
mod cli_render;
mod compare;
mod convert;
mod desktop;
mod fbx_in;
mod fix;
mod fk_reference;
mod gltf_io;
mod import_seam;
mod lint;
mod retarget;
mod translation_auto;
mod up_axis;
