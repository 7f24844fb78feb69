//! The library's browser grid: equal cells in rows on one floor, each clip fitted to its cell
//! (scaled to its own size, so files in metres, centimetres and inches sit together, and
//! played in place: `load::load_tile` holds a root's travel), its name under the cell, a
//! broken file a cell that shows its error. Rows run from the back towards the camera (+Z),
//! seen from the front and above through an orthographic camera, so that every row is the
//! same size on screen and the first clips are at the top left.

use glam::{Vec2, Vec3};

use crate::analysis::Bounds;
use crate::camera::OrbitCamera;
use crate::stage::Stage;

/// How far the camera looks down on the grid: enough that a row does not hide the one
/// behind it (`CELL_DEPTH` is chosen for this angle), little enough that figures are seen
/// from the front.
pub const VIEW_PITCH_DEGREES: f32 = 20.0;

/// A cell's size in display units: a figure is at most one unit tall (`FIGURE_HEIGHT`).
pub const CELL_WIDTH: f32 = 1.6;
/// Deep enough that, from `VIEW_PITCH_DEGREES` above, one row's figures and names end on
/// screen before the next row's begin: depth × sin(20°) ≥ height × cos(20°) + a name.
pub const CELL_DEPTH: f32 = 4.0;
pub const FIGURE_HEIGHT: f32 = 1.0;
/// How far in front of a figure's feet its name starts, display units.
const NAME_GAP: f32 = 0.25;
/// At most this many columns, however many clips: more would make each too small to read.
pub const MAX_COLUMNS: usize = 10;
/// Rows framed when the grid opens; the rest are a scroll away.
pub const ROWS_IN_VIEW: usize = 6;

/// One cell's place on the floor, display space: `min` is its (x, z) corner, `size` its
/// width along X and depth along Z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    pub min: Vec2,
    pub size: Vec2,
}

impl Cell {
    pub fn center(&self) -> Vec2 {
        self.min + self.size * 0.5
    }

    /// Where its figure stands: the middle of its front half (the back half keeps the row
    /// behind clear of it).
    pub fn stand(&self) -> Vec2 {
        Vec2::new(self.center().x, self.min.y + self.size.y * 0.75)
    }

    /// Where its name goes (drawn below this point on screen): on the floor just in front of
    /// its figure's feet, above the row in front.
    pub fn name_anchor(&self, floor: f32) -> Vec3 {
        Vec3::new(self.center().x, floor, self.stand().y + NAME_GAP)
    }

    /// Where its name goes on screen, through `project` (display space to the screen), and
    /// how wide it may be there: the library view and contact sheets place names alike.
    pub fn name_on_screen(
        &self,
        floor: f32,
        project: impl Fn(Vec3) -> Option<Vec2>,
    ) -> Option<(Vec2, f32)> {
        let anchor = self.name_anchor(floor);
        let half = Vec3::X * self.size.x * 0.5;
        let (left, right) = (project(anchor - half)?, project(anchor + half)?);
        Some((left.lerp(right, 0.5), (right.x - left.x) * 0.95))
    }

    /// The box its figure may fill, on the floor at `floor`: what is framed and picked.
    pub fn figure_box(&self, floor: f32) -> Bounds {
        let stand = self.stand();
        let half = Vec3::new(self.size.x * 0.5, 0.0, self.size.y * 0.25);
        Bounds {
            min: Vec3::new(stand.x, floor, stand.y) - half,
            max: Vec3::new(stand.x, floor + FIGURE_HEIGHT, stand.y) + half,
        }
    }
}

/// Columns for `count` clips: a block a little wider than deep, at most `MAX_COLUMNS`.
pub fn columns_for(count: usize) -> usize {
    ((count as f32 * 1.3).sqrt().round() as usize).clamp(1, MAX_COLUMNS)
}

/// `count` equal cells in rows of `columns`, row-major from the back left (the top left on
/// screen).
pub fn cells(count: usize, columns: usize) -> Vec<Cell> {
    let columns = columns.max(1);
    (0..count)
        .map(|index| {
            let (column, row) = (index % columns, index / columns);
            Cell {
                min: Vec2::new(column as f32 * CELL_WIDTH, row as f32 * CELL_DEPTH),
                size: Vec2::new(CELL_WIDTH, CELL_DEPTH),
            }
        })
        .collect()
}

/// Fits every character of `stage` into a cell of its own, in order, on one floor at y = 0:
/// each scaled so that its tallest and widest reach over its clip fits its cell's figure box
/// (its own height, whatever its units), and stood in the middle of it. `errors` more cells
/// follow them, for files that failed. Returns the characters' cells, then the error cells.
pub fn arrange(stage: &mut Stage, errors: usize) -> Vec<Cell> {
    let count = stage.characters.len() + errors;
    let cells = cells(count, columns_for(count));
    for (character, cell) in stage.characters.iter_mut().zip(&cells) {
        let file_size = character.bounds.size() / character.scale();
        let room = cell.figure_box(0.0).size();
        let fit = [
            room.y / file_size.y,
            room.x * 0.9 / file_size.x,
            room.z / file_size.z,
        ]
        .into_iter()
        .filter(|scale| scale.is_finite() && *scale > 0.0)
        .fold(f32::MAX, f32::min);
        character.set_scale(if fit == f32::MAX { 1.0 } else { fit });
        let bounds = character.bounds;
        let stand = cell.stand();
        character.placement = Vec3::new(
            stand.x - bounds.center().x,
            -bounds.min.y,
            stand.y - bounds.center().z,
        );
    }
    cells
}

/// Points `camera` at the grid from the front, orthographic, framing the first `rows` rows
/// across all columns (the viewer: `ROWS_IN_VIEW`; a contact sheet: all of them).
pub fn frame(camera: &mut OrbitCamera, cells: &[Cell], aspect: f32, rows: usize) {
    camera.yaw = 0.0;
    camera.pitch = VIEW_PITCH_DEGREES.to_radians();
    camera.orthographic = true;
    camera.orthographic_for_view = false;
    let shown = cells
        .len()
        .min(columns_for(cells.len()).saturating_mul(rows));
    let framed = cells[..shown]
        .iter()
        .map(|cell| {
            let mut bounds = cell.figure_box(0.0);
            // The row's names too.
            bounds.max.z = cell.min.y + cell.size.y;
            bounds
        })
        .reduce(Bounds::union);
    if let Some(bounds) = framed {
        camera.fit(&bounds, aspect);
    }
}

/// The camera moved `rows` rows down the list (negative: up) through the grid: the scroll
/// wheel over the library.
pub fn scroll(camera: &mut OrbitCamera, rows: f32) {
    camera.target.z += rows * CELL_DEPTH;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn overlap(a: &Cell, b: &Cell) -> bool {
        let (a1, b1) = (a.min + a.size, b.min + b.size);
        a.min.x < b1.x && b.min.x < a1.x && a.min.y < b1.y && b.min.y < a1.y
    }

    #[test]
    fn equal_cells_in_rows_from_the_top_left_without_overlapping() {
        let cells = cells(23, 5);
        assert_eq!(cells.len(), 23);
        assert_eq!(cells[0].min, Vec2::ZERO);
        assert_eq!(cells[5].min.x, 0.0, "the sixth starts the second row");
        assert!(
            cells[5].min.y > cells[0].min.y,
            "rows come towards the camera, down the screen"
        );
        for (i, a) in cells.iter().enumerate() {
            assert_eq!(a.size, Vec2::new(CELL_WIDTH, CELL_DEPTH));
            for b in &cells[i + 1..] {
                assert!(!overlap(a, b), "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn columns_grow_with_the_library_up_to_a_readable_limit() {
        assert_eq!(columns_for(1), 1);
        assert_eq!(columns_for(42), 7);
        assert_eq!(columns_for(2000), MAX_COLUMNS);
        assert!(cells(0, columns_for(0)).is_empty());
    }

    #[test]
    fn a_row_does_not_hide_the_one_behind_it() {
        // Seen from the grid's pitch, a point's height on screen is y cos p − z sin p. The
        // first row's figure and the second row's figure and name must not share a height.
        let pitch = VIEW_PITCH_DEGREES.to_radians();
        let on_screen = |y: f32, z: f32| y * pitch.cos() - z * pitch.sin();
        let [behind, front] = [cells(2, 1)[0], cells(2, 1)[1]];
        let front_top = on_screen(FIGURE_HEIGHT, front.stand().y);
        let name = behind.name_anchor(0.0);
        // A name's line is about a tenth of a figure's height.
        let behind_name_bottom = on_screen(0.0, name.z) - 0.1 * FIGURE_HEIGHT;
        assert!(
            behind_name_bottom > front_top,
            "{behind_name_bottom} ≤ {front_top}"
        );
        let front_name_bottom = on_screen(0.0, front.name_anchor(0.0).z) - 0.1;
        let figure_before = on_screen(FIGURE_HEIGHT, front.stand().y + CELL_DEPTH);
        assert!(
            front_name_bottom > figure_before,
            "names clear the row in front"
        );
    }
}
