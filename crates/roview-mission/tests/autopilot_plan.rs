//! The autopilot's plan, without flying it: every stand-off is a pose the
//! capture rule accepts with room for the vehicle, the tour visits each
//! point once, strict scoring in murky water brings the stand-offs in, and
//! the route grid goes round a wall rather than through it.

use glam::Vec3;
use parry3d::math::Pose;
use parry3d::shape::SharedShape;
use roview_mission::nav_grid::{NavGrid, segment_clear, smooth};
use roview_mission::{
    Autopilot, AutopilotParameters, CameraView, MissionParams, Occluder, Occluders, SurveyWater,
    assess,
};
use roview_vessel::{Harbour, VesselLibrary};

fn tug() -> Harbour {
    let library = VesselLibrary::discover();
    Harbour::new(
        library
            .build("harbour-tug")
            .expect("listed")
            .expect("shipped"),
    )
}

fn plan(harbour: &Harbour, occluders: &Occluders, visibility_m: f32, strict: bool) -> Autopilot {
    Autopilot::plan(
        harbour,
        occluders,
        &MissionParams::default(),
        SurveyWater {
            visibility_m,
            strict,
        },
        AutopilotParameters::default(),
        harbour.deployment_point_m,
    )
}

#[test]
fn every_stand_off_is_capturable_with_room_for_the_vehicle() {
    let harbour = tug();
    let occluders = Occluders::from_harbour(&harbour);
    let pilot = plan(&harbour, &occluders, 35.0, false);
    let p = AutopilotParameters::default();
    let params = MissionParams::default();
    let stand_offs = pilot.stand_offs();
    assert_eq!(stand_offs.len(), harbour.vessel.points.len());
    for s in &stand_offs {
        let point = &harbour.vessel.points[s.point];
        let camera = CameraView {
            position: s.origin_m + s.forward * p.eye_ahead_m,
            forward: s.forward * s.tilt_rad.cos() + Vec3::Y * s.tilt_rad.sin(),
            up: Vec3::Y,
            fov_y_deg: p.fov_y_deg,
            aspect: p.aspect,
        };
        assert!((camera.position - s.eye_m).length() < 1e-4);
        let framing = assess(point, &camera, &occluders, &params)
            .unwrap_or_else(|r| panic!("{}: {r:?}", point.name));
        assert!(framing.quality > 0.3, "{}: {framing:?}", point.name);
        assert!(occluders.clearance_m(s.origin_m, 1.0) >= p.body_clearance_m);
        assert!(s.tilt_rad.abs() <= p.tilt_limit_rad + 1e-6);
        assert!(s.origin_m.y <= p.ceiling_y_m + 1e-4, "{}", point.name);
        // It looks at the point's face, not its back.
        assert!((point.position_m - s.eye_m).dot(point.normal) < 0.0);
    }
    let mut order = pilot.order().to_vec();
    order.sort_unstable();
    assert_eq!(order, (0..harbour.vessel.points.len()).collect::<Vec<_>>());
}

#[test]
fn strict_scoring_in_murky_water_stands_closer() {
    let harbour = tug();
    let occluders = Occluders::from_harbour(&harbour);
    let clear = plan(&harbour, &occluders, 35.0, true).stand_offs();
    let murky = plan(&harbour, &occluders, 5.0, true).stand_offs();
    let lenient = plan(&harbour, &occluders, 5.0, false).stand_offs();
    // 55% contrast in 5 m water: r = −ln 0.55 · 5 / 4.6 = 0.65 m.
    let limit = -(0.55f32.ln()) * 5.0 / 4.6;
    let mut closer = 0;
    for ((c, m), l) in clear.iter().zip(&murky).zip(&lenient) {
        assert!(m.distance_m <= limit + 1e-3 || m.distance_m <= c.distance_m);
        if m.distance_m + 0.05 < c.distance_m {
            closer += 1;
        }
        // Without strict scoring the water does not move the plan.
        assert_eq!(l.distance_m, c.distance_m);
    }
    assert!(closer >= 3, "{clear:?} vs {murky:?}");
}

#[test]
fn the_route_grid_goes_round_a_wall() {
    // A wall 6 m wide and 4 m high between two points 6 m apart.
    let wall = (
        Occluder::Structure,
        Pose::from_translation(Vec3::new(0.0, 0.0, 0.0)),
        SharedShape::cuboid(0.25, 2.0, 3.0),
    );
    let occluders = Occluders::new(vec![wall]);
    let (a, b) = (Vec3::new(-3.0, 0.0, 0.0), Vec3::new(3.0, 0.0, 0.0));
    assert!(!segment_clear(&occluders, a, b, 0.5));
    let grid = NavGrid::build(
        &occluders,
        Vec3::new(-5.0, -1.0, -6.0),
        Vec3::new(5.0, 1.0, 6.0),
        0.5,
        0.5,
    );
    let world = &occluders;
    let reach = |p: Vec3| move |c: Vec3| segment_clear(world, p, c, 0.5);
    let from = grid.nearest_free(a, reach(a)).unwrap();
    let to = grid.nearest_free(b, reach(b)).unwrap();
    let cells = grid.path(from, to).expect("a way round");
    assert!(cells.iter().all(|&c| grid.is_free(c)));
    let mut points = vec![a];
    points.extend(cells.iter().map(|&c| grid.centre(c)));
    points.push(b);
    let legs = smooth(&occluders, &points, 0.5);
    assert!(legs.len() >= 3 && legs.len() < points.len(), "{legs:?}");
    for w in legs.windows(2) {
        assert!(segment_clear(&occluders, w[0], w[1], 0.5), "{w:?}");
    }
    // Round the end of the wall: the path passes beyond |z| = 3 m.
    assert!(legs.iter().any(|p| p.z.abs() > 3.0));
    // The Dijkstra field agrees with A*'s path length within a cell.
    let field = grid.distances_from(from);
    let length: f32 = cells
        .windows(2)
        .map(|w| grid.centre(w[0]).distance(grid.centre(w[1])))
        .sum();
    assert!(
        (field[to] - length).abs() < 1e-3,
        "{} vs {length}",
        field[to]
    );
}
