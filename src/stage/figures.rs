//! One thread's figures of a build: each character (and copy) posed at the build's moment,
//! then drawn as bone and joint instances, or as a skinned body (`body`), with the contact
//! shadow under it.

use glam::{Mat4, Vec3, Vec3A};

use super::skeleton::{SkeletonDraw, append_instances};
use super::{BodyFigure, Character, FigureStart, Moment, Stage, StageOptions, ThreadOutput};
use crate::figure_rules::{
    CONTACT_SHADOW_WITH_MAP, SHADOW_LIFT_FADE, SHADOW_LIFT_OF_HEIGHT, SHADOW_RADIUS_OF_HEIGHT,
    SHADOW_RADIUS_OF_SPREAD, SHADOW_STRENGTH,
};
use crate::pose::Pose;
use crate::render::{ContactShadow, SkinMatrix};

/// Builds figures `range` (character-major: figure = character * copies + copy) into `output`.
pub(super) fn build_figures(
    characters: &[Character],
    range: std::ops::Range<usize>,
    copies: usize,
    moment: Moment,
    floor: f32,
    options: &StageOptions,
    output: &mut ThreadOutput,
) {
    output.clear_figures();
    // Looks are made anew each build (colours, theme and selection may have changed).
    output.looks_of = None;
    if output.poses.len() != characters.len() {
        output.poses = characters.iter().map(|c| c.evaluator.new_pose()).collect();
    }
    output
        .first_copy_positions
        .resize_with(characters.len(), Vec::new);
    for figure in range {
        let (index, copy) = (figure / copies, figure % copies);
        output.figure_starts.push(FigureStart {
            character: index,
            bones: output.bones.len(),
            joints: output.joints.len(),
            shadows: output.shadows.len(),
            bodies: output.bodies.len(),
        });
        let character = &characters[index];
        let pose = &mut output.poses[index];
        let display_from_file = pose_figure(character, copy, copies, moment, options, pose);
        let selected = options
            .selected
            .filter(|(c, _)| *c == index && copy == 0)
            .map(|(_, point)| point);
        let as_body = !output.skeletons_only && character.draws_as_body(options.look.bones);
        let colors = character.colors_in(options.look.theme);
        // The looks change with the character and the selection (copy 0's), not per copy.
        if output.looks_of != Some((index, selected)) {
            output.looks.clear();
            let rig = character.evaluator.rig();
            let joint_colors = character.joint_colors.as_deref();
            (character.style).point_looks(rig, &colors, joint_colors, selected, &mut output.looks);
            output.looks_of = Some((index, selected));
        }
        append_instances(
            &SkeletonDraw {
                pose,
                display_from_file,
                looks: &output.looks,
                joint_count: character.evaluator.rig().joint_count(),
                // A body hides the skeleton; its positions still place the shadow.
                show_bones: options.show_bones && !as_body,
                show_joints: options.show_joints && !as_body,
                bone_style: options.look.bones,
            },
            &mut output.positions,
            &mut output.bones,
            &mut output.joints,
        );
        if as_body {
            let body = character.body();
            output.bodies.push(BodyFigure {
                character: index,
                first_world: output.worlds.len(),
                display: SkinMatrix::from_mat4(&display_from_file).rows,
                color: body.color(colors.bone),
            });
            body.append_worlds(pose, &mut output.worlds);
        }
        let mut shadow = contact_shadow(&output.positions, floor, character.figure_size.y);
        // Under the key light's own shadow the disc only darkens the contact.
        if options.look.shadows {
            shadow.strength *= CONTACT_SHADOW_WITH_MAP;
        }
        output.shadows.push(shadow);
        if copy == 0 {
            let shown = &mut output.first_copy_positions[index];
            shown.clear();
            shown.extend(output.positions.iter().map(|&p| Vec3::from(p)));
        }
    }
}

/// Evaluates copy `copy` of `character` at `moment` into `pose`; returns where the figure
/// stands, as display from file.
pub(super) fn pose_figure(
    character: &Character,
    copy: usize,
    copies: usize,
    moment: Moment,
    options: &StageOptions,
    pose: &mut Pose,
) -> Mat4 {
    let (offset, time_fraction) = Stage::copy_placement(character, copy, copies);
    let time =
        moment.seconds - character.time_offset + time_fraction * character.evaluator.duration();
    character
        .evaluator
        .evaluate_time(time, options.wrap, options.sampling, pose);
    Mat4::from_translation(character.placement + offset + moment.shift)
        * character.display_from_file
}

/// A soft disc under the figure, darker when its lowest point is near the floor. `points`
/// are the figure's display-space positions.
fn contact_shadow(points: &[Vec3A], floor: f32, height: f32) -> ContactShadow {
    let mut sum = Vec3A::ZERO;
    let mut min = Vec3A::splat(f32::MAX);
    let mut max = Vec3A::splat(f32::MIN);
    for &p in points {
        sum += p;
        min = min.min(p);
        max = max.max(p);
    }
    let center = sum / (points.len().max(1) as f32);
    let spread = (max.x - min.x).max(max.z - min.z);
    let lift = ((min.y - floor) / (SHADOW_LIFT_OF_HEIGHT * height)).clamp(0.0, 1.0);
    ContactShadow {
        center_xz: [center.x, center.z],
        radius: (spread * SHADOW_RADIUS_OF_SPREAD).max(height * SHADOW_RADIUS_OF_HEIGHT),
        strength: SHADOW_STRENGTH * (1.0 - SHADOW_LIFT_FADE * lift),
    }
}
