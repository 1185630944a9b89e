//! The console's endpoints as a client sees them: the plan is whatever
//! the run last published (503 before), the event list streams the list
//! so far and then each new event, and the controls need the run's token
//! on loopback too, are checked by the run's rule (400 with its reason),
//! rate-limited (429), bounded in size (413) and queued for the run.

use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use roview_stream::{ControlRoute, Stream, StreamConfig};

fn start() -> Stream {
    Stream::start(StreamConfig {
        bind: SocketAddr::from(([127, 0, 0, 1], 0)),
        pictures: false,
        ..StreamConfig::default()
    })
    .unwrap()
}

fn url(stream: &Stream, path: &str) -> String {
    format!("http://{}{path}", stream.local_addr())
}

fn token(stream: &Stream) -> String {
    stream
        .console_url()
        .split_once("?token=")
        .unwrap()
        .1
        .to_string()
}

fn status(r: Result<ureq::http::Response<ureq::Body>, ureq::Error>) -> (u16, String) {
    match r {
        Ok(mut r) => (r.status().as_u16(), r.body_mut().read_to_string().unwrap()),
        Err(ureq::Error::StatusCode(c)) => (c, String::new()),
        Err(e) => panic!("{e}"),
    }
}

/// A client that reads error bodies too.
fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into()
}

fn only_faults_named_lamp(route: ControlRoute, body: &[u8]) -> Result<(), String> {
    match route {
        ControlRoute::Fault if body == br#"{"kind":"lamp_failed"}"# => Ok(()),
        ControlRoute::Fault => Err("unknown fault".into()),
        ControlRoute::Clear => Ok(()),
    }
}

#[test]
fn controls_need_the_token_even_on_loopback_and_bad_ones_say_why() {
    let stream = start();
    stream.accept_controls(only_faults_named_lamp);
    let a = agent();
    let body = r#"{"kind":"lamp_failed"}"#;
    // No token, a wrong one: 401, and nothing queued.
    for path in ["/control/fault", "/control/fault?token=nope"] {
        let (code, text) = status(a.post(&url(&stream, path)).send(body));
        assert_eq!(code, 401, "{path}: {text}");
    }
    assert!(stream.take_controls().is_empty());
    let t = token(&stream);
    let (code, text) = status(
        a.post(&url(&stream, &format!("/control/fault?token={t}")))
            .send(r#"{"kind":"warp"}"#),
    );
    assert_eq!((code, text.trim()), (400, "unknown fault"));
    // The header works as well as the query.
    let (code, _) = status(
        a.post(&url(&stream, "/control/fault"))
            .header("Authorization", &format!("Bearer {t}"))
            .send(body),
    );
    assert_eq!(code, 202);
    let taken = stream.take_controls();
    assert_eq!(taken.len(), 1);
    assert_eq!(taken[0].route, ControlRoute::Fault);
    assert_eq!(taken[0].body, body.as_bytes());
    // A GET is not a control.
    let (code, _) = status(
        a.get(&url(&stream, &format!("/control/fault?token={t}")))
            .call(),
    );
    assert_eq!(code, 405);
    // Too large.
    let big = "x".repeat(roview_stream::MAX_CONTROL_BYTES + 1);
    let (code, _) = status(
        a.post(&url(&stream, &format!("/control/clear?token={t}")))
            .send(big),
    );
    assert_eq!(code, 413);
}

#[test]
fn a_flood_of_controls_is_refused_with_429() {
    let stream = start();
    stream.accept_controls(|_, _| Ok(()));
    let a = agent();
    let t = token(&stream);
    let codes: Vec<u16> = (0..30)
        .map(|_| {
            status(
                a.post(&url(&stream, &format!("/control/clear?token={t}")))
                    .send("{}"),
            )
            .0
        })
        .collect();
    assert!(codes.contains(&429), "{codes:?}");
    let accepted = codes.iter().filter(|&&c| c == 202).count();
    assert!((10..20).contains(&accepted), "{accepted} accepted");
    assert_eq!(stream.take_controls().len(), accepted);
}

#[test]
fn a_run_that_takes_no_controls_says_so() {
    let stream = start();
    let t = token(&stream);
    let (code, text) = status(
        agent()
            .post(&url(&stream, &format!("/control/clear?token={t}")))
            .send("{}"),
    );
    assert_eq!(code, 503, "{text}");
    assert!(text.contains("takes no controls"));
}

#[test]
fn the_plan_is_the_last_published_and_events_stream_from_the_start() {
    let stream = start();
    let a = agent();
    assert_eq!(status(a.get(&url(&stream, "/plan")).call()).0, 503);
    stream.publish_plan(&serde_json::json!({"t_s": 1.5, "vehicle": {"east_m": 2.0}}));
    stream.publish_plan(&serde_json::json!({"t_s": 2.0, "vehicle": {"east_m": 3.0}}));
    let (code, text) = status(a.get(&url(&stream, "/plan")).call());
    assert_eq!(code, 200);
    let plan: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(plan["vehicle"]["east_m"], 3.0);

    stream.publish_event(&serde_json::json!({"t_s": 1.0, "kind": "snagged"}));
    let mut socket = TcpStream::connect(stream.local_addr()).unwrap();
    socket
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    socket
        .write_all(b"GET /events HTTP/1.1\r\nHost: x\r\n\r\n")
        .unwrap();
    let mut reader = BufReader::new(socket);
    let mut data = Vec::new();
    let mut published = false;
    while data.len() < 2 {
        let mut line = String::new();
        reader.read_line(&mut line).unwrap();
        if let Some(d) = line.trim_end().strip_prefix("data: ") {
            data.push(d.to_string());
            if !published {
                // A page that is listening gets what comes next.
                stream.publish_event(&serde_json::json!({"t_s": 2.0, "kind": "snag_cleared"}));
                published = true;
            }
        }
    }
    assert_eq!(data[0], r#"{"kind":"snagged","t_s":1.0}"#);
    assert_eq!(data[1], r#"{"kind":"snag_cleared","t_s":2.0}"#);
}
