//! The orbit camera and framing: pure math, no GPU.
//!
//! Display space is Y-up in file units; a Z-up file is turned upright by `display_from_file`
//! before anything here sees it.

use glam::{Mat4, Vec2, Vec3, Vec4Swizzles};

use crate::analysis::{Bounds, UpAxis};

/// A camera that circles `target`. Angles in radians; yaw 0 looks down -Z (from +Z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
    /// Vertical field of view; in orthographic projection, the view shows what the
    /// perspective one shows at the target's distance.
    pub fov_y: f32,
    /// Orthographic instead of perspective projection (5): for judging contact and arcs.
    pub orthographic: bool,
    /// Set when a view key (1, 3, 7) chose orthographic: orbiting goes back to perspective,
    /// as in Blender.
    pub orthographic_for_view: bool,
}

/// The fixed views of Blender's numpad: 1 front, 3 right, 7 top; with Ctrl the opposite
/// (`kinema render --view` takes them by name).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ViewPreset {
    Front,
    Back,
    Right,
    Left,
    Top,
    Bottom,
}

impl ViewPreset {
    pub const ALL: [ViewPreset; 6] = [
        ViewPreset::Front,
        ViewPreset::Back,
        ViewPreset::Right,
        ViewPreset::Left,
        ViewPreset::Top,
        ViewPreset::Bottom,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ViewPreset::Front => "Front",
            ViewPreset::Back => "Back",
            ViewPreset::Right => "Right",
            ViewPreset::Left => "Left",
            ViewPreset::Top => "Top",
            ViewPreset::Bottom => "Bottom",
        }
    }

    /// Yaw and pitch: BVH figures face +Z, so the front view looks from +Z.
    fn angles(self) -> (f32, f32) {
        use std::f32::consts::{FRAC_PI_2, PI};
        match self {
            ViewPreset::Front => (0.0, 0.0),
            ViewPreset::Back => (PI, 0.0),
            ViewPreset::Right => (FRAC_PI_2, 0.0),
            ViewPreset::Left => (-FRAC_PI_2, 0.0),
            ViewPreset::Top => (0.0, FRAC_PI_2),
            ViewPreset::Bottom => (0.0, -FRAC_PI_2),
        }
    }
}

/// Pitch stays short of straight up or down so that "up" stays defined.
const MAX_PITCH: f32 = 1.55;

impl Default for OrbitCamera {
    fn default() -> OrbitCamera {
        OrbitCamera {
            target: Vec3::ZERO,
            yaw: 30f32.to_radians(),
            pitch: 12f32.to_radians(),
            distance: 5.0,
            fov_y: 40f32.to_radians(),
            orthographic: false,
            orthographic_for_view: false,
        }
    }
}

impl OrbitCamera {
    /// Looks from `preset`'s side, orthographic, keeping the target and distance.
    pub fn set_view(&mut self, preset: ViewPreset) {
        (self.yaw, self.pitch) = preset.angles();
        self.orthographic = true;
        self.orthographic_for_view = true;
    }

    pub fn toggle_orthographic(&mut self) {
        self.orthographic = !self.orthographic;
        self.orthographic_for_view = false;
    }

    /// Pitch as the views use it: straight up and down only for the top and bottom views.
    fn view_pitch(&self) -> f32 {
        use std::f32::consts::FRAC_PI_2;
        self.pitch.clamp(-FRAC_PI_2, FRAC_PI_2)
    }

    pub fn eye(&self) -> Vec3 {
        let pitch = self.view_pitch();
        let direction = Vec3::new(
            pitch.cos() * self.yaw.sin(),
            pitch.sin(),
            pitch.cos() * self.yaw.cos(),
        );
        self.target + direction * self.distance
    }

    pub fn view_from_world(&self) -> Mat4 {
        // The camera's own up: world Y tilted with the pitch, defined even looking straight
        // down (the top view), where world Y itself is the viewing direction.
        let (pitch, yaw) = (self.view_pitch(), self.yaw);
        let up = Vec3::new(
            -pitch.sin() * yaw.sin(),
            pitch.cos(),
            -pitch.sin() * yaw.cos(),
        );
        Mat4::look_at_rh(self.eye(), self.target, up)
    }

    /// Near and far planes that hold a scene of `scene_radius` around the target.
    fn depth_range(&self, scene_radius: f32) -> (f32, f32) {
        let far = self.distance + scene_radius * 4.0 + 1e-3;
        let near = if self.orthographic {
            // Depth precision does not depend on near in orthographic projection, and
            // the eye may be inside the scene: the view is a scale, not a position.
            self.distance - scene_radius * 4.0 - 1e-3
        } else {
            (self.distance - scene_radius * 2.0).max(far * 1e-4)
        };
        (near, far)
    }

    /// wgpu clip space (depth 0..1).
    pub fn clip_from_view(&self, aspect: f32, scene_radius: f32) -> Mat4 {
        let (near, far) = self.depth_range(scene_radius);
        let aspect = aspect.max(1e-3);
        if self.orthographic {
            let half_height = self.distance * (self.fov_y * 0.5).tan();
            let half_width = half_height * aspect;
            Mat4::orthographic_rh(
                -half_width,
                half_width,
                -half_height,
                half_height,
                near,
                far,
            )
        } else {
            Mat4::perspective_rh(self.fov_y, aspect, near, far)
        }
    }

    pub fn clip_from_world(&self, aspect: f32, scene_radius: f32) -> Mat4 {
        self.clip_from_view(aspect, scene_radius) * self.view_from_world()
    }

    /// Where `point` lands in a `size` pixel image (origin top left), or `None` behind the eye.
    /// How many pixels one unit at the target spans, in a view `view_height` pixels tall.
    pub fn pixels_per_unit_at_target(&self, view_height: f32) -> f32 {
        let distance = (self.eye() - self.target).length().max(1e-6);
        view_height * 0.5 / (distance * (self.fov_y * 0.5).tan())
    }

    pub fn project(&self, point: Vec3, size: Vec2, scene_radius: f32) -> Option<Vec2> {
        let clip = self.clip_from_world(size.x / size.y, scene_radius) * point.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.xy() / clip.w;
        Some(Vec2::new(
            (ndc.x + 1.0) * 0.5 * size.x,
            (1.0 - ndc.y) * 0.5 * size.y,
        ))
    }

    /// Moves target and distance so that the whole of `bounds` is in view at `aspect`,
    /// keeping the viewing angles: the nearest distance at which all eight corners of the box
    /// are inside both fields of view, with a small margin.
    pub fn fit(&mut self, bounds: &Bounds, aspect: f32) {
        const MARGIN: f32 = 1.06;
        self.target = bounds.center();
        let tan_vertical = (self.fov_y * 0.5).tan();
        let tan_horizontal = tan_vertical * aspect.max(1e-3);
        // The view's rotation alone: where each corner sits relative to the target.
        let view_rotation = OrbitCamera {
            target: Vec3::ZERO,
            distance: 1.0,
            ..*self
        }
        .view_from_world();
        let half = bounds.size() * 0.5;
        let mut distance: f32 = 1e-6;
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { -half.x } else { half.x },
                if i & 2 == 0 { -half.y } else { half.y },
                if i & 4 == 0 { -half.z } else { half.z },
            );
            let v = view_rotation.transform_vector3(corner);
            // The camera looks down -z from +distance: a corner at depth z needs
            // distance - z >= |x| / tan(horizontal) and >= |y| / tan(vertical).
            // Orthographic: depth changes nothing on screen.
            let depth = if self.orthographic { 0.0 } else { v.z };
            let needed = depth
                + (v.x.abs() * MARGIN / tan_horizontal).max(v.y.abs() * MARGIN / tan_vertical);
            distance = distance.max(needed);
        }
        // Never inside the box: keep the eye beyond its bounding sphere's near side (in
        // orthographic projection the distance is only the scale).
        self.distance = if self.orthographic {
            distance
        } else {
            distance.max(half.length() * 1.05)
        };
    }

    pub fn orbit(&mut self, delta_yaw: f32, delta_pitch: f32) {
        if self.orthographic_for_view {
            self.orthographic = false;
            self.orthographic_for_view = false;
        }
        self.pitch = self.view_pitch();
        self.yaw += delta_yaw;
        self.pitch = (self.pitch + delta_pitch).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Zooms by `factor` (< 1 moves closer) towards `toward`, a point in the scene.
    pub fn zoom_toward(&mut self, factor: f32, toward: Vec3) {
        let factor = factor.clamp(0.05, 20.0);
        self.target = toward + (self.target - toward) * factor;
        self.distance = (self.distance * factor).max(1e-6);
    }

    /// Moves the target in the view plane by a fraction of the view's height.
    pub fn pan(&mut self, right_fraction: f32, up_fraction: f32) {
        let view_height = 2.0 * self.distance * (self.fov_y * 0.5).tan();
        let inverse_view = self.view_from_world().inverse();
        let right = inverse_view.x_axis.xyz();
        let up = inverse_view.y_axis.xyz();
        self.target += (right * right_fraction + up * up_fraction) * view_height;
    }
}

/// Turns a file's coordinates into display space (Y-up).
pub fn display_from_file(up: UpAxis) -> Mat4 {
    Mat4::from_mat3(up.y_up_from_file().as_mat3())
}

/// Bounds of `bounds` after `transform` (exact for the quarter turns used here).
pub fn transform_bounds(bounds: &Bounds, transform: Mat4) -> Bounds {
    let corners = (0..8).map(|i| {
        let pick = |bit: u32, min: f32, max: f32| if i & (1 << bit) == 0 { min } else { max };
        transform.transform_point3(Vec3::new(
            pick(0, bounds.min.x, bounds.max.x),
            pick(1, bounds.min.y, bounds.max.y),
            pick(2, bounds.min.z, bounds.max.z),
        ))
    });
    Bounds::of_points(corners).unwrap_or(*bounds)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Bounds {
        Bounds {
            min: Vec3::new(-1.0, 0.0, -1.0),
            max: Vec3::new(1.0, 2.0, 1.0),
        }
    }

    #[test]
    fn framing_keeps_every_corner_inside_the_image() {
        for aspect in [0.5f32, 1.0, 16.0 / 9.0, 3.0] {
            let mut camera = OrbitCamera::default();
            camera.fit(&unit_box(), aspect);
            let size = Vec2::new(1000.0 * aspect, 1000.0);
            let bounds = unit_box();
            for corner in bounds.corners() {
                let pixel = camera.project(corner, size, 2.0).unwrap();
                assert!(
                    pixel.x >= 0.0 && pixel.x <= size.x && pixel.y >= 0.0 && pixel.y <= size.y,
                    "aspect {aspect}: {corner} at {pixel}"
                );
            }
            let center = camera.project(bounds.center(), size, 2.0).unwrap();
            assert!((center - size * 0.5).length() < 1.0, "the box is centred");
        }
    }

    #[test]
    fn framing_scales_with_the_motion_so_units_do_not_matter() {
        let mut metres = OrbitCamera::default();
        metres.fit(&unit_box(), 1.5);
        let centimetres_box = Bounds {
            min: unit_box().min * 100.0,
            max: unit_box().max * 100.0,
        };
        let mut centimetres = OrbitCamera::default();
        centimetres.fit(&centimetres_box, 1.5);
        assert!((centimetres.distance / metres.distance - 100.0).abs() < 1e-3);
    }

    #[test]
    fn z_up_turns_upright() {
        let upright = display_from_file(UpAxis::Z).transform_point3(Vec3::new(0.0, 0.0, 1.0));
        assert!((upright - Vec3::Y).length() < 1e-6);
        let forward = display_from_file(UpAxis::Z).transform_point3(Vec3::Y);
        assert!((forward - Vec3::NEG_Z).length() < 1e-6);
    }

    #[test]
    fn orbit_clamps_pitch_and_zoom_moves_toward_the_point() {
        let mut camera = OrbitCamera::default();
        camera.orbit(0.0, 10.0);
        assert!(camera.pitch <= MAX_PITCH);
        camera.target = Vec3::ZERO;
        camera.distance = 10.0;
        camera.zoom_toward(0.5, Vec3::new(2.0, 0.0, 0.0));
        assert_eq!(camera.distance, 5.0);
        assert!((camera.target - Vec3::new(1.0, 0.0, 0.0)).length() < 1e-6);
    }

    #[test]
    fn views_look_along_the_axes_and_orthographic_keeps_the_scale_at_the_target() {
        let mut camera = OrbitCamera {
            target: Vec3::new(1.0, 2.0, 3.0),
            distance: 10.0,
            ..OrbitCamera::default()
        };
        let size = Vec2::new(400.0, 300.0);
        let centre = Vec2::new(200.0, 150.0);
        let expected = [
            (ViewPreset::Front, Vec3::Z),
            (ViewPreset::Back, -Vec3::Z),
            (ViewPreset::Right, Vec3::X),
            (ViewPreset::Left, -Vec3::X),
            (ViewPreset::Top, Vec3::Y),
            (ViewPreset::Bottom, -Vec3::Y),
        ];
        for (preset, side) in expected {
            camera.set_view(preset);
            assert!(camera.orthographic);
            let eye = camera.eye() - camera.target;
            assert!(
                (eye.normalize() - side).length() < 1e-5,
                "{preset:?}: {eye}"
            );
            assert!(camera.view_from_world().is_finite(), "{preset:?}");
            let at = camera.project(camera.target, size, 5.0).unwrap();
            assert!((at - centre).length() < 1e-3, "{preset:?}: {at}");
        }
        // Top view: the figure's front (+Z) is at the bottom of the image, +X on the right.
        camera.set_view(ViewPreset::Top);
        let front = camera.project(camera.target + Vec3::Z, size, 5.0).unwrap();
        let right = camera.project(camera.target + Vec3::X, size, 5.0).unwrap();
        assert!(front.y > centre.y + 1.0 && right.x > centre.x + 1.0);
        // Orthographic: a point's size on screen does not depend on its depth.
        camera.set_view(ViewPreset::Front);
        let near = camera.project(camera.target + Vec3::new(1.0, 0.0, 4.0), size, 5.0);
        let far = camera.project(camera.target + Vec3::new(1.0, 0.0, -4.0), size, 5.0);
        assert!((near.unwrap() - far.unwrap()).length() < 1e-3);
        // …and a unit at the target spans what it spans in perspective.
        let ortho = camera.project(camera.target + Vec3::X, size, 5.0).unwrap();
        camera.toggle_orthographic();
        let perspective = camera.project(camera.target + Vec3::X, size, 5.0).unwrap();
        assert!(
            (ortho.x - perspective.x).abs() < 0.5,
            "{ortho} vs {perspective}"
        );
        // Orbiting out of a view goes back to perspective; after 5 it stays as chosen.
        camera.set_view(ViewPreset::Right);
        camera.orbit(0.1, 0.0);
        assert!(!camera.orthographic);
        camera.toggle_orthographic();
        camera.orbit(0.1, 0.0);
        assert!(camera.orthographic);
    }

    #[test]
    fn project_matches_the_view_centre() {
        let camera = OrbitCamera {
            target: Vec3::new(3.0, 1.0, -2.0),
            ..OrbitCamera::default()
        };
        let pixel = camera
            .project(camera.target, Vec2::new(640.0, 480.0), 1.0)
            .unwrap();
        assert!((pixel - Vec2::new(320.0, 240.0)).length() < 1e-3);
    }
}
