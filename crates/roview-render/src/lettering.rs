//! Paint on plates: the frame a marking's box gives (which way is right
//! and up for someone facing it), strokes laid in that frame, and the
//! dot-matrix lettering of a vessel's name and number on its boards.
//! Render-only geometry: the vessel crate lays the boards (its colliders
//! and inspection points); what is written on them is drawn here.

use glam::{Mat3, Quat, Vec3};

use crate::scene::{Material, RenderMesh};
use crate::vehicle_scene::oriented_box;

/// A marking's plate in the world: centre, the directions right and up
/// for someone facing it (reading left to right), out of its face, and
/// its width, height and half thickness, m.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plate {
    pub centre: Vec3,
    pub right: Vec3,
    pub up: Vec3,
    pub out_of: Vec3,
    pub width_m: f32,
    pub height_m: f32,
    pub half_thick_m: f32,
}

impl Plate {
    /// The plate of one of the vessel crate's `box_mesh` boxes (eight
    /// corners c ± a0 hx ± a1 hy ± a2 hz, bit 0 for a0): a1 across it,
    /// a2 out of its face.
    pub fn of_box(corners: &[Vec3]) -> Plate {
        let centre = corners.iter().copied().sum::<Vec3>() / corners.len() as f32;
        let along = corners[1] - corners[0];
        let across = corners[2] - corners[0];
        let out_of = (corners[4] - corners[0]).normalize();
        // Upright and reading left to right for someone facing the plate:
        // looking along −out_of with `up` up, the right hand is up × out.
        let up = across.normalize() * across.y.signum();
        let right = up.cross(out_of);
        Plate {
            centre,
            right,
            up,
            out_of,
            width_m: along.length(),
            height_m: across.length(),
            half_thick_m: 0.5 * (corners[4] - corners[0]).length(),
        }
    }

    fn rotation(&self) -> Quat {
        Quat::from_mat3(&Mat3::from_cols(self.right, self.up, self.out_of))
    }
}

/// A stroke of paint in a plate's frame: centre (x right, y up), half
/// length and half width, and its turn in the plate, m and radians.
pub(crate) type Stroke = (f32, f32, f32, f32, f32);

/// Lays `strokes` on `plate` as boxes of `material`, `proud_m` out of the
/// plate's face (0: the strokes replace the plate, same thickness).
pub(crate) fn paint(
    out: &mut RenderMesh,
    plate: &Plate,
    strokes: &[Stroke],
    proud_m: f32,
    material: Material,
) {
    let rotation = plate.rotation();
    let (offset, half_thick) = if proud_m > 0.0 {
        (plate.half_thick_m + 0.5 * proud_m, 0.5 * proud_m)
    } else {
        (0.0, plate.half_thick_m)
    };
    for &(x, y, hx, hy, angle) in strokes {
        let c = plate.centre + plate.right * x + plate.up * y + plate.out_of * offset;
        let stroke = Quat::from_axis_angle(plate.out_of, angle) * rotation;
        let b = oriented_box(c, Vec3::new(hx, hy, half_thick), stroke, material);
        let base = out.positions.len() as u32;
        out.positions.extend(b.positions);
        out.normals.extend(b.normals);
        out.niche.extend(b.niche);
        out.triangles
            .extend(b.triangles.iter().map(|t| t.map(|i| i + base)));
    }
}

/// An empty mesh of `material` to paint into.
pub(crate) fn empty_mesh(material: Material) -> RenderMesh {
    RenderMesh {
        positions: Vec::new(),
        normals: Vec::new(),
        niche: Vec::new(),
        triangles: Vec::new(),
        material,
    }
}

/// Glyph rows, 5 columns each (bit 4 the leftmost), 7 rows top down: the
/// classic 5 × 7 dot-matrix capitals and digits, which read at a
/// distance as well as painted block letters do. Characters outside it
/// are drawn as spaces (`has_glyph` tells which).
fn glyph(ch: char) -> [u8; 7] {
    match ch.to_ascii_uppercase() {
        'A' => [0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'B' => [0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E],
        'C' => [0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E],
        'D' => [0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C],
        'E' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F],
        'F' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10],
        'G' => [0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F],
        'H' => [0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'I' => [0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E],
        'J' => [0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C],
        'K' => [0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11],
        'L' => [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F],
        'M' => [0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11],
        'N' => [0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11],
        'O' => [0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'P' => [0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10],
        'Q' => [0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D],
        'R' => [0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11],
        'S' => [0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E],
        'T' => [0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        'U' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'V' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04],
        'W' => [0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A],
        'X' => [0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11],
        'Y' => [0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04],
        'Z' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F],
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        '/' => [0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10],
        _ => [0; 7],
    }
}

/// Whether `ch` is drawn (a space is, as nothing).
#[cfg(test)]
fn has_glyph(ch: char) -> bool {
    ch == ' ' || glyph(ch) != [0; 7]
}

/// A glyph's advance in dots (five and a gap) and a line's height in dots
/// (seven and a gap).
const ADVANCE_DOTS: f32 = 6.0;
const LINE_DOTS: f32 = 8.0;

/// Strokes writing `lines` on a plate `width_m` × `height_m`, one stroke
/// per run of dots along a row. The lines share the height in the given
/// proportions (`weights`), each as large as its share and the width let
/// it be, centred; a margin of 4% all round.
pub(crate) fn lettering(
    lines: &[&str],
    weights: &[f32],
    width_m: f32,
    height_m: f32,
) -> Vec<Stroke> {
    let (w, h) = (0.92 * width_m, 0.92 * height_m);
    let total: f32 = weights.iter().sum();
    let mut strokes = Vec::new();
    let mut top = 0.5 * h;
    for (line, weight) in lines.iter().zip(weights) {
        let share = h * weight / total;
        let n = line.chars().count().max(1) as f32;
        let dot = (share / LINE_DOTS).min(w / (ADVANCE_DOTS * n - 1.0));
        let x_left = -0.5 * dot * (ADVANCE_DOTS * n - 1.0);
        let y_top = top - 0.5 * (share - dot * (LINE_DOTS - 1.0));
        for (i, ch) in line.chars().enumerate() {
            for (row, bits) in glyph(ch).iter().enumerate() {
                let y = y_top - (row as f32 + 0.5) * dot;
                let mut col = 0;
                while col < 5 {
                    if bits & (0x10 >> col) == 0 {
                        col += 1;
                        continue;
                    }
                    let start = col;
                    while col < 5 && bits & (0x10 >> col) != 0 {
                        col += 1;
                    }
                    let x0 = x_left + (i as f32 * ADVANCE_DOTS + start as f32) * dot;
                    let run = (col - start) as f32 * dot;
                    strokes.push((x0 + 0.5 * run, y, 0.5 * run, 0.5 * dot, 0.0));
                }
            }
        }
        top -= share;
    }
    strokes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reads strokes back into dots: the dot size is a stroke's height,
    /// the grid starts at the top-left stroke.
    fn dots(strokes: &[Stroke]) -> Vec<Vec<bool>> {
        let dot = 2.0 * strokes[0].3;
        let left = strokes.iter().map(|s| s.0 - s.2).fold(f32::MAX, f32::min);
        let top = strokes.iter().map(|s| s.1 + s.3).fold(f32::MIN, f32::max);
        let cols = strokes
            .iter()
            .map(|s| ((s.0 + s.2 - left) / dot).round() as usize)
            .max()
            .unwrap();
        let rows = strokes
            .iter()
            .map(|s| ((top - (s.1 - s.3)) / dot).round() as usize)
            .max()
            .unwrap();
        let mut grid = vec![vec![false; cols]; rows];
        for s in strokes {
            let row = ((top - s.1) / dot - 0.5).round() as usize;
            let c0 = ((s.0 - s.2 - left) / dot).round() as usize;
            let c1 = ((s.0 + s.2 - left) / dot).round() as usize;
            grid[row][c0..c1].fill(true);
        }
        grid
    }

    /// The text's dots as the font has them, for comparison, without the
    /// empty columns at either end (`dots` cannot see those).
    fn expected(text: &str) -> Vec<Vec<bool>> {
        let grid = font_dots(text);
        let lit = |c: usize| grid.iter().any(|row| row[c]);
        let first = (0..grid[0].len()).find(|&c| lit(c)).unwrap();
        let last = (0..grid[0].len()).rev().find(|&c| lit(c)).unwrap();
        grid.iter().map(|row| row[first..=last].to_vec()).collect()
    }

    fn font_dots(text: &str) -> Vec<Vec<bool>> {
        let n = text.chars().count();
        (0..7)
            .map(|row| {
                (0..6 * n - 1)
                    .map(|col| {
                        let (i, c) = (col / 6, col % 6);
                        let ch = text.chars().nth(i).unwrap();
                        c < 5 && glyph(ch)[row] & (0x10 >> c) != 0
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_name_written_on_a_board_reads_back_letter_for_letter() {
        let strokes = lettering(&["BRAGE"], &[1.0], 3.0, 0.5);
        assert_eq!(dots(&strokes), expected("BRAGE"));
        // Inside the board's margin.
        for s in &strokes {
            assert!(
                (s.0).abs() + s.2 <= 0.46 * 3.0 + 1e-5 && (s.1).abs() + s.3 <= 0.46 * 0.5 + 1e-5
            );
        }
    }

    #[test]
    fn a_long_name_shrinks_to_the_width_and_two_lines_share_the_height() {
        let name = "NORDKAPP SUPPORTER";
        let strokes = lettering(&[name, "IMO 9604418"], &[0.6, 0.4], 4.0, 0.6);
        let (first, second): (Vec<Stroke>, Vec<Stroke>) = strokes
            .iter()
            .partition(|s| s.1 > 0.6 * 0.5 - 0.6 * 0.92 * 0.6);
        assert_eq!(dots(&first), expected(name));
        assert_eq!(dots(&second), expected("IMO 9604418"));
        let widest = strokes.iter().map(|s| s.0.abs() + s.2).fold(0.0, f32::max);
        assert!(widest <= 0.46 * 4.0 + 1e-5, "{widest}");
        // The name's dots are limited by the width, smaller than its share.
        assert!(2.0 * first[0].3 < 0.92 * 0.6 * 0.6 / LINE_DOTS);
    }

    /// A box's corners as the vessel crate's `box_mesh` orders them.
    fn box_corners(c: Vec3, axes: [Vec3; 3], h: Vec3) -> Vec<Vec3> {
        (0..8)
            .map(|i| {
                let s = |bit: usize| if i & bit != 0 { 1.0 } else { -1.0 };
                c + axes[0] * (h.x * s(1)) + axes[1] * (h.y * s(2)) + axes[2] * (h.z * s(4))
            })
            .collect()
    }

    #[test]
    fn the_plate_of_a_starboard_board_reads_toward_the_bow() {
        // A box facing +z (starboard, the vessel's x forward), as the
        // vessel crate lays it: axes [x, y, z].
        let p = Plate::of_box(&box_corners(
            Vec3::new(5.0, 1.0, 4.0),
            [Vec3::X, Vec3::Y, Vec3::Z],
            Vec3::new(1.5, 0.25, 0.004),
        ));
        assert!(p.right.abs_diff_eq(Vec3::X, 1e-6), "{:?}", p.right);
        assert!(p.up.abs_diff_eq(Vec3::Y, 1e-6));
        assert!((p.width_m - 3.0).abs() < 1e-5 && (p.height_m - 0.5).abs() < 1e-5);
        // On the transom (facing −x): for someone astern looking forward,
        // starboard (+z) is on the right.
        let p = Plate::of_box(&box_corners(
            Vec3::new(-10.0, 1.0, 0.0),
            [Vec3::Z, Vec3::Y, Vec3::NEG_X],
            Vec3::new(1.0, 0.25, 0.004),
        ));
        assert!(p.right.abs_diff_eq(Vec3::Z, 1e-6), "{:?}", p.right);
    }

    #[test]
    fn every_shipped_name_and_number_has_its_glyphs() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/vessels");
        let mut seen = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                let v = roview_vessel::Vessel::load(&path).unwrap();
                for ch in v
                    .description
                    .hull_name
                    .chars()
                    .chain(v.description.imo.chars())
                {
                    assert!(has_glyph(ch), "{}: no glyph for {ch:?}", path.display());
                }
                seen += 1;
            }
        }
        assert!(seen >= 3);
    }
}
