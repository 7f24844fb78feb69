//! How the camera moves during an export: pure math over motion time, unit-tested.
//!
//! A turntable turns the camera's yaw at a constant rate; following keeps the camera's target
//! at a fixed offset from the first character's root, averaged over a window of motion time
//! so that the bob and sway of a walk do not shake the picture. Both depend on motion time
//! alone, so a frame shows the same view at any fps.

use glam::Vec3;

use crate::analysis::Bounds;
use crate::camera::OrbitCamera;

/// Where the camera is at every moment of an export.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraPath {
    /// The camera at `start` (with `follow`, its target is replaced at every moment).
    pub start_camera: OrbitCamera,
    /// Motion time of the first frame, seconds.
    pub start: f64,
    /// Yaw change per second of motion time, radians (f64: a long clip keeps its precision);
    /// 0 keeps the camera still.
    pub yaw_per_second: f64,
    pub follow: Option<Follow>,
}

/// Keeping the first character's root in view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Follow {
    /// The camera's target minus the (smoothed) root position.
    pub offset: Vec3,
    /// Width of the window the root is averaged over, seconds; 0 follows it exactly.
    pub smoothing: f64,
}

/// Samples of the root per smoothed position: enough for a smooth average of a walk cycle
/// over a second, cheap next to the frame (one FK evaluation each).
const SMOOTHING_SAMPLES: usize = 16;

impl CameraPath {
    /// A camera that does not move.
    pub fn still(camera: OrbitCamera) -> CameraPath {
        CameraPath {
            start_camera: camera,
            start: 0.0,
            yaw_per_second: 0.0,
            follow: None,
        }
    }

    /// The camera at motion time `time`; `root_at` gives the followed root at any time.
    pub fn camera_at(&self, time: f64, root_at: impl FnMut(f64) -> Vec3) -> OrbitCamera {
        let mut camera = self.start_camera;
        // f64 until the turn is reduced to one revolution: hours of clip keep their precision.
        let turned = self.yaw_per_second * (time - self.start);
        camera.yaw += turned.rem_euclid(std::f64::consts::TAU) as f32;
        if let Some(follow) = self.follow {
            camera.target = smoothed(root_at, time, follow.smoothing) + follow.offset;
        }
        camera
    }
}

/// `position_at` averaged over `window` seconds centred on `time`, with Hann weights (highest
/// in the middle, falling towards the ends). The weights are symmetric, so a point moving at
/// constant velocity is followed exactly, without lag; wobble faster than the window is
/// damped. A window of 0 (or less) is no smoothing.
pub fn smoothed(mut position_at: impl FnMut(f64) -> Vec3, time: f64, window: f64) -> Vec3 {
    if window <= 0.0 || !window.is_finite() {
        return position_at(time);
    }
    let mut sum = Vec3::ZERO;
    let mut total = 0.0f64;
    for i in 0..SMOOTHING_SAMPLES {
        // Sample centres across the window: (i + 0.5) / n in (0, 1), symmetric about 0.5.
        let u = (i as f64 + 0.5) / SMOOTHING_SAMPLES as f64;
        let weight = (std::f64::consts::PI * u).sin().powi(2);
        sum += position_at(time + (u - 0.5) * window) * weight as f32;
        total += weight;
    }
    sum / total as f32
}

/// Yaws a turntable is fitted at: every 10°, so that between two the fit's margin covers the
/// small change in the distance needed.
const TURNTABLE_FIT_YAWS: usize = 36;

/// Fits `camera` to `bounds` (as `OrbitCamera::fit`) at every yaw of a full turn and keeps
/// the largest distance, so the whole of `bounds` stays in view as the camera turns. The
/// camera's own yaw is kept.
pub fn fit_for_every_yaw(camera: &mut OrbitCamera, bounds: &Bounds, aspect: f32) {
    let mut distance: f32 = 0.0;
    for i in 0..TURNTABLE_FIT_YAWS {
        let mut turned = *camera;
        turned.yaw = i as f32 * std::f32::consts::TAU / TURNTABLE_FIT_YAWS as f32;
        turned.fit(bounds, aspect);
        distance = distance.max(turned.distance);
    }
    camera.fit(bounds, aspect);
    camera.distance = distance.max(camera.distance);
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    fn path(yaw_per_second: f64, follow: Option<Follow>) -> CameraPath {
        CameraPath {
            start_camera: OrbitCamera {
                yaw: 0.5,
                ..OrbitCamera::default()
            },
            start: 2.0,
            yaw_per_second,
            follow,
        }
    }

    fn no_root(_: f64) -> Vec3 {
        Vec3::ZERO
    }

    #[test]
    fn a_still_path_is_the_same_camera_at_every_moment() {
        let camera = OrbitCamera::default();
        let still = CameraPath::still(camera);
        for time in [0.0, 1.5, 100.0] {
            assert_eq!(still.camera_at(time, no_root), camera);
        }
    }

    #[test]
    fn a_turntable_turns_at_its_rate_of_motion_time_whatever_the_fps() {
        let path = path(30f64.to_radians(), None);
        assert!((path.camera_at(2.0, no_root).yaw - 0.5).abs() < 1e-6);
        // Three seconds later, 90° on, however many frames were in between.
        for fps in [10.0, 24.0, 60.0] {
            let frames = (3.0 * fps) as usize;
            let time = 2.0 + frames as f64 / fps;
            let yaw = path.camera_at(time, no_root).yaw;
            assert!(
                (yaw - (0.5 + 90f32.to_radians())).abs() < 1e-5,
                "{fps}: {yaw}"
            );
        }
        // Everything but the yaw stays.
        let later = path.camera_at(5.0, no_root);
        assert_eq!(
            (later.target, later.pitch, later.distance),
            (
                path.start_camera.target,
                path.start_camera.pitch,
                path.start_camera.distance
            )
        );
    }

    #[test]
    fn a_long_turntable_stays_precise() {
        // Ten hours at 30°/s: the yaw is still within a turn of the start, exactly placed.
        let path = path(30f64.to_radians(), None);
        let yaw = path.camera_at(2.0 + 36_000.0 + 1.0, no_root).yaw;
        assert!((yaw - (0.5 + 30f32.to_radians())).abs() < 1e-4, "{yaw}");
    }

    #[test]
    fn exact_following_puts_the_target_at_the_root_plus_the_offset() {
        let offset = Vec3::new(0.0, 1.0, 0.0);
        let path = path(
            0.0,
            Some(Follow {
                offset,
                smoothing: 0.0,
            }),
        );
        let root = |t: f64| Vec3::new(t as f32 * 2.0, (t as f32).sin(), 0.0);
        for time in [2.0, 2.37, 7.0] {
            let camera = path.camera_at(time, root);
            assert!((camera.target - (root(time) + offset)).length() < 1e-6);
            assert_eq!(camera.distance, path.start_camera.distance);
        }
    }

    #[test]
    fn smoothing_follows_steady_motion_without_lag() {
        let walk = |t: f64| Vec3::new(1.3 * t as f32, 0.9, -0.4 * t as f32);
        for time in [0.0, 1.0, 12.25] {
            let smooth = smoothed(walk, time, 1.0);
            assert!(
                (smooth - walk(time)).length() < 1e-4,
                "{time}: {smooth} vs {}",
                walk(time)
            );
        }
    }

    #[test]
    fn smoothing_damps_a_walks_bob() {
        // A hip bobbing 5 cm twice a second while walking forward at 1.4 m/s.
        let bob = |t: f64| {
            Vec3::new(
                1.4 * t as f32,
                0.05 * (t * 4.0 * std::f64::consts::PI).sin() as f32,
                0.0,
            )
        };
        let mut largest: f32 = 0.0;
        for i in 0..100 {
            let time = i as f64 * 0.013;
            let smooth = smoothed(bob, time, 1.0);
            largest = largest.max(smooth.y.abs());
            assert!((smooth.x - 1.4 * time as f32).abs() < 1e-3);
        }
        assert!(largest < 0.05 * 0.1, "bob left after smoothing: {largest}");
    }

    #[test]
    fn turntable_fitting_keeps_the_bounds_in_view_at_every_angle() {
        // A long, thin stage: seen end-on it needs far less distance than side-on.
        let bounds = Bounds {
            min: Vec3::new(-4.0, 0.0, -0.5),
            max: Vec3::new(4.0, 1.8, 0.5),
        };
        let aspect = 16.0 / 9.0;
        let mut camera = OrbitCamera {
            yaw: 90f32.to_radians(),
            ..OrbitCamera::default()
        };
        let start = camera;
        let fitted_at = |degrees: f32| {
            let mut one = OrbitCamera {
                yaw: degrees.to_radians(),
                ..start
            };
            one.fit(&bounds, aspect);
            one.distance
        };
        fit_for_every_yaw(&mut camera, &bounds, aspect);
        assert_eq!(camera.yaw, 90f32.to_radians());
        // Never closer than a still camera at any angle needs, and further than at some.
        let still: Vec<f32> = [0.0, 30.0, 45.0, 60.0, 90.0].map(fitted_at).to_vec();
        assert!(
            still.iter().all(|&d| camera.distance >= d * 0.999),
            "{still:?}"
        );
        assert!(
            still.iter().any(|&d| camera.distance > d * 1.05),
            "{still:?}"
        );
        let size = Vec2::new(1600.0, 900.0);
        for degrees in (0..360).step_by(5) {
            let turned = OrbitCamera {
                yaw: (degrees as f32).to_radians(),
                ..camera
            };
            for corner in bounds.corners() {
                let pixel = turned.project(corner, size, 10.0).unwrap();
                assert!(
                    (0.0..=size.x).contains(&pixel.x) && (0.0..=size.y).contains(&pixel.y),
                    "{degrees}°: corner {corner} at {pixel}"
                );
            }
        }
    }
}
