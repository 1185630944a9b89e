//! The post pass turns linear radiance into display colour: it is off in
//! calibration scenes, and on it darkens the corners (vignette) and adds
//! zero-mean grain to a flat field of water, deterministically per frame.

use roview_render::{RenderScene, Renderer};

fn luma(p: &[u8]) -> f32 {
    0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
}

#[test]
fn post_vignettes_grains_and_is_repeatable() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let (w, h) = (96u32, 64u32);
    let mut scene = RenderScene::open_water(15.0);
    // Look down at open water: a flat field (no surface in view).
    scene.camera.forward = glam::Vec3::new(0.0, -1.0, -0.2);
    assert!(
        r.render(&scene, w, h).unwrap().display.is_none(),
        "off by default in calibration scenes"
    );
    scene.post = true;
    let a = r.render(&scene, w, h).unwrap();
    let b = r.render(&scene, w, h).unwrap();
    let img = a.display.clone().expect("post writes the display image");
    assert_eq!(Some(&img), b.display.as_ref(), "same frame, same grain");
    let px = |x: u32, y: u32| &img[((y * w + x) * 4) as usize..((y * w + x) * 4 + 4) as usize];
    let mean = |x0: u32, y0: u32| {
        let mut s = 0.0;
        for y in y0..y0 + 8 {
            for x in x0..x0 + 8 {
                s += luma(px(x, y));
            }
        }
        s / 64.0
    };
    let centre = mean(w / 2 - 4, h / 2 - 4);
    let corner = mean(0, 0);
    assert!(
        corner < centre - 2.0,
        "vignette: corner {corner} vs centre {centre}"
    );
    let values: Vec<f32> = (0..8)
        .flat_map(|y| (0..8).map(move |x| (x, y)))
        .map(|(x, y)| luma(px(w / 2 - 4 + x, h / 2 - 4 + y)))
        .collect();
    let m = values.iter().sum::<f32>() / values.len() as f32;
    let var = values.iter().map(|v| (v - m).powi(2)).sum::<f32>() / values.len() as f32;
    assert!(var > 0.5, "grain: variance {var}");
    scene.time_s = 1.37;
    let c = r.render(&scene, w, h).unwrap().display.unwrap();
    assert_ne!(c, img, "the grain moves from frame to frame");
}

/// The camera's faults: a fogged dome blurs and veils the picture (the
/// steepest edges of white posts against the water fall to under 60%,
/// the mean brightness stays within a fifth), a lost link shows the dark "no
/// video" screen whatever is in front of the camera.
#[test]
fn a_fogged_dome_softens_the_picture_and_a_lost_link_blanks_it() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let (w, h) = (128u32, 72u32);
    let mut scene = RenderScene::open_water(15.0);
    scene.post = true;
    scene.camera.position = glam::Vec3::new(0.0, -3.0, 0.0);
    scene.meshes = (0..5)
        .map(|k| {
            roview_render::box_render_mesh(
                glam::Vec3::new(-1.6 + 0.8 * k as f32, -3.0, -2.5),
                glam::Vec3::new(0.15, 0.6, 0.15),
                roview_render::Material::WhitePaint,
            )
        })
        .collect();
    let lumas = |s: &RenderScene| -> Vec<f32> {
        r.render(s, w, h)
            .unwrap()
            .display
            .unwrap()
            .chunks(4)
            .map(luma)
            .collect()
    };
    // Edge sharpness: the steepest step between neighbouring 4×4 blocks
    // along each row (the blocks average the grain away), averaged over
    // the rows.
    let detail = |l: &[f32]| {
        let (bw, bh) = (w as usize / 4, h as usize / 4);
        let block = |bx: usize, by: usize| {
            let mut s = 0.0;
            for y in 4 * by..4 * by + 4 {
                for x in 4 * bx..4 * bx + 4 {
                    s += l[y * w as usize + x];
                }
            }
            s / 16.0
        };
        let mut sum = 0.0;
        for by in 0..bh {
            sum += (1..bw)
                .map(|bx| (block(bx, by) - block(bx - 1, by)).abs())
                .fold(0.0f32, f32::max);
        }
        sum / bh as f32
    };
    let mean = |l: &[f32]| l.iter().sum::<f32>() / l.len() as f32;
    let clear = lumas(&scene);
    scene.dome_fog = 1.0;
    let fogged = lumas(&scene);
    assert!(
        detail(&fogged) < 0.6 * detail(&clear),
        "detail {} fogged against {} clear",
        detail(&fogged),
        detail(&clear)
    );
    assert!((mean(&fogged) - mean(&clear)).abs() < 0.2 * mean(&clear));
    scene.dome_fog = 0.0;
    scene.video_lost = true;
    let lost = lumas(&scene);
    assert!(mean(&lost) < 20.0, "no video: mean luma {}", mean(&lost));
    assert!(detail(&lost) < 5.0);
}

/// At a reduced render scale post runs at the scene's size and its 8-bit
/// picture is enlarged to the output's: the picture is the one drawn at
/// full size, softer (same colour coding, no shift, no tint), and it is
/// no copy of a scene drawn at full size (it is softer at edges).
#[test]
fn an_enlarged_picture_keeps_the_full_size_colours() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let (w, h) = (128u32, 72u32);
    // Structure and open water in view: edges and flat fields.
    let mut scene = RenderScene::open_water(15.0);
    scene.meshes = roview_render::vehicle_meshes(
        scene.camera.position + scene.camera.forward.normalize() * 1.2,
        glam::Quat::IDENTITY,
    );
    scene.quality = roview_render::Quality::High;
    let full = r.render_display(&scene, w, h).unwrap().rgba;
    scene.resolution_scale = 0.6;
    let enlarged = r.render_display(&scene, w, h).unwrap().rgba;
    let n = (w * h) as f64;
    let mut sums = [0.0f64; 3];
    let mut abs = 0.0f64;
    for (a, b) in full.chunks_exact(4).zip(enlarged.chunks_exact(4)) {
        for c in 0..3 {
            let d = f64::from(b[c]) - f64::from(a[c]);
            sums[c] += d;
            abs += d.abs() / 3.0;
        }
    }
    for (c, s) in sums.iter().enumerate() {
        assert!(
            (s / n).abs() < 1.0,
            "channel {c}: the enlarged picture is {:.2} levels off on average",
            s / n
        );
    }
    let mean_abs = abs / n;
    assert!(mean_abs < 3.0, "mean difference {mean_abs:.2} levels");
    assert!(mean_abs > 0.05, "not drawn smaller: {mean_abs:.3}");
}
