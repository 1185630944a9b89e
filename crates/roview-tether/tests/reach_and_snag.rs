//! Reach and snag as the paper describes them: a near-straight cable that
//! runs out auto-pays to the reel's capacity and then holds the vehicle at
//! a hard limit it can still slide along and back away from; a cable
//! wrapped round a pile grows the routed length by the pile's
//! circumference, snags, and clears when the vehicle backs out.

use glam::Vec3;
use parry3d::math::Pose;
use parry3d::shape::SharedShape;
use roview_tether::{Obstacles, Reel, StillWater, Tether, TetherParameters, TetherState};

const DT: f32 = 1.0 / 240.0;

/// Flies a kinematic vehicle with velocity `v(t)` through the reach limit.
fn fly(
    t: &mut Tether,
    p: &mut Vec3,
    seconds: f32,
    obstacles: &Obstacles,
    mut v: impl FnMut(f32, Vec3) -> Vec3,
    mut check: impl FnMut(&Tether, Vec3),
) {
    for step in 0..(seconds / DT) as usize {
        let wanted = v(step as f32 * DT, *p);
        let allowed = t.constrain_velocity(*p, wanted, 17.5, DT);
        *p += allowed * DT;
        t.step(DT, *p, Reel::Hold, obstacles, &StillWater);
        check(t, *p);
    }
}

#[test]
fn flying_away_auto_pays_to_capacity_then_holds_a_hard_limit() {
    let params = TetherParameters {
        capacity_m: 60.0,
        ..TetherParameters::default()
    };
    let anchor = Vec3::ZERO;
    let mut p = Vec3::new(0.0, -5.0, 5.0);
    let mut t = Tether::new(params, anchor, p).unwrap();
    let open = Obstacles::new();
    let slack_strain = t.strain();
    let mut saw_limit = false;
    let mut worst_excess = f32::NEG_INFINITY;
    fly(
        &mut t,
        &mut p,
        100.0,
        &open,
        |_, _| Vec3::new(0.0, 0.0, 1.5),
        |t, p| {
            saw_limit |= t.state() == TetherState::ReachLimit;
            worst_excess = worst_excess.max(anchor.distance(p) - t.deployed_m());
        },
    );
    assert!(saw_limit, "the limit was never reached");
    assert!(
        (t.deployed_m() - 60.0).abs() < 1e-3,
        "auto-pay to capacity: {}",
        t.deployed_m()
    );
    assert!(
        worst_excess < 0.05,
        "anchor–vehicle distance exceeded the line by {worst_excess} m"
    );
    assert_eq!(t.state(), TetherState::ReachLimit);
    assert_eq!(t.probes(), 1, "open water costs one probe");
    let taut_strain = t.strain();
    assert!(
        taut_strain > 0.2 && taut_strain > 10.0 * slack_strain.max(1e-3),
        "strain {slack_strain} → {taut_strain}"
    );

    // Sideways along the limit still works...
    let before = p;
    fly(
        &mut t,
        &mut p,
        3.0,
        &open,
        |_, _| Vec3::new(1.5, 0.0, 0.0),
        |t, p| {
            assert!(anchor.distance(p) - t.deployed_m() < 0.05);
        },
    );
    assert!(
        p.x - before.x > 3.0,
        "sideways motion blocked: {}",
        p.x - before.x
    );
    // ...and so does coming back, which slackens the cable.
    let before = anchor.distance(p);
    fly(
        &mut t,
        &mut p,
        4.0,
        &open,
        |_, _| Vec3::new(0.0, 0.0, -1.5),
        |_, _| {},
    );
    assert!(before - anchor.distance(p) > 4.0);
    fly(&mut t, &mut p, 4.0, &open, |_, _| Vec3::ZERO, |_, _| {});
    assert_eq!(t.state(), TetherState::Slack);
    assert!(t.strain() < 0.1, "slack strain {}", t.strain());
}

#[test]
fn circling_a_pile_snags_and_backing_out_clears_it() {
    let pile_radius = 0.5;
    let centre = Vec3::new(8.0, -8.0, 0.0);
    let mut obstacles = Obstacles::new();
    obstacles.push(
        Pose::from_translation(Vec3::new(8.0, -10.0, 0.0)),
        SharedShape::cylinder(10.0, pile_radius),
    );
    let params = TetherParameters {
        deployed_m: 25.0,
        ..TetherParameters::default()
    };
    let orbit = 2.5f32;
    let angle_at = |p: Vec3| (p.z - centre.z).atan2(p.x - centre.x);
    let mut p = centre + Vec3::new(-orbit, 0.0, 0.0);
    let mut t = Tether::new(params, Vec3::ZERO, p).unwrap();
    // Settle, then note the open-water route.
    fly(
        &mut t,
        &mut p,
        3.0,
        &obstacles,
        |_, _| Vec3::ZERO,
        |_, _| {},
    );
    let straight_route = t.required_m();
    assert_eq!(t.state(), TetherState::Slack);

    // One full orbit at 1 m/s, steering on the circle.
    let around = |dir: f32| {
        move |_: f32, p: Vec3| {
            let a = angle_at(p);
            let tangent = Vec3::new(-a.sin(), 0.0, a.cos()) * dir;
            let radial =
                Vec3::new(a.cos(), 0.0, a.sin()) * (orbit - (p - centre).with_y(0.0).length());
            tangent + radial
        }
    };
    let lap_s = std::f32::consts::TAU * orbit;
    fly(&mut t, &mut p, lap_s, &obstacles, around(1.0), |_, _| {});
    fly(
        &mut t,
        &mut p,
        2.0,
        &obstacles,
        |_, _| Vec3::ZERO,
        |_, _| {},
    );
    let one_wrap = t.required_m();
    assert_eq!(
        t.state(),
        TetherState::Snagged,
        "one lap round the pile is a snag"
    );
    assert!(one_wrap > straight_route * 1.15);
    fly(&mut t, &mut p, lap_s, &obstacles, around(1.0), |_, _| {});
    fly(
        &mut t,
        &mut p,
        2.0,
        &obstacles,
        |_, _| Vec3::ZERO,
        |_, _| {},
    );
    let two_wraps = t.required_m();
    let circumference = std::f32::consts::TAU * (pile_radius + 0.5 * t.parameters().diameter_m);
    let growth = two_wraps - one_wrap;
    assert!(
        (growth - circumference).abs() < 0.25 * circumference,
        "the second wrap added {growth:.2} m for a {circumference:.2} m circumference"
    );
    assert_eq!(t.state(), TetherState::Snagged);
    assert!(t.probes() > 1, "a wrapped cable spends more probes");
    // A snag cannot be paid through.
    let before = t.deployed_m();
    t.step(DT, p, Reel::PayOut, &obstacles, &StillWater);
    assert_eq!(t.deployed_m(), before);

    // Back out the way it came.
    fly(
        &mut t,
        &mut p,
        2.0 * lap_s,
        &obstacles,
        around(-1.0),
        |_, _| {},
    );
    fly(
        &mut t,
        &mut p,
        2.0,
        &obstacles,
        |_, _| Vec3::ZERO,
        |_, _| {},
    );
    assert_ne!(
        t.state(),
        TetherState::Snagged,
        "backing out must clear the snag"
    );
    assert!(
        (t.required_m() - straight_route).abs() < 0.5,
        "{} vs {straight_route}",
        t.required_m()
    );
}
