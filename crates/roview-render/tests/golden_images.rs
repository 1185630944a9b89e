//! Small golden images of canonical views, compared with a tolerance that
//! absorbs rasteriser rounding but not a changed look. On a mismatch the
//! test writes `NAME-actual.png` and `NAME-diff.png` beside the golden.
//! `ROVIEW_BLESS=1 cargo test -p roview-render --test golden_images`
//! rewrites the goldens after an intended change (look at them first).

use std::path::{Path, PathBuf};

use glam::Vec3;
use roview_ocean::{Ocean, SeaPreset};
use roview_render::{Camera, Material, RenderScene, Renderer, box_render_mesh, harbour_meshes};
use roview_vessel::{Harbour, Vessel};

const W: u32 = 96;
const H: u32 = 54;

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn tug() -> Harbour {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/vessels/harbour-tug.toml");
    Harbour::new(Vessel::load(&p).unwrap())
}

fn views() -> Vec<(&'static str, RenderScene)> {
    let mut open = RenderScene::open_water(15.0);
    let c = open.camera.position;
    open.meshes = vec![box_render_mesh(
        c + Vec3::new(-1.0, 0.0, -4.0),
        Vec3::new(0.5, 0.5, 0.5),
        Material::Black,
    )];
    open.swell = Ocean::new(SeaPreset::Inspection).swell;

    let harbour = tug();
    let mut orbit = RenderScene::open_water(25.0);
    orbit.meshes = harbour_meshes(&harbour);
    orbit.fouling_lof = 3;
    orbit.camera = Camera {
        position: Vec3::new(0.0, -1.9, 8.5),
        forward: Vec3::NEG_Z,
        up: Vec3::Y,
        fov_y_deg: 70.0,
    };

    let mut lamps = RenderScene::open_water(8.0);
    lamps.meshes = harbour_meshes(&harbour);
    lamps.fouling_lof = 4;
    let eye = Vec3::new(-16.0, -2.0, 4.0);
    let fwd = Vec3::new(0.3, -0.1, -1.0).normalize();
    lamps.camera = Camera {
        position: eye,
        forward: fwd,
        up: Vec3::Y,
        fov_y_deg: 60.0,
    };
    lamps.mount_lamp_rig(eye, fwd);
    vec![
        ("open-water-target", open),
        ("tug-abeam-lof3", orbit),
        ("tug-stern-lamps-murky", lamps),
    ]
}

fn read_png(path: &Path) -> Option<Vec<u8>> {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).ok()?));
    let mut reader = decoder.read_info().ok()?;
    let mut buf = vec![0; reader.output_buffer_size()?];
    reader.next_frame(&mut buf).ok()?;
    Some(buf)
}

fn write_png(path: &Path, rgba: &[u8]) {
    let file = std::fs::File::create(path).unwrap();
    let mut e = png::Encoder::new(std::io::BufWriter::new(file), W, H);
    e.set_color(png::ColorType::Rgba);
    e.set_depth(png::BitDepth::Eight);
    e.write_header().unwrap().write_image_data(rgba).unwrap();
}

#[test]
fn canonical_views_match_their_goldens() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let bless = std::env::var_os("ROVIEW_BLESS").is_some();
    let mut failures = Vec::new();
    for (name, scene) in views() {
        let actual = r.render(&scene, W, H).unwrap().to_srgb8(scene.exposure);
        let golden_path = golden_dir().join(format!("{name}.png"));
        if bless {
            write_png(&golden_path, &actual);
            continue;
        }
        let Some(golden) = read_png(&golden_path) else {
            write_png(&golden_dir().join(format!("{name}-actual.png")), &actual);
            failures.push(format!(
                "{name}: no golden (actual written; bless it if it looks right)"
            ));
            continue;
        };
        let diffs: Vec<u8> = actual
            .iter()
            .zip(&golden)
            .map(|(a, b)| a.abs_diff(*b))
            .collect();
        let mean = diffs.iter().map(|&d| d as f64).sum::<f64>() / diffs.len() as f64;
        let worst = diffs.iter().copied().max().unwrap_or(0);
        // Rasteriser rounding moves an edge pixel; a changed look moves many.
        let moved = diffs
            .chunks(4)
            .filter(|p| p[..3].iter().any(|&d| d > 24))
            .count();
        if mean > 1.5 || moved > (W * H / 100) as usize {
            write_png(&golden_dir().join(format!("{name}-actual.png")), &actual);
            let diff: Vec<u8> = diffs
                .chunks(4)
                .flat_map(|p| {
                    [
                        p[0].saturating_mul(4),
                        p[1].saturating_mul(4),
                        p[2].saturating_mul(4),
                        255,
                    ]
                })
                .collect();
            write_png(&golden_dir().join(format!("{name}-diff.png")), &diff);
            failures.push(format!(
                "{name}: mean difference {mean:.2}, worst {worst}, {moved} pixels moved"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
