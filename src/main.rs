//! `roview`: the ROView simulator binary.
//!
//! Today it runs headless: `roview headless` runs a scenario file to its
//! end as fast as the machine allows and `roview replay` re-runs a command
//! log bit for bit. The game window (a later issue) will start when no
//! subcommand is given; until then that prints this help.

mod headless;
mod live;
mod render_cmd;
mod scene_view;
mod vessels_cmd;
mod view_cmd;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// A pilot-training simulator for light inspection-class ROVs.
#[derive(Parser)]
#[command(name = "roview", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Commands>,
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
        /// Serve the instructor's stream on this loopback address (e.g.
        /// 127.0.0.1:8090; port 0 picks one): the viewer page, MJPEG,
        /// telemetry. The URL is printed.
        #[arg(long, value_name = "ADDR", conflicts_with = "stream_bind")]
        stream: Option<std::net::SocketAddr>,
        /// Serve the stream on any address (e.g. 0.0.0.0:8090 for the
        /// classroom network); every request then needs the run's token,
        /// printed with the URL.
        #[arg(long, value_name = "ADDR")]
        stream_bind: Option<std::net::SocketAddr>,
        /// Render the pilot's camera into the stream (else telemetry only).
        #[arg(long)]
        render: bool,
        /// Pace the run to real time (for watching) instead of flat out.
        #[arg(long)]
        realtime: bool,
        /// Stream frame size.
        #[arg(long, value_name = "WxH", default_value = "960x540", value_parser = render_cmd::parse_size)]
        stream_size: (u32, u32),
        /// Stream frames per second.
        #[arg(long, value_name = "N", default_value_t = 20.0)]
        stream_fps: f64,
        /// Stream JPEG quality, 1–100.
        #[arg(long, value_name = "Q", default_value_t = 70, value_parser = clap::value_parser!(u8).range(1..=100))]
        stream_quality: u8,
        /// Most stream viewers at once (more get 503).
        #[arg(long, value_name = "N", default_value_t = 8)]
        stream_clients: usize,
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
        #[arg(long, value_enum, default_value_t = render_cmd::CameraKind::Fpv)]
        camera: render_cmd::CameraKind,
        /// View: final, fouling-mask (R macro, G slime, B underwater hull)
        /// or range (16-bit grey, centimetres).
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
        #[arg(long, value_enum, default_value_t = render_cmd::CameraKind::Fpv)]
        camera: render_cmd::CameraKind,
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

/// The stream's address from `--stream` (loopback only) or `--stream-bind`
/// (any, with a token), and the flags that only make sense with one.
fn stream_options(
    stream: Option<std::net::SocketAddr>,
    bind: Option<std::net::SocketAddr>,
    render: bool,
    realtime: bool,
) -> Result<Option<std::net::SocketAddr>, headless::HeadlessError> {
    let usage = |m: &str| headless::HeadlessError::Usage(m.to_string());
    match (stream, bind) {
        (Some(a), _) if !a.ip().is_loopback() => Err(usage(&format!(
            "--stream serves loopback only, {a} is not: use --stream-bind {a} to listen there (every request then needs the printed token)"
        ))),
        (Some(a), _) | (None, Some(a)) => Ok(Some(a)),
        (None, None) if render || realtime => Err(usage(
            "--render and --realtime go with --stream ADDR or --stream-bind ADDR",
        )),
        (None, None) => Ok(None),
    }
}

fn main() -> ExitCode {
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
            stream,
            stream_bind,
            render,
            realtime,
            stream_size,
            stream_fps,
            stream_quality,
            stream_clients,
        }) => stream_options(stream, stream_bind, render, realtime).and_then(|bind| {
            let options = bind.map(|bind| live::StreamOptions {
                bind,
                size: stream_size,
                fps: stream_fps,
                quality: stream_quality,
                max_clients: stream_clients,
                render,
                realtime,
            });
            headless::run_scenario(&scenario, &out, options)
        }),
        Some(Commands::Replay { log, out }) => headless::replay(&log, &out),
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
        }) => view_cmd::run(view_cmd::ViewArgs {
            scenario,
            camera,
            frames,
            size,
            screenshot,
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
        None => {
            use clap::CommandFactory;
            let _ = Cli::command().print_help();
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            tracing::error!("{e:#}");
            ExitCode::from(e.exit_code())
        }
    }
}
