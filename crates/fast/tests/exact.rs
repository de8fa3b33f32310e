//! The exact fast path against the golden model, bit for bit: random streams of the stream
//! crate's generator (encoded from world values, with shadows and reloads), and streams of raw
//! values drawn over the formats' whole ranges, for both processor versions and every profile.

use proof_fast::FastPipeline;
use proof_fixed::{Coefficient, LightIntensity, Profile, VecComp, Vector};
use proof_shading::Pipeline;
use proof_stream::random::{random_stream, RandomConfig, Rng};
use proof_stream::{
    Command, Header, Highlight, LightData, Material, Object, ProcessorVersion, ShadowPolygon,
    Stream, Surface, FORMAT_VERSION,
};

fn check(stream: &Stream, profile: &Profile, what: &str) {
    let (golden, _) = Pipeline::run(stream, profile);
    for threads in [1, 2] {
        let fast = FastPipeline::new(profile).with_threads(threads).run(stream);
        assert_eq!(golden.len(), fast.len(), "{what}: number of outputs");
        if let Some(i) = (0..golden.len()).find(|&i| golden[i] != fast[i]) {
            panic!(
                "{what} ({threads} threads): object {i} differs: golden {:?}, fast {:?}",
                golden[i], fast[i]
            );
        }
    }
}

#[test]
fn random_encoded_streams_match_the_golden_model() {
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
                let s = random_stream(seed, &cfg);
                check(
                    &s,
                    &Profile::load(profile).unwrap(),
                    &format!("{profile} {} seed {seed}", processor.name()),
                );
            }
        }
    }
}

/// A raw value uniformly in `lo..=hi`.
fn raw(rng: &mut Rng, lo: i64, hi: i64) -> i64 {
    lo + rng.below((hi - lo + 1) as u64) as i64
}

fn raw_vector(rng: &mut Rng, p: &Profile, scale: f64) -> Vector {
    let (lo, hi) = VecComp::bounds(&p.formats);
    let (lo, hi) = ((lo as f64 * scale) as i64, (hi as f64 * scale) as i64);
    Vector::from_raw([0, 1, 2].map(|_| raw(rng, lo, hi) as i32))
}

/// Streams of raw values over the whole of each format: normals of any length in range, points
/// anywhere, coefficients and intensities in [0, 1.0], every exponent, loaded vectors of any
/// length (long ones send the simple version to the golden model: still equal outputs).
fn raw_stream(seed: u64, p: &Profile, processor: ProcessorVersion, long_lights: bool) -> Stream {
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
    let light = |rng: &mut Rng, slot: u16| -> LightData {
        if slot == 0 {
            LightData::Ambient { intensity: li(rng) }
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
                        material: Material {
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

#[test]
fn raw_streams_over_the_whole_formats_match_the_golden_model() {
    for profile in ["paper", "narrow"] {
        let p = Profile::load(profile).unwrap();
        for processor in [ProcessorVersion::Simple, ProcessorVersion::Normalizing] {
            for (seed, long) in [(11u64, false), (12, false), (13, true)] {
                let s = raw_stream(seed, &p, processor, long);
                check(
                    &s,
                    &p,
                    &format!("raw {profile} {} seed {seed}", processor.name()),
                );
            }
        }
    }
}

#[test]
fn the_paper_profile_runs_on_the_lanes() {
    assert!(FastPipeline::new(&Profile::load("paper").unwrap()).is_fast());
    assert!(FastPipeline::new(&Profile::load("narrow").unwrap()).is_fast());
    // 24-bit vectors do not fit 32-bit lanes: the golden model serves that profile.
    assert!(!FastPipeline::new(&Profile::load("wide").unwrap()).is_fast());
}

#[test]
fn portable_and_avx512_lanes_agree() {
    // The same batch through the 16-lane kernel (where the CPU has it) and one lane at a time.
    use proof_fast::exact::{shade, shade_portable, Layout, Lights, Surfaces};
    let p = Profile::load("paper").unwrap();
    for processor in [ProcessorVersion::Simple, ProcessorVersion::Normalizing] {
        let s = raw_stream(21, &p, processor, false);
        let mut slots = vec![None; s.header.light_pairs as usize + 1];
        let mut batch = Surfaces::default();
        for c in &s.commands {
            match *c {
                Command::Define { slot, light } => slots[slot as usize] = Some(light),
                Command::Object(Object::Surface(x)) => batch.push(&x, 0x5555_5555_5555_5555),
                _ => {}
            }
        }
        let lay = Layout::new(&p).unwrap();
        let lights = Lights::new(processor, &slots).unwrap();
        let (mut a, mut b) = (vec![[0; 3]; batch.len()], vec![[0; 3]; batch.len()]);
        shade(&lay, &lights, &batch, 0, &mut a);
        shade_portable(&lay, &lights, &batch, 0, &mut b);
        assert!(batch.len() > 64);
        assert_eq!(a, b, "{}", processor.name());
    }
}
