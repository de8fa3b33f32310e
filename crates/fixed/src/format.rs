//! The fixed-point formats of section 3.1, each its own type.
//!
//! Widths are run-time data (a [`Formats`] from the profile), so a value is a raw integer and
//! every operation that needs a width takes the `Formats`. There is no arithmetic operator on
//! these types: each operation names its rounding and saturation.

use crate::profile::Formats;
use crate::round::{round_half_away, saturate, shr_round_half_up};

/// A value that cannot be encoded in its format (the caller names where it came from).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{value} is outside {what}'s range [{lo}, {hi}]")]
pub struct RangeError {
    pub what: &'static str,
    pub value: f64,
    pub lo: f64,
    pub hi: f64,
}

/// Encode `x in [0, 1]` as an unsigned unit value with `bits` fraction bits (1.0 = `2^bits`),
/// rounding to nearest.
fn encode_unit(x: f64, bits: u32, what: &'static str) -> Result<u32, RangeError> {
    if !(0.0..=1.0).contains(&x) {
        return Err(RangeError {
            what,
            value: x,
            lo: 0.0,
            hi: 1.0,
        });
    }
    Ok(round_half_away(x * (1u64 << bits) as f64) as u32)
}

macro_rules! unit_format {
    ($(#[$doc:meta])* $name:ident, $store:ty, $field:ident, $what:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, PartialOrd, Ord)]
        pub struct $name(pub $store);

        impl $name {
            /// Fraction bits of this format in profile `f`.
            pub fn bits(f: &Formats) -> u32 {
                f.$field
            }
            /// Full scale, 1.0, as a raw value.
            pub fn one(f: &Formats) -> Self {
                $name((1u64 << f.$field) as $store)
            }
            /// Encode `x in [0, 1]`, rounding to nearest.
            pub fn encode(x: f64, f: &Formats) -> Result<Self, RangeError> {
                encode_unit(x, f.$field, $what).map(|r| $name(r as $store))
            }
            /// Whether the raw value lies in `[0, 1.0]`.
            pub fn in_range(self, f: &Formats) -> bool {
                (self.0 as u64) <= (1u64 << f.$field)
            }
            /// The value as a real number (1.0 = full scale).
            pub fn to_f64(self, f: &Formats) -> f64 {
                self.0 as f64 / (1u64 << f.$field) as f64
            }
        }
    };
}

unit_format!(
    /// A reflection coefficient `k_a`, `k_d` or `k_s` (one colour channel).
    Coefficient, u16, coefficient_bits, "a reflection coefficient"
);
unit_format!(
    /// A light intensity `I_a`, `I_d` or `I_p` (one colour channel).
    LightIntensity, u16, light_intensity_bits, "a light intensity"
);
unit_format!(
    /// The intensity bus `I_in` / `I_out` between processors (one colour channel), saturating
    /// at 1.0.
    Intensity, u32, intensity_bits, "an intensity"
);
unit_format!(
    /// A dot product `N·A` clamped to `[0, 1]`, or its power `(N·A)^m`.
    Dot, u32, dot_bits, "a dot product"
);

impl Dot {
    /// `a·b` of two values in `[0, 1]`, rounded half up onto the dot format (the light factor
    /// `f = spot·att` and its product with `(N·A)^x`, docs/shading.md).
    pub fn scale(self, other: Dot, f: &Formats) -> Dot {
        Dot(shr_round_half_up(self.0 as i64 * other.0 as i64, f.dot_bits) as u32)
    }
}

/// A distance-attenuation coefficient `k_c`, `k_l` or `k_q` (docs/shading.md): unsigned, with
/// `attenuation_int_bits` integer and `attenuation_frac_bits` fraction bits. The denominator
/// `q = k_c + k_l·d + k_q·d²` is kept in the same format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, PartialOrd, Ord)]
pub struct AttenuationCoefficient(pub u32);

impl AttenuationCoefficient {
    /// The largest raw value, `2^(int + frac) - 1`.
    pub fn max_raw(f: &Formats) -> u32 {
        ((1u64 << (f.attenuation_int_bits + f.attenuation_frac_bits)) - 1) as u32
    }
    /// Encode `x >= 0`, rounding to nearest; values past the format are refused.
    pub fn encode(x: f64, f: &Formats) -> Result<Self, RangeError> {
        let scale = (1u64 << f.attenuation_frac_bits) as f64;
        let hi = AttenuationCoefficient::max_raw(f);
        let r = round_half_away(x * scale);
        if !x.is_finite() || r < 0 || r > hi as i64 {
            return Err(RangeError {
                what: "an attenuation coefficient",
                value: x,
                lo: 0.0,
                hi: hi as f64 / scale,
            });
        }
        Ok(AttenuationCoefficient(r as u32))
    }
    pub fn in_range(self, f: &Formats) -> bool {
        self.0 <= AttenuationCoefficient::max_raw(f)
    }
    pub fn to_f64(self, f: &Formats) -> f64 {
        self.0 as f64 / (1u64 << f.attenuation_frac_bits) as f64
    }
}

impl Intensity {
    /// One term `k·I·(N·A)^x` of equation (5), rounded half up from the exact product of the
    /// three operands onto the bus format. `dx` is `(N·A)^x`, and 1.0 for the ambient term.
    pub fn term(k: Coefficient, i: LightIntensity, dx: Dot, f: &Formats) -> Intensity {
        let product = k.0 as i64 * i.0 as i64 * dx.0 as i64;
        let shift = f.coefficient_bits + f.light_intensity_bits + f.dot_bits - f.intensity_bits;
        Intensity(shr_round_half_up(product, shift) as u32)
    }

    /// `I_in + term`, saturating at 1.0; the flag says whether it saturated.
    pub fn sat_add(self, term: Intensity, f: &Formats) -> (Intensity, bool) {
        let (v, sat) = saturate(self.0 as i64 + term.0 as i64, 0, 1i64 << f.intensity_bits);
        (Intensity(v as u32), sat)
    }
}

/// One component of a vector: two's complement with `vector_int_bits` integer bits besides
/// the sign and `vector_frac_bits` fraction bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct VecComp(pub i32);

impl VecComp {
    /// Smallest and largest raw values.
    pub fn bounds(f: &Formats) -> (i64, i64) {
        let m = 1i64 << (f.vector_int_bits + f.vector_frac_bits);
        (-m, m - 1)
    }
    /// Encode a real component, rounding to nearest; out-of-range values are refused.
    #[inline]
    pub fn encode(x: f64, f: &Formats) -> Result<VecComp, RangeError> {
        let scale = (1u64 << f.vector_frac_bits) as f64;
        let (lo, hi) = VecComp::bounds(f);
        let r = round_half_away(x * scale);
        if !x.is_finite() || r < lo || r > hi {
            return Err(VecComp::outside(x, f));
        }
        Ok(VecComp(r as i32))
    }
    #[cold]
    fn outside(x: f64, f: &Formats) -> RangeError {
        let scale = (1u64 << f.vector_frac_bits) as f64;
        let (lo, hi) = VecComp::bounds(f);
        RangeError {
            what: "a vector component",
            value: x,
            lo: lo as f64 / scale,
            hi: hi as f64 / scale,
        }
    }
    /// Saturate a raw value into the format; the flag says whether it had to.
    pub fn saturating(raw: i64, f: &Formats) -> (VecComp, bool) {
        let (lo, hi) = VecComp::bounds(f);
        let (v, s) = saturate(raw, lo, hi);
        (VecComp(v as i32), s)
    }
    pub fn in_range(self, f: &Formats) -> bool {
        let (lo, hi) = VecComp::bounds(f);
        (lo..=hi).contains(&(self.0 as i64))
    }
    pub fn to_f64(self, f: &Formats) -> f64 {
        self.0 as f64 / (1u64 << f.vector_frac_bits) as f64
    }
}

/// A 3-vector of [`VecComp`]: `N`, `L`, `H`, `P`, `P_p`, `E`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Vector(pub [VecComp; 3]);

impl Vector {
    pub const ZERO: Vector = Vector([VecComp(0); 3]);

    #[inline]
    pub fn encode(v: [f64; 3], f: &Formats) -> Result<Vector, RangeError> {
        Ok(Vector([
            VecComp::encode(v[0], f)?,
            VecComp::encode(v[1], f)?,
            VecComp::encode(v[2], f)?,
        ]))
    }
    pub fn from_raw(r: [i32; 3]) -> Vector {
        Vector([VecComp(r[0]), VecComp(r[1]), VecComp(r[2])])
    }
    pub fn raw(self) -> [i32; 3] {
        [self.0[0].0, self.0[1].0, self.0[2].0]
    }
    pub fn in_range(self, f: &Formats) -> bool {
        self.0.iter().all(|c| c.in_range(f))
    }
    pub fn to_f64(self, f: &Formats) -> [f64; 3] {
        [
            self.0[0].to_f64(f),
            self.0[1].to_f64(f),
            self.0[2].to_f64(f),
        ]
    }

    /// The exact dot product, `2·vector_frac_bits` fraction bits (the dot product unit keeps
    /// every bit; rounding happens only where the result is narrowed).
    pub fn dot(self, other: Vector) -> i64 {
        (0..3)
            .map(|i| self.0[i].0 as i64 * other.0[i].0 as i64)
            .sum()
    }

    /// Component-wise `a + b` (the vector adder), saturating; the flag says whether it had to.
    pub fn sat_add(self, other: Vector, f: &Formats) -> (Vector, bool) {
        self.combine(other, f, |a, b| a + b)
    }

    /// Component-wise `a - b`, saturating.
    pub fn sat_sub(self, other: Vector, f: &Formats) -> (Vector, bool) {
        self.combine(other, f, |a, b| a - b)
    }

    fn combine(self, other: Vector, f: &Formats, op: impl Fn(i64, i64) -> i64) -> (Vector, bool) {
        Vector::saturating_from_fn(f, |i| op(self.0[i].0 as i64, other.0[i].0 as i64))
    }

    /// A vector whose component `i` is the raw value `raw(i)`, saturated into the format; the
    /// flag says whether any component had to be.
    pub fn saturating_from_fn(f: &Formats, raw: impl Fn(usize) -> i64) -> (Vector, bool) {
        let mut any = false;
        let out = std::array::from_fn(|i| {
            let (c, s) = VecComp::saturating(raw(i), f);
            any |= s;
            c
        });
        (Vector(out), any)
    }
}

impl Dot {
    /// Clamp an exact dot product (`2·vector_frac_bits` fraction bits) to `[0, 1]` and round it
    /// half up to `dot_bits`: negative dot products contribute nothing (docs/interpretations.md, 4). The flag says
    /// whether it saturated at 1.0 (only an unnormalized `N` longer than 1 does that).
    pub fn clamp_round(exact: i64, f: &Formats) -> (Dot, bool) {
        if exact <= 0 {
            return (Dot(0), false);
        }
        let r = shr_round_half_up(exact, 2 * f.vector_frac_bits - f.dot_bits);
        let (v, s) = saturate(r, 0, 1i64 << f.dot_bits);
        (Dot(v as u32), s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Profile;

    fn f() -> Formats {
        Profile::default_profile().formats
    }

    #[test]
    fn unit_encoding_hand_values() {
        let f = f();
        // 8 fraction bits: 1.0 = 256, 0.5 = 128, 0.3 * 256 = 76.8 -> 77
        assert_eq!(Coefficient::encode(1.0, &f).unwrap(), Coefficient(256));
        assert_eq!(Coefficient::encode(0.5, &f).unwrap(), Coefficient(128));
        assert_eq!(Coefficient::encode(0.3, &f).unwrap(), Coefficient(77));
        assert!(Coefficient::encode(1.01, &f).is_err());
        assert!(Coefficient::encode(-0.01, &f).is_err());
        assert!(LightIntensity::encode(f64::NAN, &f).is_err());
    }

    #[test]
    fn vector_encoding_range() {
        let f = f();
        // Q2.13: 1.0 = 8192; range [-4, 4 - 2^-13]
        assert_eq!(VecComp::encode(1.0, &f).unwrap(), VecComp(8192));
        assert_eq!(VecComp::encode(-4.0, &f).unwrap(), VecComp(-32768));
        assert!(VecComp::encode(4.0, &f).is_err());
        assert!(VecComp::encode(f64::INFINITY, &f).is_err());
    }

    #[test]
    fn term_rounds_the_triple_product() {
        let f = f();
        // k = 0.5, I = 0.75, d = 0.5: 0.1875 * 4096 = 768 exactly
        let t = Intensity::term(Coefficient(128), LightIntensity(192), Dot(1 << 14), &f);
        assert_eq!(t, Intensity(768));
        // k = 1/256, I = 1/256, d = 1: 4096 / 65536 = 0.0625 -> rounds to 0
        assert_eq!(
            Intensity::term(Coefficient(1), LightIntensity(1), Dot(1 << 15), &f),
            Intensity(0)
        );
        // k = 8/256, I = 1/256, d = 1: 0.5 LSB -> rounds half up to 1
        assert_eq!(
            Intensity::term(Coefficient(8), LightIntensity(1), Dot(1 << 15), &f),
            Intensity(1)
        );
    }

    #[test]
    fn bus_saturates_at_one() {
        let f = f();
        assert_eq!(
            Intensity(4000).sat_add(Intensity(200), &f),
            (Intensity(4096), true)
        );
        assert_eq!(
            Intensity(4000).sat_add(Intensity(96), &f),
            (Intensity(4096), false)
        );
    }

    #[test]
    fn dot_clamps_and_rounds() {
        let f = f();
        let x = Vector::encode([1.0, 0.0, 0.0], &f).unwrap();
        let y = Vector::encode([0.5, 0.5, 0.0], &f).unwrap();
        // 0.5 exactly: 2^26 * 0.5 -> 2^15 * 0.5
        assert_eq!(Dot::clamp_round(x.dot(y), &f), (Dot(1 << 14), false));
        let neg = Vector::encode([-1.0, 0.0, 0.0], &f).unwrap();
        assert_eq!(Dot::clamp_round(neg.dot(y), &f), (Dot(0), false));
        let long = Vector::encode([2.0, 0.0, 0.0], &f).unwrap();
        assert_eq!(Dot::clamp_round(long.dot(x), &f), (Dot(1 << 15), true));
    }

    #[test]
    fn vector_add_saturates() {
        let f = f();
        let a = Vector::encode([3.5, 0.0, -3.5], &f).unwrap();
        let (s, sat) = a.sat_add(a, &f);
        assert!(sat);
        assert_eq!(s.raw(), [32767, 0, -32768]);
    }
}
