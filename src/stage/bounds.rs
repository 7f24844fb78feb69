//! Where the stage's figures stand and how far they reach: each copy's place in a crowd,
//! bounds over all frames (for the camera, the views, a moment or a strobe), the floor.

use glam::{Mat4, Vec3};

use super::{Character, Stage, StageOptions};
use crate::analysis::Bounds;
use crate::camera::OrbitCamera;
use crate::render::Floor;

impl Stage {
    /// Where copy `copy` of `copies` stands, relative to the character, and its time offset
    /// as a fraction of the clip: a square grid centred on the original, times spread evenly.
    pub(super) fn copy_placement(character: &Character, copy: usize, copies: usize) -> (Vec3, f64) {
        if copies <= 1 {
            return (Vec3::ZERO, 0.0);
        }
        let columns = (copies as f64).sqrt().ceil() as usize;
        let rows = copies.div_ceil(columns);
        // Room for the widest pose plus a gap, so neighbours never touch.
        let widest = character.widest_pose;
        let spacing = widest.x.max(widest.z).max(character.figure_size.y * 0.5) * 1.15
            + character.figure_size.y * 0.1;
        let (column, row) = (copy % columns, copy / columns);
        let x = (column as f32 - (columns - 1) as f32 * 0.5) * spacing;
        let z = (row as f32 - (rows - 1) as f32 * 0.5) * spacing;
        (Vec3::new(x, 0.0, z), copy as f64 / copies as f64)
    }

    /// Bounds of everything the stage can show over all frames, copies included.
    pub fn bounds(&self, copies: usize) -> Bounds {
        self.bounds_standing_at(copies, |c| c.placement)
    }

    /// Bounds of `characters` (indices) all standing where `at` stands, copies included:
    /// what compare's two views must each hold, as B's view is A's moved by B's place.
    pub fn bounds_of_views(&self, copies: usize, at: usize, characters: &[usize]) -> Bounds {
        let place = self.characters.get(at).map_or(Vec3::ZERO, |c| c.placement);
        characters
            .iter()
            .filter_map(|&index| self.characters.get(index))
            .map(|character| Self::figure_bounds(character, copies, place))
            .reduce(Bounds::union)
            .unwrap_or_else(|| self.bounds(copies))
    }

    fn bounds_standing_at(&self, copies: usize, place: impl Fn(&Character) -> Vec3) -> Bounds {
        let mut all: Option<Bounds> = None;
        for character in &self.characters {
            let bounds = Self::figure_bounds(character, copies, place(character));
            all = Some(all.map_or(bounds, |all| all.union(bounds)));
        }
        all.unwrap_or(Bounds {
            min: Vec3::ZERO,
            max: Vec3::ONE,
        })
    }

    /// One character's bounds over the clip with all its copies, standing at `place`.
    fn figure_bounds(character: &Character, copies: usize, place: Vec3) -> Bounds {
        let (first, _) = Self::copy_placement(character, 0, copies);
        let (last, _) = Self::copy_placement(character, copies.saturating_sub(1), copies);
        Bounds {
            min: character.bounds.min + first.min(last) + place,
            max: character.bounds.max + first.max(last) + place,
        }
    }

    /// Bounds of what is shown at each of `times` (seconds), copies included: framing for
    /// images of particular moments, so a figure that walks far is not shown tiny.
    pub fn bounds_at(&self, times: &[f64], options: &StageOptions) -> Bounds {
        let copies = options.copies.max(1);
        let mut all: Option<Bounds> = None;
        for character in &self.characters {
            let mut pose = character.evaluator.new_pose();
            let duration = character.evaluator.duration();
            for copy in 0..copies {
                let (offset, time_fraction) = Self::copy_placement(character, copy, copies);
                let display = Mat4::from_translation(character.placement + offset)
                    * character.display_from_file;
                for &seconds in times {
                    let time = seconds + time_fraction * duration;
                    character.evaluator.evaluate_time(
                        time,
                        options.wrap,
                        options.sampling,
                        &mut pose,
                    );
                    let points = pose.positions().map(|p| display.transform_point3(p));
                    if let Some(mut bounds) = Bounds::of_points(points) {
                        let (below, above) = character.reach();
                        (bounds.min, bounds.max) = (bounds.min + below, bounds.max + above);
                        all = Some(all.map_or(bounds, |all| all.union(bounds)));
                    }
                }
            }
        }
        let Some(mut bounds) = all else {
            return self.bounds(copies);
        };
        // Keep the floor under the figure in view.
        bounds.min.y = bounds.min.y.min(self.floor_height());
        bounds
    }

    /// The camera rule, one for the viewer, exports and a clip opened from the library:
    /// whether the first figure travels further than it is tall (over the whole clip, its
    /// reach beyond its widest pose). Such a motion is framed at the figure's size and
    /// followed; one that stays about its place is framed whole and held still.
    pub fn travels(&self, copies: usize) -> bool {
        let Some(character) = self.characters.first() else {
            return false;
        };
        if copies > 1 {
            // A crowd is framed whole: following one of its figures shows none of the rest.
            return false;
        }
        let reach = character.bounds.size() - character.widest_pose;
        reach.x.max(reach.z) > character.figure_size.y
    }

    /// What the camera frames by default (`travels`): the figure at its readable size
    /// about where it is now (`positions`, its points as shown), or everything the clip
    /// shows when it stays about its place.
    pub fn default_framing(&self, copies: usize, positions: &[Vec3]) -> Bounds {
        let whole = self.bounds(copies);
        let (Some(character), Some(now)) = (
            self.characters.first(),
            Bounds::of_points(positions.iter().copied()),
        ) else {
            return whole;
        };
        if !self.travels(copies) {
            return whole;
        }
        // Its widest pose and full height around where it is, on the floor: the size it has
        // over the clip, so the framing does not breathe with each pose.
        let center = now.center();
        let half = Vec3::new(
            character.widest_pose.x * 0.5,
            0.0,
            character.widest_pose.z * 0.5,
        );
        let floor = self.floor_height();
        let figure = Bounds {
            min: Vec3::new(center.x - half.x, floor, center.z - half.z),
            max: Vec3::new(
                center.x + half.x,
                floor + character.figure_size.y,
                center.z + half.z,
            ),
        };
        figure.union(now)
    }

    /// Radius of everything shown around the camera's target, for the depth range and for
    /// projecting points: the stage's extent, and never under a tenth of the camera distance.
    pub fn scene_radius(&self, copies: usize, camera: &OrbitCamera) -> f32 {
        (self.bounds(copies).size().length() * 0.5).max(camera.distance * 0.1)
    }

    /// The lowest point any character reaches, where it stands: where the floor goes.
    pub fn floor_height(&self) -> f32 {
        self.characters
            .iter()
            .map(|c| c.bounds.min.y + c.placement.y)
            .fold(f32::MAX, f32::min)
            .min(1e30)
    }

    pub fn floor(&self, copies: usize) -> Floor {
        let bounds = self.bounds(copies);
        let center = bounds.center();
        Floor::around(
            self.floor_height(),
            self.figure_height(),
            [center.x, center.z],
            bounds.size().length() * 0.5,
        )
    }
}
