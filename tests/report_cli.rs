//! `DIR/report.html`, the dive report an assessor files: one file with
//! nothing outside it (no http:, no file it links to), which Chromium
//! shows with the track drawn and the metrics table; with `--render` the
//! gallery's photographs are in it as thumbnails.

mod browser;

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use browser::{Browser, tool};

fn headless(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_roview"))
        .arg("headless")
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("roview runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn assert_self_contained(html: &str) {
    for outside in ["http:", "https:", "file:", "src=\"/", "href="] {
        assert!(
            !html.contains(outside),
            "the report refers outside itself: {outside}"
        );
    }
    for (i, _) in html.match_indices("src=\"") {
        assert!(
            html[i + 5..].starts_with("data:"),
            "an image not inline at {i}"
        );
    }
}

#[test]
fn the_report_is_one_file_and_chromium_shows_its_track_and_table() {
    let dir = tempfile::tempdir().unwrap();
    let drill = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenarios/tether-drill.toml");
    let out = dir.path().join("tether");
    headless(&[
        "--scenario",
        drill.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_self_contained(&html);
    assert!(
        html.contains("tether-drill.toml") && html.contains("snagged_s"),
        "{}",
        &html[..html.len().min(2000)]
    );
    assert!(
        html.contains("id=\"tether-state\""),
        "the umbilical's states over time"
    );
    assert!(html.contains(&format!(
        "roview replay --log {}",
        out.join("inputs.log").display()
    )));
    if !tool("chromium", "--version") || !tool("chromedriver", "--version") {
        return;
    }
    let browser = Browser::start(&dir.path().join("profile"));
    browser.post(
        "/url",
        serde_json::json!({"url": format!("file://{}", out.join("report.html").display())}),
    );
    std::thread::sleep(Duration::from_millis(500));
    let seen = browser.execute(
        "const t = document.querySelector('#track polyline'); const svg = document.getElementById('track'); \
         svg.scrollIntoView(); const r = svg.getBoundingClientRect(); \
         return [t.getAttribute('points').trim().split(' ').length, document.querySelectorAll('#metrics tr').length, r.left, r.top, r.width, r.height, window.innerWidth];",
    );
    let n = |i: usize| seen[i].as_f64().unwrap();
    assert!(n(0) > 50.0, "the track has {} points", n(0));
    assert!(n(1) >= 7.0, "the table has {} rows", n(1));
    // The screenshot shows the track: its blue line inside the drawing.
    let page = browser.screenshot();
    let width = n(6) as usize;
    let blue = (n(3) as usize..(n(3) + n(5)) as usize)
        .flat_map(|y| (n(2) as usize..(n(2) + n(4)) as usize).map(move |x| (y * width + x) * 4))
        .filter(|&i| i + 2 < page.len() && page[i + 2] > 150 && page[i] < 80 && page[i + 1] < 120)
        .count();
    assert!(
        blue > 200,
        "{blue} blue pixels of the track in the screenshot"
    );
}

#[test]
fn a_rendered_dives_report_carries_its_photographs() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("survey.toml");
    std::fs::write(
        &scenario,
        "duration_s = 90.0\nvessel = \"harbour-tug\"\nvisibility_m = 25.0\n[ocean]\npreset = \"calm\"\n\
         [render]\nquality = \"low\"\n[mission]\nautopilot = true\n",
    )
    .unwrap();
    let out = dir.path().join("survey");
    headless(&[
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--render",
    ]);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_self_contained(&html);
    let photos = std::fs::read_dir(out.join("gallery"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert!(photos > 0, "the survey took photographs");
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), photos);
}
