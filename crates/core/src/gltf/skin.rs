//! A glTF skin's joints as a BVH hierarchy: each joint's parent is its nearest ancestor
//! among them, in pre-order; an End Site closes each chain at its first leaf node. Both the
//! motion import (`import::gltf_motion`) and the characters (`retarget`) read skeletons so.

use glam::Vec3;
use kinema_bvh::{Bvh, EndSite};

use super::GltfError;
use super::scene::Scene;
use crate::world_motion::{Placed, WorldSkeleton, bvh_name};

/// The skin's joints as a BVH hierarchy: pre-order, each after its parent.
#[derive(Clone, Debug)]
pub(crate) struct Hierarchy {
    /// Scene node of each BVH joint.
    pub nodes: Vec<usize>,
    pub parents: Vec<Option<usize>>,
}

impl Hierarchy {
    pub(crate) fn new(scene: &Scene, skin_nodes: &[usize]) -> Result<Hierarchy, GltfError> {
        if skin_nodes.is_empty() {
            return Err(GltfError::Invalid(
                "the first skin has no joints".to_owned(),
            ));
        }
        let is_joint = |node: usize| skin_nodes.contains(&node);
        let joint_parent = |node: usize| {
            let mut above = scene.nodes[node].parent;
            while let Some(ancestor) = above {
                if is_joint(ancestor) {
                    return Some(ancestor);
                }
                above = scene.nodes[ancestor].parent;
            }
            None
        };
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); scene.nodes.len()];
        let mut roots = Vec::new();
        for &node in skin_nodes {
            match joint_parent(node) {
                Some(parent) => children[parent].push(node),
                None => roots.push(node),
            }
        }
        let mut nodes = Vec::with_capacity(skin_nodes.len());
        let mut parents = Vec::with_capacity(skin_nodes.len());
        let mut stack: Vec<(usize, Option<usize>)> =
            roots.iter().rev().map(|&r| (r, None)).collect();
        while let Some((node, parent)) = stack.pop() {
            if nodes.contains(&node) {
                continue;
            }
            let index = nodes.len();
            nodes.push(node);
            parents.push(parent);
            stack.extend(
                children[node]
                    .iter()
                    .rev()
                    .map(|&child| (child, Some(index))),
            );
        }
        Ok(Hierarchy { nodes, parents })
    }

    /// The joints as a BVH skeleton: their names (`bvh_name`) and End Sites.
    pub(crate) fn skeleton(&self, scene: &Scene, rest_nodes: &[Placed]) -> WorldSkeleton {
        WorldSkeleton {
            names: (self.nodes.iter().enumerate())
                .map(|(joint, &node)| bvh_name(&scene.nodes[node].name, joint))
                .collect(),
            parents: self.parents.clone(),
            end_sites: self.end_sites(scene, rest_nodes),
        }
    }

    /// `rest_nodes`: every scene node's rest pose in the BVH's space; `rest` and `frames`:
    /// the joints'.
    pub(crate) fn to_bvh(
        &self,
        scene: &Scene,
        rest_nodes: &[Placed],
        rest: &[Placed],
        frames: &[Vec<Placed>],
        frame_time: f64,
    ) -> Result<Bvh, GltfError> {
        let skeleton = self.skeleton(scene, rest_nodes);
        Ok(skeleton.to_bvh(rest, frames, frame_time)?)
    }

    /// An End Site under every joint without joint children: at its first child node that
    /// has no children of its own (what kinema writes for End Sites), else at the joint.
    fn end_sites(&self, scene: &Scene, rest_nodes: &[Placed]) -> Vec<EndSite> {
        let mut sites = Vec::new();
        for (joint, &node) in self.nodes.iter().enumerate() {
            if self.parents.contains(&Some(joint)) {
                continue;
            }
            let leaf_child = (0..scene.nodes.len()).find(|&child| {
                scene.nodes[child].parent == Some(node)
                    && !scene.nodes.iter().any(|other| other.parent == Some(child))
            });
            // In the joint's own frame at rest, as an OFFSET is.
            let (position, rotation) = rest_nodes[node];
            let offset = leaf_child.map_or(Vec3::ZERO, |child| {
                rotation.inverse() * (rest_nodes[child].0 - position)
            });
            sites.push(EndSite::new(joint, offset.to_array(), joint + 1));
        }
        sites
    }
}
