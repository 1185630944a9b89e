//! The sea surface's geometry and uniform: the swell's components for
//! the GPU (phases reduced on the CPU), the rest grid the surface pass
//! displaces, cut into patches so a frame draws only those in view, and
//! the boxes of structure above the water that Snell's window shows.

use glam::Vec3;

use crate::culling::{frustum_planes, sphere_in_frustum};
use crate::renderer::{
    MAX_WAVES, RIPPLE_SLOPE, SURFACE_HALF_EXTENT_M, SURFACE_SPACING_M, WINDOW_BOXES, WavesUniform,
};
use crate::resources::GpuMesh;
use crate::scene::{Material, RenderScene};

/// The swell's components for the GPU, phases reduced to φ − ω t mod 2π
/// in f64 so long runs keep their precision in f32, and the surface grid's
/// origin snapped to its spacing round the camera (so the grid does not
/// swim as the camera moves); the ripples; and the boxes of structure
/// standing above the water nearest the camera, for Snell's window.
pub(crate) fn waves_uniform(scene: &RenderScene, meshes: &[&GpuMesh]) -> WavesUniform {
    let snap = |v: f32| (v / SURFACE_SPACING_M).round() * SURFACE_SPACING_M;
    let mut u = WavesUniform {
        info: [
            0.0,
            scene.sea_level_y,
            snap(scene.camera.position.x),
            snap(scene.camera.position.z),
        ],
        shape: [[0.0; 4]; MAX_WAVES],
        direction: [[0.0; 4]; MAX_WAVES],
        ripple: [
            if scene.swell.waves.is_empty() {
                0.0
            } else {
                RIPPLE_SLOPE
            },
            0.0,
            0.0,
            0.0,
        ],
        // Empty: min above max.
        box_min: [[1.0, 1.0, 1.0, 0.0]; WINDOW_BOXES],
        box_max: [[-1.0, -1.0, -1.0, 0.0]; WINDOW_BOXES],
    };
    let waves = &scene.swell.waves;
    u.info[0] = waves.len().min(MAX_WAVES) as f32;
    for (i, w) in waves.iter().take(MAX_WAVES).enumerate() {
        let phase =
            (w.phase_rad - w.angular_frequency() * scene.time_s).rem_euclid(std::f64::consts::TAU);
        u.shape[i] = [
            w.amplitude_m as f32,
            w.wavenumber() as f32,
            w.steepness as f32,
            phase as f32,
        ];
        let d = glam::DVec2::from(w.direction_xz).normalize_or_zero();
        u.direction[i] = [d.x as f32, d.y as f32, 0.0, 0.0];
    }
    let sea = scene.sea_level_y;
    let eye = scene.camera.position;
    let mut standing: Vec<(f32, Vec3, Vec3, f32)> = meshes
        .iter()
        .filter(|m| m.material.shades_daylight() && m.max.y > sea && m.min.y < sea + 1.0)
        .map(|m| {
            let lo = Vec3::new(m.min.x, sea, m.min.z);
            let near = eye.clamp(lo, m.max);
            let albedo = match m.material {
                Material::Concrete => 0.4,
                Material::WhitePaint => 0.75,
                _ => 0.05,
            };
            (near.distance(eye), lo, m.max, albedo)
        })
        .collect();
    standing.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (i, (_, lo, hi, albedo)) in standing.into_iter().take(WINDOW_BOXES).enumerate() {
        u.box_min[i] = [lo.x, lo.y, lo.z, albedo];
        u.box_max[i] = [hi.x, hi.y, hi.z, 0.0];
    }
    u
}

/// Cells per side of one culling patch of the surface grid.
const SURFACE_PATCH_CELLS: u32 = 10;

/// One square patch of the surface grid: its run of indices and its rest
/// footprint's bounding circle (relative to the grid's origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GridPatch {
    pub first: u32,
    pub count: u32,
    pub centre: glam::Vec2,
    pub radius: f32,
}

/// Rest positions of the surface grid relative to its origin (which the
/// waves uniform carries): 0.5 m apart under the camera, where the
/// triangles stay within a millimetre of the analytic surface, widening
/// quadratically to 2 m at the 40 m edge, where the water hides the
/// difference. Half the vertices of a uniform grid. The indices run patch
/// by patch (`SURFACE_PATCH_CELLS` square), so a frame draws only the
/// patches in view: most of the grid lies behind the camera or past the
/// far plane, and the vertex work and triangle setup of the sea surface
/// were most of its cost on llvmpipe.
pub(crate) fn surface_grid() -> (Vec<[f32; 2]>, Vec<u32>, Vec<GridPatch>) {
    let n = (SURFACE_HALF_EXTENT_M / SURFACE_SPACING_M / 2.0) as i32;
    let k = n as f32;
    let at = |i: i32| {
        let u = i as f32;
        SURFACE_SPACING_M * u * (1.0 + (u / k).powi(2))
    };
    let side = (2 * n + 1) as u32;
    let mut vertices = Vec::with_capacity((side * side) as usize);
    for j in -n..=n {
        for i in -n..=n {
            vertices.push([at(i), at(j)]);
        }
    }
    let cells = side - 1;
    let mut indices = Vec::with_capacity((cells * cells * 6) as usize);
    let mut patches = Vec::new();
    for pj in (0..cells).step_by(SURFACE_PATCH_CELLS as usize) {
        for pi in (0..cells).step_by(SURFACE_PATCH_CELLS as usize) {
            let first = indices.len() as u32;
            let (i1, j1) = (
                (pi + SURFACE_PATCH_CELLS).min(cells),
                (pj + SURFACE_PATCH_CELLS).min(cells),
            );
            for j in pj..j1 {
                for i in pi..i1 {
                    let a = j * side + i;
                    indices.extend_from_slice(&[a, a + side, a + 1, a + 1, a + side, a + side + 1]);
                }
            }
            let lo = glam::Vec2::from(vertices[(pj * side + pi) as usize]);
            let hi = glam::Vec2::from(vertices[(j1 * side + i1) as usize]);
            patches.push(GridPatch {
                first,
                count: indices.len() as u32 - first,
                centre: 0.5 * (lo + hi),
                radius: 0.5 * lo.distance(hi),
            });
        }
    }
    (vertices, indices, patches)
}

/// The index runs of the surface patches that can show from `view_proj`
/// (depth 0..1), with the grid's origin at `origin_xz` and the swell able
/// to move a point by up to `swell_m`; neighbouring runs merged.
fn visible_surface(
    patches: &[GridPatch],
    view_proj: glam::Mat4,
    (origin_xz, sea_level_y): (glam::Vec2, f32),
    swell_m: f32,
) -> Vec<std::ops::Range<u32>> {
    let planes = frustum_planes(view_proj);
    let mut runs: Vec<std::ops::Range<u32>> = Vec::new();
    for p in patches {
        let c = (origin_xz + p.centre).extend(0.0);
        let centre = Vec3::new(c.x, sea_level_y, c.y);
        if !sphere_in_frustum(&planes, centre, p.radius + swell_m) {
            continue;
        }
        match runs.last_mut() {
            Some(run) if run.end == p.first => run.end = p.first + p.count,
            _ => runs.push(p.first..p.first + p.count),
        }
    }
    runs
}

/// The sea surface's grid: vertices, indices and the patches it is cut
/// into for culling.
pub(crate) type SurfaceGrid = (wgpu::Buffer, wgpu::Buffer, Vec<GridPatch>);

/// The sea surface's patches in view, from the grid's snapped origin
/// (`waves.info`).
pub(crate) fn draw_surface(
    pass: &mut wgpu::RenderPass<'_>,
    (vertices, indices, patches): &SurfaceGrid,
    scene: &RenderScene,
    waves: &WavesUniform,
    view_proj: glam::Mat4,
) {
    pass.set_vertex_buffer(0, vertices.slice(..));
    pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
    // How far the swell can move a grid point (Gerstner: A vertically,
    // Q·A sideways), and half a metre to spare.
    let swell_m = scene
        .swell
        .waves
        .iter()
        .take(MAX_WAVES)
        .map(|w| (w.amplitude_m * (1.0 + w.steepness.abs())) as f32)
        .sum::<f32>()
        + 0.5;
    let origin = (
        glam::Vec2::new(waves.info[2], waves.info[3]),
        scene.sea_level_y,
    );
    for run in visible_surface(patches, view_proj, origin, swell_m) {
        pass.draw_indexed(run, 0, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::renderer::Renderer;

    #[test]
    fn the_surface_draws_the_patches_in_view_and_skips_those_behind() {
        let (vertices, indices, patches) = surface_grid();
        let total: u32 = patches.iter().map(|p| p.count).sum();
        assert_eq!(
            total as usize,
            indices.len(),
            "the patches cover the grid once"
        );
        let mut s = RenderScene::open_water(15.0);
        s.camera.position = Vec3::new(0.0, -3.0, 0.0);
        s.camera.forward = Vec3::NEG_Z;
        let view_proj = glam::Mat4::from_cols_array_2d(&Renderer::uniform(&s, 960, 540).view_proj);
        let runs = visible_surface(&patches, view_proj, (glam::Vec2::ZERO, 0.0), 0.5);
        let drawn = |x: f32, z: f32| {
            // The index of the grid vertex nearest (x, z) lies in a drawn run.
            let v = vertices
                .iter()
                .enumerate()
                .min_by(|a, b| {
                    let d = |p: &[f32; 2]| (p[0] - x).powi(2) + (p[1] - z).powi(2);
                    d(a.1).total_cmp(&d(b.1))
                })
                .map(|(i, _)| i as u32)
                .unwrap();
            runs.iter()
                .any(|r| indices[r.start as usize..r.end as usize].contains(&v))
        };
        assert!(drawn(0.0, -1.0) && drawn(3.0, -10.0), "overhead and ahead");
        assert!(
            !drawn(0.0, 30.0) && !drawn(-30.0, 25.0),
            "behind the camera"
        );
        let count: u32 = runs.iter().map(|r| r.end - r.start).sum();
        assert!(count < total / 2, "{count} of {total} indices drawn");
    }
}
