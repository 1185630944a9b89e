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

/// The camera's faults reach the pilot's picture only: a fogged dome and
/// a lost video on the FPV, for as long as they last; the chase camera
/// (not the vehicle's) and the tool views untouched.
#[test]
fn the_domes_fog_and_a_lost_video_reach_the_pilots_picture() {
    use roview_dive::CameraKind;
    use roview_render::View;
    let scenario = Scenario::parse(
        "duration_s = 5.0\n[ocean]\npreset = \"still\"\n[scene]\nseabed_depth_m = 20.0\n",
        "camera.toml",
    )
    .unwrap();
    let mut dive = Dive::of_scenario(&scenario, DiveSetup::quiet("camera.toml")).unwrap();
    dive.instruct(Instruction::Strike(Fault::CameraFogged { amount: 0.7 }));
    dive.instruct(Instruction::Strike(Fault::VideoDropout { duration_s: 1.0 }));
    dive.step(None, None).unwrap();
    let fpv = dive.scene(CameraKind::Fpv);
    assert!((fpv.dome_fog - 0.7).abs() < 1e-6 && fpv.video_lost);
    let chase = dive.scene(CameraKind::Chase);
    assert!(chase.dome_fog == 0.0 && !chase.video_lost);
    let mask = dive
        .builder()
        .scene(dive.sim(), CameraKind::Fpv, View::FoulingMask);
    assert!(mask.dome_fog == 0.0 && !mask.video_lost);
    while dive.sim().time_s() < 1.5 {
        dive.step(None, None).unwrap();
    }
    assert!(
        !dive.scene(CameraKind::Fpv).video_lost,
        "the link is back after 1 s"
    );
    let kinds: Vec<_> = dive.events().iter().map(|e| e.what.clone()).collect();
    assert!(kinds.contains(&EventKind::FaultCleared {
        fault: FaultKind::VideoDropout,
        detail: "video lost".into()
    }));
}

/// Flown into a pile at 1 m/s, the event list has one contact at that
/// speed.
#[test]
fn a_pile_hit_is_listed_with_its_impact_speed() {
    let text = "duration_s = 20.0\n[ocean]\npreset = \"still\"\n[start]\n\
                position_m = [0.0, -8.0, 8.0]\nheading_deg = 0.0\n[scene]\nseabed_depth_m = 30.0\n\
                [[obstacle]]\nkind = \"pile\"\nposition_m = [0.0, -30.0, 0.0]\nradius_m = 0.4\nheight_m = 28.0\n\
                [[input]]\nt_s = 0.0\nsurge = 0.6666666666666666\n";
    let scenario = Scenario::parse(text, "pile.toml").unwrap();
    let mut dive = Dive::of_scenario(&scenario, DiveSetup::quiet("pile.toml")).unwrap();
    while !dive.is_over() {
        dive.step(None, None).unwrap();
    }
    let contacts: Vec<f64> = dive
        .events()
        .iter()
        .filter_map(|e| match e.what {
            EventKind::Contact { impact_mps } => Some(impact_mps),
            _ => None,
        })
        .collect();
    assert_eq!(contacts.len(), 1, "{contacts:?}");
    assert!((0.9..=1.1).contains(&contacts[0]), "{contacts:?}");
}
