//! `cargo bench -p proof-bench --bench lights`: fragments per second against the number of
//! lights, for the fast exact path, the fast float path and llvmpipe's GLSL pass, in one run.
//! Workloads of 512 × 512 pixels × 3 objects with `R = P = n/2` lights (`n` = 2..10; the paper's
//! example is 10); writes the table to stdout and the plot to `docs/images/lights.svg`.
//! `PROOF_BENCH_QUICK=1`: 128 × 128 pixels (a smoke run, not a figure).

use proof_bench::fast::{prepare_exact, prepare_float};
use proof_bench::measure::{load_average, time_runs};
use proof_bench::peer::{peer_dir, workspace_root, Peer};
use proof_bench::{Workload, PAPER_SEED};
use proof_fixed::Profile;

const RUNS: u32 = 5;

/// A plain SVG line plot: one polyline per series, log-free axes from 0.
fn svg(lights: &[u32], series: &[(&str, &str, Vec<f64>)]) -> String {
    let (w, h, l, b) = (640.0, 400.0, 70.0, 50.0);
    let max_y = series
        .iter()
        .flat_map(|s| s.2.iter())
        .fold(0.0f64, |a, &v| a.max(v))
        * 1.1;
    let max_x = *lights.last().unwrap_or(&1) as f64;
    let x = |v: f64| l + (w - l - 20.0) * v / max_x;
    let y = |v: f64| h - b - (h - b - 20.0) * v / max_y.max(1.0);
    let mut s = format!("<svg xmlns='http://www.w3.org/2000/svg' width='{w}' height='{h}' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n");
    s += &format!("<line x1='{l}' y1='{}' x2='{}' y2='{}' stroke='black'/>\n<line x1='{l}' y1='20' x2='{l}' y2='{}' stroke='black'/>\n", h - b, w - 20.0, h - b, h - b);
    for k in 0..=5 {
        let v = max_y * k as f64 / 5.0;
        s += &format!(
            "<text x='{}' y='{}' text-anchor='end'>{:.0}</text>\n",
            l - 6.0,
            y(v) + 4.0,
            v / 1e6
        );
    }
    for &n in lights {
        s += &format!(
            "<text x='{}' y='{}' text-anchor='middle'>{n}</text>\n",
            x(n as f64),
            h - b + 18.0
        );
    }
    s += &format!(
        "<text x='{}' y='{}' text-anchor='middle'>lights (R = P = n/2)</text>\n",
        (l + w) / 2.0,
        h - 10.0
    );
    s += &format!("<text x='16' y='{}' transform='rotate(-90 16 {})' text-anchor='middle'>M fragments/s</text>\n", h / 2.0, h / 2.0);
    for (k, (name, colour, v)) in series.iter().enumerate() {
        let pts: Vec<String> = lights
            .iter()
            .zip(v)
            .map(|(&n, &r)| format!("{:.1},{:.1}", x(n as f64), y(r)))
            .collect();
        s += &format!(
            "<polyline fill='none' stroke='{colour}' stroke-width='2' points='{}'/>\n",
            pts.join(" ")
        );
        s += &format!(
            "<text x='{}' y='{}' fill='{colour}'>{name}</text>\n",
            w - 220.0,
            30.0 + 16.0 * k as f64
        );
    }
    s + "</svg>\n"
}

fn main() {
    let quick = std::env::var_os("PROOF_BENCH_QUICK").is_some_and(|v| v != "0");
    let side = if quick { 128 } else { 512 };
    let profile = Profile::load("paper").unwrap_or_else(|e| panic!("profile `paper`: {e}"));
    let peer = Peer::build()
        .map_err(|e| println!("llvmpipe: not measured: {e}"))
        .ok();
    if let Some(l) = load_average() {
        println!("machine load average (1 min) before the run: {l:.2}");
    }
    let lights: Vec<u32> = vec![2, 4, 6, 8, 10];
    let (mut exact, mut float, mut glsl) = (Vec::new(), Vec::new(), Vec::new());
    // The widest level the benchmark runs (PROOF_SIMD to choose another).
    let simd = proof_bench::fast::bench_levels()[0];
    println!(
        "CPU: {}; SIMD level: {}",
        proof_bench::measure::cpu_model(),
        simd.level()
    );
    println!(
        "{:>6} {:>16} {:>16} {:>16} {:>8} {:>8}",
        "lights", "exact", "float", "llvmpipe", "exact/x", "float/x"
    );
    for &n in &lights {
        let w = Workload::new(side, side, 3, n / 2, n / 2, PAPER_SEED);
        let frags = w.fragments() as f64;
        let mut e = prepare_exact(&w, &profile, simd);
        let re = time_runs(1, RUNS, || e.run()).rate(frags);
        let mut f = prepare_float(&w, &profile, simd);
        let rf = time_runs(1, RUNS, || f.run()).rate(frags);
        let rg = peer
            .as_ref()
            .and_then(|p| {
                let file = peer_dir().join(format!("lights-{n}.bin"));
                w.write(&file).ok()?;
                p.shade(&file, &peer_dir().join(format!("lights-{n}-out.bin")), 7, 2)
                    .map_err(|e| println!("llvmpipe: {e}"))
                    .ok()
            })
            .map_or(f64::NAN, |r| r.fragments_per_second());
        println!(
            "{n:>6} {re:>16.0} {rf:>16.0} {rg:>16.0} {:>8.2} {:>8.2}",
            re / rg,
            rf / rg
        );
        exact.push(re);
        float.push(rf);
        glsl.push(rg);
    }
    if let Some(l) = load_average() {
        println!("machine load average (1 min) after the run: {l:.2}");
    }
    if !quick {
        let plot = svg(
            &lights,
            &[
                ("fast exact (bit-exact PROOF)", "#c0392b", exact),
                ("fast float (f32)", "#2471a3", float),
                ("llvmpipe (GLSL)", "#555555", glsl),
            ],
        );
        let path = workspace_root().join("docs/images/lights.svg");
        match std::fs::write(&path, plot) {
            Ok(()) => println!("plot: {}", path.display()),
            Err(e) => println!("plot: {}: {e}", path.display()),
        }
    }
}
