//! Streams shared by the exact tests: the stream crate's random generator (encoded from world
//! values, with shadows and reloads) and raw values drawn over the formats' whole ranges.

#![allow(dead_code)] // each test binary uses its own part

use proof_fast::float::{FloatLights, FloatSurfaces};
use proof_fixed::{
    AttenuationCoefficient, Coefficient, Dot, LightIntensity, Profile, VecComp, Vector,
};
use proof_reference::accuracy::{random_lights, random_surface};
use proof_reference::Model;
use proof_stream::random::{random_stream, RandomConfig, Rng};
use proof_stream::{
    Command, Header, Highlight, LightData, MaterialData, Object, ProcessorVersion, ShadowPolygon,
    Spot, Stream, Surface, WorldLight, WorldSpot, WorldSurface, FORMAT_VERSION,
};

/// The random encoded streams: every profile on the lanes or not, both versions, three seeds.
pub fn random_encoded_streams() -> Vec<(String, Stream, Profile)> {
    let mut out = Vec::new();
    for profile in ["paper", "narrow", "wide"] {
        for (processor, positional) in [
            (ProcessorVersion::Simple, 0),
            (ProcessorVersion::Normalizing, 3),
        ] {
            for seed in [1u64, 2, 3] {
                let cfg = RandomConfig {
                    processor,
                    directional: 3,
                    positional,
                    width: 48,
                    height: 40,
                    max_objects: 4,
                    profile: profile.into(),
                    ..RandomConfig::default()
                };
                out.push((
                    format!("{profile} {} seed {seed}", processor.name()),
                    random_stream(seed, &cfg),
                    Profile::load(profile).unwrap(),
                ));
            }
        }
        // Past the paper: one positional and two spot lights, all attenuated, a local viewer.
        for seed in [4u64, 5, 6] {
            let cfg = RandomConfig {
                directional: 2,
                width: 48,
                height: 40,
                max_objects: 4,
                profile: profile.into(),
                ..RandomConfig::past_the_paper()
            };
            out.push((
                format!("{profile} past the paper seed {seed}"),
                random_stream(seed, &cfg),
                Profile::load(profile).unwrap(),
            ));
        }
    }
    out
}

/// The raw streams: the lane profiles, both versions, short and long loaded vectors.
pub fn raw_streams() -> Vec<(String, Stream, Profile)> {
    let mut out = Vec::new();
    for profile in ["paper", "narrow"] {
        let p = Profile::load(profile).unwrap();
        for processor in [ProcessorVersion::Simple, ProcessorVersion::Normalizing] {
            for (seed, long) in [(11u64, false), (12, false), (13, true)] {
                out.push((
                    format!("raw {profile} {} seed {seed}", processor.name()),
                    raw_stream(seed, &p, processor, long, false),
                    p.clone(),
                ));
            }
        }
        for (seed, long) in [(21u64, false), (22, false), (23, true)] {
            out.push((
                format!("raw {profile} past the paper seed {seed}"),
                raw_stream(seed, &p, ProcessorVersion::Normalizing, long, true),
                p.clone(),
            ));
        }
    }
    out
}

/// The random and raw streams of the lane profiles with every surface's exponent set to one
/// value per stream (a material's objects share theirs): whole vectors then share an exponent,
/// and the kernel reads their powers from the exponent's table (`exact::PowTable`).
pub fn uniform_exponent_streams() -> Vec<(String, Stream, Profile)> {
    let exponents = [0u16, 1, 2, 5, 32, 77, 1000, 1023];
    random_encoded_streams()
        .into_iter()
        .chain(raw_streams())
        .filter(|(_, _, p)| p.name != "wide")
        .enumerate()
        .map(|(i, (what, mut s, p))| {
            let m = exponents[i % exponents.len()] % (1 << p.formats.exponent_bits);
            for c in &mut s.commands {
                if let Command::Object(Object::Surface(surface)) = c {
                    surface.material.m = m;
                }
            }
            (format!("{what}, every m = {m}"), s, p)
        })
        .collect()
}

/// A raw value uniformly in `lo..=hi`.
pub fn raw(rng: &mut Rng, lo: i64, hi: i64) -> i64 {
    lo + rng.below((hi - lo + 1) as u64) as i64
}

pub fn raw_vector(rng: &mut Rng, p: &Profile, scale: f64) -> Vector {
    let (lo, hi) = VecComp::bounds(&p.formats);
    let (lo, hi) = ((lo as f64 * scale) as i64, (hi as f64 * scale) as i64);
    Vector::from_raw([0, 1, 2].map(|_| raw(rng, lo, hi) as i32))
}

/// Streams of raw values over the whole of each format: normals of any length in range, points
/// anywhere, coefficients and intensities in [0, 1.0], every exponent, loaded vectors of any
/// length (long ones send the simple version to the golden model: still equal outputs).
/// With `past` (the normalizing version), past the paper's light model too: a local viewer's
/// eye point anywhere, spot cones of any direction `D` (not only unit ones), exponent and
/// cutoff (0 and 1.0 among them), and attenuation coefficients either near 1.0 or over the
/// whole format (where `q` saturates), each positional light with either, both or neither.
pub fn raw_stream(
    seed: u64,
    p: &Profile,
    processor: ProcessorVersion,
    long_lights: bool,
    past: bool,
) -> Stream {
    let mut rng = Rng::new(seed);
    let f = &p.formats;
    let pairs = 4u16;
    let li = |rng: &mut Rng| {
        [0, 1, 2].map(|_| LightIntensity(raw(rng, 0, 1 << f.light_intensity_bits) as u16))
    };
    let co =
        |rng: &mut Rng| [0, 1, 2].map(|_| Coefficient(raw(rng, 0, 1 << f.coefficient_bits) as u16));
    let dir_scale = if long_lights { 1.0 } else { 0.3 };
    // With long lights, points and light positions over the whole vector range too: `P_p - P`
    // and `E + P_p - P` then saturate in the vector adder.
    let pos_scale = if long_lights { 1.0 } else { 0.25 };
    let one_d = 1i64 << f.dot_bits;
    let spot = |rng: &mut Rng| -> Option<Spot> {
        if !past || rng.chance(0.3) {
            return None;
        }
        let exponent_max = (1i64 << f.exponent_bits) - 1;
        let scale = if rng.chance(0.5) { 0.3 } else { 1.0 };
        Some(Spot {
            direction: raw_vector(rng, p, scale),
            exponent: match rng.below(3) {
                0 => raw(rng, 0, 3),
                1 => raw(rng, 0, 64),
                _ => raw(rng, 0, exponent_max),
            } as u16,
            cutoff: Dot(match rng.below(4) {
                0 => [0, one_d][rng.below(2) as usize],
                1 => raw(rng, 0, one_d),
                _ => raw(rng, 0, one_d / 2),
            } as u32),
        })
    };
    let attenuation = |rng: &mut Rng| -> Option<[AttenuationCoefficient; 3]> {
        if !past || rng.chance(0.3) {
            return None;
        }
        let one_a = 1i64 << f.attenuation_frac_bits;
        let max = AttenuationCoefficient::max_raw(f) as i64;
        let near = rng.chance(0.6);
        Some([0, 1, 2].map(|i| {
            AttenuationCoefficient(if near {
                raw(rng, if i == 0 { one_a / 2 } else { 0 }, 2 * one_a)
            } else {
                raw(rng, 0, max)
            } as u32)
        }))
    };
    let light = |rng: &mut Rng, slot: u16| -> LightData {
        if slot == 0 {
            LightData::Ambient {
                intensity: li(rng),
                viewer: (past && rng.chance(0.8)).then(|| raw_vector(rng, p, 1.0)),
            }
        } else if processor == ProcessorVersion::Normalizing && slot.is_multiple_of(2) {
            LightData::Positional {
                intensity: li(rng),
                position: raw_vector(rng, p, pos_scale),
                eye: raw_vector(rng, p, pos_scale),
                highlight: if rng.chance(0.5) {
                    Highlight::Printed
                } else {
                    Highlight::Half
                },
                spot: spot(rng),
                attenuation: attenuation(rng),
            }
        } else {
            LightData::Directional {
                intensity: li(rng),
                direction: raw_vector(rng, p, dir_scale),
                highlight: raw_vector(rng, p, dir_scale),
            }
        }
    };
    let mut commands: Vec<Command> = (0..=pairs)
        .map(|slot| Command::Define {
            slot,
            light: light(&mut rng, slot),
        })
        .collect();
    commands.push(Command::NewFrame);
    for _ in 0..24 {
        commands.push(Command::NewScanline);
        for _ in 0..40 {
            commands.push(Command::NewPixel);
            for _ in 0..rng.below(4) {
                if rng.chance(0.2) {
                    let light = 1 + rng.below(pairs as u64) as u16;
                    commands.push(Command::Object(Object::Shadow(ShadowPolygon {
                        light,
                        opens: rng.chance(0.6),
                        tag: 0,
                    })));
                } else {
                    commands.push(Command::Object(Object::Surface(Surface {
                        normal: raw_vector(&mut rng, p, 1.0),
                        point: raw_vector(&mut rng, p, pos_scale),
                        material: MaterialData {
                            ka: co(&mut rng),
                            kd: co(&mut rng),
                            ks: co(&mut rng),
                            m: raw(&mut rng, 0, (1 << f.exponent_bits) - 1) as u16,
                        },
                        tag: rng.next_u64(),
                    })));
                }
            }
            if rng.chance(0.01) {
                let slot = rng.below(pairs as u64 + 1) as u16;
                commands.push(Command::Redefine {
                    slot,
                    light: light(&mut rng, slot),
                });
            }
        }
    }
    Stream {
        header: Header {
            version: FORMAT_VERSION,
            profile: p.name.clone(),
            processor,
            light_pairs: pairs,
        },
        commands,
    }
}

/// One case of the float tests: lights, the f64 model, their f32 form, and seeded samples
/// with their lit masks.
pub struct FloatCase {
    pub processor: ProcessorVersion,
    pub highlight: Highlight,
    pub lights: Vec<WorldLight>,
    pub model: Model,
    pub float_lights: FloatLights,
    pub surfaces: FloatSurfaces,
    pub world: Vec<(WorldSurface, u64)>,
}

impl FloatCase {
    /// The reference's RGB of sample `i` (light `l` of the list, `l >= 1`, reaches it where
    /// bit `l - 1` of its mask is set).
    pub fn want(&self, i: usize) -> [f64; 3] {
        let (w, lit) = &self.world[i];
        let reaches: Vec<bool> = (0..self.lights.len())
            .map(|l| l == 0 || (lit >> (l - 1)) & 1 == 1)
            .collect();
        self.model.shade(w, &self.lights, &reaches)
    }

    /// Whether sample `i` lies within `margin` of a spot cone's edge (`−L·D` against `cos c`,
    /// in f64 as the reference computes it): there the factor jumps from 0 to `(cos c)^s`, and
    /// f32 and f64 may fall on either side.
    pub fn near_cone_edge(&self, i: usize, margin: f64) -> bool {
        let p = self.world[i].0.point;
        self.lights.iter().any(|l| match *l {
            WorldLight::Positional {
                position,
                spot: Some(sp),
                ..
            } if sp.cutoff != 180.0 => {
                let v = [0, 1, 2].map(|k| position[k] - p[k]);
                let lv = proof_reference::normalize(v);
                let d = proof_reference::normalize(sp.direction);
                let c = -(lv[0] * d[0] + lv[1] * d[1] + lv[2] * d[2]);
                (c - sp.cutoff.to_radians().cos()).abs() < margin
            }
            _ => false,
        })
    }
}

/// Past the paper: the positional lights of `lights` made spot lights (every other one, aimed
/// near the origin where the samples lie; cutoffs in [10°, 90°], one in five 180°: no cone;
/// exponents 0 to 64) and attenuated (`k_c` in [0.2, 1.5]: below 1 the factor is capped at 1).
fn past_the_paper(rng: &mut Rng, lights: &mut [WorldLight]) {
    for (k, l) in lights.iter_mut().enumerate() {
        if let WorldLight::Positional {
            position,
            spot,
            attenuation,
            ..
        } = l
        {
            if k % 2 == 0 {
                let n = rng.unit_vector();
                *spot = Some(WorldSpot {
                    direction: [0, 1, 2].map(|c| -position[c] + 0.5 * n[c]),
                    exponent: rng.below(65) as f64,
                    cutoff: if rng.chance(0.2) {
                        180.0
                    } else {
                        rng.uniform(10.0, 90.0)
                    },
                });
            }
            if rng.chance(0.8) {
                *attenuation = Some([
                    rng.uniform(0.2, 1.5),
                    rng.uniform(0.0, 2.0),
                    rng.uniform(0.0, 2.0),
                ]);
            }
        }
    }
}

/// Both versions, both highlight vectors: 1003 samples each (whole vectors at every width
/// and a tail; light 2 shadowed in every 7th), `m` in `0..=128`, seed 7. The last three cases
/// go past the paper: spot lights, attenuation and a local viewer (`past_the_paper`).
pub fn float_cases() -> Vec<FloatCase> {
    let mut rng = Rng::new(7);
    let mut out = Vec::new();
    // Exponents drawn per sample (vectors of mixed `m`: the per-lane powering), and one shared
    // by every sample (whole vectors of one `m`: the kernel's scalar-controlled powering).
    for (case, past) in [
        (ProcessorVersion::Simple, Highlight::Printed, 0, (0, 128)),
        (
            ProcessorVersion::Normalizing,
            Highlight::Printed,
            5,
            (0, 128),
        ),
        (ProcessorVersion::Normalizing, Highlight::Half, 5, (0, 128)),
        (
            ProcessorVersion::Normalizing,
            Highlight::Printed,
            5,
            (37, 37),
        ),
        (ProcessorVersion::Simple, Highlight::Printed, 0, (32, 32)),
    ]
    .into_iter()
    .map(|c| (c, false))
    .chain(
        [
            (
                ProcessorVersion::Normalizing,
                Highlight::Printed,
                6,
                (0, 128),
            ),
            (ProcessorVersion::Normalizing, Highlight::Half, 6, (0, 128)),
            (
                ProcessorVersion::Normalizing,
                Highlight::Printed,
                6,
                (20, 20),
            ),
        ]
        .map(|c| (c, true)),
    ) {
        let (processor, highlight, positional, m) = case;
        let mut lights = random_lights(&mut rng, if past { 3 } else { 5 }, positional);
        let eye = [0.0, 0.0, 1.0];
        let viewer = past.then(|| [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 2.5]);
        if past {
            past_the_paper(&mut rng, &mut lights);
        }
        let normalize = processor == ProcessorVersion::Normalizing;
        let model = Model {
            eye,
            highlight,
            normalize,
            viewer,
        };
        let float_lights = FloatLights::new(&lights, eye, highlight, normalize, viewer);
        let mut surfaces = FloatSurfaces::default();
        let mut world = Vec::new();
        for i in 0..1003 {
            let w = random_surface(&mut rng, processor, m);
            // Light pair 1 shadowed at every 7th sample of the even blocks of 16 (vectors
            // with a lane in shadow), none in the odd blocks (vectors lit by every pair).
            let lit = if i % 7 == 0 && (i / 16) % 2 == 0 {
                !(1u64 << 1)
            } else {
                u64::MAX
            };
            surfaces.push(&w, lit);
            world.push((w, lit));
        }
        out.push(FloatCase {
            processor,
            highlight,
            lights,
            model,
            float_lights,
            surfaces,
            world,
        });
    }
    out
}
