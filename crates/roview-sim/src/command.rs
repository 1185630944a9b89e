//! What the pilot (or a scenario, or a replay) asks of the simulation at a
//! step boundary.

use roview_marine::{HeaveMode, Sticks, YawMode};

use crate::fault::FaultState;
use roview_tether::Reel;
use serde::{Deserialize, Serialize};

/// One step's inputs. The simulation reads nothing else from outside: no
/// clock, no device, no randomness, so a log of commands replays exactly.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Command {
    /// Stick deflections, −1..1, through the pilot law.
    #[serde(deserialize_with = "strict_sticks")]
    pub sticks: Sticks,
    /// Open-loop thrust `[X, Y, Z, K, M, N]` (N, N·m) that bypasses the
    /// pilot law, for research runs and model validation; still saturated
    /// and lagged by the thruster model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_n: Option<[f64; 6]>,
    /// What the reel does this step.
    #[serde(default, skip_serializing_if = "is_hold")]
    pub reel: Reel,
    /// The camera's shutter held this step: the mission captures what is
    /// in frame. The sim itself ignores it; it is logged with the rest so
    /// a replay captures the same.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub capture: bool,
    /// Where the camera's tilt mount should point, rad, + up (0 level);
    /// the mount slews there at its own rate and stops at its travel.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub camera_tilt_rad: f64,
    /// What the yaw axis does at neutral stick: hold the heading (the
    /// default) or only damp the rotation.
    #[serde(default, skip_serializing_if = "is_heading_hold")]
    pub yaw_mode: YawMode,
    /// What the heave axis does at neutral stick: nothing (the default:
    /// the vehicle settles on its trim) or hold the depth.
    #[serde(default, skip_serializing_if = "is_manual")]
    pub heave_mode: HeaveMode,
    /// The vehicle's lamps this step. The physics ignores them; they are
    /// a command so that what the survey scores (the light on a target),
    /// what is drawn and what a replay captures all agree.
    #[serde(default, skip_serializing_if = "Lamps::is_on")]
    pub lamps: Lamps,
    /// The vehicle's faults this step (none on a sound vehicle): the
    /// instructor's and the scenario's, logged with the rest so a replay
    /// reproduces the lesson.
    #[serde(default, skip_serializing_if = "FaultState::is_sound")]
    pub faults: FaultState,
}

/// The vehicle's lamps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Lamps {
    /// Lit (the default: an inspection dive flies with its lamps on).
    #[default]
    On,
    /// Dark.
    Off,
}

impl Lamps {
    /// Whether they are lit.
    pub fn is_on(&self) -> bool {
        *self == Self::On
    }

    /// `On` when `lit`.
    pub fn lit(lit: bool) -> Self {
        if lit { Self::On } else { Self::Off }
    }

    /// The other state (the pilot's toggle).
    pub fn toggled(self) -> Self {
        Self::lit(!self.is_on())
    }
}

fn is_heading_hold(mode: &YawMode) -> bool {
    *mode == YawMode::HeadingHold
}

fn is_manual(mode: &HeaveMode) -> bool {
    *mode == HeaveMode::Manual
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn is_hold(reel: &Reel) -> bool {
    *reel == Reel::Hold
}

/// The sticks as a log writes them, refusing fields they do not have (a
/// misspelt axis in a hand-edited log would otherwise fly as 0).
fn strict_sticks<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Sticks, D::Error> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Strict {
        surge: f64,
        sway: f64,
        heave: f64,
        yaw: f64,
    }
    let s = Strict::deserialize(d)?;
    Ok(Sticks {
        surge: s.surge,
        sway: s.sway,
        heave: s.heave,
        yaw: s.yaw,
    })
}
