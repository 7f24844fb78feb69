//! What a motion is like as a whole: bounds over all frames, rest-pose size, a units guess and
//! an up-axis guess, and the warnings FK alone cannot give. Shared by `kinema info`, the
//! viewer, the camera's framing and the renderer's floor.

pub mod compare;
pub mod lint;
mod notes;
mod up_axis;

pub use notes::motion_notes;
pub use up_axis::{UpAxis, guess_up_axis};

use glam::Vec3;
use kinema_bvh::Motion;

use crate::pose::{Rig, TranslationMode};

/// An axis-aligned box in file units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    pub fn of_points(points: impl IntoIterator<Item = Vec3>) -> Option<Bounds> {
        let mut points = points.into_iter();
        let first = points.next()?;
        let mut bounds = Bounds {
            min: first,
            max: first,
        };
        for point in points {
            bounds.include(point);
        }
        Some(bounds)
    }

    pub fn include(&mut self, point: Vec3) {
        self.min = self.min.min(point);
        self.max = self.max.max(point);
    }

    pub fn union(self, other: Bounds) -> Bounds {
        Bounds {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The eight corners of the box.
    pub fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|i| {
            Vec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            )
        })
    }

    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
}

/// The skeleton with every channel at zero: OFFSETs only.
pub fn rest_pose_bounds(rig: &Rig) -> Bounds {
    let mut pose = rig.new_pose();
    rig.evaluate_values(&[], TranslationMode::Replace, &mut pose);
    Bounds::of_points(pose.positions()).unwrap_or(Bounds {
        min: Vec3::ZERO,
        max: Vec3::ZERO,
    })
}

/// Bounds of every joint and End Site over every frame, evaluated straight from the motion
/// values with one reused buffer, so files too big to cache cost no extra memory.
pub fn motion_bounds(rig: &Rig, motion: &Motion, mode: TranslationMode) -> Bounds {
    if motion.frame_count() == 0 {
        return rest_pose_bounds(rig);
    }
    let mut pose = rig.new_pose();
    let mut bounds: Option<Bounds> = None;
    for values in motion.frames() {
        rig.evaluate_values(values, mode, &mut pose);
        let frame_bounds = Bounds::of_points(pose.positions());
        bounds = match (bounds, frame_bounds) {
            (Some(all), Some(this)) => Some(all.union(this)),
            (all, this) => all.or(this),
        };
    }
    bounds.unwrap_or_else(|| rest_pose_bounds(rig))
}

/// Frames sampled when a guess looks at the whole clip: enough to see its character, few
/// enough to cost nothing next to loading.
const SAMPLED_POSES: usize = 64;

/// Calls `visit` with the pose at up to `SAMPLED_POSES` evenly spaced frames (the rest pose
/// when there are none), evaluated straight from the values with one reused pose.
pub(crate) fn for_sampled_poses(
    rig: &Rig,
    motion: &Motion,
    mode: TranslationMode,
    mut visit: impl FnMut(&crate::pose::Pose),
) {
    let mut pose = rig.new_pose();
    let frame_count = motion.frame_count().max(1);
    let step = frame_count.div_ceil(SAMPLED_POSES);
    for frame in (0..frame_count).step_by(step) {
        // Without frames, the one sample is the rest pose.
        let values = motion.frame(frame).unwrap_or(&[]);
        rig.evaluate_values(values, mode, &mut pose);
        visit(&pose);
    }
}

/// The size of the figure itself, without its travel: the per-axis median of each sampled
/// frame's extent. A walk's path does not count, and neither does a rest pose that lies down
/// (several exporters write OFFSETs along Z and stand the figure up with the root rotation).
pub fn typical_pose_size(rig: &Rig, motion: &Motion, mode: TranslationMode) -> Vec3 {
    let mut sizes: [Vec<f32>; 3] = Default::default();
    for_sampled_poses(rig, motion, mode, |pose| {
        if let Some(bounds) = Bounds::of_points(pose.positions()) {
            let size = bounds.size();
            for (axis, samples) in sizes.iter_mut().enumerate() {
                samples.push(size[axis]);
            }
        }
    });
    let median = |samples: &mut Vec<f32>| {
        samples.sort_by(f32::total_cmp);
        samples.get(samples.len() / 2).copied().unwrap_or(0.0)
    };
    let [x, y, z] = &mut sizes;
    Vec3::new(median(x), median(y), median(z))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    Meters,
    Centimeters,
    Millimeters,
    Inches,
    /// Neither of the above fits; shown as plain "units".
    Unknown,
}

impl Units {
    pub fn name(self) -> &'static str {
        match self {
            Units::Meters => "m",
            Units::Centimeters => "cm",
            Units::Millimeters => "mm",
            Units::Inches => "in",
            Units::Unknown => "unknown",
        }
    }

    /// How many metres one unit is, where the units are known.
    pub fn metres(self) -> Option<f64> {
        match self {
            Units::Meters => Some(1.0),
            Units::Centimeters => Some(0.01),
            Units::Millimeters => Some(0.001),
            Units::Inches => Some(0.0254),
            Units::Unknown => None,
        }
    }
}

/// From the figure's height (`typical_pose_size` along the up axis): a figure is assumed to stand between 0.3 and 3 m (a cat to
/// a giraffe's head) if metres, and a human height if inches (the classic Biovision files).
/// CMU's scaled units (about 26 for an adult) match none and stay unknown.
pub fn guess_units(height: f32) -> Units {
    if (0.3..=3.0).contains(&height) {
        Units::Meters
    } else if (40.0..80.0).contains(&height) {
        Units::Inches
    } else if (80.0..=300.0).contains(&height) {
        Units::Centimeters
    } else if (800.0..=3000.0).contains(&height) {
        Units::Millimeters
    } else {
        Units::Unknown
    }
}

/// How a figure stands in its file: which way is up, how tall it is that way, its typical
/// size along each file axis, and the units that height suggests. The one sequence `info`,
/// `compare`, `convert`, lint and Python all start from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stature {
    pub up: UpAxis,
    /// `typical_size` along `up`.
    pub height: f32,
    /// `typical_pose_size`: the median extent of a frame along X, Y and Z.
    pub typical_size: Vec3,
    pub units: Units,
}

pub fn stature(rig: &Rig, motion: &Motion, mode: TranslationMode) -> Stature {
    let typical_size = typical_pose_size(rig, motion, mode);
    let up = up_axis::guess_up_axis_with_size(rig, motion, mode, || typical_size);
    let height = typical_size[up.index()];
    Stature {
        up,
        height,
        typical_size,
        units: guess_units(height),
    }
}
