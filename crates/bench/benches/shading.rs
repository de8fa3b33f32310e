//! `cargo bench -p proof-bench --bench shading`: the paper's workload of section 4 (1024 × 1024
//! pixels, o = 3, R = P = 5, m = 32) shaded by the golden model, the fast paths and, as the
//! peer, one GLSL pass on Mesa's llvmpipe; fragments per second of each, the ratios against
//! llvmpipe, and how far the images are apart. docs/bench.md explains every line.
//!
//! `PROOF_BENCH_QUICK=1` shades a 256 × 256 workload instead (a smoke run, not a figure).

use proof_bench::compare::{compare, Difference};
use proof_bench::fast::{bench_levels, prepare_exact, prepare_float, Prepared};
use proof_bench::measure::{load_average, time_runs};
use proof_bench::peer::{peer_dir, Peer, ShadeRun};
use proof_bench::{Workload, PAPER_SEED};
use proof_fast::{Level, Simd};
use proof_fixed::Profile;
use proof_shading::Pipeline;

/// Timed runs of every measurement (after one warm-up run); each figure is their median.
const RUNS: u32 = 5;
/// The golden model is timed on the first 1/SLICE of the rows and its rate scaled: the whole
/// frame would take it long, and its rate does not depend on which rows it shades.
const SLICE: u32 = 16;

/// A fast path under test: a name, the target against llvmpipe, and how to prepare it.
struct FastPath {
    name: String,
    target: Option<f64>,
    /// Whether it must equal the golden model bit for bit (the exact path) or only come close.
    exact: bool,
    simd: Simd,
    prepare: fn(&Workload, &Profile, Simd) -> Box<dyn Prepared>,
}

/// Both fast paths at every level the benchmark runs (`bench_levels`), with the targets of
/// docs/performance.md ("Every SIMD level") where it sets them.
fn fast_paths() -> Vec<FastPath> {
    let mut paths = Vec::new();
    for simd in bench_levels() {
        let (exact, float) = match simd.level() {
            Level::Avx512 => (Some(2.0), Some(2.5)),
            Level::Avx2 => (Some(1.5), Some(2.5)),
            Level::Neon | Level::Portable => (None, None),
        };
        paths.push(FastPath {
            name: format!("fast exact ({})", simd.level()),
            target: exact,
            exact: true,
            simd,
            prepare: prepare_exact,
        });
        paths.push(FastPath {
            name: format!("fast float ({})", simd.level()),
            target: float,
            exact: false,
            simd,
            prepare: prepare_float,
        });
    }
    paths
}
// ---------------------------------------------------------------------------------------------

/// One line of the table.
struct Row {
    name: String,
    fragments_per_second: f64,
    target: Option<f64>,
    note: String,
}

/// The golden model over rows `rows` of the workload: every fragment's RGB in `[0, 1]` and the
/// number of saturated additions.
fn golden(w: &Workload, profile: &Profile, rows: std::ops::Range<u32>) -> (Vec<[f64; 3]>, u64) {
    let stream = w
        .to_commands_rows(profile, rows)
        .unwrap_or_else(|e| panic!("the workload does not encode: {e}"));
    let (out, sat) = Pipeline::run(&stream, profile);
    let f = &profile.formats;
    let rgb = out
        .iter()
        .map(|o| o.intensity.map(|i| i.to_f64(f)))
        .collect();
    (rgb, sat.total())
}

fn describe(d: &Difference) -> String {
    format!(
        "max {:.5} (fragment {}), mean {:.6}, {:.3}% of channels beyond one 8-bit step",
        d.max,
        d.max_at,
        d.mean,
        100.0 * d.over_8bit_step as f64 / d.channels.max(1) as f64
    )
}

fn main() {
    let quick = std::env::var_os("PROOF_BENCH_QUICK").is_some_and(|v| v != "0");
    // 1. The workload and the profile.
    let w = if quick {
        Workload::new(256, 256, 3, 5, 5, PAPER_SEED)
    } else {
        Workload::paper(PAPER_SEED)
    };
    let profile = Profile::load("paper").unwrap_or_else(|e| panic!("profile `paper`: {e}"));
    let fragments = w.fragments();
    let (r, p) = w.light_counts();
    println!(
        "shading workload: {}x{} pixels x {} objects = {} fragments, R = {r}, P = {p}, m = {}, seed {PAPER_SEED}, profile {}",
        w.width, w.height, w.objects_per_pixel, fragments, w.material.m, profile.name
    );
    if let Some(l) = load_average() {
        println!("machine load average (1 min) before the run: {l:.2}");
    }
    println!(
        "CPU: {}; SIMD levels run: {} (detected: {})",
        proof_bench::measure::cpu_model(),
        bench_levels()
            .iter()
            .map(|s| s.level().name())
            .collect::<Vec<_>>()
            .join(", "),
        Simd::detected().level()
    );
    let mut rows: Vec<Row> = Vec::new();

    // 2. The golden model: timed on a slice, then run on the whole frame for the comparison.
    let slice_rows = (w.height / SLICE).max(1);
    let slice_stream = w
        .to_commands_rows(&profile, 0..slice_rows)
        .unwrap_or_else(|e| panic!("the workload does not encode: {e}"));
    let slice_fragments = slice_rows as usize * w.row_fragments();
    let t = time_runs(1, RUNS, || {
        let mut pipe = Pipeline::new(&slice_stream.header, &profile);
        slice_stream
            .commands
            .iter()
            .filter_map(|c| pipe.command(c))
            .count()
    });
    rows.push(Row {
        name: "golden model (proof-shading)".into(),
        fragments_per_second: t.rate(slice_fragments as f64),
        target: None,
        note: format!(
            "timed on rows 0..{slice_rows} (1/{SLICE} of the frame, {slice_fragments} fragments), median of {RUNS}"
        ),
    });
    let mut golden_rgb = Vec::with_capacity(fragments);
    let mut saturations = 0;
    let band = slice_rows;
    for y in (0..w.height).step_by(band as usize) {
        let (rgb, sat) = golden(&w, &profile, y..y + band);
        golden_rgb.extend(rgb);
        saturations += sat;
    }
    println!("golden model: {saturations} saturated additions over the frame");

    // 3. The peer: one GLSL pass per frame on llvmpipe.
    let peer: Option<ShadeRun> = (|| -> Result<ShadeRun, String> {
        let peer = Peer::build().map_err(|e| e.to_string())?;
        let dir = peer_dir();
        let file = dir.join("shading-workload.bin");
        w.write(&file).map_err(|e| e.to_string())?;
        let run = peer
            .shade(&file, &dir.join("shading-results.bin"), RUNS.max(7), 2)
            .map_err(|e| e.to_string())?;
        Ok(run)
    })()
    .map_err(|e| println!("llvmpipe: not measured: {e}"))
    .ok();
    if let Some(run) = &peer {
        println!(
            "llvmpipe: {} | {} | EGL {} ({})",
            run.report.renderer(),
            run.report.get("gl_version").unwrap_or("?"),
            run.report.get("egl_display").unwrap_or("?"),
            run.report.get("egl_surface").unwrap_or("?")
        );
        if !run.report.is_llvmpipe() {
            println!("llvmpipe: WARNING: the renderer is not llvmpipe; the peer figure is not the peer's");
        }
        rows.push(Row {
            name: "llvmpipe, one GLSL pass".into(),
            fragments_per_second: run.fragments_per_second(),
            target: None,
            note: format!(
                "median of {} frames after 2 warm-up frames (ms: {})",
                run.frame_ms.len(),
                run.frame_ms
                    .iter()
                    .map(|m| format!("{m:.1}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            ),
        });
    }

    // 4. The fast paths (the hook above).
    let mut comparisons: Vec<(String, String)> = Vec::new();
    if let Some(run) = &peer {
        comparisons.push((
            "golden model vs llvmpipe".into(),
            describe(&compare(&golden_rgb, &run.results)),
        ));
    }
    for path in fast_paths() {
        let mut prepared = (path.prepare)(&w, &profile, path.simd);
        let t = time_runs(1, RUNS, || prepared.run());
        let out = prepared.rgb();
        let vs_golden = if path.exact {
            let wrong = out.iter().zip(&golden_rgb).filter(|(a, b)| a != b).count()
                + out.len().abs_diff(golden_rgb.len());
            format!("{wrong} fragments differ from the golden model (must be 0)")
        } else {
            let g: Vec<[f32; 3]> = golden_rgb.iter().map(|c| c.map(|x| x as f32)).collect();
            describe(&compare(&out, &g))
        };
        comparisons.push((format!("{} vs golden model", path.name), vs_golden));
        if let Some(run) = &peer {
            comparisons.push((
                format!("{} vs llvmpipe", path.name),
                describe(&compare(&out, &run.results)),
            ));
        }
        rows.push(Row {
            name: path.name.clone(),
            fragments_per_second: t.rate(fragments as f64),
            target: path.target,
            note: format!("whole frame, median of {RUNS}"),
        });
    }

    // 5. The table.
    let peer_rate = peer.as_ref().map(ShadeRun::fragments_per_second);
    println!();
    println!(
        "{:<30} {:>16} {:>12} {:>8}  note",
        "face", "fragments/s", "x llvmpipe", "target"
    );
    for row in &rows {
        let ratio = peer_rate
            .map(|p| format!("{:.3}", row.fragments_per_second / p))
            .unwrap_or_else(|| "-".into());
        let target = row
            .target
            .map(|t| {
                let met = peer_rate.map(|p| row.fragments_per_second / p >= t);
                format!(
                    "{t}{}",
                    match met {
                        Some(true) => " ok",
                        Some(false) => " NO",
                        None => "",
                    }
                )
            })
            .unwrap_or_default();
        println!(
            "{:<30} {:>16.0} {:>12} {:>8}  {}",
            row.name, row.fragments_per_second, ratio, target, row.note
        );
    }
    println!(
        "(the paper's aim, section 4: 30 frames/s of 1 M pixels x 3 objects = {:.0} fragments/s, on ~1260 processors)",
        30.0 * (1u64 << 20) as f64 * 3.0
    );
    println!();
    println!("image comparison (per channel, units of full scale, llvmpipe clamped to [0, 1]):");
    for (what, d) in &comparisons {
        println!("  {what}: {d}");
    }
    if let Some(l) = load_average() {
        println!("machine load average (1 min) after the run: {l:.2}");
    }
}
