//! One dive: the sim stepped from outside, its commands from a log, the
//! survey autopilot or the pilot, with the survey, the recorder, the scene
//! builder, the gallery, the results and the stream feed round it. Every
//! front end (headless, replay, render, view, the game) drives this one
//! type and keeps only its own concerns (arguments, windows, devices,
//! sound).

use std::path::PathBuf;
use std::time::Duration;

use glam::DVec3;
use roview_mission::{CaptureRecord, MissionResults};
use roview_render::{RenderScene, Renderer, View};
use roview_sim::{
    Command, InputLog, Look, RunSummary, Scenario, Sim, SimError, Telemetry, VehicleState,
};

use crate::assessment::Assessor;
use crate::clock::FixedStepClock;
use crate::deploy::DeploySequence;
use crate::error::DiveError;
use crate::feed::StreamFeed;
use crate::gallery::{Gallery, GalleryEntry, Shot};
use crate::lesson::{DiveEvent, EventKind, Instruction, Lesson, instructions};
use crate::plan::Trace;
use crate::recorder::Recorder;
use crate::report;
use crate::results::{DiveResults, Outcome};
use crate::scene_builder::{CameraKind, SceneBuilder};
use crate::sensors::DiveSensors;
use crate::sonar_feed::{FanViewer, SonarFeed};
use crate::survey::{SNAPSHOT_HEIGHT_PX, Survey};

/// Events a dive keeps in memory at most (a long dive bumping along a
/// wall makes many contacts; `events.jsonl` keeps them all).
pub const MAX_EVENTS_KEPT: usize = 10_000;

/// Where a dive's commands come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// The log's schedule (a scenario's `[[input]]`, a replay). A
    /// scenario with `[mission] autopilot` is flown by the autopilot
    /// instead, whatever is asked.
    Log,
    /// The pilot, one command per frame from the front end; the dive
    /// ends on the last capture.
    Pilot,
}

/// What a dive is started with besides its world.
pub struct DiveSetup {
    /// The scenario or log, as the user named it (errors, results).
    pub source_name: String,
    /// Who flies.
    pub control: Control,
    /// Where `inputs.log`, `results.json` and the gallery go (none: kept
    /// in memory only).
    pub dir: Option<PathBuf>,
    /// Write `telemetry.csv` too (with `dir`).
    pub telemetry_csv: bool,
    /// Photograph each capture at this size, px (with `dir` and a
    /// renderer handed to the steps).
    pub gallery_px: Option<(u32, u32)>,
    /// Lower the vehicle from the quay first (the game's deploy).
    pub deploy: bool,
    /// Feed the instructor's stream.
    pub feed: Option<StreamFeed>,
    /// Carry the forward-looking imaging sonar (pinged at
    /// [`PING_HZ`](crate::sonar_feed::PING_HZ); its fan goes to the
    /// stream's `/sonar.jpg`).
    pub sonar: bool,
}

impl DiveSetup {
    /// A dive of the log's schedule, nothing written, no stream.
    pub fn quiet(source_name: impl Into<String>) -> Self {
        Self {
            source_name: source_name.into(),
            control: Control::Log,
            dir: None,
            telemetry_csv: false,
            gallery_px: None,
            deploy: false,
            feed: None,
            sonar: false,
        }
    }
}

/// What happened during some steps, for the sound, the HUD and the
/// front end's camera.
#[derive(Debug, Default)]
pub struct DiveEvents {
    /// Steps taken.
    pub steps: u32,
    /// The vehicle hit the water.
    pub splash: bool,
    /// The deploy sequence handed control to the pilot.
    pub handed_over: bool,
    /// The shutter fired.
    pub shutter: bool,
    /// New captures.
    pub captured: Vec<CaptureRecord>,
    /// New entries of the event list.
    pub events: Vec<DiveEvent>,
}

impl DiveEvents {
    fn merge(&mut self, other: DiveEvents) {
        self.steps += other.steps;
        self.splash |= other.splash;
        self.handed_over |= other.handed_over;
        self.shutter |= other.shutter;
        self.captured.extend(other.captured);
        self.events.extend(other.events);
    }
}

/// A dive in progress.
pub struct Dive {
    setup: DiveSetup,
    world: InputLog,
    look: Look,
    autopilot: bool,
    sim: Sim,
    next_change: usize,
    scheduled: Command,
    survey: Survey,
    builder: SceneBuilder,
    recorder: Recorder,
    gallery: Option<Gallery>,
    sensors: DiveSensors,
    deploy: Option<DeploySequence>,
    clock: FixedStepClock,
    previous: VehicleState,
    telemetry: Telemetry,
    summary: RunSummary,
    shutter_pending: bool,
    ended: Option<Outcome>,
    sim_error: Option<SimError>,
    finished: Option<DiveResults>,
    lesson: Lesson,
    events: Vec<DiveEvent>,
    assessor: Assessor,
    /// For the report: [t, east, north, depth] and [t, paid out, state,
    /// strain], a sample a second.
    track: Trace,
    tether: Trace,
}

impl Dive {
    /// A dive of a scenario (its world, schedule and look).
    pub fn of_scenario(scenario: &Scenario, setup: DiveSetup) -> Result<Self, DiveError> {
        Self::new(InputLog::from_scenario(scenario), setup)
    }

    /// A dive of a log's world; with [`Control::Log`] its commands too.
    pub fn new(world: InputLog, setup: DiveSetup) -> Result<Self, DiveError> {
        let sim = Sim::new(world.config.clone()).map_err(|error| DiveError::Config {
            source_name: setup.source_name.clone(),
            error,
        })?;
        let look = world.look.clone().unwrap_or_default();
        let image_height_px = setup.gallery_px.map_or(SNAPSHOT_HEIGHT_PX, |s| s.1);
        let survey = Survey::of(&sim, &look, image_height_px);
        let builder = SceneBuilder::new(&sim, &look);
        let recorder = match &setup.dir {
            Some(dir) => Recorder::start(dir, &world, setup.telemetry_csv)?,
            None => Recorder::in_memory(&world),
        };
        let gallery = setup
            .dir
            .as_ref()
            .zip(setup.gallery_px)
            .map(|(dir, px)| Gallery::new(dir.join("gallery"), px));
        let summary = RunSummary::begin(&world.config, world.steps, sim.vehicle_state().position_m);
        let mut sensors = DiveSensors::new(&sim, &look, setup.sonar);
        if let (Some(sonar), true) = (sensors.sonar_mut(), setup.feed.is_some()) {
            sonar.draw_fans(FanViewer::Stream, Some(crate::feed::SONAR_FAN_PX));
        }
        Ok(Self {
            autopilot: look.mission.autopilot,
            deploy: setup.deploy.then(DeploySequence::new),
            clock: FixedStepClock::new(sim.dt_s()),
            previous: sim.vehicle_state(),
            telemetry: Telemetry::default(),
            next_change: 0,
            scheduled: Command::default(),
            shutter_pending: false,
            ended: None,
            sim_error: None,
            finished: None,
            lesson: Lesson::new(&look.faults),
            assessor: Assessor::new(&look),
            track: Trace::every(1.0),
            tether: Trace::every(1.0),
            events: Vec::new(),
            setup,
            world,
            look,
            sim,
            survey,
            builder,
            recorder,
            gallery,
            sensors,
            summary,
        })
    }

    /// Advances by a frame of wall time in fixed steps (at most
    /// [`MAX_CATCH_UP`](crate::clock::MAX_CATCH_UP) of them), `pilot` as
    /// each step's command under [`Control::Pilot`].
    pub fn advance(
        &mut self,
        frame: Duration,
        pilot: Option<&Command>,
        renderer: Option<&Renderer>,
    ) -> Result<DiveEvents, DiveError> {
        let mut events = DiveEvents::default();
        // A frame's catch-up renders the stream's mirror camera once at
        // most: on a slow machine a frame covers several of the stream's
        // frame times, and rendering each would slow the game further.
        if let Some(feed) = self.setup.feed.as_mut() {
            feed.one_picture_per_frame(true);
        }
        for _ in 0..self.clock.add(frame) {
            if self.is_over() {
                self.clock.forget();
                break;
            }
            events.merge(self.step(pilot, renderer)?);
        }
        if let Some(feed) = self.setup.feed.as_mut() {
            feed.one_picture_per_frame(false);
        }
        Ok(events)
    }

    /// Whether the front end's window shows the stream's camera and gives
    /// the stream its pictures (`StreamFeed::take_pictures_from_window`).
    pub fn take_stream_pictures_from_window(&mut self, on: bool) {
        if let Some(feed) = self.setup.feed.as_mut() {
            feed.take_pictures_from_window(on);
        }
    }

    /// Lets `window`, showing `camera`, give the stream its pictures where
    /// it can (`StreamFeed::take_pictures_from`); whether it does (false
    /// without a stream).
    pub fn take_stream_pictures_from(
        &mut self,
        window: &roview_render::WindowRenderer,
        camera: CameraKind,
    ) -> bool {
        (self.setup.feed.as_mut()).is_some_and(|f| f.take_pictures_from(window, camera))
    }

    /// The stream's picture due, to take from the window's frame
    /// (`StreamFeed::take_window_copy`).
    pub fn take_window_copy(&mut self) -> Option<roview_render::MirrorCopy<'_>> {
        self.setup.feed.as_mut()?.take_window_copy()
    }

    /// One fixed step. A physics failure ends the dive (outcome
    /// [`Outcome::NonFinite`]) rather than failing the driver; errors are
    /// the outputs' and the renderer's.
    pub fn step(
        &mut self,
        pilot: Option<&Command>,
        renderer: Option<&Renderer>,
    ) -> Result<DiveEvents, DiveError> {
        let mut events = DiveEvents::default();
        if self.is_over() {
            return Ok(events);
        }
        if self.sim.step_index() >= self.world.steps {
            self.end(Outcome::Completed);
            return Ok(events);
        }
        if let Some(feed) = self.setup.feed.as_ref() {
            for i in instructions(feed.stream().take_controls()) {
                self.lesson.instruct(i);
            }
        }
        let Some(mut command) = self.next_command(pilot, &mut events) else {
            self.end(Outcome::Completed);
            return Ok(events);
        };
        let t_s = self.sim.time_s();
        command.faults = match self.live_control() {
            true => self.lesson.live_faults(t_s),
            false => self.lesson.overlaid_faults(&command.faults, t_s),
        };
        let step = self.sim.step_index();
        self.previous = self.sim.vehicle_state();
        let row = match self.sim.step(&command) {
            Ok(row) => row,
            Err(e) => {
                self.summary.error = Some(e.to_string());
                self.sim_error = Some(e);
                self.end(Outcome::NonFinite);
                return Ok(events);
            }
        };
        events.steps = 1;
        let pinged = self.sensors.after_step(&self.sim);
        if let (Some(feed), Some(sonar)) = (self.setup.feed.as_ref(), pinged) {
            feed.submit_sonar(sonar);
        }
        let navigation = self.sensors.row(self.sim.time_s());
        self.recorder.record(step, command, &row, &navigation)?;
        self.summary.record(self.sim.step_index(), &row);
        self.telemetry = row;
        let happened = self
            .lesson
            .after_step(self.sim.faults(), &row, self.sim.impact_mps());
        self.assessor.record(&row, self.sim.impact_mps());
        self.track.add(row.t_s, [row.x_m, -row.z_m, row.depth_m]);
        if let (Some(paid), Some(state)) = (row.tether_deployed_m, row.tether_state) {
            self.tether.add(
                row.t_s,
                [
                    paid,
                    report::state_code(state),
                    row.tether_strain.unwrap_or(0.0),
                ],
            );
        }
        if command.capture {
            events.shutter = true;
            events.captured = self.shutter(renderer)?;
        }
        let captures = events.captured.iter().map(|c| DiveEvent {
            t_s: row.t_s,
            what: EventKind::Capture {
                point: c.name.clone(),
                score: c.base,
            },
        });
        for e in happened.into_iter().chain(captures.collect::<Vec<_>>()) {
            self.log_event(&e)?;
            events.events.push(e);
        }
        if let Some(feed) = self.setup.feed.as_mut() {
            let progress = self.survey.progress(self.sim.time_s());
            feed.after_step(&self.sim, &row, renderer, &self.builder, progress)?;
            let survey = &self.survey;
            feed.plan(
                &self.sim,
                &row,
                || survey.plan_points(),
                self.look.visibility_m,
            );
        }
        if self.sim.step_index() >= self.world.steps
            || self
                .look
                .drill
                .as_ref()
                .is_some_and(|d| d.finished(row.t_s, [row.x_m, row.y_m, row.z_m]))
        {
            self.end(Outcome::Completed);
        }
        Ok(events)
    }

    /// The command for the next step: neutral while the vehicle is lowered
    /// from the quay, then the log's, the autopilot's or the pilot's.
    /// `None`: the autopilot has handled every point.
    fn next_command(
        &mut self,
        pilot: Option<&Command>,
        events: &mut DiveEvents,
    ) -> Option<Command> {
        let step = self.sim.step_index();
        while let Some((at, c)) = self.world.commands.get(self.next_change)
            && *at <= step
        {
            self.scheduled = *c;
            self.next_change += 1;
        }
        if let Some(deploy) = self.deploy.as_mut() {
            let before = deploy.pilot_enabled();
            deploy.advance(self.sim.dt_s());
            events.splash |= deploy.splash_now();
            events.handed_over |= !before && deploy.pilot_enabled();
            if !before {
                self.shutter_pending = false;
                let lamps = pilot.map_or(self.sim.lamps(), |c| c.lamps);
                return Some(Command {
                    lamps,
                    ..Command::default()
                });
            }
        }
        if self.autopilot {
            return self.survey.drive(&self.sim);
        }
        Some(match self.setup.control {
            Control::Log => self.scheduled,
            Control::Pilot => Command {
                capture: std::mem::take(&mut self.shutter_pending),
                ..pilot.copied().unwrap_or_default()
            },
        })
    }

    /// The shutter: the survey's captures, photographed into the gallery;
    /// a piloted dive ends on the last one.
    fn shutter(&mut self, renderer: Option<&Renderer>) -> Result<Vec<CaptureRecord>, DiveError> {
        let new = self.survey.shutter(&self.sim);
        if let (Some(gallery), Some(renderer)) = (self.gallery.as_mut(), renderer)
            && !new.is_empty()
        {
            let shot = Shot {
                sim: &self.sim,
                row: &self.telemetry,
                captures: &new,
                look: &self.look,
            };
            gallery.snapshot(shot, renderer, &self.builder)?;
        }
        if self.setup.control == Control::Pilot && self.survey.is_over() {
            self.end(Outcome::Completed);
        }
        Ok(new)
    }

    /// Whether the commands are the dive's own (the pilot's or the
    /// autopilot's), so it strikes the scenario's faults itself; a log's
    /// schedule carries them.
    fn live_control(&self) -> bool {
        self.autopilot || self.setup.control == Control::Pilot
    }

    /// An event into the list, `events.jsonl` and the console.
    fn log_event(&mut self, event: &DiveEvent) -> Result<(), DiveError> {
        self.recorder.event(event)?;
        if let Some(feed) = self.setup.feed.as_ref() {
            feed.stream().publish_event(event);
        }
        if self.events.len() < MAX_EVENTS_KEPT {
            self.events.push(event.clone());
        }
        Ok(())
    }

    /// The instructor's instruction, carried out at the next step.
    pub fn instruct(&mut self, instruction: Instruction) {
        self.lesson.instruct(instruction);
    }

    /// The event list so far (its first [`MAX_EVENTS_KEPT`];
    /// `events.jsonl` has every one).
    pub fn events(&self) -> &[DiveEvent] {
        &self.events
    }

    /// Presses the shutter for the pilot's next step.
    pub fn press_shutter(&mut self) {
        self.shutter_pending = true;
    }

    /// Ends the dive now with `outcome` (the first end stands).
    pub fn end(&mut self, outcome: Outcome) {
        self.ended.get_or_insert(outcome);
    }

    /// Whether the dive is over.
    pub fn is_over(&self) -> bool {
        self.ended.is_some()
    }

    /// How it ended, once it has.
    pub fn outcome(&self) -> Option<Outcome> {
        self.ended
    }

    /// The physics failure that ended it, if one did.
    pub fn sim_error(&self) -> Option<&SimError> {
        self.sim_error.as_ref()
    }

    /// Closes the dive (ending it as [`Outcome::Ended`] if it was still
    /// going): the log rewritten with the steps flown, `results.json`
    /// written, the stream given its last frame (drawn on `renderer`)
    /// and told the result. A second call returns the same results and
    /// writes nothing.
    pub fn finish(&mut self, renderer: Option<&Renderer>) -> Result<DiveResults, DiveError> {
        if let Some(done) = &self.finished {
            return Ok(done.clone());
        }
        self.end(Outcome::Ended);
        let mut summary = self.summary.clone();
        summary.finish();
        self.recorder.finish(summary.steps)?;
        let mission = self.survey.results(self.sim.time_s());
        let end = DiveEvent {
            t_s: self.sim.time_s(),
            what: EventKind::End {
                outcome: format!("{:?}", self.ended.unwrap_or(Outcome::Ended)).to_lowercase(),
                grade: mission.as_ref().map(|m| format!("{:?}", m.grade)),
                score: mission.as_ref().map(|m| m.score),
            },
        };
        self.log_event(&end)?;
        if let Some(feed) = self.setup.feed.as_mut() {
            feed.finish(&self.telemetry, mission.as_ref(), renderer)?;
        }
        let assessment = self.assessor.report(&summary, mission.as_ref());
        let results = DiveResults {
            summary,
            source: self.setup.source_name.clone(),
            outcome: self.ended.unwrap_or(Outcome::Ended),
            vessel: self.look.vessel.clone(),
            visibility_m: self.look.visibility_m,
            fouling_lof: self.look.fouling_lof,
            mission,
            autopilot: self.survey.autopilot_report(),
            gallery: self.gallery_entries().to_vec(),
            assessment,
        };
        if let Some(dir) = &self.setup.dir {
            results.write(&dir.join("results.json"))?;
            let structures = crate::plan::structures(&self.sim);
            report::write_report(&report::ReportData {
                results: &results,
                track: self.track.points(),
                tether: self.tether.points(),
                structures: &structures,
                dir,
            })?;
        }
        self.finished = Some(results.clone());
        Ok(results)
    }

    /// The world now.
    pub fn sim(&self) -> &Sim {
        &self.sim
    }

    /// The last step's telemetry.
    pub fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    /// The survey.
    pub fn survey(&self) -> &Survey {
        &self.survey
    }

    /// The deploy sequence, when the dive starts from the quay.
    pub fn deploy(&self) -> Option<&DeploySequence> {
        self.deploy.as_ref()
    }

    /// Whether the pilot has the controls (deployed, or no deploy).
    pub fn pilot_enabled(&self) -> bool {
        self.deploy
            .as_ref()
            .is_none_or(DeploySequence::pilot_enabled)
    }

    /// The dive's look: water, fouling, render and scoring choices.
    pub fn look(&self) -> &Look {
        &self.look
    }

    /// The photographs so far.
    pub fn gallery_entries(&self) -> &[GalleryEntry] {
        self.gallery.as_ref().map_or(&[], Gallery::entries)
    }

    /// The commands flown so far: a log that replays the dive.
    pub fn flown(&self) -> &InputLog {
        self.recorder.flown()
    }

    /// The folder the dive writes to.
    pub fn dir(&self) -> Option<&PathBuf> {
        self.setup.dir.as_ref()
    }

    /// The dive's summary so far (distance, depth, the tether's strain,
    /// the heading's net turns…).
    pub fn summary(&self) -> &RunSummary {
        &self.summary
    }

    /// The sonar, when the dive carries one.
    pub fn sonar(&self) -> Option<&SonarFeed> {
        self.sensors.sonar()
    }

    /// The sonar's range and gain controls, when the dive carries one.
    pub fn sonar_mut(&mut self) -> Option<&mut SonarFeed> {
        self.sensors.sonar_mut()
    }

    /// Pings the sonar now (carried or not: a tool's one-off picture).
    pub fn ping_sonar(&mut self) -> &roview_sensors::SonarImage {
        self.sensors.ping_sonar(&self.sim)
    }

    /// The vehicle's sensors (the navigation readings the HUD shows).
    pub fn sensors(&self) -> &DiveSensors {
        &self.sensors
    }

    /// The stream feed, when the dive has one.
    pub fn feed(&self) -> Option<&StreamFeed> {
        self.setup.feed.as_ref()
    }

    /// The scene builder.
    pub fn builder(&self) -> &SceneBuilder {
        &self.builder
    }

    /// The scene builder (the quality preset, the view tool's lamps).
    pub fn builder_mut(&mut self) -> &mut SceneBuilder {
        &mut self.builder
    }

    /// Whether the lamps are drawn now.
    pub fn lights_shown(&self) -> bool {
        self.builder.lights_on(&self.sim)
    }

    /// The survey's results now.
    pub fn results(&self) -> Option<MissionResults> {
        self.survey.results(self.sim.time_s())
    }

    /// The vessel's points as (name, category), for a results table.
    pub fn points(&self) -> Vec<(String, String)> {
        self.sim.harbour().map_or_else(Vec::new, |h| {
            h.vessel
                .points
                .iter()
                .map(|p| (p.name.clone(), format!("{:?}", p.category)))
                .collect()
        })
    }

    /// The vehicle as drawn: between the last two steps by the clock's
    /// leftover (render interpolation), and hanging above the water while
    /// it is lowered from the quay.
    pub fn shown_state(&self) -> VehicleState {
        let alpha = self.clock.alpha();
        let (a, b) = (self.previous, self.sim.vehicle_state());
        let mut state = VehicleState {
            position_m: a.position_m.lerp(b.position_m, alpha),
            world_from_body: a.world_from_body.slerp(b.world_from_body, alpha),
            nu: b.nu,
            camera_tilt_rad: a.camera_tilt_rad + (b.camera_tilt_rad - a.camera_tilt_rad) * alpha,
        };
        if let Some(d) = &self.deploy {
            state.position_m += DVec3::Y * d.drop_offset_m();
        }
        state
    }

    /// The frame's scene from `camera`, the vehicle where it is drawn.
    pub fn scene(&self, camera: CameraKind) -> RenderScene {
        self.builder
            .scene_with(&self.sim, &self.shown_state(), camera, View::Final)
    }

    /// Seconds since the vehicle met the water, while the splash lasts
    /// (1.5 s), and where: the spray's age and the splash point, world.
    pub fn splash(&self) -> Option<(f64, glam::Vec3)> {
        let d = self.deploy.as_ref()?;
        let age = d.elapsed_s() - d.parameters().drop_s;
        let mut at = self.sim.vehicle_state().position_m.as_vec3();
        at.y = 0.0;
        (0.0..1.5).contains(&age).then_some((age, at))
    }
}
