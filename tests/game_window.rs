//! The game as a trainee starts it, in a virtual X server: `roview` opens
//! the launch menu and quits cleanly; `roview --scenario FILE` dives
//! straight away, renders, and exits 0; the two screenshots, read back from
//! the window itself, are not blank and differ. Settings are saved on the
//! way out, and a corrupt settings file is set aside with a warning while
//! the game starts on defaults.

use std::path::Path;
use std::process::{Command, Output};

fn xvfb_available() -> bool {
    Command::new("xvfb-run")
        .arg("--help")
        .output()
        .is_ok_and(|o| o.status.success() || !o.stdout.is_empty() || !o.stderr.is_empty())
}

/// Runs the game under Xvfb with its config and data in `home`.
fn game(home: &Path, args: &[&str]) -> Output {
    Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24"])
        .arg(env!("CARGO_BIN_EXE_roview"))
        .args(args)
        .args(["--size", "640x360"])
        .env("ROVIEW_CONFIG_DIR", home.join("config"))
        .env("ROVIEW_DATA_DIR", home.join("data"))
        .env("RUST_LOG", "info")
        .output()
        .expect("xvfb-run runs")
}

fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Standard deviation of the luma, 0..255: a blank frame is ~0.
fn spread(rgba: &[u8]) -> f64 {
    let luma: Vec<f64> = rgba
        .chunks_exact(4)
        .map(|p| 0.3 * p[0] as f64 + 0.59 * p[1] as f64 + 0.11 * p[2] as f64)
        .collect();
    let mean = luma.iter().sum::<f64>() / luma.len() as f64;
    (luma.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / luma.len() as f64).sqrt()
}

fn skip_without_xvfb() -> bool {
    if xvfb_available() {
        return false;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI must install xvfb for the window test"
    );
    eprintln!("skipped: xvfb-run is not installed (apt-get install xvfb)");
    true
}

#[test]
fn the_menu_and_a_dive_start_render_and_quit_cleanly() {
    if skip_without_xvfb() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let menu_png = home.path().join("menu.png");
    let o = game(
        home.path(),
        &[
            "--quit-after-s",
            "3",
            "--screenshot",
            menu_png.to_str().unwrap(),
        ],
    );
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "menu: {log}");
    assert!(log.contains("first frame after"), "{log}");
    // Choices persist: the settings were written on the way out.
    let saved = std::fs::read_to_string(home.path().join("config/settings.toml")).unwrap();
    assert!(saved.contains("vessel = \"harbour-tug\""), "{saved}");
    // On a software rasteriser the first run starts at the low preset.
    if log.contains("software renderer") {
        assert!(saved.contains("quality = \"low\""), "{saved}");
    }

    let scenario = home.path().join("dive.toml");
    std::fs::write(
        &scenario,
        "duration_s = 600.0\nvessel = \"harbour-tug\"\nvisibility_m = 20.0\n[tether]\nenabled = true\n",
    )
    .unwrap();
    let dive_png = home.path().join("dive.png");
    let o = game(
        home.path(),
        &[
            "--scenario",
            scenario.to_str().unwrap(),
            // The dive warms the renderer up before its first frame (a
            // few seconds in a debug build beside the other tests).
            "--quit-after-s",
            "8",
            "--screenshot",
            dive_png.to_str().unwrap(),
        ],
    );
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "dive: {log}");
    let frames: u64 = log
        .split("dive frames: ")
        .nth(1)
        .and_then(|s| s.split(',').next())
        .and_then(|n| n.trim().parse().ok())
        .unwrap_or(0);
    assert!(frames >= 3, "the dive rendered {frames} frames: {log}");

    // The dive was kept in the data folder, and its command log replays.
    let dives: Vec<_> = std::fs::read_dir(home.path().join("data/dives"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    assert_eq!(dives.len(), 1, "{dives:?}");
    let results = std::fs::read_to_string(dives[0].join("results.json")).unwrap();
    assert!(results.contains("\"mission\""), "{results}");
    let replay = home.path().join("replay");
    let o = Command::new(env!("CARGO_BIN_EXE_roview"))
        .args(["replay", "--log"])
        .arg(dives[0].join("inputs.log"))
        .arg("--out")
        .arg(&replay)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = std::fs::read_to_string(replay.join("telemetry.csv"))
        .unwrap()
        .lines()
        .count();
    // Every step the game flew, and no other: a header and a row a step
    // (how many fit in the 8 s depends on the machine's load, not the
    // game).
    let flown: serde_json::Value = serde_json::from_str(&results).unwrap();
    let steps = flown["steps"]
        .as_u64()
        .expect("results.json has the steps flown");
    assert!(steps > 0, "the dive flew no step: {results}");
    assert_eq!(
        rows as u64,
        steps + 1,
        "the replay's rows against the dive's steps"
    );

    let (mw, mh, menu) = read_png(&menu_png);
    let (dw, dh, dive) = read_png(&dive_png);
    assert_eq!((mw, mh), (640, 360));
    assert_eq!((dw, dh), (640, 360));
    assert!(spread(&menu) > 8.0, "menu looks blank: {}", spread(&menu));
    assert!(spread(&dive) > 8.0, "dive looks blank: {}", spread(&dive));
    let differing = menu
        .chunks_exact(4)
        .zip(dive.chunks_exact(4))
        .filter(|(a, b)| {
            (0..3)
                .map(|c| (a[c] as i32 - b[c] as i32).abs())
                .sum::<i32>()
                > 60
        })
        .count();
    assert!(
        differing > (640 * 360) / 5,
        "menu and dive look alike: {differing} pixels differ"
    );
}

#[test]
fn a_corrupt_settings_file_is_set_aside_and_defaults_are_used() {
    if skip_without_xvfb() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let config = home.path().join("config");
    std::fs::create_dir_all(&config).unwrap();
    let garbage = "vessel = \"patrol-boat\"\nvisibility_m = = 12\n";
    std::fs::write(config.join("settings.toml"), garbage).unwrap();
    let o = game(home.path(), &["--quit-after-s", "2"]);
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{log}");
    assert!(
        log.contains("settings.toml") && log.contains("line 2"),
        "{log}"
    );
    assert_eq!(
        log.matches("using default settings").count(),
        1,
        "the warning is logged once: {log}"
    );
    // The player's file is kept, not lost, and a good one replaces it.
    assert_eq!(
        std::fs::read_to_string(config.join("settings.toml.corrupt")).unwrap(),
        garbage
    );
    let fresh = std::fs::read_to_string(config.join("settings.toml")).unwrap();
    assert!(fresh.contains("visibility_m = 15"), "{fresh}");
}

/// A settings file naming a vessel that is no longer installed: the game
/// falls back to the first installed vessel with a cue, reaches the menu
/// and quits on `--quit-after-s` (it spun on one core forever, drawing
/// nothing and ignoring the timer).
#[test]
fn a_missing_saved_vessel_falls_back_to_the_first_installed() {
    if skip_without_xvfb() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let config = home.path().join("config");
    std::fs::create_dir_all(&config).unwrap();
    std::fs::write(config.join("settings.toml"), "vessel = \"no-such-ship\"\n").unwrap();
    let shot = home.path().join("menu.png");
    let o = game(
        home.path(),
        &[
            "--quit-after-s",
            "3",
            "--screenshot",
            shot.to_str().unwrap(),
        ],
    );
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{log}");
    assert!(
        log.contains("no-such-ship") && log.contains("not installed"),
        "{log}"
    );
    assert!(
        log.contains("first frame after"),
        "the menu was drawn: {log}"
    );
    assert!(log.contains("quitting after"), "{log}");
    let (_, _, rgba) = read_png(&shot);
    assert!(spread(&rgba) > 2.0, "the menu's picture is not blank");
    let saved = std::fs::read_to_string(config.join("settings.toml")).unwrap();
    assert!(!saved.contains("no-such-ship"), "{saved}");
}

/// The launch menu's default dive (`--dive` presses Dive with the saved
/// choices: the harbour tug, 15 m water, LoF 2, 0.2 kn, the umbilical at
/// 40 m), flown hands off for 30 s past the deploy sequence: the dive's
/// saved command log replays without the cable ever reading snagged, and
/// with its route finite.
#[test]
fn the_menus_default_dive_hands_off_never_snags_the_umbilical() {
    if skip_without_xvfb() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let shot = home.path().join("dive.png");
    let o = game(
        home.path(),
        &[
            "--dive",
            "--quit-after-s",
            "38",
            "--screenshot",
            shot.to_str().unwrap(),
        ],
    );
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "dive: {log}");
    let dives: Vec<_> = std::fs::read_dir(home.path().join("data/dives"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    assert_eq!(dives.len(), 1, "{dives:?}");
    let replay = home.path().join("replay");
    let o = Command::new(env!("CARGO_BIN_EXE_roview"))
        .args(["replay", "--log"])
        .arg(dives[0].join("inputs.log"))
        .arg("--out")
        .arg(&replay)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut reader = csv::Reader::from_path(replay.join("telemetry.csv")).unwrap();
    let headers = reader.headers().unwrap().clone();
    let column = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let (t, state, required) = (
        column("t_s"),
        column("tether_state"),
        column("tether_required_m"),
    );
    let mut rows = 0;
    for record in reader.records() {
        let record = record.unwrap();
        rows += 1;
        assert_ne!(&record[state], "snagged", "snagged at t = {} s", &record[t]);
        let r: f64 = record[required].parse().unwrap();
        assert!(
            r.is_finite() && r < 200.0,
            "route {r} m at t = {} s",
            &record[t]
        );
    }
    // At least 30 s past the 6 s deploy were flown (240 steps a second;
    // a slow software renderer may lose a little of the wall time).
    assert!(rows as f64 / 240.0 > 30.0, "the dive ran {rows} steps");
    let (w, h, pixels) = read_png(&shot);
    assert_eq!((w, h), (640, 360));
    assert!(spread(&pixels) > 4.0, "the dive looks blank");
}

/// The mean colour of a JPEG, 0..255 per channel.
fn mean_rgb_jpeg(jpeg: &[u8]) -> [f64; 3] {
    let mut decoder = zune_jpeg::JpegDecoder::new(std::io::Cursor::new(jpeg));
    let pixels = decoder.decode().expect("a JPEG");
    let n = (pixels.len() / 3).max(1) as f64;
    let mut sum = [0.0; 3];
    for p in pixels.chunks_exact(3) {
        for c in 0..3 {
            sum[c] += p[c] as f64;
        }
    }
    sum.map(|s| s / n)
}

/// The stream follows the dive: the game with `--stream` dives (the
/// launch on the chase camera, the stream's pictures drawn for it; then
/// on the pilot's camera, the pictures the window's own) on the tug
/// in 5 m water, then ("Fly again", pressed by the rota after 1 s on the
/// results) on the patrol boat in 35 m water. Each dive gives the stream
/// its own water (the murky harbour's snapshot has less blue over red than
/// the clear one's: coastal water's yellow substance absorbs the blue,
/// Jerlov 1976), the stream's clock restarts with each dive, frames arrive
/// within 2 s of dive time of each start, and between the dives the viewer
/// is told the result.
#[test]
fn the_games_stream_follows_each_dive_and_its_water() {
    if skip_without_xvfb() {
        return;
    }
    use std::io::{BufRead, BufReader};
    use std::os::unix::process::CommandExt;
    use std::process::Stdio;
    let home = tempfile::tempdir().unwrap();
    let tug = home.path().join("tug-5m.toml");
    std::fs::write(
        &tug,
        "duration_s = 12.0\nvessel = \"harbour-tug\"\nvisibility_m = 5.0\n[render]\nquality = \"low\"\n",
    )
    .unwrap();
    let patrol = home.path().join("patrol-35m.toml");
    std::fs::write(
        &patrol,
        "duration_s = 12.0\nvessel = \"patrol-boat\"\nvisibility_m = 35.0\n[render]\nquality = \"low\"\n",
    )
    .unwrap();
    let mut child = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24"])
        .arg(env!("CARGO_BIN_EXE_roview"))
        .arg("--scenario")
        .arg(&tug)
        .arg("--scenario")
        .arg(&patrol)
        .args(["--next-dive-after-s", "1", "--quit-after-s", "90"])
        .args([
            "--stream",
            "127.0.0.1:0",
            "--render",
            "--stream-size",
            "160x90",
        ])
        .args(["--size", "640x360"])
        .env("ROVIEW_CONFIG_DIR", home.path().join("config"))
        .env("ROVIEW_DATA_DIR", home.path().join("data"))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        // Its own process group, so the end of the test stops xvfb-run,
        // the X server and the game together (killing xvfb-run alone left
        // the server running after every run of the suite).
        .process_group(0)
        .spawn()
        .expect("xvfb-run runs");
    struct Kill(std::process::Child);
    impl Drop for Kill {
        fn drop(&mut self) {
            // SAFETY: signalling the test's own child's process group.
            unsafe { libc::kill(-(self.0.id() as libc::pid_t), libc::SIGTERM) };
            let _ = self.0.wait();
        }
    }
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let child = Kill(child);
    let url = lines
        .find_map(|l| l.ok()?.strip_prefix("streaming at ").map(str::to_owned))
        .expect("the stream's address on stdout")
        .trim_end_matches('/')
        .to_string();
    // Poll where the trainee is; each dive is a run of `diving` samples
    // whose dive time does not go back.
    let mut dives: Vec<Vec<(f64, u64, [f64; 3])>> = Vec::new();
    let mut saw_result_between = false;
    let mut saw_sonar = false;
    let mut last_time = f64::INFINITY;
    let hang_guard = std::time::Instant::now() + std::time::Duration::from_secs(150);
    while dives.len() < 3 && std::time::Instant::now() < hang_guard {
        std::thread::sleep(std::time::Duration::from_millis(200));
        let Ok(r) = ureq::get(&format!("{url}/health")).call() else {
            continue;
        };
        let health: serde_json::Value = r.into_body().read_json().unwrap();
        let t = &health["telemetry"];
        match t["phase"].as_str() {
            Some("results") => {
                saw_result_between |= !dives.is_empty();
                last_time = f64::INFINITY;
                continue;
            }
            Some("diving") => {}
            _ => continue,
        }
        let time_s = t["time_s"].as_f64().unwrap();
        if time_s < last_time {
            dives.push(Vec::new());
        }
        last_time = time_s;
        let seq = health["last_frame"].as_u64().unwrap_or(0);
        let jpeg = ureq::get(&format!("{url}/snapshot.jpg"))
            .call()
            .ok()
            .and_then(|r| r.into_body().read_to_vec().ok());
        let rgb = jpeg.map_or([f64::NAN; 3], |j| mean_rgb_jpeg(&j));
        dives.last_mut().unwrap().push((time_s, seq, rgb));
        // The sonar's fan, pinged and drawn on the game's sonar thread.
        let fan = ureq::get(&format!("{url}/sonar.jpg"))
            .call()
            .ok()
            .and_then(|r| r.into_body().read_to_vec().ok());
        saw_sonar |= fan.is_some_and(|j| j.starts_with(&[0xFF, 0xD8]) && j.len() > 1000);
    }
    drop(child);
    assert!(saw_sonar, "no sonar fan on the stream while diving");
    assert!(dives.len() >= 2, "saw {} dives on the stream", dives.len());
    assert!(saw_result_between, "the viewer was never told the result");
    // Frames arrive within 2 s of dive time of each start: a frame newer
    // than the last one before the dive, while the dive is young.
    let mut before = 0;
    for (i, dive) in dives.iter().take(2).enumerate() {
        let fresh = dive.iter().find(|(_, seq, _)| *seq > before);
        let (t, _, _) = fresh.unwrap_or_else(|| panic!("dive {i}: no frame at all: {dive:?}"));
        if i > 0 {
            assert!(
                *t <= 2.0,
                "dive {i}: first new frame at {t:.1} s of dive time"
            );
        }
        before = dive.last().map_or(before, |s| s.1);
    }
    // The waters: mean colour over each dive's settled samples (after the
    // first 2 s, so no frame of the previous dive is counted).
    let mean = |dive: &[(f64, u64, [f64; 3])]| {
        let settled: Vec<[f64; 3]> = (dive.iter())
            .filter(|(t, _, rgb)| *t > 2.0 && rgb[0].is_finite())
            .map(|s| s.2)
            .collect();
        assert!(!settled.is_empty(), "no settled frames: {dive:?}");
        let n = settled.len() as f64;
        [0, 1, 2].map(|c| settled.iter().map(|p| p[c]).sum::<f64>() / n)
    };
    let (murky, clear) = (mean(&dives[0]), mean(&dives[1]));
    let blue_over_red = |c: [f64; 3]| c[2] - c[0];
    assert!(
        blue_over_red(clear) - blue_over_red(murky) >= 10.0,
        "5 m water {murky:?} vs 35 m water {clear:?}"
    );
}

/// A surveyed dive's results at 1280×720: every captured row of the 15
/// points is on screen (egui's own layout, which the game logs), captured
/// rows first; the screen reopens from the dive's folder with `--results`.
#[test]
fn the_results_screen_shows_every_captured_row_at_1280x720() {
    if skip_without_xvfb() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let dive = home.path().join("survey");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenarios/hull-survey.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_roview"))
        .args(["headless", "--render", "--scenario"])
        .arg(&scenario)
        .arg("--out")
        .arg(&dive)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dive.join("results.json")).unwrap()).unwrap();
    let captured = results["mission"]["captured"].as_u64().unwrap();
    assert!(captured >= 10, "the survey captured {captured}");
    let shot = home.path().join("results.png");
    let o = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1400x900x24"])
        .arg(env!("CARGO_BIN_EXE_roview"))
        .arg("--results")
        .arg(&dive)
        .args(["--size", "1280x720", "--quit-after-s", "3", "--screenshot"])
        .arg(&shot)
        .env("ROVIEW_CONFIG_DIR", home.path().join("config"))
        .env("ROVIEW_DATA_DIR", home.path().join("data"))
        .env("RUST_LOG", "info")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let line = err
        .lines()
        .find(|l| l.contains("results table:"))
        .unwrap_or_else(|| panic!("no results table drawn: {err}"));
    let numbers: Vec<u64> = line
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|w| w.parse().ok())
        .collect();
    let (shown, rows, logged_captured) = (
        numbers[numbers.len() - 3],
        numbers[numbers.len() - 2],
        numbers[numbers.len() - 1],
    );
    assert_eq!(rows, 15, "{line}");
    assert_eq!(logged_captured, captured, "{line}");
    assert!(shown >= captured, "{line}");
    let (w, h, rgba) = read_png(&shot);
    assert_eq!((w, h), (1280, 720));
    assert!(spread(&rgba) > 10.0, "the screenshot is blank");
}
