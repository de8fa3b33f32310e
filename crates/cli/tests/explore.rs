//! `proof explore`: its API against `proof render` (frames byte for byte, the inspector against
//! `--pixel`, refusals), and the page in a real headless Chromium driven through the DevTools
//! protocol (docs/explore.md).

mod common;

use common::{proof, tmp};
use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A `proof explore` process on a free loopback port, killed when dropped.
struct Explore {
    child: Child,
    addr: String,
}

impl Explore {
    fn start() -> Explore {
        let mut child = Command::new(env!("CARGO_BIN_EXE_proof"))
            .args(["explore", "--port", "0"])
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let url = line
            .trim()
            .strip_prefix("proof explore: ")
            .unwrap_or_else(|| panic!("{line}"));
        let addr = url
            .trim_start_matches("http://")
            .trim_end_matches('/')
            .to_string();
        Explore { child, addr }
    }

    fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    /// One HTTP/1.1 request: status, headers (lower-case names), body.
    fn request(
        &self,
        method: &str,
        path: &str,
        body: &[u8],
    ) -> (u16, Vec<(String, String)>, Vec<u8>) {
        let mut s = TcpStream::connect(&self.addr).unwrap();
        write!(
            s,
            "{method} {path} HTTP/1.1\r\nHost: {}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
            self.addr,
            body.len()
        )
        .unwrap();
        s.write_all(body).unwrap();
        let mut all = Vec::new();
        s.read_to_end(&mut all).unwrap();
        let end = all.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
        let head = String::from_utf8_lossy(&all[..end]).to_string();
        let mut lines = head.lines();
        let status = lines
            .next()
            .unwrap()
            .split(' ')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        let headers = lines
            .filter_map(|l| l.split_once(':'))
            .map(|(k, v)| (k.trim().to_ascii_lowercase(), v.trim().to_string()))
            .collect();
        (status, headers, all[end + 4..].to_vec())
    }

    fn post(&self, path: &str, body: &Value) -> (u16, Vec<u8>) {
        let (s, _, b) = self.request("POST", path, body.to_string().as_bytes());
        (s, b)
    }

    fn json(&self, path: &str, body: &Value) -> (u16, Value) {
        let (s, b) = self.post(path, body);
        (
            s,
            serde_json::from_slice(&b)
                .unwrap_or_else(|_| panic!("{path}: {}", String::from_utf8_lossy(&b))),
        )
    }

    /// The page's first view, made small for the tests.
    fn view(&self, side: u32) -> Value {
        let (s, _, b) = self.request("GET", "/api/scene", b"");
        assert_eq!(s, 200);
        let mut v = serde_json::from_slice::<Value>(&b).unwrap()["view"].clone();
        v["width"] = json!(side);
        v["height"] = json!(side);
        v
    }

    /// `proof render` of `view` exported as a scene file: the PNG, and `--pixel`'s text.
    fn render(&self, view: &Value, name: &str, pixel: Option<(u32, u32)>) -> (Vec<u8>, String) {
        let (s, e) = self.json("/api/export", &json!({ "view": view }));
        assert_eq!(s, 200, "{e}");
        let scene = tmp("explore", &format!("{name}.toml"));
        std::fs::write(&scene, e["toml"].as_str().unwrap()).unwrap();
        let png = tmp("explore", &format!("{name}.png"));
        let mut args: Vec<String> = vec!["render".into(), scene.display().to_string()];
        args.extend(
            e["args"].as_array().unwrap()[2..]
                .iter()
                .map(|a| a.as_str().unwrap().to_string()),
        );
        let o = args.iter().position(|a| a == "-o").unwrap();
        args[o + 1] = png.display().to_string();
        if let Some((x, y)) = pixel {
            args.extend(["--pixel".into(), format!("{x},{y}")]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, out, err) = proof(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        (std::fs::read(&png).unwrap(), out)
    }
}

impl Drop for Explore {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn frames_equal_proof_render_byte_for_byte() {
    let ex = Explore::start();
    let mut v = ex.view(96);
    // The starting view, then a moved camera, another choice and profile, shadows and a light off.
    for (k, edit) in [
        json!({}),
        json!({"eye": [3.0, 4.0, 9.0], "target": [0.2, 1.0, 0.1], "choice": "float", "samples": 1}),
        json!({"choice": "simple", "profile": "wide", "shadows": false, "filter": "box"}),
        json!({"choice": "gouraud", "perspective": true, "highlight": "half", "viewer": "local", "samples": 16}),
    ]
    .iter()
    .enumerate()
    {
        for (key, val) in edit.as_object().unwrap() {
            v[key] = val.clone();
        }
        if k == 1 {
            // A light's values edited (the ambient's intensity, a positional light moved).
            v["light_values"][0]["intensity"] = json!([0.2, 0.1, 0.05]);
            v["light_values"][7]["position"] = json!([1.0, 2.5, 4.0]);
        }
        if k == 2 {
            v["lights"][1] = json!(false);
            // The simple processor has no positional or spot lights: only the ambient and
            // directional ones.
            let (_, _, b) = ex.request("GET", "/api/scene", b"");
            let scene: Value = serde_json::from_slice(&b).unwrap();
            for (i, l) in scene["lights"].as_array().unwrap().iter().enumerate() {
                if l["kind"] == "positional" || l["kind"] == "spot" {
                    v["lights"][i] = json!(false);
                }
            }
        }
        let (s, png) = ex.post("/api/frame", &json!({ "view": v }));
        assert_eq!(s, 200, "view {k}: {}", String::from_utf8_lossy(&png));
        let (want, _) = ex.render(&v, &format!("frame{k}"), None);
        // proof render's PNG is the expected one.
        proof_filter::evidence::assert_png(&format!("explore-frame{k}"), &png, &want, None);
    }
}

#[test]
fn the_inspector_equals_pixel() {
    let ex = Explore::start();
    let v = ex.view(96);
    for (x, y) in [(48, 60), (10, 90), (70, 40)] {
        let (s, j) = ex.json("/api/pixel", &json!({ "view": v, "x": x, "y": y }));
        assert_eq!(s, 200, "{j}");
        let (_, text) = ex.render(&v, "pixel", Some((x, y)));
        assert_eq!(j["text"].as_str().unwrap(), text);
        // Each processor's steps and its cycles in the timing model are there per surface.
        for o in j["objects"].as_array().unwrap() {
            assert!(!o["cycles"].as_array().unwrap().is_empty(), "{o}");
        }
    }
}

#[test]
fn refusals_bad_profile_escaping_path_oversized_request() {
    let ex = Explore::start();
    let mut v = ex.view(64);
    // A bad custom profile: the TOML loader's message.
    let bad = proof_fixed::profile::BUILTIN[0]
        .1
        .replace("dot_bits = 15", "dot_bits = 40");
    let want = proof_fixed::Profile::parse(&bad, "custom.toml")
        .unwrap_err()
        .to_string();
    v["custom_profile"] = json!(bad);
    let (s, j) = ex.json("/api/frame", &json!({ "view": v }));
    assert_eq!((s, j["error"].as_str().unwrap()), (400, want.as_str()));
    v["custom_profile"] = Value::Null;
    // A profile path that leaves the scene's folder.
    for p in ["../../Cargo.toml", "/etc/passwd", "a/../../x.toml"] {
        v["profile"] = json!(p);
        let (s, j) = ex.json("/api/frame", &json!({ "view": v }));
        assert_eq!(s, 400);
        assert!(
            j["error"]
                .as_str()
                .unwrap()
                .contains("leaves the scene's folder"),
            "{p}: {j}"
        );
    }
    // An oversized body, and an oversized URL.
    let (s, _, _) = ex.request(
        "POST",
        "/api/frame",
        &vec![b' '; proof_explore_max_body() + 1],
    );
    assert_eq!(s, 413);
    let (s, _, _) = ex.request("GET", &format!("/{}", "a".repeat(2000)), b"");
    assert_eq!(s, 414);
    // A frame older than the newest seen is not rendered (a page that moved on).
    v["profile"] = json!("paper");
    let body = json!({ "view": v }).to_string();
    let ask = |seq: u64| {
        let mut s = TcpStream::connect(&ex.addr).unwrap();
        write!(
            s,
            "POST /api/frame HTTP/1.1\r\nHost: x\r\nX-Proof-Seq: {seq}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
            body.len()
        )
        .unwrap();
        let mut all = Vec::new();
        s.read_to_end(&mut all).unwrap();
        String::from_utf8_lossy(&all[..12]).to_string()
    };
    assert!(ask(10).ends_with("200"), "the newest frame");
    assert!(ask(9).ends_with("409"), "an older frame is answered 409");
    // A light value the scene loader refuses, with its message.
    let mut w = v.clone();
    w["light_values"][0]["intensity"] = json!([2.0, 0.0, 0.0]);
    let (s, j) = ex.json("/api/frame", &json!({ "view": w }));
    assert_eq!(s, 400);
    assert!(
        j["error"]
            .as_str()
            .unwrap()
            .contains("every component must lie in [0, 1]"),
        "{j}"
    );
    // Unknown fields and absurd sizes.
    let (s, _) = ex.json("/api/frame", &json!({ "view": v, "bogus": 1 }));
    assert_eq!(s, 400);
    v["profile"] = json!("paper");
    v["width"] = json!(100000);
    let (s, j) = ex.json("/api/frame", &json!({ "view": v }));
    assert_eq!(s, 400, "{j}");
}

/// The explorer's request bound (crates/explore's `MAX_BODY`), as the test sees it.
fn proof_explore_max_body() -> usize {
    64 << 10
}

#[test]
fn maps_and_cost_answer() {
    let ex = Explore::start();
    let v = ex.view(64);
    for kind in ["error", "objects", "saturations", "difference"] {
        let (s, h, b) = ex.request(
            "POST",
            "/api/map",
            json!({"view": v, "kind": kind}).to_string().as_bytes(),
        );
        assert_eq!(s, 200, "{kind}: {}", String::from_utf8_lossy(&b));
        assert!(b.starts_with(b"\x89PNG"));
        let legend = &h.iter().find(|(k, _)| k == "x-proof-legend").unwrap().1;
        let l: Value = serde_json::from_str(legend).unwrap();
        assert!(l["max"].as_f64().unwrap() >= 0.0 && l["stops"].as_array().unwrap().len() > 2);
    }
    let (s, j) = ex.json("/api/cost", &json!({ "view": v }));
    assert_eq!(s, 200, "{j}");
    assert_eq!(j["table5"]["R"], 5);
    assert!(j["measured"]["cycles"].as_u64().unwrap() > 0);
}

// ---- the page in a real headless Chromium, over the DevTools protocol ----

/// A headless Chromium and one page's DevTools session on it (flattened target sessions over
/// the browser's websocket), killed when dropped.
struct Chromium {
    child: Child,
    ws: tungstenite::WebSocket<tungstenite::stream::MaybeTlsStream<TcpStream>>,
    session: String,
    next: u64,
    /// Every event the page sent (console, exceptions, log entries).
    events: Vec<Value>,
    _profile: std::path::PathBuf,
}

fn chromium_binary() -> Option<String> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let dirs: Vec<_> = std::env::split_paths(&path).collect();
    ["chromium", "chromium-browser"]
        .iter()
        .flat_map(|n| dirs.iter().map(move |d| d.join(n)))
        .find(|p| p.is_file())
        .map(|p| p.display().to_string())
}

impl Chromium {
    fn start(bin: &str) -> Chromium {
        let dir = tmp("explore", &format!("chromium-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let mut child = Command::new(bin)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--no-first-run",
                "--disable-dev-shm-usage",
                "--remote-debugging-port=0",
                "--window-size=1500,1100",
                &format!("--user-data-dir={}", dir.display()),
                "about:blank",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // "DevTools listening on ws://127.0.0.1:PORT/devtools/browser/ID" on stderr.
        let mut err = BufReader::new(child.stderr.take().unwrap());
        let mut url = None;
        let mut seen = String::new();
        for _ in 0..200 {
            let mut line = String::new();
            if err.read_line(&mut line).unwrap_or(0) == 0 {
                break;
            }
            if let Some(at) = line.find("ws://") {
                url = Some(line[at..].trim().to_string());
                break;
            }
            seen.push_str(&line);
        }
        let url = url.unwrap_or_else(|| panic!("chromium printed no DevTools address:\n{seen}"));
        // Keep draining stderr so that Chromium never blocks on it.
        std::thread::spawn(move || std::io::copy(&mut err, &mut std::io::sink()));
        let (ws, _) = tungstenite::connect(url.as_str()).unwrap();
        if let tungstenite::stream::MaybeTlsStream::Plain(s) = ws.get_ref() {
            s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
        }
        let mut c = Chromium {
            child,
            ws,
            session: String::new(),
            next: 0,
            events: Vec::new(),
            _profile: dir,
        };
        let t = c.call("Target.createTarget", json!({"url": "about:blank"}));
        let a = c.call(
            "Target.attachToTarget",
            json!({"targetId": t["targetId"], "flatten": true}),
        );
        c.session = a["sessionId"].as_str().unwrap().to_string();
        for m in ["Runtime.enable", "Log.enable", "Page.enable"] {
            c.call(m, json!({}));
        }
        c.call(
            "Emulation.setDeviceMetricsOverride",
            json!({"width": 1500, "height": 1100, "deviceScaleFactor": 1, "mobile": false}),
        );
        c
    }

    /// One DevTools command, its result; events on the way are kept.
    fn call(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        let id = self.next;
        let mut m = json!({"id": id, "method": method, "params": params});
        if !self.session.is_empty() {
            m["sessionId"] = json!(self.session);
        }
        self.ws
            .send(tungstenite::Message::text(m.to_string()))
            .unwrap();
        loop {
            let msg = self.ws.read().unwrap();
            let tungstenite::Message::Text(t) = msg else {
                continue;
            };
            let v: Value = serde_json::from_str(&t).unwrap();
            if v["id"] == json!(id) {
                if let Some(e) = v.get("error") {
                    panic!("{method}: {e}");
                }
                return v["result"].clone();
            }
            if v.get("method").is_some() {
                self.events.push(v);
            }
        }
    }

    /// `expr` evaluated in the page (promises awaited), its value.
    fn eval(&mut self, expr: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expr, "awaitPromise": true, "returnByValue": true}),
        );
        if let Some(e) = r.get("exceptionDetails") {
            panic!("{expr}: {e}");
        }
        r["result"]["value"].clone()
    }

    /// Wait until the page has nothing in flight and `cond` holds.
    fn settle(&mut self, cond: &str) {
        let t = Instant::now();
        while t.elapsed() < Duration::from_secs(120) {
            let expr = format!("!!(window.proof && proof.view && proof.idle() && ({cond}))");
            if self.eval(&expr) == json!(true) {
                return;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        let diag = self.eval(
            "JSON.stringify(['status', 'error', 'profile-error', 'pixel-summary', 'trace'].map(id => id + ': ' + document.getElementById(id).textContent.slice(0, 300)).concat([JSON.stringify(proof.last)]))",
        );
        panic!("the page did not settle on `{cond}`: {diag}");
    }

    fn mouse(&mut self, kind: &str, x: f64, y: f64, buttons: u32) {
        self.call(
            "Input.dispatchMouseEvent",
            json!({"type": kind, "x": x, "y": y, "button": "left", "buttons": buttons, "clickCount": 1}),
        );
    }

    /// The bytes of the PNG the page's `#view` shows (its blob, fetched in the page).
    fn shown(&mut self) -> Vec<u8> {
        let v = self.eval(
            "fetch(document.getElementById('view').src).then(r => r.arrayBuffer()).then(b => Array.from(new Uint8Array(b)))",
        );
        v.as_array()
            .unwrap()
            .iter()
            .map(|b| b.as_u64().unwrap() as u8)
            .collect()
    }

    fn screenshot(&mut self, path: &std::path::Path) {
        let r = self.call(
            "Page.captureScreenshot",
            json!({"format": "png", "captureBeyondViewport": true}),
        );
        std::fs::write(path, base64_decode(r["data"].as_str().unwrap())).unwrap();
    }

    /// Errors the page reported: console errors, exceptions, log entries (network refusals
    /// apart: `(errors, network refusals)`).
    fn errors(&self) -> (Vec<String>, Vec<String>) {
        let (mut errors, mut network) = (Vec::new(), Vec::new());
        for e in &self.events {
            let p = &e["params"];
            match e["method"].as_str().unwrap_or("") {
                "Runtime.consoleAPICalled" if p["type"] == "error" || p["type"] == "assert" => {
                    errors.push(p.to_string())
                }
                "Runtime.exceptionThrown" => errors.push(p.to_string()),
                "Log.entryAdded" if p["entry"]["level"] == "error" => {
                    if p["entry"]["source"] == "network" {
                        network.push(p["entry"].to_string());
                    } else {
                        errors.push(p["entry"].to_string());
                    }
                }
                _ => {}
            }
        }
        (errors, network)
    }
}

impl Drop for Chromium {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn base64_decode(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        _ => 63,
    };
    let b: Vec<u8> = s.bytes().filter(|&c| c != b'=').map(val).collect();
    b.chunks(4)
        .flat_map(|c| {
            let n = c.iter().fold(0u32, |n, &v| n << 6 | v as u32) << (6 * (4 - c.len()));
            let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
            bytes.into_iter().take(c.len() * 3 / 4)
        })
        .collect()
}

/// The page in Chromium: load, drag the camera, switch the shading choice and the profile,
/// toggle a light, click a pixel, a bad custom profile; the image shown equals `proof render`
/// of the same view byte for byte, the inspector `--pixel`, and the console has no errors.
#[test]
fn the_page_in_headless_chromium() {
    let Some(bin) = chromium_binary() else {
        let msg = "explore e2e: NOT RUN: no chromium on PATH (scripts/install-deps installs Debian's chromium)";
        eprintln!("{msg}");
        println!("{msg}");
        // Never a silent pass where the checks are meant to run.
        assert!(std::env::var("CI").as_deref() != Ok("true"), "{msg}");
        return;
    };
    let ex = Explore::start();
    let mut c = Chromium::start(&bin);
    c.call("Page.navigate", json!({"url": ex.url()}));
    c.settle("proof.frames > 0");
    // 1. The first frame as proof render makes it.
    let check = |c: &mut Chromium, name: &str| {
        let view = c.eval("proof.shown");
        assert_eq!(
            view,
            c.eval("proof.view"),
            "{name}: the page shows an older view"
        );
        let (want, _) = ex.render(&view, name, None);
        proof_filter::evidence::assert_png(&format!("explore-{name}"), &c.shown(), &want, None);
        view
    };
    check(&mut c, "e2e-load");
    // 2. Drag the camera (orbit): 1 subsample while dragging, the full count at rest.
    let r = c.eval("(() => { const r = document.getElementById('view').getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; })()");
    let r: Vec<f64> = r
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let (cx, cy) = (r[0] + r[2] / 2.0, r[1] + r[3] / 2.0);
    let eye0 = c.eval("proof.view.eye");
    c.mouse("mousePressed", cx, cy, 1);
    for k in 1..=8 {
        c.mouse("mouseMoved", cx + 12.0 * k as f64, cy + 4.0 * k as f64, 1);
        std::thread::sleep(Duration::from_millis(30));
    }
    c.mouse("mouseReleased", cx + 96.0, cy + 32.0, 0);
    c.settle("JSON.stringify(proof.shown) === JSON.stringify(proof.view)");
    assert!(
        c.eval("proof.previews").as_u64().unwrap() > 0,
        "no preview frame (1 subsample) was shown while dragging"
    );
    assert_ne!(
        c.eval("proof.view.eye"),
        eye0,
        "the drag did not move the camera"
    );
    check(&mut c, "e2e-drag");
    // 3. Another shading choice, another profile, a light off.
    c.eval("(() => { const s = document.getElementById('choice'); s.value = 'float'; s.dispatchEvent(new Event('change')); })()");
    c.settle("proof.shown.choice === 'float'");
    check(&mut c, "e2e-float");
    c.eval("(() => { const s = document.getElementById('choice'); s.value = 'exact'; s.dispatchEvent(new Event('change')); const p = document.getElementById('profile'); p.value = 'wide'; p.dispatchEvent(new Event('change')); })()");
    c.settle("proof.shown.profile === 'wide' && proof.shown.choice === 'exact'");
    check(&mut c, "e2e-wide");
    c.eval("document.getElementById('light-1').click()");
    c.settle("proof.shown.lights[1] === false");
    check(&mut c, "e2e-light");
    c.eval("(() => { const i = document.getElementById('light-0-intensity-0'); i.value = '0.1'; i.dispatchEvent(new Event('change')); })()");
    c.settle("proof.shown.light_values[0].intensity[0] === 0.1");
    let view = check(&mut c, "e2e-light-value");
    // 4. Click a pixel: the inspector shows what --pixel prints.
    let (x, y) = (200u32, 330u32);
    let w = view["width"].as_f64().unwrap();
    // The image is shown at its size; Chromium delivers whole CSS pixels, so the click goes
    // to the first whole pixel at or after the pixel's left (top) edge.
    assert_eq!(r[2], w, "the image is shown scaled");
    let (px, py) = ((r[0] + x as f64).ceil(), (r[1] + y as f64).ceil());
    c.mouse("mousePressed", px, py, 1);
    c.mouse("mouseReleased", px, py, 0);
    c.settle(&format!(
        "proof.lastPixel && proof.lastPixel.x === {x} && proof.lastPixel.y === {y}"
    ));
    let (_, text) = ex.render(&view, "e2e-pixel", Some((x, y)));
    assert_eq!(
        c.eval("document.getElementById('trace').textContent"),
        json!(text)
    );
    // 5. A map with its legend, and the cost panel.
    c.eval("(() => { const s = document.getElementById('map-kind'); s.value = 'error'; s.dispatchEvent(new Event('change')); })()");
    c.settle("proof.legend && proof.legend.kind === 'error'");
    c.eval("document.getElementById('cost-run').click()");
    c.settle("document.getElementById('util').children.length > 0");
    let shot =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/explore-e2e.png");
    c.screenshot(&shot);
    // 6. A bad custom profile: the loader's refusal is shown, the image stays.
    let bad = proof_fixed::profile::BUILTIN[0]
        .1
        .replace("dot_bits = 15", "dot_bits = 40");
    let want = proof_fixed::Profile::parse(&bad, "custom.toml")
        .unwrap_err()
        .to_string();
    c.eval(&format!(
        "(() => {{ document.getElementById('custom').open = true; document.getElementById('profile-text').value = {}; document.getElementById('profile-apply').click(); }})()",
        json!(bad)
    ));
    c.settle("document.getElementById('profile-error').textContent.length > 0");
    assert_eq!(
        c.eval("document.getElementById('profile-error').textContent"),
        json!(want)
    );
    let shot = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../target/explore-e2e-profile.png");
    c.screenshot(&shot);
    // 7. The console: no errors; the network saw exactly the one refusal asked for.
    let (errors, network) = c.errors();
    assert!(errors.is_empty(), "console errors: {errors:#?}");
    assert!(
        network.len() <= 1,
        "network errors besides the refused profile: {network:#?}"
    );
}
