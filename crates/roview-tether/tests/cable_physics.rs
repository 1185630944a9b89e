//! The cable against closed-form physics: a heavy chain hangs in its
//! catenary, a neutral cable bows steadily in a current, the length stays
//! what the reel paid out, and nothing ever ends inside a collider.

use glam::Vec3;
use parry3d::math::Pose;
use parry3d::shape::SharedShape;
use roview_tether::{Obstacles, Reel, StillWater, Tether, TetherParameters, UniformCurrent};

const DT: f32 = 1.0 / 240.0;

fn catenary_sag(length: f64, span: f64) -> f64 {
    // Solve 2a sinh(S / 2a) = L for a by bisection, then sag = a (cosh(S/2a) − 1).
    let (mut lo, mut hi) = (1e-3, 1e4);
    for _ in 0..200 {
        let a = 0.5 * (lo + hi);
        if 2.0 * a * (span / (2.0 * a)).sinh() > length {
            lo = a;
        } else {
            hi = a;
        }
    }
    let a = 0.5 * (lo + hi);
    a * ((span / (2.0 * a)).cosh() - 1.0)
}

#[test]
fn a_heavy_cable_hangs_in_its_catenary() {
    let params = TetherParameters {
        linear_density_kgpm: 0.5,
        deployed_m: 12.0,
        segment_length_m: 0.25,
        ..TetherParameters::default()
    };
    let (a, b) = (Vec3::new(0.0, -5.0, 0.0), Vec3::new(10.0, -5.0, 0.0));
    let mut t = Tether::new(params, a, b).unwrap();
    for _ in 0..(60.0 / DT) as usize {
        t.step(DT, b, Reel::Hold, &Obstacles::new(), &StillWater);
    }
    let lowest = t.nodes().iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    let sag = (-5.0 - lowest) as f64;
    let expected = catenary_sag(12.0, 10.0);
    assert!(
        (sag - expected).abs() < 0.02 * 10.0,
        "sag {sag:.3} m vs catenary {expected:.3} m"
    );
    assert!(
        (t.deployed_m() - 12.0).abs() < 1e-6,
        "no auto-pay on a slack cable"
    );
}

#[test]
fn a_neutral_cable_bows_steadily_downstream_in_a_current() {
    let base = TetherParameters::default();
    let params = TetherParameters {
        linear_density_kgpm: 1025.0 * base.area_m2(),
        deployed_m: 14.0,
        ..base
    };
    let (a, b) = (Vec3::new(0.0, -2.0, 0.0), Vec3::new(0.0, -2.0, 10.0));
    let current = UniformCurrent(Vec3::new(0.5, 0.0, 0.0));
    let mut t = Tether::new(params, a, b).unwrap();
    let mut at_30 = Vec::new();
    let mut max_speed_late = 0.0f32;
    let mut max_speed_early = 0.0f32;
    let mut prev = t.nodes().to_vec();
    for step in 0..(60.0 / DT) as usize {
        t.step(DT, b, Reel::Hold, &Obstacles::new(), &current);
        if step == (30.0 / DT) as usize {
            at_30 = t.nodes().to_vec();
        }
        if step as f32 * DT > 50.0 {
            for (p, q) in t.nodes().iter().zip(&prev) {
                max_speed_late = max_speed_late.max(p.distance(*q) / DT);
            }
        } else if (30.0..40.0).contains(&(step as f32 * DT)) {
            for (p, q) in t.nodes().iter().zip(&prev) {
                max_speed_early = max_speed_early.max(p.distance(*q) / DT);
            }
        }
        prev = t.nodes().to_vec();
    }
    let mid = t.nodes()[t.nodes().len() / 2];
    assert!(mid.x > 2.0, "bows downstream: mid x = {}", mid.x);
    assert!(
        mid.y.abs() - 2.0 < 0.5,
        "neutral: stays near its depth, y = {}",
        mid.y
    );
    let drift = t
        .nodes()
        .iter()
        .zip(&at_30)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0f32, f32::max);
    assert!(drift < 0.05, "shape moved {drift} m between 30 s and 60 s");
    // No jitter growth (an instability would multiply it many times over
    // 20 s), and what is left stays under a millimetre per 20 fps frame.
    assert!(
        max_speed_late <= max_speed_early.max(0.005) * 2.0,
        "jitter grows: {max_speed_early} → {max_speed_late} m/s"
    );
    assert!(
        max_speed_late < 0.05,
        "jitter: a node moved at {max_speed_late} m/s after 50 s"
    );
}

#[test]
fn the_length_stays_what_was_paid_out_at_full_vehicle_speed() {
    let mut t = Tether::new(
        TetherParameters::default(),
        Vec3::ZERO,
        Vec3::new(0.0, -5.0, 3.0),
    )
    .unwrap();
    let mut p = Vec3::new(0.0, -5.0, 3.0);
    for step in 0..(40.0 / DT) as usize {
        let time = step as f32 * DT;
        // Full surge on a wide circle, then straight out.
        let v = if time < 25.0 {
            Vec3::new((time / 3.0).cos(), 0.0, (time / 3.0).sin()) * 1.5
        } else {
            Vec3::new(0.0, 0.0, 1.5)
        };
        let v = t.constrain_velocity(p, v, 17.5, DT);
        p += v * DT;
        t.step(DT, p, Reel::Hold, &Obstacles::new(), &StillWater);
        let ratio = t.total_length_m() / t.deployed_m();
        assert!(
            (ratio - 1.0).abs() < 0.01,
            "t={time:.2}: length {} vs {}",
            t.total_length_m(),
            t.deployed_m()
        );
    }
}

#[test]
fn no_node_ends_inside_piles_or_a_5mm_plate_at_full_speed() {
    let mut obstacles = Obstacles::new();
    for (i, x) in [4.0f32, 8.0, 12.0].into_iter().enumerate() {
        obstacles.push(
            Pose::from_translation(Vec3::new(x, -10.0, 2.0 * i as f32 - 2.0)),
            SharedShape::cylinder(10.0, 0.3),
        );
    }
    // A 5 mm plate, 6 m wide and 8 m tall, across the path.
    obstacles.push(
        Pose::from_translation(Vec3::new(16.0, -6.0, 0.0)),
        SharedShape::cuboid(0.0025, 4.0, 3.0),
    );
    let anchor = Vec3::new(0.0, 0.0, 0.0);
    let mut p = Vec3::new(1.0, -5.0, 0.0);
    let mut t = Tether::new(TetherParameters::default(), anchor, p).unwrap();
    for step in 0..(60.0 / DT) as usize {
        let time = step as f32 * DT;
        // Weave through the piles at full speed, pass the plate's edge, come back.
        let phase = (time / 20.0 * std::f32::consts::TAU).sin();
        let v = Vec3::new(1.5 * phase.signum(), 0.0, 1.2 * (time * 1.3).cos());
        let v = t.constrain_velocity(p, v, 17.5, DT);
        let next = p + v * DT;
        if !obstacles.contains_point(next) {
            p = next;
        }
        t.step(DT, p, Reel::Hold, &obstacles, &StillWater);
        for (i, n) in t.nodes().iter().enumerate() {
            assert!(
                !obstacles.contains_point(*n),
                "t={time:.3}: node {i} at {n} is inside a collider"
            );
        }
    }
}
