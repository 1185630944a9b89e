//! The HTTP side: routes, the token check and the client limits, on axum.

use std::convert::Infallible;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::body::Body;
use axum::extract::{Query, Request, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use bytes::Bytes;
use futures_util::stream::{self, Stream, StreamExt};
use serde::Deserialize;
use tokio_stream::wrappers::WatchStream;

use crate::{Shared, StreamError};

/// The boundary between MJPEG parts.
const BOUNDARY: &str = "roviewframe";

/// The viewer page, shipped in the binary.
const VIEWER_HTML: &str = include_str!("viewer.html");

/// Starts the runtime and the server on their own thread.
pub(crate) fn spawn(
    shared: Arc<Shared>,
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
    let app = router(shared);
    std::thread::Builder::new()
        .name("roview-http".into())
        .spawn(move || {
            runtime.block_on(async move {
                // Not a graceful shutdown: MJPEG and event streams never end
                // by themselves, so waiting for them would never return.
                // Dropping the server stops accepting; the connections'
                // tasks go with the runtime below.
                tokio::select! {
                    served = axum::serve(listener, app) => {
                        if let Err(e) = served {
                            tracing::warn!("the stream server stopped: {e}");
                        }
                    }
                    _ = stopped => {}
                }
            });
            // Streams to viewers never end by themselves: do not wait.
            runtime.shutdown_timeout(Duration::from_millis(200));
        })
        .map_err(|e| StreamError::Start(e.to_string()))
}

fn router(shared: Arc<Shared>) -> Router {
    Router::new()
        .route("/", get(viewer))
        .route("/stream.mjpg", get(mjpeg))
        .route("/snapshot.jpg", get(snapshot))
        .route("/telemetry", get(telemetry))
        .route("/health", get(health))
        .layer(middleware::from_fn_with_state(shared.clone(), check_token))
        .with_state(shared)
}

#[derive(Deserialize)]
struct TokenQuery {
    token: Option<String>,
}

/// Off loopback every request needs the run's token: 401 without it.
async fn check_token(State(shared): State<Arc<Shared>>, request: Request, next: Next) -> Response {
    if let Some(expected) = &shared.token {
        let given = Query::<TokenQuery>::try_from_uri(request.uri())
            .ok()
            .and_then(|q| q.0.token);
        if !given.is_some_and(|g| constant_time_eq(g.as_bytes(), expected.as_bytes())) {
            return (StatusCode::UNAUTHORIZED, "a valid ?token= is required\n").into_response();
        }
    }
    next.run(request).await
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
async fn mjpeg(State(shared): State<Arc<Shared>>) -> Response {
    let Ok(permit) = shared.viewers.clone().try_acquire_owned() else {
        return (StatusCode::SERVICE_UNAVAILABLE, "too many viewers\n").into_response();
    };
    let frames = WatchStream::new(shared.frames.subscribe());
    let parts = frames
        .filter_map(|f| async move { f })
        .map(move |frame| {
            // The permit lives as long as the viewer's stream.
            let _held = &permit;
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

/// Server-Sent Events: the newest telemetry snapshot each time it changes.
async fn telemetry(State(shared): State<Arc<Shared>>) -> Response {
    let Ok(permit) = shared.listeners.clone().try_acquire_owned() else {
        return (StatusCode::SERVICE_UNAVAILABLE, "too many viewers\n").into_response();
    };
    let events = telemetry_events(&shared).map(move |e| {
        let _held = &permit;
        e
    });
    no_cache(
        Sse::new(events)
            .keep_alive(KeepAlive::new().interval(Duration::from_secs(5)))
            .into_response(),
    )
}

fn telemetry_events(shared: &Shared) -> impl Stream<Item = Result<Event, Infallible>> + use<> {
    WatchStream::new(shared.telemetry.subscribe())
        .filter_map(|t| async move { t })
        .map(|json| Ok(Event::default().event("telemetry").data(json.as_str())))
}

async fn health(State(shared): State<Arc<Shared>>) -> Response {
    let c = &shared.config;
    let last_frame = shared.frames.borrow().as_ref().map(|f| f.seq);
    let body = serde_json::json!({
        "status": "ok",
        "last_frame": last_frame,
        "frames_encoded": shared.frames_encoded.load(std::sync::atomic::Ordering::Relaxed),
        "viewers": c.max_clients - shared.viewers.available_permits(),
        "max_viewers": c.max_clients,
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
