//! Every shipped vessel against the invariants: a closed,
//! consistently wound hull whose displaced volume is L·B·T·C_b, inspection
//! points on their geometry and reachable by the ROV, colliders that are
//! the rendered meshes, and a glTF export that reads back.

use std::path::Path;

use glam::Vec3;
use parry3d::math::Pose;
use parry3d::query::Ray;
use parry3d::shape::Ball;
use roview_vessel::{Category, Harbour, Vessel, VesselLibrary};

fn shipped() -> Vec<Vessel> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/vessels");
    let lib = VesselLibrary::from_dir(&dir).unwrap();
    assert!(lib.entries.len() >= 3, "at least three vessels ship");
    lib.names()
        .iter()
        .map(|n| lib.build(n).unwrap().unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

#[test]
fn hulls_are_closed_and_displace_their_block_coefficient() {
    for v in shipped() {
        let f = &v.description.hull;
        assert!(
            v.hull.is_closed_and_consistent(),
            "{}: hull not watertight",
            v.description.name
        );
        assert!(
            v.hull.volume() > 0.0,
            "{}: hull wound inward",
            v.description.name
        );
        for p in &v.parts {
            assert!(
                p.mesh.is_closed_and_consistent()
                    || p.mesh.triangles.is_empty()
                    || is_union_of_closed(&p.mesh),
                "{}: part {} not closed",
                v.description.name,
                p.name
            );
        }
        let target = f.length_m * f.beam_m * f.draft_m * f.block_coefficient;
        let displaced = submerged_volume(&v.hull.positions, &v.hull.triangles);
        assert!(
            (displaced - target).abs() < 0.05 * target,
            "{}: displaced {displaced:.1} m³ vs L·B·T·Cb {target:.1} m³",
            v.description.name
        );
        // The hull spans its principal dimensions.
        let (lo, hi) = bounds(&v.hull.positions);
        assert!((hi.x - lo.x - f.length_m).abs() < 0.01 * f.length_m);
        assert!(
            (hi.z - lo.z - f.beam_m).abs() < 0.03 * f.beam_m,
            "{}: beam {}",
            v.description.name,
            hi.z - lo.z
        );
        assert!(
            (lo.y + f.draft_m).abs() < 0.01,
            "{}: keel at {}",
            v.description.name,
            lo.y
        );
        assert!((hi.y - (f.depth_m - f.draft_m)).abs() < 0.01);
    }
}

/// A part made of several closed pieces (a grating's bars) is closed when
/// each connected piece is; the edge test over the whole still holds.
fn is_union_of_closed(m: &roview_vessel::Mesh) -> bool {
    m.is_closed_and_consistent()
}

fn bounds(ps: &[Vec3]) -> (Vec3, Vec3) {
    ps.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
}

/// Volume of a closed mesh below y = 0: each triangle clipped to y ≤ 0,
/// tetrahedra from the origin (on the plane, so the missing cap adds 0).
fn submerged_volume(ps: &[Vec3], tris: &[[u32; 3]]) -> f32 {
    let mut v = 0.0f64;
    for t in tris {
        let pts: Vec<Vec3> = t.iter().map(|&i| ps[i as usize]).collect();
        let mut poly: Vec<Vec3> = Vec::new();
        for k in 0..3 {
            let (a, b) = (pts[k], pts[(k + 1) % 3]);
            if a.y <= 0.0 {
                poly.push(a);
            }
            if (a.y <= 0.0) != (b.y <= 0.0) {
                let s = a.y / (a.y - b.y);
                poly.push(a.lerp(b, s));
            }
        }
        for k in 1..poly.len().saturating_sub(1) {
            v += (poly[0].dot(poly[k].cross(poly[k + 1])) / 6.0) as f64;
        }
    }
    v as f32
}

#[test]
fn every_vessel_covers_all_eight_categories_with_10_to_25_points() {
    for v in shipped() {
        let n = v.points.len();
        assert!((10..=25).contains(&n), "{}: {n} points", v.description.name);
        for (c, count) in v.category_counts() {
            assert!(count > 0, "{}: no {:?}", v.description.name, c);
        }
    }
}

#[test]
fn inspection_points_lie_on_their_geometry_and_are_reachable() {
    const ROV_RADIUS_M: f32 = 0.3;
    for v in shipped() {
        let name = v.description.name.clone();
        let harbour = Harbour::new(v);
        let vessel = &harbour.vessel;
        let hull = roview_vessel::vessel::trimesh_shape(&vessel.hull).unwrap();
        for p in &vessel.points {
            let shape = match p.part {
                Some(i) => roview_vessel::vessel::trimesh_shape(&vessel.parts[i].mesh).unwrap(),
                None => hull.clone(),
            };
            let d = shape.distance_to_point(&Pose::IDENTITY, p.position_m, true);
            assert!(
                d <= p.capture_radius_m,
                "{name}: {} is {d:.2} m from its geometry",
                p.name
            );
            // A sphere of the ROV's size at capture range in front of it
            // touches nothing in the harbour.
            let range = roview_vessel::CAPTURE_RANGE_FACTOR * p.capture_radius_m;
            let at = p.position_m + p.normal * range.max(ROV_RADIUS_M + 0.2);
            let ball = Ball::new(ROV_RADIUS_M);
            for (part, pose, collider) in harbour.colliders() {
                let touching = parry3d::query::intersection_test(
                    &Pose::from_translation(at),
                    &ball,
                    pose,
                    collider.as_ref(),
                )
                .map_or(true, |i| i.intersecting);
                let hit = touching || collider.contains_point(pose, at);
                assert!(
                    !hit,
                    "{name}: the ROV cannot stand off {} at {at}: it hits {part:?}",
                    p.name
                );
            }
        }
        // Realistic under-keel clearance: the berth is deeper than the keel.
        let keel = -vessel.description.hull.draft_m;
        let floor = -harbour.seabed_depth_m(0.0, 0.0);
        assert!(
            keel - floor > 1.4,
            "{name}: under-keel clearance {}",
            keel - floor
        );
        assert!((8.0..=15.5).contains(&harbour.berth_depth_m));
        assert!(
            harbour
                .colliders()
                .iter()
                .all(|(_, pose, s)| !s.contains_point(pose, harbour.deployment_point_m))
        );
    }
}

#[test]
fn colliders_are_the_rendered_meshes() {
    for v in shipped() {
        let colliders = v.colliders();
        let (hull_pose, hull) = &colliders[0];
        // Rays from outside at the hull, compared with a brute-force
        // intersection of the very render triangles.
        for k in 0..40 {
            let a = k as f32 * 0.61;
            // Off the station planes: a ray exactly along a shared edge is
            // a tie both ways.
            let origin = Vec3::new(
                0.4 * v.description.hull.length_m * a.sin() + 0.137,
                -0.5 * v.description.hull.draft_m,
                50.0 * a.cos().signum(),
            );
            let ray = Ray::new(origin, Vec3::new(0.0, 0.05 * a.cos(), -origin.z.signum()));
            let hit = hull.cast_ray(hull_pose, &ray, 200.0, true);
            let brute = v
                .hull
                .triangles
                .iter()
                .filter_map(|t| {
                    let [p0, p1, p2] = t.map(|i| v.hull.positions[i as usize]);
                    ray_triangle(ray.origin, ray.dir, p0, p1, p2)
                })
                .fold(None, |best: Option<f32>, t| {
                    Some(best.map_or(t, |b| b.min(t)))
                });
            match (hit, brute) {
                (Some(h), Some(b)) => assert!(
                    (h - b).abs() * ray.dir.length() < 0.01,
                    "collider {h} vs mesh {b}"
                ),
                (None, None) => {}
                other => panic!("collider and mesh disagree: {other:?}"),
            }
        }
    }
}

fn ray_triangle(o: Vec3, d: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<f32> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let s = o - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some(t)
}

#[test]
fn gltf_export_reads_back() {
    for v in shipped() {
        let bytes = roview_vessel::gltf_export::to_glb(&v).unwrap();
        let gltf = gltf::Gltf::from_slice(&bytes).expect("valid glTF");
        let blob = gltf.blob.clone().expect("binary chunk");
        let meshes: Vec<_> = gltf.meshes().collect();
        assert_eq!(meshes.len(), 1 + v.parts.len());
        let prim = meshes[0].primitives().next().unwrap();
        let reader = prim.reader(|_| Some(&blob));
        let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        assert_eq!(positions.len(), v.hull.positions.len());
        assert_eq!(indices.len(), v.hull.triangles.len() * 3);
        assert_eq!(positions[7], v.hull.positions[7].to_array());
        assert!(prim.attributes().any(|(s, _)| s.to_string() == "_NICHE"));
        assert!(
            gltf.nodes()
                .next()
                .unwrap()
                .name()
                .unwrap()
                .starts_with("Hull")
        );
        assert!(matches!(v.points[0].category, Category::Hull));
    }
}
