//! The renderer's surfaces encoded for the exact lanes in bulk: what
//! `proof_stream::Encoder::surface_with` does to each surface's `N` and `P`
//! (crates/stream/src/world.rs), 8 components per AVX-512 register (4 per AVX2 one) with the
//! same operations —
//! a division by the extent, a multiply by the scale, rounding half away from zero, the range
//! checks — so the same integers. A surface the encoder would refuse is reported by index, for
//! the caller to ask the encoder why (`tests/encode.rs` compares both on edge cases).

use crate::exact::Surfaces;
use proof_fixed::profile::Formats;
use proof_fixed::VecComp;
use proof_stream::{Encoder, MaterialData};

/// Surfaces in world units, structure of arrays, with their encoded materials and lit masks.
#[derive(Debug, Clone, Default)]
pub struct WorldSurfaces {
    /// The interpolated, unnormalized `N`.
    pub normal: [Vec<f64>; 3],
    /// `P` in the stream's cube (centred), before the division by the extent.
    pub point: [Vec<f64>; 3],
    pub material: Vec<MaterialData>,
    pub lit: Vec<u64>,
}

impl WorldSurfaces {
    pub fn len(&self) -> usize {
        self.lit.len()
    }
    pub fn is_empty(&self) -> bool {
        self.lit.is_empty()
    }
    pub fn clear(&mut self) {
        for v in self.normal.iter_mut().chain(&mut self.point) {
            v.clear();
        }
        self.material.clear();
        self.lit.clear();
    }
    pub fn reserve(&mut self, n: usize) {
        for v in self.normal.iter_mut().chain(&mut self.point) {
            v.reserve(n);
        }
        self.material.reserve(n);
        self.lit.reserve(n);
    }
    #[inline]
    pub fn push(&mut self, normal: [f64; 3], point: [f64; 3], material: MaterialData, lit: u64) {
        for c in 0..3 {
            self.normal[c].push(normal[c]);
            self.point[c].push(point[c]);
        }
        self.material.push(material);
        self.lit.push(lit);
    }

    /// Append every surface to `out` as `enc.surface_with(normal, point, material, _)` would
    /// encode it, with its lit mask. `Err(i)`: surface `i` is one the encoder refuses (`out`
    /// is then left partly filled).
    pub fn encode_into(&self, enc: &Encoder, out: &mut Surfaces) -> Result<(), usize> {
        self.encode_into_at(crate::Simd::active(), enc, out)
    }

    /// [`WorldSurfaces::encode_into`] at the SIMD level `simd` (the same integers at every level).
    pub fn encode_into_at(
        &self,
        simd: crate::Simd,
        enc: &Encoder,
        out: &mut Surfaces,
    ) -> Result<(), usize> {
        let f = &enc.profile.formats;
        let mut first_bad = usize::MAX;
        for c in 0..3 {
            // A normal: `Vector::encode(N)` (x / 1 is x, NaN and infinities included).
            if let Some(i) = components(
                simd,
                &self.normal[c],
                1.0,
                f64::INFINITY,
                f,
                &mut out.normal[c],
            ) {
                first_bad = first_bad.min(i);
            }
            // A point: refused outside the cube, else `Vector::encode(P / extent)`.
            if let Some(i) = components(
                simd,
                &self.point[c],
                enc.extent,
                enc.extent,
                f,
                &mut out.point[c],
            ) {
                first_bad = first_bad.min(i);
            }
        }
        if first_bad != usize::MAX {
            return Err(first_bad);
        }
        for (m, &lit) in self.material.iter().zip(&self.lit) {
            for c in 0..3 {
                out.ka[c].push(m.ka[c].0 as i32);
                out.kd[c].push(m.kd[c].0 as i32);
                out.ks[c].push(m.ks[c].0 as i32);
            }
            out.m.push(m.m as i32);
            out.lit[0].push(lit as u32 as i32);
            out.lit[1].push((lit >> 32) as u32 as i32);
        }
        Ok(())
    }
}

/// `VecComp::encode(x / div)` of each `x`, appended to `out`, refusing (as the encoder does)
/// `x` that is not a number or lies beyond `limit` in magnitude; the first refused index.
fn components(
    simd: crate::Simd,
    xs: &[f64],
    div: f64,
    limit: f64,
    f: &Formats,
    out: &mut Vec<i32>,
) -> Option<usize> {
    let start = out.len();
    out.resize(start + xs.len(), 0);
    let dst = &mut out[start..];
    #[cfg(target_arch = "x86_64")]
    let (done, bad) = match simd.level() {
        // SAFETY: a `Simd` of a level exists only where the CPU has its features.
        crate::Level::Avx512 => unsafe { components_avx512(xs, div, limit, f, dst) },
        crate::Level::Avx2 => unsafe { components_avx2(xs, div, limit, f, dst) },
        _ => (0, false),
    };
    #[cfg(not(target_arch = "x86_64"))]
    let (done, bad) = {
        let _ = simd; // no vector encoding off x86-64: the scalar one serves every level
        (0, false)
    };
    if bad {
        return components_scalar(xs, div, limit, f, dst);
    }
    components_scalar(&xs[done..], div, limit, f, &mut dst[done..]).map(|i| i + done)
}

/// One component at a time, by the encoder's own `VecComp::encode`.
fn components_scalar(
    xs: &[f64],
    div: f64,
    limit: f64,
    f: &Formats,
    dst: &mut [i32],
) -> Option<usize> {
    for (i, (&x, d)) in xs.iter().zip(dst).enumerate() {
        // The encoder refuses a NaN before anything else, and a point outside the cube.
        if x.is_nan() || x.abs() > limit {
            return Some(i);
        }
        match VecComp::encode(x / div, f) {
            Ok(v) => *d = v.0,
            Err(_) => return Some(i),
        }
    }
    None
}

/// The whole groups of 8: how many were done, and whether any was refused (the scalar code
/// then finds which).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn components_avx512(
    xs: &[f64],
    div: f64,
    limit: f64,
    f: &Formats,
    dst: &mut [i32],
) -> (usize, bool) {
    use std::arch::x86_64::*;
    let scale = (1u64 << f.vector_frac_bits) as f64;
    let (lo, hi) = VecComp::bounds(f);
    let (vdiv, vlimit, vscale) = (
        _mm512_set1_pd(div),
        _mm512_set1_pd(limit),
        _mm512_set1_pd(scale),
    );
    let (vlo, vhi) = (_mm512_set1_pd(lo as f64), _mm512_set1_pd(hi as f64));
    let (half, one) = (_mm512_set1_pd(0.5), _mm512_set1_pd(1.0));
    let mut ok: __mmask8 = 0xff;
    let n = xs.len() / 8 * 8;
    for (x8, d8) in xs[..n].chunks_exact(8).zip(dst[..n].chunks_exact_mut(8)) {
        let x = _mm512_loadu_pd(x8.as_ptr());
        // Ordered comparisons: false for NaN.
        ok &= _mm512_cmp_pd_mask::<_CMP_LE_OQ>(_mm512_abs_pd(x), vlimit);
        let z = _mm512_mul_pd(_mm512_div_pd(x, vdiv), vscale);
        // `round_half_away`: the truncation plus one where the (exact) fraction is >= 1/2.
        let t = _mm512_roundscale_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(z);
        let frac = _mm512_sub_pd(z, t);
        let up = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(frac, half);
        let down = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(frac, _mm512_sub_pd(_mm512_setzero_pd(), half));
        let r = _mm512_mask_add_pd(t, up, t, one);
        let r = _mm512_mask_sub_pd(r, down, r, one);
        ok &= _mm512_cmp_pd_mask::<_CMP_GE_OQ>(r, vlo) & _mm512_cmp_pd_mask::<_CMP_LE_OQ>(r, vhi);
        _mm256_storeu_si256(d8.as_mut_ptr() as *mut __m256i, _mm512_cvttpd_epi32(r));
    }
    (n, ok != 0xff)
}

/// [`components_avx512`] 4 components per AVX2 register, with the same operations.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn components_avx2(
    xs: &[f64],
    div: f64,
    limit: f64,
    f: &Formats,
    dst: &mut [i32],
) -> (usize, bool) {
    use std::arch::x86_64::*;
    let scale = (1u64 << f.vector_frac_bits) as f64;
    let (lo, hi) = VecComp::bounds(f);
    let (vdiv, vlimit, vscale) = (
        _mm256_set1_pd(div),
        _mm256_set1_pd(limit),
        _mm256_set1_pd(scale),
    );
    let (vlo, vhi) = (_mm256_set1_pd(lo as f64), _mm256_set1_pd(hi as f64));
    let (half, one) = (_mm256_set1_pd(0.5), _mm256_set1_pd(1.0));
    let abs = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
    let mut ok = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    let n = xs.len() / 4 * 4;
    for (x4, d4) in xs[..n].chunks_exact(4).zip(dst[..n].chunks_exact_mut(4)) {
        let x = _mm256_loadu_pd(x4.as_ptr());
        // Ordered comparisons: false for NaN.
        ok = _mm256_and_pd(
            ok,
            _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_and_pd(x, abs), vlimit),
        );
        let z = _mm256_mul_pd(_mm256_div_pd(x, vdiv), vscale);
        // `round_half_away`: the truncation plus one where the (exact) fraction is >= 1/2.
        let t = _mm256_round_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(z);
        let frac = _mm256_sub_pd(z, t);
        let up = _mm256_cmp_pd::<_CMP_GE_OQ>(frac, half);
        let down = _mm256_cmp_pd::<_CMP_LE_OQ>(frac, _mm256_sub_pd(_mm256_setzero_pd(), half));
        let r = _mm256_add_pd(t, _mm256_and_pd(up, one));
        let r = _mm256_sub_pd(r, _mm256_and_pd(down, one));
        ok = _mm256_and_pd(ok, _mm256_cmp_pd::<_CMP_GE_OQ>(r, vlo));
        ok = _mm256_and_pd(ok, _mm256_cmp_pd::<_CMP_LE_OQ>(r, vhi));
        _mm_storeu_si128(d4.as_mut_ptr() as *mut __m128i, _mm256_cvttpd_epi32(r));
    }
    (n, _mm256_movemask_pd(ok) != 0xf)
}
