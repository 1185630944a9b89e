//! The dive's sonar sees the sim's structure: a pile dead ahead shows at
//! its range and bearing, and the picture is the same in 5 m and 35 m
//! water (sound does not see the silt that blinds the camera).

use std::borrow::Cow;
use std::time::Duration;

use roview_dive::{Dive, DiveSetup, FanViewer};
use roview_sim::Scenario;

/// A vehicle at 5 m depth heading north with a 0.4 m pile `ahead_m`
/// ahead (world −z), in water of `visibility_m`.
fn dive(ahead_m: f64, visibility_m: f64) -> Dive {
    let text = format!(
        "duration_s = 1.0\nvisibility_m = {visibility_m:.1}\n[ocean]\npreset = \"still\"\n\
         [start]\nposition_m = [0.0, -5.0, 0.0]\nheading_deg = 0.0\n[scene]\nseabed_depth_m = 20.0\n\
         [[obstacle]]\nkind = \"pile\"\nposition_m = [0.0, -20.0, {z}]\nradius_m = 0.4\nheight_m = 19.5\n",
        z = -ahead_m
    );
    let scenario = Scenario::parse(&text, "pile.toml").expect("a valid scenario");
    Dive::of_scenario(&scenario, DiveSetup::quiet("pile.toml")).expect("a dive")
}

#[test]
fn a_pile_ahead_shows_at_its_range_and_bearing_whatever_the_water() {
    let mut murky = dive(12.0, 5.0);
    let image = murky.ping_sonar().clone();
    // The strongest return: the pile's near face, 12 − 0.4 m from its
    // axis less the sonar's 0.25 m mount ahead of the vehicle origin,
    // along the boresight tilted 10° down (the mount's default): slant
    // range = horizontal / cos 10°.
    let (i, _) = (image.intensity.iter().enumerate())
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    let (beam, bin) = (i / image.bins, i % image.bins);
    let expected_m = (12.0 - 0.4 - 0.25) / 10f64.to_radians().cos();
    let range_m = image.bin_range_m(bin);
    assert!(
        (range_m - expected_m as f32).abs() <= 2.0 * image.bin_width_m(),
        "strongest return at {range_m:.2} m, the pile's face at {expected_m:.2} m"
    );
    let bearing_deg = image.beam_azimuth_rad(beam).to_degrees();
    assert!(bearing_deg.abs() < 2.0, "at {bearing_deg:.1}° off the bow");
    // 35 m water: the same picture, bit for bit.
    let mut clear = dive(12.0, 35.0);
    assert_eq!(clear.ping_sonar().intensity, image.intensity);
}

/// A vehicle at 5 m heading north over a 20 m seabed, seed `seed`, with
/// `tether` appended to the scenario text.
fn open_water(seed: u64, tether: &str) -> Dive {
    let text = format!(
        "duration_s = 1.0\nseed = {seed}\n[ocean]\npreset = \"still\"\n\
         [start]\nposition_m = [0.0, -5.0, 0.0]\nheading_deg = 0.0\n\
         [scene]\nseabed_depth_m = 20.0\n{tether}"
    );
    let scenario = Scenario::parse(&text, "open.toml").expect("a valid scenario");
    Dive::of_scenario(&scenario, DiveSetup::quiet("open.toml")).expect("a dive")
}

#[test]
fn the_scenario_seed_sets_the_speckle() {
    let a = open_water(4, "").ping_sonar().clone();
    assert_eq!(
        open_water(4, "").ping_sonar().intensity,
        a.intensity,
        "the same seed, the same picture bit for bit"
    );
    let b = open_water(5, "").ping_sonar().clone();
    let differ = (a.intensity.iter().zip(&b.intensity))
        .filter(|(x, y)| x != y)
        .count();
    assert!(
        differ > a.intensity.len() / 2,
        "another seed, another speckle: {differ} of {} samples differ",
        a.intensity.len()
    );
}

#[test]
fn the_cable_shows_close_in_ahead_of_the_vehicle() {
    // The cable's far end held 6 m ahead and 0.5 m below the vehicle (an
    // anchor under water, as a clump weight would hold it): it lies
    // across the lower half of the fan, inside 6 m.
    let tether = "[tether]\nenabled = true\ndeployed_m = 6.5\nanchor_m = [0.0, -5.5, -6.0]\n";
    let with = open_water(4, tether).ping_sonar().clone();
    let without = open_water(4, "").ping_sonar().clone();
    let (beams, bins) = (with.beams, with.bins);
    // Energy in the centre beams (±10°) from 1 m to 5.5 m, where only the
    // cable can echo (the seabed is 15 m down, out of the fan there).
    let energy = |image: &roview_sensors::SonarImage| {
        let mut sum = 0.0f64;
        for beam in 0..beams {
            if image.beam_azimuth_rad(beam).to_degrees().abs() > 10.0 {
                continue;
            }
            for bin in 0..bins {
                let r = image.bin_range_m(bin);
                if (1.0..5.5).contains(&r) {
                    sum += f64::from(image.intensity[beam * bins + bin]);
                }
            }
        }
        sum
    };
    let (e_with, e_without) = (energy(&with), energy(&without));
    assert!(
        e_with > 20.0 * e_without,
        "cable echo {e_with:.3e} against open water's {e_without:.3e}"
    );
}

#[test]
fn each_vehicle_profile_carries_its_own_head() {
    let beams = |profile: &str| {
        let text = format!(
            "duration_s = 1.0\n[start]\nposition_m = [0.0, -5.0, 0.0]\n\
             [vehicle]\nprofile = \"{profile}\"\n[scene]\nseabed_depth_m = 20.0\n"
        );
        let scenario = Scenario::parse(&text, "p.toml").expect("a valid scenario");
        let mut dive = Dive::of_scenario(&scenario, DiveSetup::quiet("p.toml")).unwrap();
        dive.ping_sonar().beams
    };
    assert_eq!(beams("roview"), 256, "the inspection head");
    assert_eq!(beams("bluerov2"), 512, "an Oculus M750d's 512 beams");
}

/// A dive whose sonar pings on its worker thread (the game's) shows the
/// same pictures as one pinging on the dive's own thread: each ping is
/// the same pure function of the step's pose, the cable as it lay and the
/// ping's index, whichever thread makes it; and the fan a viewer asked
/// for comes drawn with it, the same to the byte as one drawn after.
#[test]
fn pings_on_the_worker_are_the_dives_own() {
    let carrying = |worker: bool| {
        let scenario = Scenario::parse(
            "duration_s = 2.0\n[ocean]\npreset = \"still\"\n[start]\nposition_m = [0.0, -5.0, 0.0]\n\
             [scene]\nseabed_depth_m = 20.0\n[[obstacle]]\nkind = \"pile\"\n\
             position_m = [0.5, -20.0, -6.0]\nradius_m = 0.4\nheight_m = 19.5\n\
             [[input]]\nt_s = 0.0\nsurge = 0.6\nyaw = 0.4\n",
            "turning.toml",
        )
        .expect("a valid scenario");
        let setup = DiveSetup {
            sonar: true,
            ..DiveSetup::quiet("turning.toml")
        };
        let mut dive = Dive::of_scenario(&scenario, setup).expect("a dive");
        if worker {
            let sonar = dive.sonar_mut().expect("carried");
            sonar.ping_on_worker().expect("a thread");
            sonar.draw_fans(FanViewer::Pilot, Some((160, 90)));
        }
        dive
    };
    let (mut own, mut worker) = (carrying(false), carrying(true));
    // 0.6 s: six pings while the vehicle turns and moves.
    for _ in 0..144 {
        own.step(None, None).expect("a step");
        worker.step(None, None).expect("a step");
        // Waiting for each ping keeps every one (none dropped).
        assert!(worker.sonar_mut().unwrap().settle(Duration::from_secs(60)));
    }
    let (a, b) = (own.sonar().unwrap(), worker.sonar().unwrap());
    assert_eq!(b.dropped(), 0);
    assert_eq!((a.pings(), b.pings()), (6, 6), "pings made");
    assert_eq!(a.latest(), b.latest(), "the same picture");
    let drawn = b.fan_rgba(160, 90).expect("a picture");
    assert!(matches!(drawn, Cow::Borrowed(_)), "drawn on the worker");
    assert_eq!(drawn, a.fan_rgba(160, 90).unwrap(), "the same fan");
}
