//! A glTF or FBX file handed to Kinema (opened as a motion, by `import::from_bytes`, told by
//! its content): an error or a motion, and a motion read must be a BVH that passes the
//! model's checks and round trips, as every BVH Kinema holds does. The `gltf_import` and
//! `fbx_import` targets run it from corpora of their own format.

use crate::bvh::{assert_invariants, assert_round_trip};

pub fn check(bytes: &[u8]) {
    if let Ok(imported) = kinema_core::import::from_bytes(bytes) {
        assert_invariants(&imported.bvh);
        assert_round_trip(&imported.bvh);
    }
}
