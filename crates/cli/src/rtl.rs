//! `proof render --rtl`: the frame's shading stage on the RTL (docs/rtl.md "A frame rendered by
//! the RTL"). The recorded frame stream is dealt to `p` Verilator models of `proof_pipeline` as
//! the timing model deals it (crates/rtl-cosim frame.rs); the surfaces the RTL puts out go to
//! the filter stage in place of the shading path's.

use anyhow::{bail, Context, Result};
use proof_fixed::Profile;
use proof_render::Frame;
use proof_rtl_cosim::verilator;
use proof_stream::{Command, ProcessorVersion, Stream};
use proof_timing::Deal;
use std::time::Instant;

/// The image of the frame whose stream is `commands`, shaded by the RTL on `p` pipelines.
pub fn render(
    frame: &Frame,
    profile: &Profile,
    commands: &[Command],
    p: usize,
    deal: Deal,
) -> Result<Vec<[f32; 3]>> {
    if !verilator::available() {
        bail!("--rtl needs verilator on the PATH (scripts/install-deps installs it)");
    }
    let header = frame.header().clone();
    let pairs = header.light_pairs;
    let (simple, normalizing) = match header.processor {
        ProcessorVersion::Simple => (pairs, 1),
        ProcessorVersion::Normalizing => (1, pairs),
    };
    // Step 1: the Verilator model (built once per profile and pipeline size, then reused).
    let dir = verilator::repo_root().join("target/rtl-render");
    let t = Instant::now();
    let build = verilator::build_cached(
        profile,
        &dir.join(format!("{}-{simple}-{normalizing}", profile.name)),
        simple,
        normalizing,
    )
    .context("building the Verilator model of the pipeline")?;
    let built = t.elapsed().as_secs_f64();
    // Step 2: the frame through p RTL pipelines, every processor checked.
    let stream = Stream {
        header,
        commands: commands.to_vec(),
    };
    let t = Instant::now();
    let run = proof_rtl_cosim::frame::run(&build, &stream, profile, p, deal, &dir.join("frame"))?;
    let ran = t.elapsed().as_secs_f64();
    let surfaces: usize = run.pipelines.iter().map(|q| q.outputs.len()).sum();
    println!(
        "rtl: {} processors x {p} pipelines (deal {}), {surfaces} surfaces, every processor's I_out and leave cycle checked against the golden and timing models",
        stream.header.processors(),
        deal.name()
    );
    for (j, q) in run.pipelines.iter().enumerate() {
        println!(
            "rtl: pipeline {j}: {} commands, {} surfaces, frame cycles: RTL {} (last surface out), timing model {} (last command out)",
            q.commands,
            q.outputs.len(),
            q.rtl_cycles,
            q.model_cycles
        );
    }
    let mhz = profile.timing.clock_mhz;
    println!(
        "rtl: frame cycles: RTL {}, timing model {} ({:.3} ms at the profile's {mhz} MHz); Verilator build {built:.1} s, run {ran:.1} s",
        run.rtl_cycles(),
        run.model_cycles(),
        run.model_cycles() as f64 / (mhz * 1e3)
    );
    // Step 3: the RTL's surfaces, pixel by pixel, into the filter stage.
    Ok(run.image(frame, profile))
}
