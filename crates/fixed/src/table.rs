//! Look-up tables with optional linear interpolation, generated from the profile.
//!
//! A table approximates a smooth function `F` on `[0, 1)` in `2^index_bits` segments. It is
//! indexed by an unsigned mantissa `f` of `frac_bits` bits: the top `index_bits` bits pick the
//! segment, the rest interpolate along it. Each segment stores a base and a slope (both integers
//! with `frac_bits` fraction bits). The base is the chord's start shifted by half the chord's
//! largest deviation, so the error is balanced about zero (a "minimax-shifted chord"); without
//! interpolation the base is the mid value of `F` over the segment and the slope is 0.
//!
//! Generation is deterministic: a fixed number of samples per segment in f64. The same
//! generator feeds the golden model, the fast path and the RTL's table files.

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

use crate::round::shr_round_half_up;

/// The functions the units tabulate, each on `x in [0, 1)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TableFunction {
    /// `log2(1 + x)` in `[0, 1)`: the exponent unit's logarithm.
    Log2,
    /// `2^-x` in `(0.5, 1]`: the exponent unit's antilogarithm.
    Exp2Neg,
    /// `1/sqrt(1 + x)` in `(0.707, 1]`: `1/sqrt` for an even exponent.
    RsqrtEven,
    /// `1/sqrt(2 (1 + x))` in `(0.5, 0.707]`: `1/sqrt` for an odd exponent.
    RsqrtOdd,
    /// `1/(1 + x)` in `(0.5, 1]`: the attenuation unit's reciprocal.
    Reciprocal,
}

impl TableFunction {
    pub fn eval(self, x: f64) -> f64 {
        match self {
            TableFunction::Log2 => (1.0 + x).log2(),
            TableFunction::Exp2Neg => (-x).exp2(),
            TableFunction::RsqrtEven => 1.0 / (1.0 + x).sqrt(),
            TableFunction::RsqrtOdd => 1.0 / (2.0 * (1.0 + x)).sqrt(),
            TableFunction::Reciprocal => 1.0 / (1.0 + x),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            TableFunction::Log2 => "log2(1+x)",
            TableFunction::Exp2Neg => "2^-x",
            TableFunction::RsqrtEven => "1/sqrt(1+x)",
            TableFunction::RsqrtOdd => "1/sqrt(2(1+x))",
            TableFunction::Reciprocal => "1/(1+x)",
        }
    }
}

/// Samples per segment when the chord deviation is measured during generation.
const SAMPLES: u32 = 256;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Table {
    pub function: TableFunction,
    pub index_bits: u32,
    pub frac_bits: u32,
    pub interpolation: bool,
    /// Per segment: the value at the segment's start (shifted chord) or its mid value.
    pub base: Vec<i32>,
    /// Per segment: the rise over the segment; 0 without interpolation.
    pub slope: Vec<i32>,
}

impl Table {
    /// Generate the table of `function` for the given sizes. A table depends on these four
    /// alone, and each takes `2^index_bits · 257` evaluations of `function`: those made are
    /// kept for the process (every frame of the explorer sets its units up anew).
    pub fn generate(
        function: TableFunction,
        index_bits: u32,
        frac_bits: u32,
        interpolation: bool,
    ) -> Table {
        type Key = (TableFunction, u32, u32, bool);
        static MADE: OnceLock<Mutex<HashMap<Key, Table>>> = OnceLock::new();
        let key = (function, index_bits, frac_bits, interpolation);
        let made = MADE.get_or_init(Default::default);
        if let Some(t) = made.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return t.clone();
        }
        let t = Table::compute(function, index_bits, frac_bits, interpolation);
        made.lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(key, t.clone());
        t
    }

    /// [`Table::generate`] without the kept tables.
    fn compute(
        function: TableFunction,
        index_bits: u32,
        frac_bits: u32,
        interpolation: bool,
    ) -> Table {
        assert!(index_bits <= frac_bits);
        let n = 1usize << index_bits;
        let scale = (1u64 << frac_bits) as f64;
        let h = 1.0 / n as f64;
        let (mut base, mut slope) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n {
            let x0 = i as f64 * h;
            let (f0, f1) = (function.eval(x0), function.eval(x0 + h));
            let samples = (0..=SAMPLES).map(|s| x0 + h * s as f64 / SAMPLES as f64);
            if interpolation {
                // Largest deviations of F above and below the chord; shift by their mean.
                let (mut lo, mut hi) = (0.0f64, 0.0f64);
                for x in samples {
                    let d = function.eval(x) - (f0 + (f1 - f0) * (x - x0) / h);
                    lo = lo.min(d);
                    hi = hi.max(d);
                }
                base.push(((f0 + (lo + hi) / 2.0) * scale).round() as i32);
                slope.push(((f1 - f0) * scale).round() as i32);
            } else {
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for x in samples {
                    let v = function.eval(x);
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
                base.push((((lo + hi) / 2.0) * scale).round() as i32);
                slope.push(0);
            }
        }
        Table {
            function,
            index_bits,
            frac_bits,
            interpolation,
            base,
            slope,
        }
    }

    /// `F(f / 2^frac_bits) * 2^frac_bits`, approximately: segment by the top bits, then
    /// `base + round_half_up(slope * r / 2^(frac_bits - index_bits))`.
    #[inline]
    pub fn lookup(&self, f: u64) -> i64 {
        debug_assert!(f < (1u64 << self.frac_bits));
        let rbits = self.frac_bits - self.index_bits;
        let i = (f >> rbits) as usize;
        let r = (f & ((1u64 << rbits) - 1)) as i64;
        self.base[i] as i64 + shr_round_half_up(self.slope[i] as i64 * r, rbits)
    }

    /// Largest absolute error over every possible input, in LSB of the entries.
    pub fn max_error_lsb(&self) -> f64 {
        let scale = (1u64 << self.frac_bits) as f64;
        (0..(1u64 << self.frac_bits))
            .map(|f| (self.lookup(f) as f64 - self.function.eval(f as f64 / scale) * scale).abs())
            .fold(0.0, f64::max)
    }

    /// Bits of storage: base plus slope words (the slope only with interpolation).
    pub fn storage_bits(&self) -> u64 {
        let words = if self.interpolation { 2 } else { 1 };
        (self.base.len() as u64) * words * (self.frac_bits as u64 + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_at_segment_starts_without_curvature_error() {
        // F(0) of each function is known exactly: log2(1) = 0, 2^0 = 1, 1/sqrt(1) = 1,
        // 1/sqrt(2) = 0.7071...; the shifted chord may sit at most a couple of LSB off it.
        let t = Table::generate(TableFunction::RsqrtEven, 5, 15, true);
        assert!((t.lookup(0) - 32768).abs() <= 2, "{}", t.lookup(0));
        let t = Table::generate(TableFunction::Log2, 6, 15, true);
        assert!(t.lookup(0).abs() <= 2);
        let t = Table::generate(TableFunction::RsqrtOdd, 5, 15, true);
        assert!((t.lookup(0) - 23170).abs() <= 2, "{}", t.lookup(0)); // 32768 / sqrt 2 = 23170.5
    }

    #[test]
    fn interpolation_error_matches_the_chord_bound() {
        // Chord error of a segment of width h is h^2/8 * max|F''|; shifting the chord halves it.
        // log2(1+x): F'' = -1/((1+x)^2 ln 2), max 1/ln 2 at x = 0.
        // With 64 segments and 15 fraction bits: (1/64)^2 / 8 / ln2 / 2 * 2^15 = 0.72 LSB,
        // plus 0.5 LSB for rounding base and 0.5 for the interpolation step and slope.
        let t = Table::generate(TableFunction::Log2, 6, 15, true);
        let bound = (1.0 / 64.0f64).powi(2) / 8.0 / std::f64::consts::LN_2 / 2.0 * 32768.0 + 1.5;
        let e = t.max_error_lsb();
        assert!(e <= bound, "error {e} above bound {bound}");
        assert!(e > 0.2, "a 64-segment table cannot be exact: {e}");
    }

    #[test]
    fn no_interpolation_error_is_half_the_segment_rise() {
        // Without interpolation the error is half the largest rise in one segment:
        // 2^-x falls fastest at x = 0 with slope ln 2, so (1/16) * ln2 / 2 * 2^10 = 22.2 LSB.
        let t = Table::generate(TableFunction::Exp2Neg, 4, 10, false);
        let bound = (1.0 / 16.0) * std::f64::consts::LN_2 / 2.0 * 1024.0 + 0.5;
        let e = t.max_error_lsb();
        assert!(e <= bound && e > bound - 2.0, "error {e}, bound {bound}");
    }

    #[test]
    fn generation_is_deterministic() {
        let a = Table::generate(TableFunction::Exp2Neg, 6, 15, true);
        let b = Table::generate(TableFunction::Exp2Neg, 6, 15, true);
        assert_eq!(a, b);
    }
}
