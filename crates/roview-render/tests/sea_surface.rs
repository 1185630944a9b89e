//! The drawn sea surface is the physics height field: seen straight down,
//! the surface's range gives a height within 1 cm of the ocean crate's
//! `surface_height_m` there; from below, Snell's window shows the sky
//! overhead and total internal reflection beyond the critical angle.

use glam::Vec3;
use roview_ocean::{Ocean, SeaPreset};
use roview_render::{Camera, RenderScene, Renderer, View};

#[test]
fn the_rendered_surface_height_is_the_ocean_crates() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let ocean = Ocean::new(SeaPreset::Inspection);
    for &(x, z, t) in &[
        (0.0f32, 0.0f32, 0.0f64),
        (7.3, -4.1, 3.7),
        (-12.0, 9.5, 11.2),
    ] {
        let mut scene = RenderScene::open_water(20.0);
        scene.swell = ocean.swell.clone();
        scene.time_s = t;
        scene.view = View::Range;
        let eye = Vec3::new(x, 4.0, z);
        scene.camera = Camera {
            position: eye,
            forward: Vec3::NEG_Y,
            up: Vec3::NEG_Z,
            fov_y_deg: 10.0,
        };
        // An odd size puts a pixel centre exactly on the optical axis.
        let f = r.render(&scene, 33, 33).unwrap();
        let range = f.range_m[16 * 33 + 16];
        let rendered = eye.y - range;
        let physics = ocean.surface_height_m(x as f64, z as f64, t) as f32;
        assert!(
            (rendered - physics).abs() < 0.01,
            "at ({x}, {z}, t={t}): drawn {rendered:.4} m, ocean {physics:.4} m"
        );
    }
}

#[test]
fn from_below_the_sky_shows_only_inside_snells_window() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let mut scene = RenderScene::open_water(35.0);
    scene.camera = Camera {
        position: Vec3::new(0.0, -3.0, 0.0),
        forward: Vec3::Y,
        up: Vec3::NEG_Z,
        fov_y_deg: 150.0,
    };
    let f = r.render(&scene, 65, 65).unwrap();
    let overhead = f.at(32, 32)[2];
    // 60° from the vertical is outside the 48.6° window: the surface mirrors the water.
    let px = 32 + (32.0 * (60f32.to_radians().tan() / 75f32.to_radians().tan())) as u32;
    let oblique = f.at(px, 32)[2];
    assert!(
        overhead > 1.5 * oblique,
        "window {overhead} vs beyond it {oblique}"
    );
}

/// The edge of Snell's window, px from the image centre, along `n`
/// azimuths of an upward view `f` of focal length `focal_px`: walking out
/// from the centre, the first radius (to a quarter pixel, bilinear) past
/// which the luminance stays within a tenth of the way from the totally
/// reflecting water beyond the edge to the window's middle. The rim is
/// soft (the surface's reflectance rises to 1 over the last degrees
/// before the critical angle), so the half-way point would move with the
/// brightness of the sky seen at the rim; the last tenth lies within a
/// fraction of a degree of where the transmission ends.
fn window_edge_radii(f: &roview_render::Frame, focal_px: f32, n: usize) -> Vec<f32> {
    let lum = |x: f32, y: f32| {
        let (x0, y0) = (x.floor(), y.floor());
        let (tx, ty) = (x - x0, y - y0);
        let p = |dx: f32, dy: f32| {
            let q = f.at((x0 + dx) as u32, (y0 + dy) as u32);
            0.2126 * q[0] + 0.7152 * q[1] + 0.0722 * q[2]
        };
        (p(0.0, 0.0) * (1.0 - tx) + p(1.0, 0.0) * tx) * (1.0 - ty)
            + (p(0.0, 1.0) * (1.0 - tx) + p(1.0, 1.0) * tx) * ty
    };
    let c = (f.width as f32 - 1.0) / 2.0;
    // The flat surface's window: 48.6° from the vertical.
    let r0 = focal_px * (1.0f32 / 1.333).asin().tan();
    let at = |a: f32, r: f32| lum(c + r * a.cos(), c + r * a.sin());
    (0..n)
        .map(|k| {
            let a = k as f32 / n as f32 * std::f32::consts::TAU;
            let inside = (1..=8).map(|i| at(a, 0.05 * i as f32 * r0)).sum::<f32>() / 8.0;
            let beyond = (0..8)
                .map(|i| at(a, (1.35 + 0.02 * i as f32) * r0))
                .sum::<f32>()
                / 8.0;
            let half = beyond + 0.1 * (inside - beyond);
            let steps: Vec<f32> = (0..)
                .map(|i| 0.5 * r0 + 0.25 * i as f32)
                .take_while(|r| *r < 1.5 * r0)
                .collect();
            steps
                .iter()
                .position(|&r| {
                    steps
                        .iter()
                        .filter(|&&s| s >= r)
                        .take(8)
                        .all(|&s| at(a, s) < half)
                })
                .map_or(f32::NAN, |i| steps[i])
        })
        .collect()
}

/// Straight up from 3 m down in 35 m water under `preset`'s sea at
/// t = 7 s, 513 px square over 120°: the frame and its focal length, px.
fn looking_up(r: &Renderer, preset: SeaPreset) -> (roview_render::Frame, f32) {
    let size = 513u32;
    let fov_deg = 120.0f32;
    let mut scene = RenderScene::open_water(35.0);
    scene.swell = Ocean::new(preset).swell;
    scene.time_s = 7.0;
    scene.camera = Camera {
        position: Vec3::new(0.0, -3.0, 0.0),
        forward: Vec3::Y,
        up: Vec3::NEG_Z,
        fov_y_deg: fov_deg,
    };
    let focal_px = (size as f32 / 2.0) / (fov_deg / 2.0).to_radians().tan();
    (r.render(&scene, size, size).unwrap(), focal_px)
}

/// Snell's window in a swell is not a perfect circle: the swell and its
/// ripples tilt the surface a few degrees (the inspection preset's waves
/// have slopes k·A of 0.017–0.021, the ripples about 0.02 rms), and a
/// tilt α moves the window's edge by about α from the critical angle of
/// 48.6° (n = 1.333), which on the image is a relative change of the
/// edge's radius of α / (sin θ cos θ) ≈ 2α: 1° of tilt moves it 3.5%.
/// So round the window the edge's radius varies by more than 4% (peak to
/// peak over its mean) in the inspection swell, while on a still sea it
/// is a circle to within 2% (a pixel of the 160-px radius is 0.6%), and
/// both stay within a few degrees of 48.6°.
#[test]
fn snells_window_is_distorted_by_the_swell() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let edge = |preset: SeaPreset| {
        let (f, focal_px) = looking_up(&r, preset);
        let radii = window_edge_radii(&f, focal_px, 72);
        assert!(
            radii.iter().all(|r| r.is_finite()),
            "{preset:?}: an edge on every azimuth: {radii:?}"
        );
        let mean = radii.iter().sum::<f32>() / radii.len() as f32;
        let spread = radii.iter().copied().fold(f32::MIN, f32::max)
            - radii.iter().copied().fold(f32::MAX, f32::min);
        let angle_deg = (mean / focal_px).atan().to_degrees();
        (spread / mean, angle_deg)
    };
    let (still, still_deg) = edge(SeaPreset::Still);
    let (swell, swell_deg) = edge(SeaPreset::Inspection);
    eprintln!(
        "Snell's window: still {:.1}% at {still_deg:.1}°, inspection swell {:.1}% at {swell_deg:.1}°",
        100.0 * still,
        100.0 * swell
    );
    assert!(
        still < 0.02,
        "a still sea's window is a circle: its edge varies {:.1}%",
        100.0 * still
    );
    assert!(
        swell > 0.04,
        "the swell distorts the window: its edge varies only {:.1}%",
        100.0 * swell
    );
    for (deg, what) in [(still_deg, "still"), (swell_deg, "swell")] {
        assert!(
            (deg - 48.6).abs() < 4.0,
            "{what}: the window's edge at {deg:.1}° from the vertical, not near 48.6°"
        );
    }
}

/// Unpolarised Fresnel transmittance from water (n = 1.333) into air at
/// `theta_deg` from the normal (Hecht, Optics, §4.6): 0 beyond the
/// critical angle.
fn fresnel_transmittance_water_to_air(theta_deg: f64) -> f64 {
    let n = 1.333f64;
    let (sin_i, cos_i) = theta_deg.to_radians().sin_cos();
    let sin_t = n * sin_i;
    if sin_t >= 1.0 {
        return 0.0;
    }
    let cos_t = (1.0 - sin_t * sin_t).sqrt();
    let rs = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    let rp = (cos_i - n * cos_t) / (cos_i + n * cos_t);
    1.0 - 0.5 * (rs * rs + rp * rp)
}

/// Looking up through a still surface, the window's rim fades as the
/// surface's reflectance rises toward the critical angle, as Fresnel's
/// equations have it: the light let through at 46° and at 48.3° from the
/// vertical, over that at 40° (above what the totally reflecting water
/// beyond the rim shows), within 0.15 of Fresnel's ratios (0.86 and
/// 0.48; the sky seen through the rim is not quite as bright as at 40°).
/// A rim cut off hard at the critical angle lets nearly all of it through
/// at 48.3°.
#[test]
fn snells_windows_rim_fades_as_fresnel_has_it() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let (f, focal_px) = looking_up(&r, SeaPreset::Still);
    let c = (f.width as f32 - 1.0) / 2.0;
    // Mean luminance at `deg` from the vertical over four azimuths.
    let at = |deg: f64| {
        let radius = focal_px * (deg as f32).to_radians().tan();
        (0..4)
            .map(|k| {
                let a = k as f32 * std::f32::consts::FRAC_PI_2 + 0.3;
                let q = f.at(
                    (c + radius * a.cos()).round() as u32,
                    (c + radius * a.sin()).round() as u32,
                );
                f64::from(0.2126 * q[0] + 0.7152 * q[1] + 0.0722 * q[2])
            })
            .sum::<f64>()
            / 4.0
    };
    let reflected = at(55.0);
    let through = |deg: f64| (at(deg) - reflected) / (at(40.0) - reflected);
    for deg in [46.0, 48.3] {
        let expected =
            fresnel_transmittance_water_to_air(deg) / fresnel_transmittance_water_to_air(40.0);
        let got = through(deg);
        assert!(
            (got - expected).abs() < 0.15,
            "at {deg}° the surface lets through {got:.2} of what it does at 40°; Fresnel {expected:.2}"
        );
    }
}

/// Under an overhang (a deck or a quay standing just clear of the water)
/// the water's veil is shaded, and the shade must vary smoothly with the
/// direction looked in: tilting the camera by a tenth of a degree moves
/// the picture of the surface seen from below by a fraction of a pixel
/// and changes no pixel by more than a few percent. The water volume
/// took the daylight of its march's points beyond the surface, in the
/// air, as open sky (1) and just under it as the overhang's shade (0), so
/// each range slice flipped from one to the other where its point
/// crossed the sea level: stair-stepped bands one water texel high that
/// crawled as the camera turned.
#[test]
fn the_veil_under_an_overhang_has_no_bands() {
    // A deck 0.1–1 m above the sea over z > 1 m, on a wall that stands
    // in the water at its far edge (structure shades the daylight where
    // it reaches under the sea).
    let overhang = || {
        let mut deck = (*roview_render::box_render_mesh(
            Vec3::new(0.0, 0.55, 16.0),
            Vec3::new(30.0, 0.45, 15.0),
            roview_render::Material::Concrete,
        ))
        .clone();
        let wall = roview_render::box_render_mesh(
            Vec3::new(0.0, -2.0, 30.5),
            Vec3::new(30.0, 2.5, 0.5),
            roview_render::Material::Concrete,
        );
        let base = deck.positions.len() as u32;
        deck.positions.extend(&wall.positions);
        deck.normals.extend(&wall.normals);
        deck.niche.extend(&wall.niche);
        deck.triangles
            .extend(wall.triangles.iter().map(|t| t.map(|i| i + base)));
        std::sync::Arc::new(deck)
    };
    let r = Renderer::new_headless().expect("a graphics adapter");
    let (w, h) = (256u32, 144u32);
    let frame_at = |pitch_deg: f32, deck: bool| {
        let mut scene = RenderScene::open_water(15.0);
        scene.snow = false;
        if deck {
            scene.meshes = vec![overhang()];
        }
        let p = pitch_deg.to_radians();
        scene.camera = Camera {
            position: Vec3::new(0.0, -2.3, -1.0),
            forward: Vec3::new(0.0, p.sin(), p.cos()),
            up: Vec3::Y,
            fov_y_deg: 60.0,
        };
        r.render(&scene, w, h).expect("a frame")
    };
    let lum = |p: &[f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    // The surface seen from below, 8–16 m off under the deck: the frame's
    // upper third.
    let rows = (h / 3) as usize * w as usize;
    let mean =
        |f: &roview_render::Frame| f.radiance[..rows].iter().map(lum).sum::<f32>() / rows as f32;
    let (a, b) = (frame_at(6.0, true), frame_at(6.1, true));
    let open = mean(&frame_at(6.0, false));
    // Not vacuous: the deck shades the water under it.
    assert!(
        mean(&a) < 0.95 * open,
        "the deck shades the veil: {} vs {open} in the open",
        mean(&a)
    );
    let worst = a.radiance[..rows]
        .iter()
        .zip(&b.radiance[..rows])
        .map(|(p, q)| (lum(p) - lum(q)).abs() / lum(p).max(1e-6))
        .fold(0.0f32, f32::max);
    // 0.5% smooth; 10% with the bands.
    assert!(
        worst < 0.02,
        "a 0.1° tilt changed a pixel by {:.1}%",
        100.0 * worst
    );
}
