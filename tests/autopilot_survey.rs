//! The survey autopilot as the whole stack's integration test: for every
//! shipped vessel, `[mission] autopilot = true` plans stand-offs round the
//! hull and flies them with the pilot's sticks (harbour colliders, Fossen
//! dynamics, the camera's tilt mount, the capture rules) until every
//! inspection point is photographed, within a bounded dive. In strict
//! scoring it stands closer in murky water to keep the image's contrast;
//! the same scenario gives the same results.json, bit for bit, and the
//! command log it writes replays the dive exactly.
//!
//! Caught while building it: a route that grazed a propeller left the
//! vehicle pinned against it (now it slides along and re-plans), and the
//! name board above the waterline was out of reach of a level camera.

use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;
use common::roview;

/// Runs an autopilot dive and returns its results and output folder.
fn dive(dir: &Path, vessel: &str, visibility_m: f64, strict: bool, duration_s: f64) -> Value {
    let scenario = dir.join(format!("{vessel}.toml"));
    std::fs::write(
        &scenario,
        format!(
            "duration_s = {duration_s:.1}\nvessel = \"{vessel}\"\nvisibility_m = {visibility_m:.1}\n\
             [mission]\nautopilot = true\nstrict = {strict}\n"
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let o = roview(&[
        "headless",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        o.status.success(),
        "{vessel}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

fn shipped_vessels() -> Vec<String> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/vessels");
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let path = e.ok()?.path();
            (path.extension()? == "toml").then(|| path.file_stem()?.to_str().map(String::from))?
        })
        .collect();
    names.sort();
    names
}

fn survey_in_clear_water(vessel: &str) {
    let dir = tempfile::tempdir().unwrap();
    let r = dive(dir.path(), vessel, 35.0, false, 3000.0);
    let m = &r["mission"];
    let total = m["total"].as_u64().unwrap();
    assert!(total >= 10, "{vessel}: {m}");
    assert_eq!(m["captured"], m["total"], "{vessel}: {}", r["autopilot"]);
    // A bounded dive: a minute to get going and 40 s a point, well short
    // of the 3000 s the scenario allows.
    let dive_s = m["dive_s"].as_f64().unwrap();
    assert!(dive_s < 60.0 + 40.0 * total as f64, "{vessel}: {dive_s} s");
    assert_eq!(r["outcome"], "completed");
    assert!(
        ["S", "A"].contains(&m["grade"].as_str().unwrap()),
        "{vessel}: {m}"
    );
    // It flew with sticks: every logged command is a stick command in
    // range, never open-loop thrust.
    let log = std::fs::read_to_string(dir.path().join("out/inputs.log")).unwrap();
    let mut commands = 0;
    for line in log.lines().skip(1) {
        let entry: Value = serde_json::from_str(line).unwrap();
        let command = &entry["command"];
        assert!(command.get("thrust_n").is_none(), "{line}");
        for axis in ["surge", "sway", "heave", "yaw"] {
            let s = command["sticks"][axis].as_f64().unwrap();
            assert!(s.abs() <= 1.0, "{line}");
        }
        commands += 1;
    }
    assert!(commands > 1000, "{commands} commands");
}

#[test]
fn the_harbour_tug_is_surveyed_in_clear_water() {
    assert!(shipped_vessels().contains(&"harbour-tug".to_string()));
    survey_in_clear_water("harbour-tug");
}

#[test]
fn every_other_shipped_vessel_is_surveyed_in_clear_water() {
    for vessel in shipped_vessels() {
        if vessel != "harbour-tug" {
            survey_in_clear_water(&vessel);
        }
    }
}

#[test]
fn strict_scoring_stands_closer_in_murky_water_and_keeps_the_contrast() {
    let murky_dir = tempfile::tempdir().unwrap();
    let murky = dive(murky_dir.path(), "harbour-tug", 5.0, true, 3000.0);
    // The plan alone is enough for the clear-water comparison.
    let clear_dir = tempfile::tempdir().unwrap();
    let clear = dive(clear_dir.path(), "harbour-tug", 35.0, true, 1.0);
    let distances = |r: &Value| -> Vec<(u64, f64)> {
        r["autopilot"]["stand_offs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| {
                (
                    s["point"].as_u64().unwrap(),
                    s["distance_m"].as_f64().unwrap(),
                )
            })
            .collect()
    };
    let (murky_d, clear_d) = (distances(&murky), distances(&clear));
    assert_eq!(murky_d.len(), clear_d.len());
    let mut closer = 0;
    for ((p, d5), (q, d35)) in murky_d.iter().zip(&clear_d) {
        assert_eq!(p, q);
        assert!(
            d5 <= &(d35 + 1e-3),
            "point {p}: {d5} m in 5 m, {d35} m in 35 m"
        );
        if d5 + 0.05 < *d35 {
            closer += 1;
        }
    }
    assert!(closer >= 3, "{murky_d:?} vs {clear_d:?}");
    let m5 = murky["autopilot"]["mean_stand_off_m"].as_f64().unwrap();
    let m35 = clear["autopilot"]["mean_stand_off_m"].as_f64().unwrap();
    assert!(m5 < m35, "{m5} vs {m35}");
    // In 5 m water it still takes every point, each with the contrast the
    // image report counts as full (≥ 0.5, i.e. r ≤ 0.15 V).
    let m = &murky["mission"];
    assert_eq!(m["captured"], m["total"], "{m}");
    for c in m["captures"].as_array().unwrap() {
        let contrast = c["image"]["contrast"].as_f64().unwrap();
        assert!(contrast >= 0.5, "{}: contrast {contrast}", c["name"]);
        assert_eq!(c["strict"], true);
    }
}

#[test]
fn the_same_autopilot_dive_gives_the_same_results_and_its_log_replays_it() {
    let dir = tempfile::tempdir().unwrap();
    let first = dive(dir.path(), "patrol-boat", 35.0, false, 3000.0);
    let first_bytes = std::fs::read(dir.path().join("out/results.json")).unwrap();
    let telemetry = std::fs::read(dir.path().join("out/telemetry.csv")).unwrap();
    let again = dive(dir.path(), "patrol-boat", 35.0, false, 3000.0);
    assert_eq!(
        first_bytes,
        std::fs::read(dir.path().join("out/results.json")).unwrap()
    );
    assert_eq!(first, again);
    // The log replays the flown dive, step for step.
    let replay = dir.path().join("replay");
    let log = dir.path().join("out/inputs.log");
    let o = roview(&[
        "replay",
        "--log",
        log.to_str().unwrap(),
        "--out",
        replay.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(telemetry == std::fs::read(replay.join("telemetry.csv")).unwrap());
}
