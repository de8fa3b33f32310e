//! 8 lanes in one AVX2 register. AVX2 lacks AVX-512's two-register permute, its per-lane
//! leading-zero count and its mask registers: tables are read by eight one-register permutes
//! merged on the index bits (measured against a gather in docs/performance.md), leading zeros
//! come from the exponent of an exact conversion to f32, masks are whole lanes.

use super::{FloatLanes, Lanes, Mask, Table16, Table64};
use std::arch::x86_64::*;

/// The AVX2 level (`crate::simd::Level::Avx2`).
pub(crate) struct Avx2;

impl crate::simd::Isa for Avx2 {
    type I = I32x8;
    type F = F32x8;
}

#[derive(Clone, Copy)]
pub(crate) struct I32x8(__m256i);

#[derive(Clone, Copy)]
pub(crate) struct F32x8(__m256);

/// A mask: each lane all ones or all zeros.
#[derive(Clone, Copy)]
pub(crate) struct M8(__m256i);

impl Mask for M8 {}

// SAFETY (for every method below): the types are made only inside `Simd::dispatch`'s AVX2
// entry, on a CPU that has AVX2 and FMA; loads and stores go through bounds-checked slices.
impl Lanes for I32x8 {
    type M = M8;
    const N: usize = 8;
    #[inline(always)]
    fn splat(x: i32) -> Self {
        unsafe { I32x8(_mm256_set1_epi32(x)) }
    }
    #[inline(always)]
    fn load(s: &[i32], i: usize) -> Self {
        let s = &s[i..i + 8];
        unsafe { I32x8(_mm256_loadu_si256(s.as_ptr() as *const _)) }
    }
    #[inline(always)]
    fn store(self, d: &mut [i32], i: usize) {
        let d = &mut d[i..i + 8];
        unsafe { _mm256_storeu_si256(d.as_mut_ptr() as *mut _, self.0) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_add_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_sub_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_mullo_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn subs16(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_subs_epi16(self.0, o.0)) }
    }
    #[inline(always)]
    fn adds16(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_adds_epi16(self.0, o.0)) }
    }
    #[inline(always)]
    fn madd16(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_madd_epi16(self.0, o.0)) }
    }
    // AVX2's variable shifts treat counts as unsigned and give 0 (or the sign) from 32 on,
    // the rule of `Lanes`.
    #[inline(always)]
    fn sra(self, s: Self) -> Self {
        unsafe { I32x8(_mm256_srav_epi32(self.0, s.0)) }
    }
    #[inline(always)]
    fn srl(self, s: Self) -> Self {
        unsafe { I32x8(_mm256_srlv_epi32(self.0, s.0)) }
    }
    #[inline(always)]
    fn sll(self, s: Self) -> Self {
        unsafe { I32x8(_mm256_sllv_epi32(self.0, s.0)) }
    }
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_and_si256(self.0, o.0)) }
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_or_si256(self.0, o.0)) }
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_min_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_max_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn min_u(self, o: Self) -> Self {
        unsafe { I32x8(_mm256_min_epu32(self.0, o.0)) }
    }
    #[inline(always)]
    fn lzcnt(self) -> Self {
        // Clearing each bit 8 places below a set bit leaves a zero among the 24 bits below
        // the leading one, so the conversion to f32 cannot round up to the next power of two:
        // its exponent is the leading one's position (+127). A lane with bit 31 set converts
        // to a negative f32, whose sign puts its exponent field past 255 and the count below
        // 0, which the signed max takes to 0; 0 converts to 0.0, exponent 0, clamped to 32.
        unsafe {
            let x = self.0;
            let y = _mm256_andnot_si256(_mm256_srli_epi32::<8>(x), x);
            let e = _mm256_srli_epi32::<23>(_mm256_castps_si256(_mm256_cvtepi32_ps(y)));
            let lz = _mm256_max_epi32(
                _mm256_sub_epi32(_mm256_set1_epi32(158), e),
                _mm256_setzero_si256(),
            );
            I32x8(opaque(_mm256_min_epu32(lz, _mm256_set1_epi32(32))))
        }
    }
    #[inline(always)]
    fn lzcnt24(self) -> Self {
        // Below 2^24 the conversion to f32 is exact: the exponent is the leading one's.
        unsafe {
            let bits = _mm256_castps_si256(_mm256_cvtepi32_ps(self.0));
            let e = _mm256_srli_epi32::<23>(bits);
            let lz = _mm256_sub_epi32(_mm256_set1_epi32(158), e);
            I32x8(opaque(_mm256_min_epu32(lz, _mm256_set1_epi32(32))))
        }
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M8 {
        unsafe { M8(_mm256_cmpeq_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M8 {
        unsafe { M8(_mm256_cmpgt_epi32(self.0, o.0)) }
    }
    #[inline(always)]
    fn select(m: M8, a: Self, b: Self) -> Self {
        unsafe { I32x8(_mm256_blendv_epi8(b.0, a.0, m.0)) }
    }
    #[inline(always)]
    fn all(m: M8) -> bool {
        unsafe { _mm256_movemask_epi8(m.0) == -1 }
    }
    #[inline(always)]
    fn any(m: M8) -> bool {
        unsafe { _mm256_movemask_epi8(m.0) != 0 }
    }
    #[inline(always)]
    fn lookup64(self, t: &Table64) -> Self {
        unsafe { lookup64_permutes(self.0, t) }
    }
    #[inline(always)]
    fn lookup64_top(self, hi: Self, t: &Table64) -> Self {
        unsafe { lookup64_top(self.0, hi.0, t) }
    }
    #[inline(always)]
    fn gather16(self, t: &Table16) -> Self {
        // 32-bit reads at byte offset 2·i, i clamped to the table: the padding entry keeps the
        // last read inside it; the high half (the next entry) is masked off.
        unsafe {
            let i = _mm256_min_epi32(
                _mm256_max_epi32(self.0, _mm256_setzero_si256()),
                _mm256_set1_epi32(t.last()),
            );
            let g = _mm256_i32gather_epi32::<2>(t.padded().as_ptr() as *const i32, i);
            I32x8(_mm256_and_si256(g, _mm256_set1_epi32(0xffff)))
        }
    }
}

/// Eight one-register permutes (each by the index's low 3 bits) merged by bits 3, 4 and 5,
/// each moved to the sign bit that `vblendvps` reads: 18 instructions, no memory gather.
#[inline(always)]
unsafe fn lookup64_permutes(idx: __m256i, t: &Table64) -> I32x8 {
    let b3 = _mm256_slli_epi32::<28>(idx);
    let b4 = _mm256_slli_epi32::<27>(idx);
    let b5 = _mm256_slli_epi32::<26>(idx);
    lookup64_signs(idx, b3, b4, b5, t)
}

/// [`Lanes::lookup64_top`]: the index's bits 3 and 4 are bits 30 and 31 of the lane, so the
/// first two levels of blends need one shift between them.
#[inline(always)]
unsafe fn lookup64_top(x: __m256i, hi: __m256i, t: &Table64) -> I32x8 {
    let idx = _mm256_srli_epi32::<27>(x);
    lookup64_signs(idx, _mm256_slli_epi32::<1>(x), x, hi, t)
}

/// The entries at the low 3 bits of `idx` of the eight registers of `t`, the register chosen
/// by the signs of `b3`, `b4` and `b5` (its bits 0, 1 and 2).
#[inline(always)]
unsafe fn lookup64_signs(
    idx: __m256i,
    b3: __m256i,
    b4: __m256i,
    b5: __m256i,
    t: &Table64,
) -> I32x8 {
    let p = t.0.as_ptr() as *const __m256i;
    // (A macro, not a closure: a closure is a function of its own, compiled without the
    // caller's target features, and its intrinsics would become calls.)
    macro_rules! part {
        ($k:expr) => {
            _mm256_castsi256_ps(_mm256_permutevar8x32_epi32(
                _mm256_load_si256(p.add($k)),
                idx,
            ))
        };
    }
    let (b3, b4, b5) = (
        _mm256_castsi256_ps(opaque(b3)),
        _mm256_castsi256_ps(opaque(b4)),
        _mm256_castsi256_ps(opaque(b5)),
    );
    let q0 = _mm256_blendv_ps(part!(0), part!(1), b3);
    let q1 = _mm256_blendv_ps(part!(2), part!(3), b3);
    let q2 = _mm256_blendv_ps(part!(4), part!(5), b3);
    let q3 = _mm256_blendv_ps(part!(6), part!(7), b3);
    let h0 = _mm256_blendv_ps(q0, q1, b4);
    let h1 = _mm256_blendv_ps(q2, q3, b4);
    I32x8(_mm256_castps_si256(_mm256_blendv_ps(h0, h1, b5)))
}

/// `x`, hidden from LLVM by an empty `asm!` (no instruction): knowing that only a shifted
/// selector's sign is read, it rewrites the blend into an AND and a compare (two instructions
/// for one), and a shift by a count it can bound into the shift and a mask.
#[inline]
#[target_feature(enable = "avx")]
unsafe fn opaque(mut x: __m256i) -> __m256i {
    // (The template is empty; `x` stays in its register.)
    std::arch::asm!("/* {0} */", inout(ymm_reg) x, options(pure, nomem, nostack, preserves_flags));
    x
}

/// The same lookup by one `vpgatherdd` (kept to measure against the permutes).
#[allow(dead_code)]
#[inline(always)]
unsafe fn lookup64_gather(idx: __m256i, t: &Table64) -> I32x8 {
    let i = _mm256_and_si256(idx, _mm256_set1_epi32(63));
    I32x8(_mm256_i32gather_epi32::<4>(t.0.as_ptr(), i))
}

// SAFETY: as for `I32x8`.
impl FloatLanes for F32x8 {
    type I = I32x8;
    const N: usize = 8;
    #[inline(always)]
    fn splat(x: f32) -> Self {
        unsafe { F32x8(_mm256_set1_ps(x)) }
    }
    #[inline(always)]
    fn load(s: &[f32], i: usize) -> Self {
        let s = &s[i..i + 8];
        unsafe { F32x8(_mm256_loadu_ps(s.as_ptr())) }
    }
    #[inline(always)]
    fn store(self, d: &mut [f32], i: usize) {
        let d = &mut d[i..i + 8];
        unsafe { _mm256_storeu_ps(d.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        unsafe { F32x8(_mm256_add_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        unsafe { F32x8(_mm256_sub_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        unsafe { F32x8(_mm256_mul_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        unsafe { F32x8(_mm256_div_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        unsafe { F32x8(_mm256_sqrt_ps(self.0)) }
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M8 {
        unsafe {
            M8(_mm256_castps_si256(_mm256_cmp_ps::<_CMP_GT_OQ>(
                self.0, o.0,
            )))
        }
    }
    #[inline(always)]
    fn select(m: M8, a: Self, b: Self) -> Self {
        unsafe { F32x8(_mm256_blendv_ps(b.0, a.0, _mm256_castsi256_ps(m.0))) }
    }
    #[inline(always)]
    fn keep(m: M8, a: Self) -> Self {
        unsafe { F32x8(_mm256_and_ps(_mm256_castsi256_ps(m.0), a.0)) }
    }
    #[inline(always)]
    fn to_bits(self) -> I32x8 {
        unsafe { I32x8(_mm256_castps_si256(self.0)) }
    }
    #[inline(always)]
    fn from_bits(i: I32x8) -> Self {
        unsafe { F32x8(_mm256_castsi256_ps(i.0)) }
    }
}
