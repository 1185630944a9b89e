//! Issue 18, "pictures that look like ROV footage of a harbour hull": the
//! renderer's pictures carry what an inspection pilot reads in them.
//!
//! - Detail: a hull 3 m off in 15 m water (lamps on, post and snow off,
//!   960×540) has at least three times the local contrast it had before
//!   the issue (0.733 grey levels, the flat grey-teal plane).
//! - A clean (LoF 0) hull under the lamps at 1 m is antifouling red.
//! - Water colour follows the water type: murky harbour water is green,
//!   clear ocean blue.
//! - The lamps matter where the daylight does not reach: under the hull's
//!   bottom plating they change it by at least 30%.
//! - The lamp pool has a soft edge, not a hard disc.
//!
//! The bug it caught: every frame was blue over green over red at any
//! visibility, a clean hull had no red, and lamps on vs off differed by a
//! few grey levels.

use glam::Vec3;
use roview_render::{
    Camera, Frame, Material, RenderScene, Renderer, View, box_render_mesh, harbour_meshes,
};
use roview_vessel::{Harbour, Vessel};

/// Local contrast of the LoF 3 tug abeam at 3 m before issue 18 (commit
/// cba852d, measured with `local_contrast` below on this same scene):
/// 0.733 grey levels (LoF 0: 0.204).
const LOCAL_CONTRAST_BEFORE_GREY_LEVELS: f32 = 0.733;

fn tug() -> Harbour {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/vessels/harbour-tug.toml");
    Harbour::new(Vessel::load(&p).expect("the shipped tug"))
}

/// Rec. 709 luma of 8-bit sRGB pixels, grey levels.
fn luma8(rgba: &[u8]) -> Vec<f32> {
    rgba.chunks(4)
        .map(|p| 0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32)
        .collect()
}

/// Relative luminance of a linear pixel.
fn luminance(p: [f32; 4]) -> f64 {
    0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64
}

/// A separable Gaussian blur of σ `sigma_px`, edges clamped.
fn blur(img: &[f32], w: usize, h: usize, sigma_px: f32) -> Vec<f32> {
    let r = (3.0 * sigma_px).ceil() as i32;
    let k: Vec<f32> = (-r..=r)
        .map(|i| (-(i * i) as f32 / (2.0 * sigma_px * sigma_px)).exp())
        .collect();
    let norm: f32 = k.iter().sum();
    let pass = |src: &[f32], dx: i32, dy: i32| -> Vec<f32> {
        let mut out = vec![0.0; w * h];
        for y in 0..h as i32 {
            for x in 0..w as i32 {
                let mut s = 0.0;
                for (j, kv) in k.iter().enumerate() {
                    let o = j as i32 - r;
                    let xx = (x + o * dx).clamp(0, w as i32 - 1);
                    let yy = (y + o * dy).clamp(0, h as i32 - 1);
                    s += kv * src[yy as usize * w + xx as usize];
                }
                out[y as usize * w + x as usize] = s / norm;
            }
        }
        out
    };
    pass(&pass(img, 1, 0), 0, 1)
}

/// The underwater hull's pixels (the fouling mask's blue), eroded by
/// `erode_px` so no silhouette edge counts as detail.
fn hull_mask(r: &Renderer, scene: &RenderScene, (w, h): (u32, u32), erode_px: i32) -> Vec<bool> {
    let mut s = scene.clone();
    s.view = View::FoulingMask;
    let f = r.render(&s, w, h).expect("a frame");
    let raw: Vec<bool> = f.radiance.iter().map(|p| p[2] > 0.5).collect();
    let (w, h) = (w as i32, h as i32);
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            (-erode_px..=erode_px).all(|dy| {
                (-erode_px..=erode_px).all(|dx| {
                    let (xx, yy) = (x + dx, y + dy);
                    xx >= 0 && yy >= 0 && xx < w && yy < h && raw[(yy * w + xx) as usize]
                })
            })
        })
        .collect()
}

/// The standard deviation over the mask of the luma minus its Gaussian
/// blur (σ 1 px, a kernel three pixels across at its half height): the
/// detail finer than a few pixels, grey levels.
fn local_contrast(frame: &Frame, exposure: f32, mask: &[bool]) -> f32 {
    let (w, h) = (frame.width as usize, frame.height as usize);
    let l = luma8(&frame.to_srgb8(exposure));
    let b = blur(&l, w, h, 1.0);
    let d: Vec<f32> = (0..w * h)
        .filter(|&i| mask[i])
        .map(|i| l[i] - b[i])
        .collect();
    let m = d.iter().sum::<f32>() / d.len() as f32;
    (d.iter().map(|v| (v - m).powi(2)).sum::<f32>() / d.len() as f32).sqrt()
}

/// Looking at the tug's starboard side (z = +5 m) from `off_m` out, 2 m
/// down, the lamp rig on: post, snow and the auto exposure off (the
/// scene defaults).
fn beside_hull(harbour: &Harbour, off_m: f32, lof: u8, visibility_m: f64) -> RenderScene {
    let mut s = RenderScene::open_water(visibility_m);
    s.meshes = harbour_meshes(harbour);
    s.fouling_lof = lof;
    let eye = Vec3::new(
        0.0,
        -2.0,
        0.5 * harbour.vessel.description.hull.beam_m + off_m,
    );
    s.camera = Camera {
        position: eye,
        forward: Vec3::NEG_Z,
        up: Vec3::Y,
        fov_y_deg: 60.0,
    };
    s.mount_lamp_rig(eye, Vec3::NEG_Z);
    s
}

fn mean_over(frame: &Frame, mask: &[bool]) -> [f64; 3] {
    let mut m = [0.0f64; 3];
    let mut n = 0usize;
    for (p, _) in frame.radiance.iter().zip(mask).filter(|(_, m)| **m) {
        for k in 0..3 {
            m[k] += p[k] as f64;
        }
        n += 1;
    }
    assert!(n > 0, "the mask is empty");
    m.map(|v| v / n as f64)
}

#[test]
fn hull_plating_at_3_m_shows_three_times_the_detail_it_had() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let s = beside_hull(&tug(), 3.0, 3, 15.0);
    // The issue fixes the size: 960×540.
    let mask = hull_mask(&r, &s, (960, 540), 8);
    let frame = r.render(&s, 960, 540).expect("a frame");
    let contrast = local_contrast(&frame, s.exposure, &mask);
    let l = luma8(&frame.to_srgb8(s.exposure));
    let n = mask.iter().filter(|m| **m).count();
    let mean = (0..l.len()).filter(|&i| mask[i]).map(|i| l[i]).sum::<f32>() / n as f32;
    assert!(
        contrast >= 3.0 * LOCAL_CONTRAST_BEFORE_GREY_LEVELS,
        "local contrast {contrast:.3} grey levels, at least 3 × {LOCAL_CONTRAST_BEFORE_GREY_LEVELS} \
         (the hull's mean luma {mean:.1}, {n} px)"
    );
}

/// Antifouling is red (cuprous oxide paints: a reflectance of about 0.3
/// at 610 nm, under 0.1 at 540 nm). From 1 m the lamps' light goes 2 m
/// through the water; the red channel loses e^(−(c_R − c_G) · 2 m) ≈ 0.5
/// of itself more than the green in 15 m coastal water (water_colour.rs),
/// which still leaves red at least 1.2 times green.
#[test]
fn a_clean_hull_under_the_lamps_at_1_m_is_antifouling_red() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let s = beside_hull(&tug(), 1.0, 0, 15.0);
    let size = (240, 135);
    let mask = hull_mask(&r, &s, size, 2);
    let m = mean_over(&r.render(&s, size.0, size.1).expect("a frame"), &mask);
    assert!(m[0] > 1.2 * m[1], "mean linear RGB {m:?}: red above green");
}

/// The mean display colour of open water looking level, 5 m down, on the
/// product's display path (post on).
fn open_water_colour(r: &Renderer, visibility_m: f64) -> [f64; 3] {
    let mut s = RenderScene::open_water(visibility_m);
    s.post = true;
    let d = r.render_display(&s, 160, 90).expect("a frame");
    let mut m = [0.0f64; 3];
    for p in d.rgba.chunks(4) {
        for k in 0..3 {
            m[k] += p[k] as f64;
        }
    }
    m.map(|v| v / (d.rgba.len() / 4) as f64)
}

/// Jerlov's coastal types (5C–9C, what a 5 m visibility means in a
/// harbour) transmit best at 550–575 nm: their water is green to
/// yellow-green, blue below green. Type I oceanic water (35 m) transmits
/// best at 470–480 nm: blue at least as strong as green. Margins of 5
/// grey levels, a colour difference anyone sees.
#[test]
fn murky_harbour_water_is_green_and_clear_ocean_blue() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let murky = open_water_colour(&r, 5.0);
    assert!(
        murky[1] > murky[2] + 5.0 && murky[1] > murky[0] + 5.0,
        "5 m water, mean sRGB {murky:?}: green over blue and red"
    );
    let clear = open_water_colour(&r, 35.0);
    assert!(
        clear[2] >= clear[1],
        "35 m water, mean sRGB {clear:?}: blue at least green"
    );
}

/// Under the tug's bottom (draft 3.8 m) at 2 m, looking up, in 15 m
/// water: the plating is in the hull's own shade, lit by the upwelling
/// (a few per cent of the downwelling) and the lamps. Two Blue Robotics
/// Lumens (1500 lm each, scene.rs) at 2 m give of the order of 150 lx
/// after the water, against tens of lux of upwelling in the shade: the
/// lamps must change the plating's luminance by at least 30%.
#[test]
fn under_the_hull_the_lamps_light_the_plating() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let h = tug();
    let eye = Vec3::new(0.0, -h.vessel.description.hull.draft_m - 2.0, 0.0);
    let mut s = RenderScene::open_water(15.0);
    s.meshes = harbour_meshes(&h);
    s.camera = Camera {
        position: eye,
        forward: Vec3::Y,
        up: Vec3::NEG_Z,
        fov_y_deg: 60.0,
    };
    s.mount_lamp_rig(eye, Vec3::Y);
    let size = (240, 135);
    let mask = hull_mask(&r, &s, size, 2);
    let on = r.render(&s, size.0, size.1).expect("a frame");
    s.lamp = None;
    s.side_lamps.clear();
    let off = r.render(&s, size.0, size.1).expect("a frame");
    let mean = |f: &Frame| {
        let m = mean_over(f, &mask);
        luminance([m[0] as f32, m[1] as f32, m[2] as f32, 1.0])
    };
    let (l_on, l_off) = (mean(&on), mean(&off));
    let change = (l_on - l_off) / l_off;
    eprintln!(
        "under the hull: lamps change the plating by {:.0}%",
        100.0 * change
    );
    assert!(
        change >= 0.3,
        "lamps on {l_on:.5}, off {l_off:.5}: {:.0}% change",
        100.0 * change
    );
}

/// The lamps' light on a flat wall 2 m ahead, as a share of the
/// daylight's there (so the wall's texture divides out), along the row
/// through the pool's peak: from 90% to 10% of the peak it spans at least
/// 5% of the frame's width. An LED lamp behind a diffuser falls off over
/// tens of degrees (the Lumen: 135° full beam in air), not at a rim.
#[test]
fn the_lamp_pool_has_a_soft_edge() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let mut s = RenderScene::open_water(15.0);
    s.surface = false;
    let eye = s.camera.position;
    s.meshes = vec![box_render_mesh(
        eye + Vec3::new(0.0, 0.0, -2.1),
        Vec3::new(6.0, 6.0, 0.1),
        Material::Concrete,
    )];
    let (w, h) = (320u32, 180u32);
    let off = r.render(&s, w, h).expect("a frame");
    s.mount_lamp_rig(eye, Vec3::NEG_Z);
    let on = r.render(&s, w, h).expect("a frame");
    let row: Vec<f32> = (0..w)
        .map(|x| {
            (h / 2 - 2..=h / 2 + 2)
                .map(|y| on.at(x, y)[1] / off.at(x, y)[1] - 1.0)
                .sum::<f32>()
                / 5.0
        })
        .collect();
    let peak = row.iter().copied().fold(0.0, f32::max);
    assert!(peak > 0.0, "the lamps light the wall");
    let at_peak = row.iter().position(|v| *v == peak).unwrap_or(0);
    let first_under = |share: f32| {
        (at_peak..w as usize)
            .find(|&x| row[x] < share * peak)
            .unwrap_or(w as usize)
    };
    let span = (first_under(0.1) - first_under(0.9)) as f32 / w as f32;
    assert!(
        span >= 0.05,
        "the pool's edge spans {:.1}% of the width",
        100.0 * span
    );
}
