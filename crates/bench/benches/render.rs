//! `cargo bench -p proof-bench --bench render`: full frames of the Stanford dragon (47,794
//! triangles, scenes/assets/dragon) at 1280 × 1024 with 5 directional lights, at 1 and at 4
//! samples per pixel: the peer (llvmpipe, per-pixel GLSL Blinn-Phong, 4× MSAA through a
//! multisample renderbuffer) and PROOF's renderer (`proof_frame`: the object stage, the fast
//! exact shading path and the filter stage of `proof render`, in process, no PNG), with the
//! ratio and the difference of the two images.
//!
//! `PROOF_BENCH_QUICK=1` renders 320 × 256 instead (a smoke run, not a figure).

use proof_bench::measure::load_average;
use proof_bench::peer::{peer_dir, MeshRun, Peer};
use proof_bench::view::{dragon_path, MeshView};

/// Timed frames of each measurement (after one warm-up frame); each figure is their median.
const FRAMES: u32 = 5;

/// Renders one frame: the filtered image in linear RGB, top row first (the analogue of the
/// peer's resolved framebuffer: its timed frame is the draw and resolve, not the read-back).
type RenderFn = Box<dyn FnMut() -> Vec<[f32; 3]>>;

// ---------------------------------------------------------------------------------------------
// HOOK (docs/bench.md, "The render benchmark"): PROOF's renderer. Return, for `samples` per pixel, a closure that renders one
// full frame of `view` at `width × height` and returns the filtered image in linear RGB, top
// row first, or `None` where it cannot. The bench times it like the peer's frames, then
// converts it to sRGB 8-bit (untimed, as the peer's read-back) and compares the two images.
fn proof_renderer(view: &MeshView, width: u32, height: u32, samples: u32) -> Option<RenderFn> {
    // The scene: the peer's view, exact shading, box filter (the peer's multisample resolve),
    // perspective-correct N and P (as the peer's varyings), no shadow polygons (the peer has
    // none). The mesh is loaded here, outside the timed frames, as the peer loads it.
    let text = proof_scene_text(view, width, height, samples);
    let scene = match proof_scene::Scene::parse(&text, "render-bench.toml", &peer_dir()) {
        Ok(s) => s,
        Err(e) => {
            println!("PROOF: not measured: the scene: {e}");
            return None;
        }
    };
    let profile = match proof_fixed::Profile::load(&scene.shading.profile) {
        Ok(p) => p,
        Err(e) => {
            println!("PROOF: not measured: profile: {e}");
            return None;
        }
    };
    let path = peer_dir().join(format!("dragon-proof-{samples}x.png"));
    let mut first = true;
    Some(Box::new(move || {
        let pixels = proof_frame(&scene, &profile);
        if std::mem::take(&mut first) {
            // The first frame's PNG, untimed in effect (the warm-up), for `cmp` with
            // `proof render` of the same scene (target/peer/render-bench.toml).
            let _ = std::fs::write(peer_dir().join("render-bench.toml"), &text);
            let mut png = Vec::new();
            let _ = proof_filter::encode_png(
                &pixels,
                width,
                height,
                proof_filter::Encoding::Srgb8,
                &mut png,
            );
            let _ = std::fs::write(&path, png);
        }
        pixels
    }))
}

/// The benchmark's scene file: `view` at `width × height`, `samples` per pixel.
fn proof_scene_text(view: &MeshView, width: u32, height: u32, samples: u32) -> String {
    let v = |x: [f64; 3]| format!("[{}, {}, {}]", x[0], x[1], x[2]);
    let mut s = format!(
        "[camera]\neye = {}\ntarget = {}\nup = {}\nfov_y = {}\nnear = {}\nfar = {}\n\n\
         [image]\nwidth = {width}\nheight = {height}\nsamples = {samples}\nbackground = {}\n\
         filter = \"box\"\n\n[shading]\nchoice = \"exact\"\ninterpolation = \"perspective\"\n\n\
         [[light]]\ntype = \"ambient\"\nintensity = {}\n",
        v(view.eye),
        v(view.target),
        v(view.up),
        view.fov_y,
        view.near,
        view.far,
        v(view.background),
        v(view.ambient)
    );
    for (d, i) in &view.directional {
        s += &format!(
            "\n[[light]]\ntype = \"directional\"\ndirection = {}\nintensity = {}\n",
            v(*d),
            v(*i)
        );
    }
    s += &format!(
        "\n[[object]]\nmesh = {:?}\ncasts_shadows = false\n\
         material = {{ ka = {}, kd = {}, ks = {}, m = {} }}\n",
        dragon_path().display().to_string(),
        v(view.ka),
        v(view.kd),
        v(view.ks),
        view.m
    );
    s
}

/// One frame as `proof render` makes it for the exact choice, through the same library
/// (`proof_render::Frame`): the object stage (transform, clip, set-up, bands of rasterization
/// and z-resolve), the fast bit-exact shading lanes fed from the object lists, band by band
/// in parallel, and the filter stage; linear RGB, top row first. Not included: loading the
/// mesh, encoding the PNG.
fn proof_frame(scene: &proof_scene::Scene, profile: &proof_fixed::Profile) -> Vec<[f32; 3]> {
    let frame =
        proof_render::Frame::new(scene, profile, false).expect("the benchmark scene encodes");
    let rendered = frame
        .render(proof_render::Options::default(), &|| {})
        .expect("the benchmark frame renders");
    rendered.image
}
// ---------------------------------------------------------------------------------------------

/// Max and mean absolute difference of two 8-bit images, in 8-bit steps.
fn image_difference(a: &[u8], b: &[u8]) -> (u8, f64) {
    let max = a
        .iter()
        .zip(b)
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0);
    let sum: u64 = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y) as u64).sum();
    (max, sum as f64 / a.len().max(1) as f64)
}

fn main() {
    // Frame after frame, as a real-time renderer runs (and as the peer reuses its buffers).
    proof_render::reuse_freed_memory();
    let quick = std::env::var_os("PROOF_BENCH_QUICK").is_some_and(|v| v != "0");
    let (width, height) = if quick { (320, 256) } else { (1280, 1024) };
    // 1. The view: the dragon framed, written as the peer's config.
    let mesh = dragon_path();
    let view = MeshView::framing(&mesh).unwrap_or_else(|e| panic!("the benchmark mesh: {e}"));
    println!(
        "render: {} at {width}x{height}, 5 directional lights, E = normalize(eye - target)",
        mesh.display()
    );
    if let Some(l) = load_average() {
        println!("machine load average (1 min) before the run: {l:.2}");
    }
    // The frame's lanes run at the active level (PROOF_SIMD to force a lower one).
    let simd = proof_bench::fast::bench_levels()[0];
    println!(
        "CPU: {}; SIMD level of the fast lanes: {} (detected: {})",
        proof_bench::measure::cpu_model(),
        simd.level(),
        proof_fast::Simd::detected().level()
    );
    let peer = match Peer::build() {
        Ok(p) => Some(p),
        Err(e) => {
            println!("llvmpipe: not measured: {e}");
            None
        }
    };
    let dir = peer_dir();
    let config = dir.join("dragon.cfg");
    if let Err(e) =
        std::fs::create_dir_all(&dir).and_then(|_| std::fs::write(&config, view.to_peer_config()))
    {
        println!("llvmpipe: cannot write {}: {e}", config.display());
        return;
    }

    // 2. Each sample count: the peer, then ours where the hook gives one.
    println!("{:<34} {:>9} {:>12}  note", "face", "frames/s", "ms/frame");
    for samples in [1u32, 4] {
        let (mut peer_image, mut peer_ms) = (None, None);
        if let Some(peer) = &peer {
            let out = dir.join(format!("dragon-{samples}x.ppm"));
            match peer.mesh(
                &mesh,
                width,
                height,
                samples,
                &out,
                FRAMES,
                1,
                Some(&config),
            ) {
                Ok(run) => {
                    let MeshRun {
                        report, frame_ms, ..
                    } = &run;
                    if !report.is_llvmpipe() {
                        println!(
                            "WARNING: the renderer is {}, not llvmpipe",
                            report.renderer()
                        );
                    }
                    println!(
                        "{:<34} {:>9.3} {:>12.1}  {}, median of {FRAMES}; image {}",
                        format!("llvmpipe, {samples} sample(s)"),
                        run.frames_per_second(),
                        proof_bench::peer::median(frame_ms),
                        report.renderer(),
                        out.display()
                    );
                    peer_ms = Some(proof_bench::peer::median(frame_ms));
                    peer_image = Some(run.rgb8);
                }
                Err(e) => println!("llvmpipe, {samples} sample(s): not measured: {e}"),
            }
        }
        if let Some(mut render) = proof_renderer(&view, width, height, samples) {
            let mut image = Vec::new();
            let t = proof_bench::measure::time_runs(1, FRAMES, || image = render());
            let (to8, image) = (
                proof_bench::measure::time_runs(0, 3, || proof_filter::srgb8(&image)),
                proof_filter::srgb8(&image),
            );
            let cmp = peer_image
                .as_deref()
                .map(|p| {
                    let (max, mean) = image_difference(&image, p);
                    format!("vs llvmpipe: max {max}, mean {mean:.3} (8-bit steps)")
                })
                .unwrap_or_default();
            let ratio = peer_ms
                .map(|p| format!("; llvmpipe / PROOF = {:.2}", p / (t.median() * 1e3)))
                .unwrap_or_default();
            println!(
                "{:<34} {:>9.3} {:>12.1}  median of {FRAMES}{ratio}; {cmp}; sRGB 8-bit conversion \
                 (untimed) {:.1} ms",
                format!("PROOF, {samples} sample(s)"),
                1.0 / t.median(),
                t.median() * 1e3,
                to8.median() * 1e3
            );
        }
    }
}
