//! The float fast path: equations (1)–(3) in f32 lanes at every SIMD level (`crate::simd`), for
//! the renderer's `float` choice and the shading benchmark. It follows
//! `proof_reference::Model::shade` (f64) step for step; `tests/float.rs` bounds the difference.
//!
//! The same bits at every level: each step is one IEEE f32 operation (add, subtract, multiply,
//! divide, square root: correctly rounded on every CPU), in the same order, with no fused
//! multiply-add (a level without one could not follow), and the highlight power `(N·H)^m` is
//! binary powering written once over the lanes ([`pow`]).
//!
//! Past the paper, as `Model::shade` and `proof_reference::light_factor`: a spot light's factor
//! `(−L·D)^s` inside its cone (`−L·D >= cos c`), 0 outside, by the same powering with the
//! light's one exponent ([`pow_uniform`]); distance attenuation `min(1/(k_c + k_l·d + k_q·d²),
//! 1)` with `d = sqrt(v·v)`; the light factor multiplying both terms of its light; and a local
//! viewer's `E = normalize(eye − P)` per sample, with `H = normalize(L + E)` per sample for a
//! directional light.

use crate::lanes::{FloatLanes, Lanes, MAX_LANES};
use crate::simd::{Isa, Kernel, Simd};
use proof_reference::normalize;
use proof_stream::{Highlight, WorldLight};

#[derive(Debug, Clone, Copy)]
enum FloatLight {
    Directional {
        l: [f32; 3],
        h: [f32; 3],
    },
    Positional {
        p: [f32; 3],
        half: bool,
        spot: Option<FloatSpot>,
        attenuation: Option<[f32; 3]>,
    },
}

/// A spot cone: the unit `D`, the integer exponent `s` and `cos c`.
#[derive(Debug, Clone, Copy)]
struct FloatSpot {
    d: [f32; 3],
    s: u32,
    cos: f32,
}

/// Lights in f32, with the directional `L` and `H` prepared once.
#[derive(Debug, Clone)]
pub struct FloatLights {
    ambient: [f32; 3],
    eye: [f32; 3],
    /// Past the paper: a local viewer's eye point.
    viewer: Option<[f32; 3]>,
    /// (intensity, light) per non-ambient light, in the order of the light list.
    pairs: Vec<([f32; 3], FloatLight)>,
    normalize_n: bool,
}

fn f32s(v: [f64; 3]) -> [f32; 3] {
    [v[0] as f32, v[1] as f32, v[2] as f32]
}

impl FloatLights {
    /// `eye` is the constant eye direction; `normalize_n` the version including normalization;
    /// `viewer` a local viewer's eye point (`Model::viewer`), whose `E` replaces `eye`.
    pub fn new(
        lights: &[WorldLight],
        eye: [f64; 3],
        highlight: Highlight,
        normalize_n: bool,
        viewer: Option<[f64; 3]>,
    ) -> FloatLights {
        let e = normalize(eye);
        let mut out = FloatLights {
            ambient: [0.0; 3],
            eye: f32s(e),
            viewer: viewer.map(f32s),
            pairs: Vec::new(),
            normalize_n,
        };
        for l in lights {
            match *l {
                WorldLight::Ambient { intensity } => out.ambient = f32s(intensity),
                WorldLight::Directional {
                    direction,
                    intensity,
                } => {
                    let l = normalize(direction);
                    let h = normalize([l[0] + e[0], l[1] + e[1], l[2] + e[2]]);
                    out.pairs.push((
                        f32s(intensity),
                        FloatLight::Directional {
                            l: f32s(l),
                            h: f32s(h),
                        },
                    ));
                }
                WorldLight::Positional {
                    position,
                    intensity,
                    spot,
                    attenuation,
                } => {
                    let half = highlight == Highlight::Half;
                    // As `light_factor`: a cutoff of 180° is no cone; `s` is an integer.
                    let spot = spot.filter(|s| s.cutoff != 180.0).map(|s| FloatSpot {
                        d: f32s(normalize(s.direction)),
                        s: s.exponent as u32,
                        cos: s.cutoff.to_radians().cos() as f32,
                    });
                    out.pairs.push((
                        f32s(intensity),
                        FloatLight::Positional {
                            p: f32s(position),
                            half,
                            spot,
                            attenuation: attenuation.map(f32s),
                        },
                    ));
                }
            }
        }
        out
    }
}

/// Surface samples in f32 structure-of-arrays form.
#[derive(Debug, Clone, Default)]
pub struct FloatSurfaces {
    pub normal: [Vec<f32>; 3],
    pub point: [Vec<f32>; 3],
    pub ka: [Vec<f32>; 3],
    pub kd: [Vec<f32>; 3],
    pub ks: [Vec<f32>; 3],
    pub m: Vec<i32>,
    /// Bit `i % 32` of column `i / 32` set where the `i`-th non-ambient light reaches the
    /// sample; a light beyond the columns reaches none.
    pub lit: Vec<Vec<i32>>,
}

impl FloatSurfaces {
    pub fn len(&self) -> usize {
        self.m.len()
    }
    pub fn is_empty(&self) -> bool {
        self.m.is_empty()
    }
    /// A sample whose lit mask is `lit` (bit `i`: the `i`-th non-ambient light reaches it; at
    /// most 64 lights, [`FloatSurfaces::push_counters`] for more). `s.m` must be a
    /// non-negative integer (the renderer rounds MTL's `Ns`).
    pub fn push(&mut self, s: &proof_stream::WorldSurface, lit: u64) {
        self.push_words(s, &[lit as u32 as i32, (lit >> 32) as u32 as i32]);
    }
    /// A sample that arrives with the shadow `counters` (one per light of the list, the
    /// ambient light's first and unused): the `i`-th non-ambient light reaches it where
    /// `counters[i + 1]` is 0. Any number of lights.
    pub fn push_counters(&mut self, s: &proof_stream::WorldSurface, counters: &[i32]) {
        let pairs = counters.get(1..).unwrap_or(&[]);
        let fill = |words: &mut [i32]| {
            for (i, &c) in pairs.iter().enumerate() {
                words[i / 32] |= ((c == 0) as i32) << (i % 32);
            }
        };
        // Up to 64 lights (nearly every scene) without an allocation per sample.
        if pairs.len() <= 64 {
            let mut words = [0i32; 2];
            fill(&mut words);
            self.push_words(s, &words);
        } else {
            let mut words = vec![0i32; pairs.len().div_ceil(32)];
            fill(&mut words);
            self.push_words(s, &words);
        }
    }
    fn push_words(&mut self, s: &proof_stream::WorldSurface, words: &[i32]) {
        for c in 0..3 {
            self.normal[c].push(s.normal[c] as f32);
            self.point[c].push(s.point[c] as f32);
            self.ka[c].push(s.ka[c] as f32);
            self.kd[c].push(s.kd[c] as f32);
            self.ks[c].push(s.ks[c] as f32);
        }
        // Columns this sample is the first to need start unlit for the samples before it.
        let rows = self.m.len();
        while self.lit.len() < words.len() {
            self.lit.push(vec![0; rows]);
        }
        for (k, column) in self.lit.iter_mut().enumerate() {
            column.push(words.get(k).copied().unwrap_or(0));
        }
        self.m.push(s.m as i32);
    }
}

/// `1/sqrt(s)`, and 0 for `s = 0` (a zero vector has no direction: it lights nothing).
#[inline(always)]
fn inverse_length<V: FloatLanes>(s: V) -> V {
    V::keep(s.gt(V::splat(0.0)), V::splat(1.0).div(s.sqrt()))
}

#[inline(always)]
fn normalize3<V: FloatLanes>(v: [V; 3]) -> [V; 3] {
    let r = inverse_length(dot3(&v, &v));
    [v[0].mul(r), v[1].mul(r), v[2].mul(r)]
}

#[inline(always)]
fn dot3<V: FloatLanes>(a: &[V; 3], b: &[V; 3]) -> V {
    a[0].mul(b[0]).add(a[1].mul(b[1])).add(a[2].mul(b[2]))
}

/// A power or product below 2^-60 as 0, so that no operand of the powering is subnormal
/// ([`pow`], [`pow_uniform`]). (A function, not a closure: a closure is compiled without the
/// caller's target features.)
#[inline(always)]
fn flush<V: FloatLanes>(v: V) -> V {
    let tiny = V::splat(f32::from_bits((127 - 60) << 23)); // 2^-60
    V::keep(v.gt(tiny), v)
}

/// `x^m` for `x` in `[0, 1]` and the integer lanes `m >= 0` below `2^bits`, by binary
/// powering: `x^(2^b)` by repeated squaring, multiplied in where bit `b` of `m` is set, for
/// `b` from 0 up. `bits` comes from the whole vector, but a lane's result depends only on its
/// own `x` and `m` (the squarings beyond its top bit are not multiplied in), so it is the same
/// at every width. Each multiplication rounds once: the relative error is below
/// `2·bits·2^-24`, against about `m·2^-22` for `exp2(m log2 x)` in f32, and no polynomial's
/// latency sits between the light's dot product and its term. Every power and product below
/// 2^-60 is 0, so that no operand is ever subnormal (whose arithmetic costs x86 cores a
/// hundred cycles) and results below 2^-60 — under 2^-36 of an 8-bit step — are 0.
#[inline(always)]
pub(crate) fn pow<V: FloatLanes>(x: V, m: V::I, bits: u32) -> V {
    let one_bit = V::I::splat(1);
    let mut r = V::splat(1.0);
    let mut p = flush(x);
    let mut rest = m;
    for b in 0..bits {
        r = V::select(rest.and(one_bit).eq(one_bit), flush(r.mul(p)), r);
        if b + 1 < bits {
            rest = rest.srl(one_bit);
            p = flush(p.mul(p));
        }
    }
    r
}

/// [`pow`] of lanes that share one exponent `m`: the same multiplications and flushes in the
/// same order, under scalar control (no per-lane selects), so each lane's bits are [`pow`]'s.
/// The first multiplication into `r = 1` is left out: `1·p` is `p` exactly, and `p` is
/// already flushed.
#[inline(always)]
fn pow_uniform<V: FloatLanes>(x: V, m: u32) -> V {
    if m == 0 {
        return V::splat(1.0);
    }
    // The squarings up to the lowest set bit, then r = p, then one squaring per further bit.
    let low = m.trailing_zeros();
    let mut p = flush(x);
    for _ in 0..low {
        p = flush(p.mul(p));
    }
    let mut r = p;
    let mut rest = m >> low >> 1;
    while rest != 0 {
        p = flush(p.mul(p));
        if rest & 1 == 1 {
            r = flush(r.mul(p));
        }
        rest >>= 1;
    }
    r
}

/// The exponent all of the lanes of `m` share, if they share one.
#[inline(always)]
fn uniform<V: Lanes>(m: V) -> Option<u32> {
    let mut all = [0i32; MAX_LANES];
    m.store(&mut all, 0);
    let first = all[0];
    all[1..V::N]
        .iter()
        .all(|&x| x == first)
        .then_some(first as u32)
}

/// The number of bits of the largest of `m`'s lanes (each non-negative).
#[inline(always)]
fn exponent_bits<V: Lanes>(m: V) -> u32 {
    let mut all = [0i32; MAX_LANES];
    m.store(&mut all, 0);
    32 - all[..V::N].iter().fold(0, |a, &x| a | x).leading_zeros()
}

/// One light pair's constants in lanes, splat once per kernel call (so that the loops read
/// them as memory operands instead of loading and broadcasting scalars per use).
#[derive(Clone, Copy)]
enum LaneLight<V> {
    Directional {
        l: [V; 3],
        h: [V; 3],
    },
    Positional {
        p: [V; 3],
        half: bool,
        spot: Option<LaneSpot<V>>,
        attenuation: Option<[V; 3]>,
    },
}

/// A [`FloatSpot`] in lanes (the exponent stays a scalar: [`pow_uniform`]).
#[derive(Clone, Copy)]
struct LaneSpot<V> {
    d: [V; 3],
    s: u32,
    cos: V,
}

/// One pair of [`LaneLights`]: its lit mask's column and bit (as a lane mask), its intensity
/// and its light.
struct LanePair<V: FloatLanes> {
    column: usize,
    mask: V::I,
    intensity: [V; 3],
    light: LaneLight<V>,
}

/// [`FloatLights`] in lanes.
struct LaneLights<V: FloatLanes> {
    ambient: [V; 3],
    eye: [V; 3],
    viewer: Option<[V; 3]>,
    pairs: Vec<LanePair<V>>,
    /// Per lit column, the bits of every pair in it (a vector all of whose lanes have them
    /// is lit by every pair: the pairs' own tests are skipped).
    need: Vec<V::I>,
}

/// The lit columns a vector keeps in registers (64 light pairs; more load theirs per pair).
const LIT_COLUMNS: usize = 2;

impl<V: FloatLanes> LaneLights<V> {
    #[inline(always)]
    fn new(l: &FloatLights) -> Self {
        let mut pairs = Vec::with_capacity(l.pairs.len());
        let mut need = vec![0u32; l.pairs.len().div_ceil(32)];
        for (bit, &(intensity, light)) in l.pairs.iter().enumerate() {
            need[bit / 32] |= 1 << (bit % 32);
            let light = match light {
                FloatLight::Directional { l, h } => LaneLight::Directional {
                    l: V::splat3(l),
                    h: V::splat3(h),
                },
                FloatLight::Positional {
                    p,
                    half,
                    spot,
                    attenuation,
                } => LaneLight::Positional {
                    p: V::splat3(p),
                    half,
                    // (`match`, not `Option::map`: no closures in the kernel, as in exact.rs.)
                    spot: match spot {
                        Some(sp) => Some(LaneSpot {
                            d: V::splat3(sp.d),
                            s: sp.s,
                            cos: V::splat(sp.cos),
                        }),
                        None => None,
                    },
                    attenuation: attenuation.map(V::splat3),
                },
            };
            let mask = <V::I as Lanes>::splat(1 << (bit % 32));
            pairs.push(LanePair {
                column: bit / 32,
                mask,
                intensity: V::splat3(intensity),
                light,
            });
        }
        LaneLights {
            ambient: V::splat3(l.ambient),
            eye: V::splat3(l.eye),
            viewer: l.viewer.map(V::splat3),
            pairs,
            need: need
                .iter()
                .map(|&m| <V::I as Lanes>::splat(m as i32))
                .collect(),
        }
    }
}

/// Samples `i..i + V::N` into `out[i - base..]`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn shade_lanes<V: FloatLanes>(
    lights: &FloatLights,
    ll: &LaneLights<V>,
    s: &FloatSurfaces,
    lit: &[&[i32]],
    pairs: usize,
    i: usize,
    out: &mut [[f32; 3]],
    base: usize,
    tmp: &mut [[f32; MAX_LANES]; 3],
) {
    let mut n = V::load3(&s.normal, i);
    if lights.normalize_n {
        n = normalize3(n);
    }
    let (p, ka, kd, ks) = (
        V::load3(&s.point, i),
        V::load3(&s.ka, i),
        V::load3(&s.kd, i),
        V::load3(&s.ks, i),
    );
    let m = V::I::load(&s.m, i);
    let m_uniform = uniform(m);
    let m_bits = if m_uniform.is_none() {
        exponent_bits(m)
    } else {
        0
    };
    let zero = V::splat(0.0);
    let mut acc = [
        ka[0].mul(ll.ambient[0]),
        ka[1].mul(ll.ambient[1]),
        ka[2].mul(ll.ambient[2]),
    ];
    // The eye vector: constant, or a local viewer's normalize(eye − P) per sample.
    let e = match &ll.viewer {
        Some(vp) => normalize3([vp[0].sub(p[0]), vp[1].sub(p[1]), vp[2].sub(p[2])]),
        None => ll.eye,
    };
    let one = V::splat(1.0);
    // The lit words, loaded once; where every lane has every pair's bit (no shadow here, the
    // usual case) no pair tests its own.
    let mut words = [V::I::splat(0); LIT_COLUMNS];
    let mut all_lit = true;
    for (c, (column, &need)) in lit.iter().zip(&ll.need).enumerate() {
        let w = V::I::load(column, i);
        all_lit &= V::I::all(w.and(need).eq(need));
        if let Some(k) = words.get_mut(c) {
            *k = w;
        }
    }
    for pair in &ll.pairs[..pairs] {
        let (intensity, light, mask) = (&pair.intensity, &pair.light, pair.mask);
        // `None`: every lane is lit by the pair; else the lanes that are.
        let some_on = if all_lit {
            None
        } else {
            let word = match words.get(pair.column) {
                Some(&w) => w,
                None => V::I::load(lit[pair.column], i),
            };
            let on = word.and(mask).eq(mask);
            if !V::I::any(on) {
                continue;
            }
            (!V::I::all(on)).then_some(on)
        };
        let (d, base_h, factor) = match light {
            LaneLight::Directional { l, h } => {
                let h = match ll.viewer {
                    Some(_) => normalize3([l[0].add(e[0]), l[1].add(e[1]), l[2].add(e[2])]),
                    None => *h,
                };
                (dot3(&n, l), dot3(&n, &h), None)
            }
            LaneLight::Positional {
                p: pp,
                half,
                spot,
                attenuation,
            } => {
                let v = [pp[0].sub(p[0]), pp[1].sub(p[1]), pp[2].sub(p[2])];
                let vv = dot3(&v, &v);
                let rv = inverse_length(vv);
                let w = if *half {
                    [v[0].mul(rv), v[1].mul(rv), v[2].mul(rv)]
                } else {
                    v
                };
                let w = [e[0].add(w[0]), e[1].add(w[1]), e[2].add(w[2])];
                let rw = inverse_length(dot3(&w, &w));
                // Past the paper: the spot factor (−L·D)^s inside the cone, with −L·D as
                // −(v·D)/|v|, and the attenuation min(1/(k_c + k_l·d + k_q·d²), 1).
                let cone = match spot {
                    Some(sp) => {
                        let c = zero.sub(dot3(&v, &sp.d).mul(rv));
                        let x = V::keep(c.gt(zero), pow_uniform(c, sp.s));
                        Some(V::select(sp.cos.gt(c), zero, x))
                    }
                    None => None,
                };
                let att = match attenuation {
                    Some(k) => {
                        let dist = vv.sqrt();
                        let q = k[0].add(k[1].mul(dist)).add(k[2].mul(dist).mul(dist));
                        let a = one.div(q);
                        Some(V::select(a.gt(one), one, a))
                    }
                    None => None,
                };
                let factor = match (cone, att) {
                    (Some(c), Some(a)) => Some(c.mul(a)),
                    (Some(x), None) | (None, Some(x)) => Some(x),
                    (None, None) => None,
                };
                (dot3(&n, &v).mul(rv), dot3(&n, &w).mul(rw), factor)
            }
        };
        let pw = match m_uniform {
            Some(m) => pow_uniform(base_h, m),
            None => pow(base_h, m, m_bits),
        };
        // The diffuse and specular factors, 0 where the dot product is not positive.
        let mut dd = V::keep(d.gt(zero), d);
        let mut sp = V::keep(base_h.gt(zero), pw);
        if let Some(f) = factor {
            dd = dd.mul(f);
            sp = sp.mul(f);
        }
        for c in 0..3 {
            // I·(k_d·d + k_s·s^m): the light's intensity multiplied in once.
            let t = intensity[c].mul(kd[c].mul(dd).add(ks[c].mul(sp)));
            acc[c] = match some_on {
                None => acc[c].add(t),
                Some(on) => V::select(on, acc[c].add(t), acc[c]),
            };
        }
    }
    for c in 0..3 {
        acc[c].store(&mut tmp[c], 0);
    }
    for (k, o) in out[i - base..i - base + V::N].iter_mut().enumerate() {
        *o = [tmp[0][k], tmp[1][k], tmp[2][k]];
    }
}

/// Shade samples `start..start + out.len()` of `s` (unclamped, like the reference) at the
/// active SIMD level ([`Simd::active`]).
pub fn shade(lights: &FloatLights, s: &FloatSurfaces, start: usize, out: &mut [[f32; 3]]) {
    shade_at(Simd::active(), lights, s, start, out)
}

/// As [`shade`], at the level `simd`: the same bits at every level.
pub fn shade_at(
    simd: Simd,
    lights: &FloatLights,
    s: &FloatSurfaces,
    start: usize,
    out: &mut [[f32; 3]],
) {
    assert!(start + out.len() <= s.len());
    simd.dispatch(FloatKernel {
        lights,
        s,
        start,
        out,
    })
}

struct FloatKernel<'a> {
    lights: &'a FloatLights,
    s: &'a FloatSurfaces,
    start: usize,
    out: &'a mut [[f32; 3]],
}

impl Kernel for FloatKernel<'_> {
    type Output = ();
    #[inline(always)]
    fn run<S: Isa>(self) {
        let FloatKernel {
            lights,
            s,
            start,
            out,
        } = self;
        let end = start + out.len();
        let mut i = start;
        // The staging rows of a vector's outputs, made once per call.
        let mut tmp = [[0f32; MAX_LANES]; 3];
        // The lit columns there are (a pair whose column is missing lights no sample, nor
        // does any pair after it), sliced once.
        let columns = s.lit.len().min(lights.pairs.len().div_ceil(32));
        let lit: Vec<&[i32]> = s.lit[..columns].iter().map(|c| &c[..end]).collect();
        let pairs = lights.pairs.len().min(columns * 32);
        let ll = LaneLights::<S::F>::new(lights);
        while i + S::F::N <= end {
            shade_lanes::<S::F>(lights, &ll, s, &lit, pairs, i, out, start, &mut tmp);
            i += S::F::N;
        }
        let ll = LaneLights::<f32>::new(lights);
        while i < end {
            shade_lanes::<f32>(lights, &ll, s, &lit, pairs, i, out, start, &mut tmp);
            i += 1;
        }
    }
}
