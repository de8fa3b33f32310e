//! The HTTP face of the explorer, on `tiny_http` (a small synchronous server: the explorer
//! serves one page to one person, and every answer is a frame computed on the render crate's
//! own thread pool, so an async stack would add dependencies and nothing else).
//!
//! Rules it keeps:
//! 1. It binds where it is told, loopback by default (the CLI's `--bind 127.0.0.1`).
//! 2. A request's body is at most [`MAX_BODY`] bytes and its URL at most [`MAX_URL`]; larger
//!    ones are refused (413, 414) before anything is computed.
//! 3. Frames are answered latest first: the page numbers its frame requests (`X-Proof-Seq`);
//!    one older than the newest seen is answered 409 without being rendered, so a page that
//!    gave up on a frame (a drag moves on, a tab closes) costs no frame more than the one in
//!    progress. An answer the client no longer reads is dropped.
//! 4. Every refusal is `{"error": message}` with the library's message.

use crate::api::{Explorer, View};
use serde::Deserialize;
use serde_json::json;
use std::io::Read;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use tiny_http::{Header, Method, Response, StatusCode};

/// The largest request body: a view with a custom profile's text is a few KiB.
pub const MAX_BODY: usize = 64 << 10;
/// The longest URL the page sends.
pub const MAX_URL: usize = 1024;

const INDEX: &str = include_str!("../page/index.html");
const SCRIPT: &str = include_str!("../page/app.js");
const STYLE: &str = include_str!("../page/style.css");

/// What the page posts to `/api/...`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Ask {
    view: View,
    #[serde(default)]
    x: u32,
    #[serde(default)]
    y: u32,
    #[serde(default)]
    kind: Option<String>,
    #[serde(default)]
    other: Option<String>,
}

/// A running explorer server.
pub struct Server {
    http: Arc<tiny_http::Server>,
    explorer: Arc<Explorer>,
    newest: Arc<AtomicU64>,
}

type Answer = Response<std::io::Cursor<Vec<u8>>>;

fn header(k: &str, v: &str) -> Header {
    Header::from_bytes(k.as_bytes(), v.as_bytes()).expect("a valid header")
}

fn bytes(status: u16, kind: &str, body: Vec<u8>) -> Answer {
    Response::from_data(body)
        .with_status_code(StatusCode(status))
        .with_header(header("Content-Type", kind))
        .with_header(header("Cache-Control", "no-store"))
}

fn error(status: u16, message: &str) -> Answer {
    bytes(
        status,
        "application/json",
        json!({ "error": message }).to_string().into_bytes(),
    )
}

impl Server {
    /// Bind `bind:port` (port 0: any free port).
    pub fn bind(explorer: Explorer, bind: &str, port: u16) -> Result<Server, String> {
        let http = tiny_http::Server::http((bind, port))
            .map_err(|e| format!("cannot listen on {bind}:{port}: {e}"))?;
        Ok(Server {
            http: Arc::new(http),
            explorer: Arc::new(explorer),
            newest: Arc::new(AtomicU64::new(0)),
        })
    }

    /// The page's address.
    pub fn url(&self) -> String {
        match self.http.server_addr() {
            tiny_http::ListenAddr::IP(a) => format!("http://{a}/"),
            #[allow(unreachable_patterns)]
            _ => "http://localhost/".into(),
        }
    }

    /// Serve on `threads` threads until the process ends.
    pub fn run(self, threads: usize) {
        let workers: Vec<_> = (0..threads.max(1))
            .map(|_| {
                let (http, ex, newest) = (
                    self.http.clone(),
                    self.explorer.clone(),
                    self.newest.clone(),
                );
                std::thread::spawn(move || {
                    while let Ok(rq) = http.recv() {
                        serve(&ex, &newest, rq);
                    }
                })
            })
            .collect();
        for w in workers {
            let _ = w.join();
        }
    }

    /// Serve in the background (tests).
    pub fn spawn(self, threads: usize) -> String {
        let url = self.url();
        std::thread::spawn(move || self.run(threads));
        url
    }
}

/// One request, answered.
fn serve(ex: &Explorer, newest: &AtomicU64, mut rq: tiny_http::Request) {
    let answer = answer(ex, newest, &mut rq);
    // A client that went away does not read its answer: nothing else to do.
    let _ = rq.respond(answer);
}

fn answer(ex: &Explorer, newest: &AtomicU64, rq: &mut tiny_http::Request) -> Answer {
    // 1. Bounds first (rule 2).
    if rq.url().len() > MAX_URL {
        return error(414, &format!("the URL is longer than {MAX_URL} bytes"));
    }
    if rq.body_length().is_some_and(|n| n > MAX_BODY) {
        return error(
            413,
            &format!("the request body is larger than {MAX_BODY} bytes"),
        );
    }
    let path = rq.url().split('?').next().unwrap_or("").to_string();
    // 2. The page and the scene.
    match (rq.method(), path.as_str()) {
        (Method::Get, "/") => return bytes(200, "text/html; charset=utf-8", INDEX.into()),
        (Method::Get, "/app.js") => {
            return bytes(200, "text/javascript; charset=utf-8", SCRIPT.into())
        }
        (Method::Get, "/style.css") => return bytes(200, "text/css; charset=utf-8", STYLE.into()),
        (Method::Get, "/favicon.ico") => return bytes(204, "image/x-icon", Vec::new()),
        (Method::Get, "/api/scene") => {
            return bytes(
                200,
                "application/json",
                ex.describe().to_string().into_bytes(),
            )
        }
        (Method::Post, p) if p.starts_with("/api/") => {}
        _ => return error(404, &format!("no such page: {path}")),
    }
    // 3. The body, read at most MAX_BODY + 1 bytes (a chunked body has no length up front).
    let mut body = Vec::new();
    if let Err(e) = rq
        .as_reader()
        .take(MAX_BODY as u64 + 1)
        .read_to_end(&mut body)
    {
        return error(400, &format!("reading the request: {e}"));
    }
    if body.len() > MAX_BODY {
        return error(
            413,
            &format!("the request body is larger than {MAX_BODY} bytes"),
        );
    }
    let ask: Ask = match serde_json::from_slice(&body) {
        Ok(a) => a,
        Err(e) => return error(400, &format!("the request: {e}")),
    };
    // 4. The API (rule 3 for frames).
    let seq = rq
        .headers()
        .iter()
        .find(|h| h.field.equiv("X-Proof-Seq"))
        .and_then(|h| h.value.as_str().parse::<u64>().ok());
    let v = &ask.view;
    let json = |r: Result<serde_json::Value, crate::Refused>| match r {
        Ok(j) => bytes(200, "application/json", j.to_string().into_bytes()),
        Err(e) => error(400, &e.0),
    };
    match path.as_str() {
        "/api/frame" => {
            if let Some(s) = seq {
                if newest.fetch_max(s, Ordering::SeqCst) > s {
                    return error(409, "superseded by a newer frame");
                }
            }
            match ex.png(v) {
                Ok(png) => bytes(200, "image/png", png),
                Err(e) => error(400, &e.0),
            }
        }
        "/api/pixel" => json(ex.pixel(v, ask.x, ask.y)),
        "/api/export" => json(ex.export(v)),
        "/api/cost" => json(ex.cost(v)),
        "/api/map" => match ex.map(
            v,
            ask.kind.as_deref().unwrap_or("error"),
            ask.other.as_deref(),
        ) {
            Ok((png, legend)) => bytes(200, "image/png", png)
                .with_header(header("X-Proof-Legend", &legend.to_string())),
            Err(e) => error(400, &e.0),
        },
        _ => error(404, &format!("no such request: {path}")),
    }
}
