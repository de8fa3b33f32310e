//! Named rounding and saturation on raw integers.
//!
//! Hardware rounds by adding half an LSB before a right shift ("round half up", one adder and
//! no sign logic) and saturates by comparing against the format's bounds. These are the only
//! two ways a value ever loses bits in the golden model; nothing wraps.

/// `floor(x / 2^s + 1/2)`: round half up, the adder-before-shifter rounding of the datapath.
/// For negative `x` this rounds -0.5 towards +inf, exactly as `(x + 2^(s-1)) >>> s` does.
#[inline]
pub fn shr_round_half_up(x: i64, s: u32) -> i64 {
    if s == 0 {
        return x;
    }
    debug_assert!(s < 63, "shift {s} out of range");
    (x + (1i64 << (s - 1))) >> s
}

/// Scale by `2^-s` for a signed shift `s`: right shifts round half up, left shifts are exact
/// (the caller guarantees the result fits; checked in debug builds).
#[inline]
pub fn shift_round(x: i64, s: i32) -> i64 {
    if s >= 0 {
        shr_round_half_up(x, s as u32)
    } else {
        let l = (-s) as u32;
        debug_assert!(
            l < 63 && (x << l) >> l == x,
            "left shift of {x} by {l} overflows"
        );
        x << l
    }
}

/// Saturate `x` into `[lo, hi]`; the flag says whether it had to.
#[inline]
pub fn saturate(x: i64, lo: i64, hi: i64) -> (i64, bool) {
    if x < lo {
        (lo, true)
    } else if x > hi {
        (hi, true)
    } else {
        (x, false)
    }
}

/// Position of the most significant set bit (`floor(log2 x)`), the leading-one detector of the
/// range reduction. `x` must be non-zero.
#[inline]
pub fn msb(x: u64) -> u32 {
    debug_assert!(x != 0);
    63 - x.leading_zeros()
}

/// The fraction bits below the leading one of `x`, as an `f`-bit number: `x = 2^msb (1 + m/2^f)`.
/// Bits below the `f` kept ones are truncated.
#[inline]
pub fn mantissa(x: u64, f: u32) -> u64 {
    let e = msb(x);
    let rest = x - (1u64 << e);
    if e >= f {
        rest >> (e - f)
    } else {
        rest << (f - e)
    }
}

/// `f64::round(x) as i64` (to nearest, halves away from zero; saturating; NaN gives 0) by
/// integer truncation and an exact fractional part, without the libm call the x86-64 baseline
/// makes of `round` (it is paid for every encoded component and every snapped vertex).
#[inline]
pub fn round_half_away(x: f64) -> i64 {
    let t = x as i64;
    // `x - t` is exact where it matters (|x| < 2^52: the fraction bits of `x` within its own
    // exponent); beyond, `x` is an integer or `t` saturates, and the correction saturates too.
    let f = x - t as f64;
    t.saturating_add((f >= 0.5) as i64 - (f <= -0.5) as i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_half_up_hand_values() {
        // 5/4 = 1.25 -> 1; 6/4 = 1.5 -> 2; -6/4 = -1.5 -> -1; -7/4 = -1.75 -> -2
        assert_eq!(shr_round_half_up(5, 2), 1);
        assert_eq!(shr_round_half_up(6, 2), 2);
        assert_eq!(shr_round_half_up(-6, 2), -1);
        assert_eq!(shr_round_half_up(-7, 2), -2);
        assert_eq!(shr_round_half_up(7, 0), 7);
    }

    #[test]
    fn signed_shift() {
        assert_eq!(shift_round(3, -2), 12);
        assert_eq!(shift_round(12, 3), 2); // 1.5 -> 2
    }

    #[test]
    fn saturation_flags() {
        assert_eq!(saturate(5, 0, 4), (4, true));
        assert_eq!(saturate(-1, 0, 4), (0, true));
        assert_eq!(saturate(3, 0, 4), (3, false));
    }

    #[test]
    fn leading_one_and_mantissa() {
        assert_eq!(msb(1), 0);
        assert_eq!(msb(0b1011_0000), 7);
        // 0b1011_0000 = 2^7 * (1 + 0.011b): 3-bit mantissa 011b = 3
        assert_eq!(mantissa(0b1011_0000, 3), 0b011);
        // 0b101 = 2^2 * (1 + 0.01b): 4-bit mantissa 0100b
        assert_eq!(mantissa(0b101, 4), 0b0100);
    }

    #[test]
    fn round_half_away_is_std_round() {
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.5,
            -1.5,
            2.5,
            -2.5,
            0.49999999999999994,
            -0.49999999999999994,
            4503599627370495.5,
            -4503599627370495.5,
            4503599627370496.0,
            4503599627370497.0,
            9.223372036854775e18,
            -9.223372036854775e18,
            9.3e18,
            -9.3e18,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            8191.5,
            -8192.5,
        ];
        let mut state = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let r = f64::from_bits(state);
            values.extend([r, -r]);
            // Values near the halves of the scales that are encoded (2^8 .. 2^16) and snapped.
            let m = (state >> 40) as f64 / (1u64 << (state % 40)) as f64 - 2.0e5;
            values.extend([m, m.floor() + 0.5, -(m.floor() + 0.5)]);
        }
        for x in values {
            assert_eq!(round_half_away(x), x.round() as i64, "{x:e}");
        }
    }
}
