//! Every SIMD level's lane kernels, each run where this CPU has the level and reported as
//! ignored where it does not (never as passed): a test harness of its own (`harness = false`),
//! so that its summary line counts the levels that did not run.
//!
//! - `exact::LEVEL`: the random and raw streams of `tests/common` through the fast pipeline at
//!   that level, bit for bit against the golden model.
//!   With every surface of a stream at one exponent too (`uniform_exponent_streams`), which
//!   the kernel shades through its exponent tables.
//! - `pow::LEVEL`: each exponent table, made and read at that level, against the golden
//!   `ExponentUnit::pow` at every dot product, for exponents across the range.
//! - `float::LEVEL`: seeded float samples at that level, bit for bit against the same samples
//!   shaded one at a time by the scalar lanes (the tails' path, a third implementation of the
//!   kernel), and within 2^-13 of the f64 reference (the threshold of `tests/float.rs`).

mod common;

use proof_fast::exact::{table_powers_at, Layout};
use proof_fast::float::shade_at;
use proof_fast::{FastPipeline, Level, Simd};
use proof_fixed::{Dot, Profile, Units};
use proof_shading::Pipeline;
use std::time::Instant;

fn exact(simd: Simd) -> Result<(), String> {
    // The uniform-exponent streams once with the default threshold of the exponent tables
    // (too short to reach it: the powers computed) and once with tables from the first vector.
    let streams = common::random_encoded_streams()
        .into_iter()
        .chain(common::raw_streams())
        .map(|(w, s, p)| (w, s, p, None))
        .chain(
            common::uniform_exponent_streams()
                .into_iter()
                .flat_map(|(w, s, p)| {
                    [
                        (w.clone(), s.clone(), p.clone(), None),
                        (format!("{w}, tables from the start"), s, p, Some(0)),
                    ]
                }),
        );
    for (what, s, p, after) in streams {
        let (golden, _) = Pipeline::run(&s, &p);
        let mut fast = FastPipeline::new(&p).with_simd(simd).with_threads(1);
        if let Some(n) = after {
            fast = fast.with_exponent_tables_after(n);
        }
        let fast = fast.run(&s);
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

fn pow(simd: Simd) -> Result<(), String> {
    for name in ["paper", "narrow"] {
        let p = Profile::load(name).unwrap();
        let f = &p.formats;
        let lay = Layout::new(&p).unwrap();
        let unit = Units::new(&p).exponent;
        let m_max = (1u32 << f.exponent_bits) - 1;
        let mut ms: Vec<u32> = [0, 1, 2, 3, 7, 10, 31, 32, 33, 100, 511, m_max - 1, m_max]
            .into_iter()
            .filter(|&m| m <= m_max)
            .collect();
        ms.dedup();
        for m in ms {
            let Some(got) = table_powers_at(simd, &lay, m) else {
                return Err(format!("{name}: no exponent table for m = {m}"));
            };
            if got.len() != (1 << f.dot_bits) + 1 {
                return Err(format!("{name} m = {m}: {} powers", got.len()));
            }
            for (d, &g) in got.iter().enumerate() {
                let want = unit.pow(Dot(d as u32), m, f).0 as i32;
                if g != want {
                    return Err(format!("{name} m = {m}, d = {d}: table {g}, golden {want}"));
                }
            }
        }
    }
    Ok(())
}

fn float(simd: Simd) -> Result<(), String> {
    for case in common::float_cases() {
        let (fl, s) = (&case.float_lights, &case.surfaces);
        let mut out = vec![[0.0f32; 3]; s.len()];
        shade_at(simd, fl, s, 0, &mut out);
        for (i, got) in out.iter().enumerate() {
            // One sample alone: shorter than any vector, so the scalar lanes shade it.
            let mut one = [[0.0f32; 3]];
            shade_at(simd, fl, s, i, &mut one);
            if one[0].map(f32::to_bits) != got.map(f32::to_bits) {
                return Err(format!(
                    "{} sample {i}: lanes {got:?}, scalar {:?}",
                    case.processor.name(),
                    one[0]
                ));
            }
            // (Not at a spot cone's edge: the threshold of tests/float.rs.)
            if case.near_cone_edge(i, 1.0 / 65536.0) {
                continue;
            }
            let want = case.want(i);
            for c in 0..3 {
                if (got[c] as f64 - want[c]).abs() > 2f64.powi(-13) {
                    return Err(format!(
                        "{} sample {i} channel {c}: {} vs the reference {}",
                        case.processor.name(),
                        got[c],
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
    let cases: [(&str, Case); 3] = [("exact", exact), ("pow", pow), ("float", float)];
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
