//! A lane vector of 32-bit integers: one kernel source, two widths. The scalar `i32` impl is
//! the portable path; `Avx512` holds 16 lanes. Every operation is defined on the bit pattern
//! exactly as the golden model's i64 arithmetic needs it within the fast path's range limits
//! (`Layout::supports`): products and sums never leave 32 bits.

/// Per-lane boolean mask.
pub trait Mask: Copy {}

impl Mask for bool {}

pub trait Lanes: Copy {
    type M: Mask;
    const N: usize;
    fn splat(x: i32) -> Self;
    /// Load `N` lanes from `s[i..]`.
    fn load(s: &[i32], i: usize) -> Self;
    fn store(self, d: &mut [i32], i: usize);
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    /// Low 32 bits of the product (exact where the callers use it).
    fn mul(self, o: Self) -> Self;
    /// Per lane, the sum of the products of the two lanes' signed 16-bit halves, wrapping
    /// (`vpmaddwd`): with both high halves 0 and values below 2^15, the product of the lanes;
    /// of two packed 16-bit pairs, their dot product.
    fn madd16(self, o: Self) -> Self;
    /// Per lane, each signed 16-bit half of `self - o`, saturated to 16 bits (`vpsubsw`).
    fn subs16(self, o: Self) -> Self;
    /// Per lane, each signed 16-bit half of `self + o`, saturated to 16 bits (`vpaddsw`).
    fn adds16(self, o: Self) -> Self;
    /// Arithmetic shift right by per-lane counts (32 or more, as unsigned: the sign).
    fn sra(self, s: Self) -> Self;
    /// Logical shift right by per-lane counts (32 or more, as unsigned: 0).
    fn srl(self, s: Self) -> Self;
    /// Shift left by per-lane counts (32 or more, as unsigned: 0).
    fn sll(self, s: Self) -> Self;
    fn and(self, o: Self) -> Self;
    fn min(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    fn min_u(self, o: Self) -> Self;
    /// Leading zeros of the unsigned lane (32 for 0).
    fn lzcnt(self) -> Self;
    fn eq(self, o: Self) -> Self::M;
    fn gt(self, o: Self) -> Self::M;
    /// Unsigned `self >= o`.
    fn ge_u(self, o: Self) -> Self::M;
    fn select(m: Self::M, a: Self, b: Self) -> Self;
    /// Whether every lane of `m` is set.
    fn all(m: Self::M) -> bool;
    /// Whether any lane of `m` is set.
    fn any(m: Self::M) -> bool;
    /// Lanes of `t` at the indices `self` (each in `0..64`); `t` has 64 entries.
    fn lookup64(self, t: &Table64) -> Self;

    /// Three components from structure-of-arrays storage.
    #[inline(always)]
    fn load3(a: &[Vec<i32>; 3], i: usize) -> [Self; 3] {
        [
            Self::load(&a[0], i),
            Self::load(&a[1], i),
            Self::load(&a[2], i),
        ]
    }
    #[inline(always)]
    fn splat3(v: [i32; 3]) -> [Self; 3] {
        [Self::splat(v[0]), Self::splat(v[1]), Self::splat(v[2])]
    }
}

/// `op` on the signed 16-bit halves of two lanes, repacked.
#[inline(always)]
fn halves16(a: i32, b: i32, op: fn(i16, i16) -> i16) -> i32 {
    let lo = op(a as i16, b as i16) as u16 as u32;
    let hi = op((a >> 16) as i16, (b >> 16) as i16) as u16 as u32;
    (lo | hi << 16) as i32
}

/// A 64-entry table of i32, aligned for loading as four 16-lane registers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C, align(64))]
pub struct Table64(pub [i32; 64]);

impl Lanes for i32 {
    type M = bool;
    const N: usize = 1;
    #[inline(always)]
    fn splat(x: i32) -> i32 {
        x
    }
    #[inline(always)]
    fn load(s: &[i32], i: usize) -> i32 {
        s[i]
    }
    #[inline(always)]
    fn store(self, d: &mut [i32], i: usize) {
        d[i] = self;
    }
    #[inline(always)]
    fn add(self, o: i32) -> i32 {
        self.wrapping_add(o)
    }
    #[inline(always)]
    fn sub(self, o: i32) -> i32 {
        self.wrapping_sub(o)
    }
    #[inline(always)]
    fn mul(self, o: i32) -> i32 {
        self.wrapping_mul(o)
    }
    #[inline(always)]
    fn subs16(self, o: i32) -> i32 {
        halves16(self, o, i16::saturating_sub)
    }
    #[inline(always)]
    fn adds16(self, o: i32) -> i32 {
        halves16(self, o, i16::saturating_add)
    }
    #[inline(always)]
    fn madd16(self, o: i32) -> i32 {
        let (a, b) = (self as u32, o as u32);
        let lo = (a as u16 as i16 as i32) * (b as u16 as i16 as i32);
        let hi = ((a >> 16) as u16 as i16 as i32) * ((b >> 16) as u16 as i16 as i32);
        lo.wrapping_add(hi) // (only -2^15 · -2^15 twice leaves i32, and wraps as vpmaddwd)
    }
    // Counts outside 0..32 (as unsigned) behave as AVX-512's variable shifts do: 0, or the
    // sign for the arithmetic shift. The kernel relies on it only in lanes it discards (a zero
    // length has no leading one), but both widths must compute the same thing.
    #[inline(always)]
    fn sra(self, s: i32) -> i32 {
        self >> (s as u32).min(31)
    }
    #[inline(always)]
    fn srl(self, s: i32) -> i32 {
        (self as u32).checked_shr(s as u32).unwrap_or(0) as i32
    }
    #[inline(always)]
    fn sll(self, s: i32) -> i32 {
        (self as u32).checked_shl(s as u32).unwrap_or(0) as i32
    }
    #[inline(always)]
    fn and(self, o: i32) -> i32 {
        self & o
    }
    #[inline(always)]
    fn min(self, o: i32) -> i32 {
        Ord::min(self, o)
    }
    #[inline(always)]
    fn max(self, o: i32) -> i32 {
        Ord::max(self, o)
    }
    #[inline(always)]
    fn min_u(self, o: i32) -> i32 {
        Ord::min(self as u32, o as u32) as i32
    }
    #[inline(always)]
    fn lzcnt(self) -> i32 {
        (self as u32).leading_zeros() as i32
    }
    #[inline(always)]
    fn eq(self, o: i32) -> bool {
        self == o
    }
    #[inline(always)]
    fn gt(self, o: i32) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge_u(self, o: i32) -> bool {
        self as u32 >= o as u32
    }
    #[inline(always)]
    fn select(m: bool, a: i32, b: i32) -> i32 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn lookup64(self, t: &Table64) -> i32 {
        t.0[self as usize & 63]
    }
}

/// A lane vector of f32 for the float path, with the integer tests it needs.
pub trait FloatLanes: Copy {
    type M: Mask;
    const N: usize;
    fn splat(x: f32) -> Self;
    fn load(s: &[f32], i: usize) -> Self;
    /// Integers `s[i..]` kept as integer lanes (for `bit`).
    fn load_i(s: &[i32], i: usize) -> Self;
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    fn sqrt(self) -> Self;
    fn gt(self, o: Self) -> Self::M;
    fn select(m: Self::M, a: Self, b: Self) -> Self;
    /// Whether bit `b` of the integer lanes `self` is set.
    fn bit(self, b: i32) -> Self::M;
    /// Lane `k`.
    fn lane(self, k: usize) -> f32;
    /// `self^m` for `self` in `(0, 1]` and the integer lanes `m >= 0` (an `exp2(m log2 x)`
    /// of ~1e-7 relative error; results below 2^-100 are 0).
    fn pow(self, m: Self) -> Self;

    #[inline(always)]
    fn load3(a: &[Vec<f32>; 3], i: usize) -> [Self; 3] {
        [
            Self::load(&a[0], i),
            Self::load(&a[1], i),
            Self::load(&a[2], i),
        ]
    }
    #[inline(always)]
    fn splat3(v: [f32; 3]) -> [Self; 3] {
        [Self::splat(v[0]), Self::splat(v[1]), Self::splat(v[2])]
    }
    #[inline(always)]
    fn store3(v: [Self; 3], out: &mut [[f32; 3]], at: usize) {
        for k in 0..Self::N {
            out[at + k] = [v[0].lane(k), v[1].lane(k), v[2].lane(k)];
        }
    }
}

impl FloatLanes for f32 {
    type M = bool;
    const N: usize = 1;
    #[inline(always)]
    fn splat(x: f32) -> f32 {
        x
    }
    #[inline(always)]
    fn load(s: &[f32], i: usize) -> f32 {
        s[i]
    }
    #[inline(always)]
    fn load_i(s: &[i32], i: usize) -> f32 {
        f32::from_bits(s[i] as u32)
    }
    #[inline(always)]
    fn add(self, o: f32) -> f32 {
        self + o
    }
    #[inline(always)]
    fn sub(self, o: f32) -> f32 {
        self - o
    }
    #[inline(always)]
    fn mul(self, o: f32) -> f32 {
        self * o
    }
    #[inline(always)]
    fn div(self, o: f32) -> f32 {
        self / o
    }
    #[inline(always)]
    fn sqrt(self) -> f32 {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn gt(self, o: f32) -> bool {
        self > o
    }
    #[inline(always)]
    fn select(m: bool, a: f32, b: f32) -> f32 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn bit(self, b: i32) -> bool {
        (self.to_bits() >> b) & 1 == 1
    }
    #[inline(always)]
    fn lane(self, _: usize) -> f32 {
        self
    }
    #[inline(always)]
    fn pow(self, m: f32) -> f32 {
        self.powi(m.to_bits() as i32)
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx512::{Avx512, Avx512F};

#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::{Lanes, Mask, Table64};
    use std::arch::x86_64::*;

    /// 16 lanes in one AVX-512 register. Only constructed inside functions compiled with the
    /// AVX-512 features (`crate::exact::shade_avx512`), after run-time detection.
    #[derive(Clone, Copy)]
    pub struct Avx512(__m512i);

    impl Mask for __mmask16 {}

    // SAFETY (for every method): the type is only used on a CPU that has AVX-512 F, BW, CD
    // (checked before the kernel is entered); loads and stores are bounds-checked slices.
    impl Lanes for Avx512 {
        type M = __mmask16;
        const N: usize = 16;
        #[inline(always)]
        fn splat(x: i32) -> Self {
            unsafe { Avx512(_mm512_set1_epi32(x)) }
        }
        #[inline(always)]
        fn load(s: &[i32], i: usize) -> Self {
            let s = &s[i..i + 16];
            unsafe { Avx512(_mm512_loadu_si512(s.as_ptr() as *const _)) }
        }
        #[inline(always)]
        fn store(self, d: &mut [i32], i: usize) {
            let d = &mut d[i..i + 16];
            unsafe { _mm512_storeu_si512(d.as_mut_ptr() as *mut _, self.0) }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_add_epi32(self.0, o.0)) }
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_sub_epi32(self.0, o.0)) }
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_mullo_epi32(self.0, o.0)) }
        }
        #[inline(always)]
        fn subs16(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_subs_epi16(self.0, o.0)) }
        }
        #[inline(always)]
        fn adds16(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_adds_epi16(self.0, o.0)) }
        }
        #[inline(always)]
        fn madd16(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_madd_epi16(self.0, o.0)) }
        }
        #[inline(always)]
        fn sra(self, s: Self) -> Self {
            unsafe { Avx512(_mm512_srav_epi32(self.0, s.0)) }
        }
        #[inline(always)]
        fn srl(self, s: Self) -> Self {
            unsafe { Avx512(_mm512_srlv_epi32(self.0, s.0)) }
        }
        #[inline(always)]
        fn sll(self, s: Self) -> Self {
            unsafe { Avx512(_mm512_sllv_epi32(self.0, s.0)) }
        }
        #[inline(always)]
        fn and(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_and_si512(self.0, o.0)) }
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_min_epi32(self.0, o.0)) }
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_max_epi32(self.0, o.0)) }
        }
        #[inline(always)]
        fn min_u(self, o: Self) -> Self {
            unsafe { Avx512(_mm512_min_epu32(self.0, o.0)) }
        }
        #[inline(always)]
        fn lzcnt(self) -> Self {
            unsafe { Avx512(_mm512_lzcnt_epi32(self.0)) }
        }
        #[inline(always)]
        fn eq(self, o: Self) -> __mmask16 {
            unsafe { _mm512_cmpeq_epi32_mask(self.0, o.0) }
        }
        #[inline(always)]
        fn gt(self, o: Self) -> __mmask16 {
            unsafe { _mm512_cmpgt_epi32_mask(self.0, o.0) }
        }
        #[inline(always)]
        fn ge_u(self, o: Self) -> __mmask16 {
            unsafe { _mm512_cmpge_epu32_mask(self.0, o.0) }
        }
        #[inline(always)]
        fn select(m: __mmask16, a: Self, b: Self) -> Self {
            unsafe { Avx512(_mm512_mask_blend_epi32(m, b.0, a.0)) }
        }
        #[inline(always)]
        fn all(m: __mmask16) -> bool {
            m == 0xffff
        }
        #[inline(always)]
        fn any(m: __mmask16) -> bool {
            m != 0
        }
        #[inline(always)]
        fn lookup64(self, t: &Table64) -> Self {
            // Two two-register permutes cover entries 0..32 and 32..64; bit 5 picks one.
            unsafe {
                let p = t.0.as_ptr() as *const __m512i;
                let lo = _mm512_permutex2var_epi32(
                    _mm512_load_si512(p),
                    self.0,
                    _mm512_load_si512(p.add(1)),
                );
                let hi = _mm512_permutex2var_epi32(
                    _mm512_load_si512(p.add(2)),
                    self.0,
                    _mm512_load_si512(p.add(3)),
                );
                let upper = _mm512_test_epi32_mask(self.0, _mm512_set1_epi32(32));
                Avx512(_mm512_mask_blend_epi32(upper, lo, hi))
            }
        }
    }

    /// 16 f32 lanes (or 16 i32 lanes read by `bit`) in one AVX-512 register.
    #[derive(Clone, Copy)]
    pub struct Avx512F(__m512);

    // SAFETY: as for `Avx512`.
    impl super::FloatLanes for Avx512F {
        type M = __mmask16;
        const N: usize = 16;
        #[inline(always)]
        fn splat(x: f32) -> Self {
            unsafe { Avx512F(_mm512_set1_ps(x)) }
        }
        #[inline(always)]
        fn load(s: &[f32], i: usize) -> Self {
            let s = &s[i..i + 16];
            unsafe { Avx512F(_mm512_loadu_ps(s.as_ptr())) }
        }
        #[inline(always)]
        fn load_i(s: &[i32], i: usize) -> Self {
            let s = &s[i..i + 16];
            unsafe {
                Avx512F(_mm512_castsi512_ps(_mm512_loadu_si512(
                    s.as_ptr() as *const _
                )))
            }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            unsafe { Avx512F(_mm512_add_ps(self.0, o.0)) }
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            unsafe { Avx512F(_mm512_sub_ps(self.0, o.0)) }
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            unsafe { Avx512F(_mm512_mul_ps(self.0, o.0)) }
        }
        #[inline(always)]
        fn div(self, o: Self) -> Self {
            unsafe { Avx512F(_mm512_div_ps(self.0, o.0)) }
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            unsafe { Avx512F(_mm512_sqrt_ps(self.0)) }
        }
        #[inline(always)]
        fn gt(self, o: Self) -> __mmask16 {
            unsafe { _mm512_cmp_ps_mask::<_CMP_GT_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn select(m: __mmask16, a: Self, b: Self) -> Self {
            unsafe { Avx512F(_mm512_mask_blend_ps(m, b.0, a.0)) }
        }
        #[inline(always)]
        fn bit(self, b: i32) -> __mmask16 {
            unsafe {
                let v = _mm512_castps_si512(self.0);
                _mm512_test_epi32_mask(
                    v,
                    _mm512_sllv_epi32(_mm512_set1_epi32(1), _mm512_set1_epi32(b)),
                )
            }
        }
        #[inline(always)]
        fn lane(self, k: usize) -> f32 {
            let mut a = [0f32; 16];
            unsafe { _mm512_storeu_ps(a.as_mut_ptr(), self.0) };
            a[k]
        }
        #[inline(always)]
        fn pow(self, m: Self) -> Self {
            // log2 x = e + log2(g), g in [sqrt(1/2), sqrt 2), by 2 atanh((g-1)/(g+1)) to t^9;
            // then 2^y = 2^floor(y) * 2^frac(y), the fraction by a degree-7 Taylor polynomial
            // (relative error below 2e-6 on [0, 1)).
            unsafe {
                let x = self.0;
                let g = _mm512_getmant_ps::<_MM_MANT_NORM_P75_1P5, _MM_MANT_SIGN_ZERO>(x);
                let e = _mm512_getexp_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.0 / 0.75)));
                let one = _mm512_set1_ps(1.0);
                let t = _mm512_div_ps(_mm512_sub_ps(g, one), _mm512_add_ps(g, one));
                let t2 = _mm512_mul_ps(t, t);
                let mut q = _mm512_set1_ps(1.0 / 9.0);
                for c in [1.0 / 7.0, 1.0 / 5.0, 1.0 / 3.0, 1.0] {
                    q = _mm512_fmadd_ps(q, t2, _mm512_set1_ps(c));
                }
                let log2 = _mm512_fmadd_ps(
                    _mm512_mul_ps(q, t),
                    _mm512_set1_ps(2.0 * std::f32::consts::LOG2_E),
                    e,
                );
                let y = _mm512_mul_ps(log2, _mm512_cvtepi32_ps(_mm512_castps_si512(m.0)));
                let y = _mm512_max_ps(y, _mm512_set1_ps(-100.0));
                let n = _mm512_roundscale_ps::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(y);
                let f = _mm512_mul_ps(_mm512_sub_ps(y, n), _mm512_set1_ps(std::f32::consts::LN_2));
                let mut p = _mm512_set1_ps(1.0 / 5040.0);
                for c in [
                    1.0 / 720.0,
                    1.0 / 120.0,
                    1.0 / 24.0,
                    1.0 / 6.0,
                    0.5,
                    1.0,
                    1.0,
                ] {
                    p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(c));
                }
                let r = _mm512_scalef_ps(p, n);
                let flushed = _mm512_cmp_ps_mask::<_CMP_LE_OQ>(y, _mm512_set1_ps(-100.0));
                Avx512F(_mm512_mask_blend_ps(flushed, r, _mm512_setzero_ps()))
            }
        }
    }

    /// Whether this CPU can run the 16-lane kernel.
    pub fn available() -> bool {
        is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512cd")
            && is_x86_feature_detected!("avx512bw")
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx512::available as avx512_available;

#[cfg(not(target_arch = "x86_64"))]
pub fn avx512_available() -> bool {
    false
}
