//! The exponentiation unit and the `1/sqrt(x)` unit (sections 3.1 and 3.3, Figures 1 and 2).
//!
//! Both work by range reduction onto a table on `[0, 1)`:
//! - `1/sqrt(s)`: `s = 2^e (1 + f)`, `1/sqrt(s) = 2^-floor(e/2) / sqrt(2^(e mod 2) (1 + f))`:
//!   a leading-one detector, a table per exponent parity and a barrel shifter.
//! - `d^m`: `d = 2^-e (1 + f)`, `d^m = 2^-(m (e - log2(1 + f)))`: a log table, an integer
//!   multiplier by the object's own `m`, and an antilog table with a shifter. One pair of
//!   tables serves every exponent, so objects carry `m` while lights are loaded.

use crate::format::{AttenuationCoefficient, Dot, VecComp, Vector};
use crate::profile::{Formats, Profile};
use crate::round::{mantissa, msb, shift_round, shr_round_half_up};
use crate::table::{Table, TableFunction};

/// The `1/sqrt(x)` unit and the vector normalization built on it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RsqrtUnit {
    pub even: Table,
    pub odd: Table,
}

/// A normalized vector and whether a component saturated doing it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Normalized {
    pub vector: Vector,
    pub saturated: bool,
}

impl RsqrtUnit {
    pub fn new(p: &Profile) -> RsqrtUnit {
        let t = &p.tables;
        RsqrtUnit {
            even: Table::generate(
                TableFunction::RsqrtEven,
                t.rsqrt_index_bits,
                t.frac_bits,
                t.interpolation,
            ),
            odd: Table::generate(
                TableFunction::RsqrtOdd,
                t.rsqrt_index_bits,
                t.frac_bits,
                t.interpolation,
            ),
        }
    }

    /// `1/sqrt(s)` of an exact square length `s` (`2·vector_frac_bits` fraction bits) as a
    /// mantissa `T` (`frac_bits` fraction bits, in `(0.5, 1]`) and a shift `k`:
    /// `1/sqrt(s) ≈ T / 2^frac_bits · 2^-k`. `s` must be positive.
    pub fn rsqrt(&self, s: u64, f: &Formats) -> (i64, i32) {
        let e = msb(s);
        let table = if e & 1 == 0 { &self.even } else { &self.odd };
        let t = table.lookup(mantissa(s, table.frac_bits));
        // s = 2^(e - 2 fv) (1 + f): floor of half the exponent, with fv even bits removed.
        let k = (e >> 1) as i32 - f.vector_frac_bits as i32;
        (t, k)
    }

    /// `v / |v|` (the normalization of `N` in processor 0 and of `P_p - P` and `E + P_p - P`):
    /// `v·v` exactly, `1/sqrt` by table, then each component times the mantissa, shifted back
    /// and rounded half up. The zero vector stays zero (it has no direction; nothing is lit).
    pub fn normalize(&self, v: Vector, f: &Formats) -> Normalized {
        let s = v.dot(v) as u64;
        if s == 0 {
            return Normalized {
                vector: Vector::ZERO,
                saturated: false,
            };
        }
        let (t, k) = self.rsqrt(s, f);
        let shift = self.even.frac_bits as i32 + k;
        let (vector, saturated) =
            Vector::saturating_from_fn(f, |i| shift_round(v.0[i].0 as i64 * t, shift));
        Normalized { vector, saturated }
    }
}

impl RsqrtUnit {
    /// `|v|` from `s = v·v` (the normalization's NDOT) in the vector format, saturating at its
    /// largest value (the flag): `s·(1/sqrt s)` with the same table and shift as the
    /// normalization, one product of `s`'s mantissa `1.f` (`frac_bits` fraction bits, the
    /// leading-one detector's output) with `T` (docs/shading.md, step ADIST). `s = 0` gives 0.
    pub fn length(&self, s: u64, f: &Formats) -> (i64, bool) {
        if s == 0 {
            return (0, false);
        }
        let ft = self.even.frac_bits;
        let (t, _) = self.rsqrt(s, f);
        let e = msb(s);
        let m = (1i64 << ft) + mantissa(s, ft) as i64;
        // s ≈ m·2^(e-ft) (2fv fraction bits), 1/sqrt ≈ T·2^-(ft+k), k = floor(e/2) - fv:
        // |v|·2^fv = m·T·2^(e - 2ft - floor(e/2)) = m·T·2^-(2ft - ceil(e/2)).
        let shift = 2 * ft as i32 - e.div_ceil(2) as i32;
        let (d, sat) = VecComp::saturating(shift_round(m * t, shift), f);
        (d.0 as i64, sat)
    }
}

/// The attenuation unit (past the paper, docs/shading.md): `1/(k_c + k_l·d + k_q·d²)` with a
/// reciprocal table built like the `1/sqrt` tables (range reduction by a leading-one detector,
/// an interpolated table of `1/(1 + f)` on `[0, 1)`, a shift by the exponent).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AttenuationUnit {
    pub reciprocal: Table,
}

impl AttenuationUnit {
    /// The reciprocal table has as many segments as each `1/sqrt` table (docs/interpretations.md).
    pub fn new(p: &Profile) -> AttenuationUnit {
        let t = &p.tables;
        AttenuationUnit {
            reciprocal: Table::generate(
                TableFunction::Reciprocal,
                t.rsqrt_index_bits,
                t.frac_bits,
                t.interpolation,
            ),
        }
    }

    /// `q = k_c + k_l·d + k_q·d²` in the attenuation format for a distance `d >= 0` (vector
    /// format): `k_l·d` and `k_q·d` rounded half up onto the format, then `(k_q·d)·d`, each
    /// partial result and the sum saturated at the format's largest value (the flag).
    pub fn denominator(&self, k: [AttenuationCoefficient; 3], d: i64, f: &Formats) -> (u32, bool) {
        let fv = f.vector_frac_bits;
        let max = AttenuationCoefficient::max_raw(f) as i64;
        let mut sat = false;
        let mut cut = |x: i64| {
            let (v, s) = crate::round::saturate(x, 0, max);
            sat |= s;
            v
        };
        let linear = cut(shr_round_half_up(k[1].0 as i64 * d, fv));
        let kqd = cut(shr_round_half_up(k[2].0 as i64 * d, fv));
        let quadratic = cut(shr_round_half_up(kqd * d, fv));
        let q = cut(k[0].0 as i64 + linear + quadratic);
        (q as u32, sat)
    }

    /// The attenuation factor `1/q` in the dot format. `q <= 1.0` gives 1.0: the factor
    /// saturates at 1 (docs/interpretations.md), so a light is never brightened.
    pub fn factor(&self, q: u32, f: &Formats) -> Dot {
        let af = f.attenuation_frac_bits;
        if q as u64 <= 1u64 << af {
            return Dot::one(f);
        }
        let ft = self.reciprocal.frac_bits;
        let e = msb(q as u64);
        let r = self.reciprocal.lookup(mantissa(q as u64, ft));
        // q = 2^(e - af) (1 + f): 1/q = R·2^-ft·2^-(e - af), onto dot_bits fraction bits.
        let shift = ft as i32 - f.dot_bits as i32 + (e - af) as i32;
        Dot(shift_round(r, shift).min(Dot::one(f).0 as i64) as u32)
    }

    /// `factor(denominator(k, d))`, with the denominator's saturation flag.
    pub fn attenuation(&self, k: [AttenuationCoefficient; 3], d: i64, f: &Formats) -> (Dot, bool) {
        let (q, sat) = self.denominator(k, d, f);
        (self.factor(q, f), sat)
    }
}

/// The exponentiation unit: `(N·A)^m` for any integer `m` the object carries.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExponentUnit {
    pub log: Table,
    pub exp: Table,
}

impl ExponentUnit {
    pub fn new(p: &Profile) -> ExponentUnit {
        let t = &p.tables;
        ExponentUnit {
            log: Table::generate(
                TableFunction::Log2,
                t.log_index_bits,
                t.frac_bits,
                t.interpolation,
            ),
            exp: Table::generate(
                TableFunction::Exp2Neg,
                t.exp_index_bits,
                t.frac_bits,
                t.interpolation,
            ),
        }
    }

    /// `d^m`. `d = 0` gives 0 for every `m` (a surface facing away gets no highlight, docs/interpretations.md, 4);
    /// `m = 0` gives 1 otherwise; `d = 1` gives 1.
    pub fn pow(&self, d: Dot, m: u32, f: &Formats) -> Dot {
        let one = Dot::one(f);
        if d.0 == 0 {
            return Dot(0);
        }
        if m == 0 || d.0 >= one.0 {
            return one;
        }
        let ft = self.log.frac_bits;
        // Range reduction: d = 2^(msb - dot_bits) (1 + f), so -log2 d = (dot_bits - msb) - log2(1+f).
        let e = msb(d.0 as u64);
        let lambda =
            ((((f.dot_bits - e) as i64) << ft) - self.log.lookup(mantissa(d.0 as u64, ft))).max(0);
        // Scale by the object's exponent: y = -m log2 d = n + g with integer n, fraction g.
        let y = m as i64 * lambda;
        let n = y >> ft;
        if n >= f.dot_bits as i64 + 2 {
            return Dot(0); // below a quarter LSB: rounds to 0
        }
        let g = (y & ((1i64 << ft) - 1)) as u64;
        let r = shift_round(
            self.exp.lookup(g),
            (n + ft as i64 - f.dot_bits as i64) as i32,
        );
        Dot(r.min(one.0 as i64) as u32)
    }
}

/// The table-based units of one profile, generated once.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Units {
    pub rsqrt: RsqrtUnit,
    pub exponent: ExponentUnit,
    pub attenuation: AttenuationUnit,
}

impl Units {
    pub fn new(p: &Profile) -> Units {
        Units {
            rsqrt: RsqrtUnit::new(p),
            exponent: ExponentUnit::new(p),
            attenuation: AttenuationUnit::new(p),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> (Units, Formats) {
        let p = Profile::default_profile();
        (Units::new(&p), p.formats)
    }

    #[test]
    fn normalize_axis_vectors_exactly() {
        let (u, f) = setup();
        // (2, 0, 0) -> (1, 0, 0) = 8192 raw; (0, -0.5, 0) -> (0, -1, 0)
        let n = u
            .rsqrt
            .normalize(Vector::encode([2.0, 0.0, 0.0], &f).unwrap(), &f);
        assert_eq!(n.vector.raw(), [8192, 0, 0]);
        let n = u
            .rsqrt
            .normalize(Vector::encode([0.0, -0.5, 0.0], &f).unwrap(), &f);
        assert_eq!(n.vector.raw(), [0, -8192, 0]);
    }

    #[test]
    fn normalize_diagonal_within_two_lsb() {
        let (u, f) = setup();
        // (1, 1, 1) / sqrt 3 = 0.57735 each = 4729.8 raw
        let n = u
            .rsqrt
            .normalize(Vector::encode([1.0, 1.0, 1.0], &f).unwrap(), &f);
        for c in n.vector.raw() {
            assert!((c as f64 - 4729.8).abs() <= 2.0, "{c}");
        }
        // a short vector: (0.3, 0.4, 0) / 0.5 = (0.6, 0.8, 0) = (4915.2, 6553.6, 0)
        let n = u
            .rsqrt
            .normalize(Vector::encode([0.3, 0.4, 0.0], &f).unwrap(), &f);
        let r = n.vector.raw();
        assert!(
            (r[0] as f64 - 4915.2).abs() <= 2.0 && (r[1] as f64 - 6553.6).abs() <= 2.0,
            "{r:?}"
        );
    }

    #[test]
    fn zero_vector_stays_zero() {
        let (u, f) = setup();
        assert_eq!(u.rsqrt.normalize(Vector::ZERO, &f).vector, Vector::ZERO);
    }

    #[test]
    fn pow_special_cases() {
        let (u, f) = setup();
        let one = Dot::one(&f);
        assert_eq!(u.exponent.pow(Dot(0), 0, &f), Dot(0));
        assert_eq!(u.exponent.pow(Dot(0), 32, &f), Dot(0));
        assert_eq!(u.exponent.pow(Dot(123), 0, &f), one);
        assert_eq!(u.exponent.pow(one, 1000, &f), one);
    }

    #[test]
    fn pow_hand_values() {
        let (u, f) = setup();
        // 0.5^1 = 0.5 = 16384; 0.5^2 = 0.25 = 8192; 0.5^10 = 32 raw; 0.9^32 = 0.034337 = 1125.2 raw
        let half = Dot(1 << 14);
        for (m, want) in [(1u32, 16384.0), (2, 8192.0), (10, 32.0)] {
            let got = u.exponent.pow(half, m, &f).0 as f64;
            assert!((got - want).abs() <= 2.0, "0.5^{m}: {got} vs {want}");
        }
        let d = Dot::encode(0.9, &f).unwrap();
        let got = u.exponent.pow(d, 32, &f).0 as f64;
        assert!((got - 1125.2).abs() <= 3.0, "0.9^32: {got}");
        // underflow: 0.5^20 = 2^-20 is below half an LSB of 2^-15
        assert_eq!(u.exponent.pow(half, 20, &f), Dot(0));
    }

    #[test]
    fn length_hand_values() {
        let (u, f) = setup();
        // |(0.3, 0.4, 0)| = 0.5 = 4096 raw; |(1, 1, 1)| = sqrt 3 = 14188.9 raw; |(2, 0, 0)| = 16384
        for (v, want) in [
            ([0.3, 0.4, 0.0], 4096.0),
            ([1.0, 1.0, 1.0], 14188.9),
            ([2.0, 0.0, 0.0], 16384.0),
            ([0.0, -0.01, 0.0], 81.92),
        ] {
            let v = Vector::encode(v, &f).unwrap();
            let (d, sat) = u.rsqrt.length(v.dot(v) as u64, &f);
            assert!(!sat);
            assert!(
                (d as f64 - want).abs() <= 2.0,
                "|{:?}|: {d} vs {want}",
                v.raw()
            );
        }
        assert_eq!(u.rsqrt.length(0, &f), (0, false));
        // |(3.9, 3.9, 3.9)| = 6.75 is past the vector format's 4: saturates at its largest value
        let v = Vector::encode([3.9, 3.9, 3.9], &f).unwrap();
        assert_eq!(u.rsqrt.length(v.dot(v) as u64, &f), (32767, true));
    }

    #[test]
    fn attenuation_hand_values() {
        let (u, f) = setup();
        let k = |c: f64, l: f64, q: f64| {
            [c, l, q].map(|x| AttenuationCoefficient::encode(x, &f).unwrap())
        };
        let d = |x: f64| VecComp::encode(x, &f).unwrap().0 as i64;
        // k = (1, 0, 0): no attenuation, exactly 1.0
        assert_eq!(
            u.attenuation.attenuation(k(1.0, 0.0, 0.0), d(2.0), &f),
            (Dot::one(&f), false)
        );
        // q = 1 + 0.5·2 + 0.25·4 = 3: 1/3 = 10922.7 raw
        let (a, _) = u.attenuation.attenuation(k(1.0, 0.5, 0.25), d(2.0), &f);
        assert!((a.0 as f64 - 10922.7).abs() <= 2.0, "{}", a.0);
        // q = 0.5 + 2·1.5 = 3.5: 1/3.5 = 9362.3 raw
        let (a, _) = u.attenuation.attenuation(k(0.5, 2.0, 0.0), d(1.5), &f);
        assert!((a.0 as f64 - 9362.3).abs() <= 2.0, "{}", a.0);
        // q < 1 saturates the factor at 1.0 (never brightens)
        assert_eq!(
            u.attenuation.attenuation(k(0.25, 0.0, 0.0), d(1.0), &f).0,
            Dot::one(&f)
        );
        // q past the format's 64: saturates, flagged; 1/64 = 512 raw
        let (a, sat) = u.attenuation.attenuation(k(1.0, 0.0, 63.0), d(3.0), &f);
        assert!(sat && (a.0 as i64 - 512).abs() <= 1, "{} {sat}", a.0);
    }

    #[test]
    fn reciprocal_over_every_denominator_within_the_chord_bound() {
        let (u, f) = setup();
        let scale = (1u64 << f.attenuation_frac_bits) as f64;
        let one = Dot::one(&f).0 as f64;
        // The shifted chord's error for 1/(1+x) (F'' = 2/(1+x)^3, largest 2 at x = 0) over
        // segments of width h: h^2/8 * 2 / 2, in LSB of the 15-bit entries (4.0 for 32
        // segments), plus 1.5 for the rounding of base, slope and step; the dot format has as
        // many fraction bits as the entries, and a larger q shifts the error down.
        let h = 1.0 / u.attenuation.reciprocal.base.len() as f64;
        let bound = h * h / 8.0 * 32768.0 + 1.5;
        for q in (1u32 << f.attenuation_frac_bits)..=AttenuationCoefficient::max_raw(&f) {
            let got = u.attenuation.factor(q, &f).0 as f64;
            let want = one * scale / q as f64;
            assert!(
                (got - want).abs() <= bound,
                "1/{}: {got} vs {want}",
                q as f64 / scale
            );
        }
    }
}
