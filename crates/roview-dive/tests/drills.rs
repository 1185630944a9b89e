//! The shipped drills (`assets/scenarios/drills/`), each flown by a
//! scripted pilot that should pass it, and by one that should fail it on
//! the right metric: the box flown 1 m too deep fails on depth alone;
//! station kept 3 m off fails on the radius; coming home round the
//! outside of a pile fails on the snag; a survey cut short fails on the captures; the
//! emergency left hands off fails on the time.
//!
//! The scripted pilot is a plain closed loop on the sticks (pure pursuit
//! along the drill's path, a proportional depth and heading), flying as
//! a trainee's sticks do through the pilot law.

use std::path::{Path, PathBuf};

use glam::DVec3;
use roview_dive::{Assessment, Control, Dive, DiveSetup};
use roview_marine::Sticks;
use roview_sim::frames::world_from_compass;
use roview_sim::{Command, Metric, Scenario, Sim};

fn drill(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../assets/scenarios/drills/{name}.toml"))
}

/// Follows `path` (world m) at `depth_m`, facing `heading_deg` (or along
/// the way it goes), then holds its last point.
struct Pilot {
    path: Vec<DVec3>,
    depth_m: f64,
    heading_deg: Option<f64>,
    next: usize,
}

impl Pilot {
    fn new(path: &[[f64; 3]], depth_m: f64, heading_deg: Option<f64>) -> Self {
        Self {
            path: path.iter().map(|p| DVec3::from_array(*p)).collect(),
            depth_m,
            heading_deg,
            next: 0,
        }
    }

    fn command(&mut self, sim: &Sim) -> Command {
        let s = sim.vehicle_state();
        let p = s.position_m;
        let flat = |v: DVec3| DVec3::new(v.x, 0.0, v.z);
        while self.next + 1 < self.path.len() && flat(self.path[self.next] - p).length() < 1.0 {
            self.next += 1;
        }
        let target = self.path[self.next];
        let e = flat(target - p);
        let (_, _, psi) = s.euler_rad();
        let forward = world_from_compass(psi);
        let starboard = world_from_compass(psi + std::f64::consts::FRAC_PI_2);
        let heading_now = psi.to_degrees().rem_euclid(360.0);
        let wanted = self.heading_deg.unwrap_or_else(|| {
            if e.length() > 0.5 {
                let n = -e.z;
                e.x.atan2(n).to_degrees().rem_euclid(360.0)
            } else {
                heading_now
            }
        });
        let err = (wanted - heading_now + 180.0).rem_euclid(360.0) - 180.0;
        let yaw = if err.abs() < 1.5 {
            0.0
        } else {
            (err / 40.0).clamp(-1.0, 1.0)
        };
        let depth = -p.y;
        Command {
            sticks: Sticks {
                surge: (0.4 * e.dot(forward)).clamp(-0.5, 0.5),
                sway: (0.4 * e.dot(starboard)).clamp(-0.5, 0.5),
                heave: (1.0 * (depth - self.depth_m)).clamp(-0.6, 0.6),
                yaw,
            },
            ..Command::default()
        }
    }
}

/// Flies `scenario` with `pilot` (hands off with none); its assessment.
fn fly(scenario: &Scenario, mut pilot: Option<Pilot>) -> Assessment {
    let setup = DiveSetup {
        control: Control::Pilot,
        ..DiveSetup::quiet("drill")
    };
    let mut dive = Dive::of_scenario(scenario, setup).unwrap();
    while !dive.is_over() {
        let command = pilot
            .as_mut()
            .map(|p| p.command(dive.sim()))
            .unwrap_or_default();
        dive.step(Some(&command), None).unwrap();
    }
    dive.finish(None).unwrap().assessment
}

fn load(name: &str) -> (Scenario, roview_sim::DrillSpec) {
    let s = Scenario::load(&drill(name)).unwrap();
    let d = s.drill.clone().expect("a drill");
    (s, d)
}

#[test]
fn the_box_flown_well_passes_and_a_metre_too_deep_fails_on_depth_alone() {
    let (s, d) = load("fly-the-box");
    let good = fly(&s, Some(Pilot::new(&d.path_m, 5.0, Some(0.0))));
    assert_eq!(good.passed, Some(true), "{good:#?}");
    let deep = fly(&s, Some(Pilot::new(&d.path_m, 6.0, Some(0.0))));
    assert_eq!(deep.failed(), vec![Metric::DepthRmsM], "{deep:#?}");
}

#[test]
fn station_held_passes_and_held_three_metres_off_fails_on_the_radius() {
    let (s, d) = load("station-keeping");
    let st = d.station_m.unwrap();
    let good = fly(&s, Some(Pilot::new(&[st], 2.5, Some(0.0))));
    assert_eq!(good.passed, Some(true), "{good:#?}");
    let off = [st[0], st[1], st[2] + 3.0];
    let wide = fly(&s, Some(Pilot::new(&[off], 2.5, Some(0.0))));
    assert_eq!(wide.failed(), vec![Metric::StationRadiusP95M], "{wide:#?}");
}

#[test]
fn out_and_back_through_the_gap_passes_and_home_round_a_pile_fails_on_the_snag() {
    let (s, _) = load("tether-management");
    let through = [
        [0.0, -6.0, 0.0],
        [0.0, -6.0, -6.0],
        [0.0, -6.0, -18.0],
        [0.0, -6.0, -22.0],
        [0.0, -6.0, -18.0],
        [0.0, -6.0, -6.0],
        [0.0, -6.0, 0.0],
    ];
    let good = fly(&s, Some(Pilot::new(&through, 6.0, None)));
    assert_eq!(good.passed, Some(true), "{good:#?}");
    // Out through the gap, home round the outside of the east pile.
    let round = [
        [0.0, -6.0, 0.0],
        [0.0, -6.0, -6.0],
        [0.0, -6.0, -18.0],
        [5.0, -6.0, -15.0],
        [5.0, -6.0, -9.0],
        [0.0, -6.0, -6.0],
        [0.0, -6.0, 0.0],
    ];
    let snagged = fly(&s, Some(Pilot::new(&round, 6.0, None)));
    assert!(snagged.failed().contains(&Metric::SnaggedS), "{snagged:#?}");
}

#[test]
fn the_hull_surveys_flown_through_pass_and_one_cut_short_fails_on_captures() {
    for name in ["hull-survey-15m", "hull-survey-5m"] {
        let text = std::fs::read_to_string(drill(name)).unwrap();
        let by_autopilot = format!("{text}\n[mission]\nautopilot = true\n");
        let s = Scenario::parse(&by_autopilot, name).unwrap();
        let setup = DiveSetup::quiet(name);
        let mut dive = Dive::of_scenario(&s, setup).unwrap();
        while !dive.is_over() {
            dive.step(None, None).unwrap();
        }
        let good = dive.finish(None).unwrap().assessment;
        assert_eq!(good.passed, Some(true), "{name}: {good:#?}");
        let short = Scenario::parse(
            &by_autopilot.replace("duration_s = 900.0", "duration_s = 60.0"),
            name,
        )
        .unwrap();
        let mut dive = Dive::of_scenario(&short, DiveSetup::quiet(name)).unwrap();
        while !dive.is_over() {
            dive.step(None, None).unwrap();
        }
        let cut = dive.finish(None).unwrap().assessment;
        assert_eq!(cut.failed(), vec![Metric::Captured], "{name}: {cut:#?}");
    }
}

#[test]
fn the_emergency_recovered_passes_and_left_hands_off_fails_on_the_time() {
    let (s, d) = load("emergency");
    let good = fly(&s, Some(Pilot::new(&d.path_m, 3.0, None)));
    assert_eq!(good.passed, Some(true), "{good:#?}");
    let adrift = fly(&s, None);
    assert!(adrift.failed().contains(&Metric::TimeS), "{adrift:#?}");
}
