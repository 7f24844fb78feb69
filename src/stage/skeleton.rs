//! How a skeleton looks: bone and joint sizes, colours, and the bone and joint instances of
//! one posed skeleton. This is where "a skeleton" becomes meshes; the renderer below only
//! sees `MeshInstance`s.
//!
//! How it works: a bone instance's matrix maps the unit bone mesh (y from 0 to 1) onto the
//! segment from the parent joint to the child, with the parent's own x axis fixing the roll
//! so bones do not spin as limbs move. A joint instance is a translate-and-scale of the unit
//! sphere. Radii come from `SkeletonStyle`, sized once from the skeleton itself.
//!
//! Capsule bones are a cylinder instance plus a sphere of the same radius at each end (in
//! the joint list, so they share its draw). A capsule mesh of its own would not do: the
//! instance matrix scales the mesh by the radius across and by the length along the bone,
//! which would squash its round ends into flat or stretched lids; the cylinder's side is the
//! one part that scales correctly, and spheres are round at any length.

use glam::{Affine3A, Mat4, Vec3, Vec3A};

use super::look::{BoneStyle, Theme};
use crate::figure_rules::{CAPSULE_RADIUS, PARALLEL_ROLL_SQUARED, SHORTEST_BONE_IN_RADII};
use crate::figure_rules::{NONE, PointLook};
use crate::pose::{Pose, Rig};
use crate::render::MeshInstance;

/// Bone and joint sizes for one skeleton, in file units.
#[derive(Clone, Debug)]
pub struct SkeletonStyle {
    /// Radius of the bone that ends at each point (joints, then End Sites); roots have none.
    bone_radius: Vec<f32>,
    joint_radius: Vec<f32>,
    /// The selected joint's radius: above every other joint's, so that joints sharing its
    /// position (zero OFFSETs are common at hips and shoulders) cannot hide it.
    selected_radius: f32,
}

impl SkeletonStyle {
    /// The same sizes for a figure drawn `factor` times larger.
    pub fn scaled(&self, factor: f32) -> SkeletonStyle {
        let times = |radii: &[f32]| radii.iter().map(|r| r * factor).collect();
        SkeletonStyle {
            bone_radius: times(&self.bone_radius),
            joint_radius: times(&self.joint_radius),
            selected_radius: self.selected_radius * factor,
        }
    }

    /// Bones are about an eighth as wide as they are long, kept between 0.3% and 2.2% of the
    /// figure's height, so fingers stay fine and a spine stays solid at any unit scale.
    pub fn new(rig: &Rig, reference: &Pose, figure_height: f32) -> SkeletonStyle {
        let height = figure_height.max(1e-6);
        let point_count = rig.point_count();
        let mut bone_radius = vec![0.0; point_count];
        let mut longest_from = vec![0.0f32; rig.joint_count()];
        let mut bone_into = vec![0.0f32; rig.joint_count()];
        for point in 0..point_count {
            let Some(parent) = rig.parent(point) else {
                continue;
            };
            let length = reference
                .position(point)
                .distance(reference.position(parent));
            bone_radius[point] = (0.12 * length).clamp(0.003 * height, 0.022 * height);
            longest_from[parent] = longest_from[parent].max(length);
            if point < rig.joint_count() {
                bone_into[point] = length;
            }
        }
        let joint_radius = (0..rig.joint_count())
            .map(|joint| {
                let near = if longest_from[joint] > 0.0 {
                    longest_from[joint]
                } else {
                    bone_into[joint]
                };
                (0.1 * near).clamp(0.004 * height, 0.016 * height)
            })
            .collect::<Vec<f32>>();
        let selected_radius = joint_radius.iter().fold(0.0f32, |a, &b| a.max(b)) * 1.25;
        SkeletonStyle {
            bone_radius,
            joint_radius,
            selected_radius,
        }
    }
}

/// Colours in linear RGB, quantised as the instances carry them.
#[derive(Clone, Copy, Debug)]
pub struct SkeletonColors {
    pub bone: [u8; 4],
    pub joint: [u8; 4],
    pub selected: [u8; 4],
}

impl SkeletonColors {
    /// A tint for skeleton `index` of several (golden-angle hues, pleasant on dark grey).
    pub fn for_skeleton(index: usize) -> SkeletonColors {
        Self::for_skeleton_in(index, Theme::Dark)
    }

    /// The tint of `for_skeleton` for `theme`: as it is on dark, deepened to ink on white so
    /// that the figure reads in print, joints darker still.
    pub fn for_skeleton_in(index: usize, theme: Theme) -> SkeletonColors {
        const TINTS: [[f32; 3]; 6] = [
            [0.62, 0.72, 0.86],
            [0.86, 0.55, 0.42],
            [0.52, 0.80, 0.55],
            [0.80, 0.62, 0.86],
            [0.88, 0.80, 0.45],
            [0.45, 0.80, 0.82],
        ];
        let tint = Vec3::from(TINTS[index % TINTS.len()]);
        let (bone, joint) = match theme {
            Theme::Dark => (tint, tint * 0.55 + Vec3::splat(0.45)),
            Theme::Light => (tint * 0.42, tint * 0.24),
        };
        SkeletonColors {
            bone: to_linear(bone),
            joint: to_linear(joint),
            selected: to_linear(Vec3::new(1.0, 0.62, 0.08)),
        }
    }
}

/// An sRGB colour as the instances carry it: linear RGB, unorm8, opaque.
fn to_linear(c: Vec3) -> [u8; 4] {
    let linear = c.powf(2.2).clamp(Vec3::ZERO, Vec3::ONE) * 255.0;
    [
        linear.x.round() as u8,
        linear.y.round() as u8,
        linear.z.round() as u8,
        255,
    ]
}

/// A heat colour for `t` in 0..=1 (clamped; NaN is cold): blue, through yellow, to red —
/// how the compare view colours each joint by its error.
pub fn heat_color(t: f32) -> [u8; 4] {
    const STOPS: [[f32; 3]; 3] = [[0.2, 0.45, 1.0], [1.0, 0.85, 0.15], [1.0, 0.12, 0.08]];
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } * 2.0;
    let (from, to) = if t <= 1.0 { (0, 1) } else { (1, 2) };
    let mix = Vec3::from(STOPS[from]).lerp(Vec3::from(STOPS[to]), t - from as f32);
    to_linear(mix)
}

/// One skeleton to draw this frame.
pub struct SkeletonDraw<'a> {
    pub pose: &'a Pose,
    /// File space to display space: the up-axis turn and any crowd offset.
    pub display_from_file: Mat4,
    /// Per point: its parent, radii and colours, the selection and per-joint colours
    /// applied (`SkeletonStyle::point_looks`): the table GPU FK's instance kernel reads too.
    pub looks: &'a [PointLook],
    pub joint_count: usize,
    pub show_bones: bool,
    pub show_joints: bool,
    pub bone_style: BoneStyle,
}

/// Appends the bones and joints of `draw`, as gpu_fk/fk_draw.wgsl's `instances` writes them
/// from the same looks and rules (`super::rules`). `scratch` holds display-space positions
/// between calls; nothing allocates once the vectors have grown to the crowd's size.
pub fn append_instances(
    draw: &SkeletonDraw,
    scratch: &mut Vec<Vec3A>,
    bones: &mut Vec<MeshInstance>,
    joints: &mut Vec<MeshInstance>,
) {
    let world = &draw.pose.world_from_point;
    let display = Affine3A::from_mat4(draw.display_from_file);
    scratch.clear();
    scratch.extend(
        world
            .iter()
            .map(|transform| display.transform_point3a(transform.translation)),
    );
    let positions = &scratch[..];
    let looks = &draw.looks[..positions.len().min(draw.looks.len())];
    // Joints first, the root's first; capsule ends follow.
    if draw.show_joints {
        for (look, &position) in looks.iter().zip(positions).take(draw.joint_count) {
            let color = look.joint_color.to_le_bytes();
            joints.push(sphere(position.into(), look.joint_radius, color));
        }
    }
    if draw.show_bones {
        for (point, look) in looks.iter().enumerate() {
            if look.parent == NONE {
                continue;
            }
            let parent = look.parent as usize;
            let (start, end) = (positions[parent], positions[point]);
            let along = end - start;
            let length = along.length();
            let mut radius = look.bone_radius;
            if length <= radius * SHORTEST_BONE_IN_RADII {
                continue;
            }
            let axis = along / length;
            // Roll from the parent joint's own x axis; any perpendicular if it is parallel.
            let parent_x = display.transform_vector3a(world[parent].matrix3.x_axis);
            let mut side = parent_x - axis * parent_x.dot(axis);
            if side.length_squared() < PARALLEL_ROLL_SQUARED {
                side = axis.any_orthonormal_vector();
            }
            let side = side.normalize();
            let other = side.cross(axis);
            let color = look.bone_color.to_le_bytes();
            if draw.bone_style != BoneStyle::Octahedron {
                radius *= CAPSULE_RADIUS;
                for cap in [start, end] {
                    joints.push(sphere(cap.into(), radius, color));
                }
            }
            bones.push(MeshInstance::from_columns(
                (side * radius).into(),
                along.into(),
                (other * radius).into(),
                start.into(),
                color,
            ));
        }
    }
}

/// The unit sphere at `center`, scaled to `radius`.
fn sphere(center: Vec3, radius: f32, color: [u8; 4]) -> MeshInstance {
    MeshInstance::from_columns(
        Vec3::X * radius,
        Vec3::Y * radius,
        Vec3::Z * radius,
        center,
        color,
    )
}

impl SkeletonStyle {
    /// Each point's parent, bone and joint radius and colours: what `append_instances` and
    /// GPU FK's instance kernel (gpu_fk/fk_draw.wgsl) both draw from, the one place of the
    /// precedence: the selected point's sphere and bone over a joint's own colour
    /// (`joint_colors`, compare's heat) over the skeleton's.
    pub fn point_looks(
        &self,
        rig: &Rig,
        colors: &SkeletonColors,
        joint_colors: Option<&[[u8; 4]]>,
        selected: Option<usize>,
        looks: &mut Vec<PointLook>,
    ) {
        looks.extend((0..rig.point_count()).map(|point| {
            let own = joint_colors.and_then(|colors| colors.get(point).copied());
            let mut look = PointLook {
                parent: rig.parent(point).map_or(NONE, |parent| parent as u32),
                bone_radius: self.bone_radius[point],
                joint_radius: self.joint_radius.get(point).copied().unwrap_or(0.0),
                bone_color: u32::from_le_bytes(colors.bone),
                joint_color: u32::from_le_bytes(own.unwrap_or(colors.joint)),
            };
            if selected == Some(point) {
                look.joint_radius = self.selected_radius;
                look.joint_color = u32::from_le_bytes(colors.selected);
                look.bone_color = look.joint_color;
            }
            look
        }));
    }

    /// The median joint radius: what decides how round spheres need to be on screen.
    pub fn typical_joint_radius(&self) -> f32 {
        let mut radii = self.joint_radius.clone();
        radii.sort_by(f32::total_cmp);
        radii.get(radii.len() / 2).copied().unwrap_or(0.0)
    }
}
