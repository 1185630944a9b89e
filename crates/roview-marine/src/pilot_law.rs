//! The pilot control law (paper section 2.3): sticks to a thruster command,
//! and at neutral sticks the autopilot's holds: heading hold on the compass
//! ([`YawMode`]) and depth hold on the pressure sensor ([`HeaveMode`]),
//! each locking what the vehicle settled at when its stick was released.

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

/// How the yaw axis behaves with the yaw stick at neutral.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum YawMode {
    /// The heading the vehicle settles on when the stick is released is
    /// held against current and the Munk moment, as the heading hold of
    /// real inspection ROVs' autopilots does (the default).
    #[default]
    HeadingHold,
    /// Only the rate loop: a released stick damps the rotation, and the
    /// heading then wanders with what pushes it.
    RateOnly,
}

/// How the heave axis behaves with the heave stick at neutral.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeaveMode {
    /// No thrust: the vehicle coasts and settles on its trim (the paper's
    /// reference vehicle is 2% heavy, so it sinks gently), the paper's
    /// law and the default.
    #[default]
    Manual,
    /// The depth the vehicle stops at when the stick is released is held
    /// against its trim and the water, as the depth hold of inspection
    /// ROVs' autopilots does (ArduSub's Depth Hold, the mode most of their
    /// pilots fly in), on the pressure sensor's depth.
    DepthHold,
}

/// Depth hold's loop: three poles at this rate, rad/s, `(s + ω)³` on the
/// heave axis's effective mass: 1.5 rad/s, half the heading hold's rate
/// with the heave thrusters' 0.15 s lag well outside it.
pub const DEPTH_HOLD_RADPS: f64 = 1.5;

/// Heave rate below which a released stick's climb or descent counts as
/// stopped and depth hold locks the depth there, m/s: 0.1 (the
/// reference vehicle sinks at 0.2 m/s on its trim, so the hold brakes
/// that first).
pub const DEPTH_LOCK_RATE_MPS: f64 = 0.1;

/// The most steady heave thrust depth hold's integral may ask for, N:
/// a vehicle held against the seabed or under a hull does not wind it up.
const DEPTH_INTEGRAL_LIMIT_N: f64 = 20.0;

/// How far a translational stick may move from where it was while heading
/// hold's integral built before the integral starts again: a quarter of
/// full stick. Much of the steady yaw moment the integral takes out comes
/// with the thrust the pilot asks for (the thrusters' asymmetry when one
/// is lost; a frame driven into a quay wall at an angle, which the
/// contact turns square to it): kept when the stick lets go, it would
/// swing the vehicle past its heading by tens of degrees. A current's
/// moment, which the stick does not set, builds again within a second or
/// two (the hold's three poles at 2 rad/s).
const HEADING_INTEGRAL_STICK_SPAN: f64 = 0.25;

/// Heading error within which a swing back ([`SwingBack`]) is over and
/// heading hold's integral integrates again, rad: 5°.
const HEADING_INTEGRATION_BAND_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// Heading hold's swing back after its integral restarted far off the
/// heading (a vehicle let go off a wall it was driven into at an angle).
/// Conditional integration (Åström & Hägglund, *Advanced PID Control*,
/// 2006, §3.5): while the hold turns the vehicle back at the pace the yaw
/// rate's limit allows, an integral built on the way only carries it past
/// the heading; so it waits until the heading is within
/// [`HEADING_INTEGRATION_BAND_RAD`], or the turn has stopped short of it
/// (a steady moment the proportional term alone cannot match: the
/// integral is then what brings it home), or a second passes without the
/// vehicle starting to turn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum SwingBack {
    /// Not turning yet, for this long, s.
    Waiting { for_s: f64 },
    /// Turning back.
    Turning,
}

impl SwingBack {
    /// The state after a step with heading error `error_rad`; `None`
    /// when the swing is over and the integral integrates again.
    fn next(self, error_rad: f64, turning: bool, dt_s: f64) -> Option<Self> {
        if error_rad.abs() < HEADING_INTEGRATION_BAND_RAD {
            return None;
        }
        match (self, turning) {
            (_, true) => Some(Self::Turning),
            (Self::Turning, false) => None,
            (Self::Waiting { for_s }, false) => {
                let for_s = for_s + dt_s;
                (for_s < 1.0).then_some(Self::Waiting { for_s })
            }
        }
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
    /// the idle damping that settles residual rotation (a 0.11 s time
    /// constant: the D of the yaw loop below).
    pub tracking_gain_coast: [f64; 4],
    /// Depth of the vehicle's top below the surface over which upward heave
    /// authority fades to zero, m: 1.0 m, about four hull heights.
    pub surface_fade_depth_m: f64,
    /// The final velocity clamp as a multiple of the envelope: 1.25, above
    /// anything the pilot can command, so it only catches runaway states.
    pub velocity_clamp_factor: f64,
    /// Heading hold's gains `[K_ψ, K_i]`, N·m/rad and N·m/(rad·s): a PI on
    /// the heading error beside the rate damping (the D term), together
    /// `I (s + ω)³` with ω = 3 rad/s; the integral takes out what the
    /// current and the Munk moment push steadily.
    pub heading_hold_gains: [f64; 2],
    /// Yaw rate below which a released stick's rotation counts as stopped
    /// and heading hold locks the heading, rad/s: 2°/s.
    pub heading_lock_rate_radps: f64,
}

impl PilotParameters {
    /// The paper's defaults, with gains scaled to the vehicle's effective
    /// mass so that every profile handles alike.
    pub fn for_vehicle(vehicle: &VehicleParameters) -> Self {
        const TRACKING_TIME_S: f64 = 0.25;
        // The yaw loop at neutral stick: the rate damping (D) and heading
        // hold's PI place three poles at ω = 3 rad/s, (s + ω)³, inside the
        // 0.15 s thrusters' bandwidth (a stiffer loop rings against them).
        const YAW_LOOP_RADPS: f64 = 4.0;
        const HOLD_RADPS: f64 = 2.0;
        let m = vehicle.effective_mass();
        let m4 = [m[0], m[1], m[2], m[5]];
        let w = YAW_LOOP_RADPS;
        let h = HOLD_RADPS;
        Self {
            envelope: [1.5, 1.125, 1.41, 30f64.to_radians()],
            squared_response: false,
            stick_filter_time_constant_s: 0.3,
            tracking_gain_full: m4.map(|mi| mi / TRACKING_TIME_S),
            tracking_gain_coast: [0.0, 0.0, 0.0, 3.0 * w * m4[3]],
            surface_fade_depth_m: 1.0,
            velocity_clamp_factor: 1.25,
            heading_hold_gains: [3.0 * h * h * m4[3], h * h * h * m4[3]],
            heading_lock_rate_radps: 2f64.to_radians(),
        }
    }
}

impl PilotParameters {
    /// The steady surge speed at full forward stick when the thrusters
    /// deliver `share` of what the law asks: where the drag takes
    /// `share · (k (u_c − u) + d(u_c) u_c)` (the law's surge term; 1.0
    /// gives the envelope's u_c exactly), m/s.
    pub fn steady_full_surge_mps(&self, vehicle: &VehicleParameters, share: f64) -> f64 {
        let (k, u_c) = (self.tracking_gain_full[0], self.envelope[0]);
        let asked = |u: f64| k * (u_c - u) + vehicle.drag(0, u_c);
        let (mut lo, mut hi) = (0.0, 2.0 * u_c);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if vehicle.drag(0, mid) < share * asked(mid) {
                lo = mid
            } else {
                hi = mid
            }
        }
        0.5 * (lo + hi)
    }
}

/// What the law reads of the vehicle each step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PilotObservation {
    /// Body velocity relative to the water, ν_r (its yaw rate is the
    /// gyro's: the rate over ground).
    pub nu_r: Vector6<f64>,
    /// Depth of the vehicle's top below the local (wave) surface, m.
    pub top_depth_m: f64,
    /// Heading ψ, rad (the compass).
    pub heading_rad: f64,
    /// The pressure sensor's depth of the vehicle below mean sea level,
    /// m (what depth hold holds).
    pub depth_m: f64,
}

/// The stateful control law: stick filter plus velocity tracking with drag
/// feed-forward on the axes the pilot deflects, e.g. for surge
/// `τ_u = k(|s|) (u_c − u) + d(u_c) u_c`, nothing on an axis at neutral
/// (the vehicle coasts and skids on its own hydrodynamics there), and on
/// yaw at neutral either rate damping or heading hold ([`YawMode`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PilotLaw {
    parameters: PilotParameters,
    filtered: [f64; 4],
    held_heading_rad: Option<f64>,
    heading_integral: f64,
    /// The surge, sway and heave sticks while the integral built.
    integral_sticks: [f64; 3],
    /// Set while the hold swings the vehicle back after its integral
    /// restarted: the integral waits.
    swing_back: Option<SwingBack>,
    held_depth_m: Option<f64>,
    depth_integral: f64,
}

impl PilotLaw {
    /// A law with neutral sticks.
    pub fn new(parameters: PilotParameters) -> Self {
        Self {
            parameters,
            filtered: [0.0; 4],
            held_heading_rad: None,
            heading_integral: 0.0,
            integral_sticks: [0.0; 3],
            swing_back: None,
            held_depth_m: None,
            depth_integral: 0.0,
        }
    }

    /// The depth depth hold is holding, m, if it holds one.
    pub fn held_depth_m(&self) -> Option<f64> {
        self.held_depth_m
    }

    /// The heading heading hold is holding, rad, if it holds one.
    pub fn held_heading_rad(&self) -> Option<f64> {
        self.held_heading_rad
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
        (yaw_mode, heave_mode): (YawMode, HeaveMode),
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
            if raw[k] == 0.0 && axis != 5 {
                // A released linear axis: no thrust at all, so the vehicle
                // coasts, skids and sinks on its own hydrodynamics.
                continue;
            }
            if raw[k] == 0.0 {
                // A released yaw stick: the rotation follows the stick
                // filter's decay down to rest (idle damping on the rate
                // error, drag feed-forward of what is left of the command),
                // which stops a full-rate turn in about a second without
                // the overshoot a step to zero rings up against the
                // thrusters' lag; heading hold then locks.
                tau_c[axis] = p.tracking_gain_coast[k] * (command[k] - observation.nu_r[axis])
                    + vehicle.drag(axis, command[k]);
                continue;
            }
            // The gain blends on the raw stick: a released stick drops to the
            // coast gain at once, so the thrusters never brake the vehicle
            // against the decaying filtered command. Drag feed-forward makes
            // steady tracking exact (paper 2.3) for what the stick asks.
            let blend = raw[k].abs();
            let gain = p.tracking_gain_coast[k]
                + (p.tracking_gain_full[k] - p.tracking_gain_coast[k]) * blend;
            tau_c[axis] =
                gain * (command[k] - observation.nu_r[axis]) + vehicle.drag(axis, command[k]);
        }
        let fade_depth_m = p.surface_fade_depth_m;
        tau_c[5] += self.hold_heading(raw, yaw_mode, observation, dt_s);
        tau_c[2] += self.hold_depth(raw[2], heave_mode, observation, vehicle, dt_s);
        // Upward heave (negative Z) fades as the top nears the surface.
        if tau_c[2] < 0.0 {
            tau_c[2] *= surface_fade(observation.top_depth_m, fade_depth_m);
        }
        tau_c
    }

    /// Heading hold's moment beside the rate damping: none while the pilot
    /// yaws or in [`YawMode::RateOnly`]; once a released stick's rotation
    /// has stopped, a PI on the error to the heading it stopped at, whose
    /// integral starts again when the translational sticks move (see
    /// [`HEADING_INTEGRAL_STICK_SPAN`]).
    fn hold_heading(
        &mut self,
        raw: [f64; 4],
        yaw_mode: YawMode,
        observation: &PilotObservation,
        dt_s: f64,
    ) -> f64 {
        let p = &self.parameters;
        let translation = [raw[0], raw[1], raw[2]];
        if (0..3)
            .any(|k| (translation[k] - self.integral_sticks[k]).abs() > HEADING_INTEGRAL_STICK_SPAN)
        {
            self.heading_integral = 0.0;
            self.integral_sticks = translation;
            self.swing_back = Some(SwingBack::Waiting { for_s: 0.0 });
        }
        if raw[3] != 0.0 || yaw_mode == YawMode::RateOnly {
            self.held_heading_rad = None;
            self.heading_integral = 0.0;
            self.swing_back = None;
            return 0.0;
        }
        let psi = observation.heading_rad;
        let settled = observation.nu_r[5].abs() < p.heading_lock_rate_radps
            && (self.filtered[3] * p.envelope[3]).abs() < p.heading_lock_rate_radps;
        let held = match self.held_heading_rad {
            Some(h) => h,
            None if settled => {
                self.held_heading_rad = Some(psi);
                psi
            }
            None => return 0.0,
        };
        let error = wrap_pi(held - psi);
        // The integral is bounded by the yaw thrust it may ask for, so a
        // vehicle held against structure does not wind it up.
        let [k_psi, k_i] = p.heading_hold_gains;
        let limit = 20.0 / k_i.max(1e-9);
        let turning = observation.nu_r[5].abs() >= p.heading_lock_rate_radps;
        self.swing_back = self.swing_back.and_then(|s| s.next(error, turning, dt_s));
        if self.swing_back.is_none() {
            self.heading_integral = (self.heading_integral + error * dt_s).clamp(-limit, limit);
        }
        k_psi * error + k_i * self.heading_integral
    }

    /// Depth hold's heave force (Fossen Z, + down): none while the pilot
    /// heaves or in [`HeaveMode::Manual`]; with the stick released, the
    /// rate damped and the trim taken out until the climb or descent has
    /// stopped, then a PID on the error to the depth it stopped at. The
    /// gains place `(s + ω)³` on the axis's effective mass (ω =
    /// [`DEPTH_HOLD_RADPS`]); the trim, B − W, is fed forward, and the
    /// integral takes out what the trim's error and the water push.
    fn hold_depth(
        &mut self,
        heave_stick: f64,
        heave_mode: HeaveMode,
        observation: &PilotObservation,
        vehicle: &VehicleParameters,
        dt_s: f64,
    ) -> f64 {
        if heave_stick != 0.0 || heave_mode == HeaveMode::Manual {
            self.held_depth_m = None;
            self.depth_integral = 0.0;
            return 0.0;
        }
        let w = observation.nu_r[2];
        let m = vehicle.effective_mass()[2];
        let omega = DEPTH_HOLD_RADPS;
        let (k_p, k_i, k_d) = (3.0 * omega * omega * m, omega.powi(3) * m, 3.0 * omega * m);
        let trim = vehicle.buoyancy_n - vehicle.weight_n;
        let held = match self.held_depth_m {
            Some(d) => d,
            None if w.abs() < DEPTH_LOCK_RATE_MPS => {
                self.held_depth_m = Some(observation.depth_m);
                observation.depth_m
            }
            None => return trim - k_d * w,
        };
        let error = held - observation.depth_m;
        let limit = DEPTH_INTEGRAL_LIMIT_N / k_i;
        self.depth_integral = (self.depth_integral + error * dt_s).clamp(-limit, limit);
        trim + k_p * error + k_i * self.depth_integral - k_d * w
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

/// An angle wrapped into (−π, π], rad.
fn wrap_pi(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let w = a.rem_euclid(tau);
    if w > std::f64::consts::PI { w - tau } else { w }
}
