//! The explorer's frame rate (a benchmark, not a timed test): what one `/api/frame` costs the
//! server at 512×512, exact, on the built-in demo, the camera orbiting from frame to frame, at
//! rest (4 subsamples) and while dragging (1), with the phases apart.
//!
//! `cargo bench -p proof-explore --bench frames` (`PROOF_BENCH_FRAMES=N`, default 20).

use proof_explore::api::encode;
use proof_explore::Explorer;
use proof_render::{Frame, Options};
use std::time::{Duration, Instant};

fn main() {
    proof_render::reuse_freed_memory();
    let frames: usize = std::env::var("PROOF_BENCH_FRAMES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let ex = Explorer::open(None).expect("the demo");
    println!(
        "explore frames: demo, 512x512, exact, {frames} frames per row, {} threads",
        rayon::current_num_threads()
    );
    for samples in [4u32, 1] {
        let mut v = ex.initial_view(512);
        v.samples = samples;
        v.choice = "exact".into();
        // Phases: the view's scene (TOML edited, parsed; its shadow world, kept from the first
        // frame on: only the camera moves), the object stage set up, the shading and filter
        // stages, the PNG.
        let mut t = [Duration::ZERO; 4];
        let all = Instant::now();
        for k in 0..frames {
            let a = (k as f64) * 0.05;
            let (r, h) = (13.5f64, 6.0);
            v.eye = [r * a.sin(), h, r * a.cos()];
            let t0 = Instant::now();
            let (scene, world) = ex.scene_and_world(&v).unwrap();
            let profile = ex.profile(&v).unwrap();
            let t1 = Instant::now();
            let frame = Frame::with_world(&scene, &profile, v.shadows, world.as_deref()).unwrap();
            let t2 = Instant::now();
            let img = frame.render(Options::default(), &|| {}).unwrap().image;
            let t3 = Instant::now();
            let png = encode(&img, v.width, v.height).unwrap();
            std::hint::black_box(png);
            let t4 = Instant::now();
            for (s, d) in t.iter_mut().zip([t1 - t0, t2 - t1, t3 - t2, t4 - t3]) {
                *s += d;
            }
        }
        let s = all.elapsed().as_secs_f64();
        let ms = |d: Duration| d.as_secs_f64() * 1e3 / frames as f64;
        println!(
            "  {samples} subsamples: {:.2} frames/s ({:.1} ms a frame: scene {:.1}, object stage set-up {:.1}, shading and filter {:.1}, PNG {:.1})",
            frames as f64 / s,
            s * 1e3 / frames as f64,
            ms(t[0]),
            ms(t[1]),
            ms(t[2]),
            ms(t[3])
        );
    }
}
