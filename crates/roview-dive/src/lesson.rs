//! The instructor's side of a dive: the faults in force (the scenario's
//! `[[fault]]` script and the instructor's live controls), and the event
//! list (captures, snags and their clearing, contacts with structure,
//! faults struck and cleared, the dive's end) that the console shows and
//! `events.jsonl` keeps.
//!
//! A piloted or autopiloted dive strikes its faults into every command
//! (so the log carries them); a replay takes the log's. Fault events come
//! from what changes in the commands' fault state, so a replay writes the
//! same `events.jsonl` as the dive.

use serde::Serialize;

use roview_sim::{Fault, FaultKind, FaultState, ScheduledFault, Telemetry, TetherState};
use roview_stream::{Control, ControlRoute};

/// What the instructor asked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Instruction {
    /// Strike a fault.
    Strike(Fault),
    /// Clear the faults of a kind, or every fault.
    Clear(Option<FaultKind>),
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ClearBody {
    kind: Option<FaultKind>,
}

impl Instruction {
    /// Reads a control the stream took: a fault's JSON for
    /// `/control/fault`; for `/control/clear` `{"kind": …}`, or nothing
    /// (or `{}`) for every fault.
    pub fn of(route: ControlRoute, body: &[u8]) -> Result<Self, String> {
        match route {
            ControlRoute::Fault => Fault::from_json(body).map(Self::Strike),
            ControlRoute::Clear if body.iter().all(u8::is_ascii_whitespace) => {
                Ok(Self::Clear(None))
            }
            ControlRoute::Clear => serde_json::from_slice::<ClearBody>(body)
                .map(|b| Self::Clear(b.kind))
                .map_err(|e| e.to_string()),
        }
    }

    /// The stream's check of a control before it is queued.
    pub fn check(route: ControlRoute, body: &[u8]) -> Result<(), String> {
        Self::of(route, body).map(|_| ())
    }
}

/// Most instructions waiting for the next step (more are dropped, with a
/// warning: the stream queues at most 32 anyway).
pub const MAX_PENDING: usize = 64;

/// One entry of the event list.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiveEvent {
    /// Simulation time, s.
    pub t_s: f64,
    /// What.
    #[serde(flatten)]
    pub what: EventKind,
}

/// What happened.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum EventKind {
    /// An inspection point photographed.
    Capture {
        /// The point.
        point: String,
        /// Its points.
        score: u32,
    },
    /// The umbilical snagged on structure.
    Snagged,
    /// The snag cleared.
    SnagCleared,
    /// The frame hit structure (or the seabed).
    Contact {
        /// The speed it came in at along the contact's normal, m/s.
        impact_mps: f64,
    },
    /// A fault struck.
    FaultInjected {
        /// Its kind.
        fault: FaultKind,
        /// What it is, as the instructor set it.
        detail: String,
    },
    /// A fault cleared (by the instructor, or its time ran out).
    FaultCleared {
        /// Its kind.
        fault: FaultKind,
        /// Which one.
        detail: String,
    },
    /// The dive's end.
    End {
        /// How it ended.
        outcome: String,
        /// The grade, S–D, when it was scored.
        grade: Option<String>,
        /// The score.
        score: Option<u32>,
    },
}

/// The faults in force and what changed.
pub struct Lesson {
    live: FaultState,
    script: Vec<ScheduledFault>,
    next_scripted: usize,
    pending: Vec<Instruction>,
    shown: Vec<(FaultKind, usize, String)>,
    tether: Option<TetherState>,
}

impl Lesson {
    /// A lesson with the scenario's scripted faults.
    pub fn new(script: &[ScheduledFault]) -> Self {
        Self {
            live: FaultState::default(),
            script: script.to_vec(),
            next_scripted: 0,
            pending: Vec::new(),
            shown: Vec::new(),
            tether: None,
        }
    }

    /// Queues an instruction for the next step.
    pub fn instruct(&mut self, instruction: Instruction) {
        if self.pending.len() >= MAX_PENDING {
            tracing::warn!("instruction dropped: {MAX_PENDING} already wait for the next step");
            return;
        }
        self.pending.push(instruction);
    }

    /// The faults for a live (piloted or autopiloted) step starting at
    /// `t_s`: the script's due ones and the instructor's struck.
    pub fn live_faults(&mut self, t_s: f64) -> FaultState {
        while let Some(s) = self.script.get(self.next_scripted)
            && s.t_s <= t_s + 1e-9
        {
            self.live = self.live.with(&s.fault, t_s);
            self.next_scripted += 1;
        }
        for i in std::mem::take(&mut self.pending) {
            self.live = match i {
                Instruction::Strike(f) => self.live.with(&f, t_s),
                Instruction::Clear(kind) => self.live.cleared(kind),
            };
        }
        self.live = self.live.expire(t_s).0;
        self.live
    }

    /// The faults for a step of a log's schedule starting at `t_s`: the
    /// log's own (the script is in them already), with what the
    /// instructor struck live added on top (a clear clears only those).
    pub fn overlaid_faults(&mut self, scheduled: &FaultState, t_s: f64) -> FaultState {
        for i in std::mem::take(&mut self.pending) {
            self.live = match i {
                Instruction::Strike(f) => self.live.with(&f, t_s),
                Instruction::Clear(kind) => self.live.cleared(kind),
            };
        }
        self.live = self.live.expire(t_s).0;
        scheduled.merged(&self.live)
    }

    /// The events of a step: faults struck or cleared (from the state the
    /// step ran with), the cable snagging or freed, a contact.
    pub fn after_step(
        &mut self,
        faults: &FaultState,
        row: &Telemetry,
        impact_mps: Option<f64>,
    ) -> Vec<DiveEvent> {
        let t_s = row.t_s;
        let mut out = Vec::new();
        let now = symptoms(faults, t_s);
        for s in &now {
            if !self.shown.contains(s) {
                out.push(EventKind::FaultInjected {
                    fault: s.0,
                    detail: s.2.clone(),
                });
            }
        }
        for s in &self.shown {
            if !now.iter().any(|n| n.0 == s.0 && n.1 == s.1) {
                out.push(EventKind::FaultCleared {
                    fault: s.0,
                    detail: s.2.clone(),
                });
            }
        }
        self.shown = now;
        let snagged = |s: Option<TetherState>| s == Some(TetherState::Snagged);
        if snagged(row.tether_state) && !snagged(self.tether) {
            out.push(EventKind::Snagged);
        } else if snagged(self.tether) && !snagged(row.tether_state) {
            out.push(EventKind::SnagCleared);
        }
        self.tether = row.tether_state;
        if let Some(impact_mps) = impact_mps {
            out.push(EventKind::Contact { impact_mps });
        }
        out.into_iter()
            .map(|what| DiveEvent { t_s, what })
            .collect()
    }
}

/// The faults in force at `t_s`, each as (kind, which, what), for the
/// event list: a thruster each, the rest one each.
fn symptoms(f: &FaultState, t_s: f64) -> Vec<(FaultKind, usize, String)> {
    let mut out = Vec::new();
    for (i, &h) in f.thruster_health.iter().enumerate() {
        if h == 0.0 {
            out.push((
                FaultKind::ThrusterLost,
                i,
                format!("thruster {} lost", i + 1),
            ));
        } else if h < 1.0 {
            out.push((
                FaultKind::ThrusterEfficiency,
                i,
                format!("thruster {} at {:.0}%", i + 1, h * 100.0),
            ));
        }
    }
    if let Some(c) = f.current.filter(|c| t_s < c.until_s) {
        out.push((
            FaultKind::CurrentStep,
            0,
            format!(
                "{:.1} kn toward {:03.0}° until {:.0} s",
                c.speed_mps / roview_ocean::frames::KNOT_MPS,
                c.toward_deg.rem_euclid(360.0),
                c.until_s
            ),
        ));
    }
    if f.lamp_failed {
        out.push((FaultKind::LampFailed, 0, "lamps failed".into()));
    }
    if f.camera_fog > 0.0 {
        out.push((
            FaultKind::CameraFogged,
            0,
            format!("dome fogged {:.0}%", f.camera_fog * 100.0),
        ));
    }
    if f.video_down(t_s) {
        out.push((FaultKind::VideoDropout, 0, "video lost".into()));
    }
    if let Some(d) = f.depth_drift {
        out.push((
            FaultKind::SensorDrift,
            0,
            format!("depth drifting {:+.2} m/min", d.rate_per_s * 60.0),
        ));
    }
    if let Some(d) = f.compass_drift {
        out.push((
            FaultKind::SensorDrift,
            1,
            format!(
                "compass drifting {:+.1}°/min",
                (d.rate_per_s * 60.0).to_degrees()
            ),
        ));
    }
    if f.reel_jammed {
        out.push((FaultKind::ReelJammed, 0, "reel jammed".into()));
    }
    out
}

/// The stream's controls as instructions, the bad ones (which the
/// stream's check already refused) skipped with a warning.
pub fn instructions(controls: Vec<Control>) -> impl Iterator<Item = Instruction> {
    controls
        .into_iter()
        .filter_map(|c| match Instruction::of(c.route, &c.body) {
            Ok(i) => Some(i),
            Err(e) => {
                tracing::warn!("control skipped: {e}");
                None
            }
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controls_read_as_instructions() {
        assert_eq!(
            Instruction::of(ControlRoute::Fault, br#"{"kind":"reel_jammed"}"#),
            Ok(Instruction::Strike(Fault::ReelJammed {}))
        );
        assert_eq!(
            Instruction::of(ControlRoute::Clear, b""),
            Ok(Instruction::Clear(None))
        );
        assert_eq!(
            Instruction::of(ControlRoute::Clear, b"{}"),
            Ok(Instruction::Clear(None))
        );
        assert_eq!(
            Instruction::of(ControlRoute::Clear, br#"{"kind":"lamp_failed"}"#),
            Ok(Instruction::Clear(Some(FaultKind::LampFailed)))
        );
        assert!(Instruction::check(ControlRoute::Clear, br#"{"kind":"nonsense"}"#).is_err());
    }

    #[test]
    fn a_script_strikes_on_time_and_the_events_say_what_changed() {
        let script = [ScheduledFault {
            t_s: 1.0,
            fault: Fault::ThrusterLost { thruster: 4 },
        }];
        let mut lesson = Lesson::new(&script);
        assert!(lesson.live_faults(0.5).is_sound());
        let f = lesson.live_faults(1.0);
        assert_eq!(f.thruster_health[3], 0.0);
        let row = Telemetry {
            t_s: 1.0,
            ..Telemetry::default()
        };
        let events = lesson.after_step(&f, &row, None);
        assert_eq!(
            events[0].what,
            EventKind::FaultInjected {
                fault: FaultKind::ThrusterLost,
                detail: "thruster 4 lost".into()
            }
        );
        lesson.instruct(Instruction::Clear(None));
        let f = lesson.live_faults(2.0);
        assert!(f.is_sound());
        let events = lesson.after_step(&f, &Telemetry { t_s: 2.0, ..row }, Some(0.8));
        let kinds: Vec<_> = events
            .iter()
            .map(|e| serde_json::to_value(e).unwrap()["kind"].clone())
            .collect();
        assert_eq!(kinds, ["fault_cleared", "contact"]);
        let json = serde_json::to_string(&events[1]).unwrap();
        assert_eq!(json, r#"{"t_s":2.0,"kind":"contact","impact_mps":0.8}"#);
    }
}
