//! Lane vectors: one kernel source, every SIMD level. [`Lanes`] holds 32-bit integers,
//! [`FloatLanes`] f32; each level implements both (`avx512`, `avx2`, `neon`, `portable`), and
//! the scalar `i32` / `f32` implementations serve the tails shorter than a vector.
//!
//! Every operation is defined on the bit pattern, the same on every implementation: the exact
//! kernels need the golden model's i64 arithmetic only within the fast path's range limits
//! (`exact::Layout::new`, `exact::Lights::new`), where products and sums never leave 32 bits;
//! the float operations are IEEE single precision, rounded once each (no fused multiply-add:
//! the levels without one must give the same bits).
//!
//! The vector types are private to the crate and made only inside `Simd::dispatch` (the rules
//! of `crate::simd`): a type that issues a level's instructions cannot exist on a CPU without it.

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(target_arch = "aarch64")]
mod neon;
mod portable;

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::Avx2;
#[cfg(target_arch = "x86_64")]
pub(crate) use avx512::Avx512;
#[cfg(target_arch = "aarch64")]
pub(crate) use neon::Neon;
pub(crate) use portable::Portable;

/// The widest vector of any level, in lanes (the size of the kernels' staging buffers).
pub(crate) const MAX_LANES: usize = 16;

/// Per-lane boolean mask.
pub(crate) trait Mask: Copy {}

impl Mask for bool {}

pub(crate) trait Lanes: Copy {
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
    fn or(self, o: Self) -> Self;
    fn min(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    fn min_u(self, o: Self) -> Self;
    /// Leading zeros of the unsigned lane (32 for 0).
    fn lzcnt(self) -> Self;
    /// [`Lanes::lzcnt`] of a lane below 2^24, cheaper where the count is emulated; callers
    /// pass no other lanes (their result differs between levels).
    #[inline(always)]
    fn lzcnt24(self) -> Self {
        self.lzcnt()
    }
    fn eq(self, o: Self) -> Self::M;
    fn gt(self, o: Self) -> Self::M;
    fn select(m: Self::M, a: Self, b: Self) -> Self;
    /// Whether every lane of `m` is set.
    fn all(m: Self::M) -> bool;
    /// Whether any lane of `m` is set.
    fn any(m: Self::M) -> bool;
    /// Lanes of `t` at the indices `self & 63`.
    fn lookup64(self, t: &Table64) -> Self;
    /// Lanes of `t` at the indices `(self >> 27) + 32·(hi < 0)`: the top five bits of each
    /// lane, in the upper half where `hi` is negative (an index whose bits are already at the
    /// top of a lane and a sign, which AVX2's blends read without extracting them).
    #[inline(always)]
    fn lookup64_top(self, hi: Self, t: &Table64) -> Self {
        let upper = hi.sra(Self::splat(31)).and(Self::splat(32));
        self.srl(Self::splat(27)).or(upper).lookup64(t)
    }
    /// Entries of `t` at the indices `self`, each clamped to `0..=t.last()` (a table of any
    /// length in memory: a gather).
    fn gather16(self, t: &Table16) -> Self;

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
    /// Whether bit `b` (in `0..32`) of each lane is set.
    #[inline(always)]
    fn bit(self, b: u32) -> Self::M {
        let m = Self::splat(1 << b);
        self.and(m).eq(m)
    }
}

/// Lane vectors of f32 (IEEE single precision, each operation rounded once), with the integer
/// lanes of the same width for bit manipulation and masks.
pub(crate) trait FloatLanes: Copy {
    type I: Lanes;
    const N: usize;
    fn splat(x: f32) -> Self;
    fn load(s: &[f32], i: usize) -> Self;
    fn store(self, d: &mut [f32], i: usize);
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    fn sqrt(self) -> Self;
    /// Ordered `self > o` (false where either is NaN).
    fn gt(self, o: Self) -> <Self::I as Lanes>::M;
    fn select(m: <Self::I as Lanes>::M, a: Self, b: Self) -> Self;
    /// `a` where `m` is set, +0.0 elsewhere: [`FloatLanes::select`] with 0, one AND where
    /// the mask is whole lanes.
    #[inline(always)]
    fn keep(m: <Self::I as Lanes>::M, a: Self) -> Self {
        Self::select(m, a, Self::splat(0.0))
    }
    fn to_bits(self) -> Self::I;
    fn from_bits(i: Self::I) -> Self;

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
}

/// `op` on the signed 16-bit halves of two lanes, repacked.
#[inline(always)]
fn halves16(a: i32, b: i32, op: fn(i16, i16) -> i16) -> i32 {
    let lo = op(a as i16, b as i16) as u16 as u32;
    let hi = op((a >> 16) as i16, (b >> 16) as i16) as u16 as u32;
    (lo | hi << 16) as i32
}

/// [`Lanes::madd16`] of one lane.
#[inline(always)]
fn madd16(a: i32, b: i32) -> i32 {
    let (a, b) = (a as u32, b as u32);
    let lo = (a as u16 as i16 as i32) * (b as u16 as i16 as i32);
    let hi = ((a >> 16) as u16 as i16 as i32) * ((b >> 16) as u16 as i16 as i32);
    lo.wrapping_add(hi) // (only -2^15 · -2^15 twice leaves i32, and wraps as vpmaddwd)
}

/// A 64-entry table of i32, aligned for loading as whole registers of any level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C, align(64))]
pub struct Table64(pub [i32; 64]);

/// A table of unsigned 16-bit entries of any length, for [`Lanes::gather16`]. One entry of
/// padding follows the last, so that a 32-bit gather at a 16-bit index stays inside the table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Table16(Box<[u16]>);

impl Table16 {
    /// `entries` (at least one, fewer than 2^31).
    pub fn new(entries: &[u16]) -> Table16 {
        assert!(!entries.is_empty() && entries.len() < i32::MAX as usize);
        let mut v = Vec::with_capacity(entries.len() + 1);
        v.extend_from_slice(entries);
        v.push(0);
        Table16(v.into_boxed_slice())
    }
    /// The last index (the gathers clamp to it).
    #[inline(always)]
    pub fn last(&self) -> i32 {
        self.0.len() as i32 - 2
    }
    /// The entry at `i` clamped to the table: one lane of [`Lanes::gather16`].
    #[inline(always)]
    pub fn get(&self, i: i32) -> i32 {
        self.0[i.clamp(0, self.last()) as usize] as i32
    }
    /// The entries and the padding after them (what the x86 gathers read).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(crate) fn padded(&self) -> &[u16] {
        &self.0
    }
}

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
        madd16(self, o)
    }
    // Counts outside 0..32 (as unsigned) behave as the variable shifts of AVX2 and AVX-512
    // do: 0, or the sign for the arithmetic shift. The kernel relies on it only in lanes it
    // discards (a zero length has no leading one), but every level must compute the same.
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
    fn or(self, o: i32) -> i32 {
        self | o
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
    #[inline(always)]
    fn gather16(self, t: &Table16) -> i32 {
        t.get(self)
    }
}

impl FloatLanes for f32 {
    type I = i32;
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
    fn store(self, d: &mut [f32], i: usize) {
        d[i] = self;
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
    fn to_bits(self) -> i32 {
        f32::to_bits(self) as i32
    }
    #[inline(always)]
    fn from_bits(i: i32) -> f32 {
        f32::from_bits(i as u32)
    }
}

#[cfg(test)]
mod tests {
    //! Every level's primitives against the scalar definitions, lane by lane, on the values
    //! where implementations part: 0, ±1, the ends of i32 and of 16-bit halves, powers of two
    //! and their neighbours, runs of ones (the leading-zero count's rounding), and shift
    //! counts of 31, 32 and beyond.
    use super::*;
    use crate::simd::{Isa, Kernel, Simd};

    fn values() -> Vec<i32> {
        let mut v = vec![
            0,
            1,
            -1,
            i32::MIN,
            i32::MAX,
            0x7fff,
            -0x8000,
            0x8000,
            0xffff,
        ];
        for k in 0..32 {
            let p = 1u32 << k;
            v.extend(
                [p, p.wrapping_sub(1), p.wrapping_add(1), !p, u32::MAX >> k].map(|x| x as i32),
            );
        }
        for c in [31, 32, 33, 63, 64, 255, 256] {
            v.extend([c, -c]);
        }
        // A fixed xorshift sequence for the rest.
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            v.push(s as i32);
        }
        v
    }

    /// Each binary integer operation on every pair of `a` and `b` (lane-aligned), as lanes.
    struct Ops<'a> {
        a: &'a [i32],
        b: &'a [i32],
    }

    const OPS: [&str; 24] = [
        "add",
        "sub",
        "mul",
        "madd16",
        "subs16",
        "adds16",
        "sra",
        "srl",
        "sll",
        "and",
        "or",
        "min",
        "max",
        "min_u",
        "lzcnt",
        "eq",
        "gt",
        "lookup64",
        "bit0",
        "bit17",
        "bit31",
        "lzcnt24",
        "gather16",
        "lookup64_top",
    ];

    /// The tables the lookups read: distinct entries, the 16-bit one with high bits set (the
    /// gathers must mask the next entry off) and shorter than the indices, so that they clamp.
    fn tables() -> (Table64, Table16) {
        let mut t = Table64([0; 64]);
        for (k, e) in t.0.iter_mut().enumerate() {
            *e = (k as i32 * 0x0101_0101) ^ 0x5a5a_0000;
        }
        let t16: Vec<u16> = (0..700u32)
            .map(|k| ((k * 0x9e37) ^ 0xa5a5) as u16)
            .collect();
        (t, Table16::new(&t16))
    }

    #[inline(always)]
    fn apply<V: Lanes>(op: usize, a: V, b: V, t: &Table64, t16: &Table16) -> V {
        let one = V::splat(1);
        let zero = V::splat(0);
        match op {
            0 => a.add(b),
            1 => a.sub(b),
            2 => a.mul(b),
            3 => a.madd16(b),
            4 => a.subs16(b),
            5 => a.adds16(b),
            6 => a.sra(b),
            7 => a.srl(b),
            8 => a.sll(b),
            9 => a.and(b),
            10 => a.or(b),
            11 => a.min(b),
            12 => a.max(b),
            13 => a.min_u(b),
            14 => a.lzcnt(),
            15 => V::select(a.eq(b), one, zero),
            16 => V::select(a.gt(b), one, zero),
            17 => a.lookup64(t),
            18 => V::select(a.bit(0), one, zero),
            19 => V::select(a.bit(17), one, zero),
            20 => V::select(a.bit(31), one, zero),
            21 => a.and(V::splat(0xff_ffff)).lzcnt24(),
            // Indices from -100 to 923 into 700 entries.
            22 => a.and(V::splat(0x3ff)).sub(V::splat(100)).gather16(t16),
            _ => a.lookup64_top(b, t),
        }
    }

    impl Kernel for Ops<'_> {
        type Output = Vec<Vec<i32>>;
        #[inline(always)]
        fn run<S: Isa>(self) -> Vec<Vec<i32>> {
            let (t, t16) = tables();
            let n = S::I::N;
            let mut out = vec![vec![0; self.a.len()]; OPS.len() + 2];
            for (op, o) in out.iter_mut().enumerate() {
                let mut i = 0;
                while i + n <= self.a.len() {
                    let (a, b) = (S::I::load(self.a, i), S::I::load(self.b, i));
                    let r = apply(op, a, b, &t, &t16);
                    r.store(o, i);
                    i += n;
                }
            }
            // any and all of a vector's lanes' bit 0, written to its first lane.
            let mut i = 0;
            while i + n <= self.a.len() {
                let m = S::I::load(self.a, i).bit(0);
                out[OPS.len()][i] = S::I::any(m) as i32;
                out[OPS.len() + 1][i] = S::I::all(m) as i32;
                i += n;
            }
            out
        }
    }

    #[test]
    fn every_levels_integer_lanes_are_the_scalar_definitions() {
        let v = values();
        // Every pair of values, truncated to whole vectors of the widest level.
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for &x in &v {
            for &y in &v {
                a.push(x);
                b.push(y);
            }
        }
        let len = a.len() / MAX_LANES * MAX_LANES;
        a.truncate(len);
        b.truncate(len);
        let want = Simd::new(crate::Level::Portable)
            .unwrap()
            .dispatch(Ops { a: &a, b: &b });
        // The portable level against the scalar impl, lane by lane.
        let (t, t16) = tables();
        for (op, w) in want.iter().take(OPS.len()).enumerate() {
            for i in 0..len {
                let s = apply::<i32>(op, a[i], b[i], &t, &t16);
                assert_eq!(w[i], s, "portable {}({:#x}, {:#x})", OPS[op], a[i], b[i]);
            }
        }
        for simd in Simd::available() {
            let got = simd.dispatch(Ops { a: &a, b: &b });
            let n = match simd.level() {
                crate::Level::Avx512 => 16,
                crate::Level::Avx2 | crate::Level::Portable => 8,
                crate::Level::Neon => 4,
            };
            for i in (0..len).step_by(n) {
                let bits = a[i..i + n].iter().map(|x| x & 1 == 1);
                let (any, all) = (bits.clone().any(|b| b), bits.clone().all(|b| b));
                assert_eq!(got[OPS.len()][i], any as i32, "{} any at {i}", simd.level());
                assert_eq!(
                    got[OPS.len() + 1][i],
                    all as i32,
                    "{} all at {i}",
                    simd.level()
                );
            }
            for (op, (g, w)) in got.iter().zip(&want).take(OPS.len()).enumerate() {
                if let Some(i) = (0..len).find(|&i| g[i] != w[i]) {
                    panic!(
                        "{} {}({:#x}, {:#x}) = {:#x}, the scalar definition {:#x}",
                        simd.level(),
                        OPS[op],
                        a[i],
                        b[i],
                        g[i],
                        w[i]
                    );
                }
            }
            println!("integer lanes agree at {}", simd.level());
        }
    }
}
