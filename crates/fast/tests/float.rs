//! The float fast path against the f64 reference, on seeded random inputs.
//!
//! Threshold: 2^-13 of full scale per channel, half an LSB of the `paper` bus. f32 carries
//! 24 bits: each dot product and normalization is good to a few 2^-24; the power `d^m`
//! multiplies a relative error by `m` (at most 128 here: about 2^-17); a sum of at most 11
//! terms of at most 1 each keeps it below 2^-13 with margin.
//!
//! Past the paper (the last cases of `common::float_cases`), the same bound: the spot factor
//! `(−L·D)^s` (`s <= 64`) multiplies the few-2^-24 relative error of `−L·D` by `s` (about
//! 2^-16), the attenuation `1/q` and `d = sqrt(v·v)` add a few 2^-24, and a factor in `[0, 1]`
//! scales a term's error down, never up; the local viewer's `E` is one more normalization.
//! Samples within [`EDGE`] of a cone's edge are left out: there the spot factor jumps from
//! `(cos c)^s` to 0, and `−L·D` in f32 (off by under 2^-20) may fall on the other side.

/// Left out: samples whose `−L·D` is this close to a spot's `cos c` (16 times f32's error).
pub const EDGE: f64 = 1.0 / 65536.0;

mod common;

use proof_fast::float::{shade, FloatLights, FloatSurfaces};
use proof_reference::accuracy::{random_lights, random_surface};
use proof_reference::Model;
use proof_stream::random::Rng;
use proof_stream::{Highlight, ProcessorVersion};

#[test]
fn float_path_matches_the_f64_reference() {
    // At the active level (tests/levels.rs runs every level on the same cases).
    for case in common::float_cases() {
        let s = &case.surfaces;
        let mut out = vec![[0.0f32; 3]; s.len()];
        shade(&case.float_lights, s, 0, &mut out);
        let mut worst = 0.0f64;
        let mut edge = 0;
        for (i, got) in out.iter().enumerate() {
            if case.near_cone_edge(i, EDGE) {
                edge += 1;
                continue;
            }
            let want = case.want(i);
            for c in 0..3 {
                let e = (got[c] as f64 - want[c]).abs();
                worst = worst.max(e);
                assert!(
                    e <= 2f64.powi(-13),
                    "{} sample {i} channel {c}: {} vs {}",
                    case.processor.name(),
                    got[c],
                    want[c]
                );
            }
        }
        // The edge is a thin shell: the samples left out must be few.
        assert!(edge * 100 < s.len(), "{edge} samples at a cone's edge");
        println!(
            "{} {}: largest difference {worst:.2e} ({edge} samples at a cone's edge left out)",
            case.processor.name(),
            case.highlight.name()
        );
    }
}

#[test]
fn any_number_of_lights_reaches_the_float_lanes() {
    // 70 directional lights: a lit mask of more than 64 bits (`FloatSurfaces::push_counters`). Each sample
    // is reached by one light only (every other counter non-zero), the 66th to the 70th
    // among them; the lanes must give the reference's term of exactly that light.
    let mut rng = Rng::new(70);
    let lights = random_lights(&mut rng, 70, 0);
    let eye = [0.0, 0.0, 1.0];
    let model = Model {
        eye,
        highlight: Highlight::Printed,
        normalize: true,
        viewer: None,
    };
    let fl = FloatLights::new(&lights, eye, Highlight::Printed, true, None);
    let mut s = FloatSurfaces::default();
    let mut world = Vec::new();
    for i in 0..100 {
        let w = random_surface(&mut rng, ProcessorVersion::Normalizing, (1, 64));
        let only = 1 + (i % 70); // the light (index in the list) that reaches sample i
        let counters: Vec<i32> = (0..lights.len()).map(|l| (l != only) as i32).collect();
        s.push_counters(&w, &counters);
        world.push((w, only));
    }
    let mut out = vec![[0.0f32; 3]; s.len()];
    shade(&fl, &s, 0, &mut out);
    for (i, (w, only)) in world.iter().enumerate() {
        let lit: Vec<bool> = (0..lights.len()).map(|l| l == 0 || l == *only).collect();
        let want = model.shade(w, &lights, &lit);
        for c in 0..3 {
            assert!(
                (out[i][c] as f64 - want[c]).abs() <= 2f64.powi(-13),
                "sample {i} (light {only}) channel {c}: {} vs {}",
                out[i][c],
                want[c]
            );
        }
    }
}
