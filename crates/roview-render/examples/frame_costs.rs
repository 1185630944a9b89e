//! Where a frame's time goes on the adapter at hand: the bench scene with
//! one part changed at a time (exploration aid; the figures to report come
//! from `benches/render_frame.rs`).

use std::time::Instant;

use glam::Vec3;
use roview_ocean::{Ocean, SeaPreset};
use roview_render::{Camera, Quality, RenderScene, Renderer, harbour_meshes};
use roview_vessel::{Harbour, Vessel};

fn main() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/vessels/supply-vessel.toml"
    );
    let harbour = Harbour::new(Vessel::load(std::path::Path::new(path)).expect("shipped vessel"));
    let r = Renderer::new_headless().expect("adapter");
    let mut s = RenderScene::open_water(15.0);
    s.meshes = harbour_meshes(&harbour);
    let tris: usize = s.meshes.iter().map(|m| m.triangles.len()).sum();
    println!("{} meshes, {tris} triangles", s.meshes.len());
    s.swell = Ocean::new(SeaPreset::Inspection).swell;
    s.fouling_lof = 3;
    s.camera = Camera {
        position: Vec3::new(-20.0, -3.0, 15.0),
        forward: Vec3::new(0.3, 0.05, -1.0),
        up: Vec3::Y,
        fov_y_deg: 60.0,
    };
    s.snow = true;
    s.post = true;
    let time = |label: &str, s: &RenderScene, w: u32, h: u32| {
        let _ = r.render_display(s, w, h);
        let n = 20;
        let t = Instant::now();
        let mut gpu = 0.0;
        for _ in 0..n {
            gpu += r.render_display(s, w, h).unwrap().gpu_ms.unwrap_or(0.0);
        }
        println!(
            "{label:40} {:7.1} ms  gpu {:7.1} ms",
            t.elapsed().as_secs_f64() * 1e3 / n as f64,
            gpu / n as f64
        );
    };
    time("unlit medium 960x540", &s, 960, 540);
    time("unlit medium 64x36 (fixed costs)", &s, 64, 36);
    let mut empty = s.clone();
    empty.meshes.clear();
    time("unlit medium no meshes", &empty, 960, 540);
    let mut bare = empty.clone();
    bare.snow = false;
    time("no meshes, no snow", &bare, 960, 540);
    bare.surface = false;
    time("no meshes, no snow, no surface", &bare, 960, 540);
    time("no meshes, no snow, no surface 64x36", &bare, 64, 36);
    bare.post = false;
    time("  ... and no post effects", &bare, 960, 540);
    bare.quality = Quality::Low;
    time("  ... at low (internal 480x270)", &bare, 960, 540);
    bare.quality = Quality::High;
    time("  ... at high (internal 960x540)", &bare, 960, 540);
    let frame = r.render(&bare, 960, 540).unwrap();
    let t = Instant::now();
    for _ in 0..10 {
        let _ = r.render(&bare, 960, 540).unwrap();
    }
    println!(
        "full linear readback (tools path) {:.1} ms gpu {:?}",
        t.elapsed().as_secs_f64() * 100.0,
        frame.gpu_ms
    );
    let mut nosurf = s.clone();
    nosurf.surface = false;
    time("unlit medium no surface", &nosurf, 960, 540);
    let (eye, fwd) = (s.camera.position, s.camera.forward);
    s.mount_lamp_rig(eye, fwd);
    time("lit medium", &s, 960, 540);
    let mut noshadow = s.clone();
    noshadow.shadows = false;
    time("lit medium no shadows", &noshadow, 960, 540);
    s.quality = Quality::Low;
    time("lit low", &s, 960, 540);
    time("lit low 64x36 (fixed costs)", &s, 64, 36);
    let mut noshadow = s.clone();
    noshadow.shadows = false;
    time("lit low no shadows", &noshadow, 960, 540);
    let mut nolamps = s.clone();
    nolamps.lamp = None;
    nolamps.side_lamps.clear();
    time("unlit low", &nolamps, 960, 540);
}
