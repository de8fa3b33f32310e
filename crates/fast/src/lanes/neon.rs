//! 4 lanes in one aarch64 Advanced SIMD register. NEON's shifts take signed per-lane counts
//! from the low byte (negative: right), so counts are clamped to 32 first, which gives the
//! `Lanes` rule (0, or the sign) for every count of 32 and more; tables are read lane by lane.

use super::{FloatLanes, Lanes, Mask, Table16, Table64};
use std::arch::aarch64::*;

/// The NEON level (`crate::simd::Level::Neon`).
pub(crate) struct Neon;

impl crate::simd::Isa for Neon {
    type I = I32x4;
    type F = F32x4;
}

#[derive(Clone, Copy)]
pub(crate) struct I32x4(int32x4_t);

#[derive(Clone, Copy)]
pub(crate) struct F32x4(float32x4_t);

/// A mask: each lane all ones or all zeros.
#[derive(Clone, Copy)]
pub(crate) struct M4(uint32x4_t);

impl Mask for M4 {}

// SAFETY (for every method below): the types are made only inside `Simd::dispatch`'s NEON
// entry, on a CPU that has Advanced SIMD; loads and stores go through bounds-checked slices.
impl I32x4 {
    /// The count as NEON's shifts read it: at most 32 (as unsigned), negated for a right shift.
    #[inline(always)]
    unsafe fn count(s: Self, right: bool) -> int32x4_t {
        let c = vreinterpretq_s32_u32(vminq_u32(vreinterpretq_u32_s32(s.0), vdupq_n_u32(32)));
        if right {
            vnegq_s32(c)
        } else {
            c
        }
    }
}

impl Lanes for I32x4 {
    type M = M4;
    const N: usize = 4;
    #[inline(always)]
    fn splat(x: i32) -> Self {
        unsafe { I32x4(vdupq_n_s32(x)) }
    }
    #[inline(always)]
    fn load(s: &[i32], i: usize) -> Self {
        let s = &s[i..i + 4];
        unsafe { I32x4(vld1q_s32(s.as_ptr())) }
    }
    #[inline(always)]
    fn store(self, d: &mut [i32], i: usize) {
        let d = &mut d[i..i + 4];
        unsafe { vst1q_s32(d.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        unsafe { I32x4(vaddq_s32(self.0, o.0)) }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        unsafe { I32x4(vsubq_s32(self.0, o.0)) }
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        unsafe { I32x4(vmulq_s32(self.0, o.0)) }
    }
    #[inline(always)]
    fn subs16(self, o: Self) -> Self {
        unsafe {
            let (a, b) = (vreinterpretq_s16_s32(self.0), vreinterpretq_s16_s32(o.0));
            I32x4(vreinterpretq_s32_s16(vqsubq_s16(a, b)))
        }
    }
    #[inline(always)]
    fn adds16(self, o: Self) -> Self {
        unsafe {
            let (a, b) = (vreinterpretq_s16_s32(self.0), vreinterpretq_s16_s32(o.0));
            I32x4(vreinterpretq_s32_s16(vqaddq_s16(a, b)))
        }
    }
    #[inline(always)]
    fn madd16(self, o: Self) -> Self {
        // The eight 16 × 16 products widened, then adjacent pairs added (wrapping).
        unsafe {
            let (a, b) = (vreinterpretq_s16_s32(self.0), vreinterpretq_s16_s32(o.0));
            let lo = vmull_s16(vget_low_s16(a), vget_low_s16(b));
            let hi = vmull_high_s16(a, b);
            I32x4(vpaddq_s32(lo, hi))
        }
    }
    #[inline(always)]
    fn sra(self, s: Self) -> Self {
        unsafe { I32x4(vshlq_s32(self.0, I32x4::count(s, true))) }
    }
    #[inline(always)]
    fn srl(self, s: Self) -> Self {
        unsafe {
            let u = vreinterpretq_u32_s32(self.0);
            I32x4(vreinterpretq_s32_u32(vshlq_u32(u, I32x4::count(s, true))))
        }
    }
    #[inline(always)]
    fn sll(self, s: Self) -> Self {
        unsafe {
            let u = vreinterpretq_u32_s32(self.0);
            I32x4(vreinterpretq_s32_u32(vshlq_u32(u, I32x4::count(s, false))))
        }
    }
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        unsafe { I32x4(vandq_s32(self.0, o.0)) }
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        unsafe { I32x4(vorrq_s32(self.0, o.0)) }
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        unsafe { I32x4(vminq_s32(self.0, o.0)) }
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        unsafe { I32x4(vmaxq_s32(self.0, o.0)) }
    }
    #[inline(always)]
    fn min_u(self, o: Self) -> Self {
        unsafe {
            let m = vminq_u32(vreinterpretq_u32_s32(self.0), vreinterpretq_u32_s32(o.0));
            I32x4(vreinterpretq_s32_u32(m))
        }
    }
    #[inline(always)]
    fn lzcnt(self) -> Self {
        unsafe { I32x4(vclzq_s32(self.0)) }
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M4 {
        unsafe { M4(vceqq_s32(self.0, o.0)) }
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M4 {
        unsafe { M4(vcgtq_s32(self.0, o.0)) }
    }
    #[inline(always)]
    fn select(m: M4, a: Self, b: Self) -> Self {
        unsafe { I32x4(vbslq_s32(m.0, a.0, b.0)) }
    }
    #[inline(always)]
    fn all(m: M4) -> bool {
        unsafe { vminvq_u32(m.0) == u32::MAX }
    }
    #[inline(always)]
    fn any(m: M4) -> bool {
        unsafe { vmaxvq_u32(m.0) != 0 }
    }
    #[inline(always)]
    fn lookup64(self, t: &Table64) -> Self {
        unsafe {
            let i = vandq_s32(self.0, vdupq_n_s32(63));
            let at = |k| t.0[k as usize];
            let v = [
                at(vgetq_lane_s32::<0>(i)),
                at(vgetq_lane_s32::<1>(i)),
                at(vgetq_lane_s32::<2>(i)),
                at(vgetq_lane_s32::<3>(i)),
            ];
            I32x4(vld1q_s32(v.as_ptr()))
        }
    }
    #[inline(always)]
    fn gather16(self, t: &Table16) -> Self {
        unsafe {
            let v = [
                t.get(vgetq_lane_s32::<0>(self.0)),
                t.get(vgetq_lane_s32::<1>(self.0)),
                t.get(vgetq_lane_s32::<2>(self.0)),
                t.get(vgetq_lane_s32::<3>(self.0)),
            ];
            I32x4(vld1q_s32(v.as_ptr()))
        }
    }
}

// SAFETY: as for `I32x4`.
impl FloatLanes for F32x4 {
    type I = I32x4;
    const N: usize = 4;
    #[inline(always)]
    fn splat(x: f32) -> Self {
        unsafe { F32x4(vdupq_n_f32(x)) }
    }
    #[inline(always)]
    fn load(s: &[f32], i: usize) -> Self {
        let s = &s[i..i + 4];
        unsafe { F32x4(vld1q_f32(s.as_ptr())) }
    }
    #[inline(always)]
    fn store(self, d: &mut [f32], i: usize) {
        let d = &mut d[i..i + 4];
        unsafe { vst1q_f32(d.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        unsafe { F32x4(vaddq_f32(self.0, o.0)) }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        unsafe { F32x4(vsubq_f32(self.0, o.0)) }
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        unsafe { F32x4(vmulq_f32(self.0, o.0)) }
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        unsafe { F32x4(vdivq_f32(self.0, o.0)) }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        unsafe { F32x4(vsqrtq_f32(self.0)) }
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M4 {
        unsafe { M4(vcgtq_f32(self.0, o.0)) }
    }
    #[inline(always)]
    fn select(m: M4, a: Self, b: Self) -> Self {
        unsafe { F32x4(vbslq_f32(m.0, a.0, b.0)) }
    }
    #[inline(always)]
    fn to_bits(self) -> I32x4 {
        unsafe { I32x4(vreinterpretq_s32_f32(self.0)) }
    }
    #[inline(always)]
    fn from_bits(i: I32x4) -> Self {
        unsafe { F32x4(vreinterpretq_f32_s32(i.0)) }
    }
}
