//! The classroom: one page that shows up to eight trainees' runs at once,
//! each tile its own simulator's picture (`/stream.mjpg`), plan view
//! (`/plan`) and state (`/health`), read by the page straight from each
//! trainee's stream (their GETs allow other origins). The server only
//! serves the page, with the trainees' addresses in it.
//!
//! Off loopback the page needs its own token, as a stream does: it
//! carries the trainees' tokens.

use std::net::SocketAddr;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use axum::Router;
use axum::extract::{Request, State};
use axum::http::{StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::get;

use crate::StreamError;
use crate::server::{Limits, spawn_app, token_given};

/// Trainees a classroom shows at most.
pub const MAX_TRAINEES: usize = 8;

/// The page, shipped in the binary; its trainees go in at the marker.
const CLASSROOM_HTML: &str = include_str!("classroom.html");
const TRAINEES_MARKER: &str = "/*TRAINEES*/[]";

/// A running classroom page. Dropping it stops the server.
pub struct Classroom {
    addr: SocketAddr,
    token: Option<String>,
    shutdown: Option<tokio::sync::oneshot::Sender<()>>,
    server: Option<JoinHandle<()>>,
}

/// Checks a trainee's address: an `http://` URL of a stream (its page,
/// `?token=` and all, as the trainee's run printed it).
pub fn check_trainee_url(url: &str) -> Result<(), String> {
    let rest = url
        .strip_prefix("http://")
        .ok_or_else(|| format!("{url}: a trainee's stream is an http:// URL"))?;
    let host = rest.split(['/', '?']).next().unwrap_or("");
    if host.is_empty()
        || url.len() > 512
        || url
            .chars()
            .any(|c| c.is_whitespace() || c == '"' || c == '<' || c == '>')
    {
        return Err(format!(
            "{url}: not a stream's URL (http://HOST:PORT/?token=…)"
        ));
    }
    Ok(())
}

struct Page {
    html: String,
    token: Option<String>,
}

impl Classroom {
    /// Serves the classroom of `trainees` (1..=8 stream URLs) on `bind`.
    pub fn start(bind: SocketAddr, trainees: &[String]) -> Result<Self, StreamError> {
        if trainees.is_empty() || trainees.len() > MAX_TRAINEES {
            return Err(StreamError::Config(format!(
                "a classroom shows 1..={MAX_TRAINEES} trainees, got {}",
                trainees.len()
            )));
        }
        for t in trainees {
            check_trainee_url(t).map_err(StreamError::Config)?;
        }
        let token = (!bind.ip().is_loopback())
            .then(crate::new_token)
            .transpose()?;
        // JSON inside a <script>: no "</" may close it early.
        let list = serde_json::to_string(trainees)
            .map_err(|e| StreamError::Config(e.to_string()))?
            .replace("</", "<\\/");
        let page = Arc::new(Page {
            html: CLASSROOM_HTML.replace(TRAINEES_MARKER, &list),
            token: token.clone(),
        });
        let (listener, addr) = crate::server::bind(bind)?;
        let app = Router::new()
            .route("/", get(serve_page))
            .route("/plan.js", get(crate::server::plan_js))
            .layer(middleware::from_fn_with_state(page.clone(), check))
            .with_state(page);
        let limits = Limits {
            max_connections: 64,
            header_read_timeout: Duration::from_secs(10),
            idle_timeout: Duration::from_secs(30),
        };
        let (shutdown, stopped) = tokio::sync::oneshot::channel();
        let server = spawn_app(app, limits, listener, stopped)?;
        Ok(Self {
            addr,
            token,
            shutdown: Some(shutdown),
            server: Some(server),
        })
    }

    /// Where it listens.
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's URL (with its token off loopback).
    pub fn url(&self) -> String {
        match &self.token {
            Some(t) => format!("http://{}/?token={t}", self.addr),
            None => format!("http://{}/", self.addr),
        }
    }
}

impl Drop for Classroom {
    fn drop(&mut self) {
        if let Some(s) = self.shutdown.take() {
            let _ = s.send(());
        }
        if let Some(h) = self.server.take() {
            let _ = h.join();
        }
    }
}

async fn check(State(page): State<Arc<Page>>, request: Request, next: Next) -> Response {
    if let Some(expected) = &page.token
        && !token_given(&request, expected)
    {
        return (StatusCode::UNAUTHORIZED, "a valid ?token= is required\n").into_response();
    }
    next.run(request).await
}

async fn serve_page(State(page): State<Arc<Page>>) -> Response {
    (
        [(header::CONTENT_TYPE, "text/html; charset=utf-8")],
        page.html.clone(),
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trainee_addresses_are_checked() {
        assert!(check_trainee_url("http://127.0.0.1:8090/?token=ab12").is_ok());
        assert!(check_trainee_url("http://10.0.0.7:8090/").is_ok());
        for bad in [
            "ftp://x/",
            "http://",
            "http:///x",
            "http://a b/",
            "http://x/\"><script>",
            "127.0.0.1:8090",
        ] {
            assert!(check_trainee_url(bad).is_err(), "{bad}");
        }
    }
}
