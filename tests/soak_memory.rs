//! Memory stays flat over long sessions, on the real binary and the real
//! renderer (lavapipe here): a headless `--render --stream` run through
//! 6000 stream frames (5 minutes of 20 fps; flat out, not in real time)
//! and `roview view` through 1000 frames each keep their resident memory
//! within 30 MB of where it stood after the first 100 frames. Before the
//! fix every frame leaked about 200 KB (lavapipe, on the sea surface's
//! vertex shader loop): 1.2 GB over those 6000 frames. The figures are
//! printed (`scripts/test.sh` shows them).

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The most resident memory may grow past its level after 100 frames, MB.
const GROWTH_LIMIT_MB: f64 = 30.0;

fn resident_mb(pid: u32) -> Option<f64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<f64>().ok()? / 1024.0)
}

#[test]
fn soak_headless_stream_memory_stays_flat_over_6000_frames() {
    let dir = tempfile::tempdir().unwrap();
    // Long enough that the run is still going after 6100 rendered frames
    // whatever the renderer's pace: it is stopped with SIGTERM then.
    let scenario = dir.path().join("soak.toml");
    std::fs::write(
        &scenario,
        "duration_s = 7200.0\nstep_hz = 30.0\n[ocean]\npreset = \"inspection\"\n[tether]\ndeployed_m = 20.0\n\
         [[obstacle]]\nkind = \"pile\"\nposition_m = [3.0, -20.0, -6.0]\nradius_m = 0.4\nheight_m = 19.0\n\
         [[input]]\nt_s = 0.0\nsurge = 0.3\nyaw = 0.15\n",
    )
    .unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_roview"))
        .args(["headless", "--scenario"])
        .arg(&scenario)
        .arg("--out")
        .arg(dir.path().join("out"))
        .args([
            "--render",
            "--stream",
            "127.0.0.1:0",
            "--stream-size",
            "320x180",
        ])
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("roview runs");
    let pid = child.id();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let url = lines.next().unwrap().unwrap();
    let base = url
        .trim_start_matches("streaming at ")
        .trim_end_matches('/')
        .to_string();
    let frames = || -> Option<u64> {
        let health: serde_json::Value = ureq::get(&format!("{base}/health"))
            .call()
            .ok()?
            .body_mut()
            .read_json()
            .ok()?;
        health["frames_encoded"].as_u64()
    };
    let deadline = Instant::now() + Duration::from_secs(20 * 60);
    let (mut baseline, mut peak, mut last_frames) = (None::<f64>, 0.0f64, 0);
    while Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(500));
        let (Some(n), Some(rss)) = (frames(), resident_mb(pid)) else {
            panic!("the run ended early");
        };
        last_frames = n;
        if n >= 100 && baseline.is_none() {
            baseline = Some(rss);
        }
        if baseline.is_some() {
            peak = peak.max(rss);
        }
        if n >= 6100 {
            break;
        }
    }
    // SAFETY: signalling our own child.
    unsafe { libc::kill(pid as libc::pid_t, libc::SIGTERM) };
    let status = child.wait().unwrap();
    let baseline = baseline.expect("100 frames");
    let growth = peak - baseline;
    eprintln!(
        "soak: headless --render --stream, {last_frames} frames at 320x180: {baseline:.1} MB after 100 frames, peak {peak:.1} MB ({growth:+.1} MB)"
    );
    assert!(
        last_frames >= 6100,
        "only {last_frames} frames in 20 minutes"
    );
    assert_eq!(status.code(), Some(143), "a clean stop on SIGTERM");
    assert!(
        growth <= GROWTH_LIMIT_MB,
        "resident memory grew {growth:.1} MB over {last_frames} frames"
    );
}

#[test]
fn soak_view_memory_stays_flat_over_1000_frames() {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        assert!(std::env::var_os("CI").is_none(), "CI must install xvfb");
        eprintln!("skipped: xvfb-run is not installed");
        return;
    }
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenarios/tether-drill.toml");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 640x480x24"])
        .arg(env!("CARGO_BIN_EXE_roview"))
        .args(["view", "--scenario"])
        .arg(&scenario)
        .args(["--size", "320x180", "--frames", "1000"])
        // Streaming the pilot's camera it shows: each stream frame is a
        // copy of the window's (the copies' textures, bind groups and
        // readbacks must not pile up).
        .args(["--camera", "fpv", "--render", "--stream", "127.0.0.1:0"])
        .args(["--stream-size", "160x90"])
        .env("RUST_LOG", "info")
        .output()
        .expect("xvfb-run runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = stdout
        .lines()
        .find(|l| l.starts_with("resident memory:"))
        .unwrap_or_else(|| panic!("no memory line in {stdout}"));
    eprintln!("soak: roview view, {line}");
    let growth: f64 = line
        .rsplit('(')
        .next()
        .and_then(|g| g.trim_end_matches(" MB)").parse().ok())
        .unwrap_or_else(|| panic!("unreadable {line}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("the stream's pictures: the window's frames"),
        "the stream drew its own pictures: {stderr}"
    );
    assert!(stdout.contains("presented 1000 frames"), "{stdout}");
    assert!(growth <= GROWTH_LIMIT_MB, "{line}");
}
