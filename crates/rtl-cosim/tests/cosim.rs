//! The RTL co-simulation (docs/rtl.md): Verilator lint, then the test bench on seeded random
//! streams of both processor versions (>= 10^5 surfaces each) and on a stream recorded from the
//! rendered demo scene, every processor's intensities and cycles checked; and two deliberate
//! errors (a wrong table entry in the RTL, a wrong cycle count in the model) that must be caught.
//! Skips, saying so, where `verilator` is not installed (scripts/install-deps installs it).

use proof_fixed::Profile;
use proof_rtl_cosim::expect::{check_light_model, prepare, prepare_design, Design, Mutation};
use proof_rtl_cosim::verilator::{self, Build};
use proof_stream::random::{random_stream, RandomConfig};
use proof_stream::ProcessorVersion;
use std::path::PathBuf;

/// P + R of the pipelines in the one build: the simple one R = 2; the normalizing one the
/// paper's example R = P = 5 (section 4), as the recorded demo scene has.
const SIMPLE_PAIRS: u16 = 2;
const NORMALIZING_PAIRS: u16 = 10;
/// Light pairs a chip of the linked pipeline holds (docs/rtl.md "Chips for real time": 2 pairs a
/// chip within 90 % of an LFE5U-85F's flip-flops; the ten pairs over 5 chips).
const CHIP_PAIRS: u16 = 2;
const SEED_SIMPLE: u64 = 0x5EED_0001;
const SEED_NORMALIZING: u64 = 0x5EED_0002;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("rtl-cosim")
}

fn config(v: ProcessorVersion, side: u16) -> RandomConfig {
    let (directional, positional) = match v {
        ProcessorVersion::Simple => (SIMPLE_PAIRS, 0),
        ProcessorVersion::Normalizing => (5, 5),
    };
    RandomConfig {
        processor: v,
        directional,
        positional,
        width: side,
        height: side,
        ..RandomConfig::default()
    }
}

/// The cycles the test bench ran ("PASS ... cycles=N").
fn cycles_of(output: &str) -> u64 {
    output
        .split_whitespace()
        .find_map(|w| w.strip_prefix("cycles="))
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no cycle count in: {output}"))
}

/// The stream on the build's pipeline of its version; the cycles the test bench ran.
fn check(
    b: &Build,
    name: &str,
    stream: &proof_stream::Stream,
    p: &Profile,
    min_surfaces: usize,
) -> u64 {
    let design = if b.pipelined {
        Design::Pipelined
    } else {
        Design::Multicycle
    };
    check_on(b, name, stream, p, min_surfaces, design)
}

/// [`check`] on the pipeline of `design` (the linked one for `Design::Linked`).
fn check_on(
    b: &Build,
    name: &str,
    stream: &proof_stream::Stream,
    p: &Profile,
    min_surfaces: usize,
    design: Design,
) -> u64 {
    let normalizing = stream.header.processor == ProcessorVersion::Normalizing;
    check_light_model(stream, b.light_model).unwrap();
    let prep = prepare_design(stream, p, &dir(), name, Mutation::None, None, design).unwrap();
    assert!(
        prep.surfaces >= min_surfaces,
        "{name}: {} surfaces",
        prep.surfaces
    );
    let r = match design {
        Design::Linked { .. } => verilator::run_linked(b, &prep.cmd, &prep.exp).unwrap(),
        _ => verilator::run(b, &prep.cmd, &prep.exp, normalizing).unwrap(),
    };
    println!(
        "rtl co-simulation {name}: {} commands, {} surfaces x {} processors, last surface out at cycle {}: {}",
        prep.commands,
        prep.surfaces,
        prep.processors,
        prep.last_cycle,
        r.output.trim()
    );
    assert!(r.passed, "{name}: {}", r.output);
    cycles_of(&r.output)
}

#[test]
fn rtl_matches_golden_and_timing_models() {
    if !verilator::available() {
        eprintln!("NOTICE: verilator is not installed: the RTL co-simulation is SKIPPED (scripts/install-deps installs it)");
        return;
    }
    let root = verilator::repo_root();
    let p = Profile::default_profile();
    // The paper's machine: the paper's light model only (LightModel = 0, HADD a step of its
    // own, no hardware past it); the variants below are built past it (LightModel = 1, the
    // default), so these streams run on both.
    let b = verilator::build_light_model(&p, &dir(), SIMPLE_PAIRS, NORMALIZING_PAIRS, 0).unwrap();
    let lint = verilator::lint(&root, &b.tables).unwrap();
    assert!(
        lint.is_empty(),
        "verilator --lint-only -Wall is not clean:\n{lint}"
    );
    let lint = verilator::lint_with(
        &root,
        &b.tables,
        &["-GNormalize=1", "-GLightPairs=5", "-GLightModel=0"],
    )
    .unwrap();
    assert!(
        lint.is_empty(),
        "verilator --lint-only -Wall (Normalize = 1, LightModel = 0) is not clean:\n{lint}"
    );
    // The elaboration check: a cost past the 8-bit cycle counter stops the build (a profile
    // that Profile::validate refuses, written by hand into a copy of the generated include).
    let bad = dir().join("bad-tables");
    std::fs::create_dir_all(&bad).unwrap();
    let vh = std::fs::read_to_string(b.tables.join("proof_profile.vh")).unwrap();
    let vh = vh.replace(
        "CyclesPosSpecular        = 13,",
        "CyclesPosSpecular        = 300,",
    );
    std::fs::write(bad.join("proof_profile.vh"), vh).unwrap();
    let lint = verilator::lint(&root, &bad).unwrap();
    assert!(
        lint.contains("does not fit CountBits"),
        "an oversized cost must fail elaboration:\n{lint}"
    );

    // Seeded random streams, >= 10^5 surfaces per version.
    for (v, seed) in [
        (ProcessorVersion::Simple, SEED_SIMPLE),
        (ProcessorVersion::Normalizing, SEED_NORMALIZING),
    ] {
        println!("random stream: seed {seed:#x}, {}", v.name());
        let s = random_stream(seed, &config(v, 256));
        check(&b, &format!("random-{}", v.name()), &s, &p, 100_000);
    }

    // A stream recorded from the rendered demo scene (`proof render --size 48x36 --samples 1
    // --stream rtl/tb/streams/demo-48x36.proofstm`): R = P = 5, shadow polygons.
    let path = root.join("rtl/tb/streams/demo-48x36.proofstm");
    let (scene, sp) = proof_stream::read_file(&path).unwrap();
    assert_eq!(scene.header.light_pairs, NORMALIZING_PAIRS);
    check(&b, "scene-demo", &scene, &sp, 1000);

    // The variants: the table interpolations on multipliers of their own (LookupMuls = 1) and
    // the ready network (ReadyLookahead = 1): the same products in the same steps and the same
    // ready function, so the same outputs in the same cycles; built past the paper's light
    // model (LightModel = 1, HADD merged into NMUL), so the paper's streams run on it too.
    let bv = verilator::build_variant(
        &p,
        &dir().join("variants"),
        SIMPLE_PAIRS,
        NORMALIZING_PAIRS,
        true,
        true,
    )
    .unwrap();
    for (v, seed) in [
        (ProcessorVersion::Simple, SEED_SIMPLE),
        (ProcessorVersion::Normalizing, SEED_NORMALIZING),
    ] {
        let s = random_stream(seed, &config(v, 128));
        check(&bv, &format!("variants-{}", v.name()), &s, &p, 20_000);
    }
    check(&bv, "variants-scene-demo", &scene, &sp, 1000);

    // A frame rendered by the RTL (docs/rtl.md): the demo scene (R = P = 5, shadows, a spot
    // light) at 48x48 with 16 subsamples on 3 pipelines dealt by pixels; every processor
    // checked, the PNG byte-identical to the shading path's, the RTL's frame cycles the timing
    // model's. Its spot light needs LightModel = 1 (the variants' build); the paper's machine
    // refuses the frame.
    let mut demo = proof_scene::Scene::demo().unwrap();
    (demo.image.width, demo.image.height, demo.image.samples) = (48, 48, 16);
    let sp = Profile::load(&demo.shading.profile).unwrap();
    let frame = proof_render::Frame::new(&demo, &sp, true).unwrap();
    let opts = proof_render::Options {
        golden: false,
        record: true,
    };
    let shaded = frame.render(opts, &|| {}).unwrap();
    let stream = proof_stream::Stream {
        header: frame.header().clone(),
        commands: shaded.commands.clone(),
    };
    let refused = proof_rtl_cosim::frame::run(
        &b,
        &stream,
        &sp,
        3,
        proof_timing::Deal::Pixels,
        &dir().join("frame-paper"),
    )
    .unwrap_err()
    .to_string();
    assert!(refused.contains("LightModel = 0"), "{refused}");
    let run = proof_rtl_cosim::frame::run(
        &bv,
        &stream,
        &sp,
        3,
        proof_timing::Deal::Pixels,
        &dir().join("frame"),
    )
    .unwrap();
    for (j, q) in run.pipelines.iter().enumerate() {
        println!(
            "rtl frame: pipeline {j}: {} surfaces, RTL {} cycles, timing model {}",
            q.outputs.len(),
            q.rtl_cycles,
            q.model_cycles
        );
        assert_eq!(q.rtl_cycles, q.model_cycles, "pipeline {j}");
    }
    let png = |image: &[[f32; 3]]| {
        let mut v = Vec::new();
        proof_filter::encode_png(image, 48, 48, proof_filter::Encoding::Srgb8, &mut v).unwrap();
        v
    };
    let rtl = run.image(&frame, &sp);
    // The shading path's frame is the expected one.
    proof_filter::evidence::assert_png("rtl-frame", &png(&rtl), &png(&shaded.image), None);

    // The checker can fail: a wrong cycle count (the model expects 8 cycles of a directional
    // specular term, the RTL has Table 4's 7) ...
    let small = random_stream(7, &config(ProcessorVersion::Simple, 8));
    let prep = prepare(&small, &p, &dir(), "mutant-cycle", Mutation::SpecularCycle).unwrap();
    let r = verilator::run(&b, &prep.cmd, &prep.exp, false).unwrap();
    println!("wrong cycle count: {}", r.output.trim());
    assert!(
        !r.passed && r.output.contains("MISMATCH") && r.output.contains("field=cycle"),
        "{}",
        r.output
    );

    // ... and a wrong entry of the RTL's log table (the golden model keeps the right one).
    let prep = prepare(
        &random_stream(7, &config(ProcessorVersion::Simple, 16)),
        &p,
        &dir(),
        "mutant-table",
        Mutation::None,
    )
    .unwrap();
    let exp_hex = b.tables.join("log.hex");
    let good = std::fs::read_to_string(&exp_hex).unwrap();
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    // Segment 40 of 64 (line 0 is a comment): base bit 10, 2^-5 of log2(1 + f).
    let word = u64::from_str_radix(&lines[41], 16).unwrap() ^ (1 << 10);
    lines[41] = format!("{word:0w$x}", w = lines[41].len());
    std::fs::write(&exp_hex, lines.join("\n") + "\n").unwrap();
    let r = verilator::run(&b, &prep.cmd, &prep.exp, false);
    std::fs::write(&exp_hex, good).unwrap();
    let r = r.unwrap();
    println!("wrong table entry: {}", r.output.trim());
    assert!(
        !r.passed && r.output.contains("MISMATCH") && r.output.contains("field=I_out"),
        "{}",
        r.output
    );
}

/// The fully pipelined processors (rtl/proof_pipelined_processor.sv, `Pipelined = 1`): a command
/// per cycle, each processor a fixed latency (`proof_timing::Pipelined`). Lint of both versions,
/// the same random streams and the demo stream as the multi-cycle design, every processor's
/// output and cycle checked; and a wrong latency in the model must be caught. In the same build
/// the normalizing pipeline split over 5 chips of 2 pairs, chained through the inter-chip link
/// (rtl/proof_linked_pipeline.sv): the same outputs, and every command 2 cycles later per link.
#[test]
fn pipelined_rtl_matches_golden_and_timing_models() {
    if !verilator::available() {
        eprintln!("NOTICE: verilator is not installed: the pipelined RTL co-simulation is SKIPPED (scripts/install-deps installs it)");
        return;
    }
    let root = verilator::repo_root();
    let p = Profile::default_profile();
    let b = verilator::build_linked(
        &p,
        &dir().join("pipelined"),
        SIMPLE_PAIRS,
        NORMALIZING_PAIRS,
        CHIP_PAIRS,
    )
    .unwrap();
    for normalize in ["-GNormalize=0", "-GNormalize=1"] {
        let lint = verilator::lint_with(
            &root,
            &b.tables,
            &["-GPipelined=1", normalize, "-GLightPairs=2"],
        )
        .unwrap();
        assert!(
            lint.is_empty(),
            "verilator --lint-only -Wall (Pipelined, {normalize}) is not clean:\n{lint}"
        );
    }
    let lint = verilator::lint_top(&root, &b.tables, "proof_linked_pipeline", &[]).unwrap();
    assert!(
        lint.is_empty(),
        "verilator --lint-only -Wall (proof_linked_pipeline) is not clean:\n{lint}"
    );
    let mut cycles = Vec::new();
    for (v, seed) in [
        (ProcessorVersion::Simple, SEED_SIMPLE),
        (ProcessorVersion::Normalizing, SEED_NORMALIZING),
    ] {
        let s = random_stream(seed, &config(v, 256));
        cycles.push(check(
            &b,
            &format!("pipelined-{}", v.name()),
            &s,
            &p,
            100_000,
        ));
    }
    let path = root.join("rtl/tb/streams/demo-48x36.proofstm");
    let (scene, sp) = proof_stream::read_file(&path).unwrap();
    cycles.push(check(&b, "pipelined-scene-demo", &scene, &sp, 1000));

    // The linked pipeline: R = P = 5 over 5 chips (processors 0..=4, 5..=8, 9..=12, 13..=16,
    // 17..=20), 4 links of 2 cycles each (an ODDRX1F and an IDDRX1F register, rtl/proof_link_*.sv):
    // the unlinked pipeline's cycles (docs/rtl.md: 135 218 and 13 723) and 8 more.
    let linked = Design::Linked {
        chip_pairs: CHIP_PAIRS,
    };
    let s = random_stream(
        SEED_NORMALIZING,
        &config(ProcessorVersion::Normalizing, 256),
    );
    let c = check_on(&b, "linked-normalizing", &s, &p, 100_000, linked);
    assert_eq!(
        (cycles[1], c),
        (135_218, 135_218 + 4 * 2),
        "random stream, linked"
    );
    let c = check_on(&b, "linked-scene-demo", &scene, &sp, 1000, linked);
    assert_eq!(
        (cycles[2], c),
        (13_723, 13_723 + 4 * 2),
        "demo stream, linked"
    );

    // The checker can fail: the model expects one cycle more of latency in every specular
    // processor than the RTL has; and, of the linked pipeline, a link of one cycle.
    let small = random_stream(7, &config(ProcessorVersion::Normalizing, 8));
    let prep = prepare_design(
        &small,
        &p,
        &dir(),
        "pipelined-mutant-cycle",
        Mutation::SpecularCycle,
        None,
        Design::Pipelined,
    )
    .unwrap();
    let r = verilator::run(&b, &prep.cmd, &prep.exp, true).unwrap();
    println!("pipelined, wrong latency: {}", r.output.trim());
    assert!(
        !r.passed && r.output.contains("MISMATCH") && r.output.contains("field=cycle"),
        "{}",
        r.output
    );
    let prep = prepare_design(
        &small,
        &p,
        &dir(),
        "linked-mutant-link",
        Mutation::LinkCycle,
        None,
        linked,
    )
    .unwrap();
    let r = verilator::run_linked(&b, &prep.cmd, &prep.exp).unwrap();
    println!("linked, a link of one cycle: {}", r.output.trim());
    assert!(
        !r.passed && r.output.contains("MISMATCH") && r.output.contains("processor=5 field=cycle"),
        "{}",
        r.output
    );
}

/// Past the paper's light model (docs/shading.md, docs/rtl.md "Past the paper's light model"):
/// the multi-cycle processors on `RandomConfig::past_the_paper()` (a local viewer; one positional
/// and two spot lights, all attenuated, beside two directional ones), every processor's output
/// and cycle checked against the golden and timing models, once as drawn (the printed highlight
/// vector) and once with every positional light's true half vector (the spot specular term's
/// 13 steps); the lint of the normalizing version; and the fully pipelined design's refusal.
#[test]
fn rtl_past_the_paper_matches_golden_and_timing_models() {
    const SEED_PAST: u64 = 0x5EED_0016;
    let cfg = RandomConfig {
        width: 96,
        height: 96,
        ..RandomConfig::past_the_paper()
    };
    let s = random_stream(SEED_PAST, &cfg);
    let p = Profile::default_profile();
    // The fully pipelined processors refuse it (no verilator needed to see that).
    let refused = prepare_design(
        &s,
        &p,
        &dir().join("past"),
        "past-pipelined",
        Mutation::None,
        None,
        Design::Pipelined,
    )
    .unwrap_err()
    .to_string();
    assert!(
        refused.contains("paper's light model only") && refused.contains("local viewer"),
        "{refused}"
    );
    // So do the multi-cycle processors built with the paper's light model (LightModel = 0).
    let refused = check_light_model(&s, 0).unwrap_err().to_string();
    assert!(
        refused.contains("LightModel = 0") && refused.contains("local viewer"),
        "{refused}"
    );
    if !verilator::available() {
        eprintln!("NOTICE: verilator is not installed: the past-the-paper RTL co-simulation is SKIPPED (scripts/install-deps installs it)");
        return;
    }
    let root = verilator::repo_root();
    let pairs = s.header.light_pairs;
    let b = verilator::build(&p, &dir().join("past"), SIMPLE_PAIRS, pairs).unwrap();
    let lint =
        verilator::lint_with(&root, &b.tables, &["-GNormalize=1", "-GLightPairs=5"]).unwrap();
    assert!(
        lint.is_empty(),
        "verilator --lint-only -Wall (Normalize = 1) is not clean:\n{lint}"
    );
    println!("random stream past the paper: seed {SEED_PAST:#x}");
    check(&b, "past-the-paper", &s, &p, 10_000);
    // The same stream with the true half vector of every positional light (the loaded E does
    // not matter: the local viewer's per-object E replaces it).
    let mut half = s.clone();
    for c in &mut half.commands {
        if let proof_stream::Command::Define { light, .. }
        | proof_stream::Command::Redefine { light, .. } = c
        {
            if let proof_stream::LightData::Positional { highlight, .. } = light {
                *highlight = proof_stream::Highlight::Half;
            }
        }
    }
    check(&b, "past-the-paper-half", &half, &p, 10_000);

    // The checker sees the attenuation: a wrong entry of the RTL's reciprocal table (the
    // golden model keeps the right one) must be caught.
    let prep = prepare(
        &s,
        &p,
        &dir().join("past"),
        "past-mutant-recip",
        Mutation::None,
    )
    .unwrap();
    let recip = b.tables.join("recip.hex");
    let good = std::fs::read_to_string(&recip).unwrap();
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    // Segment 8 of 32 (line 0 is a comment): base bit 6, 2^-9 of 1/(1 + f).
    let word = u64::from_str_radix(&lines[9], 16).unwrap() ^ (1 << 6);
    lines[9] = format!("{word:0w$x}", w = lines[9].len());
    std::fs::write(&recip, lines.join("\n") + "\n").unwrap();
    let r = verilator::run(&b, &prep.cmd, &prep.exp, true);
    std::fs::write(&recip, good).unwrap();
    let r = r.unwrap();
    println!("wrong reciprocal entry: {}", r.output.trim());
    assert!(
        !r.passed && r.output.contains("MISMATCH") && r.output.contains("field=I_out"),
        "{}",
        r.output
    );
}
