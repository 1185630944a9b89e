//! The instructor's stream under load, on the reference machine. Issue 6
//! targets: end-to-end frame latency from render to client ≤ 100 ms; the
//! sim's step rate with 8 viewers attached within 5% of none. The JPEG
//! encode itself is `crates/roview-stream/benches/jpeg_encode.rs`.
//!
//! Latency: a frame of the supply-vessel harbour from the FPV (medium, the
//! lamp rig, 960×540) rendered through the display path, handed to the
//! stream, encoded and read off `/stream.mjpg` by a real HTTP client; also
//! the stream's own share (submit to received). Step rate: the tethered
//! drill's sim stepped while a producer hands 960×540 frames to the stream
//! at 20 fps, with 0 and with 8 viewers reading.

use std::io::{BufRead, BufReader, Read};
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec3;
use roview_render::{Camera, RenderScene, Renderer, harbour_meshes};
use roview_sim::{Command, InputLog, Scenario, Sim};
use roview_stream::{Stream, StreamConfig};
use roview_vessel::{Harbour, Vessel};

fn stream() -> Arc<Stream> {
    Arc::new(
        Stream::start(StreamConfig {
            bind: SocketAddr::from(([127, 0, 0, 1], 0)),
            ..StreamConfig::default()
        })
        .expect("a stream"),
    )
}

/// A viewer reading `/stream.mjpg`, reporting when each part has arrived.
fn viewer(stream: &Stream, arrived: Option<mpsc::Sender<Instant>>, stop: Arc<AtomicBool>) {
    let url = format!("http://{}/stream.mjpg", stream.local_addr());
    std::thread::spawn(move || {
        let Ok(response) = ureq::get(&url).call() else {
            return;
        };
        let mut reader = BufReader::new(response.into_body().into_reader());
        while !stop.load(Ordering::Relaxed) {
            let mut length = None;
            loop {
                let mut line = String::new();
                if reader.read_line(&mut line).unwrap_or(0) == 0 {
                    return;
                }
                let line = line.trim_end();
                if line.is_empty() && length.is_some() {
                    break;
                }
                if let Some(v) = line.strip_prefix("Content-Length: ") {
                    length = v.parse::<usize>().ok();
                }
            }
            let mut body = vec![0; length.unwrap_or(0)];
            if reader.read_exact(&mut body).is_err() {
                return;
            }
            if let Some(tx) = &arrived {
                let _ = tx.send(Instant::now());
            }
        }
    });
}

fn harbour_scene() -> RenderScene {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/vessels/supply-vessel.toml"
    );
    let harbour = Harbour::new(Vessel::load(std::path::Path::new(path)).expect("shipped vessel"));
    let mut s = RenderScene::open_water(15.0);
    s.meshes = harbour_meshes(&harbour);
    s.fouling_lof = 3;
    s.snow = true;
    s.post = true;
    s.camera = Camera {
        position: Vec3::new(-20.0, -3.0, 15.0),
        forward: Vec3::new(0.3, 0.05, -1.0),
        up: Vec3::Y,
        fov_y_deg: 60.0,
    };
    let (eye, fwd) = (s.camera.position, s.camera.forward);
    s.mount_lamp_rig(eye, fwd);
    s
}

fn latency(c: &mut Criterion) {
    let renderer = match Renderer::new_headless() {
        Ok(r) => r,
        Err(e) => {
            println!("stream/latency skipped: {e}");
            return;
        }
    };
    let stream = stream();
    let (tx, rx) = mpsc::channel();
    let stop = Arc::new(AtomicBool::new(false));
    viewer(&stream, Some(tx), stop.clone());
    std::thread::sleep(Duration::from_millis(200));
    let scene = harbour_scene();
    let mut group = c.benchmark_group("stream");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(6));
    let mut share = Vec::new();
    group.bench_function("latency_render_to_client_960x540_medium", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                while rx.try_recv().is_ok() {}
                let start = Instant::now();
                let frame = renderer.render_display(&scene, 960, 540).expect("a frame");
                let handed = Instant::now();
                stream.submit_rgba(frame.width, frame.height, frame.rgba);
                let got = rx.recv_timeout(Duration::from_secs(5)).expect("a part");
                share.push(got - handed);
                total += got - start;
            }
            total
        })
    });
    group.finish();
    share.sort();
    if let Some(median) = share.get(share.len() / 2) {
        println!(
            "stream/latency_submit_to_client_960x540 (encode + HTTP), median: {:.1} ms",
            median.as_secs_f64() * 1e3
        );
    }
    stop.store(true, Ordering::Relaxed);
}

fn step_rate(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/scenarios/tether-drill.toml"
    );
    let scenario = Scenario::load(std::path::Path::new(path)).expect("shipped scenario");
    let log = InputLog::from_scenario(&scenario);
    let mut group = c.benchmark_group("stream");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(6));
    for viewers in [0usize, 8] {
        let stream = stream();
        let stop = Arc::new(AtomicBool::new(false));
        for _ in 0..viewers {
            viewer(&stream, None, stop.clone());
        }
        // The producer: 960×540 frames at 20 fps, as the mirror camera.
        let producer = {
            let (stream, stop) = (stream.clone(), stop.clone());
            std::thread::spawn(move || {
                let frame: Vec<u8> = (0..960 * 540)
                    .flat_map(|i: u32| [(i % 251) as u8, (i % 241) as u8, 120, 255])
                    .collect();
                while !stop.load(Ordering::Relaxed) {
                    stream.submit_rgba(960, 540, frame.clone());
                    std::thread::sleep(Duration::from_millis(50));
                }
            })
        };
        std::thread::sleep(Duration::from_millis(300));
        let mut sim = Sim::new(log.config.clone()).expect("a sim");
        let command = Command::default();
        group.bench_function(format!("sim_240_steps_with_{viewers}_viewers"), |b| {
            b.iter(|| {
                for _ in 0..240 {
                    sim.step(&command).expect("finite");
                }
            })
        });
        println!(
            "stream/{viewers}_viewers: {} viewers connected, {} frames encoded",
            stream.viewers(),
            stream.frames_encoded()
        );
        stop.store(true, Ordering::Relaxed);
        let _ = producer.join();
    }
    group.finish();
}

criterion_group!(benches, latency, step_rate);
criterion_main!(benches);
