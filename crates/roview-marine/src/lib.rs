//! Fossen's 6-DOF marine-craft model for a light inspection ROV: the
//! MSS-named building blocks, the assembled vehicle model, the first-order
//! thruster model, the thrusters' layout and allocation, and the pilot
//! control law with its autopilot holds (heading hold, [`YawMode`]; depth
//! hold, [`HeaveMode`]).
//!
//! Pure maths on nalgebra (`Matrix3/Matrix6/Vector3/Vector6<f64>`), in
//! Fossen's frames: NED earth-fixed, body x forward, y starboard, z down.
//! This crate may depend on nalgebra and serde only: no rapier, no
//! rendering, no clock. The world (y-up) frame is the sim crate's concern.
//!
//! ```
//! use nalgebra::Vector6;
//! use roview_marine::{ModelInput, VehicleModel, VehicleParameters};
//!
//! let model = VehicleModel::new(VehicleParameters::roview());
//! // Unpowered and at rest, the 2%-heavy vehicle accelerates downwards (+w).
//! let a = model.acceleration(&ModelInput::submerged(Vector6::zeros(), Vector6::zeros()));
//! assert!(a[2] > 0.0);
//! ```

pub mod actuator;
pub mod mss;
pub mod pilot_law;
pub mod thrusters;
pub mod vehicle_model;
pub mod vehicle_parameters;

pub use actuator::Actuator;
pub use mss::{gvect, hmtrx, m2c, rigid_body_mass_matrix, rzyx, smtrx, tzyx};
pub use pilot_law::{
    DEPTH_HOLD_RADPS, DEPTH_LOCK_RATE_MPS, HeaveMode, PilotLaw, PilotObservation, PilotParameters,
    Sticks, YawMode, surface_fade,
};
pub use thrusters::{PerThruster, THRUSTER_COUNT, ThrusterAllocation};
pub use vehicle_model::{FLAT_DOFS, ModelInput, VehicleModel};
pub use vehicle_parameters::{
    AIR_DENSITY_KGPM3, GRAVITY_MPS2, ParameterError, SEAWATER_DENSITY_KGPM3, VehicleParameters,
};
