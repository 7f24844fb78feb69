//! Tiles on the floor: each clip gets a cell as wide and deep as its figure's footprint over
//! the whole clip (a walk's cell is as long as the walk, so nothing overlaps), packed in rows
//! (shelves) into a roughly square block. Rows run from the front (+Z, nearest the default
//! camera) backwards, so the first clips are in front.

use glam::{Vec2, Vec3};

use crate::stage::Stage;

/// The camera's pitch over a library (the view, contact sheets): from higher up than for one
/// clip, rows of tiles to see.
pub const VIEW_PITCH_DEGREES: f32 = 32.0;

/// One tile's place on the floor, display space: `min` is its (x, z) corner, `size` its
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
}

/// Cells for tiles of these footprints (x width, z depth); `None` (a file that failed) gets a
/// cell of the median size, to hold its error. `gap` apart.
pub fn shelves(footprints: &[Option<Vec2>], gap: f32) -> Vec<Cell> {
    let mut known: Vec<Vec2> = footprints.iter().flatten().copied().collect();
    known.sort_by(|a, b| (a.x * a.y).total_cmp(&(b.x * b.y)));
    let typical = known.get(known.len() / 2).copied().unwrap_or(Vec2::ONE);
    // No cell thinner than a fifth of the typical one: a figure seen edge-on still gets room
    // for its label.
    let least = typical.max_element() * 0.2;
    let sizes: Vec<Vec2> = footprints
        .iter()
        .map(|f| f.unwrap_or(typical).max(Vec2::splat(least)))
        .collect();
    let area: f32 = sizes.iter().map(|s| (s.x + gap) * (s.y + gap)).sum();
    let row_width = area.sqrt().max(sizes.iter().fold(0.0, |w, s| w.max(s.x)));
    let mut cells = Vec::with_capacity(sizes.len());
    let (mut x, mut z, mut row_depth) = (0.0f32, 0.0f32, 0.0f32);
    for size in sizes {
        if x > 0.0 && x + size.x > row_width {
            z -= row_depth + gap;
            x = 0.0;
            row_depth = 0.0;
        }
        cells.push(Cell {
            min: Vec2::new(x, z - size.y),
            size,
        });
        x += size.x + gap;
        row_depth = row_depth.max(size.y);
    }
    cells
}

/// Stands every character of `stage` in a cell of its own, at one size (each in metres where
/// its units are guessed: a library mixes them), on one floor; `errors` more cells of the
/// typical size follow them, for files that failed. Returns the characters' cells, then the
/// error cells.
pub fn arrange(stage: &mut Stage, errors: usize) -> Vec<Cell> {
    stage.match_sizes(true);
    let height = stage.figure_height();
    let footprints: Vec<Option<Vec2>> = stage
        .characters
        .iter()
        .map(|c| {
            let size = c.bounds.size();
            Some(Vec2::new(size.x, size.z))
        })
        .chain(std::iter::repeat_n(None, errors))
        .collect();
    let cells = shelves(&footprints, height * 0.25);
    for (character, cell) in stage.characters.iter_mut().zip(&cells) {
        // Each on the one floor: its lowest point over the clip at y = 0.
        character.placement = Vec3::new(
            cell.min.x - character.bounds.min.x,
            -character.bounds.min.y,
            cell.min.y - character.bounds.min.z,
        );
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::*;

    fn overlap(a: &Cell, b: &Cell) -> bool {
        let (a1, b1) = (a.min + a.size, b.min + b.size);
        a.min.x < b1.x && b.min.x < a1.x && a.min.y < b1.y && b.min.y < a1.y
    }

    #[test]
    fn cells_hold_their_footprints_without_overlapping_in_a_square_block() {
        let mut footprints: Vec<Option<Vec2>> = (0..100)
            .map(|i| Some(Vec2::new(1.0 + (i % 7) as f32 * 0.3, 1.0)))
            .collect();
        footprints[10] = Some(Vec2::new(1.0, 12.0)); // a long walk
        footprints[20] = None; // a broken file
        let cells = shelves(&footprints, 0.25);
        assert_eq!(cells.len(), 100);
        for (i, a) in cells.iter().enumerate() {
            if let Some(f) = footprints[i] {
                assert!(a.size.x >= f.x && a.size.y >= f.y);
            }
            for b in &cells[i + 1..] {
                assert!(!overlap(a, b), "{a:?} {b:?}");
            }
        }
        assert!(
            cells[20].size.x > 0.5,
            "the broken file gets a typical cell"
        );
        let width = cells.iter().map(|c| c.min.x + c.size.x).fold(0.0, f32::max);
        let depth = -cells.iter().map(|c| c.min.y).fold(0.0, f32::min);
        assert!(
            width / depth < 3.0 && depth / width < 3.0,
            "{width} × {depth}"
        );
        assert_eq!(cells[0].min.x, 0.0, "the first clip is at the front left");
    }

    #[test]
    fn no_tiles_no_cells() {
        assert!(shelves(&[], 1.0).is_empty());
        assert_eq!(shelves(&[None], 1.0).len(), 1);
    }
}
