//! Property test: on seeded random inputs the golden model stays within an error bound derived
//! from the profile's widths and table sizes (docs/accuracy.md states and justifies it). The
//! bound is an analytic worst case built term by term from the error sources of the datapath;
//! it is computed here from the inputs and the profile, never from the model under test.

use proof_fixed::Profile;
use proof_reference::accuracy::{sample, Config, Sample};
use proof_reference::normalize;
use proof_stream::world::length;
use proof_stream::{Highlight, ProcessorVersion, WorldLight};
use std::f64::consts::LN_2;

/// Error sources of one profile, each in units of full scale (1.0).
struct Sources {
    /// Half an LSB of a vector component, of a coefficient, a light intensity, the bus, a dot.
    u_v: f64,
    q_k: f64,
    q_i: f64,
    q_b: f64,
    q_d: f64,
    /// Relative error of the 1/sqrt unit: table error over its smallest value 0.5, plus the
    /// truncation of the squared length's mantissa to the table's fraction bits.
    eps_r: f64,
    /// Absolute error of the log2 and 2^-x tables.
    e_log: f64,
    e_exp: f64,
}

/// Worst-case error of a table of `F` on [0, 1): with interpolation, half the chord error
/// `h^2/8 max|F''|` (the chord is shifted by half its deviation) plus 1.5 LSB for rounding
/// base, slope and the interpolation step; without, half the rise `h max|F'|` plus 0.5 LSB.
fn table_error(
    index_bits: u32,
    frac_bits: u32,
    interpolation: bool,
    max_d1: f64,
    max_d2: f64,
) -> f64 {
    let h = 0.5f64.powi(index_bits as i32);
    let lsb = 0.5f64.powi(frac_bits as i32);
    if interpolation {
        h * h / 8.0 * max_d2 / 2.0 + 1.5 * lsb
    } else {
        h * max_d1 / 2.0 + 0.5 * lsb
    }
}

impl Sources {
    fn of(p: &Profile) -> Sources {
        let f = &p.formats;
        let t = &p.tables;
        let half = |bits: u32| 0.5f64.powi(bits as i32 + 1);
        // 1/sqrt(1+x): |F'| <= 1/2, |F''| <= 3/4 (the even-exponent table is the steeper one).
        let e_rsqrt = table_error(t.rsqrt_index_bits, t.frac_bits, t.interpolation, 0.5, 0.75);
        Sources {
            u_v: half(f.vector_frac_bits),
            q_k: half(f.coefficient_bits),
            q_i: half(f.light_intensity_bits),
            q_b: half(f.intensity_bits),
            q_d: half(f.dot_bits),
            eps_r: e_rsqrt / 0.5 + 0.5f64.powi(t.frac_bits as i32 + 1),
            // log2(1+x): |F'|, |F''| <= 1/ln 2; 2^-x: |F'| <= ln 2, |F''| <= ln^2 2.
            e_log: table_error(
                t.log_index_bits,
                t.frac_bits,
                t.interpolation,
                1.0 / LN_2,
                1.0 / LN_2,
            ),
            e_exp: table_error(
                t.exp_index_bits,
                t.frac_bits,
                t.interpolation,
                LN_2,
                LN_2 * LN_2,
            ),
        }
    }

    /// Error of `normalize(v)` for a vector of length `len` known to within `a` (absolute):
    /// the direction moves by at most `2a/len`, the 1/sqrt unit adds `eps_r`, and rounding each
    /// component adds `sqrt3 u_v`.
    fn normalized(&self, a: f64, len: f64) -> f64 {
        2.0 * a / len + self.eps_r + 3f64.sqrt() * self.u_v
    }
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The bound on `|exact - clamp(float, 0, 1)|` of channel `c` of one sample.
fn bound(s: &Sample, p: &Profile, processor: ProcessorVersion, highlight: Highlight) -> f64 {
    let e = Sources::of(p);
    let r3 = 3f64.sqrt();
    let w = &s.surface;
    let eye = [0.0, 0.0, 1.0];
    // Error of N as the light processors see it, and the N the float reference uses.
    let (dn, n) = match processor {
        ProcessorVersion::Normalizing => (
            e.normalized(r3 * e.u_v, length(w.normal)),
            normalize(w.normal),
        ),
        ProcessorVersion::Simple => (r3 * e.u_v, w.normal),
    };
    let n_len = length(n);
    let dot_error = |da: f64| dn + n_len * da + dn * da + e.q_d;
    let dot = |a: [f64; 3]| (n[0] * a[0] + n[1] * a[1] + n[2] * a[2]).max(0.0);
    let mut worst = 0.0f64;
    for c in 0..3 {
        let mut b = 0.0;
        for light in s.lights.iter() {
            // (intensity, error of the diffuse dot, highlight dot, error of the highlight dot)
            let (intensity, dd, dh, ddh) = match *light {
                WorldLight::Ambient { intensity } => {
                    // k_a I_a: quantization of both factors, and the term's rounding.
                    b += e.q_k * intensity[c] + e.q_i * w.ka[c] + e.q_k * e.q_i + e.q_b;
                    continue;
                }
                WorldLight::Directional {
                    direction,
                    intensity,
                } => {
                    // L and H are unit vectors quantized once.
                    let h = normalize(add(normalize(direction), eye));
                    (
                        intensity,
                        dot_error(r3 * e.u_v),
                        dot(h),
                        dot_error(r3 * e.u_v),
                    )
                }
                WorldLight::Positional {
                    position,
                    intensity,
                    ..
                } => {
                    // P_p - P from two quantized points; E + P_p - P from three.
                    let v = [
                        position[0] - w.point[0],
                        position[1] - w.point[1],
                        position[2] - w.point[2],
                    ];
                    let dl = e.normalized(2.0 * r3 * e.u_v, length(v));
                    let (h, dh) = match highlight {
                        Highlight::Printed => {
                            let wv = add(eye, v);
                            (normalize(wv), e.normalized(3.0 * r3 * e.u_v, length(wv)))
                        }
                        Highlight::Half => {
                            let wv = add(eye, normalize(v));
                            (normalize(wv), e.normalized(dl + r3 * e.u_v, length(wv)))
                        }
                    };
                    (intensity, dot_error(dl), dot(h), dot_error(dh))
                }
            };
            let ki = |k: f64| e.q_k * intensity[c] + e.q_i * k + e.q_k * e.q_i;
            // Diffuse: (k I)~ d~ - k I d = ((kI)~ - kI) d~ + kI (d~ - d); d, d~ <= 1.
            b += ki(w.kd[c]) + w.kd[c] * intensity[c] * dd + e.q_b;
            // Specular: the power of an erroneous dot (mean value theorem), plus the unit's own
            // error: the log error scaled by m and ln 2 (relative), the antilog table, rounding.
            let m = w.m;
            let top = (dh + ddh).min(1.0);
            let from_dot = m * top.powf(m - 1.0) * ddh;
            let from_unit =
                top.powf(m) * LN_2 * m * e.e_log * 2f64.powf(m * e.e_log) + e.e_exp + e.q_d;
            b += ki(w.ks[c]) + w.ks[c] * intensity[c] * (from_dot + from_unit) + e.q_b;
        }
        let err = (s.exact[c] - s.float[c].clamp(0.0, 1.0)).abs();
        assert!(
            err <= b + 1e-12,
            "profile {} {}: channel {c} error {err:.3e} above bound {b:.3e}\n{s:#?}",
            p.name,
            processor.name()
        );
        worst = worst.max(err / b);
    }
    worst
}

#[test]
fn golden_model_stays_within_the_documented_bound() {
    let seed = 20261214;
    println!("seed {seed}");
    for name in ["paper", "wide", "narrow"] {
        let profile = Profile::load(name).unwrap();
        for (processor, highlight, positional) in [
            (ProcessorVersion::Simple, Highlight::Printed, 0),
            (ProcessorVersion::Normalizing, Highlight::Printed, 3),
            (ProcessorVersion::Normalizing, Highlight::Half, 3),
        ] {
            let cfg = Config {
                profile: profile.clone(),
                processor,
                highlight,
                directional: 3,
                positional,
                m: (1, 128),
                samples: 20_000,
                seed,
                batch: 50,
                spot: 0,
                attenuated: false,
                local_viewer: false,
            };
            let samples = sample(&cfg);
            let worst = samples
                .iter()
                .map(|s| bound(s, &profile, processor, highlight))
                .fold(0.0, f64::max);
            println!(
                "{name} {} {}: largest error / bound = {worst:.3}",
                processor.name(),
                highlight.name()
            );
            // The bound must be a bound, but not a vacuous one: somewhere the error reaches a
            // visible fraction of it.
            assert!(worst > 0.01, "{name}: bound is vacuous ({worst})");
        }
    }
}
