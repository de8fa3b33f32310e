//! The exact fast path: the golden model's datapath (crates/fixed, crates/shading), re-expressed
//! in 32-bit lanes over a batch of surface objects that share one set of loaded lights, at
//! every SIMD level (`crate::simd`).
//!
//! Every step below names the golden function it reproduces; `tests/exact.rs` checks the
//! outputs bit for bit on random and recorded streams, at every level the CPU has. The range
//! rules that keep each step inside 32 bits, so that the lanes' wrapping arithmetic equals the
//! golden model's i64 arithmetic:
//!
//! 1. Vectors have at most 15 bits and a sign (`vector_int_bits + vector_frac_bits <= 15`): a
//!    component is a signed 16-bit half, so dot products are `vpmaddwd` pairs.
//! 2. `k` and `I` (at most 1.0 = 2^bits) are below 2^15: their product is one `vpmaddwd`; the
//!    triple product `k·I·d` fits 31 bits (`coefficient + light_intensity + dot bits <= 31`).
//! 3. The exponent unit's `m·λ` fits 31 bits (`(2^exponent_bits - 1)·dot_bits·2^frac_bits`).
//! 4. A loaded `L` or `H` of the simple version meets the unnormalized `N` (each component
//!    down to `-2^15`): each component at most [`Layout::max_loaded`] in magnitude, so that the
//!    three products sum inside i32; otherwise the golden model shades (`Lights::new`). In the
//!    version including normalization `N` is normalized first (length about 2^fv, its three
//!    components summing to at most √3 of it), so any loaded vector in range fits.
//!
//! `Layout::new` checks 1-3 once per profile, `Lights::new` rule 4 per loaded light; outside
//! them the caller uses the golden model.

use crate::lanes::{Lanes, Table64, MAX_LANES};
use crate::simd::{Isa, Kernel, Simd};
use proof_fixed::{Profile, Table, Units};
use proof_stream::{Highlight, LightData, ProcessorVersion};

/// A table in lane form: per segment one 32-bit word, the slope in the high half and the
/// base in the low half, padded to 64 entries: one register lookup serves both.
#[derive(Debug, Clone)]
struct LaneTable {
    packed: Table64,
    rbits: i32,
}

impl LaneTable {
    /// One table, or the two parity tables of 1/sqrt side by side. `None` if the entries do
    /// not pack into 16-bit halves or `slope * r` could leave 32 bits.
    fn new(tables: &[&Table]) -> Option<LaneTable> {
        let per = tables[0].base.len();
        if per * tables.len() > 64 {
            return None;
        }
        let rbits = (tables[0].frac_bits - tables[0].index_bits) as i32;
        let mut packed = Table64([0; 64]);
        for (k, t) in tables.iter().enumerate() {
            for (j, (&b, &sl)) in t.base.iter().zip(&t.slope).enumerate() {
                if !(0..=0xffff).contains(&b)
                    || !(-0x8000..=0x7fff).contains(&sl)
                    || ((sl.unsigned_abs() as u64) << rbits) >= 1 << 30
                {
                    return None;
                }
                packed.0[k * per + j] = (sl << 16) | b;
            }
        }
        Some(LaneTable { packed, rbits })
    }

    /// `Table::lookup`: `base[i] + round_half_up(slope[i] * r, rbits)` at index `i = hi | f >> rbits`.
    #[inline(always)]
    fn lookup<V: Lanes>(&self, f: V, hi: V) -> V {
        let i = f.srl(V::splat(self.rbits)).add(hi);
        let r = f.and(V::splat((1 << self.rbits) - 1));
        let half = V::splat((1 << self.rbits) >> 1);
        let e = i.lookup64(&self.packed);
        let (base, slope) = (e.and(V::splat(0xffff)), e.sra(V::splat(16)));
        base.add(slope.mul(r).add(half).sra(V::splat(self.rbits)))
    }
}

/// The profile's widths as lane constants, and its tables.
#[derive(Debug, Clone)]
pub struct Layout {
    fv: i32,
    fd: i32,
    ft: i32,
    vec_lo: i32,
    vec_hi: i32,
    one_d: i32,
    one_b: i32,
    dot_shift: i32,
    term_shift: i32,
    rsqrt: LaneTable,
    rsqrt_odd_offset: i32,
    /// The vector format is exactly 16 signed bits: its saturating adder and subtracter are
    /// `vpaddsw` / `vpsubsw` on packed pairs.
    vec16: bool,
    log: LaneTable,
    exp: LaneTable,
    /// Rule 4: the largest loaded component the simple version's dot products take.
    max_loaded: i32,
}

impl Layout {
    /// The lane layout of `profile`, or `None` where a step would not fit 32-bit lanes (such
    /// profiles run on the golden model).
    pub fn new(profile: &Profile) -> Option<Layout> {
        let f = &profile.formats;
        let ft = profile.tables.frac_bits;
        let fits = f.vector_int_bits + f.vector_frac_bits <= 15
            && ft >= f.vector_frac_bits
            && ft >= f.dot_bits
            && ft + 15 - f.vector_frac_bits < 31
            && ft <= 30
            && f.coefficient_bits + f.light_intensity_bits + f.dot_bits <= 31
            // k and I (at most 1.0 = 2^bits) below 2^15: their product is one `vpmaddwd`.
            && f.coefficient_bits <= 14
            && f.light_intensity_bits <= 14
            && f.intensity_bits <= 29
            && (((1u64 << f.exponent_bits) - 1) * ((f.dot_bits as u64) << ft)) < (1 << 31);
        if !fits {
            return None;
        }
        let u = Units::new(profile);
        Some(Layout {
            fv: f.vector_frac_bits as i32,
            fd: f.dot_bits as i32,
            ft: ft as i32,
            vec_lo: -(1 << (f.vector_int_bits + f.vector_frac_bits)),
            vec_hi: (1 << (f.vector_int_bits + f.vector_frac_bits)) - 1,
            one_d: 1 << f.dot_bits,
            one_b: 1 << f.intensity_bits,
            dot_shift: (2 * f.vector_frac_bits - f.dot_bits) as i32,
            term_shift: (f.coefficient_bits + f.light_intensity_bits + f.dot_bits
                - f.intensity_bits) as i32,
            rsqrt: LaneTable::new(&[&u.rsqrt.even, &u.rsqrt.odd])?,
            rsqrt_odd_offset: u.rsqrt.even.base.len() as i32,
            vec16: f.vector_int_bits + f.vector_frac_bits == 15,
            log: LaneTable::new(&[&u.exponent.log])?,
            exp: LaneTable::new(&[&u.exponent.exp])?,
            // |n_c| <= 2^(vi+vf) (the format's most negative value): three products of
            // magnitude at most 2^(vi+vf)·a must sum to at most i32::MAX.
            max_loaded: (i32::MAX as i64 / (3i64 << (f.vector_int_bits + f.vector_frac_bits)))
                as i32,
        })
    }

    /// Rule 4: the largest component magnitude of a loaded `L` or `H` that the lanes shade
    /// with the simple version's unnormalized `N` (21845 for 16-bit vectors).
    pub fn max_loaded(&self) -> i32 {
        self.max_loaded
    }

    /// `v·v`, its leading one `e` and the `ft`-bit mantissa below it (`round::msb`,
    /// `round::mantissa`); `s` is non-negative as an unsigned 32-bit value.
    #[inline(always)]
    fn leading<V: Lanes>(&self, s: V) -> (V, V) {
        let e = V::splat(31).sub(s.lzcnt());
        let rest = s.sub(V::splat(1).sll(e));
        let mant = rest.sll(V::splat(31).sub(e)).srl(V::splat(31 - self.ft));
        (e, mant)
    }

    /// `Vector::saturating` of a raw sum.
    #[inline(always)]
    fn clamp_vec<V: Lanes>(&self, x: V) -> V {
        x.max(V::splat(self.vec_lo)).min(V::splat(self.vec_hi))
    }

    /// `RsqrtUnit::normalize`.
    #[inline(always)]
    pub(crate) fn normalize<V: Lanes>(&self, v: [V; 3]) -> [V; 3] {
        let s = v[0].mul(v[0]).add(v[1].mul(v[1])).add(v[2].mul(v[2]));
        self.normalize_sq(v, s)
    }

    /// `RsqrtUnit::normalize` of a vector packed by [`pack_lanes`] (its `v·v` by two
    /// `vpmaddwd`, the same wrapping sum), returning the components as lanes.
    #[inline(always)]
    fn normalize_packed<V: Lanes>(&self, p: [V; 2]) -> [V; 3] {
        let s = p[0].madd16(p[0]).add(p[1].madd16(p[1]));
        self.normalize_sq(unpack_lanes(p), s)
    }

    /// [`Layout::normalize`] of `v` whose `v·v` (as the golden model's wrapping i32 sum) is `s`.
    #[inline(always)]
    fn normalize_sq<V: Lanes>(&self, v: [V; 3], s: V) -> [V; 3] {
        let zero = s.eq(V::splat(0));
        let (e, mant) = self.leading(s);
        let parity = e.and(V::splat(1)).mul(V::splat(self.rsqrt_odd_offset));
        let t = self.rsqrt.lookup(mant, parity);
        // shift = frac_bits + floor(e/2) - vector_frac_bits >= 0 (Layout::new: ft >= fv)
        let shift = V::splat(self.ft - self.fv).add(e.sra(V::splat(1)));
        let half = V::splat(1).sll(shift).srl(V::splat(1));
        // No closures or `array::map` in the kernel: LLVM does not inline them into the
        // AVX-512 function, and the intrinsics inside them then become calls.
        let u = [
            self.clamp_vec(v[0].mul(t).add(half).sra(shift)),
            self.clamp_vec(v[1].mul(t).add(half).sra(shift)),
            self.clamp_vec(v[2].mul(t).add(half).sra(shift)),
        ];
        if !V::any(zero) {
            return u; // no zero vector among the lanes (nearly always)
        }
        let z = V::splat(0);
        [
            V::select(zero, z, u[0]),
            V::select(zero, z, u[1]),
            V::select(zero, z, u[2]),
        ]
    }

    /// `Vector::dot` then `Dot::clamp_round`.
    #[inline(always)]
    pub(crate) fn dot<V: Lanes>(&self, n: &[V; 3], a: &[V; 3]) -> V {
        self.round_dot(n[0].mul(a[0]).add(n[1].mul(a[1])).add(n[2].mul(a[2])))
    }

    /// [`Layout::dot`] of vectors packed by [`pack_lanes`]: two `vpmaddwd`, the same wrapping
    /// sum `(n0·a0 + n1·a1) + n2·a2` of exact 32-bit products.
    #[inline(always)]
    fn dot_packed<V: Lanes>(&self, n: &[V; 2], a: &[V; 2]) -> V {
        self.round_dot(n[0].madd16(a[0]).add(n[1].madd16(a[1])))
    }

    /// `Dot::clamp_round` of an exact dot product.
    #[inline(always)]
    fn round_dot<V: Lanes>(&self, x: V) -> V {
        // `x <= 0` gives 0: then `x + half < 2^shift`, so the shifted sum is 0 or negative.
        x.add(V::splat(1 << (self.dot_shift - 1)))
            .sra(V::splat(self.dot_shift))
            .min(V::splat(self.one_d))
            .max(V::splat(0))
    }

    /// `ExponentUnit::pow`.
    #[inline(always)]
    pub(crate) fn pow<V: Lanes>(&self, d: V, m: V) -> V {
        let one = V::splat(self.one_d);
        let (e, mant) = self.leading(d);
        let l = self.log.lookup(mant, V::splat(0));
        let lambda = V::splat(self.fd)
            .sub(e)
            .sll(V::splat(self.ft))
            .sub(l)
            .max(V::splat(0));
        let y = m.mul(lambda);
        let n = y.sra(V::splat(self.ft));
        let g = y.and(V::splat((1 << self.ft) - 1));
        let x = self.exp.lookup(g, V::splat(0));
        let shift = n.add(V::splat(self.ft - self.fd)).min(V::splat(31));
        let half = V::splat(1).sll(shift).srl(V::splat(1));
        let r = x.add(half).sra(shift).min(one);
        let r = V::select(n.gt(V::splat(self.fd + 1)), V::splat(0), r);
        let r = V::select(m.eq(V::splat(0)), one, V::select(d.ge_u(one), one, r));
        V::select(d.eq(V::splat(0)), V::splat(0), r)
    }

    /// `Intensity::term` then `Intensity::sat_add`, for one channel: `ki` is `k·I`.
    #[inline(always)]
    fn accumulate<V: Lanes>(&self, acc: V, ki: V, dx: V) -> V {
        let t = ki
            .mul(dx)
            .add(V::splat(1 << (self.term_shift - 1)))
            .srl(V::splat(self.term_shift));
        acc.add(t).min_u(V::splat(self.one_b))
    }
}

/// A vector's components (each within 16 signed bits: `Layout::new` checks the format) as two
/// lanes of 16-bit pairs: `(c0, c1)` and `(c2, 0)`.
#[inline(always)]
fn pack_lanes<V: Lanes>(v: &[V; 3]) -> [V; 2] {
    let lo = V::splat(0xffff);
    [v[0].and(lo).add(v[1].sll(V::splat(16))), v[2].and(lo)]
}

/// The components of a vector packed by [`pack_lanes`], sign-extended.
#[inline(always)]
fn unpack_lanes<V: Lanes>(p: [V; 2]) -> [V; 3] {
    let s16 = V::splat(16);
    [
        p[0].sll(s16).sra(s16),
        p[0].sra(s16),
        p[1].sll(s16).sra(s16),
    ]
}

/// [`pack_lanes`] of one vector.
fn pack(v: [i32; 3]) -> [i32; 2] {
    pack_lanes(&v)
}

/// One loaded light pair in lane form.
#[derive(Debug, Clone, Copy)]
enum PairLight {
    Directional {
        /// `L` and `H` packed for `Layout::dot_packed`.
        l: [i32; 2],
        h: [i32; 2],
    },
    Positional {
        p: [i32; 3],
        e: [i32; 3],
        /// `P_p` and `E` packed for the 16-bit adders.
        pp: [i32; 2],
        ep: [i32; 2],
        half: bool,
    },
}

/// The lights of a batch: processor 0's `I_a` and each loaded pair.
#[derive(Debug, Clone)]
pub struct Lights {
    ambient: Option<[i32; 3]>,
    /// (bit of the lit mask, intensity, light) per loaded pair.
    pairs: Vec<(u32, [i32; 3], PairLight)>,
    normalizing: bool,
}

impl Lights {
    /// `slots[0]` is the ambient slot, `slots[l]` light pair `l`. `None` where a loaded vector
    /// would push a dot product out of 32 bits (rule 4: only possible with the unnormalized `N`
    /// of the simple version and a long loaded `L` or `H`), or with more than 64 pairs.
    pub fn new(
        lay: &Layout,
        version: ProcessorVersion,
        slots: &[Option<LightData>],
    ) -> Option<Lights> {
        if slots.len() > 65 {
            return None;
        }
        let normalizing = version == ProcessorVersion::Normalizing;
        let mut lights = Lights {
            ambient: None,
            pairs: Vec::new(),
            normalizing,
        };
        let short = |v: [i32; 3]| normalizing || v.iter().all(|c| c.abs() <= lay.max_loaded);
        for (slot, l) in slots.iter().enumerate() {
            let Some(l) = l else { continue };
            let i = l.intensity().map(|x| x.0 as i32);
            match *l {
                LightData::Ambient { .. } => lights.ambient = Some(i),
                LightData::Directional {
                    direction,
                    highlight,
                    ..
                } => {
                    let (l, h) = (direction.raw(), highlight.raw());
                    if !short(l) || !short(h) {
                        return None;
                    }
                    lights.pairs.push((
                        slot as u32 - 1,
                        i,
                        PairLight::Directional {
                            l: pack(l),
                            h: pack(h),
                        },
                    ));
                }
                LightData::Positional {
                    position,
                    eye,
                    highlight,
                    ..
                } => {
                    let half = highlight == Highlight::Half;
                    lights.pairs.push((
                        slot as u32 - 1,
                        i,
                        PairLight::Positional {
                            p: position.raw(),
                            e: eye.raw(),
                            pp: pack(position.raw()),
                            ep: pack(eye.raw()),
                            half,
                        },
                    ));
                }
            }
        }
        Some(lights)
    }
}

/// Surface objects in structure-of-arrays form (raw values widened to i32), and where the
/// shaded intensities go.
#[derive(Debug, Clone, Default)]
pub struct Surfaces {
    pub normal: [Vec<i32>; 3],
    pub point: [Vec<i32>; 3],
    pub ka: [Vec<i32>; 3],
    pub kd: [Vec<i32>; 3],
    pub ks: [Vec<i32>; 3],
    pub m: Vec<i32>,
    /// Bit `l-1` of the 64-bit word (low half, high half) set where light pair `l` reaches
    /// the object (its shadow counter is 0).
    pub lit: [Vec<i32>; 2],
}

impl Surfaces {
    pub fn len(&self) -> usize {
        self.m.len()
    }
    pub fn is_empty(&self) -> bool {
        self.m.is_empty()
    }
    /// Every column of the structure of arrays.
    fn columns(&mut self) -> impl Iterator<Item = &mut Vec<i32>> {
        self.normal
            .iter_mut()
            .chain(&mut self.point)
            .chain(&mut self.ka)
            .chain(&mut self.kd)
            .chain(&mut self.ks)
            .chain(&mut self.lit)
            .chain([&mut self.m])
    }
    /// Room for `n` more surfaces.
    pub fn reserve(&mut self, n: usize) {
        self.columns().for_each(|v| v.reserve(n));
    }
    pub fn clear(&mut self) {
        self.columns().for_each(Vec::clear);
    }
    pub fn push(&mut self, s: &proof_stream::Surface, lit: u64) {
        let (n, p) = (s.normal.raw(), s.point.raw());
        for c in 0..3 {
            self.normal[c].push(n[c]);
            self.point[c].push(p[c]);
            self.ka[c].push(s.material.ka[c].0 as i32);
            self.kd[c].push(s.material.kd[c].0 as i32);
            self.ks[c].push(s.material.ks[c].0 as i32);
        }
        self.m.push(s.material.m as i32);
        self.lit[0].push(lit as u32 as i32);
        self.lit[1].push((lit >> 32) as u32 as i32);
    }
}

/// Shade objects `i..i + V::N` of `s` into `out[i - base..]` (the pipeline of equation (5)).
#[inline(always)]
fn shade_lanes<V: Lanes>(
    lay: &Layout,
    lights: &Lights,
    s: &Surfaces,
    i: usize,
    out: &mut [[i32; 3]],
    base: usize,
) {
    let mut n = V::load3(&s.normal, i);
    // Processor 0: normalize N (version including normalization), then k_a·I_a.
    if lights.normalizing {
        n = lay.normalize(n);
    }
    let mut acc = [V::splat(0); 3];
    if let Some(ia) = lights.ambient {
        let ka = V::load3(&s.ka, i);
        for c in 0..3 {
            acc[c] = lay.accumulate(acc[c], ka[c].madd16(V::splat(ia[c])), V::splat(lay.one_d));
        }
    }
    if lights.pairs.is_empty() {
        return store(acc, out, i - base);
    }
    let (p, kd, ks, m) = (
        V::load3(&s.point, i),
        V::load3(&s.kd, i),
        V::load3(&s.ks, i),
        V::load(&s.m, i),
    );
    let lit_words = [V::load(&s.lit[0], i), V::load(&s.lit[1], i)];
    let n_packed = pack_lanes(&n);
    let p_packed = pack_lanes(&p);
    for &(bit, intensity, light) in &lights.pairs {
        // The pair's shadow counter: lanes inside a shadow polyhedron keep I_in.
        let word = lit_words[(bit / 32) as usize];
        let lit = word.bit(bit % 32);
        if !V::any(lit) {
            continue; // every lane in this pair's shadow: I_in passes unchanged
        }
        // A of Table 2 for the diffuse (2l-1) and the specular (2l) processor.
        let (d, d_s) = match light {
            PairLight::Directional { l, h } => {
                let (l, h) = (
                    [V::splat(l[0]), V::splat(l[1])],
                    [V::splat(h[0]), V::splat(h[1])],
                );
                (lay.dot_packed(&n_packed, &l), lay.dot_packed(&n_packed, &h))
            }
            PairLight::Positional {
                pp,
                ep,
                half: false,
                ..
            } if lay.vec16 => {
                // `P_p - P` and `E + (P_p - P)` by the saturating 16-bit subtracter and adder
                // on packed pairs: the vector adder's saturation is the 16-bit one.
                let (pp, ep) = (
                    [V::splat(pp[0]), V::splat(pp[1])],
                    [V::splat(ep[0]), V::splat(ep[1])],
                );
                let v = [pp[0].subs16(p_packed[0]), pp[1].subs16(p_packed[1])];
                let w = [ep[0].adds16(v[0]), ep[1].adds16(v[1])];
                let (l, h) = (lay.normalize_packed(v), lay.normalize_packed(w));
                (lay.dot(&n, &l), lay.dot(&n, &h))
            }
            PairLight::Positional { p: pp, e, half, .. } => {
                let pp = V::splat3(pp);
                let v = [
                    lay.clamp_vec(pp[0].sub(p[0])),
                    lay.clamp_vec(pp[1].sub(p[1])),
                    lay.clamp_vec(pp[2].sub(p[2])),
                ];
                let l = lay.normalize(v);
                let w_in = if half { l } else { v };
                let e = V::splat3(e);
                let w = [
                    lay.clamp_vec(e[0].add(w_in[0])),
                    lay.clamp_vec(e[1].add(w_in[1])),
                    lay.clamp_vec(e[2].add(w_in[2])),
                ];
                (lay.dot(&n, &l), lay.dot(&n, &lay.normalize(w)))
            }
        };
        let dm = lay.pow(d_s, m);
        let all = V::all(lit);
        for c in 0..3 {
            let i_c = V::splat(intensity[c]);
            let after = lay.accumulate(
                lay.accumulate(acc[c], kd[c].madd16(i_c), d),
                ks[c].madd16(i_c),
                dm,
            );
            acc[c] = if all {
                after
            } else {
                V::select(lit, after, acc[c])
            };
        }
    }
    store(acc, out, i - base)
}

#[inline(always)]
fn store<V: Lanes>(acc: [V; 3], out: &mut [[i32; 3]], i: usize) {
    let mut tmp = [[0i32; MAX_LANES]; 3];
    for c in 0..3 {
        acc[c].store(&mut tmp[c], 0);
    }
    for k in 0..V::N {
        out[i + k] = [tmp[0][k], tmp[1][k], tmp[2][k]];
    }
}

/// Shade objects `start..start + out.len()` of `s` into `out` at the active SIMD level
/// ([`Simd::active`]).
pub fn shade(lay: &Layout, lights: &Lights, s: &Surfaces, start: usize, out: &mut [[i32; 3]]) {
    shade_at(Simd::active(), lay, lights, s, start, out)
}

/// As [`shade`], at the level `simd`: whole vectors of its lanes, the rest one at a time;
/// identical results at every level.
pub fn shade_at(
    simd: Simd,
    lay: &Layout,
    lights: &Lights,
    s: &Surfaces,
    start: usize,
    out: &mut [[i32; 3]],
) {
    assert!(start + out.len() <= s.len());
    simd.dispatch(ExactKernel {
        lay,
        lights,
        s,
        start,
        out,
    })
}

struct ExactKernel<'a> {
    lay: &'a Layout,
    lights: &'a Lights,
    s: &'a Surfaces,
    start: usize,
    out: &'a mut [[i32; 3]],
}

impl Kernel for ExactKernel<'_> {
    type Output = ();
    #[inline(always)]
    fn run<S: Isa>(self) {
        let ExactKernel {
            lay,
            lights,
            s,
            start,
            out,
        } = self;
        let end = start + out.len();
        let mut i = start;
        while i + S::I::N <= end {
            shade_lanes::<S::I>(lay, lights, s, i, out, start);
            i += S::I::N;
        }
        while i < end {
            shade_lanes::<i32>(lay, lights, s, i, out, start);
            i += 1;
        }
    }
}
