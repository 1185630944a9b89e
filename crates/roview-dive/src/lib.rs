//! One dive, driven from outside: the glue from sim to mission to render
//! to stream, written once for every front end.
//!
//! A [`Dive`] owns the [`Sim`](roview_sim::Sim), where its commands come
//! from (a log's schedule, the survey autopilot, or the pilot's command
//! handed in each frame), the [`Survey`], the [`Recorder`] (`inputs.log`
//! as it goes, `telemetry.csv`, `events.jsonl`), the [`SceneBuilder`], the
//! [`Gallery`], the results (`results.json`, one schema, with the
//! [`Assessor`]'s metrics and a drill's marks), `report.html`
//! ([`report`]), the vehicle's [`DiveSensors`] (depth, DVL and USBL
//! always, the imaging sonar when asked: pinged as each ping falls due
//! or, for the game, on a worker thread of its own, `sonar_worker`), the [`Lesson`] (faults in force,
//! the event list) and an optional [`StreamFeed`] (the picture, the
//! telemetry, the console's plan from [`plan`], the instructor's controls
//! taken back as input). It is stepped one fixed step at a time
//! ([`Dive::step`]) or by a frame of wall time through the one catch-up
//! loop ([`Dive::advance`], [`FixedStepClock`]). `roview headless`,
//! `replay`, `render`, `view` and the game all drive it, and keep only
//! their own concerns (arguments, windows, devices, sound).
//!
//! Data flows one way: commands in, the sim stepped, the sensors read,
//! the scene built and rendered, the frame handed to the stream. This
//! crate may depend on roview-sim, -mission, -render, -stream, -sensors,
//! -vessel, -ocean and -marine, glam, parry3d (the cable's shape for the
//! sonar), serde, csv, png, thiserror and tracing; never on a window,
//! device or argument crate (winit, gilrs, egui, clap), which belong to
//! the front ends. Nothing here reads the wall clock except the clock's
//! caller and the stream feed's real-time pacing: the sim is fed commands
//! only, so a dive replays bit for bit.

pub mod assessment;
pub mod clock;
pub mod deploy;
pub mod dive;
pub mod error;
pub mod feed;
pub mod gallery;
pub mod lesson;
pub mod navigation;
pub mod plan;
pub mod png_out;
pub mod recorder;
pub mod report;
pub mod results;
pub mod scene_builder;
pub mod sensors;
pub mod sonar_feed;
mod sonar_worker;
pub mod survey;

pub use assessment::{Assessment, Assessor, Judged, MetricValue};
pub use clock::{FixedStepClock, MAX_CATCH_UP};
pub use deploy::{DeployParameters, DeployPhase, DeploySequence};
pub use dive::{Control, Dive, DiveEvents, DiveSetup};
pub use error::DiveError;
pub use feed::{FeedOptions, StreamFeed, publish_menu};
pub use gallery::{Gallery, GalleryEntry};
pub use lesson::{DiveEvent, EventKind, Instruction, Lesson};
pub use navigation::{DvlStatus, Navigation, NavigationRow};
pub use plan::{PlanView, Trace, Track};
pub use png_out::{write_png, write_rgba_png};
pub use recorder::Recorder;
pub use results::{
    DiveResults, MAX_RESULTS_BYTES, Outcome, SavedAssessment, SavedDive, SavedDiveError,
    SavedImage, SavedMark,
};
pub use scene_builder::{CameraKind, FPV_AHEAD_M, FPV_FOV_Y_DEG, SceneBuilder, fpv_eye};
pub use sensors::DiveSensors;
pub use sonar_feed::{FanViewer, PING_HZ, SonarFeed};
pub use survey::{AutopilotReport, SNAPSHOT_HEIGHT_PX, Survey};
