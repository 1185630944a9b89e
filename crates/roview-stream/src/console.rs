//! The instructor's console on the stream: the plan view's data (`GET
//! /plan`, whatever JSON the run publishes), the event list (`GET
//! /events`, Server-Sent, the whole list so far and then each new one),
//! and the controls (`POST /control/fault`, `POST /control/clear`).
//!
//! Controls always need the run's token, on loopback too; they are
//! checked by the run's own rule before they are queued (a bad body gets
//! 400 and the reason), rate-limited (429) and queued in a bounded queue
//! the run drains at its step boundaries (503 when it is full or the run
//! takes none). The stream never parses what a fault is: the run's check
//! does.

use std::collections::VecDeque;
use std::sync::Mutex;
use std::sync::mpsc::{Receiver, SyncSender, TrySendError};
use std::time::Instant;

use tokio::sync::broadcast;

/// Which control endpoint a request came to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlRoute {
    /// `POST /control/fault`: inject the fault in the body.
    Fault,
    /// `POST /control/clear`: clear the faults of the body's kind (an
    /// empty body or `{}`: all of them).
    Clear,
}

/// A checked control request, for the run to carry out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Control {
    /// Where it came.
    pub route: ControlRoute,
    /// Its body, as checked.
    pub body: Vec<u8>,
}

/// The run's rule for a control's body: `Err` says why it is refused.
pub type ControlCheck = fn(ControlRoute, &[u8]) -> Result<(), String>;

/// Largest control body, bytes: a fault's JSON is under 200.
pub const MAX_CONTROL_BYTES: usize = 4096;
/// Controls waiting for the run at most: an instructor clicks a few a
/// minute; a full queue means the run is not stepping.
pub const CONTROL_QUEUE: usize = 32;
/// Controls a second, sustained, and the burst allowed above it.
pub const CONTROL_RATE_PER_S: f64 = 5.0;
/// The burst.
pub const CONTROL_BURST: f64 = 10.0;
/// Events kept for a page that connects late (the list's head is
/// dropped beyond it; `events.jsonl` keeps all).
pub const EVENTS_KEPT: usize = 1000;

/// A token bucket over the wall clock (the stream's, never the sim's).
struct Bucket {
    tokens: f64,
    at: Instant,
}

/// The console's share of the stream's state.
pub(crate) struct Console {
    check: Mutex<Option<ControlCheck>>,
    queue: SyncSender<Control>,
    received: Mutex<Receiver<Control>>,
    bucket: Mutex<Bucket>,
    pub plan: tokio::sync::watch::Sender<Option<std::sync::Arc<String>>>,
    pub events_kept: Mutex<VecDeque<std::sync::Arc<String>>>,
    pub events: broadcast::Sender<std::sync::Arc<String>>,
    /// The token every control needs.
    pub control_token: String,
}

/// Why a control was refused, as the HTTP status says it.
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum Refusal {
    /// 400: the body is wrong.
    Bad(String),
    /// 413: the body is too large.
    TooLarge,
    /// 429: too many controls.
    TooMany,
    /// 503: the run takes no controls or is not draining them.
    Unavailable(&'static str),
}

impl Console {
    pub fn new(control_token: String) -> Self {
        let (queue, received) = std::sync::mpsc::sync_channel(CONTROL_QUEUE);
        Self {
            check: Mutex::new(None),
            queue,
            received: Mutex::new(received),
            bucket: Mutex::new(Bucket {
                tokens: CONTROL_BURST,
                at: Instant::now(),
            }),
            plan: tokio::sync::watch::Sender::new(None),
            events_kept: Mutex::new(VecDeque::new()),
            events: broadcast::Sender::new(256),
            control_token,
        }
    }

    pub fn accept(&self, check: ControlCheck) {
        *self.check.lock().unwrap_or_else(|e| e.into_inner()) = Some(check);
    }

    /// Checks, rate-limits and queues a control.
    pub fn submit(&self, route: ControlRoute, body: &[u8]) -> Result<(), Refusal> {
        let Some(check) = *self.check.lock().unwrap_or_else(|e| e.into_inner()) else {
            return Err(Refusal::Unavailable("this run takes no controls"));
        };
        if body.len() > MAX_CONTROL_BYTES {
            return Err(Refusal::TooLarge);
        }
        {
            let mut b = self.bucket.lock().unwrap_or_else(|e| e.into_inner());
            let now = Instant::now();
            let refill = now.duration_since(b.at).as_secs_f64() * CONTROL_RATE_PER_S;
            b.tokens = (b.tokens + refill).min(CONTROL_BURST);
            b.at = now;
            if b.tokens < 1.0 {
                return Err(Refusal::TooMany);
            }
            b.tokens -= 1.0;
        }
        check(route, body).map_err(Refusal::Bad)?;
        let control = Control {
            route,
            body: body.to_vec(),
        };
        match self.queue.try_send(control) {
            Ok(()) => Ok(()),
            Err(TrySendError::Full(_)) => Err(Refusal::Unavailable(
                "the run is not taking controls now (its queue is full)",
            )),
            Err(TrySendError::Disconnected(_)) => Err(Refusal::Unavailable("the run has ended")),
        }
    }

    /// The controls waiting, oldest first, without blocking.
    pub fn take(&self) -> Vec<Control> {
        let r = self.received.lock().unwrap_or_else(|e| e.into_inner());
        std::iter::from_fn(|| r.try_recv().ok()).collect()
    }

    /// Appends an event to the list and sends it to every page.
    pub fn event(&self, json: String) {
        let json = std::sync::Arc::new(json);
        {
            let mut kept = self.events_kept.lock().unwrap_or_else(|e| e.into_inner());
            if kept.len() == EVENTS_KEPT {
                kept.pop_front();
            }
            kept.push_back(json.clone());
        }
        // No page listening is not an error.
        let _ = self.events.send(json);
    }

    /// The list so far, and a receiver for what follows (subscribed under
    /// the list's lock, so nothing falls between them).
    pub fn events_from_start(
        &self,
    ) -> (
        Vec<std::sync::Arc<String>>,
        broadcast::Receiver<std::sync::Arc<String>>,
    ) {
        let kept = self.events_kept.lock().unwrap_or_else(|e| e.into_inner());
        (kept.iter().cloned().collect(), self.events.subscribe())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn only_json_objects(_: ControlRoute, body: &[u8]) -> Result<(), String> {
        if body.starts_with(b"{") {
            Ok(())
        } else {
            Err("not an object".into())
        }
    }

    #[test]
    fn a_control_is_checked_then_queued_and_taken_once() {
        let c = Console::new("t".into());
        assert_eq!(
            c.submit(ControlRoute::Fault, b"{}"),
            Err(Refusal::Unavailable("this run takes no controls"))
        );
        c.accept(only_json_objects);
        assert_eq!(
            c.submit(ControlRoute::Fault, b"nope"),
            Err(Refusal::Bad("not an object".into()))
        );
        c.submit(ControlRoute::Clear, b"{}").unwrap();
        let taken = c.take();
        assert_eq!(
            taken,
            vec![Control {
                route: ControlRoute::Clear,
                body: b"{}".to_vec()
            }]
        );
        assert!(c.take().is_empty());
    }

    #[test]
    fn a_flood_of_controls_is_limited_and_the_queue_is_bounded() {
        let c = Console::new("t".into());
        c.accept(only_json_objects);
        // The burst passes, then the bucket refuses (it refills at 5/s, far
        // slower than this loop).
        let results: Vec<_> = (0..50)
            .map(|_| c.submit(ControlRoute::Fault, b"{}"))
            .collect();
        let passed = results.iter().filter(|r| r.is_ok()).count();
        assert!((10..=11).contains(&passed), "{passed} passed");
        assert!(results.contains(&Err(Refusal::TooMany)));
        assert_eq!(c.take().len(), passed);
        // Nobody draining: the queue stops at its bound, by construction.
        let c = Console::new("t".into());
        c.accept(|_, _| Ok(()));
        for _ in 0..CONTROL_QUEUE {
            let _ = c.queue.try_send(Control {
                route: ControlRoute::Fault,
                body: vec![],
            });
        }
        assert!(matches!(
            c.submit(ControlRoute::Fault, b"{}"),
            Err(Refusal::Unavailable(_))
        ));
        assert_eq!(
            c.submit(ControlRoute::Fault, &[b'{'; MAX_CONTROL_BYTES + 1]),
            Err(Refusal::TooLarge)
        );
    }

    #[test]
    fn the_event_list_keeps_its_bound_and_a_late_page_gets_it_whole() {
        let c = Console::new("t".into());
        for k in 0..EVENTS_KEPT + 5 {
            c.event(format!("{{\"n\":{k}}}"));
        }
        let (kept, mut rx) = c.events_from_start();
        assert_eq!(kept.len(), EVENTS_KEPT);
        assert_eq!(kept[0].as_str(), "{\"n\":5}");
        c.event("{\"n\":\"next\"}".into());
        assert_eq!(rx.try_recv().unwrap().as_str(), "{\"n\":\"next\"}");
    }
}
