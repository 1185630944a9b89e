//! The HTTP side: routes, the token check and the client limits, on axum,
//! served connection by connection on hyper so that every connection is
//! bounded: a cap on connections in total, a header-read timeout, and an
//! idle timeout for connections that are not streaming.

use std::convert::Infallible;
use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::task::{Context, Poll};
use std::time::{Duration, Instant};

use axum::Router;
use axum::body::Body;
use axum::extract::DefaultBodyLimit;
use axum::extract::{Extension, Query, Request, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use bytes::Bytes;
use futures_util::stream::{self, Stream, StreamExt};
use serde::Deserialize;
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::sync::Semaphore;
use tokio_stream::wrappers::WatchStream;
use tower::ServiceExt;

use crate::{Shared, StreamError};

/// The boundary between MJPEG parts.
const BOUNDARY: &str = "roviewframe";

/// The viewer page, shipped in the binary.
const VIEWER_HTML: &str = include_str!("viewer.html");

/// The plan view's drawing, shared by the console and the classroom.
const PLAN_JS: &str = include_str!("plan.js");

/// `/plan.js`.
pub(crate) async fn plan_js() -> Response {
    (
        [(header::CONTENT_TYPE, "text/javascript; charset=utf-8")],
        PLAN_JS,
    )
        .into_response()
}

/// Starts the runtime and the stream's server on their own thread.
pub(crate) fn spawn(
    shared: Arc<Shared>,
    listener: std::net::TcpListener,
    stopped: tokio::sync::oneshot::Receiver<()>,
) -> Result<std::thread::JoinHandle<()>, StreamError> {
    let limits = Limits::of(&shared.config);
    spawn_app(router(shared), limits, listener, stopped)
}

/// Starts the runtime and a server of `app` on their own thread, every
/// connection bounded by `limits`.
pub(crate) fn spawn_app(
    app: Router,
    limits: Limits,
    listener: std::net::TcpListener,
    stopped: tokio::sync::oneshot::Receiver<()>,
) -> Result<std::thread::JoinHandle<()>, StreamError> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .thread_name("roview-stream")
        .enable_io()
        .enable_time()
        .build()
        .map_err(|e| StreamError::Start(e.to_string()))?;
    let listener = {
        let _enter = runtime.enter();
        tokio::net::TcpListener::from_std(listener)
            .map_err(|e| StreamError::Start(e.to_string()))?
    };
    std::thread::Builder::new()
        .name("roview-http".into())
        .spawn(move || {
            runtime.block_on(async move {
                // Not a graceful shutdown: MJPEG and event streams never end
                // by themselves, so waiting for them would never return.
                // Dropping the server stops accepting; the connections'
                // tasks go with the runtime below.
                tokio::select! {
                    () = serve(listener, app, limits) => {}
                    _ = stopped => {}
                }
            });
            // Streams to viewers never end by themselves: do not wait.
            runtime.shutdown_timeout(Duration::from_millis(200));
        })
        .map_err(|e| StreamError::Start(e.to_string()))
}

/// What bounds each connection (see `StreamConfig`).
#[derive(Clone, Copy)]
pub(crate) struct Limits {
    pub max_connections: usize,
    pub header_read_timeout: Duration,
    pub idle_timeout: Duration,
}

impl Limits {
    fn of(c: &crate::StreamConfig) -> Self {
        Self {
            max_connections: c.max_connections,
            header_read_timeout: c.header_read_timeout,
            idle_timeout: c.idle_timeout,
        }
    }
}

/// The accept loop: a connection beyond the cap is closed at once (so it
/// holds neither a file descriptor nor a task), and a failed accept (out
/// of file descriptors) waits a moment instead of spinning.
async fn serve(listener: tokio::net::TcpListener, app: Router, limits: Limits) {
    let slots = Arc::new(Semaphore::new(limits.max_connections));
    loop {
        let socket = match listener.accept().await {
            Ok((socket, _)) => socket,
            Err(e) => {
                tracing::debug!("stream accept failed: {e}");
                tokio::time::sleep(Duration::from_millis(50)).await;
                continue;
            }
        };
        let Ok(slot) = slots.clone().try_acquire_owned() else {
            tracing::debug!(
                "stream connection refused: {} open already",
                limits.max_connections
            );
            drop(socket);
            continue;
        };
        let app = app.clone();
        tokio::spawn(async move {
            serve_connection(socket, app, limits).await;
            drop(slot);
        });
    }
}

/// One connection: hyper's HTTP/1 with a header-read timeout (a request
/// head, partial or never sent, must arrive within it, on every request of
/// a kept-alive connection too), closed when it has been idle, neither
/// reading nor writing, for the idle timeout while no stream is open on it.
async fn serve_connection(socket: tokio::net::TcpStream, app: Router, limits: Limits) {
    let activity = Arc::new(Activity::new());
    let io = hyper_util::rt::TokioIo::new(Watched {
        inner: socket,
        activity: activity.clone(),
    });
    let on_connection = Connection(activity.clone());
    let service = hyper::service::service_fn(move |mut request: Request<hyper::body::Incoming>| {
        request.extensions_mut().insert(on_connection.clone());
        app.clone().oneshot(request)
    });
    let mut builder = hyper::server::conn::http1::Builder::new();
    builder
        .timer(hyper_util::rt::TokioTimer::new())
        .header_read_timeout(limits.header_read_timeout);
    let connection = builder.serve_connection(io, service);
    tokio::select! {
        served = connection => {
            if let Err(e) = served {
                tracing::debug!("stream connection ended: {e}");
            }
        }
        () = activity.idle(limits.idle_timeout) => {
            tracing::debug!("stream connection idle for {:?}: closed", limits.idle_timeout);
        }
    }
}

/// When a connection last moved a byte, and how many streams it carries.
struct Activity {
    start: Instant,
    last_ms: AtomicU64,
    streams: AtomicUsize,
}

impl Activity {
    fn new() -> Self {
        Self {
            start: Instant::now(),
            last_ms: AtomicU64::new(0),
            streams: AtomicUsize::new(0),
        }
    }

    fn touch(&self) {
        let ms = self.start.elapsed().as_millis() as u64;
        self.last_ms.store(ms, Ordering::Relaxed);
    }

    fn idle_for(&self) -> Duration {
        let last = Duration::from_millis(self.last_ms.load(Ordering::Relaxed));
        self.start.elapsed().saturating_sub(last)
    }

    /// Resolves once the connection has carried no stream and moved no
    /// byte for `timeout`. A stream (MJPEG, events) is exempt: a paused
    /// run sends nothing for a while and its viewers must stay.
    async fn idle(&self, timeout: Duration) {
        loop {
            let idle = self.idle_for();
            if self.streams.load(Ordering::Relaxed) == 0 && idle >= timeout {
                return;
            }
            let wait = timeout.saturating_sub(idle).max(Duration::from_millis(250));
            tokio::time::sleep(wait).await;
        }
    }
}

/// The connection a request came on, for the streaming handlers to mark.
#[derive(Clone)]
pub(crate) struct Connection(Arc<Activity>);

/// Marks its connection as streaming while it lives.
struct Streaming(Option<Arc<Activity>>);

impl Streaming {
    fn on(connection: Option<Extension<Connection>>) -> Self {
        let activity = connection.map(|Extension(c)| c.0);
        if let Some(a) = &activity {
            a.streams.fetch_add(1, Ordering::Relaxed);
        }
        Self(activity)
    }
}

impl Drop for Streaming {
    fn drop(&mut self) {
        if let Some(a) = &self.0 {
            a.streams.fetch_sub(1, Ordering::Relaxed);
            a.touch();
        }
    }
}

/// A socket that records when it last read or wrote a byte.
struct Watched {
    inner: tokio::net::TcpStream,
    activity: Arc<Activity>,
}

impl AsyncRead for Watched {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<std::io::Result<()>> {
        let before = buf.filled().len();
        let polled = Pin::new(&mut self.inner).poll_read(cx, buf);
        if buf.filled().len() > before {
            self.activity.touch();
        }
        polled
    }
}

impl AsyncWrite for Watched {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        data: &[u8],
    ) -> Poll<std::io::Result<usize>> {
        let polled = Pin::new(&mut self.inner).poll_write(cx, data);
        if matches!(polled, Poll::Ready(Ok(n)) if n > 0) {
            self.activity.touch();
        }
        polled
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Pin::new(&mut self.inner).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }
}

fn router(shared: Arc<Shared>) -> Router {
    Router::new()
        .route("/", get(viewer))
        .route("/plan.js", get(plan_js))
        .route("/stream.mjpg", get(mjpeg))
        .route("/snapshot.jpg", get(snapshot))
        .route("/sonar.jpg", get(sonar))
        .route("/telemetry", get(telemetry))
        .route("/health", get(health))
        .route("/plan", get(plan))
        .route("/events", get(events))
        .route(
            "/control/fault",
            post(|s, h, b| control(s, h, b, crate::ControlRoute::Fault)),
        )
        .route(
            "/control/clear",
            post(|s, h, b| control(s, h, b, crate::ControlRoute::Clear)),
        )
        .layer(DefaultBodyLimit::max(crate::MAX_CONTROL_BYTES))
        .layer(middleware::from_fn_with_state(shared.clone(), check_token))
        .with_state(shared)
}

#[derive(Deserialize)]
struct TokenQuery {
    token: Option<String>,
}

/// Off loopback every request needs the run's token: 401 without it.
/// What a GET reads may be read by a page of another origin (the
/// classroom's, showing several trainees' runs): the token, where one is
/// needed, still guards it.
async fn check_token(State(shared): State<Arc<Shared>>, request: Request, next: Next) -> Response {
    if let Some(expected) = &shared.token
        && !token_given(&request, expected)
    {
        return (StatusCode::UNAUTHORIZED, "a valid ?token= is required\n").into_response();
    }
    let get = request.method() == axum::http::Method::GET;
    let mut response = next.run(request).await;
    if get {
        response.headers_mut().insert(
            header::ACCESS_CONTROL_ALLOW_ORIGIN,
            HeaderValue::from_static("*"),
        );
    }
    response
}

/// Whether the request's `?token=` is `expected`.
pub(crate) fn token_given(request: &Request, expected: &str) -> bool {
    Query::<TokenQuery>::try_from_uri(request.uri())
        .ok()
        .and_then(|q| q.0.token)
        .is_some_and(|g| constant_time_eq(g.as_bytes(), expected.as_bytes()))
}

/// Compares without an early exit, so the time taken says nothing of how
/// much of a guessed token was right.
fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

async fn viewer() -> Response {
    (
        [(header::CONTENT_TYPE, "text/html; charset=utf-8")],
        VIEWER_HTML,
    )
        .into_response()
}

fn no_cache(mut response: Response) -> Response {
    response.headers_mut().insert(
        header::CACHE_CONTROL,
        HeaderValue::from_static("no-cache, no-store"),
    );
    response
}

/// `multipart/x-mixed-replace` MJPEG: each viewer waits for the newest
/// frame and gets it; frames published while it was busy are skipped.
/// Without pictures (a run that does not render) it answers 503 at once
/// rather than holding a viewer slot for frames that never come.
async fn mjpeg(
    State(shared): State<Arc<Shared>>,
    connection: Option<Extension<Connection>>,
) -> Response {
    if !shared.config.pictures {
        return (
            StatusCode::SERVICE_UNAVAILABLE,
            "no picture: this run is not rendering (run it with --render)\n",
        )
            .into_response();
    }
    let Ok(permit) = shared.viewers.clone().try_acquire_owned() else {
        return (StatusCode::SERVICE_UNAVAILABLE, "too many viewers\n").into_response();
    };
    let streaming = Streaming::on(connection);
    let frames = WatchStream::new(shared.frames.subscribe());
    let parts = frames
        .filter_map(|f| async move { f })
        .map(move |frame| {
            // The permit lives as long as the viewer's stream.
            let _held = (&permit, &streaming);
            let head = format!(
                "--{BOUNDARY}\r\nContent-Type: image/jpeg\r\nContent-Length: {}\r\n\r\n",
                frame.bytes.len()
            );
            let parts: [Result<Bytes, Infallible>; 3] = [
                Ok(Bytes::from(head)),
                Ok(frame.bytes.clone()),
                Ok(Bytes::from_static(b"\r\n")),
            ];
            stream::iter(parts)
        })
        .flatten();
    let mut response = Response::new(Body::from_stream(parts));
    response.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_str(&format!("multipart/x-mixed-replace; boundary={BOUNDARY}"))
            .expect("a valid header"),
    );
    no_cache(response)
}

async fn snapshot(State(shared): State<Arc<Shared>>) -> Response {
    let latest = shared.frames.borrow().clone();
    match latest {
        Some(frame) => {
            no_cache(([(header::CONTENT_TYPE, "image/jpeg")], frame.bytes.clone()).into_response())
        }
        None => (StatusCode::SERVICE_UNAVAILABLE, "no frame yet\n").into_response(),
    }
}

/// The latest sonar fan (503 until a sonar has pinged).
async fn sonar(State(shared): State<Arc<Shared>>) -> Response {
    let latest = shared.sonar.borrow().clone();
    match latest {
        Some(jpeg) => {
            no_cache(([(header::CONTENT_TYPE, "image/jpeg")], (*jpeg).clone()).into_response())
        }
        None => (StatusCode::SERVICE_UNAVAILABLE, "no sonar\n").into_response(),
    }
}

/// Server-Sent Events: the newest telemetry snapshot each time it changes.
async fn telemetry(
    State(shared): State<Arc<Shared>>,
    connection: Option<Extension<Connection>>,
) -> Response {
    let events = telemetry_events(&shared);
    event_stream(&shared, connection, events)
}

/// An event stream to one listener: a listener's slot held while it is
/// open (503 when all are taken), exempt from the idle timeout, kept alive
/// every 5 s.
fn event_stream(
    shared: &Shared,
    connection: Option<Extension<Connection>>,
    events: impl Stream<Item = Result<Event, Infallible>> + Send + 'static,
) -> Response {
    let Ok(permit) = shared.listeners.clone().try_acquire_owned() else {
        return (StatusCode::SERVICE_UNAVAILABLE, "too many viewers\n").into_response();
    };
    let streaming = Streaming::on(connection);
    let held = events.map(move |e| {
        let _held = (&permit, &streaming);
        e
    });
    no_cache(
        Sse::new(held)
            .keep_alive(KeepAlive::new().interval(Duration::from_secs(5)))
            .into_response(),
    )
}

/// Binds `addr` for a server (a taken port is reported here), non-blocking
/// for tokio; the address bound (with the port chosen, if 0 was asked).
pub(crate) fn bind(
    addr: std::net::SocketAddr,
) -> Result<(std::net::TcpListener, std::net::SocketAddr), StreamError> {
    let listener =
        std::net::TcpListener::bind(addr).map_err(|source| StreamError::Bind { addr, source })?;
    listener
        .set_nonblocking(true)
        .map_err(|e| StreamError::Start(e.to_string()))?;
    let bound = listener
        .local_addr()
        .map_err(|e| StreamError::Start(e.to_string()))?;
    Ok((listener, bound))
}

fn telemetry_events(shared: &Shared) -> impl Stream<Item = Result<Event, Infallible>> + use<> {
    WatchStream::new(shared.telemetry.subscribe())
        .filter_map(|t| async move { t })
        .map(|json| Ok(Event::default().event("telemetry").data(json.as_str())))
}

async fn health(State(shared): State<Arc<Shared>>) -> Response {
    let c = &shared.config;
    let last_frame = shared.frames.borrow().as_ref().map(|f| f.seq);
    // The latest telemetry too (the dive's phase and time): what a script
    // polls to know where the trainee is without holding an event stream.
    let telemetry = (shared.telemetry.borrow().as_ref())
        .and_then(|json| serde_json::from_str::<serde_json::Value>(json).ok());
    let body = serde_json::json!({
        "status": "ok",
        "telemetry": telemetry,
        "last_frame": last_frame,
        "frames_encoded": shared.frames_encoded.load(std::sync::atomic::Ordering::Relaxed),
        "viewers": c.max_clients - shared.viewers.available_permits(),
        "max_viewers": c.max_clients,
        "max_connections": c.max_connections,
        "pictures": c.pictures,
        "width": c.width,
        "height": c.height,
        "fps": c.fps,
        "quality": c.quality,
    });
    no_cache(
        (
            [(header::CONTENT_TYPE, "application/json")],
            body.to_string(),
        )
            .into_response(),
    )
}

/// What the plan view draws, as the run last published it (503 before).
async fn plan(State(shared): State<Arc<Shared>>) -> Response {
    let latest = shared.console.plan.borrow().clone();
    match latest {
        Some(json) => no_cache(
            (
                [(header::CONTENT_TYPE, "application/json")],
                json.as_str().to_owned(),
            )
                .into_response(),
        ),
        None => (StatusCode::SERVICE_UNAVAILABLE, "no plan yet\n").into_response(),
    }
}

/// Server-Sent Events: every event so far, then each new one. A page that
/// falls more than the channel's capacity behind skips what it missed.
async fn events(
    State(shared): State<Arc<Shared>>,
    connection: Option<Extension<Connection>>,
) -> Response {
    let (kept, receiver) = shared.console.events_from_start();
    let live = tokio_stream::wrappers::BroadcastStream::new(receiver)
        .filter_map(|r| async move { r.ok() });
    let all = stream::iter(kept)
        .chain(live)
        .map(|json| Ok::<_, Infallible>(Event::default().event("dive").data(json.as_str())));
    event_stream(&shared, connection, all)
}

/// The controls: the token always (the query's `token` or an
/// `Authorization: Bearer` header), then the run's check, the rate limit
/// and the queue, each refusal a 4xx or 503 with its reason.
async fn control(
    State(shared): State<Arc<Shared>>,
    headers: axum::http::HeaderMap,
    request: Request,
    route: crate::ControlRoute,
) -> Response {
    let expected = shared.console.control_token.as_bytes();
    let from_query = Query::<TokenQuery>::try_from_uri(request.uri())
        .ok()
        .and_then(|q| q.0.token);
    let from_header = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "))
        .map(str::to_owned);
    let given = from_query.or(from_header);
    if !given.is_some_and(|g| constant_time_eq(g.as_bytes(), expected)) {
        return (
            StatusCode::UNAUTHORIZED,
            "controls need the run's token (?token= or Authorization: Bearer)\n",
        )
            .into_response();
    }
    let body = match axum::body::to_bytes(request.into_body(), crate::MAX_CONTROL_BYTES).await {
        Ok(b) => b,
        Err(_) => {
            return (
                StatusCode::PAYLOAD_TOO_LARGE,
                "the body is over 4096 bytes\n",
            )
                .into_response();
        }
    };
    use crate::console::Refusal;
    match shared.console.submit(route, &body) {
        Ok(()) => (StatusCode::ACCEPTED, "queued\n").into_response(),
        Err(Refusal::Bad(reason)) => {
            (StatusCode::BAD_REQUEST, format!("{reason}\n")).into_response()
        }
        Err(Refusal::TooLarge) => (
            StatusCode::PAYLOAD_TOO_LARGE,
            "the body is over 4096 bytes\n",
        )
            .into_response(),
        Err(Refusal::TooMany) => (
            StatusCode::TOO_MANY_REQUESTS,
            "too many controls: at most 5 a second\n",
        )
            .into_response(),
        Err(Refusal::Unavailable(why)) => {
            (StatusCode::SERVICE_UNAVAILABLE, format!("{why}\n")).into_response()
        }
    }
}
