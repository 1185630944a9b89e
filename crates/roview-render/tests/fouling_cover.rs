//! Procedural fouling against the Level-of-Fouling scale: in the
//! fouling-mask view the macrofouling share of the underwater hull lies in
//! each LoF's band (LoF 2–5: 1–5, 6–15, 16–40, 41–100%), is zero at LoF 0
//! and 1 (slime only at 1), and is higher in niches and toward the keel
//! than on flat side plating.

use glam::Vec3;
use roview_render::{Camera, Material, RenderMesh, RenderScene, Renderer, View, harbour_meshes};
use roview_vessel::{Harbour, Vessel};

const BANDS: [(u8, f32, f32); 4] = [
    (2, 0.01, 0.05),
    (3, 0.06, 0.15),
    (4, 0.16, 0.40),
    (5, 0.41, 1.0),
];

fn vessel(name: &str) -> Harbour {
    let path = format!(
        "{}/../../assets/vessels/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Harbour::new(Vessel::load(std::path::Path::new(&path)).unwrap())
}

fn abeam(h: &Harbour) -> RenderScene {
    let f = &h.vessel.description.hull;
    let mut scene = RenderScene::open_water(35.0);
    scene.meshes = harbour_meshes(h);
    scene.camera = Camera {
        position: Vec3::new(0.0, -0.5 * f.draft_m, 0.5 * f.beam_m + 0.45 * f.length_m),
        forward: Vec3::NEG_Z,
        up: Vec3::Y,
        fov_y_deg: 80.0,
    };
    scene.view = View::FoulingMask;
    scene
}

fn shares(frame: &roview_render::Frame) -> (f32, f32) {
    let hull = frame.radiance.iter().filter(|p| p[2] > 0.5).count().max(1) as f32;
    let mac = frame
        .radiance
        .iter()
        .filter(|p| p[2] > 0.5 && p[0] > 0.5)
        .count() as f32;
    let slime = frame
        .radiance
        .iter()
        .filter(|p| p[2] > 0.5 && p[1] > 0.5)
        .count() as f32;
    (mac / hull, slime / hull)
}

#[test]
fn macrofouling_cover_follows_the_lof_bands() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    for name in ["harbour-tug", "supply-vessel", "patrol-boat"] {
        let h = vessel(name);
        let mut scene = abeam(&h);
        for lof in [0u8, 1] {
            scene.fouling_lof = lof;
            let (mac, slime) = shares(&r.render(&scene, 192, 108).unwrap());
            assert_eq!(mac, 0.0, "{name} LoF {lof}: no macrofouling");
            assert_eq!(slime > 0.9, lof == 1, "{name} LoF {lof}: slime {slime}");
        }
        for (lof, lo, hi) in BANDS {
            scene.fouling_lof = lof;
            let (mac, _) = shares(&r.render(&scene, 192, 108).unwrap());
            assert!(
                (lo..=hi).contains(&mac),
                "{name} LoF {lof}: macrofouling {:.1}% outside {}–{}%",
                mac * 100.0,
                lo * 100.0,
                hi * 100.0
            );
        }
    }
}

#[test]
fn fouling_seeks_niches_and_the_keel() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    // Two identical plates 4 m deep, one all niche, one plain.
    let plate = |x: f32, niche: f32| RenderMesh {
        positions: vec![
            Vec3::new(x - 1.5, -5.5, 0.0),
            Vec3::new(x + 1.5, -5.5, 0.0),
            Vec3::new(x + 1.5, -2.5, 0.0),
            Vec3::new(x - 1.5, -2.5, 0.0),
        ],
        normals: vec![Vec3::Z; 4],
        niche: vec![niche; 4],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        material: Material::PaintedSteel,
    };
    let mut scene = RenderScene::open_water(35.0);
    scene.meshes = vec![plate(-1.6, 1.0).into(), plate(1.6, 0.0).into()];
    scene.camera = Camera {
        position: Vec3::new(0.0, -4.0, 6.0),
        forward: Vec3::NEG_Z,
        up: Vec3::Y,
        fov_y_deg: 60.0,
    };
    scene.view = View::FoulingMask;
    scene.fouling_lof = 3;
    let f = r.render(&scene, 128, 64).unwrap();
    let share = |x0: u32, x1: u32| {
        let (mut hull, mut mac) = (0, 0);
        for y in 0..f.height {
            for x in x0..x1 {
                let p = f.at(x, y);
                if p[2] > 0.5 {
                    hull += 1;
                    mac += (p[0] > 0.5) as u32;
                }
            }
        }
        mac as f32 / hull.max(1) as f32
    };
    let (niche, flat) = (share(0, 64), share(64, 128));
    assert!(niche > flat + 0.1, "niche {niche} vs flat {flat}");

    // On a real hull, the lower half of the underwater plating (toward the
    // keel) carries more than the upper half.
    let h = vessel("supply-vessel");
    let mut scene = abeam(&h);
    scene.fouling_lof = 3;
    let f = r.render(&scene, 192, 108).unwrap();
    let rows: Vec<u32> = (0..f.height)
        .filter(|&y| (0..f.width).any(|x| f.at(x, y)[2] > 0.5))
        .collect();
    let mid = rows[rows.len() / 2];
    let band = |ys: &mut dyn Iterator<Item = u32>| {
        let (mut hull, mut mac) = (0, 0);
        for y in ys {
            for x in 0..f.width {
                let p = f.at(x, y);
                if p[2] > 0.5 {
                    hull += 1;
                    mac += (p[0] > 0.5) as u32;
                }
            }
        }
        mac as f32 / hull.max(1) as f32
    };
    let upper = band(&mut (rows[0]..mid));
    let lower = band(&mut (mid..=*rows.last().unwrap()));
    assert!(
        lower > upper,
        "toward the keel {lower} vs near the waterline {upper}"
    );
}
