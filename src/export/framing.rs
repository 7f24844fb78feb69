//! Where an export's camera starts and how it moves, from the stage: the one place that fits
//! the view to what the clip shows — all of it for a still camera, at every yaw for a
//! turntable, the figure around its root when following.

use glam::Vec3;

use super::camera_path::{CameraPath, Follow, fit_for_every_yaw, smoothed};
use crate::analysis::Bounds;
use crate::camera::OrbitCamera;
use crate::pose::Pose;
use crate::stage::{Stage, StageOptions};

/// The camera an export asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSettings {
    pub yaw_degrees: f32,
    pub pitch_degrees: f32,
    /// File units from the target; `None`: as close as keeps everything in view.
    pub distance: Option<f32>,
    /// What the camera looks at; `None`: the middle of what the clip shows. Ignored when
    /// following.
    pub target: Option<Vec3>,
    /// Turn the camera around the target at this rate of motion time.
    pub turntable_degrees_per_second: Option<f32>,
    /// Keep the first character's root in view, averaged over this many seconds (0: exactly).
    pub follow_smoothing: Option<f64>,
    /// Without `follow_smoothing`, a turntable, a distance or a target: follow the root
    /// (over one second) when the motion travels further than the figure is tall
    /// (`Stage::travels`, the viewer's rule), else frame the whole clip.
    pub follow_when_travelling: bool,
    /// Orthographic projection (side and top views for figures).
    pub orthographic: bool,
}

impl Default for CameraSettings {
    /// The viewer's and `kinema render`'s angles, framed automatically, still.
    fn default() -> CameraSettings {
        let camera = OrbitCamera::default();
        CameraSettings {
            yaw_degrees: camera.yaw.to_degrees(),
            pitch_degrees: camera.pitch.to_degrees(),
            distance: None,
            target: None,
            turntable_degrees_per_second: None,
            follow_smoothing: None,
            follow_when_travelling: false,
            orthographic: false,
        }
    }
}

/// Seconds the root's path is averaged over when following is the automatic choice: a
/// walk's sway is smoothed out, its turns are not lagged by much.
pub const AUTOMATIC_FOLLOW_SMOOTHING: f64 = 1.0;

/// Moments the framing looks at, at most: bounds need no more to be right within a few
/// percent, and a crowd's long clip would otherwise evaluate millions of poses.
const FRAMING_SAMPLES: usize = 240;

/// The camera path for frames at `times` (seconds, in order) of a `aspect`-wide image.
pub fn plan(
    stage: &Stage,
    options: &StageOptions,
    settings: &CameraSettings,
    times: &[f64],
    aspect: f32,
) -> CameraPath {
    let moments = spread(times, FRAMING_SAMPLES);
    let mut camera = OrbitCamera {
        yaw: settings.yaw_degrees.to_radians(),
        pitch: settings.pitch_degrees.to_radians(),
        orthographic: settings.orthographic,
        ..OrbitCamera::default()
    };
    let automatic = settings.follow_when_travelling
        && settings.turntable_degrees_per_second.is_none()
        && settings.distance.is_none()
        && settings.target.is_none()
        && stage.travels(options.copies);
    let follow = settings
        .follow_smoothing
        .or(automatic.then_some(AUTOMATIC_FOLLOW_SMOOTHING))
        .filter(|_| !stage.characters.is_empty());
    let mut track = RootTrack::default();
    // Following frames the figure around its root: the union over the clip of what is shown,
    // moved so the root is at the origin.
    let bounds = match follow {
        Some(smoothing) => moments
            .iter()
            .map(|&time| {
                let root = smoothed(|t| track.at(stage, options, t), time, smoothing);
                let shown = stage.bounds_at(&[time], options);
                Bounds {
                    min: shown.min - root,
                    max: shown.max - root,
                }
            })
            .reduce(Bounds::union),
        None => Some(stage.bounds_at(&moments, options)),
    }
    .unwrap_or_else(|| stage.bounds(options.copies));
    if settings.turntable_degrees_per_second.is_some() {
        fit_for_every_yaw(&mut camera, &bounds, aspect);
    } else {
        camera.fit(&bounds, aspect);
    }
    if let Some(distance) = settings.distance {
        camera.distance = distance;
    }
    if let (Some(target), None) = (settings.target, follow) {
        camera.target = target;
    }
    CameraPath {
        start_camera: camera,
        start: times.first().copied().unwrap_or(0.0),
        yaw_per_second: f64::from(settings.turntable_degrees_per_second.unwrap_or(0.0))
            .to_radians(),
        follow: follow.map(|smoothing| Follow {
            // Fitting put the target at the middle of the root-relative box.
            offset: camera.target,
            smoothing,
        }),
    }
}

/// At most `count` of `times`, spread evenly, first and last included.
fn spread(times: &[f64], count: usize) -> Vec<f64> {
    if times.len() <= count {
        return times.to_vec();
    }
    let last = times.len() - 1;
    (0..count)
        .map(|i| times[i * last / (count - 1).max(1)])
        .collect()
}

/// Where the first character's root is at any time, with its scratch pose.
#[derive(Default)]
pub struct RootTrack {
    pose: Option<Pose>,
    points: Vec<Vec3>,
}

impl RootTrack {
    /// The root of copy 0 of the first character at `seconds`, in display space, as the stage
    /// draws it; the origin when the stage is empty.
    pub fn at(&mut self, stage: &Stage, options: &StageOptions, seconds: f64) -> Vec3 {
        let Some(character) = stage.characters.first() else {
            return Vec3::ZERO;
        };
        let pose = self
            .pose
            .get_or_insert_with(|| character.evaluator.new_pose());
        character.display_positions(
            seconds,
            options.wrap,
            options.sampling,
            pose,
            &mut self.points,
        );
        self.points.first().copied().unwrap_or(Vec3::ZERO)
    }

    /// The camera `path` puts at `seconds`.
    pub fn camera(
        &mut self,
        path: &CameraPath,
        stage: &Stage,
        options: &StageOptions,
        seconds: f64,
    ) -> OrbitCamera {
        path.camera_at(seconds, |t| self.at(stage, options, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spreading_keeps_the_ends_and_the_order() {
        let times: Vec<f64> = (0..1000).map(f64::from).collect();
        let some = spread(&times, 5);
        assert_eq!(some, [0.0, 249.0, 499.0, 749.0, 999.0]);
        assert_eq!(spread(&times[..3], 5), [0.0, 1.0, 2.0]);
        assert!(spread(&[], 5).is_empty());
    }

    fn stage_of(relative: &str) -> Option<Stage> {
        let path = kinema_testkit::file(relative)?;
        let bvh = kinema_bvh::load(&path).unwrap();
        let file = crate::motion_file::MotionFile::from_path(path, bvh);
        let character = crate::stage::Character::new(
            file,
            0,
            crate::stage::UpChoice::Auto,
            crate::pose::TranslationMode::Auto,
        )
        .unwrap();
        Some(Stage::new(vec![character]))
    }

    #[test]
    fn an_export_follows_a_motion_that_travels_unless_told_otherwise() {
        let Some(walk) = stage_of("wild/lafan1_walk4_subject1.bvh") else {
            eprintln!("skipped: the LAFAN1 walk is only in ../shared");
            return;
        };
        let jacks = stage_of("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
        let options = StageOptions::default();
        let automatic = CameraSettings {
            follow_when_travelling: true,
            ..CameraSettings::default()
        };
        let times = [0.0, 10.0, 20.0];
        let follow = |stage: &Stage, settings: &CameraSettings| {
            plan(stage, &options, settings, &times, 16.0 / 9.0).follow
        };
        let followed = follow(&walk, &automatic).expect("a walk across a room is followed");
        assert_eq!(followed.smoothing, AUTOMATIC_FOLLOW_SMOOTHING);
        assert!(
            follow(&jacks, &automatic).is_none(),
            "jumping jacks stay put"
        );
        let still = CameraSettings {
            follow_when_travelling: false,
            ..automatic
        };
        assert!(follow(&walk, &still).is_none(), "--no-follow");
        let turning = CameraSettings {
            turntable_degrees_per_second: Some(30.0),
            ..automatic
        };
        assert!(
            follow(&walk, &turning).is_none(),
            "a turntable holds its centre"
        );
    }
}
