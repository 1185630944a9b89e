//! The shipped sonar drill: in 5 m water the tug lies far out of the
//! camera's sight from where the ROV goes in, and the sonar finds it
//! where the geometry puts it once the pilot turns towards it.

use std::path::Path;

use glam::Vec3;
use roview_dive::{Dive, DiveSetup};
use roview_sim::Scenario;
use roview_vessel::HarbourPart;

fn drill() -> Scenario {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios/sonar-drill.toml");
    Scenario::load(&path).expect("the drill loads")
}

/// The nearest distance from `point_m` to the tug (its hull and what
/// hangs off it: rudder, propeller), m.
fn to_hull_m(dive: &Dive, point_m: Vec3) -> f32 {
    let harbour = dive.sim().harbour().expect("the drill has a vessel");
    (harbour.colliders().iter())
        .filter(|(part, ..)| matches!(part, HarbourPart::Hull | HarbourPart::Component))
        .map(|(_, pose, shape)| shape.distance_to_point(pose, point_m, true))
        .fold(f32::INFINITY, f32::min)
}

#[test]
fn the_drill_starts_out_of_sight_of_the_hull() {
    let scenario = drill();
    assert_eq!(scenario.visibility_m, 5.0, "the drill is a murky one");
    let dive = Dive::of_scenario(&scenario, DiveSetup::quiet("sonar-drill.toml")).unwrap();
    let start = dive.sim().vehicle_state().position_m.as_vec3();
    let range_m = to_hull_m(&dive, start);
    // Nothing shows on the camera past about the visibility; the sonar's
    // default 40 m reaches it.
    assert!(
        range_m > 4.0 * scenario.visibility_m as f32 && range_m < 38.0,
        "the hull is {range_m:.1} m from the start"
    );
}

#[test]
fn turned_to_the_tug_the_sonar_shows_its_stern_at_its_range() {
    let mut scenario = drill();
    scenario.start.heading_deg = 90.0;
    let mut dive = Dive::of_scenario(&scenario, DiveSetup::quiet("sonar-drill.toml")).unwrap();
    let start = dive.sim().vehicle_state().position_m.as_vec3();
    let range_m = to_hull_m(&dive, start);
    let image = dive.ping_sonar().clone();
    // The strongest echo beyond 10 m to starboard: the tug's stern gear
    // and fouled hull. (To
    // port the quay face runs 2.5 m off, parallel to the track: a bright
    // straight line up the fan, as a wall alongside is on a real
    // sonar; the harbour mud is dim.)
    let (beam, bin) = (0..image.beams)
        .filter(|beam| image.beam_azimuth_rad(*beam) > 0.0)
        .flat_map(|beam| (0..image.bins).map(move |bin| (beam, bin)))
        .filter(|(_, bin)| image.bin_range_m(*bin) > 10.0)
        .max_by(|a, b| image.at(a.0, a.1).total_cmp(&image.at(b.0, b.1)))
        .unwrap();
    let echo_m = image.bin_range_m(bin);
    assert!(
        echo_m > range_m - 0.5 && echo_m < range_m + 2.0,
        "strongest echo at {echo_m:.1} m, the tug's nearest point {range_m:.1} m away"
    );
    // The tug's centreline is 5 m to starboard of the quay-side start:
    // its stern spans the bearings from dead ahead to about 20° starboard.
    // And it stands out: brighter than anything else out there on that
    // side by far.
    let bearing_deg = image.beam_azimuth_rad(beam).to_degrees();
    assert!(
        (0.0..25.0).contains(&bearing_deg),
        "the echo is at {bearing_deg:.1}°"
    );
}
