//! Faults act through the physics or the sensor they belong to, and a
//! scenario scripts them with `[[fault]]`:
//!
//! - a lost horizontal thruster under full surge yaws the vehicle (the
//!   three left make a moment), and the surge speed it reaches falls to
//!   what the allocation predicts: with the heading held, the three
//!   deliver 2/3 of the surge force, and the speed is where the frame's
//!   drag takes that force;
//! - a drifting compass turns a vehicle on heading hold the other way,
//!   and a drifting depth sensor takes a vehicle on depth hold with it
//!   (which holds, sound, in a swell and a current);
//! - a current step carries a vehicle with its sticks at rest downstream;
//! - a jammed reel pays out nothing; a failed lamp stays dark;
//! - the faults ride in the commands, so a log replays them bit for bit.

use roview_marine::{PilotParameters, VehicleParameters};
use roview_sim::{Fault, FaultKind, InputLog, Scenario, Telemetry, run};

fn rows_of(text: &str) -> Vec<Telemetry> {
    let scenario = Scenario::parse(text, "fault.toml").unwrap();
    let log = InputLog::from_scenario(&scenario);
    let mut rows = Vec::new();
    let (_, error) = run(&log, |row| {
        rows.push(*row);
        Ok::<_, ()>(())
    })
    .unwrap();
    assert!(error.is_none(), "{error:?}");
    rows
}

fn at(rows: &[Telemetry], t_s: f64) -> &Telemetry {
    rows.iter().find(|r| r.t_s >= t_s - 1e-9).unwrap()
}

fn open_water(duration_s: f64, extra: &str) -> String {
    format!(
        "duration_s = {duration_s}\nseed = 1\n[ocean]\npreset = \"still\"\n[start]\n\
         position_m = [0.0, -8.0, 0.0]\nheading_deg = 0.0\n[scene]\nseabed_depth_m = 30.0\n{extra}"
    )
}

#[test]
fn a_lost_thruster_under_full_surge_yaws_and_slows_as_the_allocation_predicts() {
    let v = VehicleParameters::roview();
    // The healthy vehicle at full surge: the envelope's 1.5 m/s (it has
    // the thrust for more).
    let healthy = rows_of(&open_water(30.0, "[[input]]\nt_s = 0.0\nsurge = 1.0\n"));
    let u_healthy = at(&healthy, 29.0).u_mps;
    assert!((u_healthy - 1.5).abs() < 0.05, "healthy surge {u_healthy}");
    let lost = rows_of(&open_water(
        50.0,
        "[[input]]\nt_s = 0.0\nsurge = 1.0\n[[fault]]\nt_s = 20.0\nkind = \"thruster_lost\"\nthruster = 1\n",
    ));
    // Before the fault, nothing differs.
    assert_eq!(at(&lost, 19.0), at(&healthy, 19.0));
    // It yaws: the heading swings to starboard (the lost front-right
    // thruster pushed the bow to port) before the hold takes it back.
    let swing = lost
        .iter()
        .filter(|r| r.t_s > 20.0)
        .map(|r| (r.heading_deg + 180.0).rem_euclid(360.0) - 180.0)
        .fold(0.0f64, f64::max);
    assert!(swing > 0.5, "the heading swung {swing}°");
    // ...and the hold brings it back: its integral takes out the moment
    // the three left make (without it, the proportional term alone would
    // balance that 77° off).
    let back = (at(&lost, 35.0).heading_deg + 180.0).rem_euclid(360.0) - 180.0;
    assert!(back.abs() < 3.0, "15 s after the loss still {back:.1}° off");
    // The prediction: with the yaw moment held at nought, the three left
    // deliver 2/3 of the surge asked (roview_marine::thrusters), and the
    // pilot law asks more as the speed falls short.
    let alloc = roview_marine::ThrusterAllocation::for_vehicle(&v);
    let mut health = roview_marine::PerThruster::repeat(1.0);
    health[0] = 0.0;
    let share = alloc.surge_share_with_heading_held(
        &health,
        v.thrust_max_positive[0],
        v.thrust_max_positive[5],
    );
    let predicted = PilotParameters::for_vehicle(&v).steady_full_surge_mps(&v, share);
    assert!(predicted < 0.95 * u_healthy, "{predicted}");
    let reached = at(&lost, 49.0).u_mps;
    assert!(
        (reached - predicted).abs() <= 0.1 * predicted,
        "surge {reached:.3} m/s after the loss, predicted {predicted:.3} (healthy {u_healthy:.3})"
    );
    // Telemetry shows the dead thruster, the three still pushing, and
    // their forces add up to the surge the vehicle gets (each at 45°).
    let r = at(&lost, 49.0);
    assert_eq!(r.thrust_1_n, 0.0);
    assert!(
        r.thrust_2_n > 5.0 && r.thrust_3_n > 5.0 && r.thrust_4_n > 5.0,
        "{r:?}"
    );
    let surge_sum = std::f64::consts::FRAC_1_SQRT_2 * (r.thrust_2_n + r.thrust_3_n + r.thrust_4_n);
    assert!(
        (surge_sum - r.tau_x_n).abs() < 1e-9,
        "{surge_sum} vs {}",
        r.tau_x_n
    );
}

#[test]
fn without_heading_hold_a_lost_thruster_turns_the_vehicle_round() {
    let rows = rows_of(&open_water(
        40.0,
        "[[input]]\nt_s = 0.0\nsurge = 1.0\nheading_hold = false\n\
         [[fault]]\nt_s = 5.0\nkind = \"thruster_lost\"\nthruster = 1\n",
    ));
    let r = at(&rows, 39.0);
    assert!(
        r.r_dps > 1.0,
        "yaw rate {} °/s with thruster 1 lost",
        r.r_dps
    );
}

#[test]
fn a_drifting_compass_turns_a_held_heading_the_other_way() {
    let rows = rows_of(&open_water(
        70.0,
        "[[fault]]\nt_s = 5.0\nkind = \"sensor_drift\"\nsensor = \"compass\"\nrate = 6.0\n",
    ));
    // 6°/min for 65 s: the compass reads 6.5° more, so the hold turns the
    // true heading 6.5° to port.
    let h = at(&rows, 70.0).heading_deg;
    let turned = (h + 180.0).rem_euclid(360.0) - 180.0;
    assert!((turned + 6.5).abs() < 0.5, "true heading {turned:.2}°");
}

/// Depth hold on, sticks at rest from 8 m: the 2% heavy vehicle stays
/// within 5 cm of 8 m for a minute in the inspection swell and a 0.5 kn
/// current (without the hold it sinks at its terminal rate). The depth
/// is the pressure sensor's (telemetry `depth_m` is below the wave
/// surface, so the check is on the centre's y).
#[test]
fn depth_hold_holds_in_a_swell_and_a_current() {
    let text = |hold: bool| {
        format!(
            "duration_s = 60.0\nseed = 1\n[ocean]\npreset = \"inspection\"\ncurrent_kn = 0.5\n\
             current_toward_deg = 90.0\n[start]\nposition_m = [0.0, -8.0, 0.0]\nheading_deg = 0.0\n\
             [scene]\nseabed_depth_m = 30.0\n[[input]]\nt_s = 0.0\ndepth_hold = {hold}\n"
        )
    };
    let held = rows_of(&text(true));
    let worst = held.iter().map(|r| (r.y_m + 8.0).abs()).fold(0.0, f64::max);
    assert!(worst < 0.05, "{worst:.3} m off 8 m at worst");
    let free = rows_of(&text(false));
    let sunk = -8.0 - at(&free, 60.0).y_m;
    assert!(sunk > 5.0, "without the hold it sinks: {sunk:.2} m");
}

/// The hold keeps the sensor's depth, so a sensor drifting 0.5 m a minute
/// from 10 s takes the vehicle 0.5 m shallower by 70 s (the sensor reads
/// deeper than it is, and the hold corrects for what it reads).
#[test]
fn a_drifting_depth_sensor_takes_depth_hold_with_it() {
    let rows = rows_of(&open_water(
        70.0,
        "[[input]]\nt_s = 0.0\ndepth_hold = true\n\
         [[fault]]\nt_s = 10.0\nkind = \"sensor_drift\"\nsensor = \"depth\"\nrate = 0.5\n",
    ));
    let rose = at(&rows, 70.0).y_m - at(&rows, 10.0).y_m;
    assert!((rose - 0.5).abs() < 0.05, "rose {rose:.3} m");
}

#[test]
fn a_current_step_carries_the_vehicle_downstream_and_then_lets_go() {
    let rows = rows_of(&open_water(
        60.0,
        "[[fault]]\nt_s = 2.0\nkind = \"current_step\"\ncurrent_kn = 1.0\n\
         current_toward_deg = 90.0\nduration_s = 20.0\n",
    ));
    let (a, b) = (at(&rows, 2.0), at(&rows, 22.0));
    // Toward 090° is east, world +x; the vehicle moves with it.
    let east = b.x_m - a.x_m;
    let north = -(b.z_m - a.z_m);
    assert!(
        east > 5.0 && north.abs() < 0.1 * east,
        "moved {east:.2} m east, {north:.2} m north"
    );
    // After it stops, the drag brings the vehicle to rest.
    let late = at(&rows, 60.0);
    let speed = (late.u_mps.powi(2) + late.v_mps.powi(2)).sqrt();
    assert!(speed < 0.05, "still moving at {speed} m/s");
}

#[test]
fn a_jammed_reel_pays_out_nothing_and_a_failed_lamp_stays_dark() {
    let rows = rows_of(&open_water(
        20.0,
        "[tether]\nenabled = true\ndeployed_m = 20.0\n\
         [[input]]\nt_s = 0.0\nreel = \"pay_out\"\nlights = true\n\
         [[fault]]\nt_s = 5.0\nkind = \"reel_jammed\"\n\
         [[fault]]\nt_s = 5.0\nkind = \"lamp_failed\"\n",
    ));
    let (a, b, c) = (at(&rows, 4.0), at(&rows, 6.0), at(&rows, 20.0));
    assert!(
        a.tether_deployed_m.unwrap() > 20.5,
        "paying out before: {:?}",
        a.tether_deployed_m
    );
    assert_eq!(b.tether_deployed_m, c.tether_deployed_m, "jammed");
    assert!(a.lamps_on && !c.lamps_on);
}

#[test]
fn a_log_of_a_lesson_replays_its_faults_bit_for_bit() {
    let text = open_water(
        15.0,
        "[[input]]\nt_s = 0.0\nsurge = 0.6\nyaw = 0.2\nheave = 0.3\n[[fault]]\nt_s = 3.0\n\
         kind = \"thruster_efficiency\"\nthruster = 6\nfactor = 0.4\n",
    );
    let scenario = Scenario::parse(&text, "lesson.toml").unwrap();
    let log = InputLog::from_scenario(&scenario);
    let mut buf = Vec::new();
    log.write(&mut buf).unwrap();
    let back = InputLog::read(&buf[..], "lesson.jsonl").unwrap();
    assert_eq!(back, log);
    let rows = |l: &InputLog| {
        let mut out = Vec::new();
        run(l, |r| {
            out.push(*r);
            Ok::<_, ()>(())
        })
        .unwrap();
        out
    };
    assert_eq!(rows(&log), rows(&back));
    assert!(at(&rows(&log), 10.0).thrust_6_n != 0.0);
}

#[test]
fn scenario_faults_are_checked_where_they_are_written() {
    for (fault, says) in [
        (
            "t_s = 1.0\nkind = \"thruster_lost\"\nthruster = 0\n",
            "thruster must be 1..=8",
        ),
        (
            "t_s = 99.0\nkind = \"lamp_failed\"\n",
            "t_s must be in 0..=10",
        ),
        ("kind = \"lamp_failed\"\n", "needs t_s"),
        ("t_s = 1.0\nkind = \"fire\"\n", "unknown variant `fire`"),
        (
            "t_s = 1.0\nkind = \"camera_fogged\"\namount = 2.0\n",
            "amount must be in 0..=1",
        ),
    ] {
        let text = format!("duration_s = 10.0\n\n[[fault]]\n{fault}");
        let e = Scenario::parse(&text, "bad.toml").unwrap_err().to_string();
        assert!(e.contains(says) && e.contains("bad.toml:3"), "{e}");
    }
    // A scripted fault reaches the look, for a piloted dive to strike.
    let s = Scenario::parse(
        "duration_s = 10.0\n[[fault]]\nt_s = 2\nkind = \"reel_jammed\"\n",
        "ok.toml",
    )
    .unwrap();
    assert_eq!(s.look().faults.len(), 1);
    assert_eq!(s.look().faults[0].fault.kind(), FaultKind::ReelJammed);
    assert_eq!(s.look().faults[0].fault, Fault::ReelJammed {});
}

/// The vehicle flown into a pile at 1 m/s (a two-thirds surge stick: the
/// envelope is 1.5 m/s) reports one contact, at the speed it came in.
#[test]
fn a_pile_hit_at_one_metre_a_second_is_one_contact_at_that_speed() {
    let text = "duration_s = 30.0\nseed = 1\n[ocean]\npreset = \"still\"\n[start]\n\
                position_m = [0.0, -8.0, 12.0]\nheading_deg = 0.0\n[scene]\nseabed_depth_m = 30.0\n\
                [[obstacle]]\nkind = \"pile\"\nposition_m = [0.0, -30.0, 0.0]\nradius_m = 0.4\nheight_m = 28.0\n\
                [[input]]\nt_s = 0.0\nsurge = 0.6666666666666666\n";
    let scenario = Scenario::parse(text, "pile.toml").unwrap();
    let mut sim = roview_sim::Sim::new(scenario.sim_config()).unwrap();
    let schedule = scenario.command_schedule();
    let mut impacts = Vec::new();
    let mut before = 0.0;
    for _ in 0..scenario.step_count() {
        let row = sim.step(&schedule[0].1).unwrap();
        if let Some(speed) = sim.impact_mps() {
            impacts.push((row.t_s, speed, before));
        }
        before = row.u_mps;
    }
    assert_eq!(impacts.len(), 1, "{impacts:?}");
    let (_, speed, u) = impacts[0];
    assert!(
        (0.9..=1.1).contains(&speed),
        "hit at {speed} m/s (surge {u} m/s before)"
    );
}
