//! Scenario files (TOML): one schema, validated in one place, with errors
//! that name the file, line and field.
//!
//! ```toml
//! duration_s = 20.0
//! seed = 1
//! [start]
//! position_m = [0.0, -5.0, 0.0]
//! heading_deg = 0.0
//! [ocean]
//! preset = "inspection"
//! current_kn = 0.0
//! current_toward_deg = 0.0
//! [vehicle]
//! profile = "roview"
//! [scene]
//! seabed_depth_m = 20.0
//! [[input]]
//! t_s = 0.0
//! surge = 1.0
//! ```

use std::path::Path;

use glam::DVec3;
use roview_marine::{HeaveMode, PilotParameters, Sticks, VehicleParameters, YawMode};
use roview_ocean::{Current, Ocean, Quality, SeaPreset};
use serde::{Deserialize, Serialize};
use toml::Spanned;

use roview_tether::{Reel, TetherParameters};

use roview_vessel::{
    Harbour, LocatedError, TomlSource, VesselDescription, VesselLibrary, finite_in, read_text_file,
    shorten,
};

use crate::command::{Command, Lamps};
use crate::drill::{DrillSpec, MAX_ASSESSMENTS, Threshold};
use crate::fault::{Fault, FaultState, ScheduledFault};
use crate::obstacle::ObstacleSpec;
use crate::sim_config::{DEFAULT_STEP_HZ, SimConfig, TetherConfig};
use crate::validation::{
    ConfigError, MAX_DURATION_S, MAX_FAULTS, MAX_INPUTS, MAX_OBSTACLES, MAX_SCENARIO_BYTES,
    MAX_STEPS, STEP_HZ_RANGE,
};

/// A scenario file that cannot be used, located in its source (file,
/// line, column, field).
pub type ScenarioError = LocatedError;

/// Where the vehicle starts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StartPose {
    /// Vehicle origin, world frame (x east, y up, z south), m.
    pub position_m: [f64; 3],
    /// Compass heading, degrees (0 north = world −z, 90 east = +x).
    pub heading_deg: f64,
}

/// Sea state as the user enters it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OceanSettings {
    /// Sea-state preset.
    pub preset: SeaPreset,
    /// Surface current, knots.
    pub current_kn: f64,
    /// Compass direction the current flows toward, degrees.
    pub current_toward_deg: f64,
}

/// One piecewise-constant input, held until the next.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InputPoint {
    /// When it starts, s.
    pub t_s: f64,
    /// Stick deflections; omitted axes are 0.
    pub sticks: Sticks,
    /// Optional open-loop thrust that bypasses the pilot law.
    pub thrust_n: Option<[f64; 6]>,
    /// The reel command held with it.
    pub reel: Reel,
    /// The camera's shutter held with it (the mission captures).
    pub capture: bool,
    /// Where the camera's tilt mount points, degrees, + up (0 level).
    pub camera_tilt_deg: f64,
    /// Heading hold at neutral yaw stick (default on).
    pub heading_hold: bool,
    /// Depth hold at neutral heave stick (default off: the vehicle settles
    /// on its trim).
    pub depth_hold: bool,
    /// The lamps from this input on: `lights` where the input sets it,
    /// else the previous input's (the first input's default is
    /// `[render] lights`), because a pilot's lamp switch stays where it
    /// was put.
    pub lamps: Lamps,
}

/// The umbilical as the scenario sets it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TetherSettings {
    /// Paid out at deployment, m.
    pub deployed_m: f64,
    /// Reel capacity, m.
    pub capacity_m: f64,
    /// Topside anchor, world frame, m.
    pub anchor_m: [f64; 3],
}

/// A validated scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Length of the run, s.
    pub duration_s: f64,
    /// Seed of every stochastic part (the swell's phases today).
    pub seed: u64,
    /// Fixed step rate, Hz.
    pub step_hz: f64,
    /// Start pose.
    pub start: StartPose,
    /// Sea state.
    pub ocean: OceanSettings,
    /// Vehicle profile name.
    pub vehicle_profile: String,
    /// Depth of the seabed, m.
    pub seabed_depth_m: f64,
    /// The input schedule.
    pub inputs: Vec<InputPoint>,
    /// Scripted faults, in time order.
    pub faults: Vec<ScheduledFault>,
    /// The drill's track, when it is one.
    pub drill: Option<DrillSpec>,
    /// The drill's pass marks.
    pub assessment: Vec<Threshold>,
    /// The umbilical, when enabled.
    pub tether: Option<TetherSettings>,
    /// Structure for tether drills.
    pub obstacles: Vec<ObstacleSpec>,
    /// The vessel moored in the harbour, if the scenario names one.
    pub vessel: Option<VesselDescription>,
    /// Horizontal visibility of the water, m (5–35; default 15).
    pub visibility_m: f64,
    /// Level of Fouling of the hull, 0–5 (default 2).
    pub fouling_lof: u8,
    /// Rendering choices.
    pub render: RenderSettings,
    /// The photo-survey's rules.
    pub mission: MissionSettings,
}

/// What a dive looked like and how it was scored, beyond the world the
/// physics needs: the command log's header carries it, so a replay's
/// survey sees the same water and lamps and scores by the same rules.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Look {
    /// The vessel's name, when there is one.
    pub vessel: Option<String>,
    /// Horizontal visibility, m.
    pub visibility_m: f64,
    /// Level of Fouling, 0–5.
    pub fouling_lof: u8,
    /// Rendering choices.
    pub render: RenderSettings,
    /// The survey's rules.
    pub mission: MissionSettings,
    /// The scenario's seed, for the sensors' noise and the sonar's
    /// speckle (the sim's own randomness is drawn when the scenario is
    /// read); 0 in logs written before logs carried it.
    #[serde(default)]
    pub seed: u64,
    /// The lesson's scripted faults (`[[fault]]`), in time order: a piloted
    /// dive strikes them at their time; a scripted run's commands carry
    /// them already.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<ScheduledFault>,
    /// The drill flown (`[drill]`), when the scenario is one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drill: Option<DrillSpec>,
    /// Its pass marks (`[[assessment]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub assessment: Vec<Threshold>,
}

impl Default for Look {
    /// A log written before logs carried their look: the scenario
    /// defaults (15 m water, LoF 2, lamps on, the lenient rule).
    fn default() -> Self {
        Self {
            vessel: None,
            visibility_m: 15.0,
            fouling_lof: 2,
            render: RenderSettings::default(),
            mission: MissionSettings::default(),
            seed: 0,
            faults: Vec::new(),
            drill: None,
            assessment: Vec::new(),
        }
    }
}

/// `[mission]`: how the photo-survey scores.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MissionSettings {
    /// Weight each capture's image-quality report (contrast through the
    /// water, motion blur, light on the target) into its score (default
    /// false: the paper's lenient rule).
    pub strict: bool,
    /// Fly the dive with the survey autopilot: it plans stand-off poses
    /// for every inspection point and flies them with the pilot's sticks
    /// (default false; needs a vessel and no `[[input]]`).
    pub autopilot: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            lights: true,
            snow: true,
            post: true,
            shadows: true,
            quality: Quality::Medium,
            auto_exposure: true,
        }
    }
}

/// `[render]`: what the renderer draws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RenderSettings {
    /// The vehicle's lamps on (default true).
    pub lights: bool,
    /// Marine snow drawn (default true).
    pub snow: bool,
    /// Post-processing: exposure, grade, blur, grain, vignette (default true).
    pub post: bool,
    /// Side-lamp shadows (default true).
    pub shadows: bool,
    /// `low`, `medium` or `high` (default medium).
    pub quality: Quality,
    /// The pilot camera's auto exposure (default true): it stops down
    /// when the picture is brighter than 18% grey, such as the lamps on a
    /// hull at arm's length.
    pub auto_exposure: bool,
}

// --- the file as written -------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    duration_s: Spanned<f64>,
    seed: Option<Spanned<i64>>,
    step_hz: Option<Spanned<f64>>,
    start: Option<RawStart>,
    ocean: Option<RawOcean>,
    vehicle: Option<RawVehicle>,
    scene: Option<RawScene>,
    tether: Option<RawTether>,
    vessel: Option<Spanned<String>>,
    visibility_m: Option<Spanned<f64>>,
    fouling_lof: Option<Spanned<i64>>,
    render: Option<RawRender>,
    mission: Option<RawMission>,
    #[serde(default)]
    input: Vec<RawInput>,
    #[serde(default)]
    obstacle: Vec<RawObstacle>,
    /// `[[fault]]` tables: `t_s` and a [`Fault`]'s fields.
    #[serde(default)]
    fault: Vec<Spanned<toml::Table>>,
    /// `[drill]`: the track a drill asks for.
    drill: Option<Spanned<toml::Table>>,
    /// `[[assessment]]`: a drill's pass marks.
    #[serde(default)]
    assessment: Vec<Spanned<toml::Table>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMission {
    strict: Option<bool>,
    autopilot: Option<Spanned<bool>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRender {
    lights: Option<bool>,
    snow: Option<bool>,
    post: Option<bool>,
    shadows: Option<bool>,
    quality: Option<Quality>,
    auto_exposure: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTether {
    enabled: Option<Spanned<bool>>,
    deployed_m: Option<Spanned<f64>>,
    capacity_m: Option<Spanned<f64>>,
    anchor_m: Option<Spanned<[f64; 3]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    kind: Spanned<ObstacleKind>,
    position_m: Option<Spanned<[f64; 3]>>,
    radius_m: Option<Spanned<f64>>,
    height_m: Option<Spanned<f64>>,
    from_m: Option<Spanned<[f64; 3]>>,
    to_m: Option<Spanned<[f64; 3]>>,
    center_m: Option<Spanned<[f64; 3]>>,
    size_m: Option<Spanned<[f64; 3]>>,
    heading_deg: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStart {
    position_m: Option<Spanned<[f64; 3]>>,
    heading_deg: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOcean {
    preset: Option<Spanned<String>>,
    current_kn: Option<Spanned<f64>>,
    current_toward_deg: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVehicle {
    profile: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    seabed_depth_m: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInput {
    t_s: Spanned<f64>,
    surge: Option<Spanned<f64>>,
    sway: Option<Spanned<f64>>,
    heave: Option<Spanned<f64>>,
    yaw: Option<Spanned<f64>>,
    thrust_n: Option<Spanned<[f64; 6]>>,
    reel: Option<Reel>,
    capture: Option<bool>,
    camera_tilt_deg: Option<Spanned<f64>>,
    heading_hold: Option<bool>,
    depth_hold: Option<bool>,
    lights: Option<bool>,
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let name = path.display().to_string();
        // Bounded: a huge file (or /dev/zero) is refused before it is
        // read whole, let alone parsed.
        let text = read_text_file(path, MAX_SCENARIO_BYTES)?;
        Self::parse(&text, &name)
    }

    /// Parses and validates scenario text; `file` names it in errors. A
    /// named vessel is looked up in the installed vessels
    /// ([`VesselLibrary::discover`]).
    pub fn parse(text: &str, file: &str) -> Result<Self, ScenarioError> {
        Self::parse_with(text, file, None)
    }

    /// As [`Scenario::parse`], looking vessels up in `library`.
    pub fn parse_with(
        text: &str,
        file: &str,
        library: Option<&VesselLibrary>,
    ) -> Result<Self, ScenarioError> {
        let src = &TomlSource { file, text };
        if text.len() as u64 > MAX_SCENARIO_BYTES {
            return Err(src.error_at(
                0,
                Some(""),
                format!("the file is larger than the {MAX_SCENARIO_BYTES}-byte limit"),
            ));
        }
        // NUL and other control characters, located where they are rather
        // than blamed on the key above them.
        roview_vessel::text_of(text.as_bytes().to_vec(), file)?;
        let raw: RawScenario = toml::from_str(text).map_err(|e| src.parse_error(&e))?;
        // Section by section, in the order their errors are reported.
        let (duration_s, seed, step_hz) = parse_run(src, &raw)?;
        let seabed_depth_m = match raw.scene.as_ref().and_then(|s| s.seabed_depth_m.as_ref()) {
            None => 20.0,
            Some(v) => finite_in(src, v, 1.0, 1000.0, "seabed_depth_m")?,
        };
        let harbour = parse_harbour(src, &raw, library)?;
        let seabed_depth_m = match &harbour {
            Some(h) => h.berth_depth_m as f64,
            None => seabed_depth_m,
        };
        let start = parse_start(src, &raw, harbour.as_ref(), seabed_depth_m)?;
        let ocean = parse_ocean(src, &raw)?;
        let vehicle_profile = parse_vehicle_profile(src, &raw)?;
        let autopilot = parse_autopilot(src, &raw)?;
        let inputs = parse_inputs(src, &raw)?;
        let tether = parse_tether(src, &raw, harbour.as_ref(), &start, seabed_depth_m)?;
        let faults = parse_faults(src, &raw.fault, duration_s)?;
        let (drill, assessment) = parse_assessment(src, &raw)?;
        let mut obstacles = Vec::with_capacity(raw.obstacle.len());
        for o in &raw.obstacle {
            obstacles.push(parse_obstacle(src, o, seabed_depth_m)?);
        }

        let scenario = Self {
            duration_s,
            seed,
            step_hz,
            start,
            ocean,
            vehicle_profile,
            seabed_depth_m,
            inputs,
            faults,
            drill,
            assessment,
            tether,
            obstacles,
            vessel: harbour.as_ref().map(|h| h.vessel.description.clone()),
            visibility_m: match &raw.visibility_m {
                None => 15.0,
                Some(v) => finite_in(src, v, 5.0, 35.0, "visibility_m")?,
            },
            fouling_lof: match &raw.fouling_lof {
                None => 2,
                Some(l) if (0..=5).contains(l.get_ref()) => *l.get_ref() as u8,
                Some(l) => return Err(src.error(l, "fouling_lof must be a Level of Fouling 0..=5")),
            },
            render: render_settings(&raw),
            mission: MissionSettings {
                strict: raw.mission.as_ref().and_then(|m| m.strict).unwrap_or(false),
                autopilot,
            },
        };
        // The one check every world passes (a replay log's header too):
        // bounds, the start's whole frame against the seabed, obstacles and
        // harbour, a seabed below it, the tether's anchor.
        let config = scenario.sim_config();
        config
            .validate_values()
            .and_then(|()| config.validate_placement(harbour.as_ref()))
            .map_err(|e| locate(src, &raw, e))?;
        Ok(scenario)
    }

    /// Number of fixed steps in the run.
    pub fn step_count(&self) -> u64 {
        (self.duration_s * self.step_hz).round() as u64
    }

    /// The inputs as commands at step indices: an input at `t_s` applies
    /// from the first step that starts at or after it.
    pub fn command_schedule(&self) -> Vec<(u64, Command)> {
        let inputs = self.input_schedule();
        if self.faults.is_empty() {
            return inputs;
        }
        // Every command from a fault's step on carries the faults struck
        // so far; a fault between two inputs repeats the input before it.
        let mut steps: Vec<u64> = inputs.iter().map(|(s, _)| *s).collect();
        steps.extend(self.faults.iter().map(|f| self.step_at(f.t_s)));
        steps.sort_unstable();
        steps.dedup();
        let (mut input, mut fault) = (0, 0);
        let mut command = self.first_command();
        let mut state = FaultState::default();
        let mut out = Vec::with_capacity(steps.len());
        for step in steps {
            while let Some((s, c)) = inputs.get(input)
                && *s <= step
            {
                command = *c;
                input += 1;
            }
            while let Some(f) = self.faults.get(fault)
                && self.step_at(f.t_s) <= step
            {
                state = state.with(&f.fault, step as f64 / self.step_hz);
                fault += 1;
            }
            out.push((
                step,
                Command {
                    faults: state,
                    ..command
                },
            ));
        }
        out
    }

    /// The first step that starts at or after `t_s`.
    fn step_at(&self, t_s: f64) -> u64 {
        (t_s * self.step_hz - 1e-9).ceil().max(0.0) as u64
    }

    /// The `[[input]]` entries as commands.
    fn input_schedule(&self) -> Vec<(u64, Command)> {
        let mut schedule: Vec<(u64, Command)> = Vec::new();
        // Lamps off from the start: the first step's command says so,
        // whenever the first input comes.
        if !self.render.lights && self.inputs.first().is_none_or(|i| i.t_s > 0.0) {
            schedule.push((0, self.first_command()));
        }
        for input in &self.inputs {
            let step = self.step_at(input.t_s);
            let command = Command {
                sticks: input.sticks,
                thrust_n: input.thrust_n,
                reel: input.reel,
                capture: input.capture,
                camera_tilt_rad: input.camera_tilt_deg.to_radians(),
                yaw_mode: if input.heading_hold {
                    YawMode::HeadingHold
                } else {
                    YawMode::RateOnly
                },
                heave_mode: if input.depth_hold {
                    HeaveMode::DepthHold
                } else {
                    HeaveMode::Manual
                },
                lamps: input.lamps,
                faults: FaultState::default(),
            };
            match schedule.last_mut() {
                Some(last) if last.0 == step => last.1 = command,
                _ => schedule.push((step, command)),
            }
        }
        schedule
    }

    /// The command in force before any input: neutral, with the lamps
    /// as `[render] lights` sets them (what an autopilot starts from).
    pub fn first_command(&self) -> Command {
        Command {
            lamps: Lamps::lit(self.render.lights),
            ..Command::default()
        }
    }

    /// What the recorded dive looked like and how it was scored, for a
    /// command log to carry so that a replay captures and scores as the
    /// original did.
    pub fn look(&self) -> Look {
        Look {
            vessel: self.vessel.as_ref().map(|v| v.name.clone()),
            visibility_m: self.visibility_m,
            fouling_lof: self.fouling_lof,
            render: self.render.clone(),
            mission: self.mission.clone(),
            seed: self.seed,
            faults: self.faults.clone(),
            drill: self.drill.clone(),
            assessment: self.assessment.clone(),
        }
    }

    /// The world this scenario describes.
    pub fn sim_config(&self) -> SimConfig {
        let vehicle = VehicleParameters::by_name(&self.vehicle_profile).unwrap_or_default();
        let mut ocean = Ocean::new(self.ocean.preset);
        ocean.swell = ocean.swell.with_seeded_phases(self.seed);
        ocean.current = Current::from_knots(self.ocean.current_kn, self.ocean.current_toward_deg);
        SimConfig {
            pilot: PilotParameters::for_vehicle(&vehicle),
            vehicle,
            ocean,
            seabed_depth_m: self.seabed_depth_m,
            start_position_m: DVec3::from_array(self.start.position_m),
            start_heading_rad: self.start.heading_deg.to_radians(),
            step_hz: self.step_hz,
            tether: self.tether.as_ref().map(|t| TetherConfig {
                parameters: TetherParameters {
                    deployed_m: t.deployed_m,
                    capacity_m: t.capacity_m,
                    ..TetherParameters::default()
                },
                anchor_m: DVec3::from_array(t.anchor_m),
            }),
            obstacles: self.obstacles.clone(),
            vessel: self.vessel.clone(),
        }
    }
}

/// The run's length: `duration_s`, `seed` and `step_hz`, with the steps
/// and the entries' counts within their bounds.
fn parse_run(src: &TomlSource, raw: &RawScenario) -> Result<(f64, u64, f64), ScenarioError> {
    let d = *raw.duration_s.get_ref();
    if !(d.is_finite() && d > 0.0 && d <= MAX_DURATION_S) {
        return Err(src.error(
            &raw.duration_s,
            format!("duration_s must be positive and at most {MAX_DURATION_S} s, got {d}"),
        ));
    }
    let seed = match &raw.seed {
        None => 0,
        Some(s) if *s.get_ref() >= 0 => *s.get_ref() as u64,
        Some(s) => return Err(src.error(s, "seed must be a non-negative integer")),
    };
    let step_hz = match &raw.step_hz {
        None => DEFAULT_STEP_HZ,
        Some(v) => finite_in(src, v, STEP_HZ_RANGE.0, STEP_HZ_RANGE.1, "step_hz")?,
    };
    let steps = (d * step_hz).round() as u64;
    if steps > MAX_STEPS {
        return Err(src.error(
            &raw.duration_s,
            format!(
                "duration_s × step_hz is {steps} steps, over the {MAX_STEPS} a run may take (10 h at 240 Hz)"
            ),
        ));
    }
    if let Some(entry) = raw.input.get(MAX_INPUTS) {
        return Err(src.error(
            &entry.t_s,
            format!("a scenario has at most {MAX_INPUTS} [[input]] entries"),
        ));
    }
    if let Some(o) = raw.obstacle.get(MAX_OBSTACLES) {
        return Err(src.error(
            &o.kind,
            format!("a scenario has at most {MAX_OBSTACLES} [[obstacle]] entries"),
        ));
    }
    Ok((d, seed, step_hz))
}

/// The named vessel's harbour, looked up in `library` (or the installed
/// vessels); none in open water.
fn parse_harbour(
    src: &TomlSource,
    raw: &RawScenario,
    library: Option<&VesselLibrary>,
) -> Result<Option<Harbour>, ScenarioError> {
    Ok(match &raw.vessel {
        None => None,
        Some(name) => {
            if let Some(d) = raw.scene.as_ref().and_then(|s| s.seabed_depth_m.as_ref()) {
                return Err(src.error(
                    d,
                    "seabed_depth_m does not apply with a vessel: the harbour has its own seabed",
                ));
            }
            let discovered;
            let library = match library {
                Some(l) => l,
                None => {
                    discovered = VesselLibrary::discover();
                    &discovered
                }
            };
            let vessel = match library.build(name.get_ref()) {
                None => {
                    return Err(src.error(
                        name,
                        format!(
                            "unknown vessel {}; installed: {}",
                            shorten(name.get_ref(), 64),
                            library.names().join(", ")
                        ),
                    ));
                }
                Some(Err(e)) => {
                    return Err(src.error(name, format!("the vessel file is invalid: {e}")));
                }
                Some(Ok(v)) => v,
            };
            Some(Harbour::new(vessel))
        }
    })
}

/// Where the dive starts: the harbour's deployment point, or the
/// scenario's `[start]`, above the seabed.
fn parse_start(
    src: &TomlSource,
    raw: &RawScenario,
    harbour: Option<&Harbour>,
    seabed_depth_m: f64,
) -> Result<StartPose, ScenarioError> {
    let mut start = StartPose {
        position_m: [0.0, -5.0, 0.0],
        heading_deg: 0.0,
    };
    if let Some(h) = harbour {
        start.position_m = h.deployment_point_m.as_dvec3().to_array();
        start.heading_deg = h.deployment_heading_deg;
    }
    if let Some(s) = &raw.start {
        if let Some(p) = &s.position_m {
            let v = *p.get_ref();
            if v.iter().any(|x| !x.is_finite()) {
                return Err(src.error(p, "position_m must be finite"));
            }
            if v[1] <= -seabed_depth_m {
                return Err(src.error(
                    p,
                    format!(
                        "start y = {} m is below the seabed at -{seabed_depth_m} m",
                        v[1]
                    ),
                ));
            }
            if v[0].abs() > 500.0 || v[2].abs() > 500.0 || v[1] > 50.0 {
                return Err(src.error(
                    p,
                    "start must lie within 500 m of the origin and below 50 m",
                ));
            }
            start.position_m = v;
        }
        if let Some(h) = &s.heading_deg {
            start.heading_deg = finite_in(src, h, -360.0, 360.0, "heading_deg")?;
        }
    }
    Ok(start)
}

/// The sea preset and the current.
fn parse_ocean(src: &TomlSource, raw: &RawScenario) -> Result<OceanSettings, ScenarioError> {
    let mut ocean = OceanSettings {
        preset: SeaPreset::Inspection,
        current_kn: 0.0,
        current_toward_deg: 0.0,
    };
    if let Some(o) = &raw.ocean {
        if let Some(p) = &o.preset {
            ocean.preset = SeaPreset::from_name(p.get_ref()).ok_or_else(|| {
                let names: Vec<_> = SeaPreset::ALL.iter().map(|p| p.name()).collect();
                src.error(
                    p,
                    format!(
                        "unknown preset {:?}, expected one of {}",
                        p.get_ref(),
                        names.join(", ")
                    ),
                )
            })?;
        }
        if let Some(c) = &o.current_kn {
            ocean.current_kn = finite_in(src, c, 0.0, 5.0, "current_kn")?;
        }
        if let Some(d) = &o.current_toward_deg {
            ocean.current_toward_deg = finite_in(src, d, -360.0, 360.0, "current_toward_deg")?;
        }
    }
    Ok(ocean)
}

/// The vehicle profile's name, one the marine crate knows.
fn parse_vehicle_profile(src: &TomlSource, raw: &RawScenario) -> Result<String, ScenarioError> {
    let mut vehicle_profile = "roview".to_string();
    if let Some(p) = raw.vehicle.as_ref().and_then(|v| v.profile.as_ref()) {
        if VehicleParameters::by_name(p.get_ref()).is_none() {
            return Err(src.error(
                p,
                format!(
                    "unknown profile {:?}, expected one of {}",
                    p.get_ref(),
                    VehicleParameters::PROFILE_NAMES.join(", ")
                ),
            ));
        }
        vehicle_profile = p.get_ref().clone();
    }
    Ok(vehicle_profile)
}

/// Whether the survey autopilot flies the dive: only round a vessel,
/// and only with no `[[input]]` of the pilot's.
fn parse_autopilot(src: &TomlSource, raw: &RawScenario) -> Result<bool, ScenarioError> {
    Ok(
        match raw.mission.as_ref().and_then(|m| m.autopilot.as_ref()) {
            Some(a) if *a.get_ref() && raw.vessel.is_none() => {
                return Err(src.error(
                    a,
                    "autopilot surveys a vessel: name one with `vessel = \"...\"`",
                ));
            }
            Some(a) if *a.get_ref() && !raw.input.is_empty() => {
                return Err(src.error(
                a,
                "autopilot flies the whole dive: remove the [[input]] entries, or set autopilot = false",
            ));
            }
            Some(a) => *a.get_ref(),
            None => false,
        },
    )
}

/// The `[[input]]` schedule, in time order, each axis within its bounds;
/// the lamps carried from one entry to the next.
fn parse_inputs(src: &TomlSource, raw: &RawScenario) -> Result<Vec<InputPoint>, ScenarioError> {
    let mut inputs = Vec::with_capacity(raw.input.len());
    let mut last_t = 0.0;
    let mut lamps = Lamps::lit(raw.render.as_ref().and_then(|r| r.lights).unwrap_or(true));
    for entry in &raw.input {
        lamps = entry.lights.map_or(lamps, Lamps::lit);
        let t_s = finite_in(src, &entry.t_s, 0.0, 86_400.0, "t_s")?;
        if t_s < last_t {
            return Err(src.error(
                &entry.t_s,
                format!("t_s {t_s} is before the previous input at {last_t}"),
            ));
        }
        last_t = t_s;
        let stick = |v: &Option<Spanned<f64>>, name: &str| -> Result<f64, ScenarioError> {
            match v {
                None => Ok(0.0),
                Some(s) => finite_in(src, s, -1.0, 1.0, &format!("stick {name}")),
            }
        };
        let sticks = Sticks {
            surge: stick(&entry.surge, "surge")?,
            sway: stick(&entry.sway, "sway")?,
            heave: stick(&entry.heave, "heave")?,
            yaw: stick(&entry.yaw, "yaw")?,
        };
        let thrust_n = match &entry.thrust_n {
            None => None,
            Some(t) if t.get_ref().iter().all(|x| x.is_finite() && x.abs() < 1e4) => {
                Some(*t.get_ref())
            }
            Some(t) => {
                return Err(src.error(t, "thrust_n must be six finite values under 10 kN"));
            }
        };
        let reel = entry.reel.unwrap_or_default();
        let camera_tilt_deg = match &entry.camera_tilt_deg {
            None => 0.0,
            Some(v) => finite_in(src, v, -45.0, 45.0, "camera_tilt_deg")?,
        };
        inputs.push(InputPoint {
            t_s,
            sticks,
            thrust_n,
            reel,
            capture: entry.capture.unwrap_or(false),
            camera_tilt_deg,
            heading_hold: entry.heading_hold.unwrap_or(true),
            depth_hold: entry.depth_hold.unwrap_or(false),
            lamps,
        });
    }
    Ok(inputs)
}

/// The umbilical, when the scenario has one enabled: the reel, what is
/// paid out, and its anchor within the reel's reach of the start.
fn parse_tether(
    src: &TomlSource,
    raw: &RawScenario,
    harbour: Option<&Harbour>,
    start: &StartPose,
    seabed_depth_m: f64,
) -> Result<Option<TetherSettings>, ScenarioError> {
    let start_point = DVec3::from_array(start.position_m);
    Ok(match &raw.tether {
        None => None,
        Some(t) if t.enabled.as_ref().is_some_and(|e| !*e.get_ref()) => None,
        Some(t) => {
            let defaults = TetherParameters::default();
            let capacity_m = match &t.capacity_m {
                None => defaults.capacity_m,
                Some(v) => finite_in(src, v, 2.0, 1000.0, "capacity_m")?,
            };
            let deployed_m = match &t.deployed_m {
                None => defaults.deployed_m.min(capacity_m),
                Some(v) => finite_in(
                    src,
                    v,
                    defaults.min_length_m,
                    capacity_m,
                    "deployed_m (at most capacity_m)",
                )?,
            };
            let anchor_m = match &t.anchor_m {
                None => match harbour {
                    Some(h) => h.tether_anchor_m.as_dvec3().to_array(),
                    None => [start.position_m[0], 0.0, start.position_m[2]],
                },
                Some(a) => {
                    let v = *a.get_ref();
                    if v.iter().any(|x| !x.is_finite()) || v[1] <= -seabed_depth_m {
                        return Err(src.error(a, "anchor_m must be finite and above the seabed"));
                    }
                    v
                }
            };
            let reach = DVec3::from_array(anchor_m).distance(start_point);
            if reach > capacity_m {
                let at = t.anchor_m.as_ref().map_or(0, |a| a.span().start);
                return Err(src.error_at(
                    at,
                    Some("tether.anchor_m"),
                    format!(
                        "the start is {reach:.1} m from the anchor, beyond the {capacity_m} m reel"
                    ),
                ));
            }
            Some(TetherSettings {
                deployed_m,
                capacity_m,
                anchor_m,
            })
        }
    })
}

/// The drill's description and its marks, at most `MAX_ASSESSMENTS`.
fn parse_assessment(
    src: &TomlSource,
    raw: &RawScenario,
) -> Result<(Option<DrillSpec>, Vec<Threshold>), ScenarioError> {
    let drill = match &raw.drill {
        None => None,
        Some(table) => Some(parse_table::<DrillSpec>(
            src,
            table,
            "[drill]",
            DrillSpec::validate,
        )?),
    };
    if let Some(extra) = raw.assessment.get(MAX_ASSESSMENTS) {
        return Err(src.error(
            extra,
            format!("a scenario has at most {MAX_ASSESSMENTS} [[assessment]] entries"),
        ));
    }
    let assessment = raw
        .assessment
        .iter()
        .map(|t| parse_table::<Threshold>(src, t, "[[assessment]]", Threshold::validate))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((drill, assessment))
}

/// The `[render]` section, each switch on unless it says off.
fn render_settings(raw: &RawScenario) -> RenderSettings {
    let r = raw.render.as_ref();
    RenderSettings {
        lights: r.and_then(|r| r.lights).unwrap_or(true),
        snow: r.and_then(|r| r.snow).unwrap_or(true),
        post: r.and_then(|r| r.post).unwrap_or(true),
        shadows: r.and_then(|r| r.shadows).unwrap_or(true),
        quality: r.and_then(|r| r.quality).unwrap_or_default(),
        auto_exposure: r.and_then(|r| r.auto_exposure).unwrap_or(true),
    }
}

/// A world check's error, located at the scenario's own spelling of the
/// field (the start's position, the tether's anchor, the obstacle).
fn locate(src: &TomlSource, raw: &RawScenario, e: ConfigError) -> ScenarioError {
    let start = raw.start.as_ref().and_then(|s| s.position_m.as_ref());
    let seabed = raw.scene.as_ref().and_then(|s| s.seabed_depth_m.as_ref());
    let (at, field) = if e.field.starts_with("start_position_m") {
        let at = start
            .map(|p| p.span().start)
            .or_else(|| seabed.map(|d| d.span().start))
            .or_else(|| raw.vessel.as_ref().map(|v| v.span().start));
        (at, "start.position_m".to_string())
    } else if let Some(rest) = e.field.strip_prefix("tether.") {
        let t = raw.tether.as_ref();
        let at = t
            .and_then(|t| t.anchor_m.as_ref().map(|a| a.span().start))
            .or_else(|| t.and_then(|t| t.capacity_m.as_ref().map(|c| c.span().start)));
        let field = if rest.starts_with("anchor_m") {
            "tether.anchor_m".to_string()
        } else {
            format!("tether.{rest}")
        };
        (at, field)
    } else if let Some(rest) = e.field.strip_prefix("obstacles[") {
        let index: Option<usize> = rest.split(']').next().and_then(|i| i.parse().ok());
        let at = index
            .and_then(|i| raw.obstacle.get(i))
            .map(|o| o.kind.span().start);
        let field = if rest.ends_with(']') {
            format!("obstacle[{rest}.kind")
        } else {
            format!("obstacle[{rest}")
        };
        (at, field)
    } else {
        (None, e.field.clone())
    };
    src.error_at(at.unwrap_or(0), Some(&field), e.message)
}

/// What an `[[obstacle]]` is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum ObstacleKind {
    /// A vertical cylinder standing on the bed.
    Pile,
    /// A horizontal or slanted cylinder between two points.
    Beam,
    /// A thin box.
    Plate,
}

impl ObstacleKind {
    fn name(self) -> &'static str {
        match self {
            Self::Pile => "pile",
            Self::Beam => "beam",
            Self::Plate => "plate",
        }
    }
}

/// One `[[obstacle]]`: the fields its kind needs, and no others.
fn parse_obstacle(
    src: &TomlSource,
    o: &RawObstacle,
    seabed_depth_m: f64,
) -> Result<ObstacleSpec, ScenarioError> {
    let kind = *o.kind.get_ref();
    let fields: [(&str, Option<usize>); 8] = [
        ("position_m", o.position_m.as_ref().map(|v| v.span().start)),
        ("radius_m", o.radius_m.as_ref().map(|v| v.span().start)),
        ("height_m", o.height_m.as_ref().map(|v| v.span().start)),
        ("from_m", o.from_m.as_ref().map(|v| v.span().start)),
        ("to_m", o.to_m.as_ref().map(|v| v.span().start)),
        ("center_m", o.center_m.as_ref().map(|v| v.span().start)),
        ("size_m", o.size_m.as_ref().map(|v| v.span().start)),
        (
            "heading_deg",
            o.heading_deg.as_ref().map(|v| v.span().start),
        ),
    ];
    let allowed: &[&str] = match kind {
        ObstacleKind::Pile => &["position_m", "radius_m", "height_m"],
        ObstacleKind::Beam => &["from_m", "to_m", "radius_m"],
        ObstacleKind::Plate => &["center_m", "size_m", "heading_deg"],
    };
    let kind_name = kind.name();
    for (name, at) in fields {
        if let Some(at) = at
            && !allowed.contains(&name)
        {
            return Err(src.error_at(
                at,
                None,
                format!("`{name}` does not apply to a {kind_name}"),
            ));
        }
    }
    let missing = |name: &str| src.error(&o.kind, format!("a {kind_name} needs `{name}`"));
    let point = |v: &Option<Spanned<[f64; 3]>>, name: &str| -> Result<[f64; 3], ScenarioError> {
        let v = v.as_ref().ok_or_else(|| missing(name))?;
        let p = *v.get_ref();
        if p.iter().any(|x| !x.is_finite() || x.abs() > 1000.0) {
            return Err(src.error(v, format!("{name} must be finite and within 1000 m")));
        }
        if p[1] < -seabed_depth_m - 1e-6 {
            return Err(src.error(
                v,
                format!("{name} lies below the seabed at -{seabed_depth_m} m"),
            ));
        }
        Ok(p)
    };
    let length = |v: &Option<Spanned<f64>>, name: &str, hi: f64| -> Result<f64, ScenarioError> {
        let v = v.as_ref().ok_or_else(|| missing(name))?;
        finite_in(src, v, 1e-3, hi, name)
    };
    Ok(match kind {
        ObstacleKind::Pile => ObstacleSpec::Pile {
            position_m: point(&o.position_m, "position_m")?,
            radius_m: length(&o.radius_m, "radius_m", 50.0)?,
            height_m: length(&o.height_m, "height_m", 500.0)?,
        },
        ObstacleKind::Beam => ObstacleSpec::Beam {
            from_m: point(&o.from_m, "from_m")?,
            to_m: point(&o.to_m, "to_m")?,
            radius_m: length(&o.radius_m, "radius_m", 50.0)?,
        },
        ObstacleKind::Plate => {
            let center_m = point(&o.center_m, "center_m")?;
            let size = o.size_m.as_ref().ok_or_else(|| missing("size_m"))?;
            let size_m = *size.get_ref();
            if size_m
                .iter()
                .any(|x| !(x.is_finite() && *x > 0.0 && *x <= 1000.0))
            {
                return Err(src.error(size, "size_m must be three positive lengths up to 1000 m"));
            }
            let heading_deg = match &o.heading_deg {
                None => 0.0,
                Some(h) => finite_in(src, h, -360.0, 360.0, "heading_deg")?,
            };
            ObstacleSpec::Plate {
                center_m,
                size_m,
                heading_deg,
            }
        }
    })
}

/// The `[[fault]]` tables: each a time `t_s` (0..duration) and a fault's
/// kind and parameters, checked and sorted by time; errors name the
/// table's line and what is wrong.
fn parse_faults(
    src: &TomlSource,
    raw: &[Spanned<toml::Table>],
    duration_s: f64,
) -> Result<Vec<ScheduledFault>, ScenarioError> {
    if let Some(extra) = raw.get(MAX_FAULTS) {
        return Err(src.error(
            extra,
            format!("a scenario has at most {MAX_FAULTS} [[fault]] entries"),
        ));
    }
    let mut out = Vec::with_capacity(raw.len());
    for table in raw {
        let mut fields = table.get_ref().clone();
        let t_s = match fields.remove("t_s") {
            Some(toml::Value::Float(t)) => t,
            Some(toml::Value::Integer(t)) => t as f64,
            Some(_) => return Err(src.error(table, "[[fault]] t_s must be a number of seconds")),
            None => return Err(src.error(table, "[[fault]] needs t_s, the time it strikes")),
        };
        if !(t_s.is_finite() && (0.0..=duration_s).contains(&t_s)) {
            return Err(src.error(
                table,
                format!("[[fault]] t_s must be in 0..={duration_s} s, got {t_s}"),
            ));
        }
        let fault = Fault::deserialize(toml::Value::Table(fields))
            .map_err(|e| e.to_string())
            .and_then(|f| f.validate().map(|()| f))
            .map_err(|e| src.error(table, format!("[[fault]] at t_s = {t_s}: {}", e.trim())))?;
        out.push(ScheduledFault { t_s, fault });
    }
    out.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    Ok(out)
}

/// A table read as `T` and checked by `check`; errors name the table's
/// line and what is wrong.
fn parse_table<T: serde::de::DeserializeOwned>(
    src: &TomlSource,
    table: &Spanned<toml::Table>,
    what: &str,
    check: fn(&T) -> Result<(), String>,
) -> Result<T, ScenarioError> {
    T::deserialize(toml::Value::Table(table.get_ref().clone()))
        .map_err(|e| e.to_string())
        .and_then(|v| check(&v).map(|()| v))
        .map_err(|e| src.error(table, format!("{what}: {}", e.trim())))
}
