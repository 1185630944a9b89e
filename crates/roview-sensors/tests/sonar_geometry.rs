//! The imaging sonar puts echoes where geometry says: a pile at its range
//! and bearing, a flat seabed's returns between the ranges the sonar's
//! tilt and altitude predict, and an acoustic shadow behind a pile. These
//! pin the frame conventions (beam 0 at port, bearings positive to
//! starboard, the mount's tilt downward) as much as the model.

use glam::{Quat, Vec3};
use parry3d::math::Pose;
use parry3d::shape::SharedShape;
use roview_ocean::frames::{world_from_body_rotation, world_from_compass};
use roview_sensors::{
    AcousticMaterial, ImagingSonar, ParryAcousticScene, SonarImage, SonarParameters, SonarPose,
};

/// A sonar at `position` heading `heading_deg` (compass) with its
/// boresight `tilt_down_deg` below the horizontal, no roll.
fn pose(position: Vec3, heading_deg: f64, tilt_down_deg: f64) -> SonarPose {
    SonarPose {
        position_m: position,
        world_from_sonar: world_from_body_rotation(
            0.0,
            -tilt_down_deg.to_radians(),
            heading_deg.to_radians(),
        )
        .as_quat(),
    }
}

/// A horizontal unit vector toward a compass bearing, world frame.
fn toward(bearing_deg: f64) -> Vec3 {
    world_from_compass(bearing_deg.to_radians()).as_vec3()
}

fn sonar() -> ImagingSonar {
    ImagingSonar::new(SonarParameters::default()).expect("defaults are valid")
}

/// Mean intensity the receiver noise alone leaves in a sample.
fn noise_level(p: &SonarParameters) -> f32 {
    10f32.powf((p.gain_db + p.noise_floor_db) / 10.0)
}

/// Sum of beams `beam - 1 ..= beam + 1` at one bin (speckle averages down).
fn three_beam_sum(image: &SonarImage, beam: usize, bin: usize) -> f32 {
    (beam.saturating_sub(1)..=(beam + 1).min(image.beams - 1))
        .map(|b| image.at(b, bin))
        .sum()
}

#[test]
fn pile_appears_within_one_bin_and_one_beam_of_its_geometry() {
    let sonar = sonar();
    let origin = Vec3::new(3.0, -10.0, 4.0);
    let radius_m = 0.3;
    for (case, &(range_m, bearing_deg)) in
        [(5.0f32, 0.0f64), (12.0, 25.0), (30.0, -50.0), (20.0, 60.0)]
            .iter()
            .enumerate()
    {
        let heading_deg = 40.0;
        let centre = origin + toward(heading_deg + bearing_deg) * range_m;
        let mut scene = ParryAcousticScene::new();
        scene.push(
            Pose::from_translation(centre),
            SharedShape::cylinder(15.0, radius_m),
            AcousticMaterial::Steel,
        );
        let image = sonar.ping(&scene, &pose(origin, heading_deg, 0.0), 7, case as u64);
        let expected_beam = image
            .beam_of_azimuth((bearing_deg as f32).to_radians())
            .expect("inside the fan");
        let face_m = range_m - radius_m;
        let expected_bin = image.bin_of_range(face_m).expect("inside the range");

        // Bearing: the intensity-weighted centroid of the beams near the
        // pile's range (robust to speckle, which picks a random maximum).
        let window = expected_bin.saturating_sub(3)..(expected_bin + 8).min(image.bins);
        let beam_energy: Vec<f32> = (0..image.beams)
            .map(|b| window.clone().map(|i| image.at(b, i)).sum())
            .collect();
        // Beams holding ten times what the noise alone leaves there: the
        // noise in every other beam would pull the centroid to the middle.
        let noise_in_window = noise_level(sonar.parameters()) * window.len() as f32;
        let echoes = || {
            beam_energy
                .iter()
                .enumerate()
                .filter(|(_, e)| **e > 10.0 * noise_in_window)
        };
        let total: f32 = echoes().map(|(_, e)| e).sum();
        let centroid = echoes().map(|(b, e)| b as f32 * e).sum::<f32>() / total;
        assert!(
            (centroid - expected_beam as f32).abs() <= 1.0,
            "case {case}: echo centred on beam {centroid:.2}, geometry says {expected_beam}"
        );

        // Range: the nearest bin holding a tenth of the peak, summed over
        // the three beams at the bearing.
        let profile: Vec<f32> = (0..image.bins)
            .map(|i| three_beam_sum(&image, expected_beam, i))
            .collect();
        let peak = profile.iter().cloned().fold(0.0, f32::max);
        let first = profile
            .iter()
            .position(|&v| v >= 0.1 * peak)
            .expect("an echo");
        assert!(
            first.abs_diff(expected_bin) <= 1,
            "case {case}: face in bin {first} ({:.2} m), geometry says {expected_bin} ({face_m:.2} m)",
            image.bin_range_m(first)
        );
    }
}

/// The first and last seabed return in each beam, by geometry. A ray at
/// azimuth θ and elevation φ (up +) in the sonar frame, boresight tilted
/// τ down, descends at sin(depression) = sin τ cos θ cos φ − cos τ sin φ
/// (the z row of the tilt applied to (cos φ cos θ, cos φ sin θ, −sin φ));
/// it meets a seabed h below at r = h / that. The lower edge φ = −v/2
/// gives the first return, r = h / (sin τ cos θ cos(v/2) + cos τ sin(v/2))
/// (on the boresight h / sin(τ + v/2)); the upper edge the last.
fn seabed_edge_m(h_m: f32, tilt_rad: f32, half_v_rad: f32, azimuth_rad: f32, upper: bool) -> f32 {
    let s = if upper { -1.0 } else { 1.0 };
    let down = tilt_rad.sin() * azimuth_rad.cos() * half_v_rad.cos()
        + s * tilt_rad.cos() * half_v_rad.sin();
    if down > 0.0 {
        h_m / down
    } else {
        f32::INFINITY
    }
}

fn seabed_scene(top_y_m: f32) -> ParryAcousticScene {
    let mut scene = ParryAcousticScene::new();
    scene.push(
        Pose::from_translation(Vec3::new(0.0, top_y_m - 1.0, 0.0)),
        SharedShape::cuboid(200.0, 1.0, 200.0),
        AcousticMaterial::Sand,
    );
    scene
}

#[test]
fn flat_seabed_returns_start_and_end_where_tilt_and_altitude_put_them() {
    let sonar = sonar();
    let p = sonar.parameters().clone();
    let half_v = 0.5 * p.fov_v_deg.to_radians();
    // (altitude m, tilt deg, check the far edge too): the far edge of the
    // first lies at 28.8 m on the boresight, where a sand return grazing
    // at 10° is under the noise.
    for &(h_m, tilt_deg, far_edge) in &[(5.0f32, 20.0f32, false), (3.0, 30.0, true)] {
        let scene = seabed_scene(-20.0);
        let image = sonar.ping(
            &scene,
            &pose(Vec3::new(0.0, -20.0 + h_m, 0.0), 123.0, tilt_deg.into()),
            11,
            0,
        );
        let threshold = 10.0 * 3.0 * noise_level(&p);
        let (mut checked, mut far_checked) = (0, 0);
        let beam_rad = image.fov_h_rad / image.beams as f32;
        for beam in (8..image.beams - 8).step_by(8) {
            // The three beams summed span 1.5 beam widths either side of
            // this one's centre: the band's first return comes from its
            // edge nearest the boresight, its last from the farthest.
            let az = image.beam_azimuth_rad(beam).abs();
            let (az_near, az_far) = ((az - 1.5 * beam_rad).max(0.0), az + 1.5 * beam_rad);
            let tilt = tilt_deg.to_radians();
            let near_m = seabed_edge_m(h_m, tilt, half_v, az_near, false);
            let Some(near_bin) = image.bin_of_range(near_m) else {
                continue;
            };
            let lit: Vec<usize> = (0..image.bins)
                .filter(|&i| three_beam_sum(&image, beam, i) > threshold)
                .collect();
            let first = *lit.first().expect("seabed echo");
            assert!(
                first.abs_diff(near_bin) <= 1,
                "h {h_m} m, tilt {tilt_deg}°, beam {beam}: first return in bin {first} ({:.2} m), \
                 geometry says {near_bin} ({near_m:.2} m)",
                image.bin_range_m(first)
            );
            let far_m = seabed_edge_m(h_m, tilt, half_v, az_far, true);
            // Beyond ~11 m a return grazing at ~15° nears the noise, and
            // its last bins above the threshold end short of the geometry.
            if far_edge && far_m < 11.0 {
                let far_bin = image.bin_of_range(far_m).expect("far edge in range");
                let last = *lit.last().expect("seabed echo");
                assert!(
                    last.abs_diff(far_bin) <= 1,
                    "h {h_m} m, tilt {tilt_deg}°, beam {beam}: last return in bin {last} \
                     ({:.2} m), geometry says {far_bin} ({far_m:.2} m)",
                    image.bin_range_m(last)
                );
                far_checked += 1;
            }
            checked += 1;
        }
        assert!(checked >= 20, "only {checked} beams saw the seabed");
        assert!(
            !far_edge || far_checked >= 5,
            "only {far_checked} far edges checked"
        );
    }
}

#[test]
fn plate_behind_a_pile_is_shadowed_behind_the_piles_bearing() {
    let sonar = sonar();
    let p = sonar.parameters().clone();
    let origin = Vec3::new(0.0, -10.0, 0.0);
    let heading_deg = 270.0;
    let (pile_m, pile_radius_m, plate_m) = (8.0f32, 0.5f32, 20.0f32);
    let mut scene = ParryAcousticScene::new();
    scene.push(
        Pose::from_translation(origin + toward(heading_deg) * pile_m),
        SharedShape::cylinder(15.0, pile_radius_m),
        AcousticMaterial::Steel,
    );
    // A concrete wall square to the boresight, 30 m wide and 20 m tall.
    let facing = Quat::from_rotation_arc(Vec3::Z, -toward(heading_deg));
    scene.push(
        Pose::from_parts(origin + toward(heading_deg) * (plate_m + 0.25), facing),
        SharedShape::cuboid(15.0, 10.0, 0.25),
        AcousticMaterial::Concrete,
    );
    let image = sonar.ping(&scene, &pose(origin, heading_deg, 0.0), 3, 0);

    let shadow_half_rad = (pile_radius_m / pile_m).asin();
    let beam_rad = image.fov_h_rad / image.beams as f32;
    let plate_bins =
        image.bin_of_range(plate_m - 0.2).unwrap()..=image.bin_of_range(plate_m + 1.0).unwrap();
    let mean_over = |beams: &[usize]| {
        let n = beams.len() * plate_bins.clone().count();
        beams
            .iter()
            .flat_map(|&b| plate_bins.clone().map(move |i| (b, i)))
            .map(|(b, i)| image.at(b, i))
            .sum::<f32>()
            / n as f32
    };
    let shadowed: Vec<usize> = (0..image.beams)
        .filter(|&b| image.beam_azimuth_rad(b).abs() < shadow_half_rad - beam_rad)
        .collect();
    let lit: Vec<usize> = (0..image.beams)
        .filter(|&b| {
            (8f32.to_radians()..15f32.to_radians()).contains(&image.beam_azimuth_rad(b).abs())
        })
        .collect();
    assert!(
        shadowed.len() >= 8,
        "{} beams in the shadow",
        shadowed.len()
    );
    let (in_shadow, in_light) = (mean_over(&shadowed), mean_over(&lit));
    assert!(
        in_shadow < 0.01 * in_light,
        "plate behind the pile {in_shadow:e}, beside it {in_light:e}"
    );
    assert!(
        in_shadow < 3.0 * noise_level(&p),
        "the shadow holds {in_shadow:e}, more than the noise {:e}",
        noise_level(&p)
    );
    // The pile itself is bright on the same beams.
    let pile_bin = image.bin_of_range(pile_m - pile_radius_m).unwrap();
    let pile_echo: f32 = shadowed
        .iter()
        .map(|&b| {
            (pile_bin..pile_bin + 4)
                .map(|i| image.at(b, i))
                .sum::<f32>()
        })
        .sum::<f32>()
        / shadowed.len() as f32;
    assert!(pile_echo > 100.0 * in_shadow, "pile {pile_echo:e}");
}

#[test]
fn fan_puts_the_apex_at_the_bottom_and_the_echo_up_the_boresight() {
    let sonar = sonar();
    let origin = Vec3::new(0.0, -10.0, 0.0);
    let mut scene = ParryAcousticScene::new();
    // A wall across the whole fan at 20 m, half the 40 m range.
    scene.push(
        Pose::from_translation(origin + toward(0.0) * 20.25),
        SharedShape::cuboid(200.0, 30.0, 0.25),
        AcousticMaterial::Steel,
    );
    let image = sonar.ping(&scene, &pose(origin, 0.0, 0.0), 5, 0);
    let (w, h) = (200u32, 120u32);
    let fan = image.fan_rgba(w, h);
    let px = |x: u32, y: u32| {
        let o = ((y * w + x) * 4) as usize;
        [fan[o], fan[o + 1], fan[o + 2], fan[o + 3]]
    };
    // The fan's radius: here the width limits it, (w/2 − 1)/sin 65° ≈ 109 px
    // against the 118 px the height allows.
    let radius_px = (0.5 * w as f32 - 1.0) / 65f32.to_radians().sin();
    let wall_y = (h as f32 - 1.0 - 0.5 * radius_px) as u32;
    let column: Vec<[u8; 4]> = (wall_y - 3..=wall_y + 3).map(|y| px(w / 2, y)).collect();
    assert!(
        column.iter().any(|c| c[0] > 150),
        "no bright wall on the boresight near row {wall_y}: {column:?}"
    );
    assert!(
        column.iter().all(|c| c[0] >= c[1] && c[1] >= c[2]),
        "copper hues"
    );
    assert_eq!(px(2, 2), [0, 0, 0, 255], "outside the fan is black");
    assert_eq!(fan.len(), (w * h * 4) as usize);
}

/// A sonar a quarter of a metre over a flat floor, looking level, meets it
/// at grazing angles under 5° from 3 m on. Its rays cross the 20°
/// vertical field 0.6° apart, and each spreads its echo over the range
/// its footprint covers, so the floor is one continuous return that
/// fades with range, not a band per ray: averaged over every beam (the
/// speckle of ~250 samples), no bin from 3 to 6 m falls below 70% of the
/// mean of the twelve round it. (With a first-order footprint capped at
/// 85° from the normal the bins between rays were empty; with the exact
/// footprint but one echo a ray, a staircase left bins at 42%.)
#[test]
fn a_floor_seen_at_grazing_incidence_is_continuous_not_banded() {
    let sonar = sonar();
    let scene = seabed_scene(-8.0);
    let image = sonar.ping(&scene, &pose(Vec3::new(0.0, -7.75, 0.0), 30.0, 0.0), 5, 0);
    let mean_at = |bin: usize| -> f32 {
        (0..image.beams).map(|b| image.at(b, bin)).sum::<f32>() / image.beams as f32
    };
    let (lo, hi) = (
        image.bin_of_range(3.0).expect("in range"),
        image.bin_of_range(6.0).expect("in range"),
    );
    let means: Vec<f32> = (lo - 6..=hi + 6).map(mean_at).collect();
    let noise = noise_level(sonar.parameters());
    let mut worst = f32::INFINITY;
    for i in 6..means.len() - 6 {
        let around = (means[i - 6..=i + 6].iter().sum::<f32>() - means[i]) / 12.0;
        assert!(
            around > 3.0 * noise,
            "the floor is under the noise at bin {}",
            lo + i - 6
        );
        worst = worst.min(means[i] / around);
    }
    assert!(worst > 0.7, "a bin at {worst:.2} of its neighbours: banded");
}
