//! A BVH motion as a glTF 2.0 document: metres and Y up (the file's units and up axis,
//! guessed or given, converted once at the root), one node per joint and End Site named as
//! `kinema positions` names them, the OFFSETs as the rest (bind) pose, frame f at
//! f × frame time with LINEAR rotations and translations, and the mannequin skinned to the
//! joints.

use glam::{Affine3A, Quat, Vec3};
use kinema_bvh::Motion;
use serde_json::{Value, json};

use super::GltfError;
use super::container::{ARRAY_BUFFER, Binary};
use super::keys::Keys;
use crate::analysis::{Stature, Units, UpAxis, stature};
use crate::body::{BodyMesh, mannequin};
use crate::pose::{Rig, TranslationMode};

/// How tall a figure of unknown units is made: an adult's height, so that a file whose units
/// nothing tells (CMU's scaled inches) opens in an engine at human size.
pub const UNKNOWN_UNITS_HEIGHT_M: f32 = 1.7;

/// What the input's lengths are in.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum SourceLengths {
    /// Guessed from the figure's height (`analysis::guess_units`).
    #[default]
    Guess,
    Units(Units),
    /// Metres per unit.
    Scale(f32),
}

/// How the motion's joints move, converted to metres and Y up, ready to write.
pub(super) struct Take {
    pub names: Vec<String>,
    pub parents: Vec<Option<usize>>,
    pub joint_count: usize,
    /// Each point's local transform at rest.
    pub rest_translations: Vec<Vec3>,
    pub rest_rotations: Vec<Quat>,
    pub frame_time: f64,
    pub frame_count: usize,
    /// Per animated joint: its rotation at every frame.
    pub rotations: Vec<(usize, Vec<Quat>)>,
    /// Per joint with position channels: its translation at every frame.
    pub translations: Vec<(usize, Vec<Vec3>)>,
    /// Metres per unit of the input, and the turn that stands it Y-up.
    pub scale: f32,
    pub turn: Quat,
    pub source_up: UpAxis,
}

/// The conversion a take makes: `glTF = turn · (scale · BVH)`, with what decided it.
#[derive(Clone, Copy, Debug)]
pub struct Conversion {
    pub scale: f32,
    pub source_up: UpAxis,
    pub source_units: Units,
    /// Whether the units were neither given nor guessed, and the figure was made
    /// `UNKNOWN_UNITS_HEIGHT_M` tall.
    pub units_assumed: bool,
    pub height: f32,
}

pub(crate) fn conversion(
    rig: &Rig,
    motion: &Motion,
    mode: TranslationMode,
    lengths: SourceLengths,
    up: Option<UpAxis>,
) -> Result<Conversion, GltfError> {
    let Stature {
        up: guessed_up,
        height,
        units,
        ..
    } = stature(rig, motion, mode);
    let (scale, source_units, units_assumed) = match lengths {
        SourceLengths::Scale(scale) if scale.is_finite() && scale > 0.0 => {
            (scale, Units::Unknown, false)
        }
        SourceLengths::Scale(scale) => {
            return Err(GltfError::Options(format!(
                "scale {scale}: expected a positive number"
            )));
        }
        SourceLengths::Units(Units::Unknown) => {
            return Err(GltfError::Options(
                "units: expected m, cm, mm or in".to_owned(),
            ));
        }
        SourceLengths::Units(given) => (given.metres().unwrap_or(1.0) as f32, given, false),
        SourceLengths::Guess => match units.metres() {
            Some(metres) => (metres as f32, units, false),
            None if height.is_finite() && height > 0.0 => {
                (UNKNOWN_UNITS_HEIGHT_M / height, Units::Unknown, true)
            }
            None => (1.0, Units::Unknown, true),
        },
    };
    Ok(Conversion {
        scale,
        source_up: up.unwrap_or(guessed_up),
        source_units,
        units_assumed,
        height,
    })
}

impl Take {
    pub fn new(rig: &Rig, motion: &Motion, mode: TranslationMode, conversion: &Conversion) -> Take {
        let scale = conversion.scale;
        let turn = conversion.source_up.turn_to(UpAxis::Y).as_quat();
        let joint_count = rig.joint_count();
        let point_count = rig.point_count();
        let parents: Vec<Option<usize>> = (0..point_count).map(|p| rig.parent(p)).collect();
        // The root carries the conversion's turn; every length is scaled.
        let root_turn = |point: usize| {
            if parents[point].is_none() {
                turn
            } else {
                Quat::IDENTITY
            }
        };
        let rest_translations = (0..point_count)
            .map(|point| root_turn(point) * (scale * rig.offset(point)))
            .collect();
        let rest_rotations = (0..point_count).map(root_turn).collect();

        let frames: Vec<&[f32]> = (0..motion.frame_count())
            .map(|frame| motion.frame(frame).unwrap_or(&[]))
            .collect();
        let mut rotations = Vec::new();
        let mut translations = Vec::new();
        for (joint, parent) in parents.iter().enumerate().take(joint_count) {
            let turned = parent.is_none() && turn != Quat::IDENTITY;
            if !rig.rotation_channels(joint).is_empty() || (turned && !frames.is_empty()) {
                let track = super::keys::continuous(
                    (frames.iter())
                        .map(|values| root_turn(joint) * rig.local_rotation(joint, values)),
                );
                rotations.push((joint, track));
            }
            if rig.position_columns(joint).iter().any(Option::is_some) {
                let track = frames
                    .iter()
                    .map(|values| {
                        root_turn(joint) * (scale * rig.local_translation(joint, values, mode))
                    })
                    .collect();
                translations.push((joint, track));
            }
        }
        Take {
            names: rig.point_names().to_vec(),
            parents,
            joint_count,
            rest_translations,
            rest_rotations,
            frame_time: motion.frame_time(),
            frame_count: motion.frame_count(),
            rotations,
            translations,
            scale,
            turn,
            source_up: conversion.source_up,
        }
    }

    /// Every point's world transform at rest.
    pub fn rest_world(&self) -> Vec<Affine3A> {
        let mut world: Vec<Affine3A> = Vec::with_capacity(self.names.len());
        for point in 0..self.names.len() {
            let local = Affine3A::from_rotation_translation(
                self.rest_rotations[point],
                self.rest_translations[point],
            );
            world.push(match self.parents[point] {
                Some(parent) => world[parent] * local,
                None => local,
            });
        }
        world
    }

    pub fn body(&self) -> BodyMesh {
        let rest: Vec<Vec3> = self
            .rest_world()
            .iter()
            .map(|w| Vec3::from(w.translation))
            .collect();
        mannequin(&self.names, &self.parents, self.joint_count, &rest)
    }

    /// The document and its binary buffer.
    pub fn document(
        &self,
        body: Option<&BodyMesh>,
        name: &str,
    ) -> Result<(Value, Vec<u8>), GltfError> {
        let mut binary = Binary::default();
        let point_count = self.names.len();
        let mut nodes: Vec<Value> = (0..point_count)
            .map(|point| {
                let mut node = json!({
                    "name": self.names[point],
                    "translation": finite(self.rest_translations[point].to_array(), &self.names[point])?,
                });
                if self.rest_rotations[point] != Quat::IDENTITY {
                    node["rotation"] = json!(self.rest_rotations[point].to_array());
                }
                Ok(node)
            })
            .collect::<Result<_, GltfError>>()?;
        for point in 0..point_count {
            if let Some(parent) = self.parents[point] {
                push_child(&mut nodes[parent], point);
            }
        }
        let mut scene_nodes: Vec<usize> = (0..point_count)
            .filter(|&p| self.parents[p].is_none())
            .collect();
        // A skin's joints need one common root: several BVH ROOTs go under one node.
        if scene_nodes.len() > 1 {
            let mut group = json!({ "name": "Skeleton" });
            for &root in &scene_nodes {
                push_child(&mut group, root);
            }
            nodes.push(group);
            scene_nodes = vec![nodes.len() - 1];
        }

        let rest_world = self.rest_world();
        let inverse_binds: Vec<f32> = rest_world[..self.joint_count]
            .iter()
            .flat_map(|world| glam::Mat4::from(world.inverse()).to_cols_array())
            .collect();
        let inverse_binds = binary.floats(&inverse_binds, 16, "MAT4", None, false);
        let mut document = json!({
            "asset": { "version": "2.0", "generator": concat!("Kinema ", env!("CARGO_PKG_VERSION")) },
            "scene": 0,
            "skins": [{ "name": name, "joints": (0..self.joint_count).collect::<Vec<_>>(), "inverseBindMatrices": inverse_binds }],
        });
        if let Some(body) = body.filter(|body| body.vertex_count() > 0) {
            nodes.push(json!({ "name": "Body", "mesh": 0, "skin": 0 }));
            scene_nodes.push(nodes.len() - 1);
            document["meshes"] = json!([mesh(&mut binary, body)]);
            document["materials"] = json!([{
                "name": "Mannequin",
                "pbrMetallicRoughness": {
                    "baseColorFactor": [0.78, 0.76, 0.72, 1.0],
                    "metallicFactor": 0.0,
                    "roughnessFactor": 0.65,
                },
            }]);
        }
        document["nodes"] = json!(nodes);
        document["scenes"] = json!([{
            "name": name,
            "nodes": scene_nodes,
            // Enough to read the file back in the BVH's own units and axes.
            "extras": { "kinema": {
                "metres_per_unit": self.scale,
                "source_up": self.source_up.name(),
                "frame_time": self.frame_time,
            } },
        }]);
        if self.frame_count > 0 {
            document["animations"] = json!([self.animation(&mut binary, name)?]);
        }
        document["bufferViews"] = json!(binary.views);
        document["accessors"] = json!(binary.accessors);
        Ok((document, binary.bytes))
    }

    fn animation(&self, binary: &mut Binary, name: &str) -> Result<Value, GltfError> {
        let mut keys = Keys::new(binary, self.frame_count, self.frame_time)?;
        for (joint, track) in &self.rotations {
            let values: Vec<f32> = track.iter().flat_map(|q| q.to_array()).collect();
            check_finite(&values, 4, &self.names[*joint], "rotation")?;
            keys.add(binary, *joint, "rotation", &values);
        }
        for (joint, track) in &self.translations {
            let values: Vec<f32> = track.iter().flat_map(|t| t.to_array()).collect();
            check_finite(&values, 3, &self.names[*joint], "translation")?;
            keys.add(binary, *joint, "translation", &values);
        }
        Ok(keys.animation(name))
    }
}

fn push_child(node: &mut Value, child: usize) {
    match node.get_mut("children").and_then(Value::as_array_mut) {
        Some(children) => children.push(json!(child)),
        None => node["children"] = json!([child]),
    }
}

fn mesh(binary: &mut Binary, body: &BodyMesh) -> Value {
    let flat3 = |values: &[[f32; 3]]| -> Vec<f32> { values.iter().flatten().copied().collect() };
    let flat4 = |values: &[[f32; 4]]| -> Vec<f32> { values.iter().flatten().copied().collect() };
    let position = binary.floats(&flat3(&body.positions), 3, "VEC3", Some(ARRAY_BUFFER), true);
    let normal = binary.floats(&flat3(&body.normals), 3, "VEC3", Some(ARRAY_BUFFER), false);
    let joints = binary.joints(&body.joints);
    let weights = binary.floats(&flat4(&body.weights), 4, "VEC4", Some(ARRAY_BUFFER), false);
    let indices = binary.indices(&body.indices);
    json!({
        "name": "Body",
        "primitives": [{
            "attributes": { "POSITION": position, "NORMAL": normal, "JOINTS_0": joints, "WEIGHTS_0": weights },
            "indices": indices,
            "material": 0,
        }],
    })
}

fn finite(values: [f32; 3], name: &str) -> Result<[f32; 3], GltfError> {
    match values.iter().all(|v| v.is_finite()) {
        true => Ok(values),
        false => Err(GltfError::NotFinite {
            point: name.to_owned(),
            what: "OFFSET".to_owned(),
        }),
    }
}

/// `values`: `width` per frame.
fn check_finite(values: &[f32], width: usize, name: &str, what: &str) -> Result<(), GltfError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(GltfError::NotFinite {
            point: name.to_owned(),
            what: format!("{what} at frame {}", index / width),
        }),
    }
}
