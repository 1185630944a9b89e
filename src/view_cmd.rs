//! `roview view`: a scenario played back in a window in real time, from the
//! chosen camera; L toggles the lamps, Esc closes. The sim steps at its fixed rate from the scenario's
//! commands; the wall clock only decides how many steps each frame takes
//! (the sim itself never reads it). In debug builds the shaders reload
//! from `shaders/` when a file there changes, keeping the last good
//! pipelines when an edit does not compile.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use roview_dive::{CameraKind, Dive, DiveSetup, StreamFeed, write_rgba_png};
use roview_render::{Presented, WindowRenderer};
use roview_sim::Scenario;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use crate::app_error::AppError;
use crate::live::{StreamOptions, start_stream};

/// What the user asked for.
pub struct ViewArgs {
    /// The scenario.
    pub scenario: PathBuf,
    /// Camera.
    pub camera: CameraKind,
    /// Close after this many presented frames (scripts and tests).
    pub frames: Option<u64>,
    /// Window size, px.
    pub size: (u32, u32),
    /// Write the last presented frame, read back from the window's own
    /// swapchain, to this PNG (with `frames`).
    pub screenshot: Option<PathBuf>,
    /// Serve the instructor's stream too: the mirror camera renders on the
    /// window's device at the stream's cadence, whatever the window's
    /// frame rate.
    pub stream: Option<StreamOptions>,
}

/// Frames after which the memory baseline is taken: pipelines compiled,
/// meshes uploaded, the swapchain's images made.
const MEMORY_BASELINE_FRAMES: u64 = 100;

/// This process's resident memory, MB (Linux's `/proc`; `None` elsewhere).
pub fn resident_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

struct App {
    args: ViewArgs,
    dive: Dive,
    window: Option<Arc<Window>>,
    renderer: Option<WindowRenderer>,
    started: Option<Instant>,
    last: Option<Instant>,
    presented: u64,
    /// Resident memory once the first frames are out (caches warm), MB.
    rss_at_baseline_mb: Option<f64>,
    error: Option<AppError>,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: AppError) {
        self.error = Some(e);
        event_loop.exit();
    }

    /// The dive's fixed steps for the wall time since the last frame.
    fn advance(&mut self) -> Result<(), AppError> {
        let now = Instant::now();
        let frame = self.last.map_or(Duration::ZERO, |t| now - t);
        self.last = Some(now);
        if let Some(r) = &self.renderer {
            self.dive.take_stream_pictures_from(r, self.args.camera);
        }
        let lent = self.renderer.as_ref().map(|r| &r.renderer);
        self.dive.advance(frame, None, lent)?;
        Ok(())
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        if let Err(e) = self.advance() {
            return self.fail(event_loop, e);
        }
        let Some(renderer) = self.renderer.as_mut() else {
            return;
        };
        if let Some(Err(e)) = renderer.renderer.reload_if_changed() {
            tracing::warn!("shader reload failed, keeping the last good pipelines: {e}");
        }
        let scene = self.dive.scene(self.args.camera);
        let mirror = self.dive.take_window_copy();
        match renderer.present_mirrored(&scene, None, mirror) {
            Ok(Presented::Shown { .. }) => {
                self.presented += 1;
                if self.presented == MEMORY_BASELINE_FRAMES {
                    self.rss_at_baseline_mb = resident_mb();
                }
            }
            Ok(Presented::Skipped) => {}
            Err(e) => return self.fail(event_loop, e.into()),
        }
        if let Some(n) = self.args.frames {
            if self.args.screenshot.is_some()
                && self.presented + 1 == n
                && let Err(e) = renderer.read_next_frame()
            {
                return self.fail(event_loop, e.into());
            }
            if self.presented >= n {
                if let (Some(path), Some(frame)) =
                    (&self.args.screenshot, renderer.take_read_frame())
                    && let Err(e) = write_rgba_png(path, &frame)
                {
                    return self.fail(event_loop, e.into());
                }
                event_loop.exit();
                return;
            }
        }
        if let Some(w) = &self.window {
            w.request_redraw();
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let (w, h) = self.args.size;
        let attributes = Window::default_attributes()
            .with_title(format!("ROView — {}", self.args.scenario.display()))
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let (window, renderer) = match crate::windowing::open(event_loop, attributes) {
            Ok(opened) => opened,
            Err(e) => return self.fail(event_loop, e),
        };
        self.renderer = Some(renderer);
        self.started = Some(Instant::now());
        window.request_redraw();
        self.window = Some(window);
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        logical_key: Key::Named(NamedKey::Escape),
                        state: ElementState::Pressed,
                        ..
                    },
                ..
            } => event_loop.exit(),
            WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        logical_key: Key::Character(c),
                        state: ElementState::Pressed,
                        repeat: false,
                        ..
                    },
                ..
            } if c.eq_ignore_ascii_case("l") => {
                // The viewer's own switch: the scenario's commands still
                // say what the survey scores.
                let shown = self.dive.lights_shown();
                self.dive.builder_mut().override_lights(Some(!shown));
            }
            WindowEvent::Resized(size) => {
                if let Some(r) = self.renderer.as_mut() {
                    r.resize(size.width, size.height);
                }
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => {}
        }
    }
}

/// `roview view`.
pub fn run(args: ViewArgs) -> Result<(), AppError> {
    let scenario = Scenario::load(&args.scenario)?;
    let feed = match &args.stream {
        Some(o) => {
            let (stream, options) = start_stream(o)?;
            Some(StreamFeed::new(stream, options))
        }
        None => None,
    };
    let setup = DiveSetup {
        feed,
        ..DiveSetup::quiet(args.scenario.display().to_string())
    };
    let dive = Dive::of_scenario(&scenario, setup)?;
    let event_loop = EventLoop::new()
        .map_err(|e| AppError::Window(format!("no window system to open a window on: {e}")))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App {
        args,
        dive,
        window: None,
        renderer: None,
        started: None,
        last: None,
        presented: 0,
        rss_at_baseline_mb: None,
        error: None,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| AppError::Window(format!("the window loop failed: {e}")))?;
    if let Some(e) = app.error {
        return Err(e);
    }
    if let Some(r) = app.dive.results() {
        println!(
            "survey: {} of {} captured, {} points, grade {:?}",
            r.captured, r.total, r.score, r.grade
        );
    }
    let elapsed = app.started.map_or(Duration::ZERO, |t| t.elapsed());
    let fps = app.presented as f64 / elapsed.as_secs_f64().max(1e-9);
    println!(
        "presented {} frames in {:.1} s ({fps:.1} fps), sim at {:.2} s",
        app.presented,
        elapsed.as_secs_f64(),
        app.dive.sim().time_s()
    );
    // What a soak check reads: memory must stay flat over a long session.
    if let (Some(base), Some(end)) = (app.rss_at_baseline_mb, resident_mb()) {
        println!(
            "resident memory: {base:.1} MB after {MEMORY_BASELINE_FRAMES} frames, {end:.1} MB after {} ({:+.1} MB)",
            app.presented,
            end - base
        );
    }
    Ok(())
}
