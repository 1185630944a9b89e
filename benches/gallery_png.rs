//! What a gallery photograph costs to write: the 960×540 PNG the game
//! writes at each shutter press, within that frame, through
//! `roview_dive::write_rgba_png` (the png crate's fast deflate). The
//! picture is the pilot's camera 12 s into the launch menu's default dive
//! on the adapter at hand; without one, a still of the same size with the
//! same kind of content (a veil gradient, noise and edges) is written.

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use roview_dive::{CameraKind, Control, Dive, DiveSetup};
use roview_render::{DisplayFrame, Quality, Renderer, View};
use roview_sim::Scenario;

/// The pilot's camera beside the tug, or a stand-in without an adapter.
fn photograph() -> DisplayFrame {
    let text = "duration_s = 600.0\nvessel = \"harbour-tug\"\nvisibility_m = 15.0\n\
                [tether]\nenabled = true\n[render]\nquality = \"low\"\n";
    let scenario = Scenario::parse(text, "dive.toml").expect("a valid scenario");
    let setup = DiveSetup {
        control: Control::Pilot,
        deploy: true,
        ..DiveSetup::quiet("gallery_png")
    };
    let mut dive = Dive::of_scenario(&scenario, setup).expect("a dive");
    dive.builder_mut().set_quality(Quality::Low);
    while dive.sim().time_s() < 12.0 {
        dive.advance(Duration::from_secs_f64(1.0 / 30.0), None, None)
            .expect("a step");
    }
    let scene = dive
        .builder()
        .scene(dive.sim(), CameraKind::Fpv, View::Final);
    if let Ok(r) = Renderer::new_headless()
        && let Ok(frame) = r.render_display(&scene, 960, 540)
    {
        return frame;
    }
    let (w, h) = (960u32, 540u32);
    let mut seed = 0x2545_f491_u32;
    let rgba = (0..w * h)
        .flat_map(|i| {
            let (x, y) = (i % w, i / w);
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            let grain = (seed % 9) as u8;
            let edge = if (x / 120 + y / 90) % 2 == 0 { 20 } else { 0 };
            let g = (60 + y * 80 / h) as u8 + grain + edge;
            [g / 2, g, (g as u32 * 3 / 4) as u8, 255]
        })
        .collect();
    DisplayFrame {
        width: w,
        height: h,
        rgba,
        gpu_ms: None,
        gpu: None,
        meshes_drawn: 0,
    }
}

fn bench(c: &mut Criterion) {
    let frame = photograph();
    let dir = tempfile::tempdir().expect("a temp dir");
    let path = dir.path().join("001.png");
    let mut group = c.benchmark_group("gallery");
    group.sample_size(20);
    group.bench_function("png_960x540", |b| {
        b.iter(|| roview_dive::write_rgba_png(&path, &frame).expect("written"))
    });
    group.finish();
    let bytes = std::fs::metadata(&path).map_or(0, |m| m.len());
    println!("gallery/png_960x540/size_kb: {}", bytes / 1024);
}

criterion_group!(benches, bench);
criterion_main!(benches);
