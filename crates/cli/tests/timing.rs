//! `proof cost` reproduces the worked example of section 4; `proof simulate` times a recorded
//! stream and writes its pictures; bad input is refused with a reason.

mod common;

use common::proof;
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    common::tmp("timing", name)
}

/// `proof ARGS --json`, which must succeed, its output parsed.
fn json(args: &[&str]) -> serde_json::Value {
    let args = [args, &["--json"]].concat();
    let (code, out, err) = proof(&args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

#[test]
fn cost_prints_the_worked_example() {
    let (code, out, err) = proof(&["cost"]);
    assert_eq!(code, 0, "{err}");
    // 30 fps, 1 M pixels: Δt_due ≈ 33 ns; R = P = 5, o = 3: Δt_pixel = 1950 ns; p ≈ 60; 1260.
    assert!(out.contains("33.333 ns (≈ 33 ns)"), "{out}");
    assert!(out.contains("1950 ns (39 cycles)"), "{out}");
    assert!(
        out.contains("≈ 60 (exact quotient 58.5; 59 suffice)"),
        "{out}"
    );
    assert!(out.contains("1260 = 60 · 21"), "{out}");
    assert!(out.contains("⌈1950 / 33⌉ = ⌈59.09⌉ = 60"), "{out}");
    assert!(out.contains("(14R + 26P + 6)·o·Δt"), "{out}");
}

#[test]
fn cost_as_json() {
    let v = json(&["cost"]);
    assert_eq!(v["pixel"]["ns"], 1950.0);
    assert_eq!(v["pipelines"]["exact"], 58.5);
    assert_eq!(v["pipelines"]["paper"], 60);
    assert_eq!(v["processors"]["paper"], 1260);
    assert_eq!(v["due"]["ns_as_quoted"], 33.0);
}

#[test]
fn cost_in_chips_of_a_device() {
    // The paper's machine on LFE5U-85F chips with the measured multi-cycle pipeline: the
    // clock is the design's fmax, one pipeline a chip.
    let svg = tmp("chips.svg");
    let (code, out, err) = proof(&[
        "cost",
        "--device",
        "ecp5-85f",
        "--design",
        "multicycle-normalizing",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("1 pipelines per chip"), "{out}");
    assert!(out.contains("pipelines →"), "{out}");
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.starts_with("<svg") && plot.contains("multicycle-normalizing"));
    let v = json(&[
        "cost",
        "--device",
        "ecp5-85f",
        "--design",
        "multicycle-normalizing",
        "--per-chip",
        "3",
    ]);
    let p = v["pipelines"]["min"].as_u64().unwrap();
    assert_eq!(v["chips"]["chips"].as_u64().unwrap(), p.div_ceil(3));
    // An unknown device is refused with the known ones.
    let (code, _, err) = proof(&[
        "cost",
        "--device",
        "xc7",
        "--design",
        "multicycle-normalizing",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("ecp5-85f"), "{err}");
}

#[test]
fn cost_of_the_fully_pipelined_design_counts_one_cycle_an_object() {
    // One object per cycle at the design's 62.2 MHz (the slower measured chip; Δt = 16.077 ns):
    // Δt_pixel = 3·16.077 = 48.232 ns, p = ⌈48.232 / 33⌉ = 2 (exact 48.232 / 33.333 = 1.447),
    // L = 2·21 = 42. The link: 308 pins a chip, over the CABGA381's 205 I/O balls.
    let v = json(&[
        "cost",
        "--device",
        "ecp5-85f",
        "--design",
        "pipelined-normalizing",
    ]);
    assert!(
        (v["pixel"]["ns"].as_f64().unwrap() - 48.231511).abs() < 1e-6,
        "{v}"
    );
    assert_eq!(v["pipelines"]["paper"], 2, "{v}");
    assert_eq!(v["processors"]["paper"], 42, "{v}");
    assert_eq!(v["chips"]["chips"], 10, "{v}");
    assert_eq!(v["chips"]["link_pins"], 308, "{v}");
    assert_eq!(v["chips"]["link_fits"], false, "{v}");
    // The same die in the CABGA756 (365 I/O balls): the same 10 chips, linked.
    let v = json(&[
        "cost",
        "--device",
        "ecp5-85f-bg756",
        "--design",
        "pipelined-normalizing",
    ]);
    assert_eq!(v["chips"]["chips"], 10, "{v}");
    assert_eq!(v["chips"]["link_fits"], true, "{v}");
    let (code, out, err) = proof(&[
        "cost",
        "--device",
        "ecp5-85f",
        "--design",
        "pipelined-normalizing",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("1·o·Δt"), "{out}");
}

#[test]
fn cost_of_other_configurations() {
    // Simple, R = 2, o = 1, 1280x1024 at 60 fps, Δt = 25 ns: Δt_pixel = 7·25 = 175 ns;
    // Δt_tp = (28 + 4)·25 = 800 ns; p = 7·60·1310720 / 40e6 = 13.76256; L = 14·5 = 70.
    let v = json(&[
        "cost",
        "--version",
        "simple",
        "-R",
        "2",
        "-o",
        "1",
        "-M",
        "1280x1024",
        "--fps",
        "60",
        "--cycle-ns",
        "25",
    ]);
    assert_eq!(v["pixel"]["ns"], 175.0);
    assert_eq!(v["throughput"]["ns"], 800.0);
    assert!((v["pipelines"]["exact"].as_f64().unwrap() - 13.76256).abs() < 1e-9);
    assert_eq!(v["processors"]["min"], 70);
}

#[test]
fn cost_refuses_bad_parameters() {
    let (code, _, err) = proof(&["cost", "--version", "simple", "-P", "1"]);
    assert_eq!(code, 1);
    assert!(err.contains("Table 3"), "{err}");
    let (code, _, err) = proof(&["cost", "-M", "lots"]);
    assert_eq!(code, 1);
    assert!(err.contains("pixels `lots`"), "{err}");
    let (code, _, err) = proof(&["cost", "--version", "fast"]);
    assert_eq!(code, 1);
    assert!(err.contains("unknown processor version"), "{err}");
}

/// A text stream: simple processor, one directional light, 4 x 2 pixels of 1, 2, 1, 2, ...
/// surfaces.
fn small_stream() -> PathBuf {
    let mut s = String::from(
        "proof-stream 1\nprofile paper\nprocessor simple\nlight-pairs 1\n\
         define 0 ambient I=26,26,26\ndefine 1 directional I=256,230,205 L=0,4915,6554 H=0,2591,7772\nframe\n",
    );
    let surface =
        "surface N=0,0,16384 P=0,0,0 ka=256,256,256 kd=205,51,51 ks=128,128,128 m=32 tag=0x0\n";
    for _ in 0..2 {
        s += "scanline\n";
        for x in 0..4 {
            s += "pixel\n";
            for _ in 0..1 + x % 2 {
                s += surface;
            }
        }
    }
    s += "end\n";
    let path = tmp("small.txt");
    std::fs::write(&path, s).unwrap();
    path
}

#[test]
fn simulate_a_stream_with_pictures() {
    let stream = small_stream();
    let dir = tmp("pictures");
    let v = json(&[
        "simulate",
        "--stream",
        stream.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let f = &v["frames"][0];
    // 12 surfaces through 4, 1 + 6, 7 cycles: 18 + 11 · 7 = 95 cycles on one pipeline.
    assert_eq!(f["one_pipeline"]["cycles"], 95);
    assert_eq!(f["objects_per_pixel"], 1.5);
    assert_eq!(f["objects_histogram"], serde_json::json!([0, 4, 4]));
    assert_eq!(f["pipelines"]["p"], 1);
    for name in [
        "frame-1-cycles.png",
        "frame-1-objects.svg",
        "frame-1-utilisation.svg",
        "frame-1-pipelines.svg",
    ] {
        let bytes = std::fs::read(dir.join(name)).unwrap();
        assert!(bytes.len() > 50, "{name}");
    }
    assert!(std::fs::read(dir.join("frame-1-cycles.png"))
        .unwrap()
        .starts_with(b"\x89PNG"));
    let (code, text, err) = proof(&[
        "simulate",
        "--stream",
        stream.to_str().unwrap(),
        "--pipelines",
        "2",
        "--deal",
        "scanlines",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("p = 2 pipelines (as given), dealt by scanlines"),
        "{text}"
    );
}

fn scene(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes")
        .join(name)
        .to_str()
        .unwrap()
        .into()
}

#[test]
fn simulate_a_scene_times_the_stream_proof_render_records() {
    // The scene form renders with `proof render`'s code: its simulation is that of the stream
    // `proof render --stream` records with the same options.
    let small = scene("small.toml");
    let opts = ["--size", "16x12", "--samples", "4"];
    let v = json(&[&["simulate", &small][..], &opts].concat());
    let f = &v["frames"][0];
    assert_eq!(f["pixels"], 192);
    assert_eq!(
        (f["directional"].clone(), f["positional"].clone()),
        (2.into(), 1.into())
    );
    assert_eq!(v["processors_per_pipeline"], 7);
    assert!(f["objects_per_pixel"].as_f64().unwrap() > 0.5, "{f}");
    assert!(f["shadows"].as_u64().unwrap() > 0, "{f}");
    assert!(v["setup_cycles"].as_u64().unwrap() > 0);

    let stream = tmp("small-scene.stream");
    let png = tmp("small-scene.png");
    let (code, _, err) = proof(
        &[
            &[
                "render",
                &small,
                "-o",
                png.to_str().unwrap(),
                "--stream",
                stream.to_str().unwrap(),
            ][..],
            &opts,
        ]
        .concat(),
    );
    assert_eq!(code, 0, "{err}");
    let (code, recorded, err) =
        proof(&["simulate", "--stream", stream.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&recorded).unwrap();
    assert_eq!(r["frames"], v["frames"]);

    // `--shading simple` records the processor without normalization (which has no positional
    // pairs: the directional-only scene).
    let v = json(&[
        "simulate",
        &scene("small-directional.toml"),
        "--size",
        "8x8",
        "--samples",
        "1",
        "--shading",
        "simple",
        "--no-shadows",
    ]);
    assert_eq!(v["version"], "simple");
    assert_eq!(v["frames"][0]["shadows"], 0);
}

#[test]
fn simulate_without_arguments_renders_the_demo() {
    // The built-in demo, at a small size to keep the test fast.
    let (code, text, err) = proof(&["simulate", "--size", "16x16", "--samples", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.starts_with("demo: processor including normalization, 21 processors"),
        "{text}"
    );
    assert!(
        text.contains("16 x 16, 256 pixels, R = 5, P = 4, S = 1 (spot lights)"),
        "{text}"
    );
}

#[test]
fn simulate_refuses_what_it_cannot_do() {
    let (code, _, err) = proof(&["simulate", "no-such-scene.toml"]);
    assert_eq!(code, 1);
    assert!(err.contains("no-such-scene.toml"), "{err}");
    let small = scene("small.toml");
    for (args, says) in [
        (vec!["--size", "0x3"], "each side must lie"),
        (vec!["--samples", "100"], "--samples 100"),
        (vec!["--size", "big"], "--size big: expected"),
    ] {
        let mut all = vec!["simulate", &small];
        all.extend(args);
        let (code, _, err) = proof(&all);
        assert_eq!(code, 1);
        assert!(err.contains(says), "{err}");
    }
    // A stream and a scene, or a stream and render options: refused by the argument parser.
    let (code, _, err) = proof(&["simulate", &small, "--stream", "x.stream"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot be used with"), "{err}");
    let (code, _, err) = proof(&["simulate", "--stream", "x.stream", "--size", "4x4"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot be used with"), "{err}");
    // Files that are not streams.
    let (code, _, err) = proof(&["simulate", "--stream", "/no/such/stream"]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read the stream"), "{err}");
    let garbage = tmp("garbage.txt");
    std::fs::write(&garbage, "garbage\n").unwrap();
    let (code, _, err) = proof(&["simulate", "--stream", garbage.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("not a PROOF stream"), "{err}");
    let empty = tmp("empty.txt");
    std::fs::write(
        &empty,
        "proof-stream 1\nprofile paper\nprocessor simple\nlight-pairs 1\nend\n",
    )
    .unwrap();
    let (code, _, err) = proof(&["simulate", "--stream", empty.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("no frame"), "{err}");
    let stream = small_stream();
    let s = stream.to_str().unwrap();
    for (args, says) in [
        (vec!["--feed", "slow"], "unknown feed"),
        (vec!["--feed", "objects:0"], "positive number of cycles"),
        (vec!["--deal", "tiles:0x4"], "positive integers"),
        (vec!["--deal", "diagonal"], "unknown dealing"),
        (vec!["--pipelines", "0"], "positive number or auto"),
        (vec!["--pipelines", "1000000"], "at most 100000 pipelines"),
        (vec!["--buffer", "5000"], "at most 4096"),
        (vec!["--fps", "0"], "frame rate"),
        (vec!["--fps", "NaN"], "frame rate"),
        (vec!["--profile", "no-such-profile"], "no-such-profile"),
    ] {
        let mut all = vec!["simulate", "--stream", s];
        all.extend(args);
        let (code, _, err) = proof(&all);
        assert_eq!(code, 1);
        assert!(err.contains(says), "{err}");
    }
}
