//! Everything a [`Sim`](crate::Sim) is built from.

use glam::DVec3;
use roview_marine::{PilotParameters, VehicleParameters};
use roview_ocean::{Ocean, SeaPreset};
use roview_tether::TetherParameters;
use roview_vessel::VesselDescription;
use serde::{Deserialize, Serialize};

use crate::obstacle::ObstacleSpec;

/// The fixed step the paper's physics runs at by default, Hz: 240 Hz keeps
/// the 0.15 s thruster lag and contact resolution smooth at a cost of
/// well under a millisecond of CPU per simulated second.
pub const DEFAULT_STEP_HZ: f64 = 240.0;

/// Half-extent of the default seabed, m: at least 500 m from the origin
/// every way (issue 2), with margin.
pub const SEABED_HALF_EXTENT_M: f64 = 600.0;

/// The built world: vehicle, pilot, sea, scene and start pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    /// The vehicle.
    pub vehicle: VehicleParameters,
    /// The pilot law's tunables.
    pub pilot: PilotParameters,
    /// Sea state and current.
    pub ocean: Ocean,
    /// Depth of the flat seabed below sea level, m.
    pub seabed_depth_m: f64,
    /// Start position of the vehicle origin, world frame, m.
    pub start_position_m: DVec3,
    /// Start heading, compass radians.
    pub start_heading_rad: f64,
    /// Fixed step rate, Hz.
    pub step_hz: f64,
    /// The umbilical, if the vehicle is tethered.
    pub tether: Option<TetherConfig>,
    /// Structure in the water besides the seabed.
    pub obstacles: Vec<ObstacleSpec>,
    /// The vessel moored in the harbour; `None` is open water over a flat
    /// seabed.
    pub vessel: Option<VesselDescription>,
}

/// The umbilical and where it is made fast topside.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TetherConfig {
    /// Cable, reel and solver.
    pub parameters: TetherParameters,
    /// The topside anchor (the reel), world frame, m.
    pub anchor_m: DVec3,
}

impl SimConfig {
    /// The default vehicle 5 m deep in still water over a 20 m seabed.
    pub fn open_water(vehicle: VehicleParameters) -> Self {
        Self {
            pilot: PilotParameters::for_vehicle(&vehicle),
            vehicle,
            ocean: Ocean::new(SeaPreset::Still),
            seabed_depth_m: 20.0,
            start_position_m: DVec3::new(0.0, -5.0, 0.0),
            start_heading_rad: 0.0,
            step_hz: DEFAULT_STEP_HZ,
            tether: None,
            obstacles: Vec::new(),
            vessel: None,
        }
    }

    /// The fixed step, s.
    pub fn dt_s(&self) -> f64 {
        1.0 / self.step_hz
    }
}
