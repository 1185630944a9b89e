//! The sonar's pings off the dive's thread: a worker that pings and draws
//! the fans asked for, one request at a time. A ping and a fan cost a few
//! milliseconds each, which at 10 pings a second held up every sixth frame
//! of a game drawn at 60 fps; on the worker the frame never waits. At most
//! one request waits while another is pinged: one made while both places
//! are taken is dropped (the next ping is a tenth of a second away), so
//! nothing queues and nothing blocks.

use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::Duration;

use roview_sensors::{ImagingSonar, ParryAcousticScene, SonarImage, SonarParameters, SonarPose};

use crate::sonar_feed::WithCable;

/// A fan's size, px.
pub(crate) type FanPx = (u32, u32);

/// One ping to make: a pure function of these (`ImagingSonar::ping`).
pub(crate) struct PingRequest {
    pub params: SonarParameters,
    pub structure: Arc<ParryAcousticScene>,
    /// The cable as it lay at the ping's step.
    pub cable: ParryAcousticScene,
    pub pose: SonarPose,
    pub seed: u64,
    pub index: u64,
    /// The fans to draw of the image (RGBA, `SonarImage::fan_rgba`).
    pub fans_px: Vec<FanPx>,
}

/// A ping made, with the fans asked for.
pub(crate) struct Pinged {
    pub image: SonarImage,
    pub fans: Vec<(FanPx, Vec<u8>)>,
}

/// What the worker shares with the dive: the newest finished ping, and
/// how many requests it holds (waiting or being pinged).
#[derive(Default)]
struct Shared {
    done: Option<Pinged>,
    in_flight: usize,
}

/// The worker thread and its two ends.
pub(crate) struct PingWorker {
    requests: Option<SyncSender<PingRequest>>,
    shared: Arc<(Mutex<Shared>, Condvar)>,
    thread: Option<JoinHandle<()>>,
    /// Held by the worker while it pings: a test holds it to stall the
    /// worker.
    #[cfg(test)]
    gate: Arc<Mutex<()>>,
}

impl PingWorker {
    /// Starts the worker thread.
    pub fn spawn() -> std::io::Result<Self> {
        let (requests, inbox) = sync_channel(1);
        let shared = Arc::new((Mutex::new(Shared::default()), Condvar::new()));
        let gate = Arc::new(Mutex::new(()));
        let thread = std::thread::Builder::new().name("sonar".into()).spawn({
            let (shared, gate) = (shared.clone(), gate.clone());
            move || work(&inbox, &shared, &gate)
        })?;
        Ok(Self {
            requests: Some(requests),
            shared,
            thread: Some(thread),
            #[cfg(test)]
            gate,
        })
    }

    /// Hands a ping over; false when it is dropped (one waits and one is
    /// being pinged, or the worker is gone).
    pub fn submit(&self, request: PingRequest) -> bool {
        let Some(requests) = &self.requests else {
            return false;
        };
        let (lock, _) = &*self.shared;
        lock_shared(lock).in_flight += 1;
        match requests.try_send(request) {
            Ok(()) => true,
            Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => {
                lock_shared(lock).in_flight -= 1;
                false
            }
        }
    }

    /// The newest ping finished since the last call.
    pub fn take(&self) -> Option<Pinged> {
        lock_shared(&self.shared.0).done.take()
    }

    /// Waits up to `timeout` for the requests handed over to be pinged;
    /// whether they were.
    pub fn settle(&self, timeout: Duration) -> bool {
        let (lock, ready) = &*self.shared;
        let shared = lock_shared(lock);
        let (shared, _) = ready
            .wait_timeout_while(shared, timeout, |s| s.in_flight > 0)
            .unwrap_or_else(PoisonError::into_inner);
        shared.in_flight == 0
    }

    #[cfg(test)]
    fn stall(&self) -> std::sync::MutexGuard<'_, ()> {
        self.gate.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl Drop for PingWorker {
    fn drop(&mut self) {
        // Closing the channel ends the worker's loop after the ping in hand.
        self.requests = None;
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

fn lock_shared(lock: &Mutex<Shared>) -> std::sync::MutexGuard<'_, Shared> {
    lock.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The worker's loop: a ping and its fans per request, the head rebuilt
/// only when its parameters change.
fn work(inbox: &Receiver<PingRequest>, shared: &(Mutex<Shared>, Condvar), gate: &Mutex<()>) {
    let mut head: Option<ImagingSonar> = None;
    for request in inbox {
        let _pinging = gate.lock().unwrap_or_else(PoisonError::into_inner);
        if head
            .as_ref()
            .is_none_or(|h| *h.parameters() != request.params)
        {
            // The feed checked these parameters when they were set.
            head = ImagingSonar::new(request.params.clone()).ok();
        }
        let pinged = head.as_ref().map(|sonar| {
            let scene = WithCable {
                structure: &request.structure,
                cable: request.cable,
            };
            let image = sonar.ping(&scene, &request.pose, request.seed, request.index);
            let fans = (request.fans_px.iter())
                .map(|&(w, h)| ((w, h), image.fan_rgba(w, h)))
                .collect();
            Pinged { image, fans }
        });
        let (lock, ready) = shared;
        let mut s = lock_shared(lock);
        if pinged.is_some() {
            s.done = pinged;
        }
        s.in_flight = s.in_flight.saturating_sub(1);
        ready.notify_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Quat, Vec3};
    use parry3d::math::Pose;
    use parry3d::shape::SharedShape;
    use roview_sensors::AcousticMaterial;

    /// A wall 6 m ahead of a sonar looking along +x.
    fn request(index: u64) -> PingRequest {
        let mut wall = ParryAcousticScene::new();
        wall.push(
            Pose::from_translation(Vec3::new(6.0, 0.0, 0.0)),
            SharedShape::cuboid(0.5, 4.0, 4.0),
            AcousticMaterial::Concrete,
        );
        PingRequest {
            params: SonarParameters {
                beams: 64,
                ..SonarParameters::default()
            },
            structure: Arc::new(wall),
            cable: ParryAcousticScene::new(),
            pose: SonarPose {
                position_m: Vec3::ZERO,
                world_from_sonar: Quat::IDENTITY,
            },
            seed: 7,
            index,
            fans_px: vec![(64, 36)],
        }
    }

    #[test]
    fn the_worker_pings_as_the_head_does_and_draws_the_fans_asked_for() {
        let worker = PingWorker::spawn().unwrap();
        assert!(worker.submit(request(3)));
        assert!(worker.settle(Duration::from_secs(60)), "pinged");
        let pinged = worker.take().expect("a ping");
        let r = request(3);
        let own = ImagingSonar::new(r.params.clone()).unwrap().ping(
            &WithCable {
                structure: &r.structure,
                cable: r.cable,
            },
            &r.pose,
            r.seed,
            r.index,
        );
        assert_eq!(pinged.image, own, "the same picture to the bit");
        assert!(own.intensity.iter().any(|&v| v > 0.0), "the wall echoes");
        assert_eq!(pinged.fans, vec![((64, 36), own.fan_rgba(64, 36))]);
        assert!(worker.take().is_none(), "taken once");
    }

    /// By construction, not by the clock: with the worker held mid-ping,
    /// of ten requests one is being pinged, one waits and the rest are
    /// dropped at once; released, it finishes what it took and stops.
    #[test]
    fn a_stalled_worker_drops_requests_and_holds_up_nobody() {
        let worker = PingWorker::spawn().unwrap();
        let accepted = {
            let _stalled = worker.stall();
            let accepted = (0..10).filter(|&i| worker.submit(request(i))).count();
            assert!(
                (1..=2).contains(&accepted),
                "{accepted} of 10 taken while stalled"
            );
            assert!(!worker.settle(Duration::ZERO), "still in flight");
            accepted
        };
        assert!(worker.settle(Duration::from_secs(60)), "finished");
        let last = worker.take().expect("the newest ping");
        let expected = ImagingSonar::new(request(0).params).unwrap().ping(
            &WithCable {
                structure: &request(0).structure,
                cable: ParryAcousticScene::new(),
            },
            &request(0).pose,
            7,
            accepted as u64 - 1,
        );
        assert_eq!(last.image, expected, "the last request taken is the newest");
    }
}
