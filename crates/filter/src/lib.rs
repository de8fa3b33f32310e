//! The filter stage (paper, section 2: "a filter stage performs an oversampling and filtering
//! of the resulting picture"): resolve each pixel's shaded objects over its subsamples (each
//! object owns the subsamples of its coverage mask; the rest show the background), filter
//! with a reconstruction filter, and encode a PNG. See docs/filter.md.

pub mod evidence;

use std::io::Write;

/// The reconstruction filter, evaluated at each subsample's offset from the pixel centre.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReconstructionFilter {
    /// Every subsample of the pixel, equal weight; nothing from the neighbours.
    Box,
    /// Separable tent `max(0, 1 - |d|)` per axis, radius 1 pixel.
    Tent,
    /// Separable Mitchell-Netravali (B = C = 1/3), radius 2 pixels.
    Mitchell,
}

impl ReconstructionFilter {
    pub fn radius(self) -> i64 {
        match self {
            ReconstructionFilter::Box => 0,
            ReconstructionFilter::Tent => 1,
            ReconstructionFilter::Mitchell => 2,
        }
    }

    /// The 1-D weight at distance `d` (pixels) from the centre.
    pub fn weight(self, d: f64) -> f64 {
        let x = d.abs();
        match self {
            ReconstructionFilter::Box => (x <= 0.5) as u8 as f64,
            ReconstructionFilter::Tent => (1.0 - x).max(0.0),
            ReconstructionFilter::Mitchell => {
                let (b, c) = (1.0 / 3.0, 1.0 / 3.0);
                if x < 1.0 {
                    ((12.0 - 9.0 * b - 6.0 * c) * x * x * x
                        + (-18.0 + 12.0 * b + 6.0 * c) * x * x
                        + (6.0 - 2.0 * b))
                        / 6.0
                } else if x < 2.0 {
                    ((-b - 6.0 * c) * x * x * x
                        + (6.0 * b + 30.0 * c) * x * x
                        + (-12.0 * b - 48.0 * c) * x
                        + (8.0 * b + 24.0 * c))
                        / 6.0
                } else {
                    0.0
                }
            }
        }
    }
}

/// How the PNG stores the linear intensities.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// sRGB transfer function, 8 bits per channel (the default).
    Srgb8,
    /// Linear, 16 bits per channel.
    Linear16,
}

/// A shaded object: its linear RGB intensity and its coverage mask.
pub type Entry = ([f32; 3], u64);

/// The shaded objects of every pixel of a frame: `entries[offsets[i]..offsets[i+1]]` are
/// pixel `i`'s (row-major) objects, each a linear RGB intensity and its coverage mask.
/// Masks of one pixel are disjoint (the object stage resolved depth per subsample).
#[derive(Debug, Clone, Default)]
pub struct Resolved {
    pub width: u32,
    pub height: u32,
    pub offsets: Vec<u32>,
    pub entries: Vec<Entry>,
}

impl Resolved {
    /// The frame from its bands of pixels in row-major order, each `(counts, entries)`: pixel
    /// `k` of a band takes the next `counts[k]` of its entries. The bands are copied in
    /// parallel.
    pub fn from_bands(width: u32, height: u32, bands: &[(&[u32], &[Entry])]) -> Resolved {
        use rayon::prelude::*;
        let pixels: usize = bands.iter().map(|b| b.0.len()).sum();
        let total: usize = bands.iter().map(|b| b.1.len()).sum();
        let mut offsets = vec![0u32; pixels + 1];
        let mut entries = vec![([0.0f32; 3], 0u64); total];
        // Each band's share of both vectors, and the entries before it.
        let mut parts = Vec::with_capacity(bands.len());
        let (mut o, mut e, mut before) = (&mut offsets[1..], &mut entries[..], 0u32);
        for &(counts, band) in bands {
            let (oa, ob) = std::mem::take(&mut o).split_at_mut(counts.len());
            let (ea, eb) = std::mem::take(&mut e).split_at_mut(band.len());
            parts.push((oa, ea, counts, band, before));
            (o, e) = (ob, eb);
            before += band.len() as u32;
        }
        parts
            .into_par_iter()
            .for_each(|(oa, ea, counts, band, mut last)| {
                for (slot, c) in oa.iter_mut().zip(counts) {
                    last += c;
                    *slot = last;
                }
                ea.copy_from_slice(band);
            });
        Resolved {
            width,
            height,
            offsets,
            entries,
        }
    }
}

/// The filter stage of one frame.
pub struct FilterStage {
    pub width: u32,
    pub height: u32,
    /// Subsample offsets within the pixel, in pixel units (y down).
    pub pattern: Vec<[f64; 2]>,
    pub filter: ReconstructionFilter,
    pub background: [f32; 3],
}

/// Rows filtered per parallel job of [`FilterStage::image`].
const IMAGE_BAND: u32 = 16;

/// The unit of the subsample offsets [`FilterStage::new`] takes, in parts of a pixel: the
/// object stage's subpixel grid (`proof_scene::samples::SUBPIXEL`; this crate depends on no
/// other, so `crates/render/tests/frame.rs` checks that the two agree).
pub const SUBSAMPLE_UNIT: i64 = 256;

impl FilterStage {
    /// The filter stage for subsample offsets in 1/256 pixel (the object stage's pattern).
    pub fn new(
        width: u32,
        height: u32,
        pattern_256: &[(i64, i64)],
        filter: ReconstructionFilter,
        background: [f64; 3],
    ) -> FilterStage {
        FilterStage {
            width,
            height,
            pattern: pattern_256
                .iter()
                .map(|&(x, y)| {
                    let unit = SUBSAMPLE_UNIT as f64;
                    [x as f64 / unit, y as f64 / unit]
                })
                .collect(),
            filter,
            background: background.map(|c| c as f32),
        }
    }

    /// The whole image (row-major linear RGB), bands of rows filtered in parallel.
    pub fn image(&self, r: &Resolved) -> Vec<[f32; 3]> {
        use rayon::prelude::*;
        let h = self.height;
        let mut image = vec![[0.0f32; 3]; self.width as usize * h as usize];
        image
            .par_chunks_mut((self.width * IMAGE_BAND) as usize)
            .enumerate()
            .for_each(|(b, part)| {
                let y0 = b as u32 * IMAGE_BAND;
                self.rows_into(r, y0, (y0 + IMAGE_BAND).min(h), part)
            });
        image
    }

    /// The colour of each subsample of a pixel whose shaded objects are `entries`.
    fn subsamples(&self, entries: &[Entry], out: &mut [[f32; 3]]) {
        out.iter_mut().for_each(|c| *c = self.background);
        for &(rgb, mask) in entries {
            let mut m = mask;
            while m != 0 {
                let s = m.trailing_zeros() as usize;
                m &= m - 1;
                if s < out.len() {
                    out[s] = rgb;
                }
            }
        }
    }

    /// Pixel `i`'s entries.
    fn entries(r: &Resolved, i: usize) -> &[Entry] {
        &r.entries[r.offsets[i] as usize..r.offsets[i + 1] as usize]
    }

    /// [`FilterStage::rows_into`], into a new vector (the tests' form).
    #[cfg(test)]
    fn rows(&self, r: &Resolved, y0: u32, y1: u32) -> Vec<[f32; 3]> {
        let mut out = vec![[0.0f32; 3]; ((y1 - y0) * self.width) as usize];
        self.rows_into(r, y0, y1, &mut out);
        out
    }

    /// Filter rows `y0..y1` into `out` (`(y1 - y0) · width` pixels of linear RGB, row-major),
    /// clamped to [0, 1].
    pub fn rows_into(&self, r: &Resolved, y0: u32, y1: u32, out: &mut [[f32; 3]]) {
        let (w, h, n) = (self.width as i64, self.height as i64, self.pattern.len());
        assert_eq!(out.len(), ((y1 - y0) as i64 * w) as usize);
        let mut at = out.iter_mut();
        let mut put = |c: [f32; 3]| *at.next().expect("out holds the rows") = c;
        let rad = self.filter.radius();
        if rad == 0 {
            let mut boxed = BoxFilter::new(self);
            for y in y0..y1 {
                for x in 0..w {
                    put(boxed.pixel(FilterStage::entries(r, (y as i64 * w + x) as usize)));
                }
            }
            return;
        }
        // Weights of each neighbour offset's subsamples, relative to the pixel centre.
        let side = (2 * rad + 1) as usize;
        let mut weights = vec![0.0f32; side * side * n];
        for oy in -rad..=rad {
            for ox in -rad..=rad {
                for (s, p) in self.pattern.iter().enumerate() {
                    let (dx, dy) = (ox as f64 + p[0] - 0.5, oy as f64 + p[1] - 0.5);
                    let i = ((oy + rad) as usize * side + (ox + rad) as usize) * n + s;
                    weights[i] = (self.filter.weight(dx) * self.filter.weight(dy)) as f32;
                }
            }
        }
        // Subsample colours of the rows the band reads (its rows ± the radius), one plane per
        // (row, subsample) of RGB1 quadruples across x, padded by `rad` zeros left and
        // `rad + LANES` right. The fourth channel is 1 inside the image, 0 in the padding: its
        // sum is the weight total. A padded neighbour adds `w · 0 = ±0` to a sum that is never
        // -0: the sums are those of the per-pixel loop that skips it, bit for bit.
        let (ra, rb) = ((y0 as i64 - rad).max(0), (y1 as i64 + rad).min(h));
        let pad = rad as usize;
        let wp = (w as usize + 2 * pad + LANES) * 4;
        let plane = |row: i64, s: usize| ((row - ra) as usize * n + s) * wp;
        let mut sub = vec![0.0f32; (rb - ra) as usize * n * wp];
        let mut px = vec![[0.0f32; 3]; n];
        for y in ra..rb {
            for x in 0..w {
                self.subsamples(FilterStage::entries(r, (y * w + x) as usize), &mut px);
                let xp = (x as usize + pad) * 4;
                for (s, c) in px.iter().enumerate() {
                    let p = plane(y, s) + xp;
                    sub[p..p + 4].copy_from_slice(&[c[0], c[1], c[2], 1.0]);
                }
            }
        }
        // Each pixel's sums in the order of the per-pixel definition (neighbour rows, columns,
        // subsamples), for LANES neighbouring pixels at once: independent chains in vector
        // registers. Per output row, the terms in that order: (first lane's RGB1 in `sub`
        // relative to the group's column, weight).
        let mut terms: Vec<(usize, f32)> = Vec::with_capacity(side * side * n);
        for y in y0 as i64..y1 as i64 {
            terms.clear();
            for oy in -rad..=rad {
                let qy = y + oy;
                if qy < 0 || qy >= h {
                    continue;
                }
                for ox in -rad..=rad {
                    let wi = ((oy + rad) as usize * side + (ox + rad) as usize) * n;
                    for s in 0..n {
                        terms.push((plane(qy, s) + (ox + rad) as usize * 4, weights[wi + s]));
                    }
                }
            }
            let reach = terms.iter().map(|t| t.0).max().unwrap_or(0);
            let mut x = 0usize;
            while x < w as usize {
                let acc = lanes::sums(&sub, &terms, reach, x * 4);
                for l in 0..LANES.min(w as usize - x) {
                    let total = acc[4 * l + 3];
                    put([0, 1, 2].map(|ch| {
                        if total > 0.0 {
                            (acc[4 * l + ch] / total).clamp(0.0, 1.0)
                        } else {
                            0.0
                        }
                    }));
                }
                x += LANES;
            }
        }
    }
}

/// The box filter, pixel by pixel: the mean of the pixel's own subsamples, summed in
/// subsample order, clamped to [0, 1] (what [`FilterStage::rows_into`] computes for
/// [`ReconstructionFilter::Box`], which needs no neighbour: the renderer filters each band of
/// rows as soon as it is shaded).
pub struct BoxFilter<'a> {
    stage: &'a FilterStage,
    sub: Vec<[f32; 3]>,
    /// A pixel without objects (most, in a mesh's frame): the background's mean.
    empty: [f32; 3],
}

impl<'a> BoxFilter<'a> {
    pub fn new(stage: &'a FilterStage) -> BoxFilter<'a> {
        let mut b = BoxFilter {
            stage,
            sub: vec![stage.background; stage.pattern.len()],
            empty: [0.0; 3],
        };
        b.empty = b.mean();
        b
    }

    fn mean(&self) -> [f32; 3] {
        let mut c = [0.0f32; 3];
        for s in &self.sub {
            for k in 0..3 {
                c[k] += s[k];
            }
        }
        c.map(|v| (v / self.sub.len() as f32).clamp(0.0, 1.0))
    }

    /// The filtered pixel whose shaded objects are `entries`.
    #[inline]
    pub fn pixel(&mut self, entries: &[Entry]) -> [f32; 3] {
        if entries.is_empty() {
            return self.empty;
        }
        self.stage.subsamples(entries, &mut self.sub);
        self.mean()
    }
}

/// Pixels filtered at once: 64 RGB1 quadruples (16 AVX-512 registers of independent sums).
const LANES: usize = 64;

/// The sums `Σ wt · sub[at + p + i]` over `terms` (in order), for `i < 4 · LANES`: a multiply
/// then an add per term and element (never a fused multiply-add, whose single rounding would
/// change the sums), in AVX-512, AVX or SSE registers as the processor has them (SSE is the
/// x86-64 baseline); the compiler leaves the plain loop scalar. Each element's sum takes the
/// terms in order whatever the register width, so every width gives the same bits.
#[cfg(target_arch = "x86_64")]
mod lanes {
    use super::LANES;
    use std::arch::x86_64::*;

    /// `reach`: the largest `p` of `terms`.
    pub fn sums(sub: &[f32], terms: &[(usize, f32)], reach: usize, at: usize) -> [f32; 4 * LANES] {
        // Every load below stays within `sub`.
        assert!(reach + at + 4 * LANES <= sub.len());
        let mut out = [0.0f32; 4 * LANES];
        if is_x86_feature_detected!("avx512f") {
            // SAFETY: AVX-512 F is present (checked); the loads lie within `sub` (asserted).
            unsafe { sums_avx512(sub, terms, at, &mut out) }
        } else if is_x86_feature_detected!("avx") {
            // SAFETY: AVX is present (checked); the loads lie within `sub` (asserted).
            unsafe { sums_avx(sub, terms, at, &mut out) }
        } else {
            // SAFETY: SSE is part of the x86-64 baseline; the loads lie within `sub`.
            unsafe { sums_sse(sub, terms, at, &mut out) }
        }
        out
    }

    /// All 256 sums in 16 registers: enough independent chains to hide the adds' latency.
    #[target_feature(enable = "avx512f")]
    unsafe fn sums_avx512(
        sub: &[f32],
        terms: &[(usize, f32)],
        at: usize,
        out: &mut [f32; 4 * LANES],
    ) {
        let mut acc = [_mm512_setzero_ps(); 4 * LANES / 16];
        let base = sub.as_ptr().add(at);
        for &(p, wt) in terms {
            let w = _mm512_set1_ps(wt);
            for (i, a) in acc.iter_mut().enumerate() {
                let v = _mm512_loadu_ps(base.add(p + 16 * i));
                *a = _mm512_add_ps(*a, _mm512_mul_ps(w, v));
            }
        }
        for (i, a) in acc.iter().enumerate() {
            _mm512_storeu_ps(out.as_mut_ptr().add(16 * i), *a);
        }
    }

    /// In blocks of 64 sums (8 registers), each over every term.
    #[target_feature(enable = "avx")]
    unsafe fn sums_avx(sub: &[f32], terms: &[(usize, f32)], at: usize, out: &mut [f32; 4 * LANES]) {
        for block in 0..4 * LANES / 64 {
            let mut acc = [_mm256_setzero_ps(); 8];
            let base = sub.as_ptr().add(at + 64 * block);
            for &(p, wt) in terms {
                let w = _mm256_set1_ps(wt);
                for (i, a) in acc.iter_mut().enumerate() {
                    let v = _mm256_loadu_ps(base.add(p + 8 * i));
                    *a = _mm256_add_ps(*a, _mm256_mul_ps(w, v));
                }
            }
            for (i, a) in acc.iter().enumerate() {
                _mm256_storeu_ps(out.as_mut_ptr().add(64 * block + 8 * i), *a);
            }
        }
    }

    /// In blocks of 32 sums (8 registers), each over every term.
    unsafe fn sums_sse(sub: &[f32], terms: &[(usize, f32)], at: usize, out: &mut [f32; 4 * LANES]) {
        for block in 0..4 * LANES / 32 {
            let mut acc = [_mm_setzero_ps(); 8];
            let base = sub.as_ptr().add(at + 32 * block);
            for &(p, wt) in terms {
                let w = _mm_set1_ps(wt);
                for (i, a) in acc.iter_mut().enumerate() {
                    let v = _mm_loadu_ps(base.add(p + 4 * i));
                    *a = _mm_add_ps(*a, _mm_mul_ps(w, v));
                }
            }
            for (i, a) in acc.iter().enumerate() {
                _mm_storeu_ps(out.as_mut_ptr().add(32 * block + 4 * i), *a);
            }
        }
    }

    #[cfg(test)]
    #[test]
    fn avx_and_sse_agree_bit_for_bit_with_the_scalar_sums() {
        // Fixed seed; values and weights of the filters' ranges (negative lobes included).
        let mut seed = 0x0f11_7e12_u64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        let sub: Vec<f32> = (0..4096).map(|_| next()).collect();
        let terms: Vec<(usize, f32)> = (0..400)
            .map(|i| ((i * 37) % 3000, next() * 1.2 - 0.2))
            .collect();
        let mut scalar = [0.0f32; 4 * LANES];
        for &(p, wt) in &terms {
            for (i, a) in scalar.iter_mut().enumerate() {
                *a += wt * sub[8 + p + i];
            }
        }
        let bits = |v: [f32; 4 * LANES]| v.map(f32::to_bits);
        let mut out = [0.0f32; 4 * LANES];
        // SAFETY: SSE is baseline; the loads lie within `sub` (p + 8 + 256 < 4096).
        unsafe { sums_sse(&sub, &terms, 8, &mut out) };
        assert_eq!(bits(out), bits(scalar));
        if is_x86_feature_detected!("avx") {
            // SAFETY: AVX checked; the same loads.
            unsafe { sums_avx(&sub, &terms, 8, &mut out) };
            assert_eq!(bits(out), bits(scalar));
        }
        if is_x86_feature_detected!("avx512f") {
            // SAFETY: AVX-512 F checked; the same loads.
            unsafe { sums_avx512(&sub, &terms, 8, &mut out) };
            assert_eq!(bits(out), bits(scalar));
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod lanes {
    use super::LANES;

    pub fn sums(sub: &[f32], terms: &[(usize, f32)], _: usize, at: usize) -> [f32; 4 * LANES] {
        let mut acc = [0.0f32; 4 * LANES];
        for &(p, wt) in terms {
            for (a, v) in acc.iter_mut().zip(&sub[at + p..at + p + 4 * LANES]) {
                *a += wt * v;
            }
        }
        acc
    }
}

/// The sRGB transfer function of a linear intensity in [0, 1].
pub fn srgb(x: f32) -> f32 {
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// The 8-bit sRGB code of a linear intensity as the PNG stores it: `srgb` of it clamped to
/// [0, 1], scaled to 255 and rounded (a `powf`).
pub fn srgb8_of(v: f32) -> u8 {
    (srgb(v.clamp(0.0, 1.0)) * 255.0 + 0.5) as u8
}

/// `srgb8_of` by tables made from it once a process (the same code for every `f32`: a test
/// runs each of [0, 1]): the code where each block of floats begins (a block: one sign,
/// exponent and first 7 mantissa bits), and each code's least float. The code rises with the
/// intensity, so a float's code is its block's, stepped past the least floats it reaches
/// (one at most: a block is 1/128 of an octave, over which the codes rise by less than one).
struct Srgb8 {
    first: Vec<u8>,
    /// `least[k]`: the least float of code `k` or more (`least[256]`: +inf).
    least: [f32; 257],
}

/// Blocks of the non-negative floats up to 1.0 (`1.0f32.to_bits() >> 16` is the last).
const SRGB8_BLOCKS: usize = (0x3f80_0000 >> 16) + 1;

impl Srgb8 {
    fn get() -> &'static Srgb8 {
        static TABLES: std::sync::OnceLock<Srgb8> = std::sync::OnceLock::new();
        TABLES.get_or_init(|| {
            let first = (0..SRGB8_BLOCKS)
                .map(|b| srgb8_of(f32::from_bits((b as u32) << 16)))
                .collect();
            // (The codes 0 ..= that of 1.0, 255, are those a float of [0, 1] has.)
            let mut least = [f32::INFINITY; 257];
            for (k, l) in least
                .iter_mut()
                .enumerate()
                .take(srgb8_of(1.0) as usize + 1)
            {
                // Bisection over the bits of [0, 1], which order as the floats do.
                let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
                while lo < hi {
                    let mid = lo + (hi - lo) / 2;
                    if srgb8_of(f32::from_bits(mid)) >= k as u8 {
                        hi = mid;
                    } else {
                        lo = mid + 1;
                    }
                }
                *l = f32::from_bits(lo);
            }
            Srgb8 { first, least }
        })
    }

    #[inline]
    fn code(&self, v: f32) -> u8 {
        // (0, the negatives and NaN, and 1 and above, as `srgb8_of` clamps them.)
        if v.is_nan() || v <= 0.0 || v >= 1.0 {
            return srgb8_of(v);
        }
        let mut c = self.first[(v.to_bits() >> 16) as usize];
        while v >= self.least[c as usize + 1] {
            c += 1;
        }
        c
    }
}

/// Linear RGB as sRGB 8-bit RGB bytes, as the PNG stores them (`srgb8_of`, by its tables),
/// on every core.
pub fn srgb8(pixels: &[[f32; 3]]) -> Vec<u8> {
    use rayon::prelude::*;
    let tables = Srgb8::get();
    let mut bytes = vec![0u8; pixels.len() * 3];
    bytes
        .par_chunks_mut(3 * 4096)
        .zip(pixels.par_chunks(4096))
        .for_each(|(b, p)| {
            for (b, &v) in b.iter_mut().zip(p.iter().flatten()) {
                *b = tables.code(v);
            }
        });
    bytes
}

/// Encode linear RGB (row-major, top row first) as a PNG.
pub fn encode_png(
    pixels: &[[f32; 3]],
    width: u32,
    height: u32,
    encoding: Encoding,
    w: &mut dyn Write,
) -> Result<(), image::ImageError> {
    use image::{ExtendedColorType, ImageEncoder};
    let enc = image::codecs::png::PngEncoder::new(w);
    match encoding {
        Encoding::Srgb8 => enc.write_image(&srgb8(pixels), width, height, ExtendedColorType::Rgb8),
        Encoding::Linear16 => {
            let bytes: Vec<u8> = pixels
                .iter()
                .flat_map(|p| p.map(|v| (v.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16))
                .flat_map(|v| v.to_ne_bytes())
                .collect();
            enc.write_image(&bytes, width, height, ExtendedColorType::Rgb16)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tables give `srgb8_of`'s code for every float of [0, 1] (all 1,065,353,217 of
    /// them, on every core), and for the clamped ones around it.
    #[test]
    fn srgb8_tables_give_every_floats_code() {
        use rayon::prelude::*;
        let t = Srgb8::get();
        let last = 1.0f32.to_bits();
        let wrong = (0..=last / 65536)
            .into_par_iter()
            .map(|hi| {
                (hi * 65536..=(hi * 65536 + 65535).min(last))
                    .map(f32::from_bits)
                    .filter(|&v| t.code(v) != srgb8_of(v))
                    .count()
            })
            .sum::<usize>();
        assert_eq!(wrong, 0, "floats of [0, 1] whose code the tables get wrong");
        for v in [
            -0.0,
            -1e-30,
            -1.0,
            f32::NAN,
            1.0 + f32::EPSILON,
            2.0,
            f32::INFINITY,
        ] {
            assert_eq!(t.code(v), srgb8_of(v), "{v}");
        }
        // (The codes rise through every value: each least float is a code's.)
        assert_eq!(srgb8_of(t.least[255]), 255);
        assert_eq!(srgb8_of(f32::from_bits(t.least[255].to_bits() - 1)), 254);
    }

    #[test]
    fn bands_assemble_into_the_frames_offsets_and_entries() {
        let e = |v: f32, m: u64| ([v; 3], m);
        let a = [e(0.1, 1), e(0.2, 2), e(0.3, 4)];
        let b = [e(0.4, 8)];
        let r = Resolved::from_bands(3, 2, &[(&[2, 0, 1], &a), (&[0, 0, 1], &b)]);
        assert_eq!(r.offsets, vec![0, 2, 2, 3, 3, 3, 4]);
        assert_eq!(r.entries, vec![a[0], a[1], a[2], b[0]]);
        assert_eq!((r.width, r.height), (3, 2));
    }

    fn stage(filter: ReconstructionFilter) -> FilterStage {
        FilterStage {
            width: 3,
            height: 1,
            pattern: vec![[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75]],
            filter,
            background: [0.0; 3],
        }
    }

    #[test]
    fn box_resolves_coverage() {
        // Pixel 1: red on half its subsamples, green on one, background on one.
        let r = Resolved {
            width: 3,
            height: 1,
            offsets: vec![0, 0, 2, 2],
            entries: vec![([1.0, 0.0, 0.0], 0b0011), ([0.0, 1.0, 0.0], 0b0100)],
        };
        let img = stage(ReconstructionFilter::Box).rows(&r, 0, 1);
        assert_eq!(img[1], [0.5, 0.25, 0.0]);
        assert_eq!(img[0], [0.0; 3]);
    }

    #[test]
    fn wide_filters_reach_the_neighbours_and_keep_constants() {
        let r = Resolved {
            width: 3,
            height: 1,
            offsets: vec![0, 0, 1, 1],
            entries: vec![([1.0, 1.0, 1.0], 0b1111)],
        };
        for f in [ReconstructionFilter::Tent, ReconstructionFilter::Mitchell] {
            let img = stage(f).rows(&r, 0, 1);
            assert!(img[0][0] > 0.0, "{f:?} {img:?}");
            assert!(img[1][0] > img[0][0]);
            let full = Resolved {
                width: 3,
                height: 1,
                offsets: vec![0, 1, 2, 3],
                entries: vec![([0.5; 3], 0b1111); 3],
            };
            let img = stage(f).rows(&full, 0, 1);
            assert!(
                img.iter().all(|p| (p[0] - 0.5).abs() < 1e-6),
                "{f:?} {img:?}"
            );
        }
    }

    #[test]
    fn png_round_trip() {
        let px = vec![[0.0, 0.5, 1.0]; 6];
        let mut out = Vec::new();
        encode_png(&px, 3, 2, Encoding::Linear16, &mut out).unwrap();
        let img = image::load_from_memory(&out).unwrap().to_rgb16();
        assert_eq!(img.get_pixel(2, 1).0, [0, 32768, 65535]);
        let mut out = Vec::new();
        encode_png(&px, 3, 2, Encoding::Srgb8, &mut out).unwrap();
        let img = image::load_from_memory(&out).unwrap().to_rgb8();
        assert_eq!(img.get_pixel(0, 0).0, [0, 188, 255]);
    }
}
