//! Clipping, triangle setup and rasterization with subsample coverage.
//!
//! Screen coordinates are fixed point with 8 fraction bits (1/256 pixel), y down, pixel
//! `(x, y)` covering `[x, x+1) × [y, y+1)` so that its centre is at half-integers. Edge
//! functions are evaluated exactly in i64; a subsample exactly on an edge belongs to the
//! triangle for which that edge is a "top-left" edge (the direction test below), so that two
//! triangles sharing an edge never both cover, nor both miss, a subsample on it.

use crate::shadow::EVERYONE;
use crate::{Casting, ObjectStage, MAX_BAND_ROWS};
use proof_fixed::round::round_half_away;
use proof_scene::math::{mul_h, M4, V3};
use proof_scene::samples::SUBPIXEL;
use proof_scene::Interpolation;

/// Guard band: triangles are clipped to `|x|, |y| <= GUARD · w` in clip space, so that screen
/// coordinates stay within a few image sizes and the edge functions far inside i64.
const GUARD: f64 = 4.0;

/// A clipped, projected triangle ready for rasterization.
#[derive(Debug, Clone, Copy)]
pub struct ScreenTri {
    /// Vertices in 1/256 pixel, ordered so that the edge functions are positive inside.
    pub v: [[i64; 2]; 3],
    /// 2 × the area in (1/256 pixel)², positive.
    pub area2: i64,
    /// `z_ndc` at the three vertices.
    pub z: [f64; 3],
    /// `1/w_clip` at the three vertices (perspective-correct interpolation).
    pub inv_w: [f64; 3],
    /// Barycentric coordinates of each vertex in the source triangle.
    pub bary: [[f64; 3]; 3],
    /// The source triangle (surfaces) or the wall's group (shadow polygons, `shadow::Wall`).
    pub src: u32,
    /// Shadow polygons: the light's slot, whether the polygon opens, and whether it is shared.
    pub shadow: Option<Slot>,
    /// First and last pixel rows touched (a shadow polygon's: within its wall's reach).
    pub rows: (i32, i32),
    /// First and last pixel columns whose centre may take the triangle: every column for a
    /// surface; a shadow polygon's within its wall's reach (`wall_reach`).
    pub cols: (i32, i32),
    /// `z_ndc = zplane[0]·x + zplane[1]·y + zplane[2]` (pixel units): affine on screen.
    pub zplane: [f64; 3],
}

/// A shadow polygon's light slot; whether it opens (front-facing: found from its winding on
/// screen); and whether it is shared (`shadow::Wall::shared`): a tagged wall that counts for
/// every surface as well.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slot {
    pub light: u16,
    pub opens: bool,
    pub shared: bool,
}

/// The most vertices of a clipped triangle: 3, and one more per clipping plane.
const MAX_CLIPPED: usize = 3 + 6;

/// Clip the triangle `p` (world space) against the near and far planes and the guard band,
/// project it and append its screen triangles to `out` (a fan of the clipped polygon). `shadow`, for a
/// shadow polygon, gives its light slot; whether it opens is found here from its winding on
/// screen (counter-clockwise in OpenGL's window coordinates = front-facing = opens).
pub fn setup_into(
    clip: &M4,
    p: [V3; 3],
    width: u32,
    height: u32,
    src: u32,
    shadow: Option<Slot>,
    out: &mut Vec<ScreenTri>,
) {
    setup_refs(clip, [&p[0], &p[1], &p[2]], width, height, src, shadow, out);
}

/// `setup_into` of the points `p` where they lie (a mesh's positions), not copied first:
/// a fresh copy of 24-byte points is read back with wider loads that stall.
pub(crate) fn setup_refs(
    clip: &M4,
    p: [&V3; 3],
    width: u32,
    height: u32,
    src: u32,
    shadow: Option<Slot>,
    out: &mut Vec<ScreenTri>,
) {
    // Clip-space vertices.
    let c = [mul_h(clip, *p[0]), mul_h(clip, *p[1]), mul_h(clip, *p[2])];
    // (The tests below are and-ed without short cuts: the same answers, fewer branches.)
    if !c.iter().flatten().fold(true, |ok, x| ok & x.is_finite()) {
        return;
    }
    // Every vertex inside every plane (the common case): clipping changes nothing, and the
    // triangle is its own fan, its vertices' barycentrics the unit ones.
    let inside = |c: &[f64; 4]| (0..6).fold(true, |ok, k| ok & (plane(k, c) >= 0.0));
    if inside(&c[0]) & inside(&c[1]) & inside(&c[2]) {
        let (w, h) = (width as f64, height as f64);
        let t = [
            project(&c[0], [1.0, 0.0, 0.0], w, h),
            project(&c[1], [0.0, 1.0, 0.0], w, h),
            project(&c[2], [0.0, 0.0, 1.0], w, h),
        ];
        fan_triangle(t, height, src, shadow, out);
        return;
    }
    // Clip-space vertices with their source barycentrics.
    let mut id = [([0.0; 4], [0.0; 3]); 3];
    for i in 0..3 {
        id[i].0 = c[i];
        id[i].1[i] = 1.0;
    }
    // Sutherland-Hodgman against each plane `plane(k, c) >= 0`.
    let mut poly: [Vertex; MAX_CLIPPED] = [([0.0; 4], [0.0; 3]); MAX_CLIPPED];
    poly[..3].copy_from_slice(&id);
    let mut len = 3;
    for k in 0..6 {
        if len == 0 {
            return;
        }
        len = clip_polygon(
            &mut poly,
            len,
            |v| plane(k, &v.0),
            |(a, ba), (b, bb), t| (lerp(a, b, t), lerp(ba, bb, t)),
        );
    }
    if len < 3 {
        return;
    }
    emit(&poly[..len], width, height, src, shadow, out);
}

/// The box beyond which no wall puts a shadow polygon on a pixel (`wall_reach`): the bounds
/// of every surface and of the eye, widened by `margin`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ReachBox {
    pub lo: V3,
    pub hi: V3,
}

impl ReachBox {
    /// The box of `lo..hi` (every surface's bounds) and `eye`, widened by four pixels'
    /// footprint at the box's diagonal from the eye (`fov_y` in degrees, `height` rows) and a
    /// relative 1e-9 for rounding.
    pub fn new(lo: V3, hi: V3, eye: V3, fov_y: f64, height: u32) -> ReachBox {
        let (mut lo, mut hi) = (lo, hi);
        for k in 0..3 {
            lo[k] = lo[k].min(eye[k]);
            hi[k] = hi[k].max(eye[k]);
        }
        let diag = (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt();
        let pixel = 2.0 * (fov_y.to_radians() / 2.0).tan() / height.max(1) as f64;
        let margin = diag * (4.0 * pixel + 1e-9) + 1e-9;
        ReachBox {
            lo: lo.map(|v| v - margin),
            hi: hi.map(|v| v + margin),
        }
    }
}

/// The pixel columns and rows (first, last) outside which the wall `tri` puts no shadow
/// polygon on any pixel, or `None` where it puts none anywhere: the wall cut to the box `b`,
/// projected, its extent two pixels wider each side.
///
/// Why it holds: a shadow polygon counts at a pixel where its depth at the centre is nearer
/// than the pixel's last surface, whose depth is no farther than a surface sample `S` in the
/// pixel. The snapped screen triangle's point there has a true wall point `W` at the same
/// depth within 1/256 pixel of the centre; the point `W'` at that depth on the ray to `S` lies
/// between the eye and `S`, so in the box of the surfaces and the eye; `W` and `W'` are at the
/// same view depth (at most the box's diagonal) and within a pixel and a half on screen, so
/// `W` is within the box's margin. So `W` is on the cut wall, and the pixel within a pixel of
/// its projection.
pub(crate) fn wall_reach(
    clip: &M4,
    tri: [V3; 3],
    b: &ReachBox,
    width: u32,
    height: u32,
) -> Option<[(i32, i32); 2]> {
    // The wall cut to the box (world space, one plane per side).
    let mut poly = [[0.0; 3]; MAX_CLIPPED];
    poly[..3].copy_from_slice(&tri);
    let mut len = 3;
    for k in 0..6 {
        let (axis, upper) = (k / 2, k % 2 == 1);
        let d = |p: &V3| {
            if upper {
                b.hi[axis] - p[axis]
            } else {
                p[axis] - b.lo[axis]
            }
        };
        len = clip_polygon(&mut poly, len, d, lerp);
        if len < 3 {
            return None;
        }
    }
    // In clip space, cut to the near plane (`z + w >= 0`, where `w > 0`: one vertex more at
    // most), projected.
    let mut c = [[0.0; 4]; MAX_CLIPPED + 1];
    for (ci, &p) in c.iter_mut().zip(&poly[..len]) {
        *ci = mul_h(clip, p);
    }
    let len = clip_polygon(&mut c, len, |c| c[2] + c[3], lerp);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let (w, h) = (width as f64, height as f64);
    for c in &c[..len] {
        let iw = 1.0 / c[3];
        let q = [(c[0] * iw * 0.5 + 0.5) * w, (0.5 - c[1] * iw * 0.5) * h];
        for k in 0..2 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    if !(lo[0] <= hi[0] && lo[1] <= hi[1]) {
        return None; // behind the eye, or not finite
    }
    // A pixel whose centre `x + 1/2` is within a pixel of `[lo, hi]`: `x` in
    // `[lo - 3/2, hi + 1/2]`, widened to whole pixels, two each side; within i32.
    let span = |lo: f64, hi: f64, n: f64| {
        let a = (lo.floor() - 2.0).clamp(-1.0, n);
        let b = (hi.floor() + 2.0).clamp(-1.0, n);
        (a as i32, b as i32)
    };
    Some([span(lo[0], hi[0], w), span(lo[1], hi[1], h)])
}

/// A clip-space vertex with its barycentric coordinates in the source triangle.
type Vertex = ([f64; 4], [f64; 3]);

/// One step of Sutherland-Hodgman: the convex polygon `poly[..len]` cut in place to the side
/// where `d >= 0`, its new length returned; `lerp(a, b, t)` is the point `t` of the way from
/// `a` to `b` (`t = d(a) / (d(a) - d(b))`). Where every vertex is inside, nothing changes.
#[inline(always)]
fn clip_polygon<V: Copy, const N: usize>(
    poly: &mut [V; N],
    len: usize,
    d: impl Fn(&V) -> f64,
    lerp: impl Fn(&V, &V, f64) -> V,
) -> usize {
    if poly[..len].iter().all(|v| d(v) >= 0.0) {
        return len;
    }
    let mut next = *poly;
    let mut n = 0;
    for i in 0..len {
        let (a, b) = (poly[i], poly[(i + 1) % len]);
        let (da, db) = (d(&a), d(&b));
        if da >= 0.0 {
            next[n] = a;
            n += 1;
        }
        if (da >= 0.0) != (db >= 0.0) {
            next[n] = lerp(&a, &b, da / (da - db));
            n += 1;
        }
    }
    *poly = next;
    n
}

/// `a + t·(b - a)` per coordinate.
#[inline(always)]
fn lerp<const N: usize>(a: &[f64; N], b: &[f64; N], t: f64) -> [f64; N] {
    std::array::from_fn(|k| a[k] + t * (b[k] - a[k]))
}

/// The clipping planes, inside where `>= 0`: near, far, then the guard band's right, left,
/// top and bottom.
#[inline(always)]
fn plane(k: usize, c: &[f64; 4]) -> f64 {
    match k {
        0 => c[2] + c[3],
        1 => c[3] - c[2],
        2 => GUARD * c[3] - c[0],
        3 => GUARD * c[3] + c[0],
        4 => GUARD * c[3] - c[1],
        _ => GUARD * c[3] + c[1],
    }
}

/// A projected vertex: snapped position (1/256 pixel), `z_ndc`, `1/w`, and barycentrics.
type Projected = ([i64; 2], f64, f64, [f64; 3]);

/// Viewport transform (y down) and snapping to 1/256 pixel of clip-space vertex `c`.
#[inline(always)]
fn project(c: &[f64; 4], b: [f64; 3], w: f64, h: f64) -> Projected {
    let iw = 1.0 / c[3];
    let x = (c[0] * iw * 0.5 + 0.5) * w;
    let y = (0.5 - c[1] * iw * 0.5) * h;
    (
        [
            round_half_away(x * SUBPIXEL as f64),
            round_half_away(y * SUBPIXEL as f64),
        ],
        c[2] * iw,
        iw,
        b,
    )
}

/// Project the clipped polygon `poly` (3 or more vertices) and append its fan's screen
/// triangles to `out`.
fn emit(
    poly: &[Vertex],
    width: u32,
    height: u32,
    src: u32,
    shadow: Option<Slot>,
    out: &mut Vec<ScreenTri>,
) {
    let (w, h) = (width as f64, height as f64);
    let first = project(&poly[0].0, poly[0].1, w, h);
    let mut prev = project(&poly[1].0, poly[1].1, w, h);
    for &(c, b) in &poly[2..] {
        let next = project(&c, b, w, h);
        fan_triangle([first, prev, next], height, src, shadow, out);
        prev = next;
    }
}

/// Append the screen triangle of the projected vertices `t` to `out`, unless it is
/// degenerate on screen or outside the image's rows.
#[inline(always)]
fn fan_triangle(
    mut t: [Projected; 3],
    height: u32,
    src: u32,
    shadow: Option<Slot>,
    out: &mut Vec<ScreenTri>,
) {
    let area2 = edge(t[0].0, t[1].0, t[2].0);
    if area2 == 0 {
        return; // degenerate on screen: covers no subsample
    }
    // y down: a negative area is counter-clockwise in OpenGL's (y up) window coordinates.
    let front = area2 < 0;
    if area2 < 0 {
        t.swap(1, 2);
    }
    let ys = [t[0].0[1], t[1].0[1], t[2].0[1]];
    let rows = (
        ys[0].min(ys[1]).min(ys[2]).div_euclid(SUBPIXEL),
        ys[0].max(ys[1]).max(ys[2]).div_euclid(SUBPIXEL),
    );
    if rows.1 < 0 || rows.0 >= height as i64 {
        return;
    }
    let rows = (rows.0 as i32, rows.1 as i32); // (within the guard band)
                                               // The depth plane through the three snapped vertices.
    let s = SUBPIXEL as f64;
    let q = |v: &Projected| [v.0[0] as f64 / s, v.0[1] as f64 / s, v.1];
    let p = [q(&t[0]), q(&t[1]), q(&t[2])];
    let e1 = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
    let e2 = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
    let nz = e1[0] * e2[1] - e1[1] * e2[0];
    let (a, b) = (
        (e1[1] * e2[2] - e1[2] * e2[1]) / -nz,
        (e1[2] * e2[0] - e1[0] * e2[2]) / -nz,
    );
    let zplane = [a, b, p[0][2] - a * p[0][0] - b * p[0][1]];
    out.push(ScreenTri {
        zplane,
        v: [t[0].0, t[1].0, t[2].0],
        area2: area2.abs(),
        z: [t[0].1, t[1].1, t[2].1],
        inv_w: [t[0].2, t[1].2, t[2].2],
        bary: [t[0].3, t[1].3, t[2].3],
        src,
        shadow: shadow.map(|s| Slot { opens: front, ..s }),
        rows,
        cols: (i32::MIN, i32::MAX),
    });
}

/// `a.map(f)`, written out: the library's array `map` is sometimes left a call here.
#[inline(always)]
fn map3<T: Copy, U>(a: [T; 3], mut f: impl FnMut(T) -> U) -> [U; 3] {
    [f(a[0]), f(a[1]), f(a[2])]
}

/// Twice the signed area of `(a, b, c)`: the edge function of `a → b` at `c`.
#[inline]
fn edge(a: [i64; 2], b: [i64; 2], c: [i64; 2]) -> i64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether a subsample exactly on edge `a → b` belongs to the triangle (top-left rule).
#[inline]
fn owns_edge(a: [i64; 2], b: [i64; 2]) -> bool {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    (dy > 0) | ((dy == 0) & (dx < 0)) // (no short cut: no branch)
}

impl ScreenTri {
    /// Whether the triangle covers the subsample at `q` (1/256 pixel): the tests' reference
    /// for the bands' coverage.
    #[cfg(test)]
    pub fn covers(&self, q: [i64; 2]) -> bool {
        let [a, b, c] = self.v;
        let e = [(a, b), (b, c), (c, a)];
        e.iter().all(|&(u, v)| {
            let f = edge(u, v, q);
            f > 0 || (f == 0 && owns_edge(u, v))
        })
    }

    /// Screen-space barycentrics at `q` (pixel units, may be fractional).
    #[inline]
    fn lambda(&self, q: [f64; 2]) -> [f64; 3] {
        let s = SUBPIXEL as f64;
        let v = map3(self.v, |p| [p[0] as f64 / s, p[1] as f64 / s]);
        let e = |a: [f64; 2], b: [f64; 2]| {
            (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
        };
        let area = self.area2 as f64 / (s * s);
        [
            e(v[1], v[2]) / area,
            e(v[2], v[0]) / area,
            e(v[0], v[1]) / area,
        ]
    }

    /// `z_ndc` at `q` (pixel units): affine in screen space.
    #[inline]
    pub fn depth(&self, q: [f64; 2]) -> f64 {
        self.zplane[0] * q[0] + self.zplane[1] * q[1] + self.zplane[2]
    }

    /// The source triangle's barycentric weights at `q`, linear in screen space or
    /// perspective-correct.
    #[inline]
    pub fn weights(&self, q: [f64; 2], mode: Interpolation) -> [f64; 3] {
        let mut l = self.lambda(q);
        if mode == Interpolation::Perspective {
            let m = map3([0, 1, 2], |i| l[i] * self.inv_w[i]);
            let sum = m[0] + m[1] + m[2];
            if sum != 0.0 && sum.is_finite() {
                l = map3(m, |x| x / sum);
            }
        }
        let b = &self.bary;
        map3([0, 1, 2], |k| {
            l[0] * b[0][k] + l[1] * b[1][k] + l[2] * b[2][k]
        })
    }

    /// A conservative pixel x range of the triangle within pixel row `y` (floating point; the
    /// tests' reference for the exact ranges of `band`).
    #[cfg(test)]
    fn span(&self, y: i64, width: u32) -> (i64, i64) {
        let s = SUBPIXEL as f64;
        let (y0, y1) = (y as f64, (y + 1) as f64);
        let v = self.v.map(|p| [p[0] as f64 / s, p[1] as f64 / s]);
        let mut lo = v.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        let mut hi = v.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
        for (a, b) in [(v[0], v[1]), (v[1], v[2]), (v[2], v[0])] {
            // Inside: (b.x-a.x)(y-a.y) - (b.y-a.y)(x-a.x) >= 0, i.e. A·x + B(y) >= 0.
            let ca = -(b[1] - a[1]);
            if ca == 0.0 {
                continue;
            }
            let bound = |yy: f64| ((b[0] - a[0]) * (yy - a[1]) + (b[1] - a[1]) * a[0]) / -ca;
            let (x0, x1) = (bound(y0), bound(y1));
            if ca > 0.0 {
                lo = lo.max(x0.min(x1));
            } else {
                hi = hi.min(x0.max(x1));
            }
        }
        let lo = (lo.floor() as i64 - 1).max(0);
        let hi = (hi.floor() as i64 + 1).min(width as i64 - 1);
        (lo, hi)
    }
}

/// A surface visible in at least one subsample of a pixel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceFragment {
    /// The source triangle.
    pub tri: u32,
    /// Its barycentric weights at the centroid of the subsamples it owns.
    pub weights: [f64; 3],
    /// The subsamples it owns (bit `s` = subsample `s` of the pattern).
    pub mask: u64,
    /// Sort key: `z_ndc` on the pixel centre's ray, clamped to the depths it owns.
    pub depth: f64,
}

/// A shadow polygon on the pixel centre's ray, in front of the pixel's last surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowFragment {
    pub light: u16,
    pub opens: bool,
    pub depth: f64,
    /// The wall's group (`shadow::Wall::group`); `shadow::EVERYONE` in a band's lists.
    pub group: u32,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fragment {
    Surface(SurfaceFragment),
    Shadow(ShadowFragment),
}

impl Fragment {
    pub fn depth(&self) -> f64 {
        match self {
            Fragment::Surface(s) => s.depth,
            Fragment::Shadow(s) => s.depth,
        }
    }
}

/// The object lists of the pixels of a band of rows `y0..y1`, row by row, front to back.
#[derive(Debug, Clone, Default)]
pub struct Band {
    pub y0: u32,
    pub y1: u32,
    pub width: u32,
    /// `offsets[i]..offsets[i+1]` are pixel `i`'s fragments (pixels in row-major order).
    pub offsets: Vec<u32>,
    pub fragments: Vec<Fragment>,
}

impl Band {
    /// The object list of pixel `(x, y)` (y within the band).
    pub fn pixel(&self, x: u32, y: u32) -> &[Fragment] {
        let i = ((y - self.y0) * self.width + x) as usize;
        &self.fragments[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
}

/// Per-thread buffers of `ObjectStage::band`, kept from one band to the next so that a band
/// allocates only its output (a band's z-buffer alone is `width × 8 × samples` depths).
#[derive(Default)]
struct Scratch {
    /// Per subsample the nearest depth and its screen triangle (`u32::MAX`: none), and a bit
    /// per pixel some subsample of which a surface won: clear between bands.
    zbuf: Vec<f64>,
    owner: Vec<u32>,
    touched: Vec<u64>,
    /// Set while a band runs: one that panicked part-way leaves the buffers above unclear.
    dirty: bool,
    /// Phase 1's per-subsample edge offsets and depth-plane y terms.
    offs: Vec<[i64; 3]>,
    zy: Vec<f64>,
    sxf: Vec<f64>,
    last_depth: Vec<f64>,
    /// Phase 2's groups (mod 64) of each pixel's surfaces that may be spared (bit per group).
    groups: Vec<u64>,
    /// Phase 2's surfaces, pixel after pixel, and each touched pixel with where its begin.
    surfaces: Vec<Fragment>,
    touched_pixels: Vec<(u32, u32)>,
    /// Phase 2's group of each pixel's only surface (`SEVERAL`: it has several, or none).
    solo: Vec<u32>,
    /// Phase 3's shadow polygons of the pixels of one surface, summed as they are found
    /// (`Summed`: per light, pixel after pixel), when `summing`; and per pixel the lights met.
    summed: Vec<Summed>,
    summed_met: Vec<u64>,
    summing: bool,
    /// Phase 3's other shadow polygons in the order found, then bucketed by pixel.
    shadows: Vec<(u32, ShadowFragment)>,
    shadow_start: Vec<u32>,
    shadow_sorted: Vec<ShadowFragment>,
    list: Vec<Fragment>,
    /// Phase 4's place of each of a pixel's shadow polygons among its surfaces.
    gaps: Vec<usize>,
    owned: Vec<(u32, u64, [f64; 2], f64, f64)>,
    /// The farthest last surface per tile of `TILE` pixels: the band's, then each row's.
    tile_max: Vec<f64>,
}

/// `Scratch::solo` of a pixel with several surfaces (or none).
const SEVERAL: u32 = u32::MAX - 1;

/// The most `Scratch::summed` entries (lights × pixels of a band, 16 bytes each) a band sums
/// into; past them (or past 64 lights) every shadow polygon is listed and bucketed.
const MAX_SUMMED: usize = 1 << 19;

/// A pixel's walls of one light so far, in no order that matters: their net count (of every
/// set), the net count of those of its surface's own group (summed so only at a pixel of one
/// surface, in phase 3; `Counts` finds it from its groups otherwise), the greatest depth since
/// the last surface (-inf: none).
#[derive(Clone, Copy)]
struct Summed {
    walls: i32,
    own: i32,
    depth: f64,
}

impl Summed {
    const NONE: Summed = Summed {
        walls: 0,
        own: 0,
        depth: f64::NEG_INFINITY,
    };

    /// A wall at `depth` that opens (`k` = 1) or closes (`k` = −1): counted in `walls` where
    /// it counts for every surface, in `own` where it is of the surface's own group.
    #[inline]
    fn wall(&mut self, depth: f64, k: i32, every: bool, own: bool) {
        self.depth = self.depth.max(depth);
        self.walls += if every { k } else { 0 };
        self.own += if own { k } else { 0 };
    }
}

/// How many triangles of a bin ahead of the one rasterized are fetched into the cache: a
/// bin's triangles lie all over the set-up's output, and each would miss otherwise.
const PREFETCH: usize = 6;

/// Start fetching the cache lines of `t` (a hint: no effect on any value).
#[inline(always)]
fn prefetch(t: &ScreenTri) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let p = t as *const ScreenTri as *const i8;
        for line in (0..std::mem::size_of::<ScreenTri>()).step_by(64) {
            // SAFETY: a prefetch reads nothing architecturally and cannot fault; SSE, which it
            // needs, is part of x86-64.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(line)) };
        }
    }
}

/// One row's pixels `xs` of a triangle (several subsamples): the edge functions `e0` at the
/// first pixel's origin and their drop a pixel to the right, the row's first z-buffer entry
/// `row` (in pixels), the depth plane, the screen triangle.
struct Run {
    e0: [i64; 3],
    step: [i64; 3],
    xs: (i64, i64),
    row: usize,
    zplane: [f64; 3],
    tri: u32,
}

impl Run {
    /// The depth test of the subsamples the triangle covers (`offs`, `sxf`, `zy`: per
    /// subsample its edge offsets, x offset in pixels and depth-plane y term; `N` their
    /// number, or 0 for any).
    #[inline(always)]
    fn test<const N: usize>(
        &self,
        offs: &[[i64; 3]],
        sxf: &[f64],
        zy: &[f64],
        zbuf: &mut [f64],
        owner: &mut [u32],
    ) {
        let n = if N == 0 { offs.len() } else { N };
        let (offs, sxf, zy) = (&offs[..n], &sxf[..n], &zy[..n]);
        let mut e0 = self.e0;
        for x in self.xs.0..self.xs.1 + 1 {
            let pix = self.row + x as usize;
            // Inside: every edge > 0, or = 0 on an edge the triangle owns; the three sums are
            // all >= 0 iff their bitwise or is (sign bits).
            let mut inside = 0u64;
            for (si, o) in offs.iter().enumerate() {
                let e = (e0[0] + o[0]) | (e0[1] + o[1]) | (e0[2] + o[2]);
                inside |= ((e >= 0) as u64) << si;
            }
            let xf = x as f64;
            let (zs, os) = (&mut zbuf[pix * n..][..n], &mut owner[pix * n..][..n]);
            while inside != 0 {
                let si = inside.trailing_zeros() as usize;
                inside &= inside - 1;
                // (`x + sx / S` is `(x·S + sx) / S`, exactly.)
                let z = self.zplane[0] * (xf + sxf[si]) + zy[si] + self.zplane[2];
                let keep = z < zs[si];
                zs[si] = if keep { z } else { zs[si] };
                os[si] = if keep { self.tri } else { os[si] };
            }
            for (e, step) in e0.iter_mut().zip(self.step) {
                *e -= step;
            }
        }
    }
}

/// Set the bits `lo..hi` of `bits`.
#[inline]
fn mark(bits: &mut [u64], lo: usize, hi: usize) {
    let mut i = lo;
    while i < hi {
        let (w, o) = (i / 64, i % 64);
        let n = (64 - o).min(hi - i);
        bits[w] |= (u64::MAX >> (64 - n)) << o;
        i += n;
    }
}

/// The x ranges, row after row, of the pixels where a point at a fixed offset in the pixel
/// passes every edge test: for edge `k`, `e_k(x) = e_k(0) - step_k·x` at the pixel's origin,
/// plus `reach_k` (the offset's share, less the top-left bias), is `>= 0`, i.e. `x <= E/step`
/// (step > 0) or `x >= E/step` (step < 0), `E = e_k(0) + reach_k` (exact integers), within
/// `cols` (which must hold every such pixel, or be where they are wanted). `E` grows by
/// `rise` a row, so its quotient and remainder by `|step|` are carried from row to row
/// (exactly: two divisions per edge, not one a row).
struct Spans {
    q: [i64; 3],
    r: [i64; 3],
    dq: [i64; 3],
    dr: [i64; 3],
    d: [i64; 3],
    bound: [Bound; 3],
    cols: (i64, i64),
}

/// Which side of a row's range an edge bounds.
#[derive(Clone, Copy)]
enum Bound {
    /// step > 0: `x <= q`.
    Above,
    /// step < 0: `x >= -q`.
    Below,
    /// A horizontal edge: the whole row where `E >= 0` (`r` holds `E`), none elsewhere.
    Flat,
}

impl Spans {
    /// The spans from row `y` on of the triangle with `edges`.
    #[inline(always)]
    fn new(edges: [([i64; 2], [i64; 2]); 3], reach: [i64; 3], y: i64, cols: (i64, i64)) -> Spans {
        // One pixel to the right: each edge function drops by dy · SUBPIXEL.
        let step = map3(edges, |(u, v)| (v[1] - u[1]) * SUBPIXEL);
        let rise = map3(edges, |(u, v)| (v[0] - u[0]) * SUBPIXEL);
        let d = map3(step, i64::abs);
        let mut s = Spans {
            q: [0; 3],
            r: [0; 3],
            dq: [0; 3],
            dr: [0; 3],
            d,
            bound: map3(step, |s| match s.signum() {
                1 => Bound::Above,
                -1 => Bound::Below,
                _ => Bound::Flat,
            }),
            cols,
        };
        for k in 0..3 {
            let (u, v) = edges[k];
            let e = edge(u, v, [0, y * SUBPIXEL]) + reach[k];
            if d[k] == 0 {
                (s.r[k], s.dr[k]) = (e, rise[k]); // a horizontal edge: E itself
                continue;
            }
            s.q[k] = floor_div(e, d[k]);
            s.r[k] = e - s.q[k] * d[k];
            s.dq[k] = floor_div(rise[k], d[k]);
            s.dr[k] = rise[k] - s.dq[k] * d[k];
        }
        s
    }

    /// The ranges of the next `out.len()` rows (each empty where `lo > hi`), and on past
    /// them: edge by edge, each edge's carry kept in registers over the rows.
    #[inline(always)]
    fn rows(&mut self, out: &mut [(i64, i64)]) {
        out.fill(self.cols);
        for k in 0..3 {
            let (mut q, mut r, dq, dr, d) =
                (self.q[k], self.r[k], self.dq[k], self.dr[k], self.d[k]);
            // The next row's: r stays in 0..d with one carry at most.
            let carry = |q: &mut i64, r: &mut i64| {
                *q += dq;
                *r += dr;
                let c = (*r >= d) as i64;
                *q += c;
                *r -= c * d;
            };
            match self.bound[k] {
                Bound::Above => out.iter_mut().for_each(|o| {
                    o.1 = o.1.min(q);
                    carry(&mut q, &mut r);
                }),
                Bound::Below => out.iter_mut().for_each(|o| {
                    o.0 = o.0.max(q.wrapping_neg());
                    carry(&mut q, &mut r);
                }),
                // (Empty stays empty under the other edges' `min` and `max`.)
                Bound::Flat => out.iter_mut().for_each(|o| {
                    if r < 0 {
                        *o = (1, 0);
                    }
                    r += dr;
                }),
            }
            (self.q[k], self.r[k]) = (q, r);
        }
    }
}

/// `e.div_euclid(d)` (the floor of `e / d`) for `d > 0`, through a floating-point division
/// where `|e|, d < 2^52` (always, in practice: the guard band keeps edge functions below
/// 2^50): the integers convert exactly, and the correctly rounded quotient has the exact
/// quotient's floor. (Where `e / d` is an integer it is representable; otherwise it lies at
/// least `1/d` from both neighbouring integers, farther than the rounding error, at most
/// `|e / d| · 2^-53 < 1/d`, can carry it; so the rounded value is not the next integer up,
/// and not below the one down, which is representable.) Truncation, less one where it went
/// up, is the floor.
#[inline(always)]
fn floor_div(e: i64, d: i64) -> i64 {
    if e.unsigned_abs() < 1 << 52 && d < 1 << 52 {
        let f = e as f64 / d as f64;
        let t = f as i64;
        t - ((t as f64) > f) as i64
    } else {
        e.div_euclid(d)
    }
}

/// Pixels per tile of the shadow polygons' culling.
const TILE: usize = 16;

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

/// `v` cleared and filled with `n` copies of `x`, keeping its allocation.
fn refill<T: Copy>(v: &mut Vec<T>, n: usize, x: T) {
    v.clear();
    v.resize(n, x);
}

impl ScreenTri {
    /// The pixels `x` of row `y` whose centre the triangle covers, exactly (the same test as
    /// `covers`, solved for `x` per edge), within `0..width`; empty when `lo > hi`. The tests'
    /// reference for the rows' carried spans (`Spans`).
    #[cfg(test)]
    pub fn centre_span(&self, y: i64, width: u32) -> (i64, i64) {
        let (mut lo, mut hi) = (0i64, width as i64 - 1);
        let [a, b, c] = self.v;
        let qy = y * SUBPIXEL + SUBPIXEL / 2;
        for (u, v) in [(a, b), (b, c), (c, a)] {
            // edge(u, v, q) - bias >= 0 with q = (x·S + S/2, qy): K - dy·S·x >= 0.
            let dy = v[1] - u[1];
            let bias = !owns_edge(u, v) as i64;
            let k = (v[0] - u[0]) * (qy - u[1]) - dy * (SUBPIXEL / 2 - u[0]) - bias;
            match dy.signum() {
                0 if k < 0 => return (1, 0),
                0 => {}
                1 => hi = hi.min(k.div_euclid(dy * SUBPIXEL)),
                _ => lo = lo.max(-k.div_euclid(-dy * SUBPIXEL)),
            }
        }
        (lo, hi)
    }
}

impl ScreenTri {
    /// The pixel columns, within `0..width`, that hold every pixel centre of rows `ya..=yb`
    /// the triangle covers: the x extent of the triangle cut to the strip between the first
    /// and the last row's centres (the vertices inside the strip and the edges' crossings of
    /// its two lines), a pixel wider each side; empty (`lo > hi`) where no centre line meets
    /// it. (A long thin triangle's extent within a band's rows, not its whole box.)
    #[inline(always)]
    fn slab_columns(&self, ya: i64, yb: i64, width: usize) -> (i64, i64) {
        let (lo_y, hi_y) = (
            (ya * SUBPIXEL + SUBPIXEL / 2) as f64,
            (yb * SUBPIXEL + SUBPIXEL / 2) as f64,
        );
        // (Comparisons, not `min`/`max`: every value here is finite.)
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..3 {
            let (p, q) = (self.v[i], self.v[(i + 1) % 3]);
            let ([px, py], [qx, qy]) = (p.map(|c| c as f64), q.map(|c| c as f64));
            // The edge's part within the strip: its ends' x.
            let (e0, e1) = if py < qy { (py, qy) } else { (qy, py) };
            let (a, b) = (
                if e0 > lo_y { e0 } else { lo_y },
                if e1 < hi_y { e1 } else { hi_y },
            );
            if a > b {
                continue;
            }
            let (xa, xb) = if py == qy {
                (px, qx)
            } else {
                let k = (qx - px) / (qy - py);
                (px + k * (a - py), px + k * (b - py))
            };
            let (l, h) = if xa < xb { (xa, xb) } else { (xb, xa) };
            lo = if l < lo { l } else { lo };
            hi = if h > hi { h } else { hi };
        }
        if lo > hi {
            return (1, 0);
        }
        // Within a pixel of the computed extent (rounding is far below a pixel): a covered
        // centre `(x + 1/2)·S` in `[lo, hi]` has `x` in `[lo/S - 1/2, hi/S - 1/2]`. (The floor
        // as truncation less one where it went up: no call to `floor`.)
        let floor = |v: f64| {
            let t = v as i64;
            t - ((t as f64) > v) as i64
        };
        let s = SUBPIXEL as f64;
        let xa = (floor(lo / s) - 1).max(0);
        let xb = (floor(hi / s) + 1).min(width as i64 - 1);
        (xa, xb)
    }
}

impl ObjectStage {
    /// Rasterize band `b` (rows `b·band_rows ..`): z-resolve per subsample, then the shadow
    /// polygons on each pixel centre's ray.
    pub fn band(&self, b: u32) -> Band {
        SCRATCH.with(|s| self.band_with(b, &mut s.borrow_mut()))
    }

    /// `band` on this thread's buffers, phase by phase (each phase kept out of line, so that
    /// a profile names it).
    fn band_with(&self, b: u32, sc: &mut Scratch) -> Band {
        let y0 = b * self.band_rows;
        let y1 = (y0 + self.band_rows).min(self.height);
        let pixels = self.width as usize * (y1 - y0) as usize;
        let words = pixels.div_ceil(64);
        self.begin(sc, pixels, words);
        // 1. The surfaces' depth test per subsample.
        self.rasterize(b, y0, y1, sc);
        // (Without walls in the band every count is 0, unless the eye is inside a volume.)
        let walls = !self.shadow_bins[b as usize].is_empty();
        let band = if walls || self.casting.as_ref().is_some_and(|c| c.any_eye) {
            // 2. The surfaces per touched pixel, and which groups show there.
            self.surfaces_for_shadows(y0, pixels, words, sc);
            self.groups_shown(pixels, sc);
            // 3. The shadow polygons on the pixel centres' rays, in front of the last surfaces.
            sc.shadows.clear();
            if walls {
                self.tile_depths(y1 - y0, sc);
                self.shadow_hits(b, y0, y1, sc);
            }
            // 4. Each pixel's surfaces and shadow polygons merged front to back, the shadow
            // runs netted.
            self.bucket_shadows(pixels, sc);
            self.merge(y0, y1, pixels, sc)
        } else {
            // 2–4 with no shadow polygon: each list is its surfaces sorted by depth.
            self.lists_without_shadows(y0, y1, pixels, words, sc)
        };
        sc.dirty = false;
        band
    }

    /// Before a band: the z-buffer, its owners and the touched bits are left clear by every
    /// band (phase 2 resets what phase 1 wrote), so only a new size, or a band that panicked
    /// part-way, needs the whole of them filled.
    #[inline(never)]
    fn begin(&self, sc: &mut Scratch, pixels: usize, words: usize) {
        let n = self.samples as usize;
        if sc.dirty || sc.zbuf.len() < pixels * n || sc.touched.len() < words {
            refill(&mut sc.zbuf, pixels * n, f64::INFINITY);
            refill(&mut sc.owner, pixels * n, u32::MAX);
            refill(&mut sc.touched, words, 0);
            sc.summed.clear();
            sc.summed_met.clear();
        }
        // (Phase 4 leaves every sum it read as `Summed::NONE`.)
        let lights = self.lights.len();
        sc.summing = lights <= 64 && lights * pixels <= MAX_SUMMED;
        if sc.summing && (sc.summed.len() < lights * pixels || sc.summed_met.len() < pixels) {
            refill(&mut sc.summed, lights * pixels, Summed::NONE);
            refill(&mut sc.summed_met, pixels, 0);
        }
        sc.dirty = true;
    }

    /// Phases 2–4 of a band without shadow polygons: each touched pixel's surfaces sorted
    /// stably by depth (what `merge` makes of a list without shadow polygons), written
    /// straight into the band.
    #[inline(never)]
    fn lists_without_shadows(
        &self,
        y0: u32,
        y1: u32,
        pixels: usize,
        words: usize,
        sc: &mut Scratch,
    ) -> Band {
        let mut offsets: Vec<u32> = Vec::with_capacity(pixels + 1);
        let touched: usize = sc.touched[..words]
            .iter()
            .map(|t| t.count_ones() as usize)
            .sum();
        let mut fragments: Vec<Fragment> = Vec::with_capacity(touched);
        self.resolve(y0, words, sc, &mut fragments, true, |_, pix, start, _| {
            offsets.resize(pix, start as u32);
            offsets.push(start as u32);
        });
        offsets.resize(pixels + 1, fragments.len() as u32);
        Band {
            y0,
            y1,
            width: self.width,
            offsets,
            fragments,
        }
    }

    /// Phase 2 of a band with shadow polygons: per touched pixel (in order) its surviving
    /// surfaces, their masks, representative points and depths into `sc.surfaces`, where each
    /// begins into `sc.touched_pixels`, and its last surface's depth into `sc.last_depth`. A
    /// pixel no subsample of which any surface won has an empty list and, its last depth being
    /// -inf, takes no shadow polygon either, so only the touched pixels are visited.
    #[inline(never)]
    fn surfaces_for_shadows(&self, y0: u32, pixels: usize, words: usize, sc: &mut Scratch) {
        refill(&mut sc.last_depth, pixels, f64::NEG_INFINITY);
        sc.surfaces.clear();
        sc.touched_pixels.clear();
        let mut surfaces = std::mem::take(&mut sc.surfaces);
        self.resolve(
            y0,
            words,
            sc,
            &mut surfaces,
            false,
            |sc, pix, start, depth| {
                sc.touched_pixels.push((pix as u32, start as u32));
                sc.last_depth[pix] = depth;
            },
        );
        sc.surfaces = surfaces;
    }

    /// Phase 2, last: per pixel the groups (mod 64) of its surfaces seen from their front, into
    /// `sc.groups`, and the group of its only surface, into `sc.solo`. The tagged walls of
    /// other groups are not collected there (no surface would see them).
    #[inline(never)]
    fn groups_shown(&self, pixels: usize, sc: &mut Scratch) {
        refill(&mut sc.groups, pixels, 0);
        refill(&mut sc.solo, pixels, SEVERAL);
        let Some(c) = &self.casting else {
            return;
        };
        let (touched, surfaces) = (&sc.touched_pixels, &sc.surfaces);
        for (i, &(pix, first)) in touched.iter().enumerate() {
            let end = touched.get(i + 1).map_or(surfaces.len(), |t| t.1 as usize);
            if let [Fragment::Surface(sf)] = &surfaces[first as usize..end] {
                debug_assert!(c.group[sf.tri as usize] < SEVERAL);
                sc.solo[pix as usize] = c.group[sf.tri as usize];
            }
            for f in &surfaces[first as usize..end] {
                if let Fragment::Surface(sf) = f {
                    let tri = sf.tri as usize;
                    if c.spares(tri) {
                        sc.groups[pix as usize] |= 1 << (c.group[tri] % 64);
                    }
                }
            }
        }
    }

    /// Phase 3, first: the farthest last surface per tile of `TILE` pixels of each row (rows
    /// `1..=rows` of `sc.tile_max`) and of the whole band (row 0), for `shadow_hits` to skip
    /// the polygons and tiles no pixel of which would take them.
    #[inline(never)]
    fn tile_depths(&self, rows: u32, sc: &mut Scratch) {
        let w = self.width as usize;
        let tiles = w.div_ceil(TILE);
        refill(
            &mut sc.tile_max,
            (rows as usize + 1) * tiles,
            f64::NEG_INFINITY,
        );
        let tile_max = &mut sc.tile_max;
        for (r, row) in sc.last_depth[..rows as usize * w].chunks(w).enumerate() {
            for (tx, tile) in row.chunks(TILE).enumerate() {
                let far = tile.iter().fold(f64::NEG_INFINITY, |m, &d| m.max(d));
                tile_max[(r + 1) * tiles + tx] = far;
                tile_max[tx] = tile_max[tx].max(far); // row 0: the whole band's
            }
        }
    }

    /// Phase 3: the shadow polygons of band `b` on each pixel centre's ray in front of the
    /// pixel's last surface, appended to `sc.shadows` with their pixel, polygon by polygon.
    ///
    /// A polygon's computed depth `fl(fl(fl(a·X) + fl(b·Y)) + c)` is monotone in X and in Y
    /// (each rounding is), so over a rectangle of pixel centres its least value is at the
    /// corner its slopes rise from (left where `a >= 0`, top where `b >= 0`): where that value
    /// is finite and no nearer than every last surface of the rectangle's tiles, no pixel
    /// would take it, and it is skipped whole (per band, then per row and tile). (A finite
    /// corner has finite terms, so every other centre's depth is no less, or NaN: and a NaN
    /// depth is nearer than nothing.)
    #[inline(never)]
    fn shadow_hits(&self, b: u32, y0: u32, y1: u32, sc: &mut Scratch) {
        let w = self.width as usize;
        let tiles = w.div_ceil(TILE);
        let (last_depth, groups, tile_max) = (&sc.last_depth, &sc.groups, &sc.tile_max);
        let (solo, summing) = (&sc.solo, sc.summing);
        let (summed, summed_met) = (&mut sc.summed, &mut sc.summed_met);
        let pixels = (y1 - y0) as usize * w;
        let shadows = &mut sc.shadows;
        let s = SUBPIXEL as f64;
        let centre = |v: i64| (v * SUBPIXEL + SUBPIXEL / 2) as f64 / s;
        let bin = &self.shadow_bins[b as usize];
        for (i, &ti) in bin.iter().enumerate() {
            if let Some(&next) = bin.get(i + PREFETCH) {
                prefetch(self.shadows.get(next));
            }
            let t = self.shadows.get(ti);
            let Some(Slot {
                light,
                opens,
                shared,
            }) = t.shadow
            else {
                continue;
            };
            let depth_at = |x: i64, zy: f64| t.zplane[0] * centre(x) + zy + t.zplane[2];
            let (ya, yb) = (
                (t.rows.0 as i64).max(y0 as i64),
                (t.rows.1 as i64).min(y1 as i64 - 1),
            );
            if ya > yb {
                continue;
            }
            // The columns of the pixels whose centre it may cover in these rows, within the
            // wall's reach.
            let (xa, xb) = t.slab_columns(ya, yb, w);
            let (xa, xb) = (xa.max(t.cols.0 as i64), xb.min(t.cols.1 as i64));
            if xa > xb {
                continue;
            }
            // Skipped where every tile's farthest last surface is no farther than the nearest
            // corner (where that is not finite, where every tile is empty).
            let (za, zb) = (t.zplane[1] * centre(ya), t.zplane[1] * centre(yb));
            let (right, low) = (t.zplane[0] < 0.0, t.zplane[1] < 0.0);
            let z_near = if low { zb } else { za };
            let nearest = |x0: i64, x1: i64| depth_at(if right { x1 } else { x0 }, z_near);
            // Whether it counts for every surface (its group's walls are found where the group
            // shows), and whether for its group (a tagged wall, shared or not).
            let everyone = t.src == EVERYONE || shared;
            let tagged = t.src != EVERYONE;
            let near = match nearest(xa, xb) {
                d if d.is_finite() => d,
                _ => f64::NEG_INFINITY,
            };
            let (ta, tb) = (xa as usize / TILE, xb as usize / TILE);
            if tile_max[ta..=tb].iter().all(|&far| far <= near) {
                continue;
            }
            // The same per tile column of the box (its part of the box, against the column's
            // farthest last surface in the band): only the columns from the first to the last
            // that may take the polygon are scanned.
            let mut cols = (i64::MAX, i64::MIN);
            for (tx, &far) in tile_max.iter().enumerate().take(tb + 1).skip(ta) {
                if far == f64::NEG_INFINITY {
                    continue;
                }
                let x0 = ((tx * TILE) as i64).max(xa);
                let x1 = ((tx * TILE + TILE - 1) as i64).min(xb);
                let d = nearest(x0, x1);
                if d.is_finite() && d >= far {
                    continue;
                }
                cols = (cols.0.min(x0), x1);
            }
            if cols.0 > cols.1 {
                continue;
            }
            // The rows' pixels whose centre the polygon covers: `centre_span`'s, carried from
            // row to row (the same edge tests at the centre's offset).
            let [p0, p1, p2] = t.v;
            let edges = [(p0, p1), (p1, p2), (p2, p0)];
            let half = SUBPIXEL / 2;
            let reach = map3(edges, |(u, v)| {
                (v[0] - u[0]) * half - (v[1] - u[1]) * half - !owns_edge(u, v) as i64
            });
            let mut spans = [(0, 0); MAX_BAND_ROWS as usize];
            let spans = &mut spans[..(yb - ya + 1) as usize];
            Spans::new(edges, reach, ya, cols).rows(spans);
            for (y, &(xa, xb)) in (ya..).zip(spans.iter()) {
                if xa > xb {
                    continue;
                }
                let zy = t.zplane[1] * centre(y);
                let r = (y as usize - y0 as usize) * w;
                let row_tiles = &tile_max[(y as usize - y0 as usize + 1) * tiles..];
                let mut x = xa;
                while x <= xb {
                    // The rest of this tile.
                    let end = (((x as usize / TILE) + 1) * TILE - 1).min(xb as usize) as i64;
                    let far = row_tiles[x as usize / TILE];
                    let d = depth_at(if right { end } else { x }, zy);
                    if far == f64::NEG_INFINITY || (d.is_finite() && d >= far) {
                        x = end + 1;
                        continue;
                    }
                    // The pixel centres' x, `centre(x)` (a half-integer: exact), stepped by 1.
                    let mut cx = x as f64 + 0.5;
                    let (lo, hi) = (r + x as usize, r + end as usize + 1);
                    for (pix, (&last, &shown)) in
                        (lo..hi).zip(last_depth[lo..hi].iter().zip(&groups[lo..hi]))
                    {
                        let depth = t.zplane[0] * cx + zy + t.zplane[2];
                        cx += 1.0;
                        // (No depth is nearer than a pixel without surfaces' -inf.) A tagged
                        // wall counts only where its group shows.
                        if depth < last {
                            let shows = tagged && (shown >> (t.src % 64)) & 1 == 1;
                            let only = solo[pix];
                            if summing && only != SEVERAL {
                                // A pixel of one surface: what `Counts::wall` would make of
                                // it, made here.
                                if everyone || shows {
                                    let l = light as usize - 1;
                                    summed_met[pix] |= 1 << l;
                                    let k = if opens { 1 } else { -1 };
                                    summed[l * pixels + pix].wall(
                                        depth,
                                        k,
                                        everyone,
                                        shows && t.src == only,
                                    );
                                }
                                continue;
                            }
                            let hit = |group| {
                                (
                                    pix as u32,
                                    ShadowFragment {
                                        light,
                                        opens,
                                        depth,
                                        group,
                                    },
                                )
                            };
                            if everyone {
                                shadows.push(hit(EVERYONE));
                            }
                            if shows {
                                shadows.push(hit(t.src));
                            }
                        }
                    }
                    x = end + 1;
                }
            }
        }
    }

    /// Phase 4, first: `sc.shadows` bucketed by pixel (a stable counting sort) into
    /// `sc.shadow_sorted`; `sc.shadow_start[i]` is then the end of pixel `i`'s shadow polygons
    /// (the start of pixel `i + 1`'s).
    #[inline(never)]
    fn bucket_shadows(&self, pixels: usize, sc: &mut Scratch) {
        refill(&mut sc.shadow_start, pixels + 1, 0);
        let (start, shadows) = (&mut sc.shadow_start, &sc.shadows);
        for it in shadows.iter() {
            start[it.0 as usize + 1] += 1;
        }
        if !shadows.is_empty() {
            for i in 0..pixels {
                start[i + 1] += start[i];
            }
        }
        let none = ShadowFragment {
            light: 0,
            opens: false,
            depth: 0.0,
            group: EVERYONE,
        };
        refill(&mut sc.shadow_sorted, shadows.len(), none);
        let sorted = &mut sc.shadow_sorted;
        for &(pix, f) in shadows.iter() {
            let k = &mut start[pix as usize];
            sorted[*k as usize] = f;
            *k += 1;
        }
    }

    /// Phase 4: per touched pixel, its surfaces front to back (sorted stably by depth), each
    /// after the shadow polygons in front of it (at equal depth a surface before a shadow
    /// polygon), walked with the shadow counts so that before each surface only the shadow
    /// polygons that bring the counters to what it must see are emitted (`Counts`). Every
    /// shadow polygon kept is on a touched pixel (the others' last depth is -inf), and every
    /// touched pixel has a surface.
    #[inline(never)]
    fn merge(&self, y0: u32, y1: u32, pixels: usize, sc: &mut Scratch) -> Band {
        let (start, sorted) = (&sc.shadow_start, &sc.shadow_sorted);
        let (surfaces, touched, list) = (&sc.surfaces, &sc.touched_pixels, &mut sc.list);
        let gaps = &mut sc.gaps;
        let (summing, summed, summed_met) = (sc.summing, &mut sc.summed, &mut sc.summed_met);
        let mut offsets: Vec<u32> = Vec::with_capacity(pixels + 1);
        // (Room for the shadow polygons kept too, so that the list seldom grows part-way: most
        // walls net out, leaving a few a surface — the demo keeps 2.5 a surface.)
        let mut fragments: Vec<Fragment> = Vec::with_capacity(4 * surfaces.len() + sorted.len());
        let casting = self
            .casting
            .as_ref()
            .expect("shadow polygons without casting data");
        let mut counts = Counts::new(casting);
        for (i, &(pix, first)) in touched.iter().enumerate() {
            let pix = pix as usize;
            offsets.resize(pix, fragments.len() as u32);
            offsets.push(fragments.len() as u32);
            let end = touched.get(i + 1).map_or(surfaces.len(), |t| t.1 as usize);
            let surf = &surfaces[first as usize..end];
            let shadow_begin = if pix == 0 { 0 } else { start[pix - 1] as usize };
            let shad = &sorted[shadow_begin..start[pix] as usize];
            counts.clear();
            if let [only] = surf {
                // One surface (most pixels): every shadow polygon kept lies in front of it
                // (summed in phase 3, or listed).
                if summing {
                    counts.take(summed, &mut summed_met[pix], pix, pixels);
                }
                shad.iter().for_each(|s| counts.wall(s));
                counts.surface(self, only, &mut fragments);
                continue;
            }
            // The surfaces front to back; each shadow polygon's place among them: after those
            // no farther than it. (The walls between two surfaces are counted in the order
            // found: a count and a greatest depth do not depend on it.)
            list.clear();
            list.extend_from_slice(surf);
            sort_stable(list, |a, b| a.depth().total_cmp(&b.depth()));
            gaps.clear();
            gaps.extend(shad.iter().map(|s| {
                list.iter()
                    .take_while(|f| f.depth().total_cmp(&s.depth).is_le())
                    .count()
            }));
            for (i, f) in list.iter().enumerate() {
                for (s, _) in shad.iter().zip(gaps.iter()).filter(|(_, &g)| g == i) {
                    counts.wall(s);
                }
                counts.surface(self, f, &mut fragments);
            }
            // (Shadow polygons behind the last surface change nothing.)
        }
        offsets.resize(pixels + 1, fragments.len() as u32);
        Band {
            y0,
            y1,
            width: self.width,
            offsets,
            fragments,
        }
    }

    /// Phase 1 of `band`: the surfaces' depth test per subsample (a smaller `z_ndc` is
    /// nearer; at equal depth the earlier triangle keeps the subsample). Writes the nearest
    /// depth and its screen triangle per subsample, and marks the pixels touched.
    #[inline(never)]
    fn rasterize(&self, b: u32, y0: u32, y1: u32, sc: &mut Scratch) {
        let (w, n) = (self.width as usize, self.samples as usize);
        let (zbuf, owner, touched) = (&mut sc.zbuf, &mut sc.owner, &mut sc.touched);
        let s = SUBPIXEL as f64;
        let offs = &mut sc.offs;
        refill(offs, n, [0i64; 3]);
        let zy = &mut sc.zy;
        refill(zy, n, 0.0);
        let pattern = &self.pattern[..];
        // The subsamples' x offsets in pixels (exact: 8 fraction bits).
        let sxf = &mut sc.sxf;
        sxf.clear();
        sxf.extend(pattern.iter().map(|&(sx, _)| sx as f64 / s));
        let bin = &self.surface_bins[b as usize];
        for (i, &ti) in bin.iter().enumerate() {
            if let Some(&next) = bin.get(i + PREFETCH) {
                prefetch(self.surfaces.get(next));
            }
            let t = self.surfaces.get(ti);
            let (ya, yb) = (
                (t.rows.0 as i64).max(y0 as i64),
                (t.rows.1 as i64).min(y1 as i64 - 1),
            );
            if ya > yb {
                continue;
            }
            // Every subsample the triangle covers lies in its closed vertex box, and pattern
            // offsets are within (0, SUBPIXEL): pixels outside the box's columns cover none.
            let xs = map3(t.v, |p| p[0].div_euclid(SUBPIXEL));
            let bx0 = xs[0].min(xs[1]).min(xs[2]).max(0);
            let bx1 = xs[0].max(xs[1]).max(xs[2]).min(w as i64 - 1);
            if bx0 > bx1 {
                continue;
            }
            // Edge functions at the pixel's origin, plus each subsample's offset (the bias
            // makes `>= 0` the top-left rule's test).
            let [a, bb, c] = t.v;
            let edges = [(a, bb), (bb, c), (c, a)];
            let bias = map3(edges, |(u, v)| !owns_edge(u, v) as i64);
            for (si, &(sx, sy)) in pattern.iter().enumerate() {
                for (k, &(u, v)) in edges.iter().enumerate() {
                    offs[si][k] = (v[0] - u[0]) * sy - (v[1] - u[1]) * sx - bias[k];
                }
            }
            // One pixel to the right: each edge function drops by dy · SUBPIXEL.
            let step = map3(edges, |(u, v)| (v[1] - u[1]) * SUBPIXEL);
            // Per edge the largest subsample offset: the row's x range per edge below is that
            // of its most favourable subsample, so that no covering pixel is left out.
            let reach = map3([0, 1, 2], |k| offs.iter().map(|o| o[k]).max().unwrap_or(0));
            let mut spans = [(0, 0); MAX_BAND_ROWS as usize];
            let spans = &mut spans[..(yb - ya + 1) as usize];
            Spans::new(edges, reach, ya, (bx0, bx1)).rows(spans);
            for (y, &(xa, xb)) in (ya..).zip(spans.iter()) {
                if xa > xb {
                    continue;
                }
                let row = (y as usize - y0 as usize) * w;
                if n == 1 {
                    // One subsample: the range is exactly the pixels it covers, so only the
                    // depth test is left. The range is marked touched whole (a touched pixel
                    // that no surface won makes no fragment).
                    let sy = pattern[0].1;
                    let (za, zc) = (t.zplane[0], t.zplane[2]);
                    let zy = t.zplane[1] * ((y * SUBPIXEL + sy) as f64 / s);
                    // The subsample's x, `(x·S + sx) / S`, kept as a float stepped by 1 (exact:
                    // an integer and a fraction of 8 bits, as the division gives it).
                    let mut qx = xa as f64 + sxf[0];
                    let (lo, hi) = (row + xa as usize, row + xb as usize + 1);
                    for (zp, op) in zbuf[lo..hi].iter_mut().zip(&mut owner[lo..hi]) {
                        let z = za * qx + zy + zc;
                        let keep = z < *zp;
                        *zp = if keep { z } else { *zp };
                        *op = if keep { ti } else { *op };
                        qx += 1.0;
                    }
                    mark(touched, lo, hi);
                    continue;
                }
                // The depth plane's y term per subsample (the same products as `depth`).
                for (si, &(_, sy)) in pattern.iter().enumerate() {
                    zy[si] = t.zplane[1] * ((y * SUBPIXEL + sy) as f64 / s);
                }
                let e_row = map3(edges, |(u, v)| edge(u, v, [0, y * SUBPIXEL]));
                let e0 = map3([0, 1, 2], |k| e_row[k] - step[k] * xa);
                let run = Run {
                    e0,
                    step,
                    xs: (xa, xb),
                    row,
                    zplane: t.zplane,
                    tri: ti,
                };
                // Common counts with their loops unrolled, the others as they come.
                match n {
                    4 => run.test::<4>(offs, sxf, zy, zbuf, owner),
                    16 => run.test::<16>(offs, sxf, zy, zbuf, owner),
                    _ => run.test::<0>(offs, sxf, zy, zbuf, owner),
                }
                // The range marked touched whole, as above.
                mark(touched, row + xa as usize, row + xb as usize + 1);
            }
        }
    }

    /// Phase 2 of `band`: per touched pixel in order, its surfaces (grouped by triangle in
    /// the order of their first subsample) appended to `out`, with `sort` sorted stably by
    /// depth (a surface-only list of phase 4); `pixel(sc, pix, start, last)` is told where
    /// the pixel's begin and the farthest depth among them (-inf if none is greater). Resets
    /// the z-buffer entries, owners and touched bits it reads.
    #[inline(never)]
    fn resolve(
        &self,
        y0: u32,
        words: usize,
        sc: &mut Scratch,
        out: &mut Vec<Fragment>,
        sort: bool,
        mut pixel: impl FnMut(&mut Scratch, usize, usize, f64),
    ) {
        let (w, n) = (self.width as usize, self.samples as usize);
        let s = SUBPIXEL as f64;
        let mut owned = std::mem::take(&mut sc.owned);
        // The pixel's row, counted up (the pixels come in order) rather than divided out.
        let (mut row, mut row_start) = (0usize, 0usize);
        for wi in 0..words {
            let mut bits = std::mem::take(&mut sc.touched[wi]);
            while bits != 0 {
                let pix = wi * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                while pix >= row_start + w {
                    (row, row_start) = (row + 1, row_start + w);
                }
                let (px, py) = ((pix - row_start) as f64, row as f64 + y0 as f64);
                if n == 1 {
                    // One subsample: what the loop below finds, without the list (its
                    // centroid is its position, `sum / 1`; its depth range one depth).
                    let c = std::mem::replace(&mut sc.owner[pix], u32::MAX);
                    if c == u32::MAX {
                        continue; // touched (a whole span is marked) but won by none
                    }
                    let z = std::mem::replace(&mut sc.zbuf[pix], f64::INFINITY);
                    let (sx, sy) = self.pattern[0];
                    let t = self.surfaces.get(c);
                    let centroid = [px + sx as f64 / s, py + sy as f64 / s];
                    let centre = [px + 0.5, py + 0.5];
                    let depth = t.depth(centre).clamp(z, z);
                    let weights = t.weights(centroid, self.interpolation);
                    let start = out.len();
                    out.push(Fragment::Surface(SurfaceFragment {
                        tri: t.src,
                        weights,
                        mask: 1,
                        depth,
                    }));
                    pixel(sc, pix, start, f64::NEG_INFINITY.max(depth));
                    continue;
                }
                owned.clear();
                for si in 0..n {
                    let k = pix * n + si;
                    let c = std::mem::replace(&mut sc.owner[k], u32::MAX);
                    if c == u32::MAX {
                        continue;
                    }
                    let z = std::mem::replace(&mut sc.zbuf[k], f64::INFINITY);
                    let (sx, sy) = self.pattern[si];
                    let pos = [sx as f64 / s, sy as f64 / s];
                    match owned.iter_mut().find(|o| o.0 == c) {
                        Some(o) => {
                            o.1 |= 1 << si;
                            o.2 = [o.2[0] + pos[0], o.2[1] + pos[1]];
                            o.3 = o.3.min(z);
                            o.4 = o.4.max(z);
                        }
                        None => owned.push((c, 1 << si, pos, z, z)),
                    }
                }
                if owned.is_empty() {
                    continue; // an empty list, as an untouched pixel's
                }
                let start = out.len();
                let mut last = f64::NEG_INFINITY;
                for &(c, mask, sum, zmin, zmax) in owned.iter() {
                    let t = self.surfaces.get(c);
                    let k = mask.count_ones() as f64;
                    let centroid = [px + sum[0] / k, py + sum[1] / k];
                    let centre = [px + 0.5, py + 0.5];
                    let depth = t.depth(centre).clamp(zmin, zmax);
                    let weights = t.weights(centroid, self.interpolation);
                    last = last.max(depth);
                    out.push(Fragment::Surface(SurfaceFragment {
                        tri: t.src,
                        weights,
                        mask,
                        depth,
                    }));
                }
                if sort && out.len() - start > 1 {
                    sort_stable(&mut out[start..], |a, b| a.depth().total_cmp(&b.depth()));
                }
                pixel(sc, pix, start, last);
            }
        }
        sc.owned = owned;
    }
}

/// A pixel's shadow counts as its list is walked front to back (docs/interpretations.md,
/// entries 20–24): the walls met so far, per light and for each group, and the value the
/// shading stage's counter holds. Before each surface the object stage emits the shadow
/// polygons that take the counter from what it holds to 1 where the surface is in a volume
/// and 0 where it is in none (`Casting::count`: the walls in front of it, corrected for the
/// surface's own volumes and for those that contain the eye). A wall entered and left again
/// in front of every surface leaves the stream.
struct Counts {
    /// Per light (slot − 1): its walls so far (`Summed`), the counter's value.
    sums: Vec<Summed>,
    counter: Vec<i32>,
    /// `(group, light, net)` of the walls of groups so far.
    groups: Vec<(u32, u16, i32)>,
    /// Per light, a surface's own group's net count from `groups` (`surface`'s working
    /// vector).
    own: Vec<i32>,
    /// Bit per light: a wall of it met since the pixel began (`sums`, `groups` and `counter`
    /// are their initial values for every other light).
    met: Vec<u64>,
    /// Bit per light: a volume of it contains the eye (`Casting::eye_total` not zero). A
    /// light in neither set needs no shadow polygon: its count is 0.
    eye: Vec<u64>,
}

impl Counts {
    fn new(casting: &Casting) -> Counts {
        let lights = casting.lights;
        let words = lights.div_ceil(64).max(1);
        // (`eye_group` counts triangles crossed, each part of `eye_total`: where the total is
        // 0 so is every group's.)
        let mut eye = vec![0u64; words];
        for (l, _) in casting.eye_total.iter().enumerate().filter(|e| *e.1 != 0) {
            eye[l / 64] |= 1 << (l % 64);
        }
        Counts {
            sums: vec![Summed::NONE; lights],
            counter: vec![0; lights],
            groups: Vec::new(),
            own: vec![0; lights],
            met: vec![0; words],
            eye,
        }
    }

    /// A new pixel: the counters are reset (those of the lights met or containing the eye:
    /// the others' are).
    fn clear(&mut self) {
        for (w, m) in self.met.iter_mut().enumerate() {
            let mut bits = std::mem::take(m) | self.eye[w];
            while bits != 0 {
                let l = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                self.sums[l] = Summed::NONE;
                self.counter[l] = 0;
            }
        }
        self.groups.clear();
    }

    /// The walls of a pixel of one surface as phase 3 summed them (light `l`'s at
    /// `summed[l · pixels + pix]`; `met`: the lights met), for a cleared `Counts`: what
    /// `wall` would make of them one by one. The sums are left `Summed::NONE`, `met` 0.
    #[inline]
    fn take(&mut self, summed: &mut [Summed], met: &mut u64, pix: usize, pixels: usize) {
        let mut bits = std::mem::take(met);
        self.met[0] |= bits;
        while bits != 0 {
            let l = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.sums[l] = std::mem::replace(&mut summed[l * pixels + pix], Summed::NONE);
        }
    }

    /// A wall on the pixel centre's ray (a tagged one counts only for its group's lit
    /// surfaces).
    #[inline]
    fn wall(&mut self, s: &ShadowFragment) {
        let l = s.light as usize - 1;
        let k = if s.opens { 1 } else { -1 };
        self.met[l / 64] |= 1 << (l % 64);
        // (A tagged wall's count is its group's: in `groups`, not in the sums' `own`.)
        self.sums[l].wall(s.depth, k, s.group == EVERYONE, false);
        if s.group != EVERYONE {
            match self
                .groups
                .iter_mut()
                .find(|g| g.0 == s.group && g.1 == s.light)
            {
                Some(g) => g.2 += k,
                None => self.groups.push((s.group, s.light, k)),
            }
        }
    }

    /// Surface `f` (a `Fragment::Surface`): the shadow polygons that bring each light's
    /// counter to the count `f` must see, in depth order, then `f`, appended to `out`.
    fn surface(&mut self, stage: &ObjectStage, f: &Fragment, out: &mut Vec<Fragment>) {
        let Fragment::Surface(sf) = f else {
            return;
        };
        let casting = stage
            .casting
            .as_ref()
            .expect("shadow polygons without casting data");
        let tri = sf.tri as usize;
        // Its smooth normal and point, for the lights that ask whether it faces them (made
        // at the first that asks).
        let mut smooth = None;
        let group = casting.group[tri];
        // Per light, the net count of its own group's walls so far (one pass over them, or
        // as summed: then there are no groups).
        let from_groups = group != EVERYONE && !self.groups.is_empty();
        if from_groups {
            self.own.fill(0);
            for g in self.groups.iter().filter(|g| g.0 == group) {
                self.own[g.1 as usize - 1] += g.2;
            }
        }
        let first = out.len();
        // Only the lights met or containing the eye: every other light's count is 0, its
        // counter 0, so it takes no shadow polygon.
        for w in 0..self.met.len() {
            let mut bits = self.met[w] | self.eye[w];
            while bits != 0 {
                let l = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let own = if from_groups {
                    self.own[l]
                } else {
                    self.sums[l].own
                };
                let faces =
                    || stage.faces_light(smooth.get_or_insert_with(|| stage.interpolated(sf)), l);
                // Only zero or not matters to the counter (section 3.3): a surface in several
                // volumes needs it at 1, not at their number (interpretation 23).
                let want = casting.count(tri, l, self.sums[l].walls, own, faces).min(1);
                // (The counter and `want` are 0 or 1: one shadow polygon at most.)
                let step = want - self.counter[l];
                if step != 0 {
                    let depth = match self.sums[l].depth {
                        d if d == f64::NEG_INFINITY => sf.depth,
                        d => d,
                    };
                    out.push(Fragment::Shadow(ShadowFragment {
                        light: l as u16 + 1,
                        opens: step > 0,
                        depth,
                        group: EVERYONE,
                    }));
                }
                self.counter[l] = want;
                self.sums[l].depth = f64::NEG_INFINITY;
            }
        }
        if out.len() - first > 1 {
            sort_stable(&mut out[first..], |a, b| a.depth().total_cmp(&b.depth()));
        }
        out.push(*f);
    }
}

/// `v.sort_by(cmp)`: a stable sort, so the same order (a stable sort's result is fixed by the
/// comparison); short slices, the lists of a pixel, by insertion, without the library's
/// set-up.
#[inline]
fn sort_stable<T: Copy>(v: &mut [T], cmp: impl Fn(&T, &T) -> std::cmp::Ordering) {
    if v.len() > 24 {
        v.sort_by(cmp);
        return;
    }
    for i in 1..v.len() {
        let x = v[i];
        let mut j = i;
        while j > 0 && cmp(&x, &v[j - 1]) == std::cmp::Ordering::Less {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = x;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proof_stream::WorldLight;

    /// A fixed-seed generator (printed by the test on failure through the triangle).
    fn lcg(state: &mut u64) -> i64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (*state >> 33) as i64
    }

    /// A random screen triangle for 64-pixel-wide tests: vertices within a few pixels of the
    /// image, some far, some snapped to pixel centres (with `edges`, to pixel edges too);
    /// `None` where it is degenerate.
    fn random_tri(seed: &mut u64, edges: bool) -> Option<ScreenTri> {
        let mut v = [[0i64; 2]; 3];
        for p in &mut v {
            let range = if lcg(seed) % 8 == 0 {
                4 * 256 * 64
            } else {
                80 * 256
            };
            for c in p.iter_mut() {
                *c = lcg(seed) % range - 8 * 256;
                if lcg(seed) % 4 == 0 {
                    let half = if edges { 128 * (lcg(seed) % 2) } else { 128 };
                    *c = (*c).div_euclid(256) * 256 + half;
                }
            }
        }
        let area2 = edge(v[0], v[1], v[2]);
        if area2 == 0 {
            return None;
        }
        if area2 < 0 {
            v.swap(1, 2);
        }
        Some(ScreenTri {
            v,
            area2: area2.abs(),
            z: [0.0; 3],
            inv_w: [1.0; 3],
            bary: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            src: 0,
            shadow: None,
            rows: (0, 0),
            cols: (i32::MIN, i32::MAX),
            zplane: [0.0; 3],
        })
    }

    /// A screen triangle of the vertices `v` (1/256 pixel) at the constant depth `z`, set up as
    /// `fan_triangle` sets one up; `None` where it is degenerate.
    fn flat_tri(mut v: [[i64; 2]; 3], z: f64, src: u32) -> Option<ScreenTri> {
        let area2 = edge(v[0], v[1], v[2]);
        if area2 == 0 {
            return None;
        }
        if area2 < 0 {
            v.swap(1, 2);
        }
        let ys = v.map(|p| p[1].div_euclid(SUBPIXEL));
        Some(ScreenTri {
            v,
            area2: area2.abs(),
            z: [z; 3],
            inv_w: [1.0; 3],
            bary: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            src,
            shadow: None,
            rows: (
                *ys.iter().min().unwrap() as i32,
                *ys.iter().max().unwrap() as i32,
            ),
            cols: (i32::MIN, i32::MAX),
            zplane: [0.0, 0.0, z],
        })
    }

    /// An object stage of the screen triangles `tris` alone (no sources, lights or shadows).
    fn stage_of(width: u32, height: u32, samples: u32, tris: &[ScreenTri]) -> ObjectStage {
        let band_rows = crate::band_rows(width, samples);
        let bands = height.div_ceil(band_rows) as usize;
        let mut stage = ObjectStage {
            width,
            height,
            samples,
            band_rows,
            pattern: proof_scene::samples::pattern(samples),
            interpolation: Interpolation::Linear,
            sources: Vec::new(),
            lights: Vec::new(),
            ambient: None,
            surfaces: crate::Tris::default(),
            shadows: crate::Tris::default(),
            surface_bins: vec![Vec::new(); bands],
            shadow_bins: vec![Vec::new(); bands],
            shadow_triangles: 0,
            casting: None,
        };
        let mut chunk = crate::Chunk::with_capacity(tris.len());
        chunk.tris.extend_from_slice(tris);
        chunk.bin_from(0, bands, band_rows);
        stage
            .surfaces
            .push(chunk, &mut stage.surface_bins, "surfaces")
            .unwrap();
        stage
    }

    /// Per subsample (`(y · width + x) · samples + s`), the source triangles whose fragments
    /// hold it in the stage's bands, and each pixel's list checked in depth order.
    fn owners(stage: &ObjectStage) -> Vec<Vec<u32>> {
        let (w, n) = (stage.width as usize, stage.samples as usize);
        let mut out = vec![Vec::new(); w * stage.height as usize * n];
        for b in 0..stage.bands() {
            let band = stage.band(b);
            for y in band.y0..band.y1 {
                for x in 0..stage.width {
                    let list = band.pixel(x, y);
                    for pair in list.windows(2) {
                        assert!(pair[0].depth() <= pair[1].depth(), "({x}, {y}): {list:?}");
                    }
                    for f in list {
                        let Fragment::Surface(f) = f else {
                            panic!("a shadow polygon without shadows");
                        };
                        for s in (0..n).filter(|&s| (f.mask >> s) & 1 == 1) {
                            out[(y as usize * w + x as usize) * n + s].push(f.tri);
                        }
                    }
                }
            }
        }
        out
    }

    /// A mesh of triangles sharing their edges, tiling a rectangle (its inner vertices moved
    /// off the grid, many onto subsample positions, so that edges pass through subsamples),
    /// covers each subsample inside the rectangle exactly once and none outside, one triangle
    /// at a time as all together.
    #[test]
    fn shared_edges_neither_gap_nor_double() {
        let (w, h, mut seed) = (40u32, 32u32, 0xed9e_u64);
        for samples in [1u32, 4, 16] {
            // Every vertex on a multiple of 8, the subsamples' offsets odd multiples of 8 (16
            // subsamples): many edges pass through subsamples.
            let (cols, rows, cell) = (6usize, 5usize, 5 * SUBPIXEL + 48);
            let (x0, y0) = (3 * SUBPIXEL + 16, 2 * SUBPIXEL + 32);
            let (x1, y1) = (x0 + cols as i64 * cell, y0 + rows as i64 * cell);
            // Jitter in multiples of 8, up to a quarter cell (every quad stays convex), none
            // for half the coordinates (vertical and horizontal edges).
            let mut jitter = || (lcg(&mut seed) % 2) * (lcg(&mut seed) % 81 - 40) * 8;
            let mut p = vec![[0i64; 2]; (cols + 1) * (rows + 1)];
            for j in 0..=rows {
                for i in 0..=cols {
                    let mut q = [x0 + i as i64 * cell, y0 + j as i64 * cell];
                    if i > 0 && i < cols {
                        q[0] += jitter();
                    }
                    if j > 0 && j < rows {
                        q[1] += jitter();
                    }
                    p[j * (cols + 1) + i] = q;
                }
            }
            let mut tris = Vec::new();
            for j in 0..rows {
                for i in 0..cols {
                    let at = |di: usize, dj: usize| p[(j + dj) * (cols + 1) + i + di];
                    let (a, b, c, d) = (at(0, 0), at(1, 0), at(1, 1), at(0, 1));
                    // The quad's diagonals alternate.
                    let halves = if (i + j) % 2 == 0 {
                        [[a, b, c], [a, c, d]]
                    } else {
                        [[a, b, d], [b, c, d]]
                    };
                    for v in halves {
                        let z = 0.1 + 0.001 * tris.len() as f64;
                        tris.push(flat_tri(v, z, tris.len() as u32).expect("a proper triangle"));
                    }
                }
            }
            let mut alone = vec![Vec::new(); (w * h * samples) as usize];
            for t in &tris {
                for (k, o) in owners(&stage_of(w, h, samples, &[*t]))
                    .into_iter()
                    .enumerate()
                {
                    alone[k].extend(o);
                }
            }
            let together = owners(&stage_of(w, h, samples, &tris));
            let pattern = proof_scene::samples::pattern(samples);
            let mut on_edges = 0;
            for (k, (a, t)) in alone.iter().zip(&together).enumerate() {
                let (pix, s) = (k / samples as usize, k % samples as usize);
                let (x, y) = ((pix % w as usize) as i64, (pix / w as usize) as i64);
                let q = [x * SUBPIXEL + pattern[s].0, y * SUBPIXEL + pattern[s].1];
                let inside = q[0] > x0 && q[0] < x1 && q[1] > y0 && q[1] < y1;
                let outside = q[0] < x0 || q[0] > x1 || q[1] < y0 || q[1] > y1;
                if inside {
                    on_edges += tris.iter().any(|t| {
                        let [a, b, c] = t.v;
                        [(a, b), (b, c), (c, a)]
                            .iter()
                            .any(|&(u, v)| edge(u, v, q) == 0)
                    }) as usize;
                    assert_eq!(a.len(), 1, "{samples} samples, subsample {q:?}: {a:?}");
                    assert_eq!(t, a, "{samples} samples, subsample {q:?}");
                } else if outside {
                    assert!(a.is_empty() && t.is_empty(), "{samples} samples, {q:?}");
                }
            }
            // (The top-left rule was put to the test.)
            assert!(
                on_edges > samples as usize,
                "{samples} samples: {on_edges} on edges"
            );
        }
    }

    /// Overlapping triangles at different depths: each subsample goes to the nearest of the
    /// triangles that cover it (each rasterized alone), each list is in depth order (checked
    /// by `owners`), a pixel's masks are disjoint.
    #[test]
    fn depth_order() {
        let (w, h, mut seed) = (64u32, 24u32, 0xde97_u64);
        for samples in [1u32, 4, 16] {
            let mut tris = Vec::new();
            while tris.len() < 24 {
                let Some(t) = random_tri(&mut seed, true) else {
                    continue;
                };
                let z = (lcg(&mut seed) % 1000) as f64 / 1000.0 + tris.len() as f64 * 1e-6;
                // (Within the image's rows, as `fan_triangle` keeps them.)
                match flat_tri(t.v, z, tris.len() as u32) {
                    Some(t) if t.rows.1 >= 0 && (t.rows.0 as i64) < h as i64 => tris.push(t),
                    _ => {}
                }
            }
            let mut alone = vec![Vec::new(); (w * h * samples) as usize];
            for t in &tris {
                for (k, o) in owners(&stage_of(w, h, samples, &[*t]))
                    .into_iter()
                    .enumerate()
                {
                    alone[k].extend(o);
                }
            }
            let together = owners(&stage_of(w, h, samples, &tris));
            for (k, (a, t)) in alone.iter().zip(&together).enumerate() {
                let nearest = a
                    .iter()
                    .copied()
                    .min_by(|&i, &j| tris[i as usize].z[0].total_cmp(&tris[j as usize].z[0]));
                assert_eq!(t.len(), nearest.is_some() as usize, "subsample {k}: {t:?}");
                assert_eq!(t.first().copied(), nearest, "subsample {k}: {a:?}");
            }
        }
    }

    /// The columns a band's shadow-polygon scan starts from hold every pixel of those rows
    /// whose centre the triangle covers.
    #[test]
    fn strip_columns_hold_every_covered_centre() {
        let (width, mut seed) = (64u32, 0x5791_u64);
        for _ in 0..4000 {
            let Some(t) = random_tri(&mut seed, true) else {
                continue;
            };
            let ya = lcg(&mut seed) % 80 - 10;
            let yb = ya + lcg(&mut seed) % 9;
            let (lo, hi) = t.slab_columns(ya, yb, width as usize);
            for y in ya..=yb {
                for x in 0..width as i64 {
                    let centre = [x * SUBPIXEL + SUBPIXEL / 2, y * SUBPIXEL + SUBPIXEL / 2];
                    if t.covers(centre) {
                        assert!(x >= lo && x <= hi, "{:?} rows {ya}..={yb}: {x}", t.v);
                    }
                }
            }
        }
    }

    /// The merge nets each pixel's run of shadow polygons in front of each surface: walking a
    /// list's shadow polygons (+1 opens, −1 closes) brings every light's counter, at each
    /// surface, to 1 where the walls in front of it (all of them, counted one by one) leave a
    /// positive count and to 0 where they do not.
    #[test]
    fn netting_shadow_runs_leaves_every_surfaces_count() {
        let (w, lights, mut seed) = (8u32, 3usize, 0x9e77_u64);
        let mut stage = stage_of(w, MAX_BAND_ROWS, 1, &[]);
        let light = WorldLight::Directional {
            direction: [0.0, 1.0, 0.0],
            intensity: [0.1; 3],
        };
        stage.lights = vec![light; lights];
        stage.casting = Some(crate::Casting {
            front_seen: vec![false; 8],
            group: vec![EVERYONE; 8],
            back: vec![0; 8],
            words: 1,
            eye_total: vec![0; lights],
            eye_group: Vec::new(),
            lights,
            any_eye: false,
        });
        let pixels = (w * MAX_BAND_ROWS) as usize;
        for _ in 0..300 {
            let mut sc = Scratch::default();
            // Per pixel 1 to 4 surfaces (some at equal depths), walls in front of the last.
            let mut walls: Vec<Vec<ShadowFragment>> = vec![Vec::new(); pixels];
            for (pix, walls) in walls.iter_mut().enumerate() {
                if lcg(&mut seed) % 5 == 0 {
                    continue; // untouched
                }
                sc.touched_pixels
                    .push((pix as u32, sc.surfaces.len() as u32));
                let mut far = 0.0f64;
                for tri in 0..1 + lcg(&mut seed) % 4 {
                    let depth = (lcg(&mut seed) % 16) as f64 / 16.0;
                    far = far.max(depth);
                    sc.surfaces.push(Fragment::Surface(SurfaceFragment {
                        tri: tri as u32,
                        weights: [1.0, 0.0, 0.0],
                        mask: 1,
                        depth,
                    }));
                }
                for _ in 0..lcg(&mut seed) % 12 {
                    let depth = (lcg(&mut seed) % 64) as f64 / 64.0;
                    if depth < far {
                        let light = (1 + lcg(&mut seed) % lights as i64) as u16;
                        let opens = lcg(&mut seed) % 2 == 0;
                        let group = EVERYONE;
                        let f = ShadowFragment {
                            light,
                            opens,
                            depth,
                            group,
                        };
                        walls.push(f);
                        sc.shadows.push((pix as u32, f));
                    }
                }
            }
            stage.bucket_shadows(pixels, &mut sc);
            let band = stage.merge(0, MAX_BAND_ROWS, pixels, &mut sc);
            for (pix, walls) in walls.iter().enumerate() {
                let (x, y) = (pix as u32 % w, pix as u32 / w);
                let list = band.pixel(x, y);
                let mut counter = vec![0i32; lights];
                for f in list {
                    match f {
                        Fragment::Shadow(s) => {
                            counter[s.light as usize - 1] += if s.opens { 1 } else { -1 };
                        }
                        Fragment::Surface(sf) => {
                            for (l, &c) in counter.iter().enumerate() {
                                let net: i32 = walls
                                    .iter()
                                    .filter(|s| s.light as usize == l + 1 && s.depth < sf.depth)
                                    .map(|s| if s.opens { 1 } else { -1 })
                                    .sum();
                                let want = (net > 0) as i32;
                                assert_eq!(
                                    c, want,
                                    "pixel {pix}, light {l}: {list:?} from {walls:?}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn floor_div_is_div_euclid() {
        let mut seed = 0xf100_u64;
        let mut cases = vec![(0, 1), (-1, 1), (1, 1), (-7, 2), (7, 2), (-6, 3), (6, 3)];
        for big in [(1i64 << 52) - 1, 1 << 52, (1 << 53) + 1, i64::MAX / 2] {
            cases.extend([
                (big, 3),
                (-big, 3),
                (big, big),
                (-big, big - 1),
                (big - 1, big),
            ]);
        }
        for _ in 0..200_000 {
            let e = (lcg(&mut seed) << 20 | lcg(&mut seed)) - (1 << 50);
            let d = (lcg(&mut seed) >> (lcg(&mut seed) % 31)).max(1);
            cases.extend([(e, d), (e - e.rem_euclid(d), d), (e / 1000, d)]);
        }
        for (e, d) in cases {
            assert_eq!(floor_div(e, d), e.div_euclid(d), "{e} / {d}");
        }
    }

    #[test]
    fn carried_spans_are_centre_spans() {
        let (width, mut seed) = (64u32, 0x5ba5_u64);
        for _ in 0..4000 {
            let Some(t) = random_tri(&mut seed, true) else {
                continue;
            };
            let v = t.v;
            let edges = [(v[0], v[1]), (v[1], v[2]), (v[2], v[0])];
            let half = SUBPIXEL / 2;
            let reach = map3(edges, |(u, w)| {
                (w[0] - u[0]) * half - (w[1] - u[1]) * half - !owns_edge(u, w) as i64
            });
            let y0 = lcg(&mut seed) % 80 - 10;
            // (Carried over two calls of 20 rows.)
            let mut spans = Spans::new(edges, reach, y0, (0, width as i64 - 1));
            let mut rows = [(0, 0); 40];
            spans.rows(&mut rows[..20]);
            spans.rows(&mut rows[20..]);
            for (y, &(lo, hi)) in (y0..).zip(&rows) {
                let (a, b) = t.centre_span(y, width);
                assert_eq!(lo > hi, a > b, "{v:?} row {y}");
                if a <= b {
                    assert_eq!((lo, hi), (a, b), "{v:?} row {y}");
                }
            }
        }
    }

    #[test]
    fn exact_centre_spans_are_the_covered_pixels_of_the_conservative_spans() {
        let (width, mut seed) = (64u32, 0x5eed_u64);
        for _ in 0..4000 {
            // Vertices within a few pixels of the image, some on pixel centres, some far.
            let Some(t) = random_tri(&mut seed, false) else {
                continue;
            };
            let v = t.v;
            let ys = v.map(|p| p[1].div_euclid(SUBPIXEL));
            let (y_lo, y_hi) = (ys.iter().min().unwrap(), ys.iter().max().unwrap());
            for y in (*y_lo).max(0)..=(*y_hi).min(63) {
                let centre = |x: i64| [x * SUBPIXEL + SUBPIXEL / 2, y * SUBPIXEL + SUBPIXEL / 2];
                let (lo, hi) = t.centre_span(y, width);
                let (a, b) = t.span(y, width);
                for x in 0..width as i64 {
                    let exact = x >= lo && x <= hi;
                    assert_eq!(exact, t.covers(centre(x)), "{v:?} row {y} x {x}");
                    if exact {
                        assert!(x >= a && x <= b, "{v:?} row {y} x {x}: outside span");
                    }
                }
            }
        }
    }
}
