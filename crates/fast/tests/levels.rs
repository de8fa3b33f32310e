//! Every SIMD level's lane kernels, each run where this CPU has the level and reported as
//! ignored where it does not (never as passed): a test harness of its own (`harness = false`),
//! so that its summary line counts the levels that did not run.
//!
//! - `exact::LEVEL`: the random and raw streams of `tests/common` through the fast pipeline at
//!   that level, bit for bit against the golden model.
//! - `float::LEVEL`: seeded float samples at that level, bit for bit against the same samples
//!   shaded one at a time by the scalar lanes (the tails' path, a third implementation of the
//!   kernel), and within 2^-13 of the f64 reference (the threshold of `tests/float.rs`).

mod common;

use proof_fast::float::{shade_at, FloatLights, FloatSurfaces};
use proof_fast::{FastPipeline, Level, Simd};
use proof_reference::accuracy::{random_lights, random_surface};
use proof_reference::Model;
use proof_shading::Pipeline;
use proof_stream::random::Rng;
use proof_stream::{Highlight, ProcessorVersion};
use std::time::Instant;

fn exact(simd: Simd) -> Result<(), String> {
    let streams = common::random_encoded_streams()
        .into_iter()
        .chain(common::raw_streams());
    for (what, s, p) in streams {
        let (golden, _) = Pipeline::run(&s, &p);
        let fast = FastPipeline::new(&p)
            .with_simd(simd)
            .with_threads(1)
            .run(&s);
        if golden.len() != fast.len() {
            return Err(format!(
                "{what}: {} outputs, golden {}",
                fast.len(),
                golden.len()
            ));
        }
        if let Some(i) = (0..golden.len()).find(|&i| golden[i] != fast[i]) {
            return Err(format!(
                "{what}: object {i} differs: golden {:?}, fast {:?}",
                golden[i], fast[i]
            ));
        }
    }
    Ok(())
}

fn float(simd: Simd) -> Result<(), String> {
    let mut rng = Rng::new(7);
    for (processor, highlight, positional) in [
        (ProcessorVersion::Simple, Highlight::Printed, 0),
        (ProcessorVersion::Normalizing, Highlight::Printed, 5),
        (ProcessorVersion::Normalizing, Highlight::Half, 5),
    ] {
        let lights = random_lights(&mut rng, 5, positional);
        let eye = [0.0, 0.0, 1.0];
        let normalize = processor == ProcessorVersion::Normalizing;
        let model = Model {
            eye,
            highlight,
            normalize,
        };
        let fl = FloatLights::new(&lights, eye, highlight, normalize);
        let mut s = FloatSurfaces::default();
        let mut world = Vec::new();
        // 1003 samples: whole vectors at every width and a tail; light 2 shadowed in some.
        for i in 0..1003 {
            let w = random_surface(&mut rng, processor, (0, 128));
            let lit = if i % 7 == 0 { !(1u64 << 1) } else { u64::MAX };
            s.push(&w, lit);
            world.push((w, lit));
        }
        let mut out = vec![[0.0f32; 3]; s.len()];
        shade_at(simd, &fl, &s, 0, &mut out);
        for (i, (w, lit)) in world.iter().enumerate() {
            // One sample alone: shorter than any vector, so the scalar lanes shade it.
            let mut one = [[0.0f32; 3]];
            shade_at(simd, &fl, &s, i, &mut one);
            if one[0].map(f32::to_bits) != out[i].map(f32::to_bits) {
                return Err(format!(
                    "{} sample {i}: lanes {:?}, scalar {:?}",
                    processor.name(),
                    out[i],
                    one[0]
                ));
            }
            let reaches: Vec<bool> = (0..lights.len())
                .map(|l| l == 0 || (lit >> (l - 1)) & 1 == 1)
                .collect();
            let want = model.shade(w, &lights, &reaches);
            for c in 0..3 {
                if (out[i][c] as f64 - want[c]).abs() > 2f64.powi(-13) {
                    return Err(format!(
                        "{} sample {i} channel {c}: {} vs the reference {}",
                        processor.name(),
                        out[i][c],
                        want[c]
                    ));
                }
            }
        }
    }
    Ok(())
}

/// One kernel's check at one level.
type Case = fn(Simd) -> Result<(), String>;

fn main() {
    let start = Instant::now();
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let cases: [(&str, Case); 2] = [("exact", exact), ("float", float)];
    let (mut passed, mut failed, mut ignored, mut filtered) = (0, 0, 0, 0);
    let mut failures = Vec::new();
    println!();
    for (kernel, run) in cases {
        for level in Level::ALL {
            let name = format!("{kernel}::{}", level.name());
            if !filter.is_empty() && !filter.iter().any(|f| name.contains(f.as_str())) {
                filtered += 1;
                continue;
            }
            match Simd::new(level) {
                Err(_) => {
                    println!("test {name} ... ignored, this CPU lacks {level}");
                    ignored += 1;
                }
                Ok(simd) => match run(simd) {
                    Ok(()) => {
                        println!("test {name} ... ok");
                        passed += 1;
                    }
                    Err(e) => {
                        println!("test {name} ... FAILED");
                        failures.push(format!("{name}: {e}"));
                        failed += 1;
                    }
                },
            }
        }
    }
    for f in &failures {
        println!("\n---- {f}");
    }
    let result = if failed == 0 { "ok" } else { "FAILED" };
    println!(
        "\ntest result: {result}. {passed} passed; {failed} failed; {ignored} ignored; 0 measured; {filtered} filtered out; finished in {:.2}s\n",
        start.elapsed().as_secs_f64()
    );
    std::process::exit(if failed == 0 { 0 } else { 101 });
}
