//! Hostile input (docs/fuzzing.md): every finding of the bad-input campaign, each as the command
//! that failed — exit 1 with a message naming the file, the line or offset and the cause; no
//! panic (exit 101), no hang, no clobbered file.

mod common;
use common::{proof, tmp};
use std::path::PathBuf;

fn small() -> String {
    format!("{}/tests/scenes/small.toml", env!("CARGO_MANIFEST_DIR"))
}

/// A scratch path of this file's group.
fn t(name: &str) -> PathBuf {
    tmp("hostile", name)
}

fn refused(args: &[&str], needle: &str) {
    let (code, _, err) = proof(args);
    assert_eq!(code, 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
}

#[test]
fn accuracy_ranges_are_refused_not_panicked() {
    refused(
        &["accuracy", "--profiles", "paper", "--samples", "0"],
        "--samples 0",
    );
    refused(
        &["accuracy", "--profiles", "paper", "--m", "1024..1024"],
        "m must lie in [0, 1023]",
    );
    refused(
        &["accuracy", "--profiles", "paper", "--m", "-0..2"],
        "--m -0..2: expected LO..HI",
    );
    refused(
        &["accuracy", "--directional", "65535", "--positional", "0"],
        "surface-processor steps",
    );
}

#[test]
fn accuracy_default_m_range_follows_a_narrow_exponent_format() {
    let text = proof_fixed::profile::BUILTIN
        .iter()
        .find(|(n, _)| *n == "paper")
        .unwrap()
        .1
        .replace("exponent_bits = 10", "exponent_bits = 5");
    assert!(text.contains("exponent_bits = 5"));
    let p = t("narrow-exponent.toml");
    std::fs::write(&p, text).unwrap();
    let (code, out, err) = proof(&[
        "accuracy",
        "--profiles",
        p.to_str().unwrap(),
        "--samples",
        "200",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("m in [1, 31]"), "{out}");
}

#[test]
fn negative_option_values_are_values() {
    refused(
        &[
            "render",
            &small(),
            "--pixel",
            "-1,0",
            "-o",
            t("n.png").to_str().unwrap(),
        ],
        "--pixel -1,0: expected A,B with integers",
    );
    refused(
        &[
            "render",
            &small(),
            "--size",
            "-64x48",
            "-o",
            t("n.png").to_str().unwrap(),
        ],
        "--size -64x48",
    );
}

#[test]
fn a_failed_stream_write_leaves_the_png_as_it_was() {
    let png = t("kept.png");
    std::fs::write(&png, b"old").unwrap();
    let stream = t("no-such-dir/rec.txt");
    let (code, _, err) = proof(&[
        "render",
        &small(),
        "-o",
        png.to_str().unwrap(),
        "--stream",
        stream.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("rec.txt: cannot create a file in"), "{err}");
    assert!(
        !err.contains(".proof-"),
        "names the hidden temporary file: {err}"
    );
    assert_eq!(std::fs::read(&png).unwrap(), b"old");
}

#[test]
fn outputs_keep_permissions_and_never_follow_a_planted_name() {
    use std::os::unix::fs::PermissionsExt;
    let png = t("private.png");
    std::fs::write(&png, b"old").unwrap();
    std::fs::set_permissions(&png, std::fs::Permissions::from_mode(0o600)).unwrap();
    // The temporary name of earlier versions, planted as a link to a victim.
    let victim = t("victim.txt");
    std::fs::write(&victim, b"victim").unwrap();
    let planted = t(".private.png.tmp");
    let _ = std::fs::remove_file(&planted);
    std::os::unix::fs::symlink(&victim, &planted).unwrap();
    let (code, _, err) = proof(&["render", &small(), "-o", png.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let m = std::fs::symlink_metadata(&png).unwrap();
    assert!(m.file_type().is_file());
    assert_eq!(m.permissions().mode() & 0o777, 0o600);
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    assert_eq!(std::fs::read(&victim).unwrap(), b"victim");
}

#[test]
fn output_through_a_symlink_a_device_or_stdout() {
    // A symbolic link: its target is replaced, the link kept.
    let target = t("target.png");
    std::fs::write(&target, b"old").unwrap();
    let link = t("link.png");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let (code, _, err) = proof(&["render", &small(), "-o", link.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read(&target).unwrap().starts_with(b"\x89PNG"));
    // A device is written through, not replaced.
    let (code, _, err) = proof(&["render", &small(), "-o", "/dev/null"]);
    assert_eq!(code, 0, "{err}");
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    // `-o -`: the PNG on standard output.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_proof"))
        .args(["render", &small(), "-o", "-"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(out.stdout.starts_with(b"\x89PNG\r\n\x1a\n"));
    refused(&["render", &small(), "-o", "-", "--stats"], "--stats");
    // A directory is refused by name.
    refused(&["render", &small(), "-o", "/tmp"], "/tmp: is a directory");
    refused(
        &["render", &small(), "-o", "nodir/"],
        "nodir/: names a directory",
    );
}

#[test]
fn a_render_past_the_memory_budget_is_refused_with_both_figures() {
    refused(
        &[
            "render",
            &small(),
            "--max-memory",
            "1M",
            "-o",
            t("m.png").to_str().unwrap(),
        ],
        "more than the budget of 1048576 bytes",
    );
    refused(
        &[
            "render",
            &small(),
            "--max-memory",
            "lots",
            "-o",
            t("m.png").to_str().unwrap(),
        ],
        "--max-memory lots",
    );
}

#[test]
fn named_inputs_that_are_not_regular_files_are_refused() {
    refused(
        &["render", "/dev/zero"],
        "not a regular file (a character device)",
    );
    refused(&["render", "/tmp"], "not a regular file (a directory)");
    let fifo = t("scene.fifo");
    let _ = std::fs::remove_file(&fifo);
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    refused(&["render", fifo.to_str().unwrap()], "a FIFO");
    refused(
        &["render", &small(), "--profile", fifo.to_str().unwrap()],
        "a FIFO",
    );
    refused(&["stream", fifo.to_str().unwrap()], "a FIFO");
    refused(&["shade", fifo.to_str().unwrap()], "a FIFO");
}

/// A tiny scene of `objects` planes and `lights` directional lights.
fn many(objects: usize, lights: usize) -> PathBuf {
    let mut s = String::from(
        "[camera]\neye = [0, 5, 5]\ntarget = [0, 0, 0]\n[image]\nwidth = 8\nheight = 8\nsamples = 1\n",
    );
    for i in 0..lights {
        s += &format!(
            "[[light]]\ntype = \"directional\"\ndirection = [{}, 1, 0.5]\nintensity = [0.01, 0.01, 0.01]\n",
            i as f64 / lights as f64
        );
    }
    for i in 0..objects {
        s += &format!(
            "[[object]]\nmesh = \"builtin:plane\"\ntranslate = [0, {}, 0]\nscale = 0.5\n",
            i as f64 * 1e-3
        );
    }
    let p = t(&format!("many-{objects}-{lights}.toml"));
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn many_objects_and_lights_render_past_the_old_screen_triangle_limit() {
    for (objects, lights) in [(656, 100), (66_000, 0)] {
        let scene = many(objects, lights);
        let out = t("many.png");
        let (code, _, err) = proof(&[
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{objects} objects, {lights} lights: {err}");
    }
}

#[test]
fn cost_refuses_products_that_would_wrap() {
    refused(
        &["cost", "-M", "4294967297x4294967297"],
        "W × H must lie in",
    );
    refused(&["cost", "-o", "1e308"], "o = 1e308");
    refused(&["cost", "--fps", "1e308"], "frame rate 1e308");
    refused(&["cost", "-o", "0"], "o = 0");
    refused(&["cost", "-o", "-1"], "o = -1");
}

#[test]
fn simulate_checks_pipelines_times_processors() {
    let s = t("wide.txt");
    std::fs::write(
        &s,
        "proof-stream 1\nprofile paper\nprocessor simple\nlight-pairs 65535\nframe\nscanline\npixel\n\
         surface N=0,0,16384 P=0,0,0 ka=256,256,256 kd=205,51,51 ks=128,128,128 m=32 tag=0x0\nend\n",
    )
    .unwrap();
    refused(
        &[
            "simulate",
            "--stream",
            s.to_str().unwrap(),
            "--pipelines",
            "2000",
        ],
        "more than the 10000000 simulated at once (at most 76 pipelines here)",
    );
}

/// `proof shade` on a document of `lights` lights (one ambient) and `pixels` pixels.
fn many_lights_document(lights: usize, pixels: usize) -> PathBuf {
    let mut s = String::from(
        "{\"processor\": \"normalizing\", \"lights\": [{\"type\": \"ambient\", \"intensity\": [0.1, 0.1, 0.1]}",
    );
    for _ in 1..lights {
        s +=
            ", {\"type\": \"directional\", \"direction\": [0, 0, 1], \"intensity\": [0.001, 0, 0]}";
    }
    s += "], \"pixels\": [";
    for p in 0..pixels {
        s += if p == 0 { "" } else { ", " };
        s += "{\"objects\": [{\"normal\": [0, 0, 1], \"point\": [0, 0, 0], \"ka\": [1, 1, 1], \"kd\": [1, 1, 1], \"ks\": [1, 1, 1], \"m\": 10}]}";
    }
    s += "]}";
    let p = t(&format!("lights-{lights}-{pixels}.json"));
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn work_is_linear_in_the_number_of_lights() {
    // 65,535 lights, two pixels: over 10 s when every define visited every processor.
    let doc = many_lights_document(65_535, 2);
    let start = std::time::Instant::now();
    let (code, out, err) = proof(&["shade", doc.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.matches("exact_raw").count(), 2);
    let s = start.elapsed().as_secs_f64();
    assert!(s < 5.0, "{s} s");
    let start = std::time::Instant::now();
    let (code, _, err) = proof(&[
        "accuracy",
        "--profiles",
        "paper",
        "--samples",
        "50",
        "--directional",
        "65535",
        "--positional",
        "0",
    ]);
    assert_eq!(code, 0, "{err}");
    let s = start.elapsed().as_secs_f64();
    assert!(s < 10.0, "{s} s");
}

#[test]
fn messages_name_the_scene_line_and_the_profile() {
    let text = std::fs::read_to_string(small()).unwrap();
    // An m the profile's exponent format cannot hold: the object's line and the profile.
    let two_bits = proof_fixed::profile::BUILTIN
        .iter()
        .find(|(n, _)| *n == "paper")
        .unwrap()
        .1
        .replace("exponent_bits = 10", "exponent_bits = 2");
    let prof = t("two-bits.toml");
    std::fs::write(&prof, two_bits).unwrap();
    let scene = t("m.toml");
    std::fs::write(&scene, &text).unwrap();
    let s = scene.to_str().unwrap();
    let (code, _, err) = proof(&[
        "render",
        s,
        "--profile",
        prof.to_str().unwrap(),
        "-o",
        t("m.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("m.toml:37: object 0: m: 10 must be an integer in [0, 3]"),
        "{err}"
    );
    assert!(err.contains("profile `paper` from"), "{err}");
    // A positional light with --shading simple: the light's line.
    refused(
        &[
            "render",
            s,
            "--shading",
            "simple",
            "-o",
            t("m.png").to_str().unwrap(),
        ],
        "m.toml:32: light 3: type: positional light",
    );
    // A bad [shading] profile: the scene's line.
    let bad = t("bad-profile.toml");
    std::fs::write(
        &bad,
        format!("{text}\n[shading]\nprofile = \"nope.toml\"\n"),
    )
    .unwrap();
    refused(
        &[
            "render",
            bad.to_str().unwrap(),
            "-o",
            t("m.png").to_str().unwrap(),
        ],
        "bad-profile.toml:55: shading.profile: ",
    );
    // A mesh path that is a directory.
    let dir = t("dir-mesh.toml");
    std::fs::write(&dir, text.replace("builtin:cube", ".")).unwrap();
    refused(
        &[
            "render",
            dir.to_str().unwrap(),
            "-o",
            t("m.png").to_str().unwrap(),
        ],
        "dir-mesh.toml:42: mesh file `",
    );
}

#[test]
fn a_mesh_used_twice_warns_once() {
    let obj = t("twice.obj");
    std::fs::write(
        &obj,
        "mtllib twice.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n",
    )
    .unwrap();
    std::fs::write(t("twice.mtl"), "newmtl a\nKs 1.2 0.5 0.5\n").unwrap();
    let scene = t("twice.toml");
    std::fs::write(
        &scene,
        "[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\n[image]\nwidth = 8\nheight = 8\n\
         [[object]]\nmesh = \"twice.obj\"\n[[object]]\nmesh = \"twice.obj\"\ntranslate = [0.1, 0, 0]\n",
    )
    .unwrap();
    let (code, _, err) = proof(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        t("twice.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(err.matches("Ks 1.2 0.5 0.5 clamped").count(), 1, "{err}");
}

#[test]
fn tables_output_errors_name_the_path() {
    let f = t("a-file");
    std::fs::write(&f, b"x").unwrap();
    refused(
        &["tables", "-o", f.to_str().unwrap()],
        "a-file: not a directory",
    );
    refused(
        &["tables", "-o", "/proc/x"],
        "/proc/x: cannot write the tables there",
    );
}

#[test]
fn too_many_lights_in_a_shade_document_names_the_light() {
    let doc = many_lights_document(65_537, 0);
    refused(
        &["shade", doc.to_str().unwrap()],
        "lights[65536]: more than 65535 lights that are not ambient",
    );
}

/// Debian's assimp test models (scripts/install-deps installs them), where present.
fn assimp(name: &str) -> Option<PathBuf> {
    let p = PathBuf::from("/usr/share/assimp/models/OBJ").join(name);
    if !p.is_file() {
        eprintln!("NOTICE: {} absent; skipped", p.display());
    }
    p.is_file().then_some(p)
}

#[test]
fn assimp_lines_are_skipped_and_the_concave_polygon_is_ear_clipped() {
    use proof_scene::mesh::load;
    if let Some(p) = assimp("testline.obj") {
        // Only `l` elements: no surface at all (it rendered as a solid cube).
        let e = load(&p).unwrap_err();
        assert!(e.message.contains("no triangles"), "{e}");
    }
    if let Some(p) = assimp("concave_polygon.obj") {
        // One ring-shaped 66-gon: 64 triangles, all facing the polygon's way (a fan of it
        // covers the hole, with triangles of both orientations).
        let m = load(&p).unwrap();
        assert_eq!(m.triangles.len(), 64);
        let (mut sum, mut vector) = (0.0, [0.0f64; 3]);
        for t in &m.triangles {
            let [a, b, c] = t.p.map(|i| m.positions[i as usize]);
            let (u, v) = (
                [0, 1, 2].map(|k| b[k] - a[k]),
                [0, 1, 2].map(|k| c[k] - a[k]),
            );
            let n = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            sum += (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            vector = [0, 1, 2].map(|k| vector[k] + n[k]);
        }
        let net = (vector[0] * vector[0] + vector[1] * vector[1] + vector[2] * vector[2]).sqrt();
        assert!(
            (sum - net).abs() <= 1e-9 * sum,
            "{sum} vs {net}: overlapping triangles"
        );
    }
}

#[test]
fn a_closed_stdout_ends_the_program_without_a_panic() {
    // `proof render -o - | head -c 100`: the reader goes away early; the program must end as
    // `cat` does (SIGPIPE), not panic or report an error of its own.
    use std::io::Read;
    use std::os::unix::process::ExitStatusExt;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_proof"))
        .args(["render", "--size", "512x512", "--samples", "1", "-o", "-"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = child.stdout.take().unwrap();
    let mut first = [0u8; 100];
    out.read_exact(&mut first).unwrap();
    drop(out);
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(
        !err.contains("panicked"),
        "a panic on the closed pipe: {err}"
    );
    const SIGPIPE: i32 = 13; // Linux
    assert_eq!(status.signal(), Some(SIGPIPE), "exit {status:?}: {err}");
}
