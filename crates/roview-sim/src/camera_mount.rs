//! The pilot camera's tilt mount: a servo that pitches the camera inside
//! the hull while the vehicle itself stays level (roll and pitch are held
//! flat, paper section 2.1), so the pilot can look up at a keel fitting or
//! a name board above the waterline, and down at the seabed.

/// Tunables of the tilt mount.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraMountParameters {
    /// Travel either side of level, rad: ±45°, ArduSub's default mount
    /// limits (`MNT_ANGMIN_TIL`/`MNT_ANGMAX_TIL` = ∓4500 cdeg) for the
    /// BlueROV2's camera.
    pub tilt_limit_rad: f64,
    /// Slew rate, rad/s: 60°/s, a hobby servo's no-load 0.1 s/60° slowed
    /// by the tilt linkage; fast enough that a held button feels direct.
    pub slew_rad_s: f64,
}

impl Default for CameraMountParameters {
    fn default() -> Self {
        Self {
            tilt_limit_rad: 45f64.to_radians(),
            slew_rad_s: 60f64.to_radians(),
        }
    }
}

/// The mount's state: the tilt now, + up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraMount {
    parameters: CameraMountParameters,
    tilt_rad: f64,
}

impl CameraMount {
    /// A level camera.
    pub fn new(parameters: CameraMountParameters) -> Self {
        Self {
            parameters,
            tilt_rad: 0.0,
        }
    }

    /// The tilt now, rad, + up.
    pub fn tilt_rad(&self) -> f64 {
        self.tilt_rad
    }

    /// Slews toward `setpoint_rad` (clamped to the travel; a non-finite
    /// setpoint holds) for one step.
    pub fn step(&mut self, setpoint_rad: f64, dt_s: f64) {
        if !setpoint_rad.is_finite() {
            return;
        }
        let limit = self.parameters.tilt_limit_rad;
        let target = setpoint_rad.clamp(-limit, limit);
        let max_move = self.parameters.slew_rad_s * dt_s;
        self.tilt_rad += (target - self.tilt_rad).clamp(-max_move, max_move);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slews_at_its_rate_and_stops_at_the_limit() {
        let p = CameraMountParameters::default();
        let mut mount = CameraMount::new(p);
        let dt = 1.0 / 240.0;
        // Half a second at 60°/s: 30°.
        for _ in 0..120 {
            mount.step(90f64.to_radians(), dt);
        }
        assert!((mount.tilt_rad().to_degrees() - 30.0).abs() < 0.01);
        for _ in 0..240 {
            mount.step(90f64.to_radians(), dt);
        }
        assert!((mount.tilt_rad() - p.tilt_limit_rad).abs() < 1e-12);
        mount.step(f64::NAN, dt);
        assert!((mount.tilt_rad() - p.tilt_limit_rad).abs() < 1e-12);
        for _ in 0..240 {
            mount.step(-10f64.to_radians(), dt);
        }
        assert!((mount.tilt_rad().to_degrees() + 10.0).abs() < 1e-9);
    }
}
