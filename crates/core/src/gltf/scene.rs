//! A glTF file's node tree and first animation, evaluated at any time as the spec says: each
//! node's local transform is T · R · S from its own TRS, each animated property sampled from
//! its channel (LINEAR lerps, and slerps rotations; STEP holds; CUBICSPLINE is the Hermite
//! spline of its tangents), clamped to the first and last keys. The export's check and the
//! import both read files through this, so "what the file says" is decided once.

use glam::{Affine3A, Quat, Vec3, Vec4};

use super::GltfError;

/// One node at rest, with its parent.
#[derive(Clone, Debug)]
pub struct SceneNode {
    pub name: String,
    pub parent: Option<usize>,
    pub translation: Vec3,
    pub rotation: Quat,
    pub scale: Vec3,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Property {
    Translation,
    Rotation,
    Scale,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Interpolation {
    Linear,
    Step,
    CubicSpline,
}

/// One animated property of one node.
#[derive(Clone, Debug)]
pub struct Track {
    pub node: usize,
    pub property: Property,
    interpolation: Interpolation,
    /// Key times in seconds, strictly increasing.
    pub times: Vec<f32>,
    /// One value per key (x, y, z, w for rotations; w unused otherwise); for CUBICSPLINE,
    /// three per key: in-tangent, value, out-tangent.
    values: Vec<Vec4>,
}

/// A document's nodes (in the document's order), parents before children in `order`, and the
/// tracks of its first animation.
#[derive(Clone, Debug)]
pub struct Scene {
    pub nodes: Vec<SceneNode>,
    /// Every node, each after its parent.
    order: Vec<usize>,
    pub tracks: Vec<Track>,
}

impl Scene {
    pub fn new(
        document: &gltf::Document,
        buffers: &[gltf::buffer::Data],
    ) -> Result<Scene, GltfError> {
        check_accessors(document.as_json())?;
        let mut nodes: Vec<SceneNode> = document
            .nodes()
            .map(|node| {
                let (translation, rotation, scale) = node.transform().decomposed();
                SceneNode {
                    name: node.name().unwrap_or_default().to_owned(),
                    parent: None,
                    translation: Vec3::from(translation),
                    rotation: Quat::from_array(rotation),
                    scale: Vec3::from(scale),
                }
            })
            .collect();
        for node in document.nodes() {
            for child in node.children() {
                if nodes[child.index()].parent.is_some() {
                    return Err(GltfError::Invalid(format!(
                        "node {} has two parents",
                        child.index()
                    )));
                }
                nodes[child.index()].parent = Some(node.index());
            }
        }
        let order = parents_first(&nodes)?;
        let tracks = match document.animations().next() {
            Some(animation) => {
                let root = document.as_json();
                check_channels(root, &root.animations[animation.index()])?;
                super::guarded(|| read_tracks(&animation, buffers), GltfError::Invalid)?
            }
            None => Vec::new(),
        };
        Ok(Scene {
            nodes,
            order,
            tracks,
        })
    }

    /// Every node, each after its parent.
    pub fn parents_first(&self) -> &[usize] {
        &self.order
    }

    /// Every node's world transform at rest (no animation applied), into `world`.
    pub fn rest_world(&self, world: &mut Vec<Affine3A>) {
        self.compose(&self.rest_locals(), world);
    }

    /// Every node's world transform at `seconds`, into `world` (resized to fit).
    pub fn world_at(&self, seconds: f32, world: &mut Vec<Affine3A>) {
        let mut locals = self.rest_locals();
        for track in &self.tracks {
            let value = track.sample(seconds);
            let local = &mut locals[track.node];
            match track.property {
                Property::Translation => local.0 = value.truncate(),
                Property::Rotation => local.1 = Quat::from_vec4(value).normalize(),
                Property::Scale => local.2 = value.truncate(),
            }
        }
        self.compose(&locals, world);
    }

    fn rest_locals(&self) -> Vec<(Vec3, Quat, Vec3)> {
        (self.nodes.iter())
            .map(|node| (node.translation, node.rotation, node.scale))
            .collect()
    }

    /// World transforms from local (translation, rotation, scale), parents first.
    fn compose(&self, locals: &[(Vec3, Quat, Vec3)], world: &mut Vec<Affine3A>) {
        world.clear();
        world.resize(self.nodes.len(), Affine3A::IDENTITY);
        for &node in &self.order {
            let (translation, rotation, scale) = locals[node];
            let local = Affine3A::from_scale_rotation_translation(scale, rotation, translation);
            world[node] = match self.nodes[node].parent {
                Some(parent) => world[parent] * local,
                None => local,
            };
        }
    }

    /// Every key time of every track, sorted, each once.
    pub fn key_times(&self) -> Vec<f32> {
        let mut times: Vec<f32> = self
            .tracks
            .iter()
            .flat_map(|t| t.times.iter().copied())
            .collect();
        times.sort_by(f32::total_cmp);
        times.dedup();
        times
    }
}

/// Where `transform` puts its origin and how it turns (normalized), without its scale: a
/// joint's world transform as a BVH has it, whose joints are rigid.
pub fn placed(transform: &Affine3A) -> (Vec3, Quat) {
    let (_, rotation, translation) = transform.to_scale_rotation_translation();
    (translation, rotation.normalize())
}

fn parents_first(nodes: &[SceneNode]) -> Result<Vec<usize>, GltfError> {
    let mut children = vec![Vec::new(); nodes.len()];
    let mut stack = Vec::new();
    for (index, node) in nodes.iter().enumerate() {
        match node.parent {
            Some(parent) => children[parent].push(index),
            None => stack.push(index),
        }
    }
    stack.reverse();
    let mut order = Vec::with_capacity(nodes.len());
    while let Some(node) = stack.pop() {
        order.push(node);
        stack.extend(children[node].iter().rev());
    }
    if order.len() != nodes.len() {
        return Err(GltfError::Invalid("the node tree has a cycle".to_owned()));
    }
    Ok(order)
}

/// Every accessor of a known type, and a buffer view's stride at least its element's size,
/// as the spec requires: the gltf crate reads accessors trusting both (it unwraps the type,
/// and only asserts the stride in a debug build), so a file breaking them is refused here.
fn check_accessors(root: &gltf::json::Root) -> Result<(), GltfError> {
    for (index, accessor) in root.accessors.iter().enumerate() {
        let Some((kind, component)) = element_type(accessor) else {
            return Err(GltfError::Invalid(format!(
                "accessor {index} has an unknown type"
            )));
        };
        let size = kind.multiplicity() * component.size();
        let view = accessor
            .buffer_view
            .and_then(|view| root.buffer_views.get(view.value()));
        if let Some(stride) = view.and_then(|view| view.byte_stride)
            && stride.0 < size
        {
            return Err(GltfError::Invalid(format!(
                "accessor {index}: its buffer view's stride ({} bytes) is less than its elements ({size} bytes)",
                stride.0
            )));
        }
    }
    Ok(())
}

/// An accessor's element: its type (scalar, vector, matrix) and component, where both are
/// ones the spec knows.
fn element_type(
    accessor: &gltf::json::Accessor,
) -> Option<(
    gltf::json::accessor::Type,
    gltf::json::accessor::ComponentType,
)> {
    use gltf::json::validation::Checked;
    match (&accessor.type_, &accessor.component_type) {
        (Checked::Valid(kind), Checked::Valid(component)) => Some((*kind, component.0)),
        _ => None,
    }
}

/// The gltf crate unwraps a channel's target path and its sampler's interpolation when they
/// are read, and its validation lets through values it does not know (a fuzzed file's): a
/// channel with one is refused here first, instead of panicking there.
fn check_channels(
    root: &gltf::json::Root,
    animation: &gltf::json::Animation,
) -> Result<(), GltfError> {
    use gltf::json::accessor::{ComponentType, Type};
    use gltf::json::animation::Property;
    use gltf::json::validation::Checked;
    let accessor_type = |index: gltf::json::Index<gltf::json::Accessor>| {
        element_type(root.accessors.get(index.value())?)
    };
    for (index, channel) in animation.channels.iter().enumerate() {
        let refuse = |what: &str| {
            Err(GltfError::Invalid(format!(
                "animation channel {index}: {what}"
            )))
        };
        let Some(sampler) = animation.samplers.get(channel.sampler.value()) else {
            return refuse("no such sampler");
        };
        let (Checked::Valid(path), Checked::Valid(_)) =
            (&channel.target.path, &sampler.interpolation)
        else {
            return refuse("an unknown target path or interpolation");
        };
        if accessor_type(sampler.input) != Some((Type::Scalar, ComponentType::F32)) {
            return refuse("its key times are not floats");
        }
        // What the gltf crate reads each path's values as (the spec's own rule).
        let Some((kind, component)) = accessor_type(sampler.output) else {
            return refuse("no values of a known type");
        };
        let fits = match path {
            Property::Translation | Property::Scale => {
                (kind, component) == (Type::Vec3, ComponentType::F32)
            }
            Property::Rotation => kind == Type::Vec4 && component != ComponentType::U32,
            Property::MorphTargetWeights => kind == Type::Scalar,
        };
        if !fits {
            return refuse(&format!(
                "{kind:?} values of {component:?} for its {path:?}"
            ));
        }
    }
    Ok(())
}

fn read_tracks(
    animation: &gltf::Animation,
    buffers: &[gltf::buffer::Data],
) -> Result<Vec<Track>, GltfError> {
    use gltf::animation::util::ReadOutputs;
    let mut tracks = Vec::new();
    for channel in animation.channels() {
        let node = channel.target().node().index();
        let reader = channel.reader(|buffer| buffers.get(buffer.index()).map(|data| &data.0[..]));
        let times: Vec<f32> = reader
            .read_inputs()
            .ok_or_else(|| {
                GltfError::Invalid(format!("animation channel of node {node} has no key times"))
            })?
            .collect();
        let (property, values): (Property, Vec<Vec4>) = match reader.read_outputs() {
            Some(ReadOutputs::Translations(values)) => (
                Property::Translation,
                values.map(|v| Vec3::from(v).extend(0.0)).collect(),
            ),
            Some(ReadOutputs::Rotations(values)) => (
                Property::Rotation,
                values.into_f32().map(Vec4::from).collect(),
            ),
            Some(ReadOutputs::Scales(values)) => (
                Property::Scale,
                values.map(|v| Vec3::from(v).extend(0.0)).collect(),
            ),
            // Morph weights move no joint.
            Some(ReadOutputs::MorphTargetWeights(_)) => continue,
            None => {
                return Err(GltfError::Invalid(format!(
                    "animation channel of node {node} has no values"
                )));
            }
        };
        let interpolation = match channel.sampler().interpolation() {
            gltf::animation::Interpolation::Linear => Interpolation::Linear,
            gltf::animation::Interpolation::Step => Interpolation::Step,
            gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
        };
        let per_key = if interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        if times.is_empty() || values.len() != per_key * times.len() {
            return Err(GltfError::Invalid(format!(
                "animation channel of node {node}: {} key times but {} values",
                times.len(),
                values.len()
            )));
        }
        if !times.iter().all(|t| t.is_finite()) || times.windows(2).any(|pair| pair[1] <= pair[0]) {
            return Err(GltfError::Invalid(format!(
                "animation channel of node {node}: key times are not strictly increasing"
            )));
        }
        tracks.push(Track {
            node,
            property,
            interpolation,
            times,
            values,
        });
    }
    Ok(tracks)
}

impl Track {
    /// The value at `seconds`, held before the first key and after the last.
    pub fn sample(&self, seconds: f32) -> Vec4 {
        let times = &self.times;
        let last = times.len() - 1;
        let value_at = |key: usize| match self.interpolation {
            Interpolation::CubicSpline => self.values[3 * key + 1],
            _ => self.values[key],
        };
        if seconds <= times[0] {
            return value_at(0);
        }
        if seconds >= times[last] {
            return value_at(last);
        }
        // The key at or before `seconds`: times[key] <= seconds < times[key + 1].
        let key = times.partition_point(|&time| time <= seconds) - 1;
        let span = times[key + 1] - times[key];
        let t = (seconds - times[key]) / span;
        match self.interpolation {
            Interpolation::Step => value_at(key),
            Interpolation::Linear if self.property == Property::Rotation => {
                let (a, b) = (
                    Quat::from_vec4(value_at(key)),
                    Quat::from_vec4(value_at(key + 1)),
                );
                Vec4::from(a.normalize().slerp(b.normalize(), t))
            }
            Interpolation::Linear => value_at(key).lerp(value_at(key + 1), t),
            Interpolation::CubicSpline => {
                let (t2, t3) = (t * t, t * t * t);
                let out_tangent = self.values[3 * key + 2];
                let in_tangent = self.values[3 * (key + 1)];
                value_at(key) * (2.0 * t3 - 3.0 * t2 + 1.0)
                    + out_tangent * span * (t3 - 2.0 * t2 + t)
                    + value_at(key + 1) * (-2.0 * t3 + 3.0 * t2)
                    + in_tangent * span * (t3 - t2)
            }
        }
    }
}

impl crate::joint_tree::NodeTree for Scene {
    fn node_count(&self) -> usize {
        self.nodes.len()
    }

    fn parent(&self, node: usize) -> Option<usize> {
        self.nodes[node].parent
    }

    fn name(&self, node: usize) -> &str {
        &self.nodes[node].name
    }
}
