//! Frame time of the renderer on the adapter at hand (lavapipe on the
//! 2-core reference machine) for the paper's cumulative configurations as
//! far as they exist: the scene through the water medium, + the sea
//! surface, + marine snow, + post, + the lamp rig with shadows and beams
//! (medium, then low and high presets), at 960×540 and 1920×1080, in 15 m
//! and 5 m visibility. Each figure
//! is the whole offscreen frame with its readback (what the stream and the
//! snapshots pay). Issue 5 targets: full configuration at 960×540 ≥ 20 fps
//! (medium) on lavapipe; ≥ 144 fps at 1920×1080 (high) on a real GPU.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec3;
use roview_ocean::{Ocean, SeaPreset};
use roview_render::{Camera, Quality, RenderScene, Renderer, harbour_meshes};
use roview_vessel::{Harbour, Vessel};

fn scene(visibility_m: f64) -> RenderScene {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/vessels/supply-vessel.toml"
    );
    let harbour = Harbour::new(Vessel::load(std::path::Path::new(path)).expect("shipped vessel"));
    let mut s = RenderScene::open_water(visibility_m);
    s.meshes = harbour_meshes(&harbour);
    s.swell = Ocean::new(SeaPreset::Inspection).swell;
    s.fouling_lof = 3;
    s.camera = Camera {
        position: Vec3::new(-20.0, -3.0, 15.0),
        forward: Vec3::new(0.3, 0.05, -1.0),
        up: Vec3::Y,
        fov_y_deg: 60.0,
    };
    s
}

fn bench(c: &mut Criterion) {
    let renderer = match Renderer::new_headless() {
        Ok(r) => r,
        Err(e) => {
            println!("render/skipped: {e}");
            return;
        }
    };
    println!("render/adapter: {}", renderer.adapter_name);
    let mut group = c.benchmark_group("render");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_secs(1));
    for (w, h) in [(960u32, 540u32), (1920, 1080)] {
        for visibility in [15.0, 5.0] {
            // The paper's cumulative configurations, as far as they exist.
            let mut s = scene(visibility);
            s.surface = false;
            let mut run = |label: &str, s: &RenderScene| {
                group.bench_function(format!("{w}x{h}/V{visibility}/{label}"), |b| {
                    b.iter(|| renderer.render(black_box(s), w, h).map(|f| f.width))
                });
            };
            run("1_baseline_scene_through_medium", &s);
            s.surface = true;
            run("2_plus_surface", &s);
            s.snow = true;
            run("3_plus_marine_snow", &s);
            s.post = true;
            run("4_plus_post", &s);
            let (eye, fwd) = (s.camera.position, s.camera.forward);
            s.mount_lamp_rig(eye, fwd);
            run("5_full_lamps_shadows_beams_medium", &s);
            s.quality = Quality::Low;
            run("6_full_low_preset", &s);
            s.quality = Quality::High;
            run("7_full_high_preset", &s);
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
