//! The ROView world: the Fossen vehicle hosted on a rapier3d rigid body in
//! the ocean, advanced in fixed steps by commands (faults included:
//! [`fault`]), with telemetry, contacts, scenario files (a drill's track
//! and marks: [`drill`]) and a command log that replays bit for bit.
//!
//! May depend on roview-marine, roview-ocean, roview-tether, rapier3d,
//! parry3d, glam and nalgebra
//! (plus serde/toml/csv for its files). Never on rendering, windowing or
//! the clock: the step knows only `dt` and a counter.
//!
//! ```
//! use roview_marine::{Sticks, VehicleParameters};
//! use roview_sim::{Command, Sim, SimConfig};
//!
//! let mut sim = Sim::new(SimConfig::open_water(VehicleParameters::roview())).unwrap();
//! let full_ahead = Command { sticks: Sticks { surge: 1.0, ..Default::default() }, ..Default::default() };
//! for _ in 0..240 {
//!     sim.step(&full_ahead).unwrap();
//! }
//! assert!(sim.vehicle_state().nu[0] > 0.5);
//! ```

pub mod camera_mount;
pub mod command;
pub mod drill;
pub mod fault;
pub mod input_log;
pub mod obstacle;
pub mod run;
pub mod scenario;
pub mod sim;
pub mod sim_config;
pub mod sim_error;
pub mod telemetry;
pub mod validation;

pub use camera_mount::{CameraMount, CameraMountParameters};
pub use command::{Command, Lamps};
pub use drill::{DrillSpec, Metric, Threshold};
pub use fault::{DriftingSensor, Fault, FaultKind, FaultState, ScheduledFault};
pub use input_log::{InputLog, InputLogError};
pub use obstacle::ObstacleSpec;
/// The frame conventions, re-exported from the ocean crate where they live.
pub use roview_ocean::frames;
pub use roview_tether::{Reel, Tether, TetherParameters, TetherState};
pub use run::{
    CommandCursor, RunSummary, run, run_driven, run_observed, run_observed_while, simulate,
};
pub use scenario::{Look, MissionSettings, RenderSettings, Scenario, ScenarioError};
pub use sim::{Sim, VehicleState};
pub use sim_config::{DEFAULT_STEP_HZ, SimConfig, TetherConfig};
pub use sim_error::SimError;
pub use telemetry::Telemetry;
pub use validation::ConfigError;
