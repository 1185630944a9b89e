//! The headless runner: scenario or command log in, telemetry, results and
//! the command log out, through the library's [`Dive`]; this front end
//! keeps the progress bar, the signals and the stream's linger.

use std::fs::File;
use std::io::{BufReader, IsTerminal};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use roview_dive::{Dive, DiveSetup, FeedOptions, Outcome, StreamFeed};
use roview_render::Renderer;
use roview_sim::{InputLog, Scenario};
use roview_stream::Stream;

use crate::app_error::AppError;
use crate::live::{StreamOptions, start_stream};

/// SIGINT and SIGTERM while a headless run goes: the signal's number,
/// 0 while none came. The run checks it between steps.
#[derive(Clone)]
pub(crate) struct Interrupt(Arc<AtomicUsize>);

impl Interrupt {
    /// Catches SIGINT and SIGTERM from now on; a second one of either while
    /// the first is being handled ends the process at once, for a run
    /// stuck somewhere that does not check.
    pub(crate) fn install() -> Self {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let signal = Arc::new(AtomicUsize::new(0));
        let seen = Arc::new(AtomicBool::new(false));
        for sig in [SIGINT, SIGTERM] {
            // Registered first so it sees the flag before the second
            // signal sets it: the order signal-hook documents.
            let hooks =
                signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, seen.clone())
                    .and_then(|_| signal_hook::flag::register(sig, seen.clone()))
                    .and_then(|_| {
                        signal_hook::flag::register_usize(sig, signal.clone(), sig as usize)
                    });
            if let Err(e) = hooks {
                tracing::warn!("signal {sig} not caught, a kill loses the outputs: {e}");
            }
        }
        Self(signal)
    }

    pub(crate) fn signal(&self) -> Option<i32> {
        match self.0.load(Ordering::Relaxed) {
            0 => None,
            s => Some(s as i32),
        }
    }
}

/// The photographs' size, px: the stream's default 960×540.
const GALLERY_PX: (u32, u32) = (960, 540);

/// What `roview headless` was asked for besides the scenario.
pub struct HeadlessOptions {
    /// Render: the gallery and, with a stream, its pictures.
    pub render: bool,
    /// Serve the instructor's stream.
    pub stream: Option<StreamOptions>,
    /// How long the stream keeps serving the last frame and the results
    /// after the dive ends (Ctrl-C ends it sooner).
    pub linger: Duration,
    /// Carry the imaging sonar (its fan on the stream).
    pub sonar: bool,
    /// Add the dive to this trainee's record.
    pub trainee: Option<String>,
}

/// `roview headless --scenario FILE --out DIR [--render] [--stream …]`.
pub fn run_scenario(
    scenario_path: &Path,
    out: &Path,
    options: HeadlessOptions,
) -> Result<(), AppError> {
    let scenario = Scenario::load(scenario_path)?;
    // One renderer for the gallery and the stream's mirror camera.
    let renderer = options.render.then(Renderer::new_headless).transpose()?;
    let stream = options.stream.map(|o| start_stream(&o)).transpose()?;
    let world = InputLog::from_scenario(&scenario);
    let name = scenario_path.display().to_string();
    let run = Run {
        source: &name,
        out,
        renderer: renderer.as_ref(),
        stream,
        linger: options.linger,
        sonar: options.sonar,
        trainee: options.trainee,
    };
    execute(world, run)
}

/// `roview replay --log FILE --out DIR`.
pub fn replay(log_path: &Path, out: &Path) -> Result<(), AppError> {
    let name = log_path.display().to_string();
    let file = File::open(log_path).map_err(|source| AppError::Io {
        context: format!("cannot open {name}"),
        source,
    })?;
    let too_big = file
        .metadata()
        .is_ok_and(|m| m.len() > roview_sim::validation::MAX_LOG_BYTES);
    if too_big {
        return Err(AppError::Log(roview_sim::InputLogError {
            file: name,
            line: 0,
            message: format!(
                "the log is larger than the {}-byte limit",
                roview_sim::validation::MAX_LOG_BYTES
            ),
        }));
    }
    // Read through a bound too: a pipe or a device has no length.
    let bounded = std::io::Read::take(file, roview_sim::validation::MAX_LOG_BYTES);
    let log = InputLog::read(BufReader::new(bounded), &name)?;
    let run = Run {
        source: &name,
        out,
        renderer: None,
        stream: None,
        linger: Duration::ZERO,
        sonar: false,
        trainee: None,
    };
    execute(log, run)
}

/// Where a headless run's dive comes from and goes.
struct Run<'a> {
    source: &'a str,
    out: &'a Path,
    renderer: Option<&'a Renderer>,
    stream: Option<(Arc<Stream>, FeedOptions)>,
    linger: Duration,
    sonar: bool,
    trainee: Option<String>,
}

/// Flies `world` to its end (or a signal) as fast as the machine allows,
/// writing the outputs to `out`; then keeps the stream, if any, serving
/// the last frame and the results for `linger`.
fn execute(world: InputLog, run: Run<'_>) -> Result<(), AppError> {
    let Run {
        source,
        out,
        renderer,
        stream,
        linger,
        sonar,
        trainee,
    } = run;
    let interrupt = Interrupt::install();
    let progress = Progress::new(world.steps);
    let setup = DiveSetup {
        dir: Some(out.to_path_buf()),
        telemetry_csv: true,
        gallery_px: renderer.map(|_| GALLERY_PX),
        feed: stream.as_ref().map(|(s, o)| StreamFeed::new(s.clone(), *o)),
        sonar,
        ..DiveSetup::quiet(source)
    };
    let mut dive = Dive::new(world, setup)?;
    let wall = Instant::now();
    while !dive.is_over() {
        if interrupt.signal().is_some() {
            dive.end(Outcome::Interrupted);
            break;
        }
        dive.step(None, renderer)?;
        progress.tick(dive.sim().step_index());
    }
    progress.finish();
    let results = dive.finish(renderer)?;
    if let Some(trainee) = &trainee {
        crate::record_cmd::save(&results, trainee, Some(out));
    }
    let wall_s = wall.elapsed().as_secs_f64();
    let summary = &results.summary;
    tracing::info!(
        "ran {} steps ({:.1} s simulated) in {:.2} s: {:.0}x real time",
        summary.steps,
        summary.sim_time_s,
        wall_s,
        summary.sim_time_s / wall_s.max(1e-9)
    );
    if let Some((stream, _)) = &stream {
        linger_on(stream, linger, &interrupt);
    }
    match (results.outcome, dive.sim_error(), interrupt.signal()) {
        (Outcome::NonFinite, Some(e), _) => Err(AppError::NonFinite(e.clone())),
        (Outcome::Interrupted, _, Some(signal)) => Err(AppError::Interrupted(signal)),
        _ => Ok(()),
    }
}

/// Keeps the stream serving the dive's last frame and its results for
/// `linger`, or until SIGINT/SIGTERM: the instructor keeps the picture
/// and the result after a headless run ends.
fn linger_on(stream: &Stream, linger: Duration, interrupt: &Interrupt) {
    if linger.is_zero() {
        return;
    }
    tracing::info!(
        "the dive is over; the stream stays up for {:.0} s (Ctrl-C ends it) with {} viewers",
        linger.as_secs_f64(),
        stream.viewers()
    );
    let until = Instant::now() + linger;
    while Instant::now() < until && interrupt.signal().is_none() {
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// A progress bar on a terminal; a log line every 10% elsewhere, on runs
/// long enough to want one.
struct Progress {
    bar: Option<ProgressBar>,
    total: u64,
    tenth: u64,
}

impl Progress {
    const LONG_RUN_STEPS: u64 = 24_000;

    fn new(total: u64) -> Self {
        let long = total >= Self::LONG_RUN_STEPS;
        let bar = (long && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::new(total);
            if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} steps {eta}") {
                bar.set_style(style);
            }
            bar
        });
        let tenth = if long && bar.is_none() { total / 10 } else { 0 };
        Self { bar, total, tenth }
    }

    fn tick(&self, step: u64) {
        if let Some(bar) = &self.bar {
            if step.is_multiple_of(240) {
                bar.set_position(step);
            }
        } else if self.tenth > 0 && step.is_multiple_of(self.tenth) {
            tracing::info!("{}% ({step}/{} steps)", step * 100 / self.total, self.total);
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
