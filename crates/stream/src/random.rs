//! Seeded random streams for tests and co-simulation: the same seed gives the same stream on
//! every machine (no clock, no external generator), so a failing seed can be replayed.

use crate::command::{
    Command, Header, Highlight, Object, ProcessorVersion, ShadowPolygon, Stream, FORMAT_VERSION,
};
use crate::world::{Encoder, WorldLight, WorldSpot, WorldSurface};
use proof_fixed::Profile;

/// SplitMix64 (Steele, Lea and Flood, 2014): tiny, fast, and every seed gives a full-period
/// sequence of well-mixed values, which is all a test generator needs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rng {
    state: u64,
}

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng { state: seed }
    }

    pub fn next_u64(&mut self) -> u64 {
        // The algorithm is defined modulo 2^64: these wrapping operations are the intent.
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n`, without the bias of a plain `% n`.
    ///
    /// # Panics
    /// If `n` is 0 (the range is empty).
    pub fn below(&mut self, n: u64) -> u64 {
        assert!(n > 0, "Rng::below(0): the range 0..0 is empty");
        // Reject the top partial copy of 0..n so that every residue is equally likely.
        let limit = u64::MAX - u64::MAX % n;
        loop {
            let x = self.next_u64();
            if x < limit {
                return x % n;
            }
        }
    }

    /// Uniform in `[lo, hi)`, from the top 53 bits (an f64's mantissa).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }

    /// `true` with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }

    /// A direction uniform on the unit sphere (rejection from the cube, so no pole bias).
    pub fn unit_vector(&mut self) -> [f64; 3] {
        loop {
            let v = [
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            ];
            let l2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            // Near the origin the direction is all rounding; outside the ball it is biased.
            if l2 > 1e-6 && l2 <= 1.0 {
                let l = l2.sqrt();
                return [v[0] / l, v[1] / l, v[2] / l];
            }
        }
    }

    /// Three values uniform in `[0, 1)`: a colour, a coefficient triple.
    pub fn rgb(&mut self) -> [f64; 3] {
        [
            self.uniform(0.0, 1.0),
            self.uniform(0.0, 1.0),
            self.uniform(0.0, 1.0),
        ]
    }

    /// A point uniform in the cube `[-1, 1)^3`.
    pub fn point(&mut self) -> [f64; 3] {
        [
            self.uniform(-1.0, 1.0),
            self.uniform(-1.0, 1.0),
            self.uniform(-1.0, 1.0),
        ]
    }
}

/// What [`random_stream`] builds.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomConfig {
    pub processor: ProcessorVersion,
    /// Directional lights: slots `1..=directional`.
    pub directional: u16,
    /// Positional lights: the slots after the directional ones (normalizing processor only).
    pub positional: u16,
    pub width: u16,
    pub height: u16,
    /// Each pixel gets `0..=max_objects` objects, uniformly.
    pub max_objects: u16,
    /// Probability that an object is a shadow polygon rather than a surface.
    pub shadow_probability: f64,
    /// Probability, before each pixel but the first, of a *redefine* of a random slot.
    pub reload_probability: f64,
    pub profile: String,
    /// Past the paper: how many of the positional lights (the last ones) are spot lights.
    pub spot: u16,
    /// Past the paper: every positional and spot light has distance attenuation.
    pub attenuated: bool,
    /// Past the paper: a local viewer, its eye point loaded with the ambient light.
    pub local_viewer: bool,
}

impl Default for RandomConfig {
    /// A small scene that exercises every command: two directional and one positional light,
    /// 8 x 8 pixels of up to 4 objects.
    fn default() -> RandomConfig {
        RandomConfig {
            processor: ProcessorVersion::Normalizing,
            directional: 2,
            positional: 1,
            width: 8,
            height: 8,
            max_objects: 4,
            shadow_probability: 0.2,
            reload_probability: 0.05,
            profile: proof_fixed::profile::DEFAULT.to_string(),
            spot: 0,
            attenuated: false,
            local_viewer: false,
        }
    }
}

impl RandomConfig {
    /// The default stream with every addition past the paper: one positional and two spot
    /// lights, all attenuated, and a local viewer.
    pub fn past_the_paper() -> RandomConfig {
        RandomConfig {
            positional: 3,
            spot: 2,
            attenuated: true,
            local_viewer: true,
            ..RandomConfig::default()
        }
    }
}

/// The world light of slot `slot`'s kind: slot 0 ambient, then the directional lights, then
/// the positional ones.
fn random_light(rng: &mut Rng, slot: u16, cfg: &RandomConfig) -> WorldLight {
    if slot == 0 {
        WorldLight::Ambient {
            intensity: rng.rgb(),
        }
    } else if slot <= cfg.directional {
        WorldLight::Directional {
            direction: rng.unit_vector(),
            intensity: rng.rgb(),
        }
    } else {
        let position = rng.point();
        let intensity = rng.rgb();
        // Spots aim near the origin (where the points lie), so that cones cut the surfaces.
        let spot = (slot > cfg.directional + cfg.positional - cfg.spot).then(|| {
            let n = rng.unit_vector();
            WorldSpot {
                direction: [0, 1, 2].map(|k| -position[k] + 0.5 * n[k]),
                exponent: rng.below(65) as f64,
                cutoff: rng.uniform(10.0, 90.0),
            }
        });
        let attenuation = cfg.attenuated.then(|| {
            [
                rng.uniform(0.5, 1.5),
                rng.uniform(0.0, 2.0),
                rng.uniform(0.0, 2.0),
            ]
        });
        WorldLight::Positional {
            position,
            intensity,
            spot,
            attenuation,
        }
    }
}

/// A random one-frame stream, valid for its header; the same `seed` and `cfg` give the same
/// stream. World values are drawn, then encoded with [`Encoder`] (eye `[0, 0, 1]`, extent 1,
/// the printed highlight vector): intensities and coefficients uniform in `[0, 1)`, light
/// positions and surface points in `[-1, 1)^3`, directions uniform on the sphere, normals a
/// direction times a length in `[0.5, 2)` (normalizing) or `[0.5, 1)` (simple), `m` an integer
/// in `1..=128` (less where the profile's exponent is narrower), tags any `u64`.
///
/// # Panics
/// On a configuration no valid stream has: an unknown profile, positional lights for the simple
/// processor, or more than 65535 lights.
pub fn random_stream(seed: u64, cfg: &RandomConfig) -> Stream {
    let profile = Profile::load(&cfg.profile).unwrap_or_else(|e| panic!("RandomConfig: {e}"));
    assert!(
        !(cfg.processor == ProcessorVersion::Simple && (cfg.positional > 0 || cfg.local_viewer)),
        "RandomConfig: positional lights and a local viewer need the normalizing processor (Table 3)"
    );
    assert!(
        cfg.spot <= cfg.positional,
        "RandomConfig: the spot lights are some of the positional lights"
    );
    let light_pairs = cfg
        .directional
        .checked_add(cfg.positional)
        .unwrap_or_else(|| panic!("RandomConfig: more than 65535 lights"));
    let m_max = (1u64 << profile.formats.exponent_bits) - 1;
    let m_hi = m_max.min(128);
    let header = Header {
        version: FORMAT_VERSION,
        profile: profile.name.clone(),
        processor: cfg.processor,
        light_pairs,
    };
    let formats = profile.formats.clone();
    let enc = Encoder::new(
        profile,
        cfg.processor,
        [0.0, 0.0, 1.0],
        1.0,
        // A local viewer takes the half vector (`Encoder::with_viewer`).
        if cfg.local_viewer {
            Highlight::Half
        } else {
            Highlight::Printed
        },
    )
    .unwrap_or_else(|e| panic!("RandomConfig: {e}"));
    let mut rng = Rng::new(seed);
    let enc = if cfg.local_viewer {
        let p = [0; 3].map(|_| rng.uniform(-2.5, 2.5));
        enc.with_viewer(p)
            .unwrap_or_else(|e| panic!("RandomConfig: {e}"))
    } else {
        enc
    };
    // A normal the simple processor uses unnormalized must not light more than 1.0 by much;
    // the normalizing one normalizes whatever length the interpolation gave.
    let normal_max = match cfg.processor {
        ProcessorVersion::Simple => 1.0,
        ProcessorVersion::Normalizing => 2.0,
    };

    let light = |rng: &mut Rng, slot: u16| {
        let world = random_light(rng, slot, cfg);
        enc.light(&world)
            .unwrap_or_else(|e| panic!("random light {world:?} does not encode: {e}"))
    };
    let mut commands = Vec::new();

    // Loading mode: every slot once.
    for slot in 0..=light_pairs {
        commands.push(Command::Define {
            slot,
            light: light(&mut rng, slot),
        });
    }

    // Pixel mode: one frame.
    commands.push(Command::NewFrame);
    let mut first = true;
    for _ in 0..cfg.height {
        commands.push(Command::NewScanline);
        for _ in 0..cfg.width {
            if !first && rng.chance(cfg.reload_probability) {
                let slot = rng.below(light_pairs as u64 + 1) as u16;
                commands.push(Command::Redefine {
                    slot,
                    light: light(&mut rng, slot),
                });
            }
            first = false;
            commands.push(Command::NewPixel);
            for _ in 0..rng.below(cfg.max_objects as u64 + 1) {
                let object =
                    if light_pairs > 0 && rng.chance(cfg.shadow_probability) {
                        Object::Shadow(ShadowPolygon {
                            light: 1 + rng.below(light_pairs as u64) as u16,
                            opens: rng.chance(0.5),
                            tag: rng.next_u64(),
                        })
                    } else {
                        let d = rng.unit_vector();
                        let len = rng.uniform(0.5, normal_max);
                        let s = WorldSurface {
                            normal: [d[0] * len, d[1] * len, d[2] * len],
                            point: rng.point(),
                            ka: rng.rgb(),
                            kd: rng.rgb(),
                            ks: rng.rgb(),
                            m: (1 + rng.below(m_hi)) as f64,
                        };
                        let tag = rng.next_u64();
                        Object::Surface(enc.surface(&s, tag).unwrap_or_else(|e| {
                            panic!("random surface {s:?} does not encode: {e}")
                        }))
                    };
                commands.push(Command::Object(object));
            }
        }
    }
    let stream = Stream { header, commands };
    stream.debug_check(&formats);
    stream
}
