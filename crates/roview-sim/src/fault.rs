//! Faults an instructor injects or a scenario scripts: what each one is
//! ([`Fault`], as `[[fault]]` and `POST /control/fault` spell it) and the
//! state they leave the vehicle in ([`FaultState`]), carried in every
//! [`Command`](crate::Command) so a log replays the lesson step for step.
//!
//! Each fault acts through what it belongs to: a thruster's health in
//! the thrust allocation, a current step in the water the vehicle and
//! the cable move through, a failed lamp on the lamps, a drifting compass
//! in the heading the autopilot holds and the pilot reads, a drifting
//! depth sensor in its reading, a jammed reel on the reel; the camera's
//! dome and the video link in the pictures. The trainee sees symptoms.

use serde::{Deserialize, Serialize};

use roview_marine::{PerThruster, THRUSTER_COUNT};
use roview_ocean::frames::KNOT_MPS;

/// A sensor that can drift.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriftingSensor {
    /// The depth sensor (its `rate` in m per minute, + reading deeper).
    Depth,
    /// The compass (its `rate` in degrees per minute, + clockwise).
    Compass,
}

/// One fault and its parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Fault {
    /// Thruster `thruster` (1..=8) delivers nothing.
    ThrusterLost {
        /// Which, 1..=8 (ArduSub's numbering, see `roview_marine::thrusters`).
        thruster: u8,
    },
    /// Thruster `thruster` delivers `factor` (0..=1) of what it is asked.
    ThrusterEfficiency {
        /// Which, 1..=8.
        thruster: u8,
        /// Share of its thrust, 0..=1.
        factor: f64,
    },
    /// A current of `current_kn` toward `current_toward_deg` on top of the
    /// scenario's, for `duration_s`.
    CurrentStep {
        /// Speed at the surface, knots, 0..=5.
        current_kn: f64,
        /// Compass direction it flows toward, degrees.
        current_toward_deg: f64,
        /// How long, s, over 0 and at most an hour.
        duration_s: f64,
    },
    /// The lamps go dark whatever the pilot switches.
    LampFailed {},
    /// The camera dome fogs (condensation) or is fouled: `amount` 0..=1 of
    /// a veil and blur over the pilot's picture.
    CameraFogged {
        /// How much, 0..=1.
        amount: f64,
    },
    /// The video link drops out for `duration_s`.
    VideoDropout {
        /// How long, s, over 0 and at most 10 minutes.
        duration_s: f64,
    },
    /// A sensor's reading drifts at `rate` per minute.
    SensorDrift {
        /// Which.
        sensor: DriftingSensor,
        /// Its drift per minute (m or degrees), at most 10 either way.
        rate: f64,
    },
    /// The reel neither pays out nor hauls in.
    ReelJammed {},
}

/// Which fault, without its parameters: what `POST /control/clear` and
/// the event list name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// [`Fault::ThrusterLost`].
    ThrusterLost,
    /// [`Fault::ThrusterEfficiency`].
    ThrusterEfficiency,
    /// [`Fault::CurrentStep`].
    CurrentStep,
    /// [`Fault::LampFailed`].
    LampFailed,
    /// [`Fault::CameraFogged`].
    CameraFogged,
    /// [`Fault::VideoDropout`].
    VideoDropout,
    /// [`Fault::SensorDrift`].
    SensorDrift,
    /// [`Fault::ReelJammed`].
    ReelJammed,
}

impl Fault {
    /// Its kind.
    pub fn kind(&self) -> FaultKind {
        match self {
            Self::ThrusterLost { .. } => FaultKind::ThrusterLost,
            Self::ThrusterEfficiency { .. } => FaultKind::ThrusterEfficiency,
            Self::CurrentStep { .. } => FaultKind::CurrentStep,
            Self::LampFailed {} => FaultKind::LampFailed,
            Self::CameraFogged { .. } => FaultKind::CameraFogged,
            Self::VideoDropout { .. } => FaultKind::VideoDropout,
            Self::SensorDrift { .. } => FaultKind::SensorDrift,
            Self::ReelJammed {} => FaultKind::ReelJammed,
        }
    }

    /// Checks every parameter against its bound; the message names the
    /// field.
    pub fn validate(&self) -> Result<(), String> {
        let within = |name: &str, x: f64, lo: f64, hi: f64| {
            if x.is_finite() && (lo..=hi).contains(&x) {
                Ok(())
            } else {
                Err(format!("{name} must be in {lo}..={hi}, got {x}"))
            }
        };
        let thruster = |t: u8| {
            if (1..=THRUSTER_COUNT as u8).contains(&t) {
                Ok(())
            } else {
                Err(format!("thruster must be 1..={THRUSTER_COUNT}, got {t}"))
            }
        };
        let positive = |name: &str, x: f64, hi: f64| {
            if x.is_finite() && x > 0.0 && x <= hi {
                Ok(())
            } else {
                Err(format!("{name} must be over 0 and at most {hi}, got {x}"))
            }
        };
        match *self {
            Self::ThrusterLost { thruster: t } => thruster(t),
            Self::ThrusterEfficiency {
                thruster: t,
                factor,
            } => {
                thruster(t)?;
                within("factor", factor, 0.0, 1.0)
            }
            Self::CurrentStep {
                current_kn,
                current_toward_deg,
                duration_s,
            } => {
                within("current_kn", current_kn, 0.0, 5.0)?;
                within("current_toward_deg", current_toward_deg, -360.0, 360.0)?;
                positive("duration_s", duration_s, 3600.0)
            }
            Self::CameraFogged { amount } => within("amount", amount, 0.0, 1.0),
            Self::VideoDropout { duration_s } => positive("duration_s", duration_s, 600.0),
            Self::SensorDrift { rate, .. } => within("rate", rate, -10.0, 10.0),
            Self::LampFailed {} | Self::ReelJammed {} => Ok(()),
        }
    }

    /// A fault from a JSON object such as `{"kind":"thruster_lost",
    /// "thruster":3}`, checked; the error says what is wrong.
    pub fn from_json(body: &[u8]) -> Result<Self, String> {
        let fault: Fault = serde_json::from_slice(body).map_err(|e| e.to_string())?;
        fault.validate()?;
        Ok(fault)
    }
}

/// An extra current for a while: world velocity at the surface (its
/// profile the scenario current's), until a time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentGust {
    /// Speed at the surface, m/s.
    pub speed_mps: f64,
    /// Compass direction it flows toward, degrees.
    pub toward_deg: f64,
    /// Simulation time it ends, s.
    pub until_s: f64,
}

/// A reading drifting away from the truth since a time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drift {
    /// Drift per second (m or radians).
    pub rate_per_s: f64,
    /// Simulation time it began, s.
    pub since_s: f64,
}

impl Drift {
    /// The error it has built up at `t_s`.
    pub fn at(&self, t_s: f64) -> f64 {
        self.rate_per_s * (t_s - self.since_s).max(0.0)
    }
}

/// The vehicle's faults at a step; the default is a sound vehicle, and a
/// sound vehicle's commands carry none of it (old logs read the same).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FaultState {
    /// Each thruster's share of its thrust, 1 sound, 0 lost.
    #[serde(skip_serializing_if = "all_sound")]
    pub thruster_health: [f64; THRUSTER_COUNT],
    /// An extra current.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub current: Option<CurrentGust>,
    /// The lamps have failed.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub lamp_failed: bool,
    /// Fog or fouling on the camera dome, 0..1.
    #[serde(skip_serializing_if = "is_zero")]
    pub camera_fog: f64,
    /// The video link is down until this time, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub video_dropout_until_s: Option<f64>,
    /// The depth sensor's drift (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth_drift: Option<Drift>,
    /// The compass's drift (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub compass_drift: Option<Drift>,
    /// The reel is jammed.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub reel_jammed: bool,
}

fn all_sound(h: &[f64; THRUSTER_COUNT]) -> bool {
    h.iter().all(|&x| x == 1.0)
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl Default for FaultState {
    fn default() -> Self {
        Self {
            thruster_health: [1.0; THRUSTER_COUNT],
            current: None,
            lamp_failed: false,
            camera_fog: 0.0,
            video_dropout_until_s: None,
            depth_drift: None,
            compass_drift: None,
            reel_jammed: false,
        }
    }
}

impl FaultState {
    /// What the pressure sensor reads at `t_s`, m: the vehicle's depth
    /// below mean sea level plus the drift an instructor set (the HUD's
    /// depth, and the depth depth hold holds).
    pub fn sensed_depth_m(&self, true_depth_m: f64, t_s: f64) -> f64 {
        true_depth_m + self.depth_drift.map_or(0.0, |d| d.at(t_s))
    }

    /// The compass's error at `t_s`, rad (the drift an instructor set).
    pub fn compass_error_rad(&self, t_s: f64) -> f64 {
        self.compass_drift.map_or(0.0, |d| d.at(t_s))
    }
    /// No fault at all.
    pub fn is_sound(&self) -> bool {
        *self == Self::default()
    }

    /// Whether every thruster delivers in full.
    pub fn thrusters_sound(&self) -> bool {
        all_sound(&self.thruster_health)
    }

    /// The thrusters' health as the allocation takes it.
    pub fn health(&self) -> PerThruster {
        PerThruster::from_column_slice(&self.thruster_health)
    }

    /// The state after `fault` strikes at `t_s`.
    pub fn with(mut self, fault: &Fault, t_s: f64) -> Self {
        match *fault {
            Fault::ThrusterLost { thruster } => {
                self.thruster_health[usize::from(thruster.clamp(1, 8)) - 1] = 0.0;
            }
            Fault::ThrusterEfficiency { thruster, factor } => {
                self.thruster_health[usize::from(thruster.clamp(1, 8)) - 1] =
                    factor.clamp(0.0, 1.0);
            }
            Fault::CurrentStep {
                current_kn,
                current_toward_deg,
                duration_s,
            } => {
                self.current = Some(CurrentGust {
                    speed_mps: current_kn * KNOT_MPS,
                    toward_deg: current_toward_deg,
                    until_s: t_s + duration_s,
                });
            }
            Fault::LampFailed {} => self.lamp_failed = true,
            Fault::CameraFogged { amount } => self.camera_fog = amount.clamp(0.0, 1.0),
            Fault::VideoDropout { duration_s } => {
                self.video_dropout_until_s = Some(t_s + duration_s)
            }
            Fault::SensorDrift { sensor, rate } => {
                let drift = |per_s: f64| {
                    Some(Drift {
                        rate_per_s: per_s,
                        since_s: t_s,
                    })
                };
                match sensor {
                    DriftingSensor::Depth => self.depth_drift = drift(rate / 60.0),
                    DriftingSensor::Compass => self.compass_drift = drift(rate.to_radians() / 60.0),
                }
            }
            Fault::ReelJammed {} => self.reel_jammed = true,
        }
        self
    }

    /// The state with faults of `kind` cleared (every fault with `None`).
    pub fn cleared(mut self, kind: Option<FaultKind>) -> Self {
        let sound = Self::default();
        let Some(kind) = kind else {
            return sound;
        };
        match kind {
            FaultKind::ThrusterLost | FaultKind::ThrusterEfficiency => {
                self.thruster_health = sound.thruster_health;
            }
            FaultKind::CurrentStep => self.current = None,
            FaultKind::LampFailed => self.lamp_failed = false,
            FaultKind::CameraFogged => self.camera_fog = 0.0,
            FaultKind::VideoDropout => self.video_dropout_until_s = None,
            FaultKind::SensorDrift => {
                self.depth_drift = None;
                self.compass_drift = None;
            }
            FaultKind::ReelJammed => self.reel_jammed = false,
        }
        self
    }

    /// The state at `t_s` with the faults that have run their time gone,
    /// and which kinds those were.
    pub fn expire(mut self, t_s: f64) -> (Self, Vec<FaultKind>) {
        let mut ended = Vec::new();
        if self.current.is_some_and(|c| t_s >= c.until_s) {
            self.current = None;
            ended.push(FaultKind::CurrentStep);
        }
        if self.video_dropout_until_s.is_some_and(|u| t_s >= u) {
            self.video_dropout_until_s = None;
            ended.push(FaultKind::VideoDropout);
        }
        (self, ended)
    }

    /// This state with `overlay`'s faults added: the weaker of each
    /// thruster, either's flags, the overlay's timed and drifting faults
    /// where it has them, the heavier fog.
    pub fn merged(&self, overlay: &FaultState) -> FaultState {
        let mut out = *self;
        for (h, o) in out.thruster_health.iter_mut().zip(overlay.thruster_health) {
            *h = h.min(o);
        }
        out.current = overlay.current.or(self.current);
        out.lamp_failed |= overlay.lamp_failed;
        out.camera_fog = out.camera_fog.max(overlay.camera_fog);
        out.video_dropout_until_s = overlay.video_dropout_until_s.or(self.video_dropout_until_s);
        out.depth_drift = overlay.depth_drift.or(self.depth_drift);
        out.compass_drift = overlay.compass_drift.or(self.compass_drift);
        out.reel_jammed |= overlay.reel_jammed;
        out
    }

    /// Whether the video is down at `t_s`.
    pub fn video_down(&self, t_s: f64) -> bool {
        self.video_dropout_until_s.is_some_and(|u| t_s < u)
    }
}

/// A fault scripted at a time (`[[fault]] t_s = …, kind = …`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScheduledFault {
    /// When, s of simulation time.
    pub t_s: f64,
    /// What.
    pub fault: Fault,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fault_reads_from_the_json_an_instructor_posts() {
        let f = Fault::from_json(br#"{"kind":"thruster_lost","thruster":3}"#).unwrap();
        assert_eq!(f, Fault::ThrusterLost { thruster: 3 });
        let f = Fault::from_json(
            br#"{"kind":"current_step","current_kn":1.5,"current_toward_deg":90,"duration_s":30}"#,
        )
        .unwrap();
        assert_eq!(f.kind(), FaultKind::CurrentStep);
        let f =
            Fault::from_json(br#"{"kind":"sensor_drift","sensor":"compass","rate":2}"#).unwrap();
        assert_eq!(
            f,
            Fault::SensorDrift {
                sensor: DriftingSensor::Compass,
                rate: 2.0
            }
        );
    }

    #[test]
    fn bad_faults_say_what_is_wrong() {
        for (body, says) in [
            (
                &br#"{"kind":"thruster_lost","thruster":9}"#[..],
                "thruster must be 1..=8",
            ),
            (br#"{"kind":"thruster_lost"}"#, "missing field `thruster`"),
            (
                br#"{"kind":"thruster_efficiency","thruster":2,"factor":1.5}"#,
                "factor",
            ),
            (br#"{"kind":"warp_drive"}"#, "unknown variant `warp_drive`"),
            (
                br#"{"kind":"lamp_failed","colour":"red"}"#,
                "unknown field `colour`",
            ),
            (br#"{"kind":"video_dropout","duration_s":-1}"#, "duration_s"),
            (
                br#"{"kind":"sensor_drift","sensor":"sonar","rate":1}"#,
                "unknown variant `sonar`",
            ),
            (b"not json", "expected"),
        ] {
            let e = Fault::from_json(body).unwrap_err();
            assert!(e.contains(says), "{}: {e}", String::from_utf8_lossy(body));
        }
    }

    #[test]
    fn faults_strike_clear_and_run_out() {
        let s = FaultState::default()
            .with(&Fault::ThrusterLost { thruster: 2 }, 10.0)
            .with(
                &Fault::CurrentStep {
                    current_kn: 1.0,
                    current_toward_deg: 0.0,
                    duration_s: 5.0,
                },
                10.0,
            )
            .with(&Fault::ReelJammed {}, 10.0);
        assert_eq!(s.thruster_health[1], 0.0);
        assert!(!s.thrusters_sound() && s.reel_jammed);
        let (still, ended) = s.expire(14.9);
        assert!(ended.is_empty() && still.current.is_some());
        let (after, ended) = s.expire(15.0);
        assert_eq!(ended, vec![FaultKind::CurrentStep]);
        assert!(after.current.is_none());
        let cleared = s.cleared(Some(FaultKind::ThrusterLost));
        assert!(cleared.thrusters_sound() && cleared.reel_jammed);
        assert!(s.cleared(None).is_sound());
    }

    #[test]
    fn a_drift_grows_at_its_rate_from_when_it_began() {
        let s = FaultState::default().with(
            &Fault::SensorDrift {
                sensor: DriftingSensor::Depth,
                rate: 0.6,
            },
            100.0,
        );
        let d = s.depth_drift.unwrap();
        assert!((d.at(160.0) - 0.6).abs() < 1e-12);
        assert_eq!(d.at(50.0), 0.0);
    }

    #[test]
    fn a_sound_vehicles_command_carries_no_fault_field() {
        let c = crate::Command::default();
        let json = serde_json::to_string(&c).unwrap();
        assert!(!json.contains("faults"), "{json}");
        let faulted = crate::Command {
            faults: FaultState::default().with(&Fault::LampFailed {}, 0.0),
            ..c
        };
        let json = serde_json::to_string(&faulted).unwrap();
        assert!(json.contains(r#""faults":{"lamp_failed":true}"#), "{json}");
        let back: crate::Command = serde_json::from_str(&json).unwrap();
        assert_eq!(back, faulted);
    }
}
