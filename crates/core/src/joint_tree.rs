//! Some of a file's nodes as a BVH hierarchy (a glTF skin's joints, an FBX file's bones):
//! each joint's parent is its nearest ancestor among them, in pre-order; an End Site closes
//! each chain at its first leaf node. Nodes between joints are not joints: their transforms
//! stay in the joints' world transforms. The glTF and FBX imports and the characters
//! (`retarget`) read skeletons so.

use glam::Vec3;
use kinema_bvh::{Bvh, EndSite};

use crate::world_motion::{Placed, WorldMotionError, WorldSkeleton, bvh_name};

/// A file's node tree, as the hierarchy reads it: each node's parent and name.
pub trait NodeTree {
    fn node_count(&self) -> usize;
    fn parent(&self, node: usize) -> Option<usize>;
    fn name(&self, node: usize) -> &str;
}

/// The joints as a BVH hierarchy: pre-order, each after its parent.
#[derive(Clone, Debug)]
pub(crate) struct Hierarchy {
    /// Scene node of each BVH joint.
    pub nodes: Vec<usize>,
    pub parents: Vec<Option<usize>>,
}

impl Hierarchy {
    /// `joints`: the nodes that are joints, in any order (none: an empty hierarchy).
    pub(crate) fn new(tree: &impl NodeTree, joints: &[usize]) -> Hierarchy {
        let mut is_joint = vec![false; tree.node_count()];
        for &node in joints {
            is_joint[node] = true;
        }
        let joint_parent = |node: usize| {
            let mut above = tree.parent(node);
            while let Some(ancestor) = above {
                if is_joint[ancestor] {
                    return Some(ancestor);
                }
                above = tree.parent(ancestor);
            }
            None
        };
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); tree.node_count()];
        let mut roots = Vec::new();
        for &node in joints {
            match joint_parent(node) {
                Some(parent) => children[parent].push(node),
                None => roots.push(node),
            }
        }
        let mut nodes = Vec::with_capacity(joints.len());
        let mut parents = Vec::with_capacity(joints.len());
        let mut placed = vec![false; tree.node_count()];
        let mut stack: Vec<(usize, Option<usize>)> =
            roots.iter().rev().map(|&r| (r, None)).collect();
        while let Some((node, parent)) = stack.pop() {
            if std::mem::replace(&mut placed[node], true) {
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
        Hierarchy { nodes, parents }
    }

    /// The joints as a BVH skeleton: their names (`bvh_name`) and End Sites.
    pub(crate) fn skeleton(&self, tree: &impl NodeTree, rest_nodes: &[Placed]) -> WorldSkeleton {
        WorldSkeleton {
            names: (self.nodes.iter().enumerate())
                .map(|(joint, &node)| bvh_name(tree.name(node), joint))
                .collect(),
            parents: self.parents.clone(),
            end_sites: self.end_sites(tree, rest_nodes),
        }
    }

    /// `rest_nodes`: every scene node's rest pose in the BVH's space; `rest` and `frames`:
    /// the joints'.
    pub(crate) fn to_bvh(
        &self,
        tree: &impl NodeTree,
        rest_nodes: &[Placed],
        rest: &[Placed],
        frames: &[Vec<Placed>],
        frame_time: f64,
    ) -> Result<Bvh, WorldMotionError> {
        self.skeleton(tree, rest_nodes)
            .to_bvh(rest, frames, frame_time)
    }

    /// An End Site under every joint without joint children: at its first child node that
    /// has no children of its own (what kinema writes for End Sites), else at the joint.
    fn end_sites(&self, tree: &impl NodeTree, rest_nodes: &[Placed]) -> Vec<EndSite> {
        let mut child_count = vec![0usize; tree.node_count()];
        for node in 0..tree.node_count() {
            if let Some(parent) = tree.parent(node) {
                child_count[parent] += 1;
            }
        }
        let mut sites = Vec::new();
        for (joint, &node) in self.nodes.iter().enumerate() {
            if self.parents.contains(&Some(joint)) {
                continue;
            }
            let leaf_child = (0..tree.node_count())
                .find(|&child| tree.parent(child) == Some(node) && child_count[child] == 0);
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
