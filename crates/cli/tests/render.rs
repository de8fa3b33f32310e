//! End-to-end tests of `proof render`: golden images for every shading choice, the float
//! choice against an independent evaluation of equations (1)-(3), shadows where geometry
//! puts them, refusals of malformed input, atomic output, and the assimp test models.
//!
//! `PROOF_BLESS=1 cargo test -p proof-cli --test render` rewrites the golden images.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn proof(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_proof"))
        .args(args)
        .output()
        .expect("run proof")
}

fn here() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("proof-render-test-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn render(scene: &Path, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = proof(&args);
    assert!(
        o.status.success(),
        "proof {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Compare with (or, under PROOF_BLESS=1, write) a golden image; `tolerance` in 8-bit levels.
fn golden(name: &str, scene: &str, extra: &[&str], tolerance: u8) {
    let out = tmp(&format!("{name}.png"));
    render(&here().join("scenes").join(scene), &out, extra);
    let gold = here().join("golden").join(format!("{name}.png"));
    if std::env::var_os("PROOF_BLESS").is_some() {
        std::fs::copy(&out, &gold).unwrap();
        return;
    }
    let want = std::fs::read(&gold)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with PROOF_BLESS=1)", gold.display()));
    let got = std::fs::read(&out).unwrap();
    proof_filter::evidence::assert_png(name, &got, &want, Some(tolerance));
}

#[test]
fn golden_exact() {
    golden("small-exact", "small.toml", &["--shading", "exact"], 0);
}

#[test]
fn golden_exact_mitchell_perspective() {
    golden(
        "small-exact-mitchell-perspective",
        "small.toml",
        &[
            "--shading",
            "exact",
            "--filter",
            "mitchell",
            "--perspective",
        ],
        0,
    );
}

#[test]
fn golden_simple() {
    golden(
        "small-simple",
        "small-directional.toml",
        &["--shading", "simple"],
        0,
    );
}

#[test]
fn golden_float() {
    golden("small-float", "small.toml", &["--shading", "float"], 1);
}

#[test]
fn golden_gouraud() {
    golden("small-gouraud", "small.toml", &["--shading", "gouraud"], 1);
}

#[test]
fn simple_refuses_positional_lights() {
    let out = tmp("refused.png");
    let o = proof(&[
        "render",
        here().join("scenes/small.toml").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--shading",
        "simple",
    ]);
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("positional"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.exists());
}

// ---- an independent evaluation of the OpenGL camera and equations (1)-(3) ----

type V = [f64; 3];
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: V) -> V {
    let l = dot(a, a).sqrt();
    [a[0] / l, a[1] / l, a[2] / l]
}

/// The world-space ray through the centre of pixel (x, y) (row 0 at the top) of a
/// gluLookAt + gluPerspective camera.
#[allow(clippy::too_many_arguments)]
fn ray(eye: V, target: V, up: V, fov_y: f64, w: u32, h: u32, x: f64, y: f64) -> V {
    let f = norm(sub(target, eye));
    let s = norm(cross(f, up));
    let u = cross(s, f);
    let t = (fov_y.to_radians() / 2.0).tan();
    let ndc_x = 2.0 * (x + 0.5) / w as f64 - 1.0;
    let ndc_y = 1.0 - 2.0 * (y + 0.5) / h as f64;
    let aspect = w as f64 / h as f64;
    norm(add(
        f,
        add(
            [
                s[0] * ndc_x * t * aspect,
                s[1] * ndc_x * t * aspect,
                s[2] * ndc_x * t * aspect,
            ],
            [u[0] * ndc_y * t, u[1] * ndc_y * t, u[2] * ndc_y * t],
        ),
    ))
}

const FLOAT_SCENE: &str = r#"
[camera]
eye = [0.7, 2.0, 3.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov_y = 50.0
near = 0.1
far = 20.0

[image]
width = 80
height = 60
samples = 1
background = [0.0, 0.0, 0.0]
filter = "box"
encoding = "linear16"

[shading]
choice = "float"
interpolation = "perspective"

[[light]]
type = "ambient"
intensity = [0.1, 0.1, 0.1]

[[light]]
type = "directional"
direction = [0.3, 1.0, 0.2]
intensity = [0.4, 0.3, 0.2]

[[light]]
type = "positional"
position = [-0.5, 1.0, 0.5]
intensity = [0.5, 0.5, 0.6]

[[object]]
mesh = "builtin:plane"
material = { ka = [0.5, 0.5, 0.5], kd = [0.6, 0.5, 0.4], ks = [0.5, 0.5, 0.5], m = 20 }
"#;

#[test]
fn float_agrees_with_an_independent_evaluation_at_pixel_centres() {
    let scene = tmp("float.toml");
    std::fs::write(&scene, FLOAT_SCENE).unwrap();
    let out = tmp("float.png");
    render(&scene, &out, &[]);
    let img = image::open(&out).unwrap().to_rgb16();
    let (eye, target, up) = ([0.7, 2.0, 3.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    let e = norm(sub(eye, target));
    let hit = |x: f64, y: f64| -> Option<V> {
        let d = ray(eye, target, up, 50.0, 80, 60, x, y);
        let t = -eye[1] / d[1];
        let p = add(eye, [d[0] * t, d[1] * t, d[2] * t]);
        (t > 0.0 && p[0].abs() <= 1.0 && p[2].abs() <= 1.0).then_some(p)
    };
    let mut checked = 0;
    for y in 0..60u32 {
        for x in 0..80u32 {
            let (fx, fy) = (x as f64, y as f64);
            // Skip pixels at the plane's border, where the fill rule decides.
            let near = [(-0.6, 0.0), (0.6, 0.0), (0.0, -0.6), (0.0, 0.6)]
                .map(|(dx, dy)| hit(fx + dx, fy + dy).is_some());
            let got = img.get_pixel(x, y).0.map(|v| v as f64 / 65535.0);
            match hit(fx, fy) {
                Some(p) if near.iter().all(|&b| b) => {
                    // Equations (1)-(3): N = +y, E the constant eye direction, printed H.
                    let n = [0.0, 1.0, 0.0];
                    let (ka, kd, ks, m) = ([0.5; 3], [0.6, 0.5, 0.4], [0.5; 3], 20.0);
                    let ld = norm([0.3, 1.0, 0.2]);
                    let hd = norm(add(ld, e));
                    let pp = [-0.5, 1.0, 0.5];
                    let lp = norm(sub(pp, p));
                    let hp = norm(add(e, sub(pp, p)));
                    let (id, ip) = ([0.4, 0.3, 0.2], [0.5, 0.5, 0.6]);
                    for c in 0..3 {
                        let want = ka[c] * 0.1
                            + kd[c] * id[c] * dot(n, ld).max(0.0)
                            + ks[c] * id[c] * dot(n, hd).max(0.0).powf(m)
                            + kd[c] * ip[c] * dot(n, lp).max(0.0)
                            + ks[c] * ip[c] * dot(n, hp).max(0.0).powf(m);
                        let want = want.min(1.0);
                        assert!(
                            (got[c] - want).abs() < 1e-4,
                            "pixel {x},{y} channel {c}: got {}, want {want}",
                            got[c]
                        );
                    }
                    checked += 1;
                }
                None if near.iter().all(|&b| !b) => {
                    assert_eq!(got, [0.0; 3], "pixel {x},{y} should be background")
                }
                _ => {}
            }
        }
    }
    assert!(checked > 400, "only {checked} pixels checked");
}

/// A triangle in y = 0 with non-unit, differing file normals, scaled non-uniformly: the
/// renderer must take each vertex normal through the normal matrix and normalize it there
/// (as OpenGL's `GL_NORMALIZE`), before the per-pixel interpolation (docs/render.md,
/// "Conventions").
const SCALED_OBJ: &str =
    "v -1 0 -1\nv 0 0 1\nv 1 0 -1\nvn 1 2 0.5\nvn 0 3 -1\nvn -0.5 0.8 0\nf 1//1 2//2 3//3\n";
const SCALE: V = [1.6, 0.5, 1.0];

#[test]
fn float_normalizes_vertex_normals_after_the_normal_matrix() {
    let obj = tmp("scaled.obj");
    std::fs::write(&obj, SCALED_OBJ).unwrap();
    let scene = tmp("scaled.toml");
    let text = FLOAT_SCENE.replace(
        "mesh = \"builtin:plane\"",
        &format!("mesh = {:?}\nscale = {SCALE:?}", obj.to_str().unwrap()),
    );
    std::fs::write(&scene, text).unwrap();
    let out = tmp("scaled.png");
    render(&scene, &out, &[]);
    let img = image::open(&out).unwrap().to_rgb16();
    let (eye, target, up) = ([0.7, 2.0, 3.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    let e = norm(sub(eye, target));
    // World vertices (the plane stays y = 0) and normals: the normal matrix of a scale is the
    // inverse scale; `unit` normalizes each (GL_NORMALIZE), `raw` would not.
    let file = [[1.0, 2.0, 0.5], [0.0, 3.0, -1.0], [-0.5, 0.8, 0.0]];
    let raw: Vec<V> = file
        .iter()
        .map(|n| [n[0] / SCALE[0], n[1] / SCALE[1], n[2] / SCALE[2]])
        .collect();
    let unit: Vec<V> = raw.iter().map(|&n| norm(n)).collect();
    let corner = [[-1.0, -1.0], [0.0, 1.0], [1.0, -1.0]].map(|c: [f64; 2]| [c[0] * SCALE[0], c[1]]);
    // Barycentric weights of (x, z) in the triangle, perspective-correct by construction (the
    // ray's world-space hit point).
    let weights = |x: f64, z: f64| -> [f64; 3] {
        let [a, b, c] = corner;
        let area = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
            (q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1])
        };
        let t = area(a, b, c);
        let p = [x, z];
        [area(p, b, c) / t, area(a, p, c) / t, area(a, b, p) / t]
    };
    let hit = |x: f64, y: f64| -> Option<(V, [f64; 3])> {
        let d = ray(eye, target, up, 50.0, 80, 60, x, y);
        let t = -eye[1] / d[1];
        let p = add(eye, [d[0] * t, d[1] * t, d[2] * t]);
        let w = weights(p[0], p[2]);
        (t > 0.0 && w.iter().all(|&w| w >= 0.0)).then_some((p, w))
    };
    let shade = |n: V, p: V| -> V {
        let (ka, kd, ks, m) = ([0.5; 3], [0.6, 0.5, 0.4], [0.5; 3], 20.0);
        let ld = norm([0.3, 1.0, 0.2]);
        let hd = norm(add(ld, e));
        let pp = [-0.5, 1.0, 0.5];
        let lp = norm(sub(pp, p));
        let hp = norm(add(e, sub(pp, p)));
        let (id, ip) = ([0.4, 0.3, 0.2], [0.5, 0.5, 0.6]);
        [0, 1, 2].map(|c| {
            let v = ka[c] * 0.1
                + kd[c] * id[c] * dot(n, ld).max(0.0)
                + ks[c] * id[c] * dot(n, hd).max(0.0).powf(m)
                + kd[c] * ip[c] * dot(n, lp).max(0.0)
                + ks[c] * ip[c] * dot(n, hp).max(0.0).powf(m);
            v.min(1.0)
        })
    };
    let blend = |ns: &[V], w: [f64; 3]| -> V {
        norm([0, 1, 2].map(|c| (0..3).map(|k| w[k] * ns[k][c]).sum::<f64>()))
    };
    let (mut checked, mut telling) = (0, 0);
    for y in 0..60u32 {
        for x in 0..80u32 {
            let (fx, fy) = (x as f64, y as f64);
            // Skip pixels at the triangle's border, where the fill rule decides.
            let near = [(-0.6, 0.0), (0.6, 0.0), (0.0, -0.6), (0.0, 0.6)]
                .map(|(dx, dy)| hit(fx + dx, fy + dy).is_some());
            let Some((p, w)) = hit(fx, fy).filter(|_| near.iter().all(|&b| b)) else {
                continue;
            };
            let got = img.get_pixel(x, y).0.map(|v| v as f64 / 65535.0);
            let want = shade(blend(&unit, w), p);
            for c in 0..3 {
                assert!(
                    (got[c] - want[c]).abs() < 1e-4,
                    "pixel {x},{y} channel {c}: got {}, want {} (normals normalized after the normal matrix)",
                    got[c],
                    want[c]
                );
            }
            // Where the normals left unnormalized would give another colour, the test tells
            // the two conventions apart.
            let other = shade(blend(&raw, w), p);
            telling += (0..3).any(|c| (other[c] - want[c]).abs() > 1e-3) as u32;
            checked += 1;
        }
    }
    assert!(checked > 300, "only {checked} pixels checked");
    assert!(
        telling > checked / 2,
        "only {telling} of {checked} pixels tell the conventions apart"
    );
}

const SHADOW_SCENE: &str = r#"
[camera]
eye = [0.0, 6.0, 4.0]
target = [0.0, 0.0, 0.0]
fov_y = 50.0
near = 0.5
far = 30.0

[image]
width = 96
height = 96
samples = 1
encoding = "linear16"

[shading]
choice = "exact"

[[light]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]

[[light]]
type = "directional"
direction = [0.0, 1.0, 0.0]
intensity = [0.6, 0.6, 0.6]

[[object]]
mesh = "builtin:plane"
scale = 3.0
material = { ka = [1.0, 1.0, 1.0], kd = [1.0, 1.0, 1.0], ks = [0.0, 0.0, 0.0], m = 1 }

[[object]]
mesh = "builtin:cube"
translate = [0.5, 1.5, 0.0]
scale = 0.5
material = { ka = [1.0, 0.0, 0.0], kd = [1.0, 0.0, 0.0], ks = [0.0, 0.0, 0.0], m = 1 }
"#;

#[test]
fn shadow_falls_where_geometry_says() {
    let scene = tmp("shadow.toml");
    std::fs::write(&scene, SHADOW_SCENE).unwrap();
    let out = tmp("shadow.png");
    render(&scene, &out, &[]);
    let img = image::open(&out).unwrap().to_rgb16();
    let eye = [0.0, 6.0, 4.0];
    let (mut dark, mut lit) = (0, 0);
    for y in 0..96u32 {
        for x in 0..96u32 {
            let d = ray(
                eye,
                [0.0; 3],
                [0.0, 1.0, 0.0],
                50.0,
                96,
                96,
                x as f64,
                y as f64,
            );
            let t = -eye[1] / d[1];
            let p = add(eye, [d[0] * t, d[1] * t, d[2] * t]);
            if !(t > 0.0 && p[0].abs() < 2.9 && p[2].abs() < 2.9) {
                continue;
            }
            // Skip floor points the cube hides from the eye (slab test on [0, 1]×[1, 2]×[-.5, .5]).
            let (lo, hi) = ([0.0, 1.0, -0.5], [1.0, 2.0, 0.5]);
            let (mut t0, mut t1) = (0.0f64, t);
            for k in 0..3 {
                let (a, b) = ((lo[k] - eye[k]) / d[k], (hi[k] - eye[k]) / d[k]);
                t0 = t0.max(a.min(b));
                t1 = t1.min(a.max(b));
            }
            if t0 <= t1 + 0.05 {
                continue;
            }
            let g = img.get_pixel(x, y).0[1] as f64 / 65535.0;
            // The vertical light puts the cube's shadow on [0, 1] × [-0.5, 0.5].
            let inside = p[0] > 0.05 && p[0] < 0.95 && p[2].abs() < 0.45;
            let outside = p[0] < -0.05 || p[0] > 1.05 || p[2].abs() > 0.55;
            if inside {
                assert!(
                    (g - 0.2).abs() < 0.01,
                    "pixel {x},{y} at {p:?} should be in shadow: {g}"
                );
                dark += 1;
            } else if outside {
                assert!(
                    (g - 0.8).abs() < 0.01,
                    "pixel {x},{y} at {p:?} should be lit: {g}"
                );
                lit += 1;
            }
        }
    }
    assert!(dark > 50 && lit > 1000, "dark {dark} lit {lit}");
}

// ---- bad input ----

fn refused(scene_text: &str, expect: &[&str]) {
    let scene = tmp("bad.toml");
    std::fs::write(&scene, scene_text).unwrap();
    let out = tmp("bad.png");
    std::fs::write(&out, b"previous good file").unwrap();
    let o = proof(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    for e in expect {
        assert!(err.contains(e), "`{e}` not in: {err}");
    }
    // The failed render left the old file as it was.
    assert_eq!(std::fs::read(&out).unwrap(), b"previous good file");
}

const BASE: &str = "[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\n[image]\nwidth = 16\nheight = 16\n[[object]]\nmesh = \"builtin:cube\"\n";

#[test]
fn malformed_scenes_are_refused_with_file_line_and_cause() {
    refused(
        &BASE.replace("height = 16", "height = 16\ncolour = 3"),
        &["bad.toml:7", "colour"],
    );
    refused(
        &BASE.replace("width = 16", "width = \"x\""),
        &["bad.toml:5"],
    );
    refused(
        &BASE.replace("width = 16", "width = 0"),
        &["bad.toml:5", "width"],
    );
    refused(
        &BASE.replace("width = 16", "width = 1000000"),
        &["bad.toml:5", "width"],
    );
    refused(
        &BASE.replace(
            "width = 16\nheight = 16",
            "width = 16384\nheight = 16384\nsamples = 64",
        ),
        &["exceeds"],
    );
    refused(
        &BASE.replace("builtin:cube", "no-such-mesh.obj"),
        &["bad.toml:8", "not found"],
    );
    refused("[camera\n", &["bad.toml:1"]);
    let obj = tmp("broken.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nf 1 2 9\n").unwrap();
    refused(
        &BASE.replace("builtin:cube", obj.to_str().unwrap()),
        &["broken.obj:3", "vertex 9"],
    );
}

#[test]
fn stream_is_recorded_and_replays() {
    let out = tmp("rec.png");
    let rec = tmp("rec.stream");
    render(
        &here().join("scenes/small.toml"),
        &out,
        &["--stream", rec.to_str().unwrap(), "--samples", "4"],
    );
    let o = proof(&["stream", rec.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn stats_and_pixel_trace() {
    let out = tmp("stats.png");
    let o = proof(&[
        "render",
        here().join("scenes/small.toml").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--stats",
        "--pixel",
        "32,30",
    ]);
    assert!(o.status.success());
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        s.contains("surfaces per covered pixel")
            && s.contains("objects per pixel (Table 5's o, over all")
            && s.contains("saturations"),
        "{s}"
    );
    assert!(s.contains("pixel 32,30") && s.contains("I_in"), "{s}");
}

/// Every .obj and .ply of Debian's assimp-testmodels renders or is refused cleanly.
#[test]
fn assimp_test_models_render_or_are_refused() {
    let root = Path::new("/usr/share/assimp/models");
    if !root.is_dir() {
        eprintln!(
            "NOTICE: {} absent (scripts/install-deps installs it); assimp sweep skipped",
            root.display()
        );
        return;
    }
    let mut files = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if matches!(
                p.extension()
                    .and_then(|e| e.to_str())
                    .map(str::to_ascii_lowercase)
                    .as_deref(),
                Some("obj" | "ply")
            ) {
                files.push(p);
            }
        }
    }
    files.sort();
    assert!(!files.is_empty());
    let (mut ok, mut bad) = (0, 0);
    for (i, f) in files.iter().enumerate() {
        let scene = tmp(&format!("assimp{i}.toml"));
        std::fs::write(&scene, format!("[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\n[image]\nwidth = 32\nheight = 32\nsamples = 4\n[[light]]\ntype = \"directional\"\ndirection = [1, 1, 1]\nintensity = [1, 1, 1]\n[[object]]\nmesh = {:?}\n", f.to_str().unwrap())).unwrap();
        let out = tmp(&format!("assimp{i}.png"));
        let _ = std::fs::remove_file(&out);
        let mut child = Command::new(env!("CARGO_BIN_EXE_proof"))
            .args([
                "render",
                scene.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
            ])
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let t = std::time::Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if t.elapsed().as_secs() > 120 {
                let _ = child.kill();
                panic!("{}: render hangs", f.display());
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
        match status.code() {
            Some(0) => {
                image::open(&out).unwrap_or_else(|e| panic!("{}: bad PNG: {e}", f.display()));
                ok += 1;
            }
            Some(1) => {
                let name = f.file_name().unwrap().to_str().unwrap();
                assert!(
                    err.contains(name),
                    "{}: the error does not name the file: {err}",
                    f.display()
                );
                assert!(
                    !out.exists(),
                    "{}: a refused render left a PNG",
                    f.display()
                );
                bad += 1;
            }
            other => panic!("{}: exit {other:?} (a panic?): {err}", f.display()),
        }
    }
    eprintln!(
        "assimp-testmodels: {ok} rendered, {bad} refused of {}",
        files.len()
    );
}

/// `--rtl`'s options are refused without it, and it shades only the processors' fixed point
/// (the frame on the RTL itself is checked in crates/rtl-cosim's co-simulation test).
#[test]
fn rtl_options_are_checked() {
    let out = tmp("rtl.png");
    let o = proof(&["render", "--pipelines", "2", "-o", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--rtl"));
    let o = proof(&[
        "render",
        "--rtl",
        "--shading",
        "float",
        "--size",
        "8x8",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("exact or simple"));
    let o = proof(&[
        "render",
        "--rtl",
        "--deal",
        "diagonal",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--deal"));
}
