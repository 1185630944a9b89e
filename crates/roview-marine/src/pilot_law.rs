//! The pilot control law (paper section 2.3): sticks to a thruster command.

use nalgebra::Vector6;
use serde::{Deserialize, Serialize};

use crate::vehicle_parameters::VehicleParameters;

/// Stick deflections in −1..1 of the dual-stick mapping: left stick surge
/// (forward +) and yaw (+ turns to starboard), right stick heave (+ up) and
/// sway (+ to starboard).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sticks {
    /// Left stick forward/back: surge.
    pub surge: f64,
    /// Right stick left/right: sway, + to starboard.
    pub sway: f64,
    /// Right stick up/down: heave, + up.
    pub heave: f64,
    /// Left stick left/right: yaw, + to starboard.
    pub yaw: f64,
}

impl Sticks {
    /// The four deflections in pilot order (surge, sway, heave, yaw).
    pub fn to_array(&self) -> [f64; 4] {
        [self.surge, self.sway, self.heave, self.yaw]
    }
}

/// Tunables of the pilot law. Gains are per controlled axis in the order
/// (u, v, w, r).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PilotParameters {
    /// Design-speed envelope `[u_max, v_max, w_max, r_max]` in m/s and rad/s:
    /// 1.5, 1.125, 1.41 m/s and 30°/s (paper section 2.3).
    pub envelope: [f64; 4],
    /// Squared response `s·|s|` for fine control near centre (off by
    /// default; the game's settings turn it on).
    pub squared_response: bool,
    /// Stick low-pass time constant, s: 0.3 s (paper section 2.3), so a
    /// slammed stick ramps the command over about a second.
    pub stick_filter_time_constant_s: f64,
    /// Tracking gain at full stick, N/(m/s) and N·m/(rad/s): the effective
    /// mass over a 0.25 s tracking time, which with the 0.15 s thruster lag
    /// gives a damping ratio of about 0.65 (crisp, no visible overshoot).
    pub tracking_gain_full: [f64; 4],
    /// Tracking gain at neutral stick ("coast-brake"): 0 on the linear axes,
    /// so a released stick lets the vehicle coast on its drag; on yaw it is
    /// the idle damping that settles residual rotation (0.5 s to settle).
    pub tracking_gain_coast: [f64; 4],
    /// Depth of the vehicle's top below the surface over which upward heave
    /// authority fades to zero, m: 1.0 m, about four hull heights.
    pub surface_fade_depth_m: f64,
    /// The final velocity clamp as a multiple of the envelope: 1.25, above
    /// anything the pilot can command, so it only catches runaway states.
    pub velocity_clamp_factor: f64,
}

impl PilotParameters {
    /// The paper's defaults, with gains scaled to the vehicle's effective
    /// mass so that every profile handles alike.
    pub fn for_vehicle(vehicle: &VehicleParameters) -> Self {
        const TRACKING_TIME_S: f64 = 0.25;
        const IDLE_YAW_SETTLE_S: f64 = 0.5;
        let m = vehicle.effective_mass();
        let m4 = [m[0], m[1], m[2], m[5]];
        Self {
            envelope: [1.5, 1.125, 1.41, 30f64.to_radians()],
            squared_response: false,
            stick_filter_time_constant_s: 0.3,
            tracking_gain_full: m4.map(|mi| mi / TRACKING_TIME_S),
            tracking_gain_coast: [0.0, 0.0, 0.0, m4[3] / IDLE_YAW_SETTLE_S],
            surface_fade_depth_m: 1.0,
            velocity_clamp_factor: 1.25,
        }
    }
}

/// What the law reads of the vehicle each step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PilotObservation {
    /// Body velocity relative to the water, ν_r.
    pub nu_r: Vector6<f64>,
    /// Depth of the vehicle's top below the local (wave) surface, m.
    pub top_depth_m: f64,
    /// The model's Coriolis–centripetal force `C(ν)ν` at this state
    /// ([`VehicleModel::coriolis_force`](crate::VehicleModel::coriolis_force)).
    pub coriolis_n: Vector6<f64>,
}

/// The stateful control law: stick filter plus velocity tracking with drag
/// and Coriolis feed-forward, e.g. for surge
/// `τ_u = k(|s|) (u_c − u) + d(u_c) u_c + [C(ν)ν]_u`.
#[derive(Clone, Debug, PartialEq)]
pub struct PilotLaw {
    parameters: PilotParameters,
    filtered: [f64; 4],
}

impl PilotLaw {
    /// A law with neutral sticks.
    pub fn new(parameters: PilotParameters) -> Self {
        Self {
            parameters,
            filtered: [0.0; 4],
        }
    }

    /// The parameters in use.
    pub fn parameters(&self) -> &PilotParameters {
        &self.parameters
    }

    /// The filtered, shaped stick values (surge, sway, heave, yaw).
    pub fn filtered_sticks(&self) -> [f64; 4] {
        self.filtered
    }

    /// Commanded body velocity `[u_c, v_c, w_c, r_c]` (Fossen signs: w > 0
    /// down, r > 0 to starboard) from the filtered sticks.
    pub fn commanded_velocity(&self) -> [f64; 4] {
        let e = &self.parameters.envelope;
        let s = &self.filtered;
        [s[0] * e[0], s[1] * e[1], -s[2] * e[2], s[3] * e[3]]
    }

    /// Advances the filter by `dt_s` and returns the commanded wrench τ_c
    /// (before the actuator's saturation and lag).
    pub fn step(
        &mut self,
        sticks: &Sticks,
        observation: &PilotObservation,
        vehicle: &VehicleParameters,
        dt_s: f64,
    ) -> Vector6<f64> {
        let p = &self.parameters;
        let raw = sticks.to_array().map(|s| {
            let s = s.clamp(-1.0, 1.0);
            if p.squared_response { s * s.abs() } else { s }
        });
        let alpha = 1.0 - (-dt_s / p.stick_filter_time_constant_s).exp();
        for (f, r) in self.filtered.iter_mut().zip(raw) {
            *f += alpha * (r - *f);
        }
        let command = self.commanded_velocity();
        let p = &self.parameters;
        let axes = [0usize, 1, 2, 5];
        let mut tau_c = Vector6::zeros();
        for k in 0..4 {
            let axis = axes[k];
            // The gain blends on the raw stick: a released stick drops to the
            // coast gain at once, so the thrusters never brake the vehicle
            // against the decaying filtered command.
            let blend = raw[k].abs();
            let gain = p.tracking_gain_coast[k]
                + (p.tracking_gain_full[k] - p.tracking_gain_coast[k]) * blend;
            // Drag feed-forward makes steady tracking exact (paper 2.3);
            // Coriolis feed-forward cancels the Munk moment (Y_v̇ − X_u̇) u v
            // that otherwise turns a surging open frame broadside within a
            // fraction of a second (e-folding 0.2 s at 1.5 m/s for the
            // Wu 2018 figures). It does no work, so it never brakes.
            let feed_forward = vehicle.drag(axis, command[k]) + observation.coriolis_n[axis];
            tau_c[axis] = gain * (command[k] - observation.nu_r[axis]) + feed_forward;
        }
        // Upward heave (negative Z) fades as the top nears the surface.
        if tau_c[2] < 0.0 {
            tau_c[2] *= surface_fade(observation.top_depth_m, p.surface_fade_depth_m);
        }
        tau_c
    }

    /// The final safety clamp on the velocity through the water: each
    /// controlled axis limited to `velocity_clamp_factor` × its envelope.
    /// Returns the clamped relative velocity.
    pub fn clamp_velocity(&self, nu_r: &Vector6<f64>) -> Vector6<f64> {
        let p = &self.parameters;
        let mut out = *nu_r;
        for (k, axis) in [0usize, 1, 2, 5].into_iter().enumerate() {
            let limit = p.envelope[k] * p.velocity_clamp_factor;
            out[axis] = out[axis].clamp(-limit, limit);
        }
        out
    }
}

/// Upward-authority factor in [0, 1]: a smoothstep from 0 at the surface to
/// 1 at `fade_depth_m` below it, so authority fades without a kink.
pub fn surface_fade(top_depth_m: f64, fade_depth_m: f64) -> f64 {
    if fade_depth_m <= 0.0 {
        return if top_depth_m > 0.0 { 1.0 } else { 0.0 };
    }
    let x = (top_depth_m / fade_depth_m).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}
