//! 8 lanes in plain arrays, every operation a loop over them with the scalar definition
//! (`impl Lanes for i32`): the compiler vectorizes the loops for whatever the build targets
//! (SSE2 on any x86-64, Advanced SIMD on aarch64), on any CPU and with no unsafe code.

use super::{FloatLanes, Lanes, Mask, Table16, Table64};

/// The portable level (`crate::simd::Level::Portable`).
pub(crate) struct Portable;

impl crate::simd::Isa for Portable {
    type I = I32s;
    type F = F32s;
}

const N: usize = 8;

#[derive(Clone, Copy)]
pub(crate) struct I32s([i32; N]);

#[derive(Clone, Copy)]
pub(crate) struct F32s([f32; N]);

/// A mask: each lane all ones or all zeros (so that a select is three bitwise operations).
#[derive(Clone, Copy)]
pub(crate) struct Ms([i32; N]);

impl Mask for Ms {}

/// Each lane of `a` (and `b`) through `f`.
#[inline(always)]
fn map2<T: Copy, U: Copy>(a: [T; N], b: [T; N], f: impl Fn(T, T) -> U) -> [U; N] {
    let mut out = [f(a[0], b[0]); N];
    for k in 1..N {
        out[k] = f(a[k], b[k]);
    }
    out
}

#[inline(always)]
fn map1<T: Copy, U: Copy>(a: [T; N], f: impl Fn(T) -> U) -> [U; N] {
    map2(a, a, |x, _| f(x))
}

#[inline(always)]
fn mask(m: [bool; N]) -> Ms {
    Ms(map1(m, |b| -(b as i32)))
}

impl Lanes for I32s {
    type M = Ms;
    const N: usize = N;
    #[inline(always)]
    fn splat(x: i32) -> Self {
        I32s([x; N])
    }
    #[inline(always)]
    fn load(s: &[i32], i: usize) -> Self {
        I32s(s[i..i + N].try_into().unwrap())
    }
    #[inline(always)]
    fn store(self, d: &mut [i32], i: usize) {
        d[i..i + N].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::add))
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::sub))
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::mul))
    }
    #[inline(always)]
    fn madd16(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::madd16))
    }
    #[inline(always)]
    fn subs16(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::subs16))
    }
    #[inline(always)]
    fn adds16(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::adds16))
    }
    #[inline(always)]
    fn sra(self, s: Self) -> Self {
        I32s(map2(self.0, s.0, Lanes::sra))
    }
    #[inline(always)]
    fn srl(self, s: Self) -> Self {
        I32s(map2(self.0, s.0, Lanes::srl))
    }
    #[inline(always)]
    fn sll(self, s: Self) -> Self {
        I32s(map2(self.0, s.0, Lanes::sll))
    }
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::and))
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::or))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::min))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::max))
    }
    #[inline(always)]
    fn min_u(self, o: Self) -> Self {
        I32s(map2(self.0, o.0, Lanes::min_u))
    }
    #[inline(always)]
    fn lzcnt(self) -> Self {
        I32s(map1(self.0, Lanes::lzcnt))
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Ms {
        mask(map2(self.0, o.0, |a, b| a == b))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Ms {
        mask(map2(self.0, o.0, |a, b| a > b))
    }
    #[inline(always)]
    fn select(m: Ms, a: Self, b: Self) -> Self {
        let mut out = b.0;
        for ((o, &x), &m) in out.iter_mut().zip(&a.0).zip(&m.0) {
            *o = (x & m) | (*o & !m);
        }
        I32s(out)
    }
    #[inline(always)]
    fn all(m: Ms) -> bool {
        m.0.iter().fold(-1, |a, &b| a & b) == -1
    }
    #[inline(always)]
    fn any(m: Ms) -> bool {
        m.0.iter().fold(0, |a, &b| a | b) != 0
    }
    #[inline(always)]
    fn lookup64(self, t: &Table64) -> Self {
        I32s(map1(self.0, |i| t.0[i as usize & 63]))
    }
    #[inline(always)]
    fn gather16(self, t: &Table16) -> Self {
        I32s(map1(self.0, |i| t.get(i)))
    }
}

impl FloatLanes for F32s {
    type I = I32s;
    const N: usize = N;
    #[inline(always)]
    fn splat(x: f32) -> Self {
        F32s([x; N])
    }
    #[inline(always)]
    fn load(s: &[f32], i: usize) -> Self {
        F32s(s[i..i + N].try_into().unwrap())
    }
    #[inline(always)]
    fn store(self, d: &mut [f32], i: usize) {
        d[i..i + N].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        F32s(map2(self.0, o.0, |a, b| a + b))
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        F32s(map2(self.0, o.0, |a, b| a - b))
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        F32s(map2(self.0, o.0, |a, b| a * b))
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        F32s(map2(self.0, o.0, |a, b| a / b))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F32s(map1(self.0, f32::sqrt))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Ms {
        mask(map2(self.0, o.0, |a, b| a > b))
    }
    #[inline(always)]
    fn select(m: Ms, a: Self, b: Self) -> Self {
        F32s::from_bits(I32s::select(m, a.to_bits(), b.to_bits()))
    }
    #[inline(always)]
    fn to_bits(self) -> I32s {
        I32s(map1(self.0, |x| x.to_bits() as i32))
    }
    #[inline(always)]
    fn from_bits(i: I32s) -> Self {
        F32s(map1(i.0, |x| f32::from_bits(x as u32)))
    }
}
