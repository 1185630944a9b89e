//! Capture evaluation for every inspection point of the largest shipped
//! vessel (the 80 m supply vessel, 24 points) in one frame: range, frame,
//! and the occlusion ray against every harbour collider. Issue 7 target:
//! ≤ 0.2 ms.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec3;
use roview_mission::{CameraView, MissionParams, Occluders, assess};
use roview_vessel::{Harbour, Vessel};

fn bench(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/vessels/supply-vessel.toml"
    );
    let harbour = Harbour::new(Vessel::load(std::path::Path::new(path)).expect("shipped vessel"));
    let occluders = Occluders::from_harbour(&harbour);
    let params = MissionParams::default();
    let points = harbour.vessel.points.clone();
    // Hovering off a point so that it and its neighbours are in range and
    // the rays run their whole length.
    let p = &points[points.len() / 2];
    let range = p.capture_radius_m * params.capture_range_factor;
    let camera = CameraView {
        position: p.position_m + p.normal * (0.5 * range),
        forward: -p.normal,
        up: Vec3::Y,
        fov_y_deg: 60.0,
        aspect: 16.0 / 9.0,
    };
    let captured = points
        .iter()
        .filter(|q| assess(q, &camera, &occluders, &params).is_ok())
        .count();
    println!(
        "mission/points: {}, capturable from the pose: {captured}",
        points.len()
    );
    c.bench_function("mission/capture_eval_all_points_supply_vessel", |b| {
        b.iter(|| {
            points
                .iter()
                .filter(|q| assess(black_box(q), &camera, &occluders, &params).is_ok())
                .count()
        })
    });
    // The worst case: every point in range and in frame, so every one
    // casts its occlusion ray against every collider of the harbour.
    c.bench_function("mission/occlusion_rays_all_points_supply_vessel", |b| {
        b.iter(|| {
            points
                .iter()
                .filter(|q| {
                    occluders
                        .blocking(camera.position, black_box(q), &params)
                        .is_none()
                })
                .count()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
