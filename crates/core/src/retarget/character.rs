//! A rigged character read from glTF: its first skin's joints (the skeleton a motion is
//! retargeted onto), their rest pose, and its meshes as one skinned `BodyMesh` with the
//! character's own colours (base colour, times the texture at each vertex).
//!
//! Skinned meshes keep their vertices and weights (normalized: some exporters' do not sum to
//! 1); meshes parented to a node (RobotExpressive's rigid parts) are bound wholly to their
//! nearest joint, so they move with their bones. Every vertex is put in the skin's bind space
//! (`joint_from_bind`: the skin's inverse bind matrices), which is where a skinned glTF
//! viewer puts it.

use glam::{Affine3A, Mat4, Quat, Vec2, Vec3};

use super::RetargetError;
use crate::body::BodyMesh;
use crate::gltf::{Scene, placed};
use crate::joint_tree::Hierarchy;

/// The most vertices a character may bring: a few hundred thousand is a detailed game
/// character; more is not a character to preview.
const MAX_VERTICES: usize = 2_000_000;

pub struct RiggedCharacter {
    /// The file's bytes, for writing a motion onto it.
    pub(super) bytes: Vec<u8>,
    pub(super) scene: Scene,
    pub(super) hierarchy: Hierarchy,
    /// Joint names, in hierarchy order.
    pub names: Vec<String>,
    /// Every node's world transform at rest.
    pub(super) rest_nodes: Vec<Affine3A>,
    pub body: BodyMesh,
    /// Per joint (hierarchy order): what takes a vertex of `body` from bind space into the
    /// joint's rigid frame at rest. Joints' world transforms in a BVH are rigid (rotation and
    /// translation), so whatever scale the file's nodes carry (an armature scaled 100) is
    /// folded in here with the skin's inverse bind matrix: the joint's world at any frame
    /// times this places a vertex where the file's own skinning would.
    pub joint_from_bind: Vec<Affine3A>,
}

impl RiggedCharacter {
    /// The character in a glTF's bytes; a file the gltf crate's readers fail on (a panic
    /// inside them) is an error like any other (`gltf::guarded`).
    pub fn from_bytes(bytes: Vec<u8>) -> Result<RiggedCharacter, RetargetError> {
        crate::gltf::guarded(|| Self::read(bytes), RetargetError::Read)
    }

    fn read(bytes: Vec<u8>) -> Result<RiggedCharacter, RetargetError> {
        let (document, buffers, images) =
            crate::gltf::read_bytes(&bytes).map_err(|error| match error {
                crate::gltf::GltfError::Read(why) => RetargetError::Read(why),
                other => RetargetError::Read(other.to_string()),
            })?;
        let skin = (document.skins().next()).ok_or_else(|| {
            RetargetError::Read("the file has no skin: it is not a rigged character".to_owned())
        })?;
        let scene =
            Scene::new(&document, &buffers).map_err(|e| RetargetError::Read(e.to_string()))?;
        let skin_nodes: Vec<usize> = skin.joints().map(|node| node.index()).collect();
        if skin_nodes.is_empty() {
            return Err(RetargetError::Read(
                "the first skin has no joints".to_owned(),
            ));
        }
        let hierarchy = Hierarchy::new(&scene, &skin_nodes);
        let mut rest_nodes = Vec::new();
        scene.rest_world(&mut rest_nodes);
        let names = (hierarchy.nodes.iter())
            .map(|&node| scene.nodes[node].name.clone())
            .collect();
        // The skin's inverse bind matrices, by joint in hierarchy order; without them, the
        // inverse of the rest pose (the spec's default is the identity, which no exporter
        // relies on for a posed skeleton).
        let reader = skin.reader(|buffer| buffers.get(buffer.index()).map(|data| &data.0[..]));
        let inverse_binds: Vec<Affine3A> = match reader.read_inverse_bind_matrices() {
            Some(matrices) => matrices
                .map(|m| Affine3A::from_mat4(Mat4::from_cols_array_2d(&m)))
                .collect(),
            None => skin_nodes
                .iter()
                .map(|&node| rest_nodes[node].inverse())
                .collect(),
        };
        let joint_from_bind = (hierarchy.nodes.iter())
            .map(|&node| {
                let skin_index = skin_nodes.iter().position(|&n| n == node).unwrap_or(0);
                let inverse_bind = inverse_binds
                    .get(skin_index)
                    .copied()
                    .unwrap_or(Affine3A::IDENTITY);
                rigid(&rest_nodes[node]).inverse() * rest_nodes[node] * inverse_bind
            })
            .collect();
        let mut character = RiggedCharacter {
            bytes,
            scene,
            hierarchy,
            names,
            rest_nodes,
            body: BodyMesh::default(),
            joint_from_bind,
        };
        character.body = character.meshes(&document, &buffers, &images)?;
        Ok(character)
    }

    pub fn joint_count(&self) -> usize {
        self.hierarchy.nodes.len()
    }

    pub fn parents(&self) -> &[Option<usize>] {
        &self.hierarchy.parents
    }

    /// Each joint's world position and rotation at rest.
    pub fn rest_joints(&self) -> Vec<(Vec3, Quat)> {
        (self.hierarchy.nodes.iter())
            .map(|&node| placed(&self.rest_nodes[node]))
            .collect()
    }

    /// Each node's world position and rotation at rest.
    pub(super) fn rest_placed_nodes(&self) -> Vec<(Vec3, Quat)> {
        self.rest_nodes.iter().map(placed).collect()
    }

    fn joint_of_node(&self, node: usize) -> Option<usize> {
        self.hierarchy.nodes.iter().position(|&n| n == node)
    }

    /// The nearest joint at or above `node`.
    fn carrying_joint(&self, mut node: usize) -> Option<usize> {
        loop {
            if let Some(joint) = self.joint_of_node(node) {
                return Some(joint);
            }
            node = self.scene.nodes[node].parent?;
        }
    }

    fn meshes(
        &self,
        document: &::gltf::Document,
        buffers: &[::gltf::buffer::Data],
        images: &[::gltf::image::Data],
    ) -> Result<BodyMesh, RetargetError> {
        let mut body = BodyMesh::default();
        for node in document.nodes() {
            let Some(mesh) = node.mesh() else { continue };
            // Per skin joint index, the joint it is in hierarchy order; a rigid mesh's one
            // joint, and the transform into the bind space of that joint.
            let skin_joints: Option<Vec<usize>> = node.skin().map(|skin| {
                (skin.joints())
                    .map(|joint| self.joint_of_node(joint.index()).unwrap_or(0))
                    .collect()
            });
            let rigid = match &skin_joints {
                Some(_) => None,
                None => {
                    let Some(joint) = self.carrying_joint(node.index()) else {
                        // Geometry that no joint carries (a floor, a prop at the origin).
                        continue;
                    };
                    let bind_from_world = self.joint_from_bind[joint].inverse()
                        * rigid(&self.rest_nodes[self.hierarchy.nodes[joint]]).inverse();
                    Some((joint, bind_from_world * self.rest_nodes[node.index()]))
                }
            };
            for primitive in mesh.primitives() {
                if primitive.mode() != ::gltf::mesh::Mode::Triangles {
                    continue;
                }
                let reader =
                    primitive.reader(|buffer| buffers.get(buffer.index()).map(|d| &d.0[..]));
                let Some(positions) = reader.read_positions() else {
                    continue;
                };
                let positions: Vec<Vec3> = positions.map(Vec3::from).collect();
                let first = body.positions.len() as u32;
                if body.positions.len() + positions.len() > MAX_VERTICES {
                    return Err(RetargetError::Read(format!(
                        "the character has more than {MAX_VERTICES} vertices"
                    )));
                }
                let normals: Vec<Vec3> = match reader.read_normals() {
                    Some(normals) => normals.map(Vec3::from).collect(),
                    None => vec![Vec3::Y; positions.len()],
                };
                let color = vertex_colors(&primitive, &reader, images, positions.len());
                let weights: Vec<([u16; 4], [f32; 4])> = match (&skin_joints, &rigid) {
                    (Some(map), _) => {
                        let joints: Vec<[u16; 4]> = reader
                            .read_joints(0)
                            .map(|j| j.into_u16().collect())
                            .unwrap_or_else(|| vec![[0; 4]; positions.len()]);
                        let weights: Vec<[f32; 4]> = reader
                            .read_weights(0)
                            .map(|w| w.into_f32().collect())
                            .unwrap_or_else(|| vec![[1.0, 0.0, 0.0, 0.0]; positions.len()]);
                        joints
                            .iter()
                            .zip(&weights)
                            .map(|(j, w)| {
                                normalized(
                                    j.map(|i| map.get(usize::from(i)).copied().unwrap_or(0) as u16),
                                    *w,
                                )
                            })
                            .collect()
                    }
                    (None, Some((joint, _))) => {
                        vec![([*joint as u16, 0, 0, 0], [1.0, 0.0, 0.0, 0.0]); positions.len()]
                    }
                    (None, None) => continue,
                };
                // Every attribute of a primitive has one entry per vertex (the spec's rule,
                // which a broken file may not keep).
                if normals.len() != positions.len() || weights.len() != positions.len() {
                    return Err(RetargetError::Read(format!(
                        "a mesh of the character has {} positions but {} normals and {} joint weights",
                        positions.len(),
                        normals.len(),
                        weights.len()
                    )));
                }
                for (v, position) in positions.iter().enumerate() {
                    let (position, normal) = match &rigid {
                        Some((_, to_bind)) => (
                            to_bind.transform_point3(*position),
                            to_bind.transform_vector3(normals[v]),
                        ),
                        None => (*position, normals[v]),
                    };
                    if !position.is_finite() {
                        return Err(RetargetError::Read(
                            "a vertex of the character is not a number".to_owned(),
                        ));
                    }
                    body.positions.push(position.to_array());
                    body.normals.push(normal.normalize_or(Vec3::Y).to_array());
                    body.joints.push(weights[v].0);
                    body.weights.push(weights[v].1);
                    body.colors.push(color[v]);
                }
                // An index past the primitive's vertices is refused below; one past u32
                // saturates there too, rather than wrap onto another primitive's vertex.
                match reader.read_indices() {
                    Some(indices) => body.indices.extend(indices.into_u32().map(|i| {
                        if i < positions.len() as u32 {
                            first + i
                        } else {
                            u32::MAX
                        }
                    })),
                    None => body
                        .indices
                        .extend((0..positions.len() as u32).map(|i| first + i)),
                }
            }
        }
        let count = body.positions.len() as u32;
        if body.indices.iter().any(|&i| i >= count) {
            return Err(RetargetError::Read(
                "an index of the character's mesh is out of range".to_owned(),
            ));
        }
        Ok(body)
    }
}

/// The rotation and translation of `transform`, without its scale.
fn rigid(transform: &Affine3A) -> Affine3A {
    let (translation, rotation) = placed(transform);
    Affine3A::from_rotation_translation(rotation, translation)
}

/// Weights summing to 1 (RobotExpressive's hands sum to up to 1.75); none: all to the first.
fn normalized(joints: [u16; 4], weights: [f32; 4]) -> ([u16; 4], [f32; 4]) {
    let sum: f32 = weights.iter().filter(|w| w.is_finite() && **w > 0.0).sum();
    if sum.is_nan() || sum <= 0.0 {
        return ([joints[0], 0, 0, 0], [1.0, 0.0, 0.0, 0.0]);
    }
    (
        joints,
        weights.map(|w| {
            if w.is_finite() && w > 0.0 {
                w / sum
            } else {
                0.0
            }
        }),
    )
}

/// Linear RGB of each vertex: the material's base colour times its texture at the vertex's
/// UV (sampled once per vertex: a preview, not a texture renderer).
fn vertex_colors<'a, 's, F>(
    primitive: &::gltf::Primitive<'a>,
    reader: &::gltf::mesh::Reader<'a, 's, F>,
    images: &[::gltf::image::Data],
    count: usize,
) -> Vec<[u8; 4]>
where
    F: Clone + Fn(::gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    let material = primitive.material().pbr_metallic_roughness();
    let factor = glam::Vec4::from(material.base_color_factor());
    let texture = material.base_color_texture().and_then(|info| {
        let image = images.get(info.texture().source().index())?;
        let uvs: Vec<Vec2> = reader
            .read_tex_coords(info.tex_coord())?
            .into_f32()
            .map(Vec2::from)
            .collect();
        Some((image, uvs))
    });
    (0..count)
        .map(|v| {
            let texel = match &texture {
                Some((image, uvs)) => uvs.get(v).map_or(glam::Vec4::ONE, |uv| sample(image, *uv)),
                None => glam::Vec4::ONE,
            };
            let linear = factor * texel;
            linear
                .to_array()
                .map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)
        })
        .collect()
}

/// The texel at `uv` (wrapped), linear RGB from the image's sRGB.
fn sample(image: &::gltf::image::Data, uv: Vec2) -> glam::Vec4 {
    use ::gltf::image::Format;
    let channels = match image.format {
        Format::R8G8B8A8 => 4,
        Format::R8G8B8 => 3,
        _ => return glam::Vec4::ONE,
    };
    let (width, height) = (image.width as usize, image.height as usize);
    if width == 0 || height == 0 || image.pixels.len() < width * height * channels {
        return glam::Vec4::ONE;
    }
    let x = ((uv.x.rem_euclid(1.0) * width as f32) as usize).min(width - 1);
    let y = ((uv.y.rem_euclid(1.0) * height as f32) as usize).min(height - 1);
    let at = (y * width + x) * channels;
    let srgb = |c: u8| (f32::from(c) / 255.0).powf(2.2);
    glam::Vec4::new(
        srgb(image.pixels[at]),
        srgb(image.pixels[at + 1]),
        srgb(image.pixels[at + 2]),
        1.0,
    )
}
