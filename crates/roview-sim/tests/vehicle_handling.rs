//! The rapier-hosted vehicle against physics and the paper's handling
//! figures: design speeds on every axis, a coast on drag alone, the gentle
//! sink of a 2%-heavy vehicle, the 0.15 s thruster lag, fading heave near
//! the surface and a body that never breaches it.

use glam::DVec3;
use roview_marine::{Sticks, VehicleParameters};
use roview_ocean::{Current, Ocean, SeaPreset};
use roview_sim::{Command, Sim, SimConfig, Telemetry};

fn sticks(surge: f64, sway: f64, heave: f64, yaw: f64) -> Command {
    Command {
        sticks: Sticks {
            surge,
            sway,
            heave,
            yaw,
        },
        thrust_n: None,
        ..Default::default()
    }
}

fn run(sim: &mut Sim, command: Command, seconds: f64) -> Vec<Telemetry> {
    let steps = (seconds / sim.dt_s()).round() as usize;
    (0..steps)
        .map(|_| sim.step(&command).expect("finite state"))
        .collect()
}

fn open_water() -> Sim {
    let mut config = SimConfig::open_water(VehicleParameters::roview());
    config.start_position_m = DVec3::new(0.0, -10.0, 0.0);
    config.seabed_depth_m = 100.0;
    Sim::new(config).unwrap()
}

fn within(value: f64, target: f64, rel: f64) -> bool {
    (value - target).abs() <= rel * target.abs()
}

#[test]
fn full_surge_settles_at_design_speed() {
    let mut sim = open_water();
    let rows = run(&mut sim, sticks(1.0, 0.0, 0.0, 0.0), 15.0);
    let u = rows.last().unwrap().u_mps;
    assert!(within(u, 1.5, 0.02), "surge {u}");
    // Reverse is slower to build (30% less thrust) but reaches the same envelope.
    let mut sim = open_water();
    let u = run(&mut sim, sticks(-1.0, 0.0, 0.0, 0.0), 15.0)
        .last()
        .unwrap()
        .u_mps;
    assert!(within(u, -1.5, 0.02), "reverse surge {u}");
}

#[test]
fn full_sway_and_yaw_settle_at_design_rates() {
    let mut sim = open_water();
    let v = run(&mut sim, sticks(0.0, 1.0, 0.0, 0.0), 15.0)
        .last()
        .unwrap()
        .v_mps;
    assert!(within(v, 1.125, 0.02), "sway {v}");
    let mut sim = open_water();
    let rows = run(&mut sim, sticks(0.0, 0.0, 0.0, 1.0), 10.0);
    let r = rows.last().unwrap().r_dps;
    assert!(within(r, 30.0, 0.02), "yaw {r}");
    // Positive yaw turns to starboard: the compass heading increases.
    assert!(rows[479].heading_deg > 1.0 && rows[479].heading_deg < 180.0);
    // Roll and pitch stay near level (free, held by the CG under the CB).
    assert!(
        rows.iter()
            .all(|t| t.roll_deg.abs() < 2.0 && t.pitch_deg.abs() < 2.0),
        "a turn on the spot rocks the frame"
    );
}

#[test]
fn full_heave_rises_and_dives_near_design_speed() {
    let mut config = SimConfig::open_water(VehicleParameters::roview());
    config.start_position_m = DVec3::new(0.0, -40.0, 0.0);
    config.seabed_depth_m = 200.0;
    let mut sim = Sim::new(config.clone()).unwrap();
    let w = run(&mut sim, sticks(0.0, 0.0, 1.0, 0.0), 10.0)
        .last()
        .unwrap()
        .w_mps;
    // The 2% net weight costs a few mm/s against the tracking gain.
    assert!(within(w, -1.41, 0.03), "rise {w}");
    let mut sim = Sim::new(config).unwrap();
    let w = run(&mut sim, sticks(0.0, 0.0, -1.0, 0.0), 10.0)
        .last()
        .unwrap()
        .w_mps;
    assert!(within(w, 1.41, 0.03), "dive {w}");
}

#[test]
fn released_sticks_coast_down_on_drag_alone() {
    let p = VehicleParameters::roview();
    let mut sim = open_water();
    run(&mut sim, sticks(1.0, 0.0, 0.0, 0.0), 12.0);
    let coast = run(&mut sim, Command::default(), 8.0);
    // The thrusters never push against the motion.
    assert!(
        coast.iter().all(|t| t.tau_x_n >= -1e-6),
        "braking thrust while coasting"
    );
    // Once the command filter and thruster lag have died away (after 3 s),
    // the deceleration is the drag's: m_eff du/dt = −(X_u + X_|u|u |u|) u.
    let m_eff = p.mass_kg + p.added_mass[0];
    let dt = sim.dt_s();
    for k in [720usize, 960, 1200] {
        let (a, b) = (&coast[k - 1], &coast[k + 1]);
        let decel = (b.u_mps - a.u_mps) / (2.0 * dt);
        let u = coast[k].u_mps;
        let expected = -p.drag(0, u) / m_eff;
        assert!(
            coast[k].tau_x_n.abs() < 0.05,
            "thrust not yet off: {}",
            coast[k].tau_x_n
        );
        // Within 12%: the frame trims a few degrees nose up at speed and
        // rocks back level as the thrust goes, and its pitch rate couples
        // into surge through the CG's offset (C_RB).
        assert!(
            within(decel, expected, 0.12),
            "t={}: {decel} vs {expected}",
            coast[k].t_s
        );
    }
    // Integrated from 3 s on, drag alone predicts the speed at 8 s.
    let mut u = coast[720].u_mps;
    let fine = dt / 10.0;
    for _ in 0..(coast.len() - 1 - 720) * 10 {
        u -= p.drag(0, u) / m_eff * fine;
    }
    let u_end = coast.last().unwrap().u_mps;
    assert!(within(u_end, u, 0.03), "{u_end} vs drag-only {u}");
    assert!(u_end > 0.0, "coasts, never reverses");
}

#[test]
fn unpowered_vehicle_sinks_gently_at_the_weight_drag_balance() {
    let p = VehicleParameters::roview();
    let mut sim = open_water();
    let rows = run(&mut sim, Command::default(), 20.0);
    let w = rows.last().unwrap().w_mps;
    let net = p.weight_n - p.buoyancy_n;
    let (a, b) = (p.quadratic_damping[2], p.linear_damping[2]);
    let expected = (-b + (b * b + 4.0 * a * net).sqrt()) / (2.0 * a);
    assert!(within(w, expected, 0.02), "sink {w} vs {expected}");
    assert!(w > 0.05 && w < 0.3, "gentle: {w}");
    // Depth grows accordingly; the bluerov2 profile (B > W) rises instead.
    assert!(rows.last().unwrap().depth_m > 12.0);
    let mut config = SimConfig::open_water(VehicleParameters::bluerov2());
    config.start_position_m = DVec3::new(0.0, -10.0, 0.0);
    let mut sim = Sim::new(config).unwrap();
    let w = run(&mut sim, Command::default(), 10.0)
        .last()
        .unwrap()
        .w_mps;
    assert!(w < -0.05, "bluerov2 should float up, w = {w}");
}

#[test]
fn thruster_reaches_63_percent_in_one_time_constant() {
    let p = VehicleParameters::roview();
    let mut sim = open_water();
    let cmd = Command {
        sticks: Sticks::default(),
        thrust_n: Some([40.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        ..Default::default()
    };
    let rows = run(&mut sim, cmd, 1.0);
    let at = rows
        .iter()
        .find(|t| t.t_s >= p.actuator_time_constant_s - 1e-9)
        .unwrap();
    let frac = at.tau_x_n / 40.0;
    assert!((frac - 0.632).abs() < 0.01, "{frac} at {} s", at.t_s);
    // And saturation holds the applied thrust at the limit.
    let mut sim = open_water();
    let cmd = Command {
        sticks: Sticks::default(),
        thrust_n: Some([500.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        ..Default::default()
    };
    let rows = run(&mut sim, cmd, 2.0);
    assert!((rows.last().unwrap().tau_x_n - 80.0).abs() < 1e-3);
}

#[test]
fn heave_fades_near_the_surface_and_the_body_never_breaches() {
    let mut config = SimConfig::open_water(VehicleParameters::roview());
    config.ocean = Ocean::new(SeaPreset::Inspection);
    config.start_position_m = DVec3::new(0.0, -6.0, 0.0);
    let half_h = config.vehicle.size_m.z * 0.5;
    let mut sim = Sim::new(config).unwrap();
    let rows = run(&mut sim, sticks(0.0, 0.0, 1.0, 0.0), 30.0);
    let deep = rows.iter().find(|t| t.depth_m < 4.0).unwrap();
    // The thrust once the top is within 0.3 m of the surface (a median:
    // the swell lifts and drops the vehicle through that band).
    let mut near: Vec<f64> = rows
        .iter()
        .filter(|t| t.depth_m < half_h + 0.3)
        .map(|t| t.tau_z_n)
        .collect();
    assert!(!near.is_empty(), "reaches the surface");
    near.sort_by(f64::total_cmp);
    let shallow_tau_z_n = near[near.len() / 2];
    assert!(
        deep.tau_z_n < -20.0,
        "full upward thrust at depth: {}",
        deep.tau_z_n
    );
    assert!(
        shallow_tau_z_n.abs() < 0.5 * deep.tau_z_n.abs(),
        "fade: {shallow_tau_z_n} vs {}",
        deep.tau_z_n
    );
    for t in &rows {
        let top_depth = t.depth_m - half_h;
        assert!(
            top_depth > -0.01,
            "breach at t={}: top {top_depth} m",
            t.t_s
        );
    }
    // It gets close to the surface: the fade stops it, not a gap.
    assert!(rows.iter().any(|t| t.depth_m - half_h < 0.3));
}

#[test]
fn a_vehicle_dropped_from_the_quay_enters_the_water_smoothly() {
    let mut config = SimConfig::open_water(VehicleParameters::roview());
    config.start_position_m = DVec3::new(0.0, 1.5, 0.0);
    let mut sim = Sim::new(config).unwrap();
    let rows = run(&mut sim, Command::default(), 6.0);
    assert!(rows[0].submerged_fraction == 0.0);
    // Falls at g at first, then is caught by the water within a second.
    let v1 = rows[23].w_mps;
    assert!((v1 - 9.81 * 0.1).abs() < 0.05, "free fall {v1}");
    let entry = rows
        .iter()
        .position(|t| t.submerged_fraction > 0.999)
        .unwrap();
    assert!(rows[entry].t_s < 1.2);
    for pair in rows.windows(2) {
        assert!((pair[1].submerged_fraction - pair[0].submerged_fraction).abs() < 0.2);
    }
    // Decelerates in the water towards the gentle sink rate.
    let w_end = rows.last().unwrap().w_mps;
    assert!(w_end > 0.1 && w_end < 0.6, "{w_end}");
}

#[test]
fn a_current_carries_an_unpowered_vehicle_downstream() {
    let mut config = SimConfig::open_water(VehicleParameters::roview());
    config.ocean.current = Current::from_knots(1.0, 90.0);
    config.start_position_m = DVec3::new(0.0, -3.0, 0.0);
    let mut sim = Sim::new(config.clone()).unwrap();
    let rows = run(&mut sim, Command::default(), 30.0);
    let last = rows.last().unwrap();
    let expected = config.ocean.current.velocity_mps(last.depth_m).x;
    // Heading 0 (north): an eastward current is a sway to starboard.
    assert!(
        within(last.v_mps, expected, 0.05),
        "{} vs {expected}",
        last.v_mps
    );
    assert!(last.x_m > 5.0);
}

#[test]
fn the_seabed_stops_a_sinking_vehicle_and_the_altimeter_sees_it() {
    let mut config = SimConfig::open_water(VehicleParameters::roview());
    config.start_position_m = DVec3::new(0.0, -18.0, 0.0);
    let half_h = config.vehicle.size_m.z * 0.5;
    let mut sim = Sim::new(config).unwrap();
    let rows = run(&mut sim, Command::default(), 20.0);
    let first = &rows[0];
    let expected = 20.0 - first.depth_m - half_h;
    assert!((first.altitude_m.unwrap() - expected).abs() < 0.01);
    let last = rows.last().unwrap();
    assert!(
        last.altitude_m.unwrap().abs() < 0.02,
        "rests on the seabed: {:?}",
        last.altitude_m
    );
    assert!(last.w_mps.abs() < 0.01);
}

#[test]
fn non_finite_state_is_caught_not_written() {
    let mut sim = open_water();
    run(&mut sim, sticks(1.0, 0.0, 0.0, 0.0), 0.5);
    let bad = Command {
        sticks: Sticks::default(),
        thrust_n: Some([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]),
        ..Default::default()
    };
    let err = sim.step(&bad).unwrap_err();
    assert!(
        matches!(
            err,
            roview_sim::SimError::NonFinite {
                quantity: "thrust",
                step: 120,
                ..
            }
        ),
        "{err}"
    );
    // A vehicle whose mass matrix is singular is refused when the world is
    // built (the one configuration check), rather than sitting still.
    let mut p = VehicleParameters::roview();
    p.mass_kg = 0.0;
    p.added_mass = nalgebra::Vector6::zeros();
    p.inertia_kgm2 = nalgebra::Vector3::zeros();
    let err = Sim::new(SimConfig::open_water(p)).err().expect("refused");
    assert!(
        matches!(&err, roview_sim::SimError::InvalidConfig(m) if m.contains("vehicle")),
        "{err}"
    );
}

#[test]
fn full_surge_holds_its_heading_despite_the_munk_moment() {
    // The open frame is directionally unstable (Y_v̇ > X_u̇); the pilot
    // law's Coriolis feed-forward must keep a full-stick run straight from
    // any heading, where f32 rounding seeds the sideslip.
    for heading_deg in [30.0f64, 137.0, 251.0] {
        let mut config = SimConfig::open_water(VehicleParameters::roview());
        config.start_position_m = DVec3::new(0.0, -10.0, 0.0);
        config.start_heading_rad = heading_deg.to_radians();
        let mut sim = Sim::new(config).unwrap();
        run(&mut sim, sticks(1.0, 0.0, 0.0, 0.0), 8.0);
        // A brief sideslip nudge at full speed, then hands off the right stick.
        run(&mut sim, sticks(1.0, 0.3, 0.0, 0.0), 0.5);
        let nudged = run(&mut sim, sticks(1.0, 0.0, 0.0, 0.0), 0.1)
            .last()
            .unwrap()
            .heading_deg;
        let rows = run(&mut sim, sticks(1.0, 0.0, 0.0, 0.0), 12.0);
        let last = rows.last().unwrap();
        let drift = (last.heading_deg - nudged + 180.0).rem_euclid(360.0) - 180.0;
        // Rate control, not heading hold: the nudge may leave a small offset,
        // but the frame must not swing broadside (−90° without the feed-forward).
        assert!(
            drift.abs() < 15.0,
            "heading {heading_deg}: drifted {drift}° after the nudge"
        );
        assert!(last.r_dps.abs() < 0.5, "still turning: {} °/s", last.r_dps);
        assert!(
            within(last.u_mps, 1.5, 0.02) && last.v_mps.abs() < 0.01,
            "{last:?}"
        );
    }
}

/// The camera's tilt mount follows the command at its slew rate and stops
/// at its travel, while the vehicle itself stays level.
#[test]
fn the_camera_tilts_on_its_mount_and_the_vehicle_stays_level() {
    let mut sim = Sim::new(SimConfig::open_water(VehicleParameters::roview())).unwrap();
    let up = Command {
        camera_tilt_rad: 80f64.to_radians(),
        ..Command::default()
    };
    let steps_per_s = (1.0 / sim.dt_s()).round() as usize;
    for _ in 0..steps_per_s / 4 {
        sim.step(&up).unwrap();
    }
    // A quarter second at 60°/s.
    let quarter = sim.vehicle_state().camera_tilt_rad.to_degrees();
    assert!((quarter - 15.0).abs() < 0.5, "{quarter}");
    for _ in 0..steps_per_s {
        sim.step(&up).unwrap();
    }
    let state = sim.vehicle_state();
    assert!((state.camera_tilt_rad.to_degrees() - 45.0).abs() < 1e-9);
    let (roll, pitch, _) = state.euler_rad();
    assert!(roll.abs() < 1e-6 && pitch.abs() < 1e-6);
}

/// Thrusting into a wall at 30° turns the vehicle square to it (the
/// contact at the leading corner against the thrust line), against
/// heading hold; released, the hold brings it back to its heading without
/// swinging far past it. Caught: the hold's integral wound up to its
/// limit while the wall held the heading 30° off, and the release spun
/// the vehicle at the −37.5°/s yaw clamp to 62° past its heading, then
/// back.
#[test]
fn released_off_a_wall_heading_hold_returns_without_swinging_past() {
    for heading_deg in [30.0f64, 330.0] {
        let mut config = SimConfig::open_water(VehicleParameters::roview());
        config.start_position_m = DVec3::new(0.0, -5.0, 0.0);
        config.start_heading_rad = heading_deg.to_radians();
        // A wall along east–west, its face 4 m north of the start.
        config.obstacles = vec![roview_sim::ObstacleSpec::Plate {
            center_m: [0.0, -5.0, -4.25],
            size_m: [30.0, 10.0, 0.5],
            heading_deg: 90.0,
        }];
        let mut sim = Sim::new(config).unwrap();
        let error = |h: f64| (h - heading_deg + 180.0).rem_euclid(360.0) - 180.0;
        let pressed = run(&mut sim, sticks(1.0, 0.0, 0.0, 0.0), 8.0);
        let off = error(pressed.last().unwrap().heading_deg);
        assert!(
            off.abs() > 15.0,
            "{heading_deg}°: the wall turned it only {off:.1}°"
        );
        let released = run(&mut sim, sticks(0.0, 0.0, 0.0, 0.0), 10.0);
        let peak_rate = released.iter().map(|r| r.r_dps.abs()).fold(0.0, f64::max);
        // Past the heading: the error's sign opposite to where it started.
        let past = released
            .iter()
            .map(|r| -error(r.heading_deg) * off.signum())
            .fold(0.0, f64::max);
        let last = error(released.last().unwrap().heading_deg);
        assert!(
            peak_rate < 30.0,
            "{heading_deg}°: swung back at {peak_rate:.1}°/s"
        );
        assert!(
            past < 15.0,
            "{heading_deg}°: swung {past:.1}° past its heading"
        );
        assert!(
            last.abs() < 4.0,
            "{heading_deg}°: settled {last:.1}° off its heading"
        );
    }
}
