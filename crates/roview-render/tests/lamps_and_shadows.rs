//! The side accents cast soft shadows: a wall behind an obstacle is darker
//! where the obstacle hides a side lamp, unless shadows are off. In turbid
//! water the beams show as light scattered along the view ray, and the low
//! preset does without them. A surface the lamps light at a grazing angle
//! does not shadow itself (no acne).

use glam::Vec3;
use roview_render::{Lamp, Material, Quality, RenderScene, Renderer, box_render_mesh};

const SIZE: u32 = 64;

fn wall_scene(occluder: bool, shadows: bool) -> RenderScene {
    let mut scene = RenderScene::open_water(25.0);
    let c = scene.camera.position;
    scene.daylight = 0.05;
    scene.shadows = shadows;
    scene.meshes = vec![box_render_mesh(
        c + Vec3::new(0.0, 0.0, -3.2),
        Vec3::new(4.0, 4.0, 0.1),
        Material::Concrete,
    )];
    if occluder {
        scene.meshes.push(box_render_mesh(
            c + Vec3::new(1.0, 0.0, -1.0),
            Vec3::splat(0.15),
            Material::Concrete,
        ));
    }
    // One side accent off to starboard, pointing ahead.
    scene.side_lamps = vec![Lamp {
        position: c + Vec3::new(1.0, 0.0, 0.0),
        axis: Vec3::NEG_Z,
        half_angle_deg: 25.0,
        intensity: 8.0,
    }];
    scene
}

#[test]
fn a_side_lamp_shadows_what_lies_behind_an_obstacle() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    // The wall point (1, 0, −3.1) relative to the camera, seen past the obstacle.
    let x = ((1.0f32 / 3.1) / 30f32.to_radians().tan() * 0.5 + 0.5) * SIZE as f32;
    let (px, py) = (x as u32, SIZE / 2);
    let lit = r
        .render(&wall_scene(false, true), SIZE, SIZE)
        .unwrap()
        .at(px, py)[1];
    let shadowed = r
        .render(&wall_scene(true, true), SIZE, SIZE)
        .unwrap()
        .at(px, py)[1];
    let unshadowed = r
        .render(&wall_scene(true, false), SIZE, SIZE)
        .unwrap()
        .at(px, py)[1];
    assert!(shadowed < 0.6 * lit, "shadow {shadowed} vs lit {lit}");
    assert!(
        (unshadowed - lit).abs() < 0.05 * lit,
        "shadows off: {unshadowed} vs {lit}"
    );
}

#[test]
fn beams_show_in_turbid_water_and_the_low_preset_skips_them() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let mut scene = RenderScene::open_water(5.0);
    scene.daylight = 0.05;
    scene.camera.position.y = -10.0;
    scene.lamp = Some(Lamp {
        position: scene.camera.position,
        axis: Vec3::new(-0.6, 0.0, -1.0),
        half_angle_deg: 15.0,
        intensity: 20.0,
    });
    let f = r.render(&scene, SIZE, SIZE).unwrap();
    let (beam, dark) = (f.at(12, 32)[1], f.at(56, 32)[1]);
    assert!(beam > 1.5 * dark, "beam {beam} vs dark water {dark}");
    scene.quality = Quality::Low;
    let f = r.render(&scene, SIZE, SIZE).unwrap();
    assert!(
        (f.at(12, 32)[1] - f.at(56, 32)[1]).abs() < 0.02 * dark.max(1e-6) + 1e-6,
        "no beams at low quality"
    );
}

/// The water scatters forward (Petzold's particles, g = 0.924): a beam
/// shining toward the camera glows far more than the same beam shining
/// away from it, although its brightest stretch lies farther off, behind
/// more water. An isotropic phase function would rank them the other way.
#[test]
fn beams_scatter_forward_not_back() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let glow = |position: Vec3, axis: Vec3| {
        let mut scene = RenderScene::open_water(5.0);
        scene.daylight = 0.05;
        scene.camera.position.y = -10.0;
        let c = scene.camera.position;
        let dark = r.render(&scene, SIZE, SIZE).unwrap();
        scene.lamp = Some(Lamp {
            position: c + position,
            axis: axis.normalize(),
            half_angle_deg: 15.0,
            intensity: 20.0,
        });
        let lit = r.render(&scene, SIZE, SIZE).unwrap();
        (0..SIZE * SIZE)
            .map(|i| (lit.radiance[i as usize][1] - dark.radiance[i as usize][1]) as f64)
            .sum::<f64>()
    };
    // The same stretch of water, z from 0 to −4 m, 1 m to the side.
    let away = glow(Vec3::new(1.0, 0.0, 0.0), Vec3::new(-0.25, 0.0, -1.0));
    let toward = glow(Vec3::new(0.0, 0.0, -4.0), Vec3::new(0.25, 0.0, 1.0));
    assert!(away > 0.0, "the beam shining away still shows: {away}");
    assert!(
        toward > 3.0 * away,
        "forward scatter {toward:.4} against backscatter {away:.4}"
    );
}

/// A hull's bottom the lamps light at a grazing angle has nothing between
/// it and them, so shadows on or off it is lit the same: no acne (the
/// dark stripes a texel apart that a shadow map's own depth steps cast on
/// the surface that drew it, where the depth bias is smaller than the
/// surface's depth slope across a texel). Seen on the tug's bilge under
/// the lamps at a metre, in stripes across the whole picture at the low
/// preset (256² map, one hard tap) and finer at medium.
#[test]
fn plating_lit_at_a_grazing_angle_casts_no_shadow_on_itself() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    for quality in [Quality::Low, Quality::Medium] {
        let lit = |shadows: bool| {
            let mut scene = RenderScene::open_water(25.0);
            scene.daylight = 0.02;
            scene.quality = quality;
            scene.shadows = shadows;
            scene.post = false;
            let c = scene.camera.position;
            // A flat bottom 0.25 m over the camera, which looks ahead and
            // 8.5° up: lit and seen a few degrees to 25° off the plating.
            scene.meshes = vec![box_render_mesh(
                c + Vec3::new(0.0, 0.35, -4.0),
                Vec3::new(4.0, 0.1, 4.0),
                Material::PaintedSteel,
            )];
            let forward = Vec3::new(0.0, 0.15, -1.0).normalize();
            scene.camera.forward = forward;
            scene.mount_lamp_rig(c, forward);
            r.render_display(&scene, 256, 144).unwrap().rgba
        };
        let (on, off) = (lit(true), lit(false));
        // The plating's pixels (the upper half of the picture) the lamps
        // light.
        let grey = |p: &[u8]| 0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32;
        let d: Vec<f32> = on
            .chunks(4)
            .zip(off.chunks(4))
            .take(256 * 60)
            .filter(|(_, b)| grey(b) > 20.0)
            .map(|(a, b)| (grey(a) - grey(b)).abs())
            .collect();
        assert!(
            d.len() > 256 * 30,
            "{quality:?}: the plating fills {} px",
            d.len()
        );
        let mean = d.iter().sum::<f32>() / d.len() as f32;
        let dark = d.iter().filter(|&&x| x > 8.0).count() as f32 / d.len() as f32;
        assert!(
            mean < 1.0 && dark < 0.01,
            "{quality:?}: shadows on against off, mean {mean:.2} grey levels, {:.1}% of pixels 8 or more darker",
            100.0 * dark
        );
    }
}
