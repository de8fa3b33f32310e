//! The lane kernels alone, one core: `cargo run --release -p proof-bench --example kernels --
//! [WIDTH] [RUNS] [R] [P] [THREADS] [spots]` shades a WIDTH × WIDTH paper workload (o = 3, R = P = 5; default 256) RUNS
//! times (default 15) per path and SIMD level (`PROOF_SIMD` for one) and prints the minimum and
//! median nanoseconds per fragment: the kernels' own speed, with no peer and no second core,
//! for comparing kernel changes on a shared machine (the minimum is the least disturbed run).
//! `spots`: the positional lights made spot lights with attenuation (`Workload::with_spots`).

use proof_bench::fast::{bench_levels, prepare_exact, prepare_float};
use proof_bench::{Workload, PAPER_SEED};
use proof_fixed::Profile;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let side: u32 = args
        .next()
        .map_or(256, |s| s.parse().expect("WIDTH: a number"));
    let runs: usize = args
        .next()
        .map_or(15, |s| s.parse().expect("RUNS: a number"));
    let r: u32 = args.next().map_or(5, |s| s.parse().expect("R: a number"));
    let p: u32 = args.next().map_or(5, |s| s.parse().expect("P: a number"));
    let threads: usize = args
        .next()
        .map_or(1, |s| s.parse().expect("THREADS: a number"));
    let spots = match args.next().as_deref() {
        None => false,
        Some("spots") => true,
        Some(other) => panic!("the sixth argument is `spots` or nothing, not {other:?}"),
    };
    let mut w = Workload::new(side, side, 3, r, p, PAPER_SEED);
    if spots {
        w = w.with_spots();
    }
    let profile = Profile::load("paper").expect("the paper profile");
    let frags = w.fragments() as f64;
    println!(
        "CPU: {}; {} fragments, {threads} thread(s){}",
        proof_bench::measure::cpu_model(),
        w.fragments(),
        if spots {
            ", the positional lights spot lights with attenuation"
        } else {
            ""
        }
    );
    for simd in bench_levels() {
        for (name, prepare) in [
            ("exact", prepare_exact as fn(_, _, _) -> _),
            ("float", prepare_float),
        ] {
            let mut p = prepare(&w, &profile, simd);
            p.run_threads(threads);
            let mut ns: Vec<f64> = (0..runs)
                .map(|_| {
                    let t = Instant::now();
                    p.run_threads(threads);
                    t.elapsed().as_secs_f64() * 1e9 / frags
                })
                .collect();
            ns.sort_by(f64::total_cmp);
            println!(
                "{name} {:<9} min {:6.2} ns/fragment  median {:6.2}",
                simd.level().name(),
                ns[0],
                ns[ns.len() / 2]
            );
        }
    }
}
