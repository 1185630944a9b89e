//! The first-order thruster model (paper section 2.2, `RovActuatorModel`).

use nalgebra::Vector6;

use crate::vehicle_parameters::VehicleParameters;

/// Low-pass filters the commanded wrench τ_c to the applied wrench τ with
/// time constant T_a, after saturating each axis:
/// `τ̇ = (sat(τ_c) − τ) / T_a`.
///
/// The update is the exact discretisation `τ += (1 − e^(−dt/T_a)) (sat(τ_c) − τ)`,
/// stable for any step (anchors file), so the applied thrust reaches 63% of a
/// step after exactly T_a whatever the fixed step is.
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator {
    tau: Vector6<f64>,
    time_constant_s: f64,
    max_positive: Vector6<f64>,
    max_negative: Vector6<f64>,
}

impl Actuator {
    /// An actuator at rest with the vehicle's limits and time constant.
    pub fn new(vehicle: &VehicleParameters) -> Self {
        Self {
            tau: Vector6::zeros(),
            time_constant_s: vehicle.actuator_time_constant_s,
            max_positive: vehicle.thrust_max_positive,
            max_negative: vehicle.thrust_max_negative,
        }
    }

    /// The applied wrench τ.
    pub fn applied(&self) -> Vector6<f64> {
        self.tau
    }

    /// `sat(τ_c)`: each axis clamped to its positive and negative limit.
    pub fn saturate(&self, tau_c: &Vector6<f64>) -> Vector6<f64> {
        Vector6::from_fn(|i, _| tau_c[i].clamp(-self.max_negative[i], self.max_positive[i]))
    }

    /// Advances the applied wrench by `dt_s` towards `sat(τ_c)`.
    pub fn step(&mut self, tau_c: &Vector6<f64>, dt_s: f64) -> Vector6<f64> {
        let alpha = 1.0 - (-dt_s / self.time_constant_s).exp();
        let target = self.saturate(tau_c);
        self.tau += (target - self.tau) * alpha;
        self.tau
    }
}
