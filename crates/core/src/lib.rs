//! Kinema's core, without the GPU stack: what a Python user, a batch job and the viewer all
//! need from a parsed BVH file.
//!
//! - [`pose`]: forward kinematics (the rules: docs/fk.md), slerp, the translation rules;
//! - [`analysis`]: bounds, figure size, units, up axis, lint, compare;
//! - [`edit`]: the conversions behind `kinema convert`, checked by FK; [`gltf`]: glTF 2.0
//!   out, with [`body`]'s mannequin skinned to the joints;
//! - [`playback`]: the playback clock (pure logic; whatever drives it lives in the app), and
//!   [`sound_sync`]: the clock kept on a sound device's clock while sound plays;
//! - [`files`]: outputs written whole or not at all; [`scan`]: every `.bvh` under folders.

pub mod analysis;
pub mod body;
pub mod edit;
pub mod files;
pub mod gltf;
pub mod import;
pub mod joint_names;
pub(crate) mod joint_tree;
pub mod playback;
pub mod pose;
pub mod retarget;
pub mod scan;
pub mod sound_decode;
pub mod sound_sync;
pub mod world_motion;
