//! `roview`: the ROView simulator binary.
//!
//! With no subcommand it is the game: the launch menu in a window (or
//! `--scenario FILE` to dive straight away). The subcommands are the
//! tools: `roview headless` runs a scenario file to its end as fast as the
//! machine allows, `roview replay` re-runs a command log bit for bit,
//! `render`, `view` and `vessels` draw and inspect.

mod app_error;
mod classroom_cmd;
mod game;
mod headless;
mod live;
mod record_cmd;
mod render_cmd;
mod vessels_cmd;
mod view_cmd;
mod windowing;
mod x11_pixels;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// A pilot-training simulator for light inspection-class ROVs.
#[derive(Parser)]
#[command(name = "roview", version, about, long_about = None, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Commands>,
    /// Dive this scenario straight away (no menu). Given more than once,
    /// the dives follow one another: "Fly again" on a dive's results flies
    /// the next.
    #[arg(long, value_name = "FILE")]
    scenario: Vec<PathBuf>,
    /// On a dive's results, go on to the next dive by itself after this
    /// many seconds (an unattended rota; scripts and tests).
    #[arg(long, value_name = "S")]
    next_dive_after_s: Option<f64>,
    /// Press the launch menu's Dive at once: its saved choices of vessel,
    /// water, fouling and current.
    #[arg(long, conflicts_with = "scenario")]
    dive: bool,
    /// Open a saved dive's results screen (a dive's folder, with its
    /// results.json and gallery) instead of the menu.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["scenario", "dive"])]
    results: Option<PathBuf>,
    /// Quit cleanly after this many seconds (scripts and tests).
    #[arg(long, value_name = "S")]
    quit_after_s: Option<f64>,
    /// With --quit-after-s: write the last frame shown, read back from the
    /// window, to this PNG.
    #[arg(long, value_name = "F.png", requires = "quit_after_s")]
    screenshot: Option<PathBuf>,
    /// Window size, px.
    #[arg(long, value_name = "WxH", default_value = "1280x720", value_parser = render_cmd::parse_size)]
    size: (u32, u32),
    /// Add every dive to this trainee's record (`roview progress` lists
    /// it).
    #[arg(long, value_name = "NAME", value_parser = record_cmd::parse_trainee_name)]
    trainee: Option<String>,
    #[command(flatten)]
    stream: live::StreamArgs,
}

#[derive(Subcommand)]
enum Commands {
    /// Run a scenario file to its end without a window, as fast as the
    /// machine allows. Writes DIR/telemetry.csv (one row per fixed step),
    /// DIR/results.json (the summary) and DIR/inputs.log (the command log,
    /// for `roview replay`). Exit code 2 for a bad scenario, 3 when the
    /// physics state goes non-finite.
    Headless {
        /// The scenario (TOML; the README documents its sections).
        #[arg(long, value_name = "FILE")]
        scenario: PathBuf,
        /// Folder for the outputs (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Pace the run to real time (for watching) instead of flat out.
        #[arg(long)]
        realtime: bool,
        /// With a stream: keep serving the last frame and the results this
        /// long after the dive ends, s (Ctrl-C ends it sooner; 0 stops at
        /// once), 0–86400.
        #[arg(long, value_name = "S", default_value_t = 300.0, value_parser = parse_linger_s)]
        stream_linger_s: f64,
        /// Add the dive to this trainee's record (the user's data folder,
        /// or $ROVIEW_DATA_DIR): `roview progress` lists it.
        #[arg(long, value_name = "NAME", value_parser = record_cmd::parse_trainee_name)]
        trainee: Option<String>,
        #[command(flatten)]
        stream: live::StreamArgs,
    },
    /// Render one moment of a scenario headless to a PNG: the pilot's view,
    /// a chase or an orbit camera, or the fouling-mask and range tool views.
    Render {
        /// The scenario.
        #[arg(long, value_name = "FILE")]
        scenario: PathBuf,
        /// The PNG to write.
        #[arg(long, value_name = "F.png")]
        out: PathBuf,
        /// Image size.
        #[arg(long, value_name = "WxH", default_value = "960x540", value_parser = render_cmd::parse_size)]
        size: (u32, u32),
        /// Simulation time of the moment, s.
        #[arg(long, value_name = "T", default_value_t = 0.0)]
        at_s: f64,
        /// Camera.
        #[arg(long, value_enum, default_value_t = render_cmd::CameraArg::Fpv)]
        camera: render_cmd::CameraArg,
        /// View: final, fouling-mask (R macro, G slime, B underwater hull),
        /// range (16-bit grey, centimetres) or sonar (the forward-looking
        /// imaging sonar's fan from the vehicle).
        #[arg(long, value_enum, default_value_t = render_cmd::ViewKind::Final)]
        view: render_cmd::ViewKind,
    },
    /// Play a scenario back in a window in real time from a camera (Esc
    /// closes). Debug builds reload the shaders from shaders/ as they are
    /// edited, keeping the last good ones when an edit does not compile.
    View {
        /// The scenario.
        #[arg(long, value_name = "FILE")]
        scenario: PathBuf,
        /// Camera.
        #[arg(long, value_enum, default_value_t = render_cmd::CameraArg::Fpv)]
        camera: render_cmd::CameraArg,
        /// Window size.
        #[arg(long, value_name = "WxH", default_value = "960x540", value_parser = render_cmd::parse_size)]
        size: (u32, u32),
        /// Close after this many frames (for scripts), printing the frame rate.
        #[arg(long, value_name = "N")]
        frames: Option<u64>,
        /// With --frames: write the last frame, read back from the window
        /// itself, to this PNG.
        #[arg(long, value_name = "F.png", requires = "frames")]
        screenshot: Option<PathBuf>,
        #[command(flatten)]
        stream: live::StreamArgs,
    },
    /// List the installed vessels (assets/vessels, or $ROVIEW_ASSETS/vessels)
    /// with their component counts; check a new vessel file; export a
    /// vessel to glTF for any 3D viewer.
    Vessels {
        /// Print JSON for scripts: name, dimensions, block coefficient and
        /// the components with category and position.
        #[arg(long)]
        json: bool,
        /// Validate a vessel description file (exit 2 naming file, line and
        /// field when it is wrong).
        #[arg(long, value_name = "FILE", conflicts_with = "export")]
        check: Option<PathBuf>,
        /// Export the named vessel as binary glTF (.glb): y up, design
        /// waterline at y = 0, the hull as its own closed mesh.
        #[arg(long, value_name = "NAME")]
        export: Option<String>,
        /// Where to write the export (default NAME.glb).
        #[arg(long, value_name = "F.glb", requires = "export")]
        out: Option<PathBuf>,
    },
    /// Show up to eight trainees' runs on one page, each from its own
    /// simulator's stream (the URL its run printed, token and all): the
    /// picture, the plan view and the state. Serves until Ctrl-C.
    Classroom {
        /// A trainee's stream, e.g. http://10.0.0.7:8090/?token=…; once
        /// per trainee, 1–8.
        #[arg(long = "trainee", value_name = "URL", required = true, value_parser = parse_trainee)]
        trainees: Vec<String>,
        /// Where the classroom page listens (off loopback it takes a
        /// token of its own, printed with the URL).
        #[arg(long, value_name = "ADDR", default_value = "127.0.0.1:8095")]
        bind: std::net::SocketAddr,
    },
    /// List the trainees' recorded dives: each dive's drill or scenario,
    /// time, grade, whether it passed its marks and which failed.
    Progress {
        /// Only this trainee's dives.
        #[arg(long, value_name = "NAME")]
        trainee: Option<String>,
        /// JSON for scripts: every dive with all its metrics.
        #[arg(long, conflicts_with = "csv")]
        json: bool,
        /// CSV: a row per dive and metric.
        #[arg(long)]
        csv: bool,
        /// The record to read (default: the user's data folder's).
        #[arg(long, value_name = "FILE")]
        record: Option<PathBuf>,
    },
    /// Re-run a command log (a run's inputs.log) and write the same outputs
    /// again; the telemetry is identical bit for bit on the same build.
    Replay {
        /// The command log to replay.
        #[arg(long, value_name = "FILE")]
        log: PathBuf,
        /// Folder for the outputs (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
}

/// Parses `--trainee`: a stream's http:// URL.
fn parse_trainee(s: &str) -> Result<String, String> {
    roview_stream::check_trainee_url(s).map(|()| s.to_string())
}

/// Parses `--stream-linger-s`: finite, 0–86400 s.
fn parse_linger_s(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| "must be a number of seconds")?;
    if !(v.is_finite() && (0.0..=86_400.0).contains(&v)) {
        return Err("must be 0..=86400 s".into());
    }
    Ok(v)
}

fn main() -> ExitCode {
    let started = std::time::Instant::now();
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_target(false)
        .init();
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Commands::Headless {
            scenario,
            out,
            realtime,
            stream_linger_s,
            trainee,
            stream,
        }) => match (stream.options(realtime), realtime) {
            (Ok(None), true) => Err(app_error::AppError::Usage(
                "--realtime goes with --stream ADDR or --stream-bind ADDR".into(),
            )),
            (Ok(options), _) => headless::run_scenario(
                &scenario,
                &out,
                headless::HeadlessOptions {
                    render: stream.render,
                    sonar: stream.sonar,
                    stream: options,
                    linger: std::time::Duration::from_secs_f64(stream_linger_s),
                    trainee,
                },
            ),
            (Err(e), _) => Err(e),
        },
        Some(Commands::Replay { log, out }) => headless::replay(&log, &out),
        Some(Commands::Classroom { trainees, bind }) => classroom_cmd::run(bind, &trainees),
        Some(Commands::Progress {
            trainee,
            json,
            csv,
            record,
        }) => {
            let format = match (json, csv) {
                (true, _) => record_cmd::ProgressFormat::Json,
                (_, true) => record_cmd::ProgressFormat::Csv,
                _ => record_cmd::ProgressFormat::Table,
            };
            record_cmd::progress(trainee.as_deref(), format, record)
        }
        Some(Commands::Render {
            scenario,
            out,
            size,
            at_s,
            camera,
            view,
        }) => render_cmd::run(&render_cmd::RenderArgs {
            scenario,
            out,
            size,
            at_s,
            camera,
            view,
        }),
        Some(Commands::View {
            scenario,
            camera,
            size,
            frames,
            screenshot,
            stream,
        }) => stream.options(false).and_then(|stream| {
            view_cmd::run(view_cmd::ViewArgs {
                scenario,
                camera: camera.into(),
                frames,
                size,
                screenshot,
                stream,
            })
        }),
        Some(Commands::Vessels {
            json,
            check,
            export,
            out,
        }) => {
            let args = vessels_cmd::VesselsArgs {
                json,
                check,
                export,
                out,
            };
            match vessels_cmd::run(&args) {
                Ok(()) => Ok(()),
                Err(e) => {
                    tracing::error!("{e}");
                    return ExitCode::from(e.exit_code());
                }
            }
        }
        None => cli.stream.options(false).and_then(|stream| {
            game::run(game::GameArgs {
                scenarios: cli.scenario,
                next_dive_after_s: cli.next_dive_after_s,
                dive: cli.dive,
                results: cli.results,
                quit_after_s: cli.quit_after_s,
                screenshot: cli.screenshot,
                size: cli.size,
                trainee: cli.trainee,
                stream,
                started,
            })
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            tracing::error!("{e:#}");
            ExitCode::from(e.exit_code())
        }
    }
}
