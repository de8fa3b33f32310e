//! 16 lanes in one AVX-512 register (F, BW, CD, VL): tables read by two-register permutes.

use super::{FloatLanes, Lanes, Mask, Table16, Table64};
use std::arch::x86_64::*;

/// The AVX-512 level (`crate::simd::Level::Avx512`).
pub(crate) struct Avx512;

impl crate::simd::Isa for Avx512 {
    type I = I32x16;
    type F = F32x16;
}

#[derive(Clone, Copy)]
pub(crate) struct I32x16(__m512i);

#[derive(Clone, Copy)]
pub(crate) struct F32x16(__m512);

impl Mask for __mmask16 {}

// SAFETY (for every method below): the types are made only inside `Simd::dispatch`'s AVX-512
// entry, on a CPU that has AVX-512 F, BW, CD and VL; loads and stores go through
// bounds-checked slices.
impl Lanes for I32x16 {
    type M = __mmask16;
    const N: usize = 16;
    #[inline(always)]
    fn splat(x: i32) -> Self {
        unsafe { I32x16(_mm512_set1_epi32(x)) }
    }
    #[inline(always)]
    fn load(s: &[i32], i: usize) -> Self {
        let s = &s[i..i + 16];
        unsafe { I32x16(_mm512_loadu_si512(s.as_ptr() as *const _)) }
    }
    #[inline(always)]
    fn store(self, d: &mut [i32], i: usize) {
        let d = &mut d[i..i + 16];
        unsafe { _mm512_storeu_si512(d.as_mut_ptr() as *mut _, self.0) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_add_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_sub_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_mullo_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn subs16(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_subs_epi16(self.0, o.0)) }
    }
    #[inline(always)]
    fn adds16(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_adds_epi16(self.0, o.0)) }
    }
    #[inline(always)]
    fn madd16(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_madd_epi16(self.0, o.0)) }
    }
    #[inline(always)]
    fn sra(self, s: Self) -> Self {
        unsafe { I32x16(_mm512_srav_epi32(self.0, s.0)) }
    }
    #[inline(always)]
    fn srl(self, s: Self) -> Self {
        unsafe { I32x16(_mm512_srlv_epi32(self.0, s.0)) }
    }
    #[inline(always)]
    fn sll(self, s: Self) -> Self {
        unsafe { I32x16(_mm512_sllv_epi32(self.0, s.0)) }
    }
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_and_si512(self.0, o.0)) }
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_or_si512(self.0, o.0)) }
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_min_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_max_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn min_u(self, o: Self) -> Self {
        unsafe { I32x16(_mm512_min_epu32(self.0, o.0)) }
    }
    #[inline(always)]
    fn lzcnt(self) -> Self {
        unsafe { I32x16(_mm512_lzcnt_epi32(self.0)) }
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
    fn select(m: __mmask16, a: Self, b: Self) -> Self {
        unsafe { I32x16(_mm512_mask_blend_epi32(m, b.0, a.0)) }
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
    fn bit(self, b: u32) -> __mmask16 {
        unsafe { _mm512_test_epi32_mask(self.0, _mm512_set1_epi32(1 << b)) }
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
            I32x16(_mm512_mask_blend_epi32(upper, lo, hi))
        }
    }
    #[inline(always)]
    fn gather16(self, t: &Table16) -> Self {
        // As the AVX2 level's: 32-bit reads at 2·i inside the padded table, high half masked.
        unsafe {
            let i = _mm512_min_epi32(
                _mm512_max_epi32(self.0, _mm512_setzero_si512()),
                _mm512_set1_epi32(t.last()),
            );
            let g = _mm512_i32gather_epi32::<2>(i, t.padded().as_ptr() as *const _);
            I32x16(_mm512_and_si512(g, _mm512_set1_epi32(0xffff)))
        }
    }
}

// SAFETY: as for `I32x16`.
impl FloatLanes for F32x16 {
    type I = I32x16;
    const N: usize = 16;
    #[inline(always)]
    fn splat(x: f32) -> Self {
        unsafe { F32x16(_mm512_set1_ps(x)) }
    }
    #[inline(always)]
    fn load(s: &[f32], i: usize) -> Self {
        let s = &s[i..i + 16];
        unsafe { F32x16(_mm512_loadu_ps(s.as_ptr())) }
    }
    #[inline(always)]
    fn store(self, d: &mut [f32], i: usize) {
        let d = &mut d[i..i + 16];
        unsafe { _mm512_storeu_ps(d.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        unsafe { F32x16(_mm512_add_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        unsafe { F32x16(_mm512_sub_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        unsafe { F32x16(_mm512_mul_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        unsafe { F32x16(_mm512_div_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        unsafe { F32x16(_mm512_sqrt_ps(self.0)) }
    }
    #[inline(always)]
    fn gt(self, o: Self) -> __mmask16 {
        unsafe { _mm512_cmp_ps_mask::<_CMP_GT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn select(m: __mmask16, a: Self, b: Self) -> Self {
        unsafe { F32x16(_mm512_mask_blend_ps(m, b.0, a.0)) }
    }
    #[inline(always)]
    fn to_bits(self) -> I32x16 {
        unsafe { I32x16(_mm512_castps_si512(self.0)) }
    }
    #[inline(always)]
    fn from_bits(i: I32x16) -> Self {
        unsafe { F32x16(_mm512_castsi512_ps(i.0)) }
    }
}
