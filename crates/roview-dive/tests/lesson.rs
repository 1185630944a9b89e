//! A lesson in the dive: scripted faults strike a piloted dive at their
//! time and ride in its log, so the replay writes the same events; a
//! drifting depth sensor reads off the truth by its rate; the tether drill
//! lists its snag and the clearing of it; the instructor's live faults
//! come in at the next step and are listed.

use std::path::Path;

use roview_dive::{Control, Dive, DiveSetup, EventKind, Instruction};
use roview_sim::{Command, Fault, FaultKind, InputLog, Scenario};

fn events_of(dir: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(dir.join("events.jsonl"))
        .expect("events.jsonl")
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON object a line"))
        .collect()
}

fn setup(dir: &Path, control: Control) -> DiveSetup {
    DiveSetup {
        dir: Some(dir.to_path_buf()),
        telemetry_csv: true,
        control,
        ..DiveSetup::quiet("lesson.toml")
    }
}

const LESSON: &str = "duration_s = 12.0\nseed = 4\n[ocean]\npreset = \"still\"\n\
    [start]\nposition_m = [0.0, -5.0, 0.0]\nheading_deg = 0.0\n[scene]\nseabed_depth_m = 20.0\n\
    [[fault]]\nt_s = 2.0\nkind = \"sensor_drift\"\nsensor = \"depth\"\nrate = 6.0\n\
    [[fault]]\nt_s = 4.0\nkind = \"thruster_efficiency\"\nthruster = 5\nfactor = 0.25\n";

#[test]
fn a_piloted_dive_strikes_its_script_and_the_replay_lists_the_same() {
    let scenario = Scenario::parse(LESSON, "lesson.toml").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let flown = dir.path().join("flown");
    let mut dive = Dive::of_scenario(&scenario, setup(&flown, Control::Pilot)).unwrap();
    let heave = Command {
        sticks: roview_marine::Sticks {
            heave: 0.3,
            ..Default::default()
        },
        ..Command::default()
    };
    while !dive.is_over() {
        dive.step(Some(&heave), None).unwrap();
    }
    dive.finish(None).unwrap();
    let events = events_of(&flown);
    let kinds: Vec<_> = events
        .iter()
        .map(|e| e["kind"].as_str().unwrap().to_owned())
        .collect();
    assert_eq!(
        kinds,
        ["fault_injected", "fault_injected", "end"],
        "{events:?}"
    );
    assert!((events[0]["t_s"].as_f64().unwrap() - 2.0).abs() < 0.01);
    assert_eq!(events[1]["detail"], "thruster 5 at 25%");
    // The depth sensor reads 6 m/min deeper than the truth from t = 2 s.
    let mut csv = csv::Reader::from_path(flown.join("telemetry.csv")).unwrap();
    let header = csv.headers().unwrap().clone();
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let (t, y, sensor) = (col("t_s"), col("y_m"), col("depth_sensor_m"));
    let row = csv
        .records()
        .map(|r| r.unwrap())
        .find(|r| r[t].parse::<f64>().unwrap() >= 8.0 && !r[sensor].is_empty())
        .unwrap();
    let off = row[sensor].parse::<f64>().unwrap() + row[y].parse::<f64>().unwrap();
    let expected = 6.0 / 60.0 * (row[t].parse::<f64>().unwrap() - 2.0);
    assert!(
        (off - expected).abs() < 0.02,
        "the sensor reads {off:.3} m off, expected {expected:.3}"
    );
    // The replay of its log lists the same.
    let log = InputLog::read(
        std::io::BufReader::new(std::fs::File::open(flown.join("inputs.log")).unwrap()),
        "inputs.log",
    )
    .unwrap();
    let replayed = dir.path().join("replayed");
    let mut replay = Dive::new(log, setup(&replayed, Control::Log)).unwrap();
    while !replay.is_over() {
        replay.step(None, None).unwrap();
    }
    replay.finish(None).unwrap();
    assert_eq!(events_of(&replayed), events);
}

#[test]
fn the_tether_drill_lists_its_snag_and_its_clearing() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios/tether-drill.toml");
    let scenario = Scenario::load(&path).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut dive = Dive::of_scenario(&scenario, setup(dir.path(), Control::Log)).unwrap();
    while !dive.is_over() {
        dive.step(None, None).unwrap();
    }
    dive.finish(None).unwrap();
    let kinds: Vec<_> = dive.events().iter().map(|e| &e.what).collect();
    let snag = kinds
        .iter()
        .position(|k| **k == EventKind::Snagged)
        .expect("a snag");
    assert!(
        kinds[snag..].iter().any(|k| **k == EventKind::SnagCleared),
        "{kinds:?}"
    );
    assert_eq!(events_of(dir.path()).len(), dive.events().len());
}

#[test]
fn an_instructors_fault_comes_in_at_the_next_step_and_clears() {
    let scenario = Scenario::parse(
        "duration_s = 3.0\n[ocean]\npreset = \"still\"\n[scene]\nseabed_depth_m = 20.0\n",
        "live.toml",
    )
    .unwrap();
    let mut dive = Dive::of_scenario(&scenario, DiveSetup::quiet("live.toml")).unwrap();
    for _ in 0..10 {
        dive.step(None, None).unwrap();
    }
    dive.instruct(Instruction::Strike(Fault::ReelJammed {}));
    dive.step(None, None).unwrap();
    assert!(dive.sim().faults().reel_jammed);
    dive.instruct(Instruction::Clear(Some(FaultKind::ReelJammed)));
    dive.step(None, None).unwrap();
    assert!(dive.sim().faults().is_sound());
    let kinds: Vec<_> = dive.events().iter().map(|e| e.what.clone()).collect();
    assert_eq!(
        kinds,
        [
            EventKind::FaultInjected {
                fault: FaultKind::ReelJammed,
                detail: "reel jammed".into()
            },
            EventKind::FaultCleared {
                fault: FaultKind::ReelJammed,
                detail: "reel jammed".into()
            }
        ]
    );
}
