//! A character drawn as a body: the mannequin `kinema_core::body` makes from its skeleton's
//! rest pose (the bind pose, as in the glTF export), and each frame's skin matrices, from the
//! same world matrices the bones are drawn from.
//!
//! Characters with the same skeleton (a library of one actor's takes) share one model, and so
//! one mesh on the GPU: `shared` keeps each model while any character holds it.

use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, Weak};

use glam::{Affine3A, Vec3};
use kinema_core::body::{BodyMesh, mannequin};
use kinema_core::retarget::RiggedCharacter;

use crate::analysis::Bounds;
use crate::pose::{Pose, Rig, TranslationMode};
use crate::render::{BodyDraw, BodyWorlds, SkinMatrix};

#[derive(Debug)]
pub struct BodyModel {
    /// The same for every skeleton of the same names, parents and OFFSETs.
    pub key: u64,
    pub mesh: BodyMesh,
    /// A rigged character's own mesh and colours (drawn in white light, whatever the
    /// skeleton's tint), not the mannequin.
    pub own_colors: bool,
    /// How far the mesh reaches beyond its joints at rest, below and above (a character's
    /// big head over its head joint), for framing.
    pub reach: (Vec3, Vec3),
    /// Per joint, what takes the mesh's bind space into the joint's frame: the inverse of
    /// its world transform at rest (a rigged character's: its file's `joint_from_bind`).
    pub binds: Vec<SkinMatrix>,
}

/// The model of `rig`'s skeleton, made once for all characters that have it.
pub fn shared(rig: &Rig) -> Arc<BodyModel> {
    static MODELS: Mutex<BTreeMap<u64, Weak<BodyModel>>> = Mutex::new(BTreeMap::new());
    let key = skeleton_key(rig);
    let mut models = MODELS
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(model) = models.get(&key).and_then(Weak::upgrade) {
        return model;
    }
    let model = Arc::new(BodyModel::new(rig, key));
    models.retain(|_, model| model.strong_count() > 0);
    models.insert(key, Arc::downgrade(&model));
    model
}

fn skeleton_key(rig: &Rig) -> u64 {
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    for point in 0..rig.point_count() {
        rig.point_names()[point].hash(&mut hasher);
        rig.parent(point).hash(&mut hasher);
        rig.offset(point)
            .to_array()
            .map(f32::to_bits)
            .hash(&mut hasher);
    }
    hasher.finish()
}

impl BodyModel {
    fn new(rig: &Rig, key: u64) -> BodyModel {
        let mut rest = rig.new_pose();
        // An empty frame is the rest pose: every joint at its OFFSET, unturned.
        rig.evaluate_values(&[], TranslationMode::Auto, &mut rest);
        let positions: Vec<Vec3> = rest.positions().collect();
        let parents: Vec<Option<usize>> = (0..rig.point_count()).map(|p| rig.parent(p)).collect();
        let mesh = mannequin(rig.point_names(), &parents, rig.joint_count(), &positions);
        let binds = rest.world_from_point[..rig.joint_count()]
            .iter()
            .map(|world| bind_matrix(&world.inverse()))
            .collect();
        BodyModel {
            key,
            mesh,
            own_colors: false,
            reach: (Vec3::ZERO, Vec3::ZERO),
            binds,
        }
    }

    /// A rigged character's mesh, bound as its file binds it, for the motion retargeted onto
    /// its skeleton (whose joints are the character's, in the same order).
    pub fn of_character(character: &RiggedCharacter) -> BodyModel {
        let rest = character.rest_joints();
        let skin_at_rest: Vec<Affine3A> = (rest.iter().zip(&character.joint_from_bind))
            .map(|(&(position, rotation), bind)| {
                Affine3A::from_rotation_translation(rotation, position) * *bind
            })
            .collect();
        let mesh = &character.body;
        let vertices = (0..mesh.vertex_count()).map(|v| {
            let mut at = Vec3::ZERO;
            for (joint, weight) in mesh.joints[v].iter().zip(mesh.weights[v]) {
                if let Some(skin) = skin_at_rest.get(usize::from(*joint)) {
                    at += weight * skin.transform_point3(Vec3::from(mesh.positions[v]));
                }
            }
            at
        });
        let joints = rest.iter().map(|(position, _)| *position);
        let reach = match (Bounds::of_points(vertices), Bounds::of_points(joints)) {
            (Some(mesh), Some(joints)) => (
                (mesh.min - joints.min).min(Vec3::ZERO),
                (mesh.max - joints.max).max(Vec3::ZERO),
            ),
            _ => (Vec3::ZERO, Vec3::ZERO),
        };
        BodyModel {
            key: crate::unique_id(),
            mesh: character.body.clone(),
            own_colors: true,
            reach,
            binds: character.joint_from_bind.iter().map(bind_matrix).collect(),
        }
    }

    /// The colour it is drawn in, for a skeleton tinted `tint`: a character's own colours
    /// under white light, the mannequin in the skeleton's tint.
    pub fn color(&self, tint: [u8; 4]) -> [u8; 4] {
        if self.own_colors { [255; 4] } else { tint }
    }

    /// This body drawn standing at `display` (display from file, rows) with its joints'
    /// world matrices at `worlds`, in `color` (`BodyModel::color`).
    pub fn draw<'a>(
        &'a self,
        display: [[f32; 4]; 3],
        worlds: BodyWorlds<'a>,
        color: [u8; 4],
    ) -> BodyDraw<'a> {
        BodyDraw {
            key: self.key,
            mesh: &self.mesh,
            binds: &self.binds,
            display,
            worlds,
            color,
        }
    }

    /// `pose`'s joints' world matrices (file space), one per joint, onto `out`. A joint whose
    /// transform is not a number (NaN in the file) gets the identity: no NaN vertex.
    pub fn append_worlds(&self, pose: &Pose, out: &mut Vec<SkinMatrix>) {
        for world in pose.world_from_point.iter().take(self.binds.len()) {
            out.push(if world.is_finite() {
                SkinMatrix::from_affine(world)
            } else {
                SkinMatrix::IDENTITY
            });
        }
    }
}

/// A joint's inverse bind matrix as the shader takes it; one that is not finite (a file's
/// broken inverse bind) binds as the identity, as a world matrix that is not finite draws
/// (`append_worlds`), so no vertex comes out NaN.
fn bind_matrix(joint_from_bind: &Affine3A) -> SkinMatrix {
    if joint_from_bind.is_finite() {
        SkinMatrix::from_affine(joint_from_bind)
    } else {
        SkinMatrix::IDENTITY
    }
}
