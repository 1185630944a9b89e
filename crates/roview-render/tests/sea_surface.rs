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
