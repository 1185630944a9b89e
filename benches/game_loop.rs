//! The game loop as the trainee runs it (issue 8): frame time of the full
//! loop (fixed sim steps + the renderer on the window's surface + the egui
//! HUD) at 1280×720, and startup time to the first menu frame (target
//! ≤ 2 s after the build). Each sample launches the real `roview` binary in
//! a virtual X server (`xvfb-run`) on whatever adapter the machine has
//! (lavapipe here), with vsync off so frames are not held to a display,
//! and reads the figures the game logs on the way out.
//!
//! Run: `cargo bench --bench game_loop` (needs xvfb).

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

/// One launch: (mean dive frame ms, first frame ms).
fn launch(home: &Path, args: &[&str]) -> Option<(f64, f64)> {
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1920x1080x24"])
        .arg(env!("CARGO_BIN_EXE_roview"))
        .args(args)
        .env("ROVIEW_CONFIG_DIR", home.join("config"))
        .env("ROVIEW_DATA_DIR", home.join("data"))
        .env("RUST_LOG", "info")
        .output()
        .ok()?;
    let log = String::from_utf8_lossy(&out.stderr);
    let number_after = |marker: &str| -> Option<f64> {
        let rest = log.split(marker).nth(1)?;
        let digits: String = rest
            .trim_start()
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.')
            .collect();
        digits.parse().ok()
    };
    let first = number_after("first frame after")?;
    let frame = number_after("mean frame").unwrap_or(f64::NAN);
    Some((frame, first))
}

fn game_loop(c: &mut Criterion) {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        eprintln!("game_loop: xvfb-run is not installed; skipped");
        return;
    }
    let home = tempfile::tempdir().expect("a temp dir");
    std::fs::create_dir_all(home.path().join("config")).expect("config dir");
    // Vsync off: measure the loop, not the display's refresh.
    std::fs::write(
        home.path().join("config/settings.toml"),
        "vsync = false\nquality = \"medium\"\n",
    )
    .expect("settings");
    let scenario = home.path().join("dive.toml");
    std::fs::write(
        &scenario,
        "duration_s = 600.0\nvessel = \"harbour-tug\"\nvisibility_m = 15.0\n\
         [tether]\nenabled = true\n[render]\nquality = \"medium\"\n",
    )
    .expect("scenario");
    let dive_args = [
        "--scenario",
        scenario.to_str().unwrap_or_default(),
        "--quit-after-s",
        "8",
        "--size",
        "1280x720",
    ];
    let menu_args = ["--quit-after-s", "1", "--size", "1280x720"];

    let mut frames = Vec::new();
    let mut startups = Vec::new();
    let mut group = c.benchmark_group("game_loop");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(1));
    group.warm_up_time(Duration::from_millis(1));
    group.bench_function("dive frame 1280x720 medium", |b| {
        b.iter_custom(|iters| {
            let (frame_ms, _) = launch(home.path(), &dive_args).unwrap_or((f64::NAN, f64::NAN));
            frames.push(frame_ms);
            Duration::from_secs_f64(frame_ms.max(0.0) / 1e3) * iters as u32
        })
    });
    group.bench_function("startup to the menu", |b| {
        b.iter_custom(|iters| {
            let (_, first_ms) = launch(home.path(), &menu_args).unwrap_or((f64::NAN, f64::NAN));
            startups.push(first_ms);
            Duration::from_secs_f64(first_ms.max(0.0) / 1e3) * iters as u32
        })
    });
    group.finish();
    let median = |v: &mut Vec<f64>| {
        v.retain(|x| x.is_finite());
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let frame = median(&mut frames);
    println!(
        "game loop at 1280x720 (medium): {frame:.1} ms a frame ({:.1} fps); startup to the menu {:.0} ms (target <= 2000)",
        1e3 / frame,
        median(&mut startups)
    );
}

criterion_group!(benches, game_loop);
criterion_main!(benches);
