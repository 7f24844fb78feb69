//! The one frame path: a built `Stage` and a camera in, the renderer's `DrawData` out. The
//! window's 3D view, `kinema render`, its benchmark and the GPU tests all call `draw_data`, so
//! what one shows the others show.

use glam::Vec3;

use super::look::{BoneStyle, Look};
use super::{Figures, Stage};
use crate::camera::OrbitCamera;
use crate::render::{BodyDraw, BoneMesh, DrawData, GpuInstances, ShadowMap, SphereDetail, View};

/// How wide the key light's penumbrae are, as a fraction of the figure's height.
const SHADOW_SOFTNESS: f32 = 0.012;
/// Room around the stage's bounds (which hold joint centres) for bone and joint radii.
const CASTER_MARGIN: f32 = 0.04;

/// What the frame is drawn into, in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTarget {
    pub width: u32,
    pub height: u32,
    /// The part of the target the 3D view covers (x, y, width, height); `None`: all of it.
    pub viewport: Option<[f32; 4]>,
}

impl FrameTarget {
    /// The whole of a `width` × `height` target.
    pub fn whole(width: u32, height: u32) -> FrameTarget {
        FrameTarget {
            width,
            height,
            viewport: None,
        }
    }

    /// Width and height of the 3D view in pixels.
    pub fn view_size(&self) -> (f32, f32) {
        match self.viewport {
            Some([_, _, width, height]) => (width.max(1.0), height.max(1.0)),
            None => (self.width.max(1) as f32, self.height.max(1) as f32),
        }
    }

    pub fn aspect(&self) -> f32 {
        let (width, height) = self.view_size();
        width / height
    }
}

/// How the frame is drawn: what of the stage's options the renderer needs, and the view's
/// own (the grid, the one character shown).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameSettings {
    pub copies: usize,
    /// How the figures look (the bone mesh, the theme's background and floor, shadows): as
    /// the frame's `StageOptions::look` they were built or posed with.
    pub look: Look,
    pub show_grid: bool,
    /// Draw only this character's figures (a view of one of several files, as compare's
    /// two views do); `None`: everyone.
    pub only: Option<usize>,
}

impl Default for FrameSettings {
    fn default() -> FrameSettings {
        FrameSettings {
            copies: 1,
            look: Look::default(),
            show_grid: true,
            only: None,
        }
    }
}

/// The figures a frame draws, as the poser that posed them hands them over: the stage's own
/// (`Stage::build`, on the CPU: its instance lists and bodies), or GPU FK's
/// (`GpuStage::posed`: instances in GPU buffers and bodies skinned from its world matrices).
/// The overlays around them (ghosts, trails) are the stage's either way.
pub enum PosedFigures<'a> {
    Cpu,
    Gpu {
        instances: GpuInstances<'a>,
        bodies: Vec<BodyDraw<'a>>,
    },
}

/// The view's clip_from_world for `target`: what `draw_data` draws with, and what GPU FK
/// culls against.
pub fn clip_from_world(
    stage: &Stage,
    camera: &OrbitCamera,
    target: &FrameTarget,
    copies: usize,
) -> glam::Mat4 {
    camera.clip_from_world(target.aspect(), stage.scene_radius(copies, camera))
}

/// The frame `built` holds (the stage's figures as the CPU built them, or only the overlays
/// around the GPU's) with the `figures` its poser handed over, seen by `camera` in `target`.
pub fn draw_data<'a>(
    stage: &'a Stage,
    built: &'a Figures,
    figures: PosedFigures<'a>,
    camera: &OrbitCamera,
    target: FrameTarget,
    settings: &FrameSettings,
) -> DrawData<'a> {
    let (_, view_height) = target.view_size();
    let look = settings.look;
    let light_direction = key_light(camera);
    let shadow_map = look.shadows.then(|| {
        let bounds = built.shadow_bounds(stage, settings.copies);
        let height = stage.figure_height();
        let margin = Vec3::splat(height * CASTER_MARGIN);
        ShadowMap::fitted(
            light_direction,
            bounds.min - margin,
            bounds.max + margin,
            height * SHADOW_SOFTNESS,
        )
    });
    let mut floor = stage.floor(settings.copies);
    (floor.tone, floor.line) = look.floor_colors();
    let (bones, joints, shadows, mut bodies) = match settings.only {
        Some(character) => {
            let parts = built.character_parts(stage, character);
            (parts.bones, parts.joints, parts.shadows, parts.bodies)
        }
        None => (
            built.bones().to_vec(),
            built.joints().to_vec(),
            built.shadows().to_vec(),
            built.bodies(stage),
        ),
    };
    let gpu_instances = match figures {
        PosedFigures::Cpu => None,
        PosedFigures::Gpu {
            instances,
            bodies: posed,
        } => {
            // The stage built no figures of its own: only the overlays' ghosts are there.
            bodies.extend(posed);
            Some(instances)
        }
    };
    // Ghosts and trails are built for every character together; a view of one character
    // leaves them out rather than show another's where it does not stand.
    let (ghost_bones, ghost_joints, lines) = match settings.only {
        Some(_) => (Vec::new(), Vec::new(), Vec::new()),
        None => (
            vec![built.ghost_bones()],
            vec![built.ghost_joints()],
            vec![built.lines()],
        ),
    };
    DrawData {
        view: View {
            clip_from_world: clip_from_world(stage, camera, &target, settings.copies),
            eye: camera.eye(),
            light_direction,
            viewport: target.viewport,
        },
        background: look.background(),
        floor,
        show_grid: settings.show_grid,
        bones,
        bone_mesh: match look.bones {
            BoneStyle::Octahedron => BoneMesh::Octahedron,
            // A body's ghosts (onion skin, strobes) are drawn as capsules.
            BoneStyle::Capsule | BoneStyle::Body => BoneMesh::Cylinder,
        },
        joints,
        ghost_bones,
        ghost_joints,
        lines,
        shadows,
        shadow_map,
        sphere_detail: SphereDetail::for_radius_pixels(
            stage.typical_joint_radius() * camera.pixels_per_unit_at_target(view_height),
        ),
        gpu_instances,
        bodies,
    }
}

/// The key light: from above, front-left of the camera, so faces towards the viewer are lit.
fn key_light(camera: &OrbitCamera) -> Vec3 {
    let view_right = Vec3::new(camera.yaw.cos(), 0.0, -camera.yaw.sin());
    let toward_camera = (camera.eye() - camera.target).normalize_or(Vec3::Z);
    (toward_camera * 0.6 + Vec3::Y * 1.0 - view_right * 0.45).normalize()
}
