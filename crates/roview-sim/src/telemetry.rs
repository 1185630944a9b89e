//! The per-step record of the vehicle: what the HUD shows and
//! `telemetry.csv` stores.

use roview_tether::TetherState;
use serde::Serialize;

/// One fixed step's telemetry. Field order is the CSV column order.
///
/// Positions are world frame (y up, sea level 0); body velocities are
/// Fossen's body frame (u forward, v starboard, w down; r > 0 turning to
/// starboard); depth is positive down from the local wave surface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Telemetry {
    /// Simulation time at the end of the step, s.
    pub t_s: f64,
    /// World x (east), m.
    pub x_m: f64,
    /// World y (up), m.
    pub y_m: f64,
    /// World z (south), m.
    pub z_m: f64,
    /// Depth of the vehicle origin below the local wave surface, m.
    pub depth_m: f64,
    /// Height of the frame's bottom above the first collider straight
    /// below (the seabed), m; empty when nothing is within 200 m.
    pub altitude_m: Option<f64>,
    /// Compass heading, degrees [0, 360).
    pub heading_deg: f64,
    /// Roll, degrees.
    pub roll_deg: f64,
    /// Pitch, degrees.
    pub pitch_deg: f64,
    /// Surge velocity, m/s.
    pub u_mps: f64,
    /// Sway velocity, m/s.
    pub v_mps: f64,
    /// Heave velocity (down +), m/s.
    pub w_mps: f64,
    /// Roll rate, °/s.
    pub p_dps: f64,
    /// Pitch rate, °/s.
    pub q_dps: f64,
    /// Yaw rate, °/s.
    pub r_dps: f64,
    /// Applied surge thrust, N.
    pub tau_x_n: f64,
    /// Applied sway thrust, N.
    pub tau_y_n: f64,
    /// Applied heave thrust (down +), N.
    pub tau_z_n: f64,
    /// Applied yaw moment, N·m.
    pub tau_n_nm: f64,
    /// Submerged fraction of the frame, 0..1.
    pub submerged_fraction: f64,
    /// Tether paid out, m (empty without a tether).
    pub tether_deployed_m: Option<f64>,
    /// Length needed along the taut route to reach the vehicle, m.
    pub tether_required_m: Option<f64>,
    /// Tension at the vehicle over the rated tension, 0..1.
    pub tether_strain: Option<f64>,
    /// `slack`, `reach_limit` or `snagged` (empty without a tether).
    pub tether_state: Option<TetherState>,
    /// The pilot camera's tilt, degrees, + up.
    pub camera_tilt_deg: f64,
    /// The lamps lit this step (the command's, unless they have failed).
    pub lamps_on: bool,
    /// Thrust delivered by thruster 1 (front right, horizontal), N; the
    /// numbering is ArduSub's (`roview_marine::thrusters`).
    pub thrust_1_n: f64,
    /// Thruster 2 (front left, horizontal), N.
    pub thrust_2_n: f64,
    /// Thruster 3 (rear right, horizontal), N.
    pub thrust_3_n: f64,
    /// Thruster 4 (rear left, horizontal), N.
    pub thrust_4_n: f64,
    /// Thruster 5 (front right, vertical; + up), N.
    pub thrust_5_n: f64,
    /// Thruster 6 (front left, vertical), N.
    pub thrust_6_n: f64,
    /// Thruster 7 (rear right, vertical), N.
    pub thrust_7_n: f64,
    /// Thruster 8 (rear left, vertical), N.
    pub thrust_8_n: f64,
}

impl Telemetry {
    /// The CSV header, in column order.
    pub const COLUMNS: [&'static str; 34] = [
        "t_s",
        "x_m",
        "y_m",
        "z_m",
        "depth_m",
        "altitude_m",
        "heading_deg",
        "roll_deg",
        "pitch_deg",
        "u_mps",
        "v_mps",
        "w_mps",
        "p_dps",
        "q_dps",
        "r_dps",
        "tau_x_n",
        "tau_y_n",
        "tau_z_n",
        "tau_n_nm",
        "submerged_fraction",
        "tether_deployed_m",
        "tether_required_m",
        "tether_strain",
        "tether_state",
        "camera_tilt_deg",
        "lamps_on",
        "thrust_1_n",
        "thrust_2_n",
        "thrust_3_n",
        "thrust_4_n",
        "thrust_5_n",
        "thrust_6_n",
        "thrust_7_n",
        "thrust_8_n",
    ];
}
