//! The bulk encoding of `proof_fast::encode` against the stream's own encoder
//! (`Encoder::surface_with`): the same integers for every surface it accepts, and a refusal
//! at the first surface it refuses.

use proof_fast::encode::WorldSurfaces;
use proof_fast::exact::Surfaces;
use proof_fixed::Profile;
use proof_stream::{Encoder, Highlight, ProcessorVersion};

/// xorshift64: a fixed sequence of raw words.
fn next(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

fn encoder(profile: &str, extent: f64) -> Encoder {
    Encoder::new(
        Profile::load(profile).unwrap(),
        ProcessorVersion::Normalizing,
        [0.0, 0.0, 1.0],
        extent,
        Highlight::Printed,
    )
    .unwrap()
}

/// A component near where the encoding is delicate: exact halves of the scale's steps, the
/// ends of the range and of the cube, and ordinary values.
fn component(state: &mut u64, scale: f64, extent: f64) -> f64 {
    let r = next(state);
    let u = (r >> 11) as f64 / (1u64 << 53) as f64; // [0, 1)
    let sign = if r & 1 == 0 { 1.0 } else { -1.0 };
    match (r >> 1) % 8 {
        // A half step of the point's scale in the cube: (k + 1/2) / scale · extent.
        0 => sign * ((u * scale).floor() + 0.5) / scale * extent,
        // A half step of a normal's scale.
        1 => sign * ((u * 2.0 * scale).floor() + 0.5) / scale,
        2 => sign * extent * (1.0 - u * 1e-9),
        3 => sign * extent,
        4 => sign * (2.0 - u * 1e-9), // near the vector range's end (Q2.13: 4 - 2^-13)
        _ => sign * u * extent,
    }
}

fn check(profile: &str, extent: f64, seed: u64, n: usize) {
    let enc = encoder(profile, extent);
    let scale = (1u64 << enc.profile.formats.vector_frac_bits) as f64;
    let material = enc.material([0.2; 3], [0.5; 3], [0.7; 3], 17.0).unwrap();
    let mut state = seed;
    let mut world = WorldSurfaces::default();
    for i in 0..n {
        let n = [0; 3].map(|_| component(&mut state, scale, 1.0) * 2.0);
        let p = [0; 3].map(|_| component(&mut state, scale, extent));
        world.push(n, p, material, i as u64);
    }
    for simd in proof_fast::Simd::available() {
        check_at(simd, &enc, &world, profile, extent, n);
    }
}

/// `check`'s encoding at one SIMD level.
fn check_at(
    simd: proof_fast::Simd,
    enc: &Encoder,
    world: &WorldSurfaces,
    profile: &str,
    extent: f64,
    n: usize,
) {
    let material = world.material[0];
    let mut lanes = Surfaces::default();
    let got = world.encode_into_at(simd, enc, &mut lanes);
    let profile = format!("{profile} ({})", simd.level());
    let first_refused = (0..n).find(|&i| {
        let n = [0, 1, 2].map(|c| world.normal[c][i]);
        let p = [0, 1, 2].map(|c| world.point[c][i]);
        enc.surface_with(n, p, material, 0).is_err()
    });
    assert_eq!(got.err(), first_refused, "{profile} extent {extent}");
    // Every surface before the first refused one is encoded as the encoder encodes it.
    for i in 0..first_refused.unwrap_or(n) {
        let n = [0, 1, 2].map(|c| world.normal[c][i]);
        let p = [0, 1, 2].map(|c| world.point[c][i]);
        let s = enc.surface_with(n, p, material, 0).unwrap();
        let (rn, rp) = (s.normal.raw(), s.point.raw());
        for c in 0..3 {
            assert_eq!(lanes.normal[c][i], rn[c], "{profile} surface {i} N {n:?}");
            assert_eq!(lanes.point[c][i], rp[c], "{profile} surface {i} P {p:?}");
        }
    }
    if first_refused.is_none() {
        assert_eq!(lanes.len(), n);
        assert_eq!(lanes.m[n - 1], 17);
        assert_eq!(lanes.lit[0][n - 1], (n - 1) as i32);
    }
}

#[test]
fn bulk_encoding_is_the_encoders() {
    for (profile, extent) in [
        ("paper", 1.0),
        ("paper", 3.7),
        ("narrow", 1.0),
        ("wide", 123.25),
    ] {
        // Accepted everywhere: normals within ±2, points within the cube (clamped inputs).
        for seed in 1..=20u64 {
            check(
                profile,
                extent,
                seed * 0x9e37_79b9_7f4a_7c15,
                1000 + seed as usize,
            );
        }
    }
}

#[test]
fn bulk_encoding_refuses_where_the_encoder_refuses() {
    let enc = encoder("paper", 2.0);
    let material = enc.material([0.2; 3], [0.5; 3], [0.7; 3], 17.0).unwrap();
    let bad: [([f64; 3], [f64; 3]); 5] = [
        ([f64::NAN, 0.0, 0.0], [0.0; 3]),
        ([0.0, f64::INFINITY, 0.0], [0.0; 3]),
        ([0.0, 0.0, 4.0], [0.0; 3]), // beyond the vector range (Q2.13)
        ([0.0; 3], [0.0, 2.5, 0.0]), // outside the cube
        ([0.0; 3], [0.0, 0.0, f64::NAN]),
    ];
    for (k, (bn, bp)) in bad.iter().enumerate() {
        for at in [0usize, 5, 16, 37] {
            let mut world = WorldSurfaces::default();
            for i in 0..40 {
                let (n, p) = if i == at {
                    (*bn, *bp)
                } else {
                    ([0.1, -0.2, 0.9], [0.5, -1.9, 2.0])
                };
                world.push(n, p, material, 0);
            }
            assert!(enc.surface_with(*bn, *bp, material, 0).is_err(), "case {k}");
            for simd in proof_fast::Simd::available() {
                assert_eq!(
                    world.encode_into_at(simd, &enc, &mut Surfaces::default()),
                    Err(at),
                    "case {k} at {at} ({})",
                    simd.level()
                );
            }
        }
    }
}
