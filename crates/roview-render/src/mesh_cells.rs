//! A large mesh's triangles in cells of a grid, each cell's triangles
//! contiguous in the index buffer, and how a frame draws each cell: not
//! at all (outside the frustum), near (the full shading) or far (the far
//! surfaces' pipeline, `materials.wgsl`). A software rasteriser shades
//! every vertex it is handed and pays for every instruction of a pixel's
//! shader whatever branch it takes, so the two savings have to be made
//! before the draw: culling by cell, and a cheaper pipeline for what the
//! water leaves too faint to show detail.
//!
//! Far: under water, a surface's light reaches the camera attenuated by
//! e^(−c r) (the scene shader's `medium`). Past the range where the
//! clearest channel lets through under [`FAR_TRANSMITTANCE`], a pattern's
//! contrast in the picture is under that share of its own; the far
//! pipeline draws each material's large patterns and its fine ones at
//! their mean, and leaves out the lamps, whose light there has crossed
//! that range twice and spread over its square.

use std::ops::Range;

use glam::{Vec3, Vec4};
use roview_ocean::WaterOptics;

use crate::culling::sphere_in_frustum;

/// The side of a grid cell, m: fine enough that the far range (11 m in
/// 15 m water, 3.6 m in 5 m water) falls across cells, not beyond a
/// view's whole hull, coarse enough that a hull's cells merge into a few
/// dozen runs a frame.
pub(crate) const CELL_M: f32 = 3.0;

/// Meshes with fewer triangles are one cell: the vehicle, fittings and
/// lettering are small, and a cell a triangle would cost more draws than
/// it culls.
pub(crate) const CELLED_MIN_TRIANGLES: usize = 256;

/// The share of a surface's light, in the clearest channel, that the
/// water may let through to the camera where the far pipeline takes
/// over: 5%, three attenuation lengths (11 m in 15 m water, 3.6 m in
/// 5 m). Even a far material twice as bright as the near one changes a
/// pixel there by under one grey level (measured: the veil in front
/// outshines it twentyfold); `far_surfaces_match_the_near_ones` holds
/// the pictures to it.
pub const FAR_TRANSMITTANCE: f64 = 0.05;

/// The range beyond which a surface under `water` is drawn far, m:
/// ln(1/T) over the clearest channel's beam attenuation.
pub fn far_range_m(water: &WaterOptics) -> f32 {
    let clearest = water
        .attenuation_rgb
        .iter()
        .fold(f64::INFINITY, |a, &c| a.min(c))
        .max(1e-6);
    ((1.0 / FAR_TRANSMITTANCE).ln() / clearest) as f32
}

/// A grid cell's integer coordinates (x, y, z).
type CellKey = [i32; 3];

/// An axis-aligned box, world, m: (min, max).
pub(crate) type Bounds = (Vec3, Vec3);

/// How far a shadow's caster can lie from a lamp at `eye` and still
/// shadow something within `receivers`: no farther than the receiver it
/// shadows (it lies between the two), so the farthest corner.
pub(crate) fn caster_reach_m(eye: Vec3, (lo, hi): Bounds) -> f32 {
    let farthest = Vec3::select((eye - lo).abs().cmpgt((hi - eye).abs()), lo, hi);
    eye.distance(farthest)
}

/// One cell's triangles: their range in the index buffer and their
/// bounds, world, m.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct MeshCell {
    pub indices: Range<u32>,
    pub min: Vec3,
    pub max: Vec3,
}

/// Orders `triangles` cell by cell (by the cell of each one's centroid)
/// into an index list that starts at index `first` of the buffer, with
/// its cells; a mesh under [`CELLED_MIN_TRIANGLES`] is one cell. Corners
/// missing from `positions` count as the origin (bounds only).
pub(crate) fn cell_order(
    positions: &[Vec3],
    triangles: &[&[u32; 3]],
    first: u32,
    celled: bool,
) -> (Vec<u32>, Vec<MeshCell>) {
    let corner = |i: u32| positions.get(i as usize).copied().unwrap_or(Vec3::ZERO);
    let key = |t: &[u32; 3]| -> CellKey {
        let c = (corner(t[0]) + corner(t[1]) + corner(t[2])) / 3.0;
        let k = (c / CELL_M).floor();
        if celled {
            [k.x as i32, k.y as i32, k.z as i32]
        } else {
            [0; 3]
        }
    };
    let mut order: Vec<(CellKey, &[u32; 3])> = triangles.iter().map(|t| (key(t), *t)).collect();
    // Stable: each cell's triangles keep the mesh's order.
    order.sort_by_key(|(k, _)| *k);
    let mut indices = Vec::with_capacity(3 * order.len());
    let mut cells: Vec<MeshCell> = Vec::new();
    let mut last_key = None;
    for (k, t) in order {
        let at = first + indices.len() as u32;
        if last_key != Some(k) {
            cells.push(MeshCell {
                indices: at..at,
                min: Vec3::splat(f32::MAX),
                max: Vec3::splat(f32::MIN),
            });
            last_key = Some(k);
        }
        let cell = cells.last_mut().expect("pushed above");
        for &i in t {
            cell.min = cell.min.min(corner(i));
            cell.max = cell.max.max(corner(i));
        }
        indices.extend_from_slice(t);
        cell.indices.end = at + 3;
    }
    (indices, cells)
}

/// How a frame draws a cell it draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CellDraw {
    /// With the family's full shading.
    Near,
    /// With the far surfaces' pipeline.
    Far,
}

/// Far cells this frame: from `range_m` on, those wholly below `below_y`
/// (under every trough, so all their light crosses water).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FarCells {
    pub range_m: f32,
    pub below_y: f32,
}

/// What decides how one view (the camera's, a lamp's) draws each cell.
pub(crate) struct CellView {
    pub planes: [Vec4; 6],
    pub eye: Vec3,
    pub far: Option<FarCells>,
    /// Cells wholly farther from the eye are not drawn, m.
    pub reach_m: Option<f32>,
}

impl CellView {
    /// How the frame draws `cell`, if at all.
    pub fn draw(&self, cell: &MeshCell) -> Option<CellDraw> {
        let centre = 0.5 * (cell.min + cell.max);
        let radius = 0.5 * cell.min.distance(cell.max);
        if !sphere_in_frustum(&self.planes, centre, radius) {
            return None;
        }
        let nearest = self.eye.clamp(cell.min, cell.max).distance(self.eye);
        if self.reach_m.is_some_and(|r| nearest > r) {
            return None;
        }
        let far = self
            .far
            .is_some_and(|f| nearest >= f.range_m && cell.max.y < f.below_y);
        Some(if far { CellDraw::Far } else { CellDraw::Near })
    }

    /// The bounds of the cells of `cells` up to index `end` drawn near,
    /// grown by `bounds` (the receivers of the lamps' shadows: the far
    /// pipeline draws none).
    pub fn near_bounds(
        &self,
        cells: &[MeshCell],
        end: u32,
        bounds: Option<Bounds>,
    ) -> Option<Bounds> {
        cells
            .iter()
            .filter(|c| c.indices.end <= end && self.draw(c) == Some(CellDraw::Near))
            .fold(bounds, |b, c| {
                Some(b.map_or((c.min, c.max), |(lo, hi)| (lo.min(c.min), hi.max(c.max))))
            })
    }

    /// The runs of `cells` this frame draws up to index `end`, each with
    /// how: neighbouring cells drawn alike in one run.
    pub fn runs(&self, cells: &[MeshCell], end: u32) -> Vec<(Range<u32>, CellDraw)> {
        let mut runs: Vec<(Range<u32>, CellDraw)> = Vec::new();
        for cell in cells.iter().filter(|c| c.indices.end <= end) {
            let Some(how) = self.draw(cell) else {
                continue;
            };
            match runs.last_mut() {
                Some((run, last)) if *last == how && run.end == cell.indices.start => {
                    run.end = cell.indices.end;
                }
                _ => runs.push((cell.indices.clone(), how)),
            }
        }
        runs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Renderer;
    use crate::culling::frustum_planes;

    /// A strip of `n` × `n` unit squares in the plane z = 0 from the
    /// origin, two triangles each.
    fn sheet(n: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let row = n + 1;
        let positions = (0..row * row)
            .map(|i| Vec3::new((i % row) as f32, (i / row) as f32 - n as f32, 0.0))
            .collect();
        let mut triangles = Vec::new();
        for y in 0..n {
            for x in 0..n {
                let a = y * row + x;
                triangles.push([a, a + 1, a + row]);
                triangles.push([a + 1, a + row + 1, a + row]);
            }
        }
        (positions, triangles)
    }

    #[test]
    fn cells_hold_every_triangle_once_and_bound_them() {
        let (positions, triangles) = sheet(20);
        let refs: Vec<&[u32; 3]> = triangles.iter().collect();
        let (indices, cells) = cell_order(&positions, &refs, 30, true);
        assert_eq!(indices.len(), 3 * triangles.len());
        // 20 m square in 3 m cells: 7 × 7.
        assert_eq!(cells.len(), 49);
        assert_eq!(cells[0].indices.start, 30);
        assert_eq!(cells.last().unwrap().indices.end, 30 + indices.len() as u32);
        for w in cells.windows(2) {
            assert_eq!(w[0].indices.end, w[1].indices.start, "contiguous");
        }
        let mut seen: Vec<[u32; 3]> = indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
        seen.sort();
        let mut want = triangles.clone();
        want.sort();
        assert_eq!(seen, want, "the same triangles, each once");
        for cell in &cells {
            for t in indices[(cell.indices.start - 30) as usize..(cell.indices.end - 30) as usize]
                .chunks(3)
            {
                for &i in t {
                    let p = positions[i as usize];
                    assert!(p.cmpge(cell.min).all() && p.cmple(cell.max).all());
                }
            }
            assert!(cell.max.x - cell.min.x <= CELL_M + 1.0 + 1e-4, "{cell:?}");
        }
        let (_, one) = cell_order(&positions, &refs, 0, false);
        assert_eq!(one.len(), 1);
    }

    #[test]
    fn far_cells_are_wholly_past_the_range_and_under_the_water() {
        let (positions, triangles) = sheet(40);
        let refs: Vec<&[u32; 3]> = triangles.iter().collect();
        let (_, cells) = cell_order(&positions, &refs, 0, true);
        let eye = Vec3::new(20.0, -20.0, 8.0);
        let proj =
            glam::camera::rh::proj::directx::perspective(100f32.to_radians(), 1.0, 0.05, 200.0);
        let view = glam::camera::rh::view::look_to_mat4(eye, Vec3::NEG_Z, Vec3::Y);
        let far = FarCells {
            range_m: 15.0,
            below_y: -5.0,
        };
        let v = CellView {
            planes: frustum_planes(proj * view),
            eye,
            far: Some(far),
            reach_m: None,
        };
        let (mut near, mut far_n) = (0, 0);
        for cell in &cells {
            match v.draw(cell) {
                Some(CellDraw::Far) => {
                    far_n += 1;
                    // Every point of it past the range, and under the water.
                    for corner in [cell.min, cell.max, Vec3::new(cell.min.x, cell.max.y, 0.0)] {
                        assert!(corner.distance(eye) >= far.range_m, "{cell:?}");
                    }
                    assert!(cell.max.y < far.below_y);
                }
                Some(CellDraw::Near) => {
                    near += 1;
                    let nearest = eye.clamp(cell.min, cell.max).distance(eye);
                    assert!(
                        nearest < far.range_m || cell.max.y >= far.below_y,
                        "{cell:?}"
                    );
                }
                None => {}
            }
        }
        assert!(near > 0 && far_n > 0, "near {near}, far {far_n}");
        // Without a far range every drawn cell is near, and the runs
        // merge into fewer draws than cells.
        let all_near = CellView { far: None, ..v };
        let runs = all_near.runs(&cells, u32::MAX);
        assert!(runs.iter().all(|(_, how)| *how == CellDraw::Near));
        assert!(runs.len() < near + far_n, "{} runs", runs.len());
        // Within a reach, only the cells some point of which lies in it.
        let reach = CellView {
            reach_m: Some(10.0),
            ..all_near
        };
        let kept = cells.iter().filter(|c| reach.draw(c).is_some()).count();
        assert!(kept > 0 && kept < near + far_n, "{kept}");
        for cell in cells.iter().filter(|c| reach.draw(c).is_some()) {
            assert!(eye.clamp(cell.min, cell.max).distance(eye) <= 10.0);
        }
    }

    /// The supply vessel's side seen along its length from `eye`, in
    /// `visibility_m` water at `lof`, drawn as the product shows it with
    /// the far pipeline and again with every cell at full shading.
    fn far_and_full(eye: Vec3, visibility_m: f64, lof: u8) -> Option<(Vec<u8>, Vec<u8>, f64)> {
        use crate::harbour_meshes;
        use crate::scene::{Camera, Quality, RenderScene};
        let renderer = Renderer::new_headless().ok()?;
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/vessels/supply-vessel.toml"
        );
        let vessel =
            roview_vessel::Vessel::load(std::path::Path::new(path)).expect("shipped vessel");
        let mut s = RenderScene::open_water(visibility_m);
        s.meshes = harbour_meshes(&roview_vessel::Harbour::new(vessel));
        s.swell = roview_ocean::Ocean::new(roview_ocean::SeaPreset::Inspection).swell;
        s.fouling_lof = lof;
        s.quality = Quality::Medium;
        s.surface = true;
        s.snow = false;
        s.post = true;
        s.camera = Camera {
            position: eye,
            forward: Vec3::new(1.0, -0.05, -0.3),
            up: Vec3::Y,
            fov_y_deg: 60.0,
        };
        s.mount_lamp_rig(eye, s.camera.forward);
        let (w, h) = (256, 144);
        let far = renderer.render_display(&s, w, h).ok()?.rgba;
        // The share of the triangles in view the far pipeline drew.
        let share = {
            let res = renderer.res.lock().unwrap();
            let (iw, ih, _, _) = renderer.display_key(&s, w, h);
            let u = Renderer::uniform(&s, iw, ih);
            let view = CellView {
                planes: frustum_planes(glam::Mat4::from_cols_array_2d(&u.view_proj)),
                eye,
                far: crate::passes::far_cells(&s),
                reach_m: None,
            };
            let (mut far_n, mut all) = (0, 0);
            let far_family = |m: &crate::resources::GpuMesh| {
                crate::passes::FAR_FAMILIES.contains(&m.material.family())
            };
            for m in res.gpu_meshes().filter(|m| far_family(m)) {
                for (run, how) in view.runs(&m.cells, m.index_count) {
                    all += run.len();
                    far_n += if how == CellDraw::Far { run.len() } else { 0 };
                }
            }
            far_n as f64 / all.max(1) as f64
        };
        renderer.res.lock().unwrap().full_detail = true;
        let full = renderer.render_display(&s, w, h).ok()?.rgba;
        Some((far, full, share))
    }

    /// Per pixel the largest channel difference, 8-bit.
    fn differences(a: &[u8], b: &[u8]) -> Vec<u8> {
        a.chunks(4)
            .zip(b.chunks(4))
            .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0))
            .collect()
    }

    #[test]
    fn far_surfaces_match_the_near_ones() {
        // Along the hull from 4 m off its side in 15 m water (the far
        // range 11 m), and from 2.5 m off in 5 m water (3.6 m), clean,
        // fouled and at LoF 5: the far pipeline draws a good part of each
        // view, and the picture is the full shading's to a tenth of a
        // grey level on average and three at any pixel (measured: a mean
        // of 0.01, at most 1). Far from 20% transmission on, the picture
        // breaks the bound (4 levels at 5 m, LoF 3); from 50%, both.
        for (eye, visibility, lof) in [
            (Vec3::new(-12.0, -2.5, 13.0), 15.0, 0),
            (Vec3::new(-12.0, -2.5, 13.0), 15.0, 3),
            (Vec3::new(-12.0, -2.0, 11.5), 5.0, 3),
            (Vec3::new(-12.0, -2.0, 11.5), 5.0, 5),
        ] {
            let Some((far, full, share)) = far_and_full(eye, visibility, lof) else {
                eprintln!("no adapter: skipped");
                return;
            };
            let d = differences(&far, &full);
            let mean = d.iter().map(|&x| x as f64).sum::<f64>() / d.len() as f64;
            let max = d.iter().copied().max().unwrap_or(0);
            let case = format!(
                "V {visibility} m, LoF {lof}: {:.0}% of triangles far, mean {mean:.3}, max {max}",
                100.0 * share
            );
            assert!(share > 0.2, "the far pipeline drew little: {case}");
            assert!(mean < 0.1 && max <= 3, "{case}");
        }
    }

    #[test]
    fn the_far_range_is_where_the_clearest_channel_passes_the_threshold() {
        for visibility in [5.0, 15.0, 35.0] {
            let water = WaterOptics::from_visibility(visibility);
            let r = far_range_m(&water) as f64;
            let clearest = water
                .attenuation_rgb
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min);
            let passed = (-clearest * r).exp();
            assert!(
                (passed - FAR_TRANSMITTANCE).abs() < 1e-6,
                "V {visibility}: {passed}"
            );
            // Every channel lets through no more than the threshold.
            for c in water.attenuation_rgb {
                assert!((-c * r).exp() <= FAR_TRANSMITTANCE + 1e-9);
            }
        }
    }
}
