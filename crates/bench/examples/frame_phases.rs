//! Where a frame's time goes: `cargo run --release -p proof-bench --example frame_phases --
//! [SCENE.toml | demo] [THREADS]` renders the scene's frame 7 times in process (as the `render`
//! benchmark does: `proof_render::Frame`, memory kept from frame to frame) and prints the
//! medians of its phases in milliseconds: the set-up (`Frame::new`: object stage set-up and
//! stream encoding), the object stage's bands alone (rasterization and z-resolve, every band
//! once more, in parallel), and the shading and filter stages with the bands (`Frame::render`).

use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "demo".into());
    let threads: usize = args
        .next()
        .map_or(2, |s| s.parse().expect("THREADS: a number"));
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build_global()
        .expect("the thread pool");
    let scene = if which == "demo" {
        proof_scene::Scene::demo()
    } else {
        proof_scene::Scene::load(std::path::Path::new(&which))
    }
    .unwrap_or_else(|e| panic!("{which}: {e}"));
    let profile = proof_fixed::Profile::load(&scene.shading.profile).expect("the profile");
    proof_render::reuse_freed_memory();
    let (mut setup, mut bands, mut render) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..7 {
        let t0 = Instant::now();
        let frame = proof_render::Frame::new(&scene, &profile, true).expect("the frame");
        let t1 = Instant::now();
        use rayon::prelude::*;
        let n: usize = (0..frame.stage().bands())
            .into_par_iter()
            .map(|b| frame.stage().band(b).fragments.len())
            .sum();
        let t2 = Instant::now();
        let image = frame
            .render(proof_render::Options::default(), &|| {})
            .expect("the frame renders")
            .image;
        let t3 = Instant::now();
        std::hint::black_box((n, image));
        setup.push((t1 - t0).as_secs_f64() * 1e3);
        bands.push((t2 - t1).as_secs_f64() * 1e3);
        render.push((t3 - t2).as_secs_f64() * 1e3);
    }
    let (s, b, r) = (median(setup), median(bands), median(render));
    println!(
        "{which}, {threads} thread(s), medians of 7 frames (ms): set-up {s:.1}, object-stage \
         bands alone {b:.1}, bands + shading + filter {r:.1}; frame = set-up + the last: {:.1}",
        s + r
    );
}
