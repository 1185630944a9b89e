//! The assembled Fossen model, the thruster lag and the pilot law, checked
//! against closed-form results: the initial sink acceleration, the
//! drag-limited terminal speeds, the 63% point of the first-order lag, and
//! a released stick that never brakes.

use nalgebra::Vector6;
use roview_marine::{
    Actuator, HeaveMode, ModelInput, PilotLaw, PilotObservation, PilotParameters, Sticks,
    VehicleModel, VehicleParameters, YawMode, surface_fade,
};

/// Integrates the flat model from rest with constant thrust, RK4.
fn settle_flat(model: &VehicleModel, tau: Vector6<f64>, seconds: f64) -> Vector6<f64> {
    let dt = 0.005;
    let mut nu = Vector6::zeros();
    let f = |nu: &Vector6<f64>| model.acceleration_flat(&ModelInput::submerged(*nu, tau));
    for _ in 0..(seconds / dt) as usize {
        let k1 = f(&nu);
        let k2 = f(&(nu + k1 * (dt / 2.0)));
        let k3 = f(&(nu + k2 * (dt / 2.0)));
        let k4 = f(&(nu + k3 * dt));
        nu += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    nu
}

fn positive_root(a: f64, b: f64, c: f64) -> f64 {
    (-b + (b * b + 4.0 * a * c).sqrt()) / (2.0 * a)
}

#[test]
fn unpowered_vehicle_starts_sinking_at_net_weight_over_heave_mass() {
    let p = VehicleParameters::roview();
    let model = VehicleModel::new(p.clone());
    let a = model.acceleration_flat(&ModelInput::submerged(Vector6::zeros(), Vector6::zeros()));
    let expected = (p.weight_n - p.buoyancy_n) / (p.mass_kg + p.added_mass[2]);
    assert!((a[2] - expected).abs() < 1e-12, "{} vs {}", a[2], expected);
    // The paper's bias: W − B = 2% of W.
    assert!(((p.weight_n - p.buoyancy_n) / p.weight_n - 0.02).abs() < 1e-12);
}

#[test]
fn terminal_sink_rate_matches_weight_drag_balance() {
    let p = VehicleParameters::roview();
    let model = VehicleModel::new(p.clone());
    let nu = settle_flat(&model, Vector6::zeros(), 30.0);
    let net = p.weight_n - p.buoyancy_n;
    let w = positive_root(p.quadratic_damping[2], p.linear_damping[2], net);
    assert!((nu[2] - w).abs() < 0.01 * w, "sink {} vs {}", nu[2], w);
    assert!(w > 0.05 && w < 0.3, "gentle sink expected, {w} m/s");
}

#[test]
fn constant_surge_thrust_reaches_drag_limited_speed() {
    let p = VehicleParameters::roview();
    let model = VehicleModel::new(p.clone());
    let thrust = 46.9;
    let nu = settle_flat(&model, Vector6::new(thrust, 0.0, 0.0, 0.0, 0.0, 0.0), 30.0);
    let u = positive_root(p.quadratic_damping[0], p.linear_damping[0], thrust);
    assert!((nu[0] - u).abs() < 0.005 * u, "{} vs {}", nu[0], u);
}

#[test]
fn damping_only_dissipates_energy() {
    let mut p = VehicleParameters::roview();
    p.buoyancy_n = p.weight_n;
    p.r_bg_m = nalgebra::Vector3::zeros();
    let model = VehicleModel::new(p);
    let m = model.mass_matrix(1.0);
    let mut nu = Vector6::new(1.0, -0.6, 0.4, 0.2, -0.1, 0.5);
    let mut energy = 0.5 * nu.dot(&(m * nu));
    for _ in 0..2000 {
        nu += model.acceleration(&ModelInput::submerged(nu, Vector6::zeros())) * 0.001;
        let e = 0.5 * nu.dot(&(m * nu));
        assert!(e <= energy + 1e-9, "energy grew: {e} > {energy}");
        energy = e;
    }
}

#[test]
fn submerged_fraction_scales_buoyancy_and_drag() {
    let p = VehicleParameters::roview();
    let model = VehicleModel::new(p.clone());
    let mut input = ModelInput::submerged(Vector6::zeros(), Vector6::zeros());
    input.submerged_fraction = 0.0;
    // In air the vehicle falls under its dry weight: ẇ = g.
    let a = model.acceleration(&input);
    assert!((a[2] - p.weight_n / p.mass_kg).abs() < 1e-9);
    input.submerged_fraction = 0.5;
    let a_half = model.acceleration(&input);
    assert!(a_half[2] > 0.0 && a_half[2] < a[2]);
}

#[test]
fn actuator_reaches_63_percent_in_one_time_constant() {
    let p = VehicleParameters::roview();
    for dt in [1.0 / 240.0, 1.0 / 60.0, 0.05] {
        let mut act = Actuator::new(&p);
        let cmd = Vector6::new(50.0, 0.0, 0.0, 0.0, 0.0, 10.0);
        let steps = (p.actuator_time_constant_s / dt).round() as usize;
        let mut tau = Vector6::zeros();
        for _ in 0..steps {
            tau = act.step(&cmd, dt);
        }
        let t = steps as f64 * dt;
        let expected = 1.0 - (-t / p.actuator_time_constant_s).exp();
        assert!((tau[0] / 50.0 - expected).abs() < 1e-9);
        assert!(
            (tau[0] / 50.0 - 0.632).abs() < 0.03,
            "dt {dt}: {}",
            tau[0] / 50.0
        );
    }
}

#[test]
fn actuator_saturates_per_axis_and_is_stable_for_long_steps() {
    let p = VehicleParameters::roview();
    let mut act = Actuator::new(&p);
    let sat = act.saturate(&Vector6::new(500.0, -500.0, 500.0, 0.0, 0.0, -500.0));
    assert_eq!(sat[0], 80.0);
    assert_eq!(sat[1], -80.0);
    assert_eq!(sat[2], 100.0);
    assert_eq!(sat[5], -20.0);
    assert!(
        (act.saturate(&Vector6::new(-500.0, 0.0, 0.0, 0.0, 0.0, 0.0))[0] + 80.0 / 1.3).abs()
            < 1e-12
    );
    // A step 10× the time constant lands on the target without overshoot.
    let tau = act.step(&Vector6::new(60.0, 0.0, 0.0, 0.0, 0.0, 0.0), 1.5);
    assert!(tau[0] <= 60.0 && tau[0] > 59.99);
}

fn observation(nu_r: Vector6<f64>) -> PilotObservation {
    PilotObservation {
        nu_r,
        top_depth_m: 5.0,
        heading_rad: 0.0,
        depth_m: 5.2,
    }
}

#[test]
fn stick_filter_and_squared_response() {
    let p = VehicleParameters::roview();
    let mut params = PilotParameters::for_vehicle(&p);
    let dt = 1.0 / 240.0;
    let mut law = PilotLaw::new(params.clone());
    let full = Sticks {
        surge: 1.0,
        ..Default::default()
    };
    for _ in 0..72 {
        law.step(
            &full,
            (YawMode::HeadingHold, HeaveMode::Manual),
            &observation(Vector6::zeros()),
            &p,
            dt,
        );
    }
    // 72 steps = 0.3 s = one filter time constant.
    assert!((law.filtered_sticks()[0] - (1.0 - (-1.0f64).exp())).abs() < 1e-9);
    params.squared_response = true;
    let mut law = PilotLaw::new(params);
    let half = Sticks {
        yaw: -0.5,
        ..Default::default()
    };
    for _ in 0..2400 {
        law.step(
            &half,
            (YawMode::HeadingHold, HeaveMode::Manual),
            &observation(Vector6::zeros()),
            &p,
            dt,
        );
    }
    assert!((law.filtered_sticks()[3] + 0.25).abs() < 1e-6);
}

#[test]
fn feed_forward_holds_the_commanded_speed_exactly() {
    let p = VehicleParameters::roview();
    let mut law = PilotLaw::new(PilotParameters::for_vehicle(&p));
    let full = Sticks {
        surge: 1.0,
        sway: -1.0,
        heave: 1.0,
        yaw: 1.0,
    };
    let dt = 1.0 / 240.0;
    let mut tau = Vector6::zeros();
    for _ in 0..4800 {
        let c = law.commanded_velocity();
        let nu = Vector6::new(c[0], c[1], c[2], 0.0, 0.0, c[3]);
        tau = law.step(
            &full,
            (YawMode::HeadingHold, HeaveMode::Manual),
            &observation(nu),
            &p,
            dt,
        );
    }
    let c = law.commanded_velocity();
    assert!((c[0] - 1.5).abs() < 1e-9 && (c[1] + 1.125).abs() < 1e-9);
    assert!((c[2] + 1.41).abs() < 1e-9 && (c[3] - 30f64.to_radians()).abs() < 1e-9);
    for (k, axis) in [0usize, 1, 2, 5].into_iter().enumerate() {
        assert!((tau[axis] - p.drag(axis, c[k])).abs() < 1e-9, "axis {axis}");
        // The drag at the design speed is inside the thrust limits.
        assert!(tau[axis].abs() < p.thrust_max_positive[axis]);
    }
}

#[test]
fn released_stick_never_brakes() {
    let p = VehicleParameters::roview();
    let mut law = PilotLaw::new(PilotParameters::for_vehicle(&p));
    let dt = 1.0 / 240.0;
    let full = Sticks {
        surge: 1.0,
        ..Default::default()
    };
    for _ in 0..2400 {
        law.step(
            &full,
            (YawMode::HeadingHold, HeaveMode::Manual),
            &observation(Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0)),
            &p,
            dt,
        );
    }
    // Stick released while moving at 1.5 m/s: the thrust may decay but must
    // never push against the motion.
    for i in 0..2400 {
        let u = 1.5 * (-(i as f64) * dt / 2.0).exp();
        let tau = law.step(
            &Sticks::default(),
            (YawMode::HeadingHold, HeaveMode::Manual),
            &observation(Vector6::new(u, 0.0, 0.0, 0.0, 0.0, 0.0)),
            &p,
            dt,
        );
        assert!(tau[0] >= 0.0, "braking thrust {} at step {i}", tau[0]);
    }
    // A residual yaw rate is damped at idle.
    let tau = law.step(
        &Sticks::default(),
        (YawMode::HeadingHold, HeaveMode::Manual),
        &observation(Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.2)),
        &p,
        dt,
    );
    assert!(tau[5] < 0.0);
}

#[test]
fn upward_heave_fades_near_the_surface() {
    assert_eq!(surface_fade(0.0, 1.0), 0.0);
    assert_eq!(surface_fade(-0.3, 1.0), 0.0);
    assert_eq!(surface_fade(1.0, 1.0), 1.0);
    assert!((surface_fade(0.5, 1.0) - 0.5).abs() < 1e-12);
    let p = VehicleParameters::roview();
    let up = Sticks {
        heave: 1.0,
        ..Default::default()
    };
    let tau_at = |depth: f64| {
        let mut law = PilotLaw::new(PilotParameters::for_vehicle(&p));
        let mut tau = Vector6::zeros();
        for _ in 0..480 {
            tau = law.step(
                &up,
                (YawMode::HeadingHold, HeaveMode::Manual),
                &PilotObservation {
                    nu_r: Vector6::zeros(),
                    top_depth_m: depth,
                    heading_rad: 0.0,
                    depth_m: depth + 0.15,
                },
                &p,
                1.0 / 240.0,
            );
        }
        tau[2]
    };
    assert!(tau_at(5.0) < 0.0);
    assert!(tau_at(0.3).abs() < tau_at(5.0).abs() * 0.5);
    assert_eq!(tau_at(0.0), 0.0);
}

#[test]
fn at_neutral_stick_no_thrust_turns_or_drives_the_vehicle() {
    // Coasting at 1.5 m/s with full yaw held: surge and sway get no thrust
    // (no feed-forward turns the velocity with the heading), yaw tracks.
    let p = VehicleParameters::roview();
    let mut law = PilotLaw::new(PilotParameters::for_vehicle(&p));
    let yaw_only = Sticks {
        yaw: 1.0,
        ..Default::default()
    };
    let moving = observation(Vector6::new(1.5, 0.3, 0.1, 0.0, 0.0, 0.4));
    for _ in 0..480 {
        let tau = law.step(
            &yaw_only,
            (YawMode::HeadingHold, HeaveMode::Manual),
            &moving,
            &p,
            1.0 / 240.0,
        );
        assert_eq!((tau[0], tau[1], tau[2]), (0.0, 0.0, 0.0), "{tau}");
        assert!(tau[5] != 0.0);
    }
}

#[test]
fn heading_hold_pulls_back_to_the_heading_it_locked() {
    let p = VehicleParameters::roview();
    let mut law = PilotLaw::new(PilotParameters::for_vehicle(&p));
    let still = |psi: f64| PilotObservation {
        heading_rad: psi,
        ..observation(Vector6::zeros())
    };
    let dt = 1.0 / 240.0;
    law.step(
        &Sticks::default(),
        (YawMode::HeadingHold, HeaveMode::Manual),
        &still(1.0),
        &p,
        dt,
    );
    assert_eq!(law.held_heading_rad(), Some(1.0));
    // Pushed 0.1 rad to starboard, it turns back to port (negative N)...
    let tau = law.step(
        &Sticks::default(),
        (YawMode::HeadingHold, HeaveMode::Manual),
        &still(1.1),
        &p,
        dt,
    );
    assert!(tau[5] < 0.0, "{tau}");
    // ...across ±π as well...
    let mut law = PilotLaw::new(PilotParameters::for_vehicle(&p));
    law.step(
        &Sticks::default(),
        (YawMode::HeadingHold, HeaveMode::Manual),
        &still(3.1),
        &p,
        dt,
    );
    let tau = law.step(
        &Sticks::default(),
        (YawMode::HeadingHold, HeaveMode::Manual),
        &still(-3.1),
        &p,
        dt,
    );
    assert!(tau[5] < 0.0, "the short way round: {tau}");
    // ...but in rate-only mode a still vehicle gets nothing.
    let mut law = PilotLaw::new(PilotParameters::for_vehicle(&p));
    for psi in [1.0, 1.1] {
        let tau = law.step(
            &Sticks::default(),
            (YawMode::RateOnly, HeaveMode::Manual),
            &still(psi),
            &p,
            dt,
        );
        assert_eq!(tau[5], 0.0);
    }
    assert_eq!(law.held_heading_rad(), None);
}

/// The heave axis in closed loop: the law, the thrusters' lag and the flat
/// model at 240 Hz from `depth_m` descending at `w_mps`, the heave stick
/// at `stick` for the first `stick_s`, then released, with `push_n` of
/// extra downward force (a tether's pull, a downwelling) from `push_from_s`.
/// Returns the depth each second and the law.
fn fly_heave(
    mode: HeaveMode,
    (depth_m, w_mps): (f64, f64),
    (stick, stick_s): (f64, f64),
    (push_n, push_from_s): (f64, f64),
    seconds: f64,
) -> (Vec<f64>, PilotLaw) {
    let p = VehicleParameters::roview();
    let model = VehicleModel::new(p.clone());
    let mut act = Actuator::new(&p);
    let mut law = PilotLaw::new(PilotParameters::for_vehicle(&p));
    let dt = 1.0 / 240.0;
    let (mut z, mut nu) = (depth_m, Vector6::new(0.0, 0.0, w_mps, 0.0, 0.0, 0.0));
    let mut depths = Vec::new();
    for i in 0..(seconds / dt) as usize {
        let t = i as f64 * dt;
        let sticks = Sticks {
            heave: if t < stick_s { stick } else { 0.0 },
            ..Default::default()
        };
        let observation = PilotObservation {
            depth_m: z,
            top_depth_m: z - 0.15,
            ..observation(nu)
        };
        let tau_c = law.step(&sticks, (YawMode::HeadingHold, mode), &observation, &p, dt);
        let mut tau = act.step(&tau_c, dt);
        if t >= push_from_s {
            tau[2] += push_n;
        }
        nu += model.acceleration_flat(&ModelInput::submerged(nu, tau)) * dt;
        z += nu[2] * dt;
        if i % 240 == 0 {
            depths.push(z);
        }
    }
    (depths, law)
}

/// The reference vehicle is 2% heavy: hands off it sinks at its terminal
/// rate (about 0.2 m/s), and depth hold is what keeps it where the pilot
/// left it. Released at full descent (1.4 m/s), the hold brakes, locks
/// where the descent stopped (within a metre of the release) and holds it
/// within 5 cm for a minute.
#[test]
fn depth_hold_keeps_the_depth_a_released_stick_left() {
    let (manual, _) = fly_heave(HeaveMode::Manual, (5.0, 0.0), (0.0, 0.0), (0.0, 1e9), 60.0);
    assert!(
        manual[59] - manual[0] > 8.0,
        "hands off it sinks: {:?}",
        &manual[..5]
    );
    let (held, law) = fly_heave(
        HeaveMode::DepthHold,
        (5.0, 1.4),
        (-1.0, 2.0),
        (0.0, 1e9),
        62.0,
    );
    let locked = law.held_depth_m().expect("locked");
    let released_at = held[2];
    assert!(
        (locked - released_at).abs() < 1.0,
        "locked {locked:.2} m, released at {released_at:.2} m"
    );
    for (s, d) in held.iter().enumerate().skip(12) {
        assert!(
            (d - locked).abs() < 0.05,
            "{d:.3} m at {s} s, held {locked:.3}"
        );
    }
}

/// A steady push (10 N down, five times the trim's error) is taken out by
/// the integral: back within 3 cm of the held depth 20 s on, never more
/// than 25 cm off on the way.
#[test]
fn depth_hold_takes_out_a_steady_push() {
    let (depths, law) = fly_heave(
        HeaveMode::DepthHold,
        (6.0, 0.0),
        (0.0, 0.0),
        (10.0, 10.0),
        40.0,
    );
    let held = law.held_depth_m().expect("locked");
    assert!(
        (held - 6.0).abs() < 0.01,
        "locked at once from rest: {held}"
    );
    let worst = depths.iter().map(|d| (d - held).abs()).fold(0.0, f64::max);
    assert!(worst < 0.25, "worst {worst:.3} m off");
    assert!(
        (depths[39] - held).abs() < 0.03,
        "{:.3} m at 39 s",
        depths[39]
    );
}

/// The pilot's stick always wins: heaving releases the hold (and its
/// integral), and letting go locks the new depth.
#[test]
fn heaving_releases_depth_hold_and_letting_go_locks_anew() {
    let p = VehicleParameters::roview();
    let mut law = PilotLaw::new(PilotParameters::for_vehicle(&p));
    let at = |depth_m: f64, w: f64| PilotObservation {
        depth_m,
        ..observation(Vector6::new(0.0, 0.0, w, 0.0, 0.0, 0.0))
    };
    let modes = (YawMode::HeadingHold, HeaveMode::DepthHold);
    let dt = 1.0 / 240.0;
    law.step(&Sticks::default(), modes, &at(4.0, 0.0), &p, dt);
    assert_eq!(law.held_depth_m(), Some(4.0));
    let up = Sticks {
        heave: 0.5,
        ..Default::default()
    };
    law.step(&up, modes, &at(3.5, -0.5), &p, dt);
    assert_eq!(law.held_depth_m(), None, "the stick releases it");
    // Released while still rising: no lock until the climb has stopped.
    law.step(&Sticks::default(), modes, &at(3.0, -0.5), &p, dt);
    assert_eq!(law.held_depth_m(), None);
    law.step(&Sticks::default(), modes, &at(2.9, -0.05), &p, dt);
    assert_eq!(law.held_depth_m(), Some(2.9));
    // Manual mode holds nothing.
    law.step(
        &Sticks::default(),
        (YawMode::HeadingHold, HeaveMode::Manual),
        &at(2.9, 0.0),
        &p,
        dt,
    );
    assert_eq!(law.held_depth_m(), None);
}
