//! The headless runner: scenario or command log in, telemetry, results and
//! the command log out.

use std::fs::File;
use std::io::{BufReader, BufWriter, IsTerminal, Write};
use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use std::cell::RefCell;

use roview_sim::{Command, InputLog, Scenario, Sim, SimError, Telemetry, run_driven, run_observed};

use crate::live::{Live, StreamOptions};
use crate::survey::{Gallery, Survey};
use roview_render::Renderer;

/// Why a headless run failed, with the exit code it maps to.
#[derive(Debug, thiserror::Error)]
pub enum HeadlessError {
    /// The scenario file is unusable (exit 2).
    #[error("{0}")]
    Scenario(#[from] roview_sim::ScenarioError),
    /// The command log is unusable (exit 2).
    #[error("{0}")]
    Log(#[from] roview_sim::InputLogError),
    /// The physics went non-finite (exit 3); outputs up to it are written.
    #[error("{0}")]
    Sim(SimError),
    /// The renderer could not start or draw (exit 1).
    #[error("{0}")]
    Render(String),
    /// The stream could not start (exit 1).
    #[error("{0}")]
    Stream(String),
    /// Options that do not go together (exit 2).
    #[error("{0}")]
    Usage(String),
    /// Writing the outputs failed (exit 1).
    #[error("{context}: {source}")]
    Io {
        /// What was being written.
        context: String,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl HeadlessError {
    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Scenario(_) | Self::Log(_) | Self::Usage(_) => 2,
            Self::Sim(_) => 3,
            Self::Io { .. } | Self::Render(_) | Self::Stream(_) => 1,
        }
    }
}

fn io(context: impl Into<String>) -> impl FnOnce(std::io::Error) -> HeadlessError {
    let context = context.into();
    move |source| HeadlessError::Io { context, source }
}

/// `roview headless --scenario FILE --out DIR [--render] [--stream …]`.
pub fn run_scenario(
    scenario_path: &Path,
    out: &Path,
    render: bool,
    stream: Option<StreamOptions>,
) -> Result<(), HeadlessError> {
    let scenario = Scenario::load(scenario_path)?;
    let log = InputLog::from_scenario(&scenario);
    // One renderer for the gallery and the stream's mirror camera.
    let renderer = render
        .then(|| Renderer::new_headless().map_err(|e| HeadlessError::Render(e.to_string())))
        .transpose()?;
    let live = stream
        .map(|o| Live::start(o, &scenario, true))
        .transpose()?;
    execute(
        &log,
        &scenario_path.display().to_string(),
        out,
        live,
        (Some(&scenario), renderer.as_ref()),
    )
}

/// `roview replay --log FILE --out DIR`.
pub fn replay(log_path: &Path, out: &Path) -> Result<(), HeadlessError> {
    let name = log_path.display().to_string();
    let file = File::open(log_path).map_err(io(format!("cannot open {name}")))?;
    let log = InputLog::read(BufReader::new(file), &name)?;
    execute(&log, &name, out, None, (None, None))
}

fn execute(
    log: &InputLog,
    source: &str,
    out: &Path,
    mut live: Option<Live>,
    (scenario, renderer): (Option<&Scenario>, Option<&Renderer>),
) -> Result<(), HeadlessError> {
    let mut gallery = renderer
        .zip(scenario)
        .map(|(r, s)| Gallery::new(r, s, out.join("gallery")));
    std::fs::create_dir_all(out).map_err(io(format!("cannot create {}", out.display())))?;
    let log_path = out.join("inputs.log");
    let file =
        File::create(&log_path).map_err(io(format!("cannot write {}", log_path.display())))?;
    log.write(BufWriter::new(file))
        .map_err(io(format!("cannot write {}", log_path.display())))?;

    let csv_path = out.join("telemetry.csv");
    let file =
        File::create(&csv_path).map_err(io(format!("cannot write {}", csv_path.display())))?;
    let mut csv = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(BufWriter::new(file));
    csv.write_record(Telemetry::COLUMNS)
        .map_err(|e| csv_error(&csv_path, e))?;

    let progress = Progress::new(log.steps);
    let wall = Instant::now();
    let mut step = 0u64;
    // The survey is read by the autopilot before each step and fed the
    // shutter after it.
    let survey: RefCell<Option<Survey>> = RefCell::new(None);
    let on_step = |sim: &Sim, command: &Command, row: &Telemetry| {
        step += 1;
        progress.tick(step);
        csv.serialize(row).map_err(|e| csv_error(&csv_path, e))?;
        let mut survey = survey.borrow_mut();
        let survey = survey.get_or_insert_with(|| Survey::of(sim, scenario));
        if command.capture {
            let new = survey.shutter(sim);
            if let Some(g) = gallery.as_mut()
                && !new.is_empty()
            {
                g.snapshot(sim, row, &new)?;
            }
        }
        match live.as_mut() {
            Some(l) => l.after_step(sim, row, renderer, survey.progress(sim.time_s())),
            None => Ok(()),
        }
    };
    let autopilot = scenario.is_some_and(|s| s.mission.autopilot);
    let (summary, sim_error) = if autopilot {
        let drive = |sim: &Sim| {
            survey
                .borrow_mut()
                .get_or_insert_with(|| Survey::of(sim, scenario))
                .drive(sim)
        };
        let (summary, error, flown) = run_driven(&log.config, log.steps, drive, on_step)?;
        // The log of what the autopilot did replays the dive exactly.
        let file =
            File::create(&log_path).map_err(io(format!("cannot write {}", log_path.display())))?;
        flown
            .write(BufWriter::new(file))
            .map_err(io(format!("cannot write {}", log_path.display())))?;
        (summary, error)
    } else {
        run_observed(log, on_step)?
    };
    let survey = survey.into_inner();
    if let Some(l) = &live {
        tracing::info!("stream closing with {} viewers connected", l.viewers());
    }
    progress.finish();
    csv.flush()
        .map_err(io(format!("cannot write {}", csv_path.display())))?;
    let wall_s = wall.elapsed().as_secs_f64();
    tracing::info!(
        "ran {} steps ({:.1} s simulated) in {:.2} s: {:.0}x real time",
        summary.steps,
        summary.sim_time_s,
        wall_s,
        summary.sim_time_s / wall_s.max(1e-9)
    );

    let mut results = serde_json::to_value(&summary).unwrap_or_default();
    let mission = survey.as_ref().and_then(|s| s.results(summary.sim_time_s));
    let report = survey.as_ref().and_then(Survey::autopilot_report);
    if let Some(map) = results.as_object_mut() {
        if let Some(m) = mission {
            map.insert(
                "mission".into(),
                serde_json::to_value(&m).unwrap_or_default(),
            );
        }
        if let Some(r) = report {
            map.insert(
                "autopilot".into(),
                serde_json::to_value(&r).unwrap_or_default(),
            );
        }
        map.insert("source".into(), source.into());
        let outcome = if sim_error.is_some() {
            "non_finite"
        } else {
            "completed"
        };
        map.insert("outcome".into(), outcome.into());
    }
    let results_path = out.join("results.json");
    let mut file = File::create(&results_path)
        .map_err(io(format!("cannot write {}", results_path.display())))?;
    serde_json::to_writer_pretty(&mut file, &results)
        .map_err(std::io::Error::from)
        .and_then(|()| file.write_all(b"\n"))
        .map_err(io(format!("cannot write {}", results_path.display())))?;
    match sim_error {
        Some(e) => Err(HeadlessError::Sim(e)),
        None => Ok(()),
    }
}

fn csv_error(path: &Path, e: csv::Error) -> HeadlessError {
    HeadlessError::Io {
        context: format!("cannot write {}", path.display()),
        source: e.into(),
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
