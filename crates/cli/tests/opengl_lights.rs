//! Past the paper's light model (issue 16), validated against OpenGL: scenes with spot lights,
//! distance attenuation and a local viewer rendered by `proof render --shading float
//! --perspective --samples 1` and by the peer harness's fixed-function pass (bench/peer/peer.c:
//! the OpenGL 1.x lighting equations per pixel in GLSL, on Mesa's llvmpipe), compared pixel by
//! pixel in sRGB 8-bit: at least [`MIN_WITHIN_ONE_STEP`] of the pixels within one step
//! (docs/bench.md, "The light-model validation"). The exact choice (the golden model) is
//! compared too and its figures printed, as information.
//!
//! The peer needs EGL and Mesa (scripts/peer-deps installs them); where they cannot be
//! installed or started this test fails and says so: it does not pass without OpenGL.
//!
//! `cargo test --release -p proof-cli --test opengl_lights -- --nocapture` prints the figures.

use proof_bench::peer::{peer_dir, read_ppm, Peer};
use proof_bench::view::{Lighting, MeshView, PointLight, Spot};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The bar: pixels whose three channels are all within one 8-bit step of OpenGL's.
const MIN_WITHIN_ONE_STEP: f64 = 0.999;

/// Every image's size: small enough for a test, large enough that a cone edge or a highlight
/// covers thousands of pixels.
const WIDTH: u32 = 320;
const HEIGHT: u32 = 240;

/// A built-in mesh placed in the world: `scale` then `translate` (no rotation needed here).
struct Part {
    builtin: &'static str,
    scale: f64,
    translate: [f64; 3],
}

/// One validation scene: its geometry (merged into one PLY, which both sides read) and the
/// view, lights and material, written as the peer's config and as the scene file.
struct Case {
    name: &'static str,
    parts: Vec<Part>,
    view: MeshView,
}

/// The directory of the test's files: `target/peer/light-model/`.
fn dir() -> PathBuf {
    let d = peer_dir().join("light-model");
    std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display()));
    d
}

/// The parts as one binary little-endian PLY of f32 positions and triangles, without normals:
/// PROOF's loader and the peer both compute the same area-weighted smooth normals from the
/// same f32 positions (docs/render.md, docs/bench.md).
fn write_ply(parts: &[Part], path: &Path) {
    let (mut positions, mut faces) = (Vec::<[f32; 3]>::new(), Vec::<[u32; 3]>::new());
    for part in parts {
        let mesh = proof_scene::mesh::builtin(part.builtin)
            .unwrap_or_else(|| panic!("builtin:{}", part.builtin));
        let base = positions.len() as u32;
        positions.extend(
            mesh.positions
                .iter()
                .map(|p| [0, 1, 2].map(|k| (p[k] * part.scale + part.translate[k]) as f32)),
        );
        faces.extend(mesh.triangles.iter().map(|t| t.p.map(|i| base + i)));
    }
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\n\
         property float y\nproperty float z\nelement face {}\n\
         property list uchar uint vertex_indices\nend_header\n",
        positions.len(),
        faces.len()
    )
    .into_bytes();
    for p in &positions {
        for x in p {
            b.extend_from_slice(&x.to_le_bytes());
        }
    }
    for f in &faces {
        b.push(3);
        for i in f {
            b.extend_from_slice(&i.to_le_bytes());
        }
    }
    std::fs::write(path, b).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

/// The scene file of `case` for `proof render`: the same camera, lights and material as the
/// peer's config, the half-vector highlight (OpenGL's `h = normalize(VP + VE)`), no shadows
/// (OpenGL has none).
fn scene_toml(case: &Case, mesh: &Path) -> String {
    let v = &case.view;
    let f = |x: [f64; 3]| format!("[{}, {}, {}]", x[0], x[1], x[2]);
    let viewer = if v.local_viewer { "local" } else { "infinite" };
    let mut s = format!(
        "# written by crates/cli/tests/opengl_lights.rs\n[camera]\neye = {}\ntarget = {}\n\
         up = {}\nfov_y = {}\nnear = {}\nfar = {}\n\n[image]\nwidth = {WIDTH}\nheight = {HEIGHT}\n\
         samples = 1\nbackground = {}\n\n[shading]\nchoice = \"float\"\n\
         interpolation = \"perspective\"\nhighlight = \"half\"\nviewer = \"{viewer}\"\n\n\
         [[light]]\ntype = \"ambient\"\nintensity = {}\n",
        f(v.eye),
        f(v.target),
        f(v.up),
        v.fov_y,
        v.near,
        v.far,
        f(v.background),
        f(v.ambient)
    );
    for (d, i) in &v.directional {
        let _ = write!(
            s,
            "\n[[light]]\ntype = \"directional\"\ndirection = {}\nintensity = {}\n",
            f(*d),
            f(*i)
        );
    }
    for l in &v.point_lights {
        let kind = if l.spot.is_some() {
            "spot"
        } else {
            "positional"
        };
        let _ = write!(
            s,
            "\n[[light]]\ntype = \"{kind}\"\nposition = {}\nintensity = {}\n",
            f(l.position),
            f(l.intensity)
        );
        if let Some(sp) = l.spot {
            let _ = write!(
                s,
                "direction = {}\nexponent = {}\ncutoff = {}\n",
                f(sp.direction),
                sp.exponent,
                sp.cutoff
            );
        }
        if let Some(k) = l.attenuation {
            let _ = writeln!(s, "attenuation = {}", f(k));
        }
    }
    let _ = write!(
        s,
        "\n[[object]]\nmesh = {:?}\ncasts_shadows = false\n\
         material = {{ ka = {}, kd = {}, ks = {}, m = {} }}\n",
        mesh.display().to_string(),
        f(v.ka),
        f(v.kd),
        f(v.ks),
        v.m
    );
    s
}

/// The view every case starts from: the fixed-function pass, grey-blue plastic, a dim
/// ambient term, no directional light.
fn base_view(eye: [f64; 3], target: [f64; 3], fov_y: f64, local_viewer: bool) -> MeshView {
    MeshView {
        eye,
        target,
        up: [0.0, 1.0, 0.0],
        fov_y,
        near: 0.5,
        far: 30.0,
        background: [0.0; 3],
        ambient: [0.06, 0.06, 0.07],
        directional: Vec::new(),
        ka: [0.8, 0.8, 0.8],
        kd: [0.75, 0.7, 0.65],
        ks: [0.6, 0.6, 0.6],
        m: 32.0,
        lighting: Lighting::FixedFunction,
        point_lights: Vec::new(),
        local_viewer,
    }
}

/// A spot light aimed from `position` at `at`.
fn spot(
    position: [f64; 3],
    at: [f64; 3],
    intensity: [f64; 3],
    exponent: f64,
    cutoff: f64,
    attenuation: [f64; 3],
) -> PointLight {
    PointLight {
        position,
        intensity,
        spot: Some(Spot {
            direction: [0, 1, 2].map(|k| at[k] - position[k]),
            exponent,
            cutoff,
        }),
        attenuation: Some(attenuation),
    }
}

/// The scenes. Every attenuation has `k_c ≥ 1`, so that `1/(k_c + k_l d + k_q d²) ≤ 1` and
/// PROOF's cap at 1 (docs/interpretations.md) never applies: OpenGL has no cap.
fn cases() -> Vec<Case> {
    // 1. Two spots on a floor seen from above at an angle, infinite viewer: a soft cone
    //    (exponent 12, 28°) and a hard one (exponent 0, 14°: a visible edge), both
    //    attenuated, and a dim directional light.
    let mut floor = base_view([0.0, 4.5, 4.0], [0.0, 0.0, -0.3], 50.0, false);
    floor.directional = vec![([0.3, 1.0, 0.4], [0.05, 0.05, 0.06])];
    floor.m = 24.0;
    floor.point_lights = vec![
        spot(
            [-1.0, 2.5, 1.0],
            [-0.6, 0.0, -0.2],
            [1.0, 0.9, 0.7],
            12.0,
            28.0,
            [1.0, 0.15, 0.05],
        ),
        spot(
            [1.5, 2.0, -0.5],
            [1.2, 0.0, -1.0],
            [0.3, 0.5, 1.0],
            0.0,
            14.0,
            [1.0, 0.0, 0.1],
        ),
    ];
    // 2. A sphere just above the floor (not touching it: where two surfaces meet, the
    //    rasterizers' depths decide), a local viewer close to it: a strong highlight of an
    //    attenuated positional light (m = 64), and a spot whose cone edge crosses the sphere.
    let mut sphere = base_view([0.4, 1.9, 3.0], [0.0, 0.8, 0.0], 45.0, true);
    sphere.m = 64.0;
    sphere.ks = [0.8, 0.8, 0.8];
    sphere.point_lights = vec![
        PointLight {
            position: [1.8, 3.0, 2.4],
            intensity: [0.9, 0.85, 0.8],
            spot: None,
            attenuation: Some([1.0, 0.05, 0.02]),
        },
        spot(
            [-2.5, 2.5, 1.0],
            [0.0, 1.0, 0.0],
            [0.8, 0.3, 0.2],
            4.0,
            16.0,
            [1.0, 0.1, 0.0],
        ),
    ];
    // 3. The bunny under three spots of different colours, a local viewer, no directional
    //    light: only the cones light it.
    let mut bunny = base_view([1.0, 2.6, 6.5], [0.0, 1.0, 0.0], 40.0, true);
    bunny.point_lights = vec![
        spot(
            [3.0, 4.0, 3.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.85, 0.6],
            6.0,
            25.0,
            [1.0, 0.02, 0.01],
        ),
        spot(
            [-3.5, 2.0, 2.0],
            [0.0, 1.2, 0.0],
            [0.3, 0.4, 1.0],
            2.0,
            12.0,
            [1.0, 0.05, 0.0],
        ),
        spot(
            [0.0, 5.0, -3.0],
            [0.0, 0.5, 0.0],
            [0.6, 0.9, 0.5],
            20.0,
            40.0,
            [1.0, 0.0, 0.02],
        ),
    ];
    let plane = |s: f64| Part {
        builtin: "plane",
        scale: s,
        translate: [0.0; 3],
    };
    vec![
        Case {
            name: "spots-on-a-floor",
            parts: vec![plane(4.0)],
            view: floor,
        },
        Case {
            name: "sphere-local-viewer",
            parts: vec![
                plane(4.0),
                Part {
                    builtin: "sphere",
                    scale: 0.8,
                    translate: [0.0, 0.85, 0.0],
                },
            ],
            view: sphere,
        },
        Case {
            name: "bunny-three-spots",
            parts: vec![
                plane(4.0),
                // The bunny is 9.7 units tall: 1.9 here.
                Part {
                    builtin: "bunny",
                    scale: 0.2,
                    translate: [0.0, 0.0, 0.0],
                },
            ],
            view: bunny,
        },
    ]
}

/// `proof render SCENE -o OUT --shading CHOICE --perspective --samples 1 --no-shadows`, the
/// PNG decoded to sRGB 8-bit.
fn proof_render(scene: &Path, out: &Path, choice: &str) -> Vec<u8> {
    let args = [
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--shading",
        choice,
        "--perspective",
        "--samples",
        "1",
        "--no-shadows",
    ];
    let o = Command::new(env!("CARGO_BIN_EXE_proof"))
        .args(args)
        .output()
        .expect("run proof");
    assert!(
        o.status.success(),
        "proof {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let img = image::open(out)
        .unwrap_or_else(|e| panic!("{}: {e}", out.display()))
        .to_rgb8();
    assert_eq!(img.dimensions(), (WIDTH, HEIGHT), "{}", out.display());
    img.into_raw()
}

/// How far one sRGB 8-bit image is from another.
struct Agreement {
    pixels: usize,
    /// Pixels whose three channels are all within one 8-bit step.
    within_one: usize,
    /// Pixels lit in either image (not the black background), and those within one step.
    covered: usize,
    covered_within_one: usize,
    /// The largest channel difference, in steps, and where (x, y).
    worst: u8,
    worst_at: (u32, u32),
}

impl Agreement {
    fn of(ours: &[u8], gl: &[u8]) -> Agreement {
        let mut a = Agreement {
            pixels: 0,
            within_one: 0,
            covered: 0,
            covered_within_one: 0,
            worst: 0,
            worst_at: (0, 0),
        };
        for (i, (p, q)) in ours.chunks_exact(3).zip(gl.chunks_exact(3)).enumerate() {
            let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
            let lit = p.iter().chain(q).any(|&v| v != 0);
            a.pixels += 1;
            a.within_one += (d <= 1) as usize;
            a.covered += lit as usize;
            a.covered_within_one += (lit && d <= 1) as usize;
            if d > a.worst {
                a.worst = d;
                a.worst_at = (i as u32 % WIDTH, i as u32 / WIDTH);
            }
        }
        a
    }

    fn fraction(&self) -> f64 {
        self.within_one as f64 / self.pixels.max(1) as f64
    }

    fn report(&self, what: &str) -> String {
        format!(
            "{what}: {}/{} pixels within one 8-bit step ({:.4} %), of the {} lit pixels {:.4} %; \
             worst {} steps at {:?}",
            self.within_one,
            self.pixels,
            100.0 * self.fraction(),
            self.covered,
            100.0 * self.covered_within_one as f64 / self.covered.max(1) as f64,
            self.worst,
            self.worst_at
        )
    }
}

/// `image` as a PNG in `dir`; its path, or why it could not be written.
fn save(dir: &Path, file: String, image: Vec<u8>) -> String {
    let path = dir.join(file);
    image::RgbImage::from_raw(WIDTH, HEIGHT, image)
        .expect("a full image")
        .save(&path)
        .map(|()| path.display().to_string())
        .unwrap_or_else(|e| format!("({}: {e})", path.display()))
}

/// The difference of two images, times 16 so that one step shows.
fn difference(ours: &[u8], gl: &[u8]) -> Vec<u8> {
    ours.iter()
        .zip(gl)
        .map(|(a, b)| a.abs_diff(*b).saturating_mul(16))
        .collect()
}

#[test]
fn spot_attenuation_and_local_viewer_agree_with_opengl() {
    // 1. The peer: a failure to install, build or start it fails the test, saying why.
    let peer = Peer::build().unwrap_or_else(|e| {
        panic!("the light-model validation needs OpenGL on Mesa's llvmpipe through EGL: {e}")
    });
    let dir = dir();
    let mut failures = Vec::new();
    for case in cases() {
        // 2. The files: the mesh, the peer's config, the scene.
        let mesh = dir.join(format!("{}.ply", case.name));
        write_ply(&case.parts, &mesh);
        let config = dir.join(format!("{}.cfg", case.name));
        std::fs::write(&config, case.view.to_peer_config()).unwrap();
        let scene = dir.join(format!("{}.toml", case.name));
        std::fs::write(&scene, scene_toml(&case, &mesh)).unwrap();
        // 3. OpenGL, one frame at one sample per pixel.
        let ppm = dir.join(format!("{}-opengl.ppm", case.name));
        let run = peer
            .mesh(&mesh, WIDTH, HEIGHT, 1, &ppm, 1, 0, Some(&config))
            .unwrap_or_else(|e| {
                panic!(
                    "{}: the light-model validation needs OpenGL on Mesa's llvmpipe: {e}",
                    case.name
                )
            });
        assert!(
            run.report.is_llvmpipe(),
            "{}: the peer ran on `{}`, not Mesa's llvmpipe (GALLIUM_DRIVER=llvmpipe)",
            case.name,
            run.report.renderer()
        );
        assert_eq!(run.report.get("lighting"), Some("fixed-function"));
        let (w, h, gl) = read_ppm(&ppm).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        assert_eq!((w, h), (WIDTH, HEIGHT), "{}", ppm.display());
        // 4. PROOF: float (the test) and exact (information).
        let float_png = dir.join(format!("{}-float.png", case.name));
        let float = proof_render(&scene, &float_png, "float");
        let exact = proof_render(
            &scene,
            &dir.join(format!("{}-exact.png", case.name)),
            "exact",
        );
        // 5. The figures, and the evidence beside the scene: OpenGL's image as a PNG and
        //    both differences.
        let f = Agreement::of(&float, &gl);
        let e = Agreement::of(&exact, &gl);
        let float_report = f.report(&format!("{} float vs OpenGL", case.name));
        println!("{float_report}");
        println!(
            "{}",
            e.report(&format!("{} exact vs OpenGL (information)", case.name))
        );
        let files = [
            save(&dir, format!("{}-opengl.png", case.name), gl.clone()),
            save(
                &dir,
                format!("{}-float-diff.png", case.name),
                difference(&float, &gl),
            ),
            save(
                &dir,
                format!("{}-exact-diff.png", case.name),
                difference(&exact, &gl),
            ),
        ];
        if f.fraction() < MIN_WITHIN_ONE_STEP {
            failures.push(format!(
                "{float_report} (need {} %); see {}, {} and {}",
                100.0 * MIN_WITHIN_ONE_STEP,
                float_png.display(),
                files.join(", "),
                scene.display()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The peer refuses what its fixed-function pass cannot mean, naming the line: a light of that
/// pass in a config for the other one, a cutoff OpenGL refuses, an attenuation with no
/// positional light before it. A config never renders silently as another picture.
#[test]
fn the_peer_refuses_malformed_fixed_function_configs() {
    let peer = Peer::build().unwrap_or_else(|e| {
        panic!("the light-model validation needs OpenGL on Mesa's llvmpipe through EGL: {e}")
    });
    let dir = dir();
    let mesh = dir.join("refused.ply");
    write_ply(
        &[Part {
            builtin: "plane",
            scale: 1.0,
            translate: [0.0; 3],
        }],
        &mesh,
    );
    let (config, image) = (dir.join("refused.cfg"), dir.join("refused.ppm"));
    for (text, expect) in [
        (
            "spot 0 1 0  0 -1 0  1 1 1  0 30\n",
            "1: unknown key `spot` (positional, spot and attenuation need `lighting fixed-function`)",
        ),
        (
            "lighting fixed-function\nspot 0 1 0  0 -1 0  1 1 1  0 95\n",
            "2: spot cutoff 95: [0, 90] or 180 (GL_SPOT_CUTOFF)",
        ),
        (
            "lighting fixed-function\ndirectional 0 1 0  1 1 1\nattenuation 1 0 0\n",
            "3: `attenuation` follows a positional or spot light",
        ),
        (
            "directional 0 1 0  1 1 1\nlighting fixed-function\n",
            "2: `lighting` must come before the lights",
        ),
    ] {
        std::fs::write(&config, text).unwrap();
        let e = peer
            .mesh(&mesh, 8, 8, 1, &image, 1, 0, Some(&config))
            .expect_err(text)
            .to_string();
        assert!(e.contains(expect), "{text:?}: {e}");
    }
}
