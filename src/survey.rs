//! The photo-survey of a run with a vessel: the mission over the harbour's
//! inspection points, fed the pilot camera whenever the shutter is held.
//! It reads the sim and never writes to it.

use roview_mission::{CameraView, Mission, MissionParams, MissionResults, Occluders};
use roview_sim::Sim;

use crate::scene_view::{FPV_FOV_Y_DEG, fpv_eye};

/// The capture camera's aspect: the stream's and the window's 16:9.
const FPV_ASPECT: f32 = 16.0 / 9.0;

/// The survey, when the run has a vessel to survey.
pub struct Survey {
    mission: Option<(Mission, Occluders)>,
}

impl Survey {
    /// The survey of the sim's vessel (none without a harbour).
    pub fn of(sim: &Sim) -> Self {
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
        Self { mission }
    }

    /// The shutter: captures what the pilot camera sees now.
    pub fn shutter(&mut self, sim: &Sim) {
        let Some((mission, occluders)) = self.mission.as_mut() else {
            return;
        };
        let (position, forward) = fpv_eye(&sim.vehicle_state());
        let camera = CameraView {
            position,
            forward,
            up: glam::Vec3::Y,
            fov_y_deg: FPV_FOV_Y_DEG,
            aspect: FPV_ASPECT,
        };
        for c in mission.capture(&camera, occluders, sim.time_s()) {
            tracing::info!(
                "captured {} ({:?}): quality {:.2}, {} points",
                c.name,
                c.category,
                c.framing.quality,
                c.score
            );
        }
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
