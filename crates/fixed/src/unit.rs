//! The exponentiation unit and the `1/sqrt(x)` unit (sections 3.1 and 3.3, Figures 1 and 2).
//!
//! Both work by range reduction onto a table on `[0, 1)`:
//! - `1/sqrt(s)`: `s = 2^e (1 + f)`, `1/sqrt(s) = 2^-floor(e/2) / sqrt(2^(e mod 2) (1 + f))`:
//!   a leading-one detector, a table per exponent parity and a barrel shifter.
//! - `d^m`: `d = 2^-e (1 + f)`, `d^m = 2^-(m (e - log2(1 + f)))`: a log table, an integer
//!   multiplier by the object's own `m`, and an antilog table with a shifter. One pair of
//!   tables serves every exponent, so objects carry `m` while lights are loaded.

use crate::format::{Dot, Vector};
use crate::profile::{Formats, Profile};
use crate::round::{mantissa, msb, shift_round};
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
}

impl Units {
    pub fn new(p: &Profile) -> Units {
        Units {
            rsqrt: RsqrtUnit::new(p),
            exponent: ExponentUnit::new(p),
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
}
