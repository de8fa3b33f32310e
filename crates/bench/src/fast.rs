//! The fast paths of `proof-fast` prepared for a [`Workload`]: inputs laid out once, outside
//! the timed runs (as the peer uploads its textures before its timed frames), shared by the
//! `shading` and `lights` benchmarks.

use crate::Workload;
use proof_fixed::Profile;

/// The SIMD levels a benchmark runs: the one `PROOF_SIMD` names, else every level this CPU
/// has, widest first. A bad `PROOF_SIMD` ends the benchmark with its message.
pub fn bench_levels() -> Vec<proof_fast::Simd> {
    if std::env::var_os("PROOF_SIMD").is_some_and(|v| !v.is_empty()) {
        match proof_fast::Simd::from_env() {
            Ok(s) => vec![s],
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(2);
            }
        }
    } else {
        proof_fast::Simd::available()
    }
}

/// A fast path prepared for one workload: its inputs laid out once, outside the timed runs
/// (as the peer uploads its textures before its timed frames).
pub trait Prepared {
    /// Shade the whole workload once on every core (the timed part).
    fn run(&mut self) {
        self.run_threads(std::thread::available_parallelism().map_or(1, |n| n.get()));
    }
    /// Shade the whole workload once on `threads` cores.
    fn run_threads(&mut self, threads: usize);
    /// Every fragment's RGB in `[0, 1]` (exact) or unclamped (float), pixel-major.
    fn rgb(&self) -> Vec<[f64; 3]>;
}

/// The exact fast path (`proof_fast::exact`): encoded surfaces in lanes, both cores.
pub struct Exact {
    simd: proof_fast::Simd,
    layout: proof_fast::exact::Layout,
    lights: proof_fast::exact::Lights,
    surfaces: proof_fast::exact::Surfaces,
    out: Vec<[i32; 3]>,
    one: f64,
}

impl Prepared for Exact {
    fn run_threads(&mut self, threads: usize) {
        proof_fast::pipeline::shade_parallel(
            self.simd,
            &self.layout,
            &self.lights,
            &self.surfaces,
            &mut self.out,
            threads,
        );
    }
    fn rgb(&self) -> Vec<[f64; 3]> {
        self.out
            .iter()
            .map(|c| c.map(|v| v as f64 / self.one))
            .collect()
    }
}

/// The exact path prepared for `w`, shading at the level `simd`.
pub fn prepare_exact(w: &Workload, profile: &Profile, simd: proof_fast::Simd) -> Box<dyn Prepared> {
    let enc = w
        .encoder(profile)
        .unwrap_or_else(|e| panic!("the workload does not encode: {e}"));
    let slots: Vec<_> = w
        .world_lights()
        .iter()
        .map(|l| Some(enc.light(l).expect("workload lights encode")))
        .collect();
    let mut surfaces = proof_fast::exact::Surfaces::default();
    for i in 0..w.fragments() {
        surfaces.push(
            &enc.surface(&w.surface(i), i as u64)
                .expect("workload surfaces encode"),
            u64::MAX,
        );
    }
    let layout = proof_fast::exact::Layout::new(profile).expect("the paper profile runs on lanes");
    Box::new(Exact {
        simd,
        lights: proof_fast::exact::Lights::new(
            &layout,
            proof_stream::ProcessorVersion::Normalizing,
            &slots,
        )
        .expect("lights fit lanes"),
        layout,
        out: vec![[0; 3]; surfaces.len()],
        surfaces,
        one: (1u64 << profile.formats.intensity_bits) as f64,
    })
}

/// The float fast path (`proof_fast::float`): f32 lanes, both cores.
pub struct Float {
    simd: proof_fast::Simd,
    lights: proof_fast::float::FloatLights,
    surfaces: proof_fast::float::FloatSurfaces,
    out: Vec<[f32; 3]>,
}

impl Prepared for Float {
    fn run_threads(&mut self, threads: usize) {
        let (l, s, simd) = (&self.lights, &self.surfaces, self.simd);
        proof_fast::pipeline::split(&mut self.out, threads, |start, part| {
            proof_fast::float::shade_at(simd, l, s, start, part)
        });
    }
    fn rgb(&self) -> Vec<[f64; 3]> {
        self.out.iter().map(|c| c.map(f64::from)).collect()
    }
}

/// The float path prepared for `w`, shading at the level `simd`.
pub fn prepare_float(w: &Workload, _: &Profile, simd: proof_fast::Simd) -> Box<dyn Prepared> {
    let lights = proof_fast::float::FloatLights::new(
        &w.world_lights(),
        w.eye,
        proof_stream::Highlight::Printed,
        true,
        None,
    );
    let mut surfaces = proof_fast::float::FloatSurfaces::default();
    for i in 0..w.fragments() {
        surfaces.push(&w.surface(i), u64::MAX);
    }
    Box::new(Float {
        simd,
        lights,
        out: vec![[0.0; 3]; surfaces.len()],
        surfaces,
    })
}
