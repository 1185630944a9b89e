//! The instructor's console on a headless tethered run, as an instructor
//! uses it in Chromium (driven over WebDriver):
//!
//! - the plan view draws the vehicle within 0.5 m of where its telemetry
//!   has it, and the umbilical's state;
//! - clicking "Lose thruster" with thruster 1 (a horizontal one) makes
//!   the run's telemetry show the coupled effect: full surge now yaws
//!   (the heading swings before the hold takes it back) and the surge
//!   speed falls by what the allocation predicts, within 10%;
//! - the event list shows the fault, and `events.jsonl` keeps it.

mod browser;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use browser::{Browser, tool};
use roview_marine::{PerThruster, PilotParameters, ThrusterAllocation, VehicleParameters};

/// Full surge from the start, in still water, on a long slack umbilical.
const DRILL: &str = r#"duration_s = 45.0
seed = 2
[start]
position_m = [0.0, -6.0, 0.0]
heading_deg = 0.0
[ocean]
preset = "still"
[scene]
seabed_depth_m = 20.0
[tether]
enabled = true
deployed_m = 100.0
capacity_m = 150.0
anchor_m = [0.0, 0.0, 2.0]
[[obstacle]]
kind = "pile"
position_m = [8.0, -20.0, -10.0]
radius_m = 0.4
height_m = 20.0
[[input]]
t_s = 0.0
surge = 1.0
"#;

struct Rows {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Rows {
    fn read(path: &Path) -> Self {
        let mut r = csv::Reader::from_path(path).unwrap();
        let header = r.headers().unwrap().iter().map(str::to_owned).collect();
        let rows = r
            .records()
            .map(|rec| rec.unwrap().iter().map(str::to_owned).collect())
            .collect();
        Self { header, rows }
    }

    fn at(&self, t_s: f64) -> &Vec<String> {
        let t = self.col("t_s");
        self.rows
            .iter()
            .min_by(|a, b| {
                let da = (a[t].parse::<f64>().unwrap() - t_s).abs();
                let db = (b[t].parse::<f64>().unwrap() - t_s).abs();
                da.total_cmp(&db)
            })
            .unwrap()
    }

    fn col(&self, name: &str) -> usize {
        self.header.iter().position(|h| h == name).unwrap()
    }

    fn value(&self, t_s: f64, name: &str) -> f64 {
        self.at(t_s)[self.col(name)].parse().unwrap()
    }
}

#[test]
fn losing_a_thruster_from_the_console_couples_surge_into_yaw() {
    if !tool("chromium", "--version") || !tool("chromedriver", "--version") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("drill.toml");
    std::fs::write(&scenario, DRILL).unwrap();
    let out = dir.path().join("run");
    let (mut child, console) = stream_run(&scenario, &out);
    let browser = Browser::start(&dir.path().join("profile"));
    browser.post("/url", serde_json::json!({ "url": console }));
    // The page draws the plan as it comes (twice a second).
    // Polled at most 150 times (30 s of the page's updates): a bounded
    // wait, not a speed figure.
    let mut polls = 0;
    let drawn = loop {
        let d = browser.execute(
            "const p = document.getElementById('plan').dataset; \
             return p.t ? [p.t, p.vehicleEast, p.vehicleNorth, p.cableState] : null;",
        );
        if d.is_array() && d[0].as_str().unwrap().parse::<f64>().unwrap() > 5.0 {
            break d;
        }
        polls += 1;
        assert!(polls < 150, "no plan drawn");
        std::thread::sleep(Duration::from_millis(200));
    };
    let num = |v: &serde_json::Value| v.as_str().unwrap().parse::<f64>().unwrap();
    let (drawn_t, drawn_east, drawn_north) = (num(&drawn[0]), num(&drawn[1]), num(&drawn[2]));
    assert_eq!(drawn[3], "slack", "the cable's state on the plan");
    // Wait for the steady full-surge speed, then lose thruster 1.
    loop {
        let t = browser.execute("return Number(document.getElementById('plan').dataset.t);");
        if t.as_f64().unwrap() >= 15.0 {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    browser.click("#lose-thruster");
    std::thread::sleep(Duration::from_secs(2));
    let listed = browser.text("#events");
    assert!(
        listed.contains("fault: thruster 1 lost"),
        "event list: {listed:?}"
    );
    assert!(child.wait().unwrap().success());

    let rows = Rows::read(&out.join("telemetry.csv"));
    // Where the page drew the vehicle, against its telemetry then.
    let (east, north) = (rows.value(drawn_t, "x_m"), -rows.value(drawn_t, "z_m"));
    let off = ((drawn_east - east).powi(2) + (drawn_north - north).powi(2)).sqrt();
    assert!(off < 0.5, "drawn {off:.2} m from the telemetry's position");
    // When the fault struck: the first step thruster 1 delivered nothing.
    let t_col = rows.col("t_s");
    let struck = rows
        .rows
        .iter()
        .find(|r| {
            r[rows.col("thrust_1_n")].parse::<f64>().unwrap() == 0.0
                && r[t_col].parse::<f64>().unwrap() > 1.0
        })
        .map(|r| r[t_col].parse::<f64>().unwrap())
        .expect("thruster 1 lost in the telemetry");
    assert!((15.0..25.0).contains(&struck), "struck at {struck} s");
    // Full surge now yaws.
    let swing = rows
        .rows
        .iter()
        .filter(|r| r[t_col].parse::<f64>().unwrap() > struck)
        .map(|r| {
            let h: f64 = r[rows.col("heading_deg")].parse().unwrap();
            (h + 180.0).rem_euclid(360.0) - 180.0
        })
        .fold(0.0f64, |m, h| m.max(h.abs()));
    assert!(swing > 5.0, "the heading swung {swing:.1}°");
    // The surge speed falls as the allocation predicts (2/3 of the surge
    // delivered with the heading held), against the speed it had.
    let v = VehicleParameters::roview();
    let mut health = PerThruster::repeat(1.0);
    health[0] = 0.0;
    let share = ThrusterAllocation::for_vehicle(&v).surge_share_with_heading_held(
        &health,
        v.thrust_max_positive[0],
        v.thrust_max_positive[5],
    );
    let law = PilotParameters::for_vehicle(&v);
    let predicted_ratio = law.steady_full_surge_mps(&v, share) / law.steady_full_surge_mps(&v, 1.0);
    let before = rows.value(struck - 1.0, "u_mps");
    let after = rows.value(44.5, "u_mps");
    let ratio = after / before;
    assert!(
        (ratio - predicted_ratio).abs() <= 0.1 * predicted_ratio,
        "surge {before:.3} → {after:.3} m/s: ×{ratio:.3}, predicted ×{predicted_ratio:.3}"
    );
    let events = std::fs::read_to_string(out.join("events.jsonl")).unwrap();
    assert!(
        events
            .lines()
            .any(|l| l.contains(r#""kind":"fault_injected","fault":"thruster_lost""#)),
        "{events}"
    );
}

/// A run of `scenario` streaming telemetry (no pictures) in real time;
/// its console's URL.
fn stream_run(scenario: &Path, out: &Path) -> (std::process::Child, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_roview"))
        .args(["headless", "--scenario"])
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args([
            "--stream",
            "127.0.0.1:0",
            "--realtime",
            "--stream-linger-s",
            "0",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("roview runs");
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let console = loop {
        let line = lines.next().expect("the console's URL").unwrap();
        if let Some(url) = line.strip_prefix("instructor's console at ") {
            break url.to_string();
        }
    };
    (child, console)
}

/// The classroom shows two trainees' runs at once, each tile its own
/// simulator's state and plan; more than eight trainees are refused.
#[test]
fn the_classroom_shows_each_trainees_run() {
    if !tool("chromium", "--version") || !tool("chromedriver", "--version") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("drill.toml");
    std::fs::write(
        &scenario,
        DRILL.replace("duration_s = 45.0", "duration_s = 25.0"),
    )
    .unwrap();
    let mut runs: Vec<_> = (0..2)
        .map(|k| stream_run(&scenario, &dir.path().join(format!("run{k}"))))
        .collect();
    let mut classroom = Command::new(env!("CARGO_BIN_EXE_roview"))
        .args(["classroom", "--bind", "127.0.0.1:0"])
        .args(runs.iter().flat_map(|(_, url)| ["--trainee", url.as_str()]))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("roview runs");
    let line = BufReader::new(classroom.stdout.take().unwrap())
        .lines()
        .next()
        .unwrap()
        .unwrap();
    let url = line
        .strip_prefix("classroom at ")
        .expect("the classroom's URL")
        .to_string();
    let browser = Browser::start(&dir.path().join("profile"));
    browser.post("/url", serde_json::json!({ "url": url }));
    let mut polls = 0;
    loop {
        let shown = browser.execute(
            "return [1, 2].map((k) => { const t = document.getElementById('trainee-' + k); \
             return t ? [t.dataset.phase || '', t.dataset.vehicleEast || '', t.querySelector('.state').textContent] : null; });",
        );
        let ready = shown.as_array().unwrap().iter().all(|t| {
            t.is_array()
                && t[0] == "diving"
                && t[1] != ""
                && t[2].as_str().unwrap().contains("depth")
        });
        if ready {
            break;
        }
        polls += 1;
        assert!(polls < 70, "the tiles show {shown}");
        std::thread::sleep(Duration::from_millis(300));
    }
    let _ = classroom.kill();
    let _ = classroom.wait();
    for (child, _) in &mut runs {
        let _ = child.kill();
        let _ = child.wait();
    }
    let nine: Vec<String> = (0..9)
        .flat_map(|_| ["--trainee".to_string(), "http://127.0.0.1:1/".to_string()])
        .collect();
    let out = Command::new(env!("CARGO_BIN_EXE_roview"))
        .arg("classroom")
        .args(&nine)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("1..=8 trainees"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
