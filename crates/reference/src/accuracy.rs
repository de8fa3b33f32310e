//! Measuring the error of the golden model against the f64 reference on seeded random inputs.
//!
//! Each batch loads a fresh random set of lights (with *redefine*, as a host would between
//! frames) and shades random surfaces with them. The error of a channel is
//! `|exact - clamp(float, 0, 1)|`: the hardware saturates at full scale, the reference does not,
//! and clamping is 1-Lipschitz, so this is the error the fixed-point datapath adds.

use crate::Model;
use proof_fixed::Profile;
use proof_shading::Pipeline;
use proof_stream::random::Rng;
use proof_stream::{
    Command, Encoder, Header, Highlight, Object, ProcessorVersion, WorldLight, WorldSurface,
    FORMAT_VERSION,
};

/// What to sample.
#[derive(Debug, Clone)]
pub struct Config {
    pub profile: Profile,
    pub processor: ProcessorVersion,
    pub highlight: Highlight,
    /// `R`, `P`.
    pub directional: usize,
    pub positional: usize,
    /// Past the paper: how many of the positional lights are spot lights, whether they are
    /// attenuated, and a local viewer (docs/accuracy.md).
    pub spot: usize,
    pub attenuated: bool,
    pub local_viewer: bool,
    /// The highlight exponent is drawn uniformly from this inclusive range.
    pub m: (u32, u32),
    pub samples: usize,
    pub seed: u64,
    /// Surfaces per set of lights.
    pub batch: usize,
}

/// One shaded surface: its inputs, the golden model's output and the reference's.
#[derive(Debug, Clone)]
pub struct Sample {
    /// The set of lights in force (shared by the batch's samples: one copy per batch).
    pub lights: std::sync::Arc<Vec<WorldLight>>,
    pub surface: WorldSurface,
    /// `exact_raw / 2^intensity_bits`.
    pub exact: [f64; 3],
    pub exact_raw: [u32; 3],
    /// Unclamped reference.
    pub float: [f64; 3],
}

impl Sample {
    /// Largest channel error in units of full scale.
    pub fn error(&self) -> f64 {
        (0..3)
            .map(|c| (self.exact[c] - self.float[c].clamp(0.0, 1.0)).abs())
            .fold(0.0, f64::max)
    }
}

/// Random lights: one ambient, then `R` directional and `P` positional ones. Intensities are
/// scaled by the number of lights so that sums stay mostly below saturation.
pub fn random_lights(rng: &mut Rng, r: usize, p: usize) -> Vec<WorldLight> {
    random_lights_past(rng, r, p, 0, false)
}

/// As [`random_lights`], the last `spot` positional lights spot lights aimed near the origin
/// (exponent 0..=64, cutoff 10°..90°), and with `attenuated` every positional light with
/// `k_c` in `[1, 1.5]`, `k_l` and `k_q` in `[0, 1]` (so `q >= 1`: the factor is not capped).
pub fn random_lights_past(
    rng: &mut Rng,
    r: usize,
    p: usize,
    spot: usize,
    attenuated: bool,
) -> Vec<WorldLight> {
    let scale = 1.0 / (1 + r + p) as f64;
    let dim = |rng: &mut Rng| rng.rgb().map(|x| x * scale.sqrt());
    let mut lights = vec![WorldLight::Ambient {
        intensity: dim(rng),
    }];
    for _ in 0..r {
        lights.push(WorldLight::Directional {
            direction: rng.unit_vector(),
            intensity: dim(rng),
        });
    }
    for i in 0..p {
        let mut light = WorldLight::point(rng.point(), dim(rng));
        if let WorldLight::Positional {
            position,
            spot: cone,
            attenuation,
            ..
        } = &mut light
        {
            if i >= p - spot.min(p) {
                let n = rng.unit_vector();
                *cone = Some(proof_stream::WorldSpot {
                    direction: [0, 1, 2].map(|k| -position[k] + 0.5 * n[k]),
                    exponent: rng.below(65) as f64,
                    cutoff: rng.uniform(10.0, 90.0),
                });
            }
            if attenuated {
                *attenuation = Some([
                    rng.uniform(1.0, 1.5),
                    rng.uniform(0.0, 1.0),
                    rng.uniform(0.0, 1.0),
                ]);
            }
        }
        lights.push(light);
    }
    lights
}

/// A random surface sample. Normal lengths: `[0.5, 2]` for the normalizing version (what the
/// benchmark workload uses), `[0.5, 1]` without normalization (linear interpolation of unit
/// vertex normals never lengthens them).
pub fn random_surface(rng: &mut Rng, processor: ProcessorVersion, m: (u32, u32)) -> WorldSurface {
    let len = match processor {
        ProcessorVersion::Normalizing => rng.uniform(0.5, 2.0),
        ProcessorVersion::Simple => rng.uniform(0.5, 1.0),
    };
    let n = rng.unit_vector();
    WorldSurface {
        normal: n.map(|c| c * len),
        point: rng.point(),
        ka: rng.rgb(),
        kd: rng.rgb(),
        ks: rng.rgb(),
        m: (m.0 as u64 + rng.below((m.1 - m.0 + 1) as u64)) as f64,
    }
}

/// Shade `cfg.samples` random surfaces through the golden pipeline and the reference.
pub fn sample(cfg: &Config) -> Vec<Sample> {
    let eye = [0.0, 0.0, 1.0];
    // A local viewer's eye point: off the axis, outside the unit cube of the points.
    let viewer = cfg.local_viewer.then_some([0.6, 1.2, 2.5]);
    let encoder = Encoder::new(cfg.profile.clone(), cfg.processor, eye, 1.0, cfg.highlight)
        .expect("valid encoder");
    let encoder = match viewer {
        Some(v) => encoder
            .with_viewer(v)
            .expect("a local viewer with the half vector"),
        None => encoder,
    };
    let header = Header {
        version: FORMAT_VERSION,
        profile: cfg.profile.name.clone(),
        processor: cfg.processor,
        light_pairs: (cfg.directional + cfg.positional) as u16,
    };
    let model = Model {
        eye,
        highlight: cfg.highlight,
        normalize: cfg.processor == ProcessorVersion::Normalizing,
        viewer,
    };
    let mut pipeline = Pipeline::new(&header, &cfg.profile);
    let mut rng = Rng::new(cfg.seed);
    let one = (1u64 << cfg.profile.formats.intensity_bits) as f64;
    let mut out = Vec::with_capacity(cfg.samples);
    let mut lights = std::sync::Arc::new(Vec::new());
    let mut lit = Vec::new();
    for i in 0..cfg.samples {
        if i % cfg.batch.max(1) == 0 {
            // A new set of lights, loaded with define the first time and redefine after.
            lights = std::sync::Arc::new(random_lights_past(
                &mut rng,
                cfg.directional,
                cfg.positional,
                cfg.spot,
                cfg.attenuated,
            ));
            lit = vec![true; lights.len()];
            for (slot, l) in lights.iter().enumerate() {
                let light = encoder.light(l).expect("random lights are in range");
                let slot = slot as u16;
                pipeline.command(&if i == 0 {
                    Command::Define { slot, light }
                } else {
                    Command::Redefine { slot, light }
                });
            }
            pipeline.command(&Command::NewFrame);
            pipeline.command(&Command::NewScanline);
        }
        let surface = random_surface(&mut rng, cfg.processor, cfg.m);
        let s = encoder
            .surface(&surface, i as u64)
            .expect("random surfaces are in range");
        pipeline.command(&Command::NewPixel);
        let shaded = pipeline
            .command(&Command::Object(Object::Surface(s)))
            .expect("a surface is shaded");
        let exact_raw = shaded.intensity.map(|v| v.0);
        out.push(Sample {
            float: model.shade(&surface, &lights, &lit),
            exact: exact_raw.map(|v| v as f64 / one),
            exact_raw,
            surface,
            lights: lights.clone(),
        });
    }
    out
}

/// The distribution of per-channel errors, in LSB of the intensity bus.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distribution {
    pub channels: usize,
    pub max: f64,
    pub p999: f64,
    pub p99: f64,
    pub mean: f64,
}

pub fn distribution(samples: &[Sample], profile: &Profile) -> Distribution {
    let one = (1u64 << profile.formats.intensity_bits) as f64;
    let mut e: Vec<f64> = samples
        .iter()
        .flat_map(|s| (0..3).map(move |c| (s.exact[c] - s.float[c].clamp(0.0, 1.0)).abs() * one))
        .collect();
    e.sort_by(f64::total_cmp);
    let q = |p: f64| e[((e.len() as f64 * p) as usize).min(e.len() - 1)];
    Distribution {
        channels: e.len(),
        max: *e.last().unwrap_or(&0.0),
        p999: q(0.999),
        p99: q(0.99),
        mean: e.iter().sum::<f64>() / e.len().max(1) as f64,
    }
}
