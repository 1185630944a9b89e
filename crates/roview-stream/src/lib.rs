//! The instructor's stream (paper section 3.4): the pilot's camera as MJPEG
//! over HTTP, the instructor's console page, live telemetry as Server-Sent
//! Events, a snapshot and a health check, and the console's plan data,
//! event list and fault controls, served by axum on its own tokio runtime.
//!
//! It knows nothing of the sim or the renderer: the caller submits RGBA
//! (or ready JPEG) frames and telemetry snapshots, which never block it.
//! Frames are encoded on the stream's own thread; every client gets the
//! newest frame, so a slow or stalled client drops frames and holds at
//! most one, never delaying the caller, the encoder or anyone else.
//!
//! Every connection is bounded: a cap on connections in total, a
//! header-read timeout and an idle timeout for connections that carry no
//! stream (see [`StreamConfig`]).
//!
//! May depend on axum/hyper/tokio (HTTP), jpeg-encoder, serde. Nothing of
//! ours.

mod classroom;
mod console;
mod server;

pub use classroom::{Classroom, MAX_TRAINEES, check_trainee_url};

pub use console::{
    CONTROL_BURST, CONTROL_QUEUE, CONTROL_RATE_PER_S, Control, ControlCheck, ControlRoute,
    EVENTS_KEPT, MAX_CONTROL_BYTES,
};

use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use bytes::Bytes;
use serde::Serialize;
use tokio::sync::{Semaphore, watch};

/// How the stream is served.
#[derive(Clone, Debug, PartialEq)]
pub struct StreamConfig {
    /// Address to listen on. Loopback unless the user asked for another.
    pub bind: SocketAddr,
    /// Require `?token=…` on every request (always, off loopback).
    pub require_token: bool,
    /// Frame size, px (the paper's default 960×540).
    pub width: u32,
    /// Frame height, px.
    pub height: u32,
    /// Frames per second the producer is asked to render (20).
    pub fps: f64,
    /// JPEG quality, 1–100 (70).
    pub quality: u8,
    /// Most simultaneous MJPEG viewers (8); more get 503.
    pub max_clients: usize,
    /// Whether frames will come (the run renders). Without them
    /// `/stream.mjpg` answers 503 at once instead of waiting forever.
    pub pictures: bool,
    /// Most connections open at once, of every kind (512, and at most
    /// half the process's file-descriptor limit): one beyond it is closed
    /// as soon as it is accepted, so idle or slow sockets can hold the
    /// server's descriptors only up to the cap, and only until the
    /// timeouts below close them.
    pub max_connections: usize,
    /// How long a client has to send a whole request head (10 s): a
    /// browser or ffmpeg on a LAN sends it in milliseconds, so this only
    /// closes sockets that send nothing or dribble a partial header.
    pub header_read_timeout: Duration,
    /// A connection that carries no stream and has moved no byte for this
    /// long is closed (30 s). MJPEG and event streams are exempt: a paused
    /// run sends nothing for a while and its viewers must stay.
    pub idle_timeout: Duration,
}

/// Most connections a stream accepts, whatever it is asked: far more than
/// 8 viewers, 8 listeners and their page loads need.
pub const MAX_CONNECTIONS: usize = 4096;

impl Default for StreamConfig {
    fn default() -> Self {
        Self {
            bind: SocketAddr::from(([127, 0, 0, 1], 8090)),
            require_token: false,
            width: 960,
            height: 540,
            fps: 20.0,
            quality: 70,
            max_clients: 8,
            pictures: true,
            max_connections: 512,
            header_read_timeout: Duration::from_secs(10),
            idle_timeout: Duration::from_secs(30),
        }
    }
}

/// Where the trainee is, as the viewer page says it over the picture.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// In a dive: the picture is live.
    #[default]
    Diving,
    /// Between dives, choosing the next one in the launch menu.
    Menu,
    /// The dive is over: the picture is its last frame, with the result.
    Results,
}

/// A finished dive's result, for the viewer page's banner.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct DiveResult {
    /// The grade, S–D.
    pub grade: String,
    /// The score.
    pub score: u32,
    /// Points photographed.
    pub captured: u32,
    /// Points in the survey.
    pub total: u32,
}

/// What the viewer page shows beside the picture.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TelemetrySnapshot {
    /// Where the trainee is.
    pub phase: Phase,
    /// The finished dive's result (with [`Phase::Results`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub result: Option<DiveResult>,
    /// Simulation time, s.
    pub time_s: f64,
    /// Compass heading, degrees.
    pub heading_deg: f64,
    /// Depth below the surface, m.
    pub depth_m: f64,
    /// Height above the seabed, m, when the altimeter sees it.
    pub altitude_m: Option<f64>,
    /// Speed through the world, m/s.
    pub speed_mps: f64,
    /// Umbilical state ("slack", "reach limit", "snagged"), when tethered.
    pub tether_state: Option<String>,
    /// Umbilical paid out, m.
    pub tether_deployed_m: Option<f64>,
    /// Mission score so far.
    pub score: Option<f64>,
    /// Inspection points photographed.
    pub inspected: Option<u32>,
    /// Inspection points in the mission.
    pub inspection_points: Option<u32>,
}

/// What can go wrong starting the stream.
#[derive(Debug, thiserror::Error)]
pub enum StreamError {
    /// The address could not be listened on.
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// Why.
        source: std::io::Error,
    },
    /// A bad setting.
    #[error("stream setting: {0}")]
    Config(String),
    /// The runtime or a thread could not start.
    #[error("cannot start the stream: {0}")]
    Start(String),
}

/// One encoded frame, shared by every client.
#[derive(Debug)]
pub(crate) struct Jpeg {
    pub seq: u64,
    pub bytes: Bytes,
}

/// A frame waiting for the encoder.
struct RawFrame {
    width: u32,
    height: u32,
    rgba: Vec<u8>,
}

/// State the server's handlers share.
pub(crate) struct Shared {
    pub frames: watch::Sender<Option<Arc<Jpeg>>>,
    pub telemetry: watch::Sender<Option<Arc<String>>>,
    /// The latest sonar fan, JPEG (none until a dive with a sonar pings).
    pub sonar: watch::Sender<Option<Arc<Vec<u8>>>>,
    pub viewers: Arc<Semaphore>,
    pub listeners: Arc<Semaphore>,
    pub token: Option<String>,
    pub config: StreamConfig,
    pub console: console::Console,
    pub frames_encoded: AtomicU64,
}

/// The pending raw frame and whether the stream is shutting down.
#[derive(Default)]
struct Pending {
    frame: Option<RawFrame>,
    stop: bool,
}

/// A running stream. Dropping it stops the server and the encoder.
pub struct Stream {
    shared: Arc<Shared>,
    addr: SocketAddr,
    pending: Arc<(Mutex<Pending>, Condvar)>,
    encoder: Option<JoinHandle<()>>,
    shutdown: Option<tokio::sync::oneshot::Sender<()>>,
    server: Option<JoinHandle<()>>,
    seq: AtomicU64,
}

impl Stream {
    /// Binds the address (so a taken port is reported here) and starts the
    /// server and the encoder on their own threads.
    pub fn start(config: StreamConfig) -> Result<Self, StreamError> {
        if !(1..=100).contains(&config.quality) {
            return Err(StreamError::Config(format!(
                "JPEG quality must be 1..=100, got {}",
                config.quality
            )));
        }
        if config.width == 0 || config.height == 0 || config.width > 8192 || config.height > 8192 {
            return Err(StreamError::Config(format!(
                "frame size must be 1..=8192 each way, got {}×{}",
                config.width, config.height
            )));
        }
        if !(config.fps > 0.0 && config.fps <= 120.0) {
            return Err(StreamError::Config(format!(
                "frame rate must be in (0, 120], got {}",
                config.fps
            )));
        }
        if !(1..=1024).contains(&config.max_clients) {
            return Err(StreamError::Config(format!(
                "the client limit must be 1..=1024, got {}",
                config.max_clients
            )));
        }
        if !(1..=MAX_CONNECTIONS).contains(&config.max_connections) {
            return Err(StreamError::Config(format!(
                "the connection limit must be 1..={MAX_CONNECTIONS}, got {}",
                config.max_connections
            )));
        }
        let timeouts = [
            ("header-read timeout", config.header_read_timeout),
            ("idle timeout", config.idle_timeout),
        ];
        for (name, t) in timeouts {
            if t.is_zero() || t > Duration::from_secs(3600) {
                return Err(StreamError::Config(format!(
                    "the {name} must be over 0 and at most an hour, got {t:?}"
                )));
            }
        }
        let mut config = config;
        // Half the descriptors at most: the rest are the run's own (files,
        // the GPU driver), which a flood of sockets must not take.
        if let Some(limit) = descriptor_limit() {
            config.max_connections = config.max_connections.min((limit / 2).max(1));
        }
        let require_token = config.require_token || !config.bind.ip().is_loopback();
        let token = require_token.then(new_token).transpose()?;
        // Controls need a token on loopback too: the same one when the
        // stream has one.
        let control_token = match &token {
            Some(t) => t.clone(),
            None => new_token()?,
        };
        let (listener, addr) = server::bind(config.bind)?;
        let shared = Arc::new(Shared {
            frames: watch::Sender::new(None),
            telemetry: watch::Sender::new(None),
            sonar: watch::Sender::new(None),
            viewers: Arc::new(Semaphore::new(config.max_clients)),
            listeners: Arc::new(Semaphore::new(config.max_clients)),
            token,
            config,
            console: console::Console::new(control_token),
            frames_encoded: AtomicU64::new(0),
        });
        let (shutdown, stopped) = tokio::sync::oneshot::channel();
        let server = server::spawn(shared.clone(), listener, stopped)?;
        let pending = Arc::new((Mutex::new(Pending::default()), Condvar::new()));
        let encoder = {
            let (pending, shared) = (pending.clone(), shared.clone());
            std::thread::Builder::new()
                .name("roview-jpeg".into())
                .spawn(move || encode_loop(&pending, &shared))
                .map_err(|e| StreamError::Start(e.to_string()))?
        };
        Ok(Self {
            shared,
            addr,
            pending,
            encoder: Some(encoder),
            shutdown: Some(shutdown),
            server: Some(server),
            seq: AtomicU64::new(0),
        })
    }

    /// The address it listens on (with the port chosen, if 0 was asked).
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The access token, when one is required.
    pub fn token(&self) -> Option<&str> {
        self.shared.token.as_deref()
    }

    /// The viewer page's URL, with the token when one is required.
    pub fn url(&self) -> String {
        match self.token() {
            Some(t) => format!("http://{}/?token={t}", self.addr),
            None => format!("http://{}/", self.addr),
        }
    }

    /// The console's URL: the page with the token its controls need
    /// (on loopback too).
    pub fn console_url(&self) -> String {
        format!(
            "http://{}/?token={}",
            self.addr, self.shared.console.control_token
        )
    }

    /// Takes controls from now on, each checked by `check` before it is
    /// queued (a refusal is the client's 400 and its reason).
    pub fn accept_controls(&self, check: ControlCheck) {
        self.shared.console.accept(check);
    }

    /// The controls that came since the last call, oldest first; never
    /// blocks.
    pub fn take_controls(&self) -> Vec<Control> {
        self.shared.console.take()
    }

    /// Publishes what the console's plan view draws (`GET /plan`).
    pub fn publish_plan(&self, plan: &impl Serialize) {
        match serde_json::to_string(plan) {
            Ok(json) => {
                self.shared.console.plan.send_replace(Some(Arc::new(json)));
            }
            Err(e) => tracing::warn!("plan not published: {e}"),
        }
    }

    /// Appends an event to the console's list (`GET /events`).
    pub fn publish_event(&self, event: &impl Serialize) {
        match serde_json::to_string(event) {
            Ok(json) => self.shared.console.event(json),
            Err(e) => tracing::warn!("event not published: {e}"),
        }
    }

    /// The settings it runs with.
    pub fn config(&self) -> &StreamConfig {
        &self.shared.config
    }

    /// Hands an RGBA frame to the encoder without waiting. A frame still
    /// waiting from before is replaced: the newest always wins.
    pub fn submit_rgba(&self, width: u32, height: u32, rgba: Vec<u8>) {
        if rgba.len() != (width * height * 4) as usize {
            tracing::warn!(
                "stream frame of {} bytes is not {width}×{height} RGBA",
                rgba.len()
            );
            return;
        }
        let (lock, wake) = &*self.pending;
        let mut p = lock.lock().unwrap_or_else(|e| e.into_inner());
        let replaced = p.frame.replace(RawFrame {
            width,
            height,
            rgba,
        });
        drop(p);
        wake.notify_one();
        // Freed outside the lock, which the encoder waits on.
        drop(replaced);
    }

    /// Publishes a frame already encoded as JPEG.
    pub fn submit_jpeg(&self, jpeg: Vec<u8>) {
        let seq = self.seq.fetch_add(1, Ordering::Relaxed) + 1;
        publish(&self.shared, seq, jpeg);
    }

    /// Publishes the latest sonar fan (RGBA, tightly packed) for
    /// `/sonar.jpg`, encoded here at the stream's JPEG quality: a sonar
    /// pings at about 10 Hz, and a fan is a few hundred pixels across.
    pub fn submit_sonar_rgba(&self, width: u32, height: u32, rgba: &[u8]) {
        match encode_jpeg(rgba, width, height, self.shared.config.quality) {
            Ok(jpeg) => {
                self.shared.sonar.send_replace(Some(Arc::new(jpeg)));
            }
            Err(e) => tracing::warn!("sonar picture not published: {e}"),
        }
    }

    /// Publishes the latest telemetry to every viewer.
    pub fn publish_telemetry(&self, snapshot: &TelemetrySnapshot) {
        match serde_json::to_string(snapshot) {
            Ok(json) => {
                self.shared.telemetry.send_replace(Some(Arc::new(json)));
            }
            Err(e) => tracing::warn!("telemetry not published: {e}"),
        }
    }

    /// MJPEG viewers connected now.
    pub fn viewers(&self) -> usize {
        self.shared.config.max_clients - self.shared.viewers.available_permits()
    }

    /// Frames encoded and published so far.
    pub fn frames_encoded(&self) -> u64 {
        self.shared.frames_encoded.load(Ordering::Relaxed)
    }
}

impl Drop for Stream {
    fn drop(&mut self) {
        {
            let (lock, wake) = &*self.pending;
            lock.lock().unwrap_or_else(|e| e.into_inner()).stop = true;
            wake.notify_all();
        }
        if let Some(s) = self.shutdown.take() {
            let _ = s.send(());
        }
        for handle in [self.encoder.take(), self.server.take()]
            .into_iter()
            .flatten()
        {
            let _ = handle.join();
        }
    }
}

/// Encodes an RGBA frame as baseline JPEG (4:2:0) at `quality`.
pub fn encode_jpeg(rgba: &[u8], width: u32, height: u32, quality: u8) -> Result<Vec<u8>, String> {
    let w = u16::try_from(width).map_err(|_| format!("width {width} too large for JPEG"))?;
    let h = u16::try_from(height).map_err(|_| format!("height {height} too large for JPEG"))?;
    let mut out = Vec::with_capacity((width * height / 4) as usize);
    let mut encoder = jpeg_encoder::Encoder::new(&mut out, quality);
    encoder.set_sampling_factor(jpeg_encoder::SamplingFactor::F_2_2);
    encoder
        .encode(rgba, w, h, jpeg_encoder::ColorType::Rgba)
        .map_err(|e| e.to_string())?;
    Ok(out)
}

fn encode_loop(pending: &(Mutex<Pending>, Condvar), shared: &Shared) {
    let (lock, wake) = pending;
    let mut seq = 0u64;
    loop {
        let frame = {
            let mut p = lock.lock().unwrap_or_else(|e| e.into_inner());
            loop {
                if p.stop {
                    return;
                }
                if let Some(f) = p.frame.take() {
                    break f;
                }
                p = wake.wait(p).unwrap_or_else(|e| e.into_inner());
            }
        };
        match encode_jpeg(
            &frame.rgba,
            frame.width,
            frame.height,
            shared.config.quality,
        ) {
            Ok(jpeg) => {
                seq += 1;
                publish(shared, seq, jpeg);
            }
            Err(e) => tracing::warn!("frame not encoded: {e}"),
        }
    }
}

fn publish(shared: &Shared, seq: u64, jpeg: Vec<u8>) {
    shared.frames.send_replace(Some(Arc::new(Jpeg {
        seq,
        bytes: Bytes::from(jpeg),
    })));
    shared.frames_encoded.fetch_add(1, Ordering::Relaxed);
}

/// The process's soft limit on open file descriptors, where the system
/// says (`/proc/self/limits` on Linux; elsewhere `None`).
fn descriptor_limit() -> Option<usize> {
    let limits = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = limits.lines().find(|l| l.starts_with("Max open files"))?;
    line.split_whitespace().nth(3)?.parse().ok()
}

/// A fresh 128-bit token from the operating system's generator, as hex.
pub(crate) fn new_token() -> Result<String, StreamError> {
    let mut bytes = [0u8; 16];
    getrandom::fill(&mut bytes).map_err(|e| StreamError::Start(format!("no randomness: {e}")))?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}
