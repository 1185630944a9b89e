//! The game loop as the trainee runs it: frame time of the full
//! loop (fixed sim steps + the renderer on the window's surface + the egui
//! HUD) at 1280×720 at the low and medium presets, as shipped (the dynamic
//! resolution holding 30 fps: the share of the preset's resolution it
//! drew at is printed) and at the preset's fixed resolution
//! (`ROVIEW_GAME_LOOP_SIZE=1920x1080 ROVIEW_GAME_LOOP_PRESETS=low,medium,high`
//! for another size and presets, `ROVIEW_GAME_LOOP_FIXED=0` without the
//! fixed-resolution rows), and startup time to the first menu frame (target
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

/// One launch: (mean dive frame ms, first frame ms, % of the preset's
/// resolution).
fn launch(home: &Path, args: &[&str]) -> Option<(f64, f64, f64)> {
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
    let scale = number_after("ms (sim + render + HUD), at").unwrap_or(f64::NAN);
    Some((frame, first, scale))
}

fn game_loop(c: &mut Criterion) {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        eprintln!("game_loop: xvfb-run is not installed; skipped");
        return;
    }
    let home = tempfile::tempdir().expect("a temp dir");
    std::fs::create_dir_all(home.path().join("config")).expect("config dir");
    // The window size and presets, for the GPU script (1920x1080, every
    // preset); by default the reference machine's 1280x720 at low and
    // medium, its targets.
    let size = std::env::var("ROVIEW_GAME_LOOP_SIZE").unwrap_or_else(|_| "1280x720".into());
    let presets = std::env::var("ROVIEW_GAME_LOOP_PRESETS").unwrap_or_else(|_| "low,medium".into());
    let mut group = c.benchmark_group("game_loop");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(1));
    group.warm_up_time(Duration::from_millis(1));
    let mut summary = Vec::new();
    // The fixed-resolution rows too, unless `ROVIEW_GAME_LOOP_FIXED=0`
    // (the GPU script: a GPU holds the rate at full resolution anyway).
    let fixed_too = std::env::var("ROVIEW_GAME_LOOP_FIXED").map_or(true, |v| v != "0");
    let runs = presets
        .split(',')
        .map(str::trim)
        .filter(|q| !q.is_empty())
        .flat_map(|q| [(q, true), (q, false)])
        .filter(|&(_, dynamic)| dynamic || fixed_too);
    for (quality, dynamic) in runs {
        // Vsync off: measure the loop, not the display's refresh.
        std::fs::write(
            home.path().join("config/settings.toml"),
            format!("vsync = false\nquality = \"{quality}\"\ndynamic_resolution = {dynamic}\n"),
        )
        .expect("settings");
        let scenario = home.path().join(format!("dive-{quality}.toml"));
        std::fs::write(
            &scenario,
            format!(
                "duration_s = 600.0\nvessel = \"harbour-tug\"\nvisibility_m = 15.0\n\
                 [tether]\nenabled = true\n[render]\nquality = \"{quality}\"\n"
            ),
        )
        .expect("scenario");
        let scenario = scenario.to_string_lossy().into_owned();
        let dive_args = [
            "--scenario",
            &scenario,
            "--quit-after-s",
            "8",
            "--size",
            &size,
        ];
        let mut frames = Vec::new();
        let mut scales = Vec::new();
        let name = if dynamic {
            format!("dive frame {size} {quality}")
        } else {
            format!("dive frame {size} {quality} fixed resolution")
        };
        group.bench_function(&name, |b| {
            b.iter_custom(|iters| {
                let (frame_ms, _, scale) =
                    launch(home.path(), &dive_args).unwrap_or((f64::NAN, f64::NAN, f64::NAN));
                frames.push(frame_ms);
                scales.push(scale);
                Duration::from_secs_f64(frame_ms.max(0.0) / 1e3) * iters as u32
            })
        });
        summary.push((name, median(&mut frames), median(&mut scales)));
    }
    let menu_args = ["--quit-after-s", "1", "--size", size.as_str()];
    let mut startups = Vec::new();
    group.bench_function("startup to the menu", |b| {
        b.iter_custom(|iters| {
            let (_, first_ms, _) =
                launch(home.path(), &menu_args).unwrap_or((f64::NAN, f64::NAN, f64::NAN));
            startups.push(first_ms);
            Duration::from_secs_f64(first_ms.max(0.0) / 1e3) * iters as u32
        })
    });
    group.finish();
    for (name, frame, scale) in summary {
        println!(
            "{name}: {frame:.1} ms a frame ({:.1} fps) at {scale:.0}% of the preset's resolution",
            1e3 / frame
        );
    }
    println!(
        "startup to the menu {:.0} ms (target <= 2000)",
        median(&mut startups)
    );
}

/// The median of the finite samples (NaN when none).
fn median(v: &mut Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

criterion_group!(benches, game_loop);
criterion_main!(benches);
