//! What a frame can skip before the GPU sees it: the view frustum's planes,
//! and the marine snow's cells that lie outside it. A software rasteriser
//! shades every vertex it is handed, on one thread, before any pixel, and
//! clips only afterwards: the snow's specks in the box behind the camera
//! were most of the snow's cost on llvmpipe, whatever the frame's size.

use glam::{Mat4, Vec3, Vec4};

/// The marine snow's box round the camera is cut into this many cells a
/// side; each cell holds its share of the specks (`snow.wgsl` lays speck
/// `i` in cell `i / per_cell`), so a frame draws only the cells in view.
pub(crate) const SNOW_CELLS_PER_AXIS: u32 = 4;

/// The six clip planes of `view_proj` (clip depth in [0, w]) as unit
/// normals pointing inward and offsets: a point `p` is inside when
/// `n · p + d ≥ 0` for every plane (Gribb & Hartmann 2001, from the
/// matrix's rows).
pub(crate) fn frustum_planes(view_proj: Mat4) -> [Vec4; 6] {
    let r = |i| view_proj.row(i);
    [
        r(3) + r(0),
        r(3) - r(0),
        r(3) + r(1),
        r(3) - r(1),
        r(2),
        r(3) - r(2),
    ]
    .map(|p| p / p.truncate().length().max(1e-12))
}

/// Whether some part of the sphere at `centre` of `radius` can lie inside
/// the frustum (conservative: a sphere past a corner may be kept).
pub(crate) fn sphere_in_frustum(planes: &[Vec4; 6], centre: Vec3, radius: f32) -> bool {
    planes
        .iter()
        .all(|q| q.truncate().dot(centre) + q.w >= -radius)
}

/// Where the snow's box lies this frame and how far a drawn speck reaches
/// beyond its centre.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SnowBox {
    pub camera_m: Vec3,
    /// The current's drift so far, m (the specks' pattern moves with it).
    pub drift_m: Vec3,
    /// Half the box's side, m.
    pub half_m: f32,
    /// The largest radius a speck is drawn at, m (its disc, its circle of
    /// confusion or its pixel floor, whichever is largest).
    pub reach_m: f32,
}

/// The instance runs of the snow's cells that can show from `view_proj`,
/// `per_cell` specks a cell, neighbouring runs merged. The specks repeat
/// with the box's period and are wrapped into the box centred on the
/// camera, so a cell of the pattern can straddle the box's faces: each
/// axis then gives two pieces, and the cell is drawn if any piece can show.
/// Cells wholly farther than the box's half-size are skipped too: the
/// specks have faded out there (`snow.wgsl`, `fade`).
pub(crate) fn visible_snow(
    view_proj: Mat4,
    field: SnowBox,
    per_cell: u32,
) -> Vec<std::ops::Range<u32>> {
    let planes = frustum_planes(view_proj);
    let h = field.half_m;
    let n = SNOW_CELLS_PER_AXIS;
    let side = 2.0 * h / n as f32;
    let mut runs: Vec<std::ops::Range<u32>> = Vec::new();
    for cell in 0..n * n * n {
        let index = [cell % n, (cell / n) % n, cell / (n * n)];
        // The cell's low corner relative to the camera, wrapped into
        // [−h, h) as each speck is.
        let low = Vec3::from_array(index.map(|i| i as f32 * side)) + field.drift_m - field.camera_m;
        let low = low - 2.0 * h * ((low + h) / (2.0 * h)).floor();
        // Per axis: the piece inside the box, and the piece wrapped to the
        // far side when the cell runs past +h.
        let pieces = |a: usize| -> [Option<(f32, f32)>; 2] {
            let (lo, hi) = (low[a], low[a] + side);
            if hi <= h {
                [Some((lo, hi)), None]
            } else {
                [Some((lo, h)), Some((-h, hi - 2.0 * h))]
            }
        };
        let (px, py, pz) = (pieces(0), pieces(1), pieces(2));
        let shows = px.iter().flatten().any(|&(x0, x1)| {
            py.iter().flatten().any(|&(y0, y1)| {
                pz.iter().flatten().any(|&(z0, z1)| {
                    let lo = Vec3::new(x0, y0, z0);
                    let hi = Vec3::new(x1, y1, z1);
                    let nearest = Vec3::ZERO.clamp(lo, hi).length();
                    let centre = field.camera_m + 0.5 * (lo + hi);
                    let radius = 0.5 * (hi - lo).length() + field.reach_m;
                    nearest <= h + field.reach_m && sphere_in_frustum(&planes, centre, radius)
                })
            })
        });
        if !shows {
            continue;
        }
        let first = cell * per_cell;
        match runs.last_mut() {
            Some(run) if run.end == first => run.end = first + per_cell,
            _ => runs.push(first..first + per_cell),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view_proj(eye: Vec3, forward: Vec3) -> Mat4 {
        glam::camera::rh::proj::directx::perspective(60f32.to_radians(), 16.0 / 9.0, 0.05, 100.0)
            * glam::camera::rh::view::look_to_mat4(eye, forward.normalize(), Vec3::Y)
    }

    /// A deterministic spread of points in [0, 1)³ (a Halton sequence).
    fn halton(i: u32, base: u32) -> f32 {
        let (mut f, mut r, mut k) = (1.0, 0.0, i + 1);
        while k > 0 {
            f /= base as f32;
            r += f * (k % base) as f32;
            k /= base;
        }
        r
    }

    #[test]
    fn every_speck_in_view_lies_in_a_drawn_cell_and_most_cells_are_skipped() {
        let per_cell = 10;
        let n = SNOW_CELLS_PER_AXIS;
        let field = SnowBox {
            camera_m: Vec3::new(3.3, -4.1, 7.9),
            drift_m: Vec3::new(0.61, 0.0, -1.37),
            half_m: 2.5,
            reach_m: 0.02,
        };
        let h = field.half_m;
        let mut skipped_share = Vec::new();
        for forward in [
            Vec3::NEG_Z,
            Vec3::new(0.7, -0.3, 0.2),
            Vec3::new(-0.2, 0.9, 0.3),
        ] {
            let m = view_proj(field.camera_m, forward);
            let runs = visible_snow(m, field, per_cell);
            let drawn = |i: u32| runs.iter().any(|r| r.contains(&i));
            // Specks placed as the shader places them: a point of its cell,
            // moved by the drift and wrapped round the camera.
            for cell in 0..n * n * n {
                let index = Vec3::new(
                    (cell % n) as f32,
                    ((cell / n) % n) as f32,
                    (cell / (n * n)) as f32,
                );
                for k in 0..200 {
                    let jitter = Vec3::new(halton(k, 2), halton(k, 3), halton(k, 5));
                    let pattern = (index + jitter) / n as f32 * 2.0 * h + field.drift_m;
                    let rel = pattern - field.camera_m;
                    let rel = rel - 2.0 * h * ((rel + h) / (2.0 * h)).floor();
                    let clip = m * (field.camera_m + rel).extend(1.0);
                    let ndc = clip.truncate() / clip.w;
                    let on_screen = clip.w > 0.0
                        && ndc.x.abs() <= 1.0
                        && ndc.y.abs() <= 1.0
                        && (0.0..=1.0).contains(&ndc.z);
                    if on_screen && rel.length() < h {
                        assert!(
                            drawn(cell * per_cell),
                            "a speck at {rel:?} in view, its cell {cell} skipped (forward {forward:?})"
                        );
                    }
                }
            }
            let count: u32 = runs.iter().map(|r| r.end - r.start).sum();
            skipped_share.push(1.0 - count as f32 / (n * n * n * per_cell) as f32);
        }
        // A 60° view sees well under half the box round the camera.
        assert!(
            skipped_share.iter().all(|s| *s > 0.4),
            "skipped shares {skipped_share:?}"
        );
    }
}
