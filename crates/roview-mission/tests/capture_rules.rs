//! The mission's formulas on hand-computed cases, and each capture rule
//! rejecting what it should: out of range, outside the inset margin,
//! behind the camera, occluded by another part of the vessel or by the
//! hull's far side; and accepting a fitting seen on its own plate.

use glam::Vec3;
use parry3d::math::Pose;
use parry3d::shape::SharedShape;
use roview_mission::{
    CameraView, CaptureConditions, Grade, Mission, MissionParams, Occluder, Occluders, Rejection,
    assess, capture_score, image_quality, quality, rating,
};
use roview_vessel::{Category, Harbour, InspectionPoint, Vessel, VesselLibrary};

#[test]
fn the_formulas_on_hand_computed_cases() {
    assert_eq!(quality(1.0, 1.0), 1.0);
    assert!((quality(0.5, 0.25) - 0.4).abs() < 1e-6);
    assert_eq!(capture_score(100, 1.0), 150);
    assert_eq!(capture_score(100, 0.999), 149, "the floor, not rounding");
    assert_eq!(capture_score(100, 0.0), 100);
    assert_eq!(capture_score(20, 0.5), 45);
    assert_eq!(rating(10, 10, 1500, 1500), 1.0);
    // 0.6 · 5/10 + 0.4 · 600/1500 = 0.3 + 0.16.
    assert!((rating(5, 10, 600, 1500) - 0.46).abs() < 1e-12);
    assert_eq!(rating(0, 0, 0, 0), 0.0);
    for (r, g) in [
        (1.0, Grade::S),
        (0.90, Grade::S),
        (0.8999, Grade::A),
        (0.80, Grade::A),
        (0.7999, Grade::B),
        (0.65, Grade::B),
        (0.6499, Grade::C),
        (0.50, Grade::C),
        (0.4999, Grade::D),
        (0.0, Grade::D),
    ] {
        assert_eq!(Grade::of(r), g, "rating {r}");
    }
}

/// A 10 m × 4 m hull plate facing +z at z = 0, an anode on it (part 0), a
/// rudder (part 1) that can be put in front of it.
fn plate_world(rudder: bool) -> (Occluders, InspectionPoint) {
    let mut shapes = vec![
        (
            Occluder::Hull,
            Pose::from_translation(Vec3::new(0.0, 0.0, -0.5)),
            SharedShape::cuboid(5.0, 2.0, 0.5),
        ),
        (
            Occluder::Part(0),
            Pose::from_translation(Vec3::new(0.0, 0.0, 0.05)),
            SharedShape::cuboid(0.2, 0.1, 0.05),
        ),
    ];
    if rudder {
        shapes.push((
            Occluder::Part(1),
            Pose::from_translation(Vec3::new(0.0, 0.0, 0.8)),
            SharedShape::cuboid(0.4, 0.6, 0.05),
        ));
    }
    let anode = InspectionPoint {
        name: "anode".into(),
        category: Category::Anode,
        position_m: Vec3::new(0.0, 0.0, 0.05),
        normal: Vec3::Z,
        capture_radius_m: 5.0,
        base_points: 100,
        part: Some(0),
    };
    (Occluders::new(shapes), anode)
}

/// Clear water, still, lamps on, lenient scoring.
fn clear() -> CaptureConditions {
    CaptureConditions {
        visibility_m: 35.0,
        velocity_mps: Vec3::ZERO,
        yaw_rate_rad_s: 0.0,
        lamps_on: true,
        target_depth_m: 3.0,
        image_height_px: 540.0,
        strict: false,
    }
}

fn looking_at(eye: Vec3, target: Vec3) -> CameraView {
    CameraView {
        position: eye,
        forward: target - eye,
        up: Vec3::Y,
        fov_y_deg: 60.0,
        aspect: 16.0 / 9.0,
    }
}

#[test]
fn a_fitting_seen_on_its_own_plate_is_captured_and_well_framed() {
    let (world, anode) = plate_world(false);
    let params = MissionParams::default();
    // Range 0.6 × 5 = 3 m; close at 0.75 m. From 0.5 m head-on: c = 1, 1.
    let f = assess(
        &anode,
        &looking_at(Vec3::new(0.0, 0.0, 0.55), anode.position_m),
        &world,
        &params,
    )
    .expect("capturable");
    assert!((f.c_centre - 1.0).abs() < 1e-4 && f.c_proximity == 1.0);
    // At a grazing angle the ray skims the plate it sits on: still seen.
    let eye = Vec3::new(2.0, 0.0, 0.3);
    let f = assess(&anode, &looking_at(eye, anode.position_m), &world, &params)
        .expect("the plate it sits on does not occlude");
    // Halfway between close (0.75 m) and the range (3 m) is c = 0.5.
    let d = eye.distance(anode.position_m);
    assert!((f.c_proximity - (3.0 - d) / 2.25).abs() < 1e-5);
    // A plating point lies on the plate itself: the allowance is what
    // keeps the plate from hiding it.
    let plating = InspectionPoint {
        name: "weld seam".into(),
        category: Category::Hull,
        position_m: Vec3::new(1.0, 0.5, 0.0),
        part: None,
        ..anode.clone()
    };
    let camera = looking_at(Vec3::new(2.5, 0.5, 0.4), plating.position_m);
    assert!(assess(&plating, &camera, &world, &params).is_ok());
    let strict = MissionParams {
        plate_allowance_m: 0.0,
        ..params
    };
    assert_eq!(
        assess(&plating, &camera, &world, &strict),
        Err(Rejection::Occluded { by: Occluder::Hull })
    );
}

#[test]
fn each_rule_rejects_what_it_should() {
    let params = MissionParams::default();
    let (world, anode) = plate_world(false);
    let at = anode.position_m;
    match assess(
        &anode,
        &looking_at(Vec3::new(0.0, 0.0, 3.2), at),
        &world,
        &params,
    ) {
        Err(Rejection::OutOfRange {
            distance_m,
            range_m,
        }) => {
            assert!((range_m - 3.0).abs() < 1e-5 && distance_m > range_m)
        }
        other => panic!("3.15 m away: {other:?}"),
    }
    let mut away = looking_at(Vec3::new(0.0, 0.0, 1.0), at);
    away.forward = Vec3::Z;
    assert_eq!(
        assess(&anode, &away, &world, &params),
        Err(Rejection::BehindCamera)
    );
    // Turned so the anode sits at 95% of the half-width: inside the frame,
    // outside the 10% inset margin.
    let eye = Vec3::new(0.0, 0.0, 1.0);
    let half_w = (30f32.to_radians()).tan() * 16.0 / 9.0;
    let mut edge = looking_at(eye, at);
    let yaw = (0.95 * half_w).atan();
    edge.forward = glam::Quat::from_rotation_y(-yaw) * (at - eye);
    assert_eq!(
        assess(&anode, &edge, &world, &params),
        Err(Rejection::OutsideMargin)
    );
    // A rudder in front of the anode occludes it.
    let (with_rudder, _) = plate_world(true);
    assert_eq!(
        assess(
            &anode,
            &looking_at(Vec3::new(0.0, 0.0, 1.5), at),
            &with_rudder,
            &params
        ),
        Err(Rejection::Occluded {
            by: Occluder::Part(1)
        })
    );
    // From behind the hull, the plating itself is in the way.
    assert_eq!(
        assess(
            &anode,
            &looking_at(Vec3::new(0.0, 0.0, -1.5), at),
            &world,
            &params
        ),
        Err(Rejection::Occluded { by: Occluder::Hull })
    );
}

#[test]
fn every_shipped_point_is_captured_from_its_stand_off_and_the_mission_ends() {
    let params = MissionParams::default();
    let library = VesselLibrary::discover();
    assert_eq!(library.names().len(), 3, "the three shipped vessels");
    for name in library.names() {
        let vessel: Vessel = library
            .build(&name)
            .expect("listed")
            .expect("a shipped vessel");
        let harbour = Harbour::new(vessel);
        let world = Occluders::from_harbour(&harbour);
        let points = harbour.vessel.points.clone();
        let mut mission = Mission::new(points.clone(), params, 0.0);
        for (i, p) in points.iter().enumerate() {
            let range = p.capture_radius_m * params.capture_range_factor;
            let eye = p.position_m + p.normal * (0.5 * range);
            let camera = looking_at(eye, p.position_m);
            let new = mission.capture(&camera, &world, &clear(), i as f64);
            assert!(
                new.iter().any(|c| c.point == i)
                    || mission
                        .results(i as f64)
                        .captures
                        .iter()
                        .any(|c| c.point == i),
                "{name}: {} not captured from its stand-off: {:?}",
                p.name,
                assess(p, &camera, &world, &params)
            );
        }
        assert!(mission.is_over(), "{name}: all captured ends the mission");
        let r = mission.results(points.len() as f64);
        assert_eq!((r.captured, r.total), (points.len(), points.len()));
        // Everything captured from half the range: at least 0.6 + 0.4 · the
        // base share, a B or better.
        assert!(
            r.score <= r.score_max && r.grade <= Grade::B,
            "{name}: {r:?}"
        );
        // A second shutter press scores nothing more.
        let again = mission.capture(
            &looking_at(
                points[0].position_m + points[0].normal,
                points[0].position_m,
            ),
            &world,
            &clear(),
            99.0,
        );
        assert!(again.is_empty());
    }
}

#[test]
fn the_image_report_follows_the_water_the_motion_and_the_light() {
    let (_, anode) = plate_world(false);
    let at = anode.position_m;
    let camera = looking_at(at + Vec3::Z * 2.0, at);
    let still = clear();
    // 2 m in 35 m water: e^(−4.6 · 2 / 35) = 0.769.
    let q = image_quality(&anode, &camera, &still);
    assert!((q.contrast - (-4.6f32 * 2.0 / 35.0).exp()).abs() < 1e-5);
    assert_eq!(q.contrast_term, 1.0);
    assert_eq!(q.motion_blur_px, 0.0);
    assert_eq!(q.score, q.contrast_term * q.blur_term * q.lighting_term);
    // In 5 m water the same range keeps e^(−1.84) = 0.159 of the contrast:
    // (0.159 − 0.05) / 0.45 = 0.24 of the term.
    let murky = CaptureConditions {
        visibility_m: 5.0,
        ..still
    };
    let q5 = image_quality(&anode, &camera, &murky);
    assert!((q5.contrast_term - ((-1.84f32).exp() - 0.05) / 0.45).abs() < 1e-4);
    // Closer in the murk restores it: at 0.5 m, e^(−0.46) = 0.63.
    let near = looking_at(at + Vec3::Z * 0.5, at);
    assert_eq!(image_quality(&anode, &near, &murky).contrast_term, 1.0);
    // Sliding sideways at 0.5 m/s, 2 m off: 0.25 rad/s × 1/50 s × 467.7 px
    // (540 px over a 60° field) = 2.34 px of blur.
    let sliding = CaptureConditions {
        velocity_mps: Vec3::X * 0.5,
        ..still
    };
    let qs = image_quality(&anode, &camera, &sliding);
    let focal = 270.0 / 30f32.to_radians().tan();
    assert!((qs.motion_blur_px - 0.25 * focal / 50.0).abs() < 1e-3);
    assert!((qs.blur_term - (1.0 - (qs.motion_blur_px - 1.0) / 4.0)).abs() < 1e-5);
    // Moving straight at the target blurs nothing; yawing does.
    let closing = CaptureConditions {
        velocity_mps: -Vec3::Z * 0.5,
        ..still
    };
    assert!(image_quality(&anode, &camera, &closing).motion_blur_px < 1e-4);
    let turning = CaptureConditions {
        yaw_rate_rad_s: 0.3,
        ..still
    };
    assert!(image_quality(&anode, &camera, &turning).blur_term < 1.0);
    // Lamps off, 12 m down in murk: little light reaches it.
    let dark = CaptureConditions {
        lamps_on: false,
        target_depth_m: 12.0,
        visibility_m: 5.0,
        ..still
    };
    assert!(image_quality(&anode, &camera, &dark).lighting_term < 0.1);
}

#[test]
fn strict_scoring_weights_the_image_report_in() {
    let (world, anode) = plate_world(false);
    let camera = looking_at(anode.position_m + Vec3::Z * 2.0, anode.position_m);
    let murky = CaptureConditions {
        visibility_m: 5.0,
        ..clear()
    };
    let lenient = Mission::new(vec![anode.clone()], MissionParams::default(), 0.0)
        .capture_once(&camera, &world, &murky);
    let strict = Mission::new(vec![anode.clone()], MissionParams::default(), 0.0).capture_once(
        &camera,
        &world,
        &CaptureConditions {
            strict: true,
            ..murky
        },
    );
    assert_eq!(
        lenient.score,
        capture_score(100, lenient.framing.quality),
        "lenient ignores the image"
    );
    assert_eq!(
        strict.score,
        capture_score(100, strict.framing.quality * strict.image.score)
    );
    assert!(
        strict.score < lenient.score,
        "murk at 2 m costs points when strict"
    );
}

trait CaptureOnce {
    fn capture_once(
        self,
        camera: &CameraView,
        world: &Occluders,
        conditions: &CaptureConditions,
    ) -> roview_mission::CaptureRecord;
}

impl CaptureOnce for Mission {
    fn capture_once(
        mut self,
        camera: &CameraView,
        world: &Occluders,
        conditions: &CaptureConditions,
    ) -> roview_mission::CaptureRecord {
        self.capture(camera, world, conditions, 1.0)
            .pop()
            .expect("a capture")
    }
}
