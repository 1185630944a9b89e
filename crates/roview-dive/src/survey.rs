//! The photo-survey of a run with a vessel: the mission over the harbour's
//! inspection points, fed the pilot camera whenever the shutter is held,
//! the reticle's lock for the HUD, and (with `[mission] autopilot`) the
//! survey autopilot, whose stick commands go to the sim as inputs like a
//! pilot's. It reads the sim and never writes to it.

use glam::{DVec3, Vec3};
use roview_mission::{
    Autopilot, AutopilotObservation, AutopilotParameters, CameraView, CaptureConditions,
    CaptureRecord, Mission, MissionParams, MissionResults, Occluders, PointOutcome, StandOff,
    SurveyWater,
};
use roview_sim::{CameraMountParameters, Command, Look, Sim};
use serde::Serialize;

use crate::scene_builder::{FPV_AHEAD_M, FPV_FOV_Y_DEG, fpv_eye};

/// The capture camera's aspect: the stream's and the window's 16:9.
const FPV_ASPECT: f32 = 16.0 / 9.0;

/// The survey, when the run has a vessel to survey.
pub struct Survey {
    mission: Option<(Mission, Occluders)>,
    autopilot: Option<Autopilot>,
    visibility_m: f32,
    strict: bool,
    /// The command the autopilot starts from (the scenario's lamps).
    first_command: Command,
    /// The photographs' height, px, for the image-quality rule.
    image_height_px: u32,
}

/// What results.json says of an autopilot's dive.
#[derive(Clone, Debug, Serialize)]
pub struct AutopilotReport {
    /// The planned stand-off of each point that has one.
    pub stand_offs: Vec<StandOff>,
    /// Mean eye-to-point distance of the plan, m.
    pub mean_stand_off_m: f32,
    /// Points in visiting order.
    pub order: Vec<usize>,
    /// How each point went.
    pub outcomes: Vec<PointOutcome>,
}

impl Survey {
    /// The survey of the sim's vessel (none without a harbour) in the
    /// dive's water and scoring, for photographs `image_height_px` tall.
    pub fn of(sim: &Sim, look: &Look, image_height_px: u32) -> Self {
        let mission = sim.harbour().map(|h| {
            (
                Mission::new(
                    h.vessel.points.clone(),
                    MissionParams::default(),
                    sim.time_s(),
                ),
                Occluders::from_harbour(h),
            )
        });
        let visibility_m = look.visibility_m as f32;
        let strict = look.mission.strict;
        let autopilot = match (sim.harbour(), &mission) {
            (Some(h), Some((m, occluders))) if look.mission.autopilot => {
                let envelope = sim.config().pilot.envelope.map(|x| x as f32);
                let parameters = AutopilotParameters {
                    eye_ahead_m: FPV_AHEAD_M as f32,
                    fov_y_deg: FPV_FOV_Y_DEG,
                    aspect: FPV_ASPECT,
                    tilt_limit_rad: CameraMountParameters::default().tilt_limit_rad as f32,
                    envelope,
                    // The frame's half-diagonal and 5 cm: room to turn.
                    body_clearance_m: (0.5 * sim.config().vehicle.size_m.norm() + 0.05) as f32,
                    ..AutopilotParameters::default()
                };
                let water = SurveyWater {
                    visibility_m,
                    strict,
                };
                let start = sim.vehicle_state().position_m.as_vec3();
                let pilot = Autopilot::plan(h, occluders, m.params(), water, parameters, start);
                tracing::info!(
                    "autopilot: stand-offs for {} of {} points",
                    pilot.stand_offs().len(),
                    m.points().len()
                );
                Some(pilot)
            }
            _ => None,
        };
        Self {
            mission,
            autopilot,
            visibility_m,
            strict,
            first_command: Command {
                lamps: roview_sim::Lamps::lit(look.render.lights),
                ..Command::default()
            },
            image_height_px,
        }
    }

    /// The autopilot's command for the next step (`None` once it has
    /// handled every point: the dive ends).
    pub fn drive(&mut self, sim: &Sim) -> Option<Command> {
        let (mission, occluders) = self.mission.as_ref()?;
        let pilot = self.autopilot.as_mut()?;
        if pilot.is_done() || mission.is_over() {
            return None;
        }
        let state = sim.vehicle_state();
        let velocity = state.world_from_body * DVec3::new(state.nu[0], state.nu[1], state.nu[2]);
        let observation = AutopilotObservation {
            time_s: sim.time_s(),
            origin_m: state.position_m.as_vec3(),
            forward: (state.world_from_body * DVec3::X).as_vec3(),
            velocity_mps: velocity.as_vec3(),
            yaw_rate_rad_s: state.nu[5] as f32,
            camera_tilt_rad: state.camera_tilt_rad as f32,
            camera: pilot_camera(&state),
        };
        let command = pilot.step(&observation, mission, occluders, sim.dt_s());
        if sim.step_index().is_multiple_of(1200) {
            tracing::debug!(
                "t {:.0} s at {:.1?}: {}",
                sim.time_s(),
                observation.origin_m,
                pilot.describe()
            );
        }
        Some(Command {
            sticks: command.sticks,
            capture: command.capture,
            camera_tilt_rad: f64::from(command.camera_tilt_rad),
            ..self.first_command
        })
    }

    /// The autopilot's plan and how it went, when one flew.
    pub fn autopilot_report(&self) -> Option<AutopilotReport> {
        let pilot = self.autopilot.as_ref()?;
        let mission = self.mission.as_ref().map(|(m, _)| m);
        let stand_offs = pilot.stand_offs();
        let mean_stand_off_m =
            stand_offs.iter().map(|s| s.distance_m).sum::<f32>() / stand_offs.len().max(1) as f32;
        Some(AutopilotReport {
            mean_stand_off_m,
            stand_offs,
            order: pilot.order().to_vec(),
            // The dive ends on the last capture, before the autopilot's
            // next step would note it.
            outcomes: (pilot.outcomes().iter().enumerate())
                .map(|(i, o)| match mission {
                    Some(m) if m.is_captured(i) => PointOutcome::Captured,
                    _ => *o,
                })
                .collect(),
        })
    }

    /// The shutter: captures what the pilot camera sees now; returns the
    /// new captures.
    pub fn shutter(&mut self, sim: &Sim) -> Vec<CaptureRecord> {
        let Some((mission, occluders)) = self.mission.as_mut() else {
            return Vec::new();
        };
        let state = sim.vehicle_state();
        let camera = pilot_camera(&state);
        let position = camera.position;
        let body_velocity = glam::DVec3::new(state.nu[0], state.nu[1], state.nu[2]);
        let conditions = CaptureConditions {
            visibility_m: self.visibility_m,
            velocity_mps: (state.world_from_body * body_velocity).as_vec3(),
            yaw_rate_rad_s: state.nu[5] as f32,
            // The lamps of the step just taken: a command, so a replay
            // scores the same light.
            lamps_on: sim.lamps().is_on(),
            target_depth_m: roview_sim::frames::depth_from_world_y(position.y as f64) as f32,
            image_height_px: self.image_height_px as f32,
            strict: self.strict,
        };
        let new = mission.capture(&camera, occluders, &conditions, sim.time_s());
        for c in &new {
            tracing::info!(
                "captured {} ({:?}): quality {:.2}, {} points",
                c.name,
                c.category,
                c.framing.quality,
                c.score
            );
        }
        new
    }

    /// The points for the instructor's plan, with whether each is
    /// photographed (none without a vessel).
    pub fn plan_points(&self) -> Vec<crate::plan::PlanPoint> {
        let Some((mission, _)) = &self.mission else {
            return Vec::new();
        };
        mission
            .points()
            .iter()
            .enumerate()
            .map(|(i, p)| crate::plan::PlanPoint {
                name: p.name.clone(),
                east_m: p.position_m.x as f64,
                north_m: -p.position_m.z as f64,
                depth_m: -p.position_m.y as f64,
                captured: mission.is_captured(i),
            })
            .collect()
    }

    /// Whether the mission is over (every point captured).
    pub fn is_over(&self) -> bool {
        self.mission.as_ref().is_some_and(|(m, _)| m.is_over())
    }

    /// The reticle's lock: the uncaptured point nearest the frame's centre
    /// that the shutter would capture now, with where it is on screen
    /// (x, y in −1..1, right and up).
    pub fn lock(&self, state: &roview_sim::VehicleState) -> Option<(String, f32, f32)> {
        let (mission, occluders) = self.mission.as_ref()?;
        let camera = pilot_camera(state);
        mission
            .points()
            .iter()
            .enumerate()
            .filter(|(i, _)| !mission.is_captured(*i))
            .filter(|(_, p)| {
                roview_mission::assess(p, &camera, occluders, mission.params()).is_ok()
            })
            .filter_map(|(_, p)| {
                let (x, y, _) = camera.project(p.position_m)?;
                Some((p.name.clone(), x, y))
            })
            .min_by(|a, b| (a.1.hypot(a.2)).total_cmp(&b.1.hypot(b.2)))
    }

    /// (score, captured, total) so far, for the stream's telemetry.
    pub fn progress(&self, time_s: f64) -> Option<(u32, usize, usize)> {
        self.mission.as_ref().map(|(m, _)| {
            let r = m.results(time_s);
            (r.score, r.captured, r.total)
        })
    }

    /// The mission's summary for results.json.
    pub fn results(&self, time_s: f64) -> Option<MissionResults> {
        self.mission.as_ref().map(|(m, _)| m.results(time_s))
    }
}

/// The pilot camera as the mission sees it.
fn pilot_camera(state: &roview_sim::VehicleState) -> CameraView {
    let (position, forward) = fpv_eye(state);
    CameraView {
        position,
        forward,
        up: Vec3::Y,
        fov_y_deg: FPV_FOV_Y_DEG,
        aspect: FPV_ASPECT,
    }
}

/// The photographs' height the autopilot plans for when no gallery is
/// asked for: the stream's and the gallery's default 960×540.
pub const SNAPSHOT_HEIGHT_PX: u32 = 540;
