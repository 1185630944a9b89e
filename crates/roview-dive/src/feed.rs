//! A dive served live to the instructor: the mirror camera (the pilot's
//! FPV, HUD-free) rendered offscreen at the stream's cadence in sim time,
//! or, where the front end's window shows that camera, copied from the
//! window's frame (`take_pictures_from`, `take_window_copy`), read back
//! through the renderer's double-buffered capture and handed to the
//! stream, with a telemetry snapshot per frame. Each dive has its own
//! feed (its own scene, water and harbour, its clock from the dive's
//! start); the stream itself outlives the dives and belongs to the front
//! end. With `realtime` the dive waits for the wall clock to catch up with
//! sim time (the sim itself never reads it).

use std::sync::Arc;
use std::time::{Duration, Instant};

use roview_mission::MissionResults;
use roview_render::{Capture, MirrorCopy, Renderer, View, WindowRenderer, frame_serves_copy};
use roview_sim::{Sim, Telemetry};
use roview_stream::{DiveResult, Phase, Stream, TelemetrySnapshot};

use crate::error::DiveError;
use crate::plan::{Outline, PlanPoint, Track, plan_view};
use crate::scene_builder::{CameraKind, SceneBuilder};

/// How often the plan view's data is published, Hz.
pub const PLAN_HZ: f64 = 2.0;

/// The sonar fan's size on the stream, px: a console's side panel.
pub const SONAR_FAN_PX: (u32, u32) = (400, 225);

/// How a dive feeds the stream.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeedOptions {
    /// Frame size, px.
    pub size_px: (u32, u32),
    /// Frames per second of sim time.
    pub fps: f64,
    /// Render the mirror camera (else telemetry only).
    pub pictures: bool,
    /// Pace the dive to real time (a headless run being watched).
    pub realtime: bool,
}

/// One dive's feed of a stream.
pub struct StreamFeed {
    stream: Arc<Stream>,
    track: Track,
    structures: Option<Arc<Vec<Outline>>>,
    next_plan_s: f64,
    /// Within a front end's frame: `Some(asked)` once a picture was asked
    /// for in it (one is enough), `None` outside frames.
    frame_pictures: Option<bool>,
    options: FeedOptions,
    capture: Capture,
    /// The front end's window shows the mirror camera's view and takes
    /// the stream's pictures from its own frames (`take_window_copy`).
    from_window: bool,
    /// The tag of a picture due, to be taken from the window's next frame.
    window_copy_due: Option<u64>,
    /// Where the pictures come from, as last logged.
    source_said: Option<bool>,
    next_frame_s: f64,
    wall_start: Instant,
    tag: u64,
}

impl StreamFeed {
    /// A feed of `stream` from a dive starting now.
    pub fn new(stream: Arc<Stream>, options: FeedOptions) -> Self {
        Self {
            stream,
            track: Track::new(),
            structures: None,
            next_plan_s: 0.0,
            frame_pictures: None,
            options,
            capture: Capture::new(),
            from_window: false,
            window_copy_due: None,
            source_said: None,
            next_frame_s: 0.0,
            wall_start: Instant::now(),
            tag: 0,
        }
    }

    /// Starts (`true`) or ends a front end's frame: within one, the mirror
    /// camera is rendered at most once, however many of the stream's
    /// frame times the frame's steps cross (the telemetry still goes at
    /// each).
    pub fn one_picture_per_frame(&mut self, within: bool) {
        self.frame_pictures = within.then_some(false);
    }

    /// Whether the front end's window shows what the mirror camera sees
    /// (the FPV, HUD aside, at the stream's aspect) and hands the
    /// stream its own frames (`take_window_copy`), instead of the feed
    /// rendering the camera a second time: half the drawing on a machine
    /// without a GPU. The picture is then the window's frame after the
    /// step it fell due at, at most a frame later.
    pub fn take_pictures_from_window(&mut self, on: bool) {
        if self.source_said != Some(on) {
            self.source_said = Some(on);
            tracing::info!(
                "the stream's pictures: {}",
                match on {
                    true => "the window's frames, without the HUD",
                    false => "the pilot's camera drawn for the stream",
                }
            );
        }
        self.from_window = on;
        if !on {
            self.window_copy_due = None;
        }
    }

    /// Takes the pictures from `window` (`take_pictures_from_window`)
    /// where it can give them: it shows the FPV (the stream's camera)
    /// as `camera`, its frames can be copied, and they are of the stream's
    /// shape and no smaller (`frame_serves_copy`). Returns whether it
    /// does.
    pub fn take_pictures_from(&mut self, window: &WindowRenderer, camera: CameraKind) -> bool {
        let on = camera == CameraKind::Fpv
            && window.can_copy_frames()
            && frame_serves_copy(window.size(), self.options.size_px);
        self.take_pictures_from_window(on);
        on
    }

    /// The picture due, to take from the window's frame before its HUD
    /// (`WindowRenderer::present_mirrored`); once.
    pub fn take_window_copy(&mut self) -> Option<MirrorCopy<'_>> {
        let tag = self.window_copy_due.take()?;
        Some(MirrorCopy {
            capture: &mut self.capture,
            size: self.options.size_px,
            tag,
        })
    }

    /// The stream fed.
    pub fn stream(&self) -> &Arc<Stream> {
        &self.stream
    }

    /// After each sim step: pace, hand on a finished readback, and at the
    /// stream's cadence publish the telemetry and ask for the next frame
    /// of the mirror camera (on `renderer`, the front end's).
    pub fn after_step(
        &mut self,
        sim: &Sim,
        row: &Telemetry,
        renderer: Option<&Renderer>,
        builder: &SceneBuilder,
        progress: Option<(u32, usize, usize)>,
    ) -> Result<(), DiveError> {
        let renderer = renderer.filter(|_| self.options.pictures);
        if self.options.realtime {
            let due = self.wall_start + Duration::from_secs_f64(row.t_s);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
        }
        if let Some(renderer) = renderer
            && let Some(frame) = self.capture.poll(renderer)?
        {
            self.stream
                .submit_rgba(frame.width, frame.height, frame.rgba);
        }
        if row.t_s + 1e-9 < self.next_frame_s {
            return Ok(());
        }
        self.next_frame_s += 1.0 / self.options.fps;
        self.stream
            .publish_telemetry(&snapshot(row, progress, Phase::Diving, None));
        let Some(renderer) = renderer else {
            return Ok(());
        };
        if self.frame_pictures == Some(true) {
            return Ok(());
        }
        if let Some(asked) = self.frame_pictures.as_mut() {
            *asked = true;
        }
        self.tag += 1;
        if self.from_window {
            self.window_copy_due = Some(self.tag);
            return Ok(());
        }
        let scene = builder.scene(sim, CameraKind::Fpv, View::Final);
        let (w, h) = self.options.size_px;
        // Skipped when both readback slots are still busy: the dive goes on.
        self.capture.request(renderer, &scene, w, h, self.tag)?;
        Ok(())
    }

    /// After each sim step: the track grows, and twice a second the plan
    /// view's data goes to `/plan` (`points`: the survey's, asked only
    /// then).
    pub fn plan(
        &mut self,
        sim: &Sim,
        row: &Telemetry,
        points: impl FnOnce() -> Vec<PlanPoint>,
        visibility_m: f64,
    ) {
        self.track.add(row);
        if row.t_s + 1e-9 < self.next_plan_s {
            return;
        }
        self.next_plan_s = row.t_s + 1.0 / PLAN_HZ;
        let structures = self
            .structures
            .get_or_insert_with(|| Arc::new(crate::plan::structures(sim)));
        let view = plan_view(sim, row, &self.track, structures, points(), visibility_m);
        self.stream.publish_plan(&view);
    }

    /// Hands the sonar's latest picture to the stream's `/sonar.jpg`, as
    /// the fan pilots read (drawn with the ping where the sonar pings on
    /// its worker: [`crate::FanViewer::Stream`]).
    pub fn submit_sonar(&self, sonar: &crate::SonarFeed) {
        let (w, h) = SONAR_FAN_PX;
        if let Some(rgba) = sonar.fan_rgba(w, h) {
            self.stream.submit_sonar_rgba(w, h, &rgba);
        }
    }

    /// The dive is over: the last frame requested is waited for and
    /// published, and it stays, with the result over it on the viewer page.
    pub fn finish(
        &mut self,
        row: &Telemetry,
        results: Option<&MissionResults>,
        renderer: Option<&Renderer>,
    ) -> Result<(), DiveError> {
        if let Some(renderer) = renderer.filter(|_| self.options.pictures)
            && let Some(frame) = self.capture.wait(renderer)?
        {
            self.stream
                .submit_rgba(frame.width, frame.height, frame.rgba);
        }
        let result = results.map(|r| DiveResult {
            grade: format!("{:?}", r.grade),
            score: r.score,
            captured: r.captured as u32,
            total: r.total as u32,
        });
        let progress = results.map(|r| (r.score, r.captured, r.total));
        self.stream
            .publish_telemetry(&snapshot(row, progress, Phase::Results, result));
        Ok(())
    }
}

/// Tells the viewer page the trainee is between dives, in the menu.
pub fn publish_menu(stream: &Stream) {
    stream.publish_telemetry(&TelemetrySnapshot {
        phase: Phase::Menu,
        ..TelemetrySnapshot::default()
    });
}

/// The viewer page's telemetry from a step's row and the survey's
/// (score, captured, total).
fn snapshot(
    row: &Telemetry,
    survey: Option<(u32, usize, usize)>,
    phase: Phase,
    result: Option<DiveResult>,
) -> TelemetrySnapshot {
    TelemetrySnapshot {
        phase,
        result,
        time_s: row.t_s,
        heading_deg: row.heading_deg,
        depth_m: row.depth_m,
        altitude_m: row.altitude_m,
        speed_mps: (row.u_mps * row.u_mps + row.v_mps * row.v_mps + row.w_mps * row.w_mps).sqrt(),
        tether_state: row.tether_state.map(|s| s.name().replace('_', " ")),
        tether_deployed_m: row.tether_deployed_m,
        score: survey.map(|s| s.0 as f64),
        inspected: survey.map(|s| s.1 as u32),
        inspection_points: survey.map(|s| s.2 as u32),
    }
}
