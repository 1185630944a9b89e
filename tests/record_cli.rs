//! The trainee's record from the command line: headless runs given
//! `--trainee` go into the record in the data folder, two processes
//! writing at once lose nothing, `roview progress` lists them as a table,
//! JSON or CSV, and a corrupt record is set aside while the dive is kept.

use std::path::Path;
use std::process::{Command, Output};

const DRILL: &str = "duration_s = 2.0\n[ocean]\npreset = \"still\"\n[scene]\nseabed_depth_m = 20.0\n\
    [drill]\nname = \"Two seconds\"\ndepth_m = 5.0\n[[assessment]]\nmetric = \"depth_rms_m\"\npass_below = 0.5\n";

fn roview(data: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roview"))
        .args(args)
        .env("ROVIEW_DATA_DIR", data)
        .env("RUST_LOG", "warn")
        .output()
        .expect("roview runs")
}

fn fly(data: &Path, scenario: &Path, out: &Path, trainee: &str) -> Output {
    let out = out.to_str().unwrap();
    roview(
        data,
        &[
            "headless",
            "--scenario",
            scenario.to_str().unwrap(),
            "--out",
            out,
            "--trainee",
            trainee,
        ],
    )
}

#[test]
fn two_trainees_flying_at_once_are_all_recorded_and_listed() {
    let dir = tempfile::tempdir().unwrap();
    let (data, scenario) = (dir.path().join("data"), dir.path().join("drill.toml"));
    std::fs::write(&scenario, DRILL).unwrap();
    let flights: Vec<_> = ["Ada", "Brunel"]
        .into_iter()
        .map(|trainee| {
            let (data, scenario, dir) = (data.clone(), scenario.clone(), dir.path().to_path_buf());
            std::thread::spawn(move || {
                for k in 0..5 {
                    let out = fly(
                        &data,
                        &scenario,
                        &dir.join(format!("{trainee}-{k}")),
                        trainee,
                    );
                    assert!(
                        out.status.success(),
                        "{}",
                        String::from_utf8_lossy(&out.stderr)
                    );
                }
            })
        })
        .collect();
    for f in flights {
        f.join().unwrap();
    }
    let json = roview(&data, &["progress", "--json"]);
    assert!(
        json.status.success(),
        "{}",
        String::from_utf8_lossy(&json.stderr)
    );
    let dives: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let dives = dives.as_array().unwrap();
    assert_eq!(dives.len(), 10);
    for name in ["Ada", "Brunel"] {
        assert_eq!(dives.iter().filter(|d| d["trainee"] == name).count(), 5);
    }
    let d = &dives[0];
    assert_eq!(d["drill"], "Two seconds");
    assert!(d["folder"].as_str().unwrap().contains("-"));
    let depth = d["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "depth_rms_m")
        .unwrap();
    assert_eq!(depth["pass_below"], 0.5);
    // Only Ada's, as CSV: a row per dive and metric.
    let csv = roview(&data, &["progress", "--trainee", "Ada", "--csv"]);
    let text = String::from_utf8(csv.stdout).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows[0].starts_with("trainee,recorded_utc,"));
    assert!(rows[1..].iter().all(|r| r.starts_with("Ada,")));
    assert_eq!(
        rows[1..]
            .iter()
            .filter(|r| r.contains(",depth_rms_m,"))
            .count(),
        5
    );
    let table = roview(&data, &["progress", "--trainee", "Brunel"]);
    let table = String::from_utf8(table.stdout).unwrap();
    assert_eq!(
        table.lines().filter(|l| l.starts_with("Brunel")).count(),
        5,
        "{table}"
    );
}

#[test]
fn a_corrupt_record_is_set_aside_and_the_dive_kept() {
    let dir = tempfile::tempdir().unwrap();
    let (data, scenario) = (dir.path().join("data"), dir.path().join("drill.toml"));
    std::fs::create_dir_all(&data).unwrap();
    std::fs::write(&scenario, DRILL).unwrap();
    std::fs::write(
        data.join("record.sqlite"),
        b"garbage, not SQLite".repeat(100),
    )
    .unwrap();
    let out = dir.path().join("run");
    let flown = fly(&data, &scenario, &out, "Ada");
    assert!(flown.status.success());
    let said = String::from_utf8_lossy(&flown.stderr);
    assert!(said.contains("record.sqlite.corrupt"), "{said}");
    assert!(
        out.join("results.json").exists(),
        "the dive's folder is kept"
    );
    assert!(data.join("record.sqlite.corrupt").exists());
    let json = roview(&data, &["progress", "--json"]);
    let dives: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(dives.as_array().unwrap().len(), 1);
    // A bad name is refused before anything flies.
    let bad = fly(&data, &scenario, &out, " ");
    assert_eq!(bad.status.code(), Some(2));
}
