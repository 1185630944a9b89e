//! A headless Chromium driven over WebDriver (chromedriver), for the
//! tests of the pages the stream serves. Each test file uses the part it
//! needs, so the rest would read as dead code there.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// Whether a tool is installed; outside CI a missing one skips the test
/// (CI must have it).
pub fn tool(name: &str, probe: &str) -> bool {
    let here = Command::new(name).arg(probe).output().is_ok();
    if !here {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must install {name} for the stream tests"
        );
        eprintln!("skipped: {name} is not installed");
    }
    here
}

/// A headless Chromium session driven over WebDriver (chromedriver), so
/// the test can wait for the page's scripts as a person would.
pub struct Browser {
    driver: Child,
    base: String,
    session: String,
}

impl Browser {
    pub fn start(profile: &Path) -> Self {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let driver = Command::new("chromedriver")
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver runs");
        let base = format!("http://127.0.0.1:{port}");
        let capabilities = serde_json::json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": "/usr/bin/chromium",
                "args": ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                    "--no-first-run", "--disable-background-networking",
                    "--disable-component-update", "--disable-sync", "--hide-scrollbars",
                    "--window-size=960,600", format!("--user-data-dir={}", profile.display())]
            }
        }}});
        let mut session = None;
        for _ in 0..50 {
            if let Ok(r) = ureq::post(&format!("{base}/session")).send_json(&capabilities) {
                let v: serde_json::Value = r.into_body().read_json().unwrap();
                session = Some(v["value"]["sessionId"].as_str().unwrap().to_string());
                break;
            }
            std::thread::sleep(Duration::from_millis(200));
        }
        Self {
            driver,
            base,
            session: session.expect("a WebDriver session"),
        }
    }

    pub fn post(&self, path: &str, body: serde_json::Value) -> serde_json::Value {
        let url = format!("{}/session/{}{path}", self.base, self.session);
        ureq::post(&url)
            .send_json(&body)
            .unwrap()
            .into_body()
            .read_json()
            .unwrap()
    }

    pub fn get(&self, path: &str) -> serde_json::Value {
        let url = format!("{}/session/{}{path}", self.base, self.session);
        ureq::get(&url)
            .call()
            .unwrap()
            .into_body()
            .read_json()
            .unwrap()
    }

    pub fn text(&self, css: &str) -> String {
        let id = self.element(css);
        self.get(&format!("/element/{id}/text"))["value"]
            .as_str()
            .unwrap()
            .to_string()
    }

    pub fn screenshot(&self) -> Vec<u8> {
        use base64::Engine;
        let b64 = self.get("/screenshot")["value"]
            .as_str()
            .unwrap()
            .to_string();
        let png = base64::engine::general_purpose::STANDARD
            .decode(b64)
            .unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        // RGBA whatever the PNG's colour type, for comparisons.
        match info.color_type {
            png::ColorType::Rgb => buf
                .chunks(3)
                .flat_map(|p| [p[0], p[1], p[2], 255])
                .collect(),
            _ => buf,
        }
    }
}

impl Browser {
    /// The first element matching `css`, as WebDriver names it.
    pub fn element(&self, css: &str) -> String {
        let found = self.post(
            "/element",
            serde_json::json!({"using": "css selector", "value": css}),
        );
        found["value"]
            .as_object()
            .unwrap()
            .values()
            .next()
            .unwrap()
            .as_str()
            .unwrap()
            .to_string()
    }

    /// Clicks the element matching `css`, as a person would.
    pub fn click(&self, css: &str) {
        let id = self.element(css);
        self.post(&format!("/element/{id}/click"), serde_json::json!({}));
    }

    /// Runs `script` in the page and returns what it returns.
    pub fn execute(&self, script: &str) -> serde_json::Value {
        self.post(
            "/execute/sync",
            serde_json::json!({"script": script, "args": []}),
        )["value"]
            .clone()
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = ureq::delete(&format!("{}/session/{}", self.base, self.session)).call();
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}
