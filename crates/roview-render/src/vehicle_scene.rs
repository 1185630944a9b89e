//! Render meshes of the vehicle and its umbilical, from plain poses and
//! points (the binary reads them off the sim; this crate never does).

use std::sync::Arc;

use glam::{Quat, Vec3};

use crate::scene::{Material, RenderMesh};

/// The vehicle's outline, body frame (Fossen: x forward, y starboard,
/// z down), m: a BlueROV2-sized frame (457 × 338 × 254 mm, Blue Robotics
/// 2019) of black HDPE with the yellow buoyancy block on top and the four
/// horizontal thrusters at its corners.
const FRAME_HALF_M: Vec3 = Vec3::new(0.228, 0.169, 0.08);
const FRAME_CENTRE_M: Vec3 = Vec3::new(0.0, 0.0, 0.045);
const FLOAT_HALF_M: Vec3 = Vec3::new(0.2, 0.15, 0.047);
const FLOAT_CENTRE_M: Vec3 = Vec3::new(0.0, 0.0, -0.08);
const THRUSTER_HALF_M: Vec3 = Vec3::new(0.05, 0.05, 0.045);

/// Drawn radius of the umbilical, m. The BlueROV2 tether is 7.6 mm across
/// (Blue Robotics, Fathom); drawn at 12 mm so it still reads as a line a
/// pixel or two wide at 5 m on a 960 px stream, as pilots see it on a
/// monitor.
pub const UMBILICAL_DRAWN_RADIUS_M: f32 = 0.006;

/// The vehicle's meshes at `position` (world, m) turned by
/// `world_from_body` (body axes in Fossen's convention to world).
pub fn vehicle_meshes(position: Vec3, world_from_body: Quat) -> Vec<Arc<RenderMesh>> {
    let place = |centre: Vec3, half: Vec3, material| {
        Arc::new(oriented_box(
            position + world_from_body * centre,
            half,
            world_from_body,
            material,
        ))
    };
    let mut out = vec![
        place(FRAME_CENTRE_M, FRAME_HALF_M, Material::Frame),
        place(FLOAT_CENTRE_M, FLOAT_HALF_M, Material::Buoyancy),
    ];
    // The pods stay behind the frame's front face, clear of the camera
    // and the side lamps mounted just ahead of it.
    for (x, y) in [(1.0f32, 1.0f32), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        let centre = Vec3::new(
            x * (FRAME_HALF_M.x - THRUSTER_HALF_M.x - 0.02),
            y * (FRAME_HALF_M.y + THRUSTER_HALF_M.y),
            FRAME_CENTRE_M.z,
        );
        out.push(place(centre, THRUSTER_HALF_M, Material::Frame));
    }
    out
}

/// A box of half-extents `half` (in its own axes) at `centre`, turned by
/// `rotation`, as a closed render mesh with outward normals.
pub fn oriented_box(centre: Vec3, half: Vec3, rotation: Quat, material: Material) -> RenderMesh {
    let mut positions = Vec::with_capacity(24);
    let mut normals = Vec::with_capacity(24);
    let mut triangles = Vec::with_capacity(12);
    let faces: [(Vec3, Vec3, Vec3); 6] = [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y, Vec3::X),
    ];
    for (n, u, v) in faces {
        let base = positions.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            positions.push(centre + rotation * ((n + u * su + v * sv) * half));
            normals.push(rotation * n);
        }
        // Counter-clockwise seen from outside when u × v = n.
        if u.cross(v).dot(n) > 0.0 {
            triangles.push([base, base + 1, base + 2]);
            triangles.push([base, base + 2, base + 3]);
        } else {
            triangles.push([base, base + 2, base + 1]);
            triangles.push([base, base + 3, base + 2]);
        }
    }
    RenderMesh {
        niche: vec![0.0; positions.len()],
        positions,
        normals,
        triangles,
        material,
    }
}

/// Sides of the umbilical's tube.
const TUBE_SIDES: u32 = 6;

/// The umbilical as a tube of `radius_m` through `points` (world, m; the
/// tether's nodes from the quay to the vehicle), with frames carried along
/// by parallel transport so the tube does not twist. `None` for fewer
/// than two distinct points.
pub fn umbilical_mesh(points: &[Vec3], radius_m: f32) -> Option<Arc<RenderMesh>> {
    let points: Vec<Vec3> = points.iter().fold(Vec::new(), |mut kept, p| {
        if kept.last().is_none_or(|q: &Vec3| q.distance(*p) > 1e-4) {
            kept.push(*p);
        }
        kept
    });
    if points.len() < 2 {
        return None;
    }
    let tangent = |i: usize| {
        let a = points[i.saturating_sub(1)];
        let b = points[(i + 1).min(points.len() - 1)];
        (b - a).normalize_or_zero()
    };
    let t0 = tangent(0);
    let mut side = t0.any_orthonormal_vector();
    let mut positions = Vec::with_capacity(points.len() * TUBE_SIDES as usize);
    let mut normals = Vec::with_capacity(positions.capacity());
    for (i, p) in points.iter().enumerate() {
        let t = tangent(i);
        // Parallel transport: remove the new tangent's share and renormalise.
        side = (side - t * side.dot(t)).normalize_or(t.any_orthonormal_vector());
        let up = t.cross(side);
        for k in 0..TUBE_SIDES {
            let a = k as f32 / TUBE_SIDES as f32 * std::f32::consts::TAU;
            let n = side * a.cos() + up * a.sin();
            positions.push(*p + n * radius_m);
            normals.push(n);
        }
    }
    let mut triangles = Vec::new();
    for i in 0..points.len() as u32 - 1 {
        for k in 0..TUBE_SIDES {
            let a = i * TUBE_SIDES + k;
            let b = i * TUBE_SIDES + (k + 1) % TUBE_SIDES;
            let (c, d) = (a + TUBE_SIDES, b + TUBE_SIDES);
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    Some(Arc::new(RenderMesh {
        niche: vec![0.0; positions.len()],
        positions,
        normals,
        triangles,
        material: Material::Buoyancy,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vehicle_is_where_and_how_big_it_is_said_to_be() {
        let world_from_body =
            roview_ocean::frames::world_from_body_rotation(0.0, 0.0, 0.7).as_quat();
        let at = Vec3::new(3.0, -4.0, 2.0);
        let meshes = vehicle_meshes(at, world_from_body);
        let (lo, hi) = meshes.iter().flat_map(|m| m.positions.iter()).fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let centre = 0.5 * (lo + hi);
        assert!(centre.distance(at) < 0.1, "centre {centre} vs {at}");
        // Frame, float and thrusters: about 0.25 m tall whatever the yaw,
        // the yellow float on top.
        let height = hi.y - lo.y;
        assert!((0.2..0.3).contains(&height), "height {height}");
        let float_y = meshes[1]
            .positions
            .iter()
            .map(|p| p.y)
            .fold(f32::MIN, f32::max);
        assert!((float_y - hi.y).abs() < 1e-5, "the float is the top");
    }

    #[test]
    fn the_umbilical_tube_has_its_radius_all_along() {
        let points: Vec<Vec3> = (0..20)
            .map(|i| Vec3::new(i as f32 * 0.5, -(i as f32 * 0.3).sin(), 0.1 * i as f32))
            .collect();
        let tube = umbilical_mesh(&points, 0.01).expect("a tube");
        assert_eq!(tube.positions.len(), 20 * TUBE_SIDES as usize);
        for (i, p) in points.iter().enumerate() {
            for k in 0..TUBE_SIDES as usize {
                let v = tube.positions[i * TUBE_SIDES as usize + k];
                assert!(((v - *p).length() - 0.01).abs() < 1e-5);
            }
        }
        assert!(umbilical_mesh(&points[..1], 0.01).is_none());
    }
}
