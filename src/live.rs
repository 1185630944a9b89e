//! The instructor's stream as the command line asks for it: the options
//! `headless`, `view` and the game share, and the server started from
//! them. Each dive feeds it through its own
//! [`StreamFeed`](roview_dive::StreamFeed).

use std::net::SocketAddr;
use std::sync::Arc;

use roview_dive::FeedOptions;
use roview_stream::{Stream, StreamConfig};

use crate::app_error::AppError;

/// The stream's command-line options, shared by `headless` and `view`.
#[derive(Clone, Debug, clap::Args)]
pub struct StreamArgs {
    /// Serve the instructor's stream on this loopback address (e.g.
    /// 127.0.0.1:8090; port 0 picks one): the viewer page, MJPEG,
    /// telemetry. The URL is printed.
    #[arg(long, value_name = "ADDR", conflicts_with = "stream_bind")]
    pub stream: Option<SocketAddr>,
    /// Serve the stream on any address (e.g. 0.0.0.0:8090 for the
    /// classroom network, or 127.0.0.1:P); every request then needs the
    /// run's token, printed with the URL.
    #[arg(long, value_name = "ADDR")]
    pub stream_bind: Option<SocketAddr>,
    /// Render: the gallery's snapshots of each capture (DIR/gallery/) and,
    /// with a stream, the pilot's camera into it (else telemetry only).
    #[arg(long)]
    pub render: bool,
    /// Carry the forward-looking imaging sonar: its fan, 10 pings a
    /// second, at /sonar.jpg on the stream and on the viewer page.
    #[arg(long)]
    pub sonar: bool,
    /// Stream frame size.
    #[arg(long, value_name = "WxH", default_value = "960x540", value_parser = crate::render_cmd::parse_size)]
    pub stream_size: (u32, u32),
    /// Stream frames per second.
    #[arg(long, value_name = "N", default_value_t = 20.0)]
    pub stream_fps: f64,
    /// Stream JPEG quality, 1–100.
    #[arg(long, value_name = "Q", default_value_t = 70, value_parser = clap::value_parser!(u8).range(1..=100))]
    pub stream_quality: u8,
    /// Most stream viewers at once (more get 503), 1–1024.
    #[arg(long, value_name = "N", default_value_t = 8, value_parser = clap::builder::ValueParser::new(clap::builder::TypedValueParser::map(clap::value_parser!(u16).range(1..=1024), usize::from)))]
    pub stream_clients: usize,
}

impl StreamArgs {
    /// The options, if a stream was asked for: `--stream` serves loopback
    /// only, `--stream-bind` any address (with a token).
    pub fn options(&self, realtime: bool) -> Result<Option<StreamOptions>, AppError> {
        let usage = |m: String| AppError::Usage(m);
        let bind = match (self.stream, self.stream_bind) {
            (Some(a), _) if !a.ip().is_loopback() => {
                return Err(usage(format!(
                    "--stream serves loopback only, {a} is not: use --stream-bind {a} to listen there (every request then needs the printed token)"
                )));
            }
            (Some(a), _) | (None, Some(a)) => a,
            (None, None) => return Ok(None),
        };
        Ok(Some(StreamOptions {
            bind,
            // `--stream-bind` always takes the token, whatever the address
            // (127.0.0.1 included): what the README and --help promise.
            require_token: self.stream_bind.is_some(),
            size: self.stream_size,
            fps: self.stream_fps,
            quality: self.stream_quality,
            max_clients: self.stream_clients,
            render: self.render,
            realtime,
        }))
    }
}

/// What the user asked of the stream.
#[derive(Clone, Debug)]
pub struct StreamOptions {
    /// Where to listen.
    pub bind: SocketAddr,
    /// Every request needs the run's token (`--stream-bind`).
    pub require_token: bool,
    /// Size of the frames, px.
    pub size: (u32, u32),
    /// Frames per second.
    pub fps: f64,
    /// JPEG quality.
    pub quality: u8,
    /// Most viewers.
    pub max_clients: usize,
    /// Render the mirror camera (else telemetry only).
    pub render: bool,
    /// Pace the run to real time.
    pub realtime: bool,
}

/// Starts the stream's server and prints where to watch; returns it with
/// the options each dive feeds it by.
pub fn start_stream(options: &StreamOptions) -> Result<(Arc<Stream>, FeedOptions), AppError> {
    let stream = Stream::start(StreamConfig {
        bind: options.bind,
        require_token: options.require_token,
        width: options.size.0,
        height: options.size.1,
        fps: options.fps,
        quality: options.quality,
        max_clients: options.max_clients,
        pictures: options.render,
        ..StreamConfig::default()
    })?;
    // The instructor's faults and clears, checked as the dive reads them.
    stream.accept_controls(roview_dive::Instruction::check);
    // Scripts (and the tests) read these lines for the addresses. A
    // reader that has gone (`| head -1`) must not end the run: a failed
    // write is ignored rather than panicking as println! would.
    say(&format!("streaming at {}", stream.url()));
    say(&format!("instructor's console at {}", stream.console_url()));
    let feed = FeedOptions {
        size_px: options.size,
        fps: options.fps,
        pictures: options.render,
        realtime: options.realtime,
    };
    Ok((Arc::new(stream), feed))
}

/// Writes a line to stdout, flushed, ignoring a closed pipe.
pub fn say(line: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{line}").and_then(|()| out.flush());
}
