//! `convert motion.bvh --onto hero.glb -o out.glb`: the character's own file with the
//! retargeted motion as its animation. Everything else in it (meshes, materials, textures,
//! skins) is kept byte for byte; the new keys are appended to its binary buffer, and the
//! character's own clips make way for the motion. Checked like every output: the written
//! file's nodes, evaluated, put every joint where the retargeting did.

use glam::{Affine3A, Quat, Vec3};
use serde_json::{Value, json};

use super::{RetargetError, Retargeted, RiggedCharacter};
use crate::edit::WorstMiss;
use crate::gltf::container::{self, Binary};
use crate::gltf::keys::{Keys, continuous};
use crate::gltf::{Scene, placed};

/// The `.glb` of `character` animated by `retargeted`, as an animation named `name`.
pub fn write_onto(
    character: &RiggedCharacter,
    retargeted: &Retargeted,
    name: &str,
) -> Result<Vec<u8>, RetargetError> {
    let (mut document, bin) = split_glb(&character.bytes)?;
    let buffers = document["buffers"].as_array().map_or(0, Vec::len);
    if buffers != 1 || document["buffers"][0].get("uri").is_some() {
        return Err(RetargetError::Write(
            "--onto writes onto a .glb whose data is all in its one binary chunk".to_owned(),
        ));
    }
    let mut binary = Binary {
        bytes: bin,
        views: take_array(&mut document, "bufferViews"),
        accessors: take_array(&mut document, "accessors"),
    };
    let locals = node_locals(character, retargeted);
    let mut keys = Keys::new(&mut binary, retargeted.frames.len(), retargeted.frame_time)?;
    for (joint, &node) in character.hierarchy.nodes.iter().enumerate() {
        let rest = &character.scene.nodes[node];
        let track = &locals[joint];
        let rotations: Vec<f32> = continuous(track.iter().map(|(_, rotation)| *rotation))
            .iter()
            .flat_map(|rotation| rotation.to_array())
            .collect();
        keys.add(&mut binary, node, "rotation", &rotations);
        let moves = track
            .iter()
            .any(|(t, _)| t.distance(rest.translation) > 1e-6);
        if moves {
            let translations: Vec<f32> = track.iter().flat_map(|(t, _)| t.to_array()).collect();
            keys.add(&mut binary, node, "translation", &translations);
        }
        // An animated node may not have a `matrix` (the spec): the same rest pose as TRS.
        let json_node = &mut document["nodes"][node];
        if let Some(object) = json_node.as_object_mut()
            && object.remove("matrix").is_some()
        {
            object.insert("translation".into(), json!(rest.translation.to_array()));
            object.insert("rotation".into(), json!(rest.rotation.to_array()));
            object.insert("scale".into(), json!(rest.scale.to_array()));
        }
    }
    document["animations"] = json!([keys.animation(name)]);
    document["bufferViews"] = json!(binary.views);
    document["accessors"] = json!(binary.accessors);
    let bytes = container::glb(document, binary.bytes);
    check(&bytes, character, retargeted)?;
    Ok(bytes)
}

fn take_array(document: &mut Value, key: &str) -> Vec<Value> {
    match document.get_mut(key).map(Value::take) {
        Some(Value::Array(items)) => items,
        _ => Vec::new(),
    }
}

/// The JSON and BIN chunks of a `.glb`.
fn split_glb(bytes: &[u8]) -> Result<(Value, Vec<u8>), RetargetError> {
    let not_glb = || RetargetError::Write("--onto writes onto a .glb (binary glTF)".to_owned());
    let word = |at: usize| -> Option<u32> {
        Some(u32::from_le_bytes(bytes.get(at..at + 4)?.try_into().ok()?))
    };
    if bytes.get(..4) != Some(b"glTF") {
        return Err(not_glb());
    }
    let json_length = word(12).ok_or_else(not_glb)? as usize;
    let json = bytes.get(20..20 + json_length).ok_or_else(not_glb)?;
    let document: Value = serde_json::from_slice(json).map_err(|_| not_glb())?;
    let bin_at = 20 + json_length;
    let bin = match word(bin_at) {
        Some(length) => bytes
            .get(bin_at + 8..bin_at + 8 + length as usize)
            .ok_or_else(not_glb)?
            .to_vec(),
        None => Vec::new(),
    };
    Ok((document, bin))
}

/// Each joint node's local translation and turn at every frame, against its parent node's
/// world transform then (a node between two joints keeps its rest transform to its parent).
fn node_locals(character: &RiggedCharacter, retargeted: &Retargeted) -> Vec<Vec<(Vec3, Quat)>> {
    let scene = &character.scene;
    let joints = &character.hierarchy.nodes;
    let mut locals = vec![Vec::with_capacity(retargeted.frames.len()); joints.len()];
    let mut world = vec![Affine3A::IDENTITY; scene.nodes.len()];
    for frame in &retargeted.frames {
        for &node in scene.parents_first() {
            let rest = &scene.nodes[node];
            let parent = rest.parent.map_or(Affine3A::IDENTITY, |p| world[p]);
            world[node] = match joints.iter().position(|&j| j == node) {
                Some(joint) => {
                    let (position, rotation) = frame[joint];
                    let local =
                        parent.inverse() * Affine3A::from_rotation_translation(rotation, position);
                    let (local_translation, local_rotation) = placed(&local);
                    locals[joint].push((local_translation, local_rotation));
                    parent
                        * Affine3A::from_scale_rotation_translation(
                            rest.scale,
                            local_rotation,
                            local_translation,
                        )
                }
                None => {
                    parent
                        * Affine3A::from_scale_rotation_translation(
                            rest.scale,
                            rest.rotation,
                            rest.translation,
                        )
                }
            };
        }
    }
    locals
}

fn check(
    bytes: &[u8],
    character: &RiggedCharacter,
    retargeted: &Retargeted,
) -> Result<(), RetargetError> {
    let (document, buffers, _) = ::gltf::import_slice(bytes)
        .map_err(|e| RetargetError::Write(format!("the written file does not read back: {e}")))?;
    let scene = Scene::new(&document, &buffers)?;
    let mut world = Vec::new();
    let mut worst = WorstMiss::default();
    for (frame, want) in retargeted.frames.iter().enumerate() {
        scene.world_at((frame as f64 * retargeted.frame_time) as f32, &mut world);
        for (joint, &node) in character.hierarchy.nodes.iter().enumerate() {
            worst.note(
                want[joint].0,
                Vec3::from(world[node].translation),
                frame,
                joint,
            );
        }
    }
    if worst.fails() {
        return Err(RetargetError::Write(format!(
            "the written file does not match: `{}` at frame {} is {} m off; this is a bug",
            character.names[worst.point], worst.frame, worst.error
        )));
    }
    Ok(())
}
