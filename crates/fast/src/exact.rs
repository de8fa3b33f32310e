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
//! 5. Tables pack into 16-bit halves (`LaneTable::new`).
//! 6. Where [`normalized_bound`] shows that no normalized component can leave the vector range,
//!    the lanes skip the normalization's saturation (it cannot act); elsewhere they saturate.
//!
//! 7. Past the paper, the light factor `f` (`proof_shading::light_factor`), where
//!    [`Layout::new`] finds that it fits ([`Factor`] rules, checked once per profile; a light
//!    with a spot or attenuation outside them goes to the golden model in `Lights::new`):
//!    - the spot's `L·D` (`L` normalized, each component at most [`normalized_bound`] `B`;
//!      `D` any loaded vector) sums three products of at most `B·2^(vi+fv)`: `3·B·2^(vi+fv)`
//!      must be at most `i32::MAX` (about `3·2^28` for the `paper` profile);
//!    - the distance `|v| = (m·T + half) >> (2ft − ceil(e/2))` with the mantissa `m < 2^(ft+1)`
//!      and `T` the largest 1/sqrt entry is computed in unsigned lanes: `(2^(ft+1) − 1)·T +
//!      2^(2ft−1) < 2^32` (`ft <= 15`);
//!    - the attenuation's products `k·d` (each `k`, and `k_q·d`, at most `2^(ai+af) − 1`, `d`
//!      at most `2^(vi+fv) − 1`) plus their rounding half are unsigned lanes:
//!      `ai + af + vi + fv <= 32` (the `paper` profile: 31); the sum `q` of three terms in
//!      `[0, 2^(ai+af))` fits too, and `q < 2^24` (the profile's rule) lets `lzcnt24` count
//!      its leading zeros;
//!    - the reciprocal table packs (rule 5), and its shift `ft − fd + e − af` is at most
//!      `ft − fd + ai − 1 <= 30`;
//!    - products of two dot-format values (`Dot::scale`: `f = spot·att`, `d·f`, `d^m·f`), each
//!      at most `2^(2fd)`, fit: `fd <= 15`.
//! 8. Past the paper, the local viewer's `E = normalize(eye − P)` is the normalization of a
//!    vector of the format (rules 1 and 6), and `H = normalize(L + E)` too; its dot products
//!    with the normalized `N` fit as rule 4's do.
//!
//! `Layout::new` checks 1-3, 6 and 7 once per profile, `Lights::new` rule 4 per loaded light;
//! outside them the caller uses the golden model.

use crate::lanes::{Lanes, Table16, Table64, MAX_LANES};
use crate::simd::{Isa, Kernel, Simd};
use proof_fixed::{Profile, Table, Units};
use proof_stream::{Highlight, LightData, ProcessorVersion, Spot};
use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

/// A table in lane form: per segment one 32-bit word, the slope in the high half and the
/// base, offset by -2^15 to a signed half, in the low half, padded to 64 entries: one register
/// lookup and one `vpmaddwd` (`(base - 2^15)·2^rbits + slope·r`) serve both.
#[derive(Debug, Clone)]
struct LaneTable {
    packed: Table64,
    rbits: i32,
}

impl LaneTable {
    /// One table, or the two parity tables of 1/sqrt side by side. `None` (rule 5) if the
    /// entries do not pack into 16-bit halves, `slope * r` could leave 32 bits, or the
    /// remainder's scale `2^rbits` is not a positive signed 16-bit value.
    fn new(tables: &[&Table]) -> Option<LaneTable> {
        let per = tables[0].base.len();
        if per * tables.len() > 64 {
            return None;
        }
        let rbits = (tables[0].frac_bits - tables[0].index_bits) as i32;
        if !(1..=14).contains(&rbits) {
            return None;
        }
        let mut packed = Table64([0; 64]);
        for (k, t) in tables.iter().enumerate() {
            for (j, (&b, &sl)) in t.base.iter().zip(&t.slope).enumerate() {
                if !(0..=0xffff).contains(&b)
                    || !(-0x8000..=0x7fff).contains(&sl)
                    || ((sl.unsigned_abs() as u64) << rbits) >= 1 << 30
                {
                    return None;
                }
                packed.0[k * per + j] = (sl << 16) | (b ^ 0x8000);
            }
        }
        Some(LaneTable { packed, rbits })
    }
}

/// The two 32-entry 1/sqrt tables for [`Lanes::lookup64_top`], read at the whole `ft`-bit
/// mantissa `m = j·2^rbits + r` of segment `j`: per segment the slope in the low half and
/// `base − slope·j`, offset by −2^15, in the high half, so that one `vpmaddwd` with `m` in the
/// low half and `2^rbits` in the high one gives `(base − 2^15)·2^rbits + slope·r`. `None`
/// unless each table has 32 segments, `m` is a positive signed half (`ft <= 15`) and the
/// entries pack.
#[derive(Debug, Clone)]
struct TopTable {
    packed: Table64,
    rbits: i32,
}

impl TopTable {
    fn new(lower: &Table, upper: &Table) -> Option<TopTable> {
        let rbits = lower.frac_bits as i32 - 5;
        if lower.base.len() != 32 || upper.base.len() != 32 || lower.frac_bits > 15 || rbits < 1 {
            return None;
        }
        let mut packed = Table64([0; 64]);
        for (k, t) in [lower, upper].iter().enumerate() {
            for (j, (&b, &sl)) in t.base.iter().zip(&t.slope).enumerate() {
                let hi = b as i64 - sl as i64 * j as i64 - 0x8000;
                if !(-0x8000..=0x7fff).contains(&hi) || !(-0x8000..=0x7fff).contains(&sl) {
                    return None;
                }
                packed.0[k * 32 + j] = ((hi as i32) << 16) | (sl & 0xffff);
            }
        }
        Some(TopTable { packed, rbits })
    }
}

/// A [`TopTable`] with its constants in lanes.
struct TopLookup<'a, V> {
    table: &'a Table64,
    rbits: V,
    /// `2^rbits` in the high half.
    scale: V,
    /// The rounding half plus the base's offset: `2^(rbits-1) + 2^15·2^rbits`.
    bias: V,
    /// `ft − fv + 15` and `2^(ft − fv + 14)`: the normalization's shift and its half at
    /// `floor(lz/2) = 0`.
    shift: V,
    half: V,
}

/// A [`LaneTable`] with its constants in lanes.
struct LaneLookup<'a, V> {
    table: &'a Table64,
    rbits: V,
    mask: V,
    /// `2^rbits` for the low half of the multiplier.
    scale: V,
    /// The rounding half plus the base's offset: `2^(rbits-1) + 2^15·2^rbits`.
    bias: V,
}

impl<'a, V: Lanes> LaneLookup<'a, V> {
    #[inline(always)]
    fn new(t: &'a LaneTable) -> Self {
        LaneLookup {
            table: &t.packed,
            rbits: V::splat(t.rbits),
            mask: V::splat((1 << t.rbits) - 1),
            scale: V::splat(1 << t.rbits),
            bias: V::splat((1 << (t.rbits - 1)) + (1 << (15 + t.rbits))),
        }
    }

    /// `Table::lookup`: `base[i] + round_half_up(slope[i] * r, rbits)` at index
    /// `i = hi + f >> rbits`, as `((base - 2^15)·2^rbits + slope·r + bias) >> rbits` (the
    /// base's multiple of `2^rbits` passes the shift exactly).
    #[inline(always)]
    fn lookup(&self, f: V, hi: V) -> V {
        let i = f.srl(self.rbits).add(hi);
        let r = f.and(self.mask);
        let e = i.lookup64(self.table);
        e.madd16(r.sll(V::splat(16)).or(self.scale))
            .add(self.bias)
            .sra(self.rbits)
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
    /// The 1/sqrt tables for the range reduction by `lookup64_top`, where they fit (odd `e`
    /// in the lower half).
    rsqrt_top: Option<TopTable>,
    /// The vector format is exactly 16 signed bits: its saturating adder and subtracter are
    /// `vpaddsw` / `vpsubsw` on packed pairs.
    vec16: bool,
    log: LaneTable,
    exp: LaneTable,
    /// Rule 4: the largest loaded component the simple version's dot products take.
    max_loaded: i32,
    /// Rule 6: a normalized component never leaves the vector range ([`normalized_bound`]).
    norm_fits: bool,
    /// The exponent unit per exponent `m` as a table over every dot product, made on first
    /// use (`None` where the results or the exponents do not fit it: [`PowTables`]).
    pow: Option<Arc<PowTables>>,
    /// Rule 7: the light factor's constants, `None` where it does not fit the lanes.
    factor: Option<Factor>,
}

/// Rule 7's constants: the attenuation unit's reciprocal table and widths. The spot's
/// `L·D` fits where [`Factor::spot`] says so.
#[derive(Debug, Clone)]
struct Factor {
    recip: LaneTable,
    /// `attenuation_frac_bits`.
    fa: i32,
    /// `2^(ai+af) − 1`, the attenuation format's largest value.
    att_max: i32,
    /// The spot's `L·D` fits 32 bits (first point of rule 7).
    spot: bool,
    /// `|v|` and the attenuation fit (second to fourth points of rule 7).
    attenuation: bool,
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
        if !u.rsqrt.even.base.len().is_power_of_two() {
            return None;
        }
        let norm_bound = normalized_bound(&u.rsqrt.even, &u.rsqrt.odd, f.vector_frac_bits, ft);
        let vec_bits = f.vector_int_bits + f.vector_frac_bits;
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
            rsqrt_top: TopTable::new(&u.rsqrt.odd, &u.rsqrt.even),
            vec16: f.vector_int_bits + f.vector_frac_bits == 15,
            log: LaneTable::new(&[&u.exponent.log])?,
            exp: LaneTable::new(&[&u.exponent.exp])?,
            // |n_c| <= 2^(vi+vf) (the format's most negative value): three products of
            // magnitude at most 2^(vi+vf)·a must sum to at most i32::MAX.
            max_loaded: (i32::MAX as i64 / (3i64 << (f.vector_int_bits + f.vector_frac_bits)))
                as i32,
            norm_fits: norm_bound < ((1i64 << vec_bits) - 1) as f64,
            pow: (f.dot_bits <= 15 && f.exponent_bits <= MAX_EXPONENT_BITS)
                .then(|| Arc::new(PowTables::new(1 << f.exponent_bits, (1 << f.dot_bits) + 1))),
            factor: Factor::new(profile, &u, norm_bound),
        })
    }

    /// Make an exponent's table once `objects` of its objects have come in vectors of that
    /// exponent alone (default: as many as the table has entries, where it starts to pay). For
    /// tests that shade the tables' path on short streams.
    #[doc(hidden)]
    pub fn with_exponent_tables_after(mut self, objects: u32) -> Layout {
        if let Some(t) = &self.pow {
            self.pow = Some(Arc::new(PowTables::new(t.cells.len(), objects)));
        }
        self
    }

    /// Rule 4: the largest component magnitude of a loaded `L` or `H` that the lanes shade
    /// with the simple version's unnormalized `N` (21845 for 16-bit vectors).
    pub fn max_loaded(&self) -> i32 {
        self.max_loaded
    }
}

impl Factor {
    /// Rule 7 for `profile`: `None` where a product of two dot-format values or the
    /// reciprocal table does not fit (no light factor in the lanes), else which of the spot
    /// and the attenuation fit.
    fn new(profile: &Profile, u: &Units, norm_bound: f64) -> Option<Factor> {
        let f = &profile.formats;
        let ft = profile.tables.frac_bits as i64;
        let vec_bits = f.vector_int_bits + f.vector_frac_bits;
        let att_bits = f.attenuation_int_bits + f.attenuation_frac_bits;
        if f.dot_bits > 15
            || ft - f.dot_bits as i64 + f.attenuation_int_bits as i64 - 1 > 30
            || att_bits > 24
        {
            return None;
        }
        // The largest 1/sqrt entry the interpolation reaches (`base + max(slope, 0)`).
        let t_max = [&u.rsqrt.even, &u.rsqrt.odd]
            .iter()
            .flat_map(|t| {
                t.base
                    .iter()
                    .zip(&t.slope)
                    .map(|(&b, &s)| b as i64 + Ord::max(s, 0) as i64)
            })
            .max()
            .unwrap_or(0);
        let length_fits =
            ft <= 15 && ((1i64 << (ft + 1)) - 1) * t_max + (1i64 << (2 * ft - 1)) < 1i64 << 32;
        // A normalized component is at most the bound, or the format's largest value.
        let l_max = norm_bound.min((1i64 << vec_bits) as f64);
        Some(Factor {
            recip: LaneTable::new(&[&u.attenuation.reciprocal])?,
            fa: f.attenuation_frac_bits as i32,
            att_max: ((1i64 << att_bits) - 1) as i32,
            spot: 3.0 * l_max * (1i64 << vec_bits) as f64 <= i32::MAX as f64,
            attenuation: length_fits && att_bits + vec_bits <= 32,
        })
    }
}

/// Rule 6: a bound on `|N_c·T| >> shift`, plus one for the rounding, over every vector the
/// 1/sqrt unit normalizes. With `v·v = 2^e (1+f)` and `e = 2k + p`, each `|v_c|` is at most
/// `2^k sqrt(2^p (1+f))` and the shift is `ft - fv + k`, so a component is at most
/// `sqrt(2^p (1+f))·T·2^(fv-ft)` plus one; per segment of the parity's table, `f` is below the
/// segment's end and `T` at most `base + max(slope, 0)` (the interpolation stays between the
/// chord's ends). Where the bound is inside the vector format, the saturation of
/// `Vector::saturating` never acts on a normalized vector and the lanes leave it out.
fn normalized_bound(even: &Table, odd: &Table, fv: u32, ft: u32) -> f64 {
    let mut bound = 0f64;
    for (p, t) in [(0, even), (1, odd)] {
        let n = t.base.len() as f64;
        for (i, (&b, &sl)) in t.base.iter().zip(&t.slope).enumerate() {
            let f_end = (i as f64 + 1.0) / n;
            let t_max = (b + Ord::max(sl, 0)) as f64;
            let v = ((1u32 << p) as f64 * (1.0 + f_end)).sqrt() * t_max;
            bound = bound.max(v * 2f64.powi(fv as i32 - ft as i32) + 1.0);
        }
    }
    // (f64 rounding of the bound: one more unit of margin.)
    bound + 1.0
}

/// The exponent unit's tables exist for exponents of at most this many bits (the `paper`
/// profile's are 10: 1,024 cells, each empty until its exponent is met).
const MAX_EXPONENT_BITS: u32 = 12;

/// At most this many exponent tables per [`Layout`] (each at most 64 KiB; most at `m = 32`,
/// 20 KiB): past it, the objects of further exponents compute their powers.
const MAX_POW_TABLES: usize = 64;

/// `ExponentUnit::pow(d, m)` of one exponent `m` for every dot product `d` in `[0, 2^fd]`:
/// the unit is a function of `d` and `m` alone, and a material's exponent is shared by all
/// its objects, so one table lookup (a gather) replaces the unit's two interpolated table
/// lookups and the dozen steps around them. The leading zeros of the powers are left out:
/// entry `j` is the power of `d = zeros + j`, and every `d` below `zeros` reads entry 0,
/// which is 0.
#[derive(Debug)]
struct PowTable {
    zeros: i32,
    table: Table16,
}

/// The [`PowTable`]s of a layout, one cell per exponent, each made once by the kernel of the
/// level that meets it (every level computes the same powers). A table costs about as much
/// to make as the exponent unit's work for as many objects as it has entries, so an exponent
/// gets one only once that many of its objects have come in whole vectors (`after`): a short
/// stream, or one whose exponents change from object to object, computes its powers.
#[derive(Debug)]
struct PowTables {
    cells: Box<[OnceLock<PowTable>]>,
    /// Per exponent, the objects met in vectors of that exponent alone, until its table exists.
    seen: Box<[AtomicU32]>,
    after: u32,
    made: AtomicUsize,
}

impl PowTables {
    fn new(exponents: usize, after: u32) -> PowTables {
        PowTables {
            cells: (0..exponents).map(|_| OnceLock::new()).collect(),
            seen: (0..exponents).map(|_| AtomicU32::new(0)).collect(),
            after,
            made: AtomicUsize::new(0),
        }
    }

    /// The table of exponent `m` for `objects` objects that share it (a vector of one
    /// material's, or a block's objects under one spot light's exponent `s`): made now if
    /// `after` such objects have come (or `now`); `None` before, for an exponent out of
    /// range, or once [`MAX_POW_TABLES`] are made.
    #[inline(always)]
    fn get<V: Lanes>(&self, ln: &Lane<V>, m: i32, objects: u32, now: bool) -> Option<&PowTable> {
        let i = usize::try_from(m).ok()?;
        let cell = self.cells.get(i)?;
        if let Some(t) = cell.get() {
            return Some(t);
        }
        if self.made.load(Ordering::Relaxed) >= MAX_POW_TABLES {
            return None;
        }
        let seen = self.seen[i].fetch_add(objects, Ordering::Relaxed);
        if !now && seen.saturating_add(objects) < self.after {
            return None;
        }
        // (Two threads meeting the threshold at once may both make it; one table is kept.)
        self.made.fetch_add(1, Ordering::Relaxed);
        let _ = cell.set(ln.pow_table(m));
        cell.get()
    }
}

/// A [`Layout`] in the lanes of one level: every constant splat once per kernel call, so that
/// the loops load them (or keep them) instead of rebuilding them from the profile's widths.
struct Lane<'a, V> {
    fd: V,
    ft: V,
    one: V,
    zero: V,
    c16: V,
    c31: V,
    lo16: V,
    vec_lo: V,
    vec_hi: V,
    one_d: V,
    one_b: V,
    dot_half: V,
    dot_shift: V,
    term_half: V,
    term_shift: V,
    /// `32 - ft`: the shift that leaves the `ft`-bit mantissa below a leading one.
    mant_shift: V,
    /// `ft - fv`: the 1/sqrt unit's shift for an even `e = 0`.
    norm_shift: V,
    /// `ft - fd`, `fd + 1`, `2^ft - 1`: the exponent unit's.
    exp_shift: V,
    exp_limit: V,
    frac_mask: V,
    /// log2 of the offset of the odd-exponent 1/sqrt table (a power of two).
    rsqrt_odd: V,
    /// Dot products are below 2^24 (`Lanes::lzcnt24` serves them).
    small_dot: bool,
    rsqrt: LaneLookup<'a, V>,
    rsqrt_top: Option<TopLookup<'a, V>>,
    log: LaneLookup<'a, V>,
    exp: LaneLookup<'a, V>,
    vec16: bool,
    pow_tables: Option<&'a PowTables>,
    /// `2^fd`, the largest dot product, as a number.
    max_dot: i32,
    /// Rule 6 holds: normalized components need no saturation.
    norm_fits: bool,
    /// `2^(fd-1)`: the rounding half of `Dot::scale`.
    fd_half: V,
    /// `fv` and `2^(fv-1)`: the attenuation's products `k·d` back onto its format.
    fv: V,
    fv_half: V,
    /// `2^ft` and `2ft`: `RsqrtUnit::length`'s mantissa `1.f` and shift.
    one_t: V,
    len_shift: V,
    /// Rule 7's lanes, where the light factor fits.
    factor: Option<FactorLanes<'a, V>>,
}

/// [`Factor`] in lanes.
struct FactorLanes<'a, V> {
    recip: LaneLookup<'a, V>,
    /// `2^af` (1.0 of the attenuation format) and its largest value.
    one_a: V,
    att_max: V,
    /// `ft − fd − af`: the reciprocal's shift less the exponent `e` of `q`.
    recip_shift: V,
}

impl<'a, V: Lanes> Lane<'a, V> {
    #[inline(always)]
    fn new(lay: &'a Layout) -> Self {
        Lane {
            fd: V::splat(lay.fd),
            ft: V::splat(lay.ft),
            one: V::splat(1),
            zero: V::splat(0),
            c16: V::splat(16),
            c31: V::splat(31),
            lo16: V::splat(0xffff),
            vec_lo: V::splat(lay.vec_lo),
            vec_hi: V::splat(lay.vec_hi),
            one_d: V::splat(lay.one_d),
            one_b: V::splat(lay.one_b),
            dot_half: V::splat(1 << (lay.dot_shift - 1)),
            dot_shift: V::splat(lay.dot_shift),
            term_half: V::splat(1 << (lay.term_shift - 1)),
            term_shift: V::splat(lay.term_shift),
            mant_shift: V::splat(32 - lay.ft),
            norm_shift: V::splat(lay.ft - lay.fv),
            exp_shift: V::splat(lay.ft - lay.fd),
            exp_limit: V::splat(lay.fd + 1),
            frac_mask: V::splat((1 << lay.ft) - 1),
            rsqrt_odd: V::splat(lay.rsqrt_odd_offset.trailing_zeros() as i32),
            small_dot: lay.fd < 24,
            rsqrt: LaneLookup::new(&lay.rsqrt),
            rsqrt_top: match &lay.rsqrt_top {
                Some(t) => Some(TopLookup {
                    table: &t.packed,
                    rbits: V::splat(t.rbits),
                    scale: V::splat(1 << (t.rbits + 16)),
                    bias: V::splat((1 << (t.rbits - 1)) + (1 << (15 + t.rbits))),
                    shift: V::splat(lay.ft - lay.fv + 15),
                    half: V::splat(1 << (lay.ft - lay.fv + 14)),
                }),
                None => None,
            },
            log: LaneLookup::new(&lay.log),
            exp: LaneLookup::new(&lay.exp),
            vec16: lay.vec16,
            pow_tables: lay.pow.as_deref(),
            max_dot: lay.one_d,
            norm_fits: lay.norm_fits,
            fd_half: V::splat(1 << (lay.fd - 1)),
            fv: V::splat(lay.fv),
            fv_half: V::splat(1 << (lay.fv - 1)),
            one_t: V::splat(1 << lay.ft),
            len_shift: V::splat(2 * lay.ft),
            // (`match`, not `Option::map`: no closures in the kernel.)
            factor: match &lay.factor {
                Some(f) => Some(FactorLanes {
                    recip: LaneLookup::new(&f.recip),
                    one_a: V::splat(1 << f.fa),
                    att_max: V::splat(f.att_max),
                    recip_shift: V::splat(lay.ft - lay.fd - f.fa),
                }),
                None => None,
            },
        }
    }

    /// The [`PowTable`] of exponent `m`, computed by [`Lane::pow`] a vector of dot products
    /// at a time (inlined, as every step of the kernel, so that it is compiled with the
    /// level's target features).
    #[inline(always)]
    fn pow_table(&self, m: i32) -> PowTable {
        let n = self.max_dot as usize + 1;
        let mut powers = vec![0i32; n.next_multiple_of(V::N)];
        let mv = V::splat(m);
        let mut d = 0;
        while d < n {
            self.pow(self.dots_from(d), mv).store(&mut powers, d);
            d += V::N;
        }
        let zeros = powers[..n].iter().take_while(|&&p| p == 0).count() - 1;
        let entries: Vec<u16> = powers[zeros..n].iter().map(|&p| p as u16).collect();
        PowTable {
            zeros: zeros as i32,
            table: Table16::new(&entries),
        }
    }

    /// The dot products `d..d + V::N` as lanes, those past `2^fd` held at `2^fd`: the
    /// exponent tables' domain, a vector at a time.
    #[inline(always)]
    fn dots_from(&self, d: usize) -> V {
        let mut ds = [0i32; MAX_LANES];
        for (j, x) in ds.iter_mut().take(V::N).enumerate() {
            *x = Ord::min((d + j) as i32, self.max_dot);
        }
        V::load(&ds, 0)
    }

    /// [`Lane::pow`] by the exponent's table.
    #[inline(always)]
    fn pow_by(&self, d: V, t: &PowTable) -> V {
        d.sub(V::splat(t.zeros)).gather16(&t.table)
    }

    /// `v·v`'s leading one `e` and the `ft`-bit mantissa below it (`round::msb`,
    /// `round::mantissa`); `s` is non-negative as an unsigned 32-bit value. The mantissa is
    /// `s` shifted past its leading one: by `lz + 1`, 33 for a zero `s` (which gives 0).
    #[inline(always)]
    fn leading(&self, s: V) -> (V, V) {
        self.leading_of(s, s.lzcnt())
    }

    /// [`Lane::leading`] of a dot product (at most `2^fd`).
    #[inline(always)]
    fn leading_dot(&self, d: V) -> (V, V) {
        let lz = if self.small_dot {
            d.lzcnt24()
        } else {
            d.lzcnt()
        };
        self.leading_of(d, lz)
    }

    #[inline(always)]
    fn leading_of(&self, s: V, lz: V) -> (V, V) {
        let e = self.c31.sub(lz);
        let mant = s.sll(lz.add(self.one)).srl(self.mant_shift);
        (e, mant)
    }

    /// `Vector::saturating` of a raw sum.
    #[inline(always)]
    fn clamp_vec(&self, x: V) -> V {
        x.max(self.vec_lo).min(self.vec_hi)
    }

    /// `RsqrtUnit::normalize`.
    #[inline(always)]
    fn normalize(&self, v: [V; 3]) -> [V; 3] {
        let s = v[0].mul(v[0]).add(v[1].mul(v[1])).add(v[2].mul(v[2]));
        self.normalize_sq(v, s)
    }

    /// `RsqrtUnit::normalize` of a vector packed by [`pack_lanes`] (its `v·v` by two
    /// `vpmaddwd`, the same wrapping sum), returning the components as lanes.
    #[inline(always)]
    fn normalize_packed(&self, p: [V; 2]) -> [V; 3] {
        let s = p[0].madd16(p[0]).add(p[1].madd16(p[1]));
        self.normalize_sq(self.unpack(p), s)
    }

    /// [`Lane::normalize`] of `v` whose `v·v` (as the golden model's wrapping i32 sum) is `s`.
    #[inline(always)]
    fn normalize_sq(&self, v: [V; 3], s: V) -> [V; 3] {
        if let Some(top) = &self.rsqrt_top {
            // `x`: the mantissa at the top (the leading one shifted out). `e = 31 − lz` is
            // even where `lz` is odd, which picks the even table in the upper half.
            let lz = s.lzcnt();
            let x = s.add(s).sll(lz);
            let t = x
                .lookup64_top(lz.sll(self.c31), top.table)
                .madd16(x.srl(self.mant_shift).or(top.scale))
                .add(top.bias)
                .sra(top.rbits);
            // shift = ft − fv + floor(e/2) = ft − fv + 15 − floor(lz/2). The zero vector (the
            // only `s = 0`: `v·v < 2^32`) needs no select: its products are 0, and at
            // `lz = 32` the half is below the shift (`2^(ft−fv−2) >> (ft−fv−1)` is 0).
            let h = lz.srl(self.one);
            return self.normalize_by(v, top.shift.sub(h), top.half.srl(h), t);
        }
        let (e, mant) = self.leading(s);
        let t = self.rsqrt_of(e, mant);
        let (shift, half) = self.norm_shift_of(e);
        self.zero_where(s, self.normalize_by(v, shift, half, t))
    }

    /// The normalization's shift `ft − fv + floor(e/2)` (at least 0: `Layout::new` has
    /// `ft >= fv`) and its rounding half.
    #[inline(always)]
    fn norm_shift_of(&self, e: V) -> (V, V) {
        let shift = self.norm_shift.add(e.sra(self.one));
        (shift, self.one.sll(shift).srl(self.one))
    }

    /// `RsqrtUnit::rsqrt`'s mantissa `T` of `s = 2^e (1 + mant/2^ft)`.
    #[inline(always)]
    fn rsqrt_of(&self, e: V, mant: V) -> V {
        // The odd-exponent table sits 2^rsqrt_odd entries after the even one.
        let parity = e.and(self.one).sll(self.rsqrt_odd);
        self.rsqrt.lookup(mant, parity)
    }

    /// The normalization of `v` by the 1/sqrt mantissa `t`, shifted back by `shift` and
    /// rounded half up (`half`).
    #[inline(always)]
    fn normalize_by(&self, v: [V; 3], shift: V, half: V, t: V) -> [V; 3] {
        // No closures or `array::map` in the kernel: LLVM does not inline them into the
        // target-feature function, and the intrinsics inside them then become calls.
        let mut u = [
            v[0].mul(t).add(half).sra(shift),
            v[1].mul(t).add(half).sra(shift),
            v[2].mul(t).add(half).sra(shift),
        ];
        if !self.norm_fits {
            u = [
                self.clamp_vec(u[0]),
                self.clamp_vec(u[1]),
                self.clamp_vec(u[2]),
            ];
        }
        u
    }

    /// `u` with 0 where `s = v·v` is (the zero vector stays zero).
    #[inline(always)]
    fn zero_where(&self, s: V, u: [V; 3]) -> [V; 3] {
        let zero = s.eq(self.zero);
        if !V::any(zero) {
            return u; // no zero vector among the lanes (nearly always)
        }
        [
            V::select(zero, self.zero, u[0]),
            V::select(zero, self.zero, u[1]),
            V::select(zero, self.zero, u[2]),
        ]
    }

    /// `RsqrtUnit::normalize` of `v` and `RsqrtUnit::length` of its `v·v`, from one leading
    /// one and one 1/sqrt lookup (the golden model's two calls read the same entry): the
    /// length is `(m·T + half) >> (2ft − ceil(e/2))` with `m = 2^ft + mantissa`, in unsigned
    /// lanes (rule 7), saturated at the vector format's largest value; 0 for `v = 0`.
    #[inline(always)]
    fn normalize_length(&self, v: [V; 3]) -> ([V; 3], V) {
        let s = v[0].mul(v[0]).add(v[1].mul(v[1])).add(v[2].mul(v[2]));
        let (e, mant) = self.leading(s);
        let t = self.rsqrt_of(e, mant);
        let (shift, half) = self.norm_shift_of(e);
        let l = self.zero_where(s, self.normalize_by(v, shift, half, t));
        let shift = self.len_shift.sub(e.add(self.one).sra(self.one));
        let half = self.one.sll(shift).srl(self.one);
        let d = mant
            .or(self.one_t)
            .mul(t)
            .add(half)
            .srl(shift)
            .min_u(self.vec_hi);
        (l, V::select(s.eq(self.zero), self.zero, d))
    }

    /// Component-wise `a + b` and `a − b`, saturating (`Vector::sat_add`, `sat_sub`).
    #[inline(always)]
    fn add3(&self, a: &[V; 3], b: &[V; 3]) -> [V; 3] {
        [
            self.clamp_vec(a[0].add(b[0])),
            self.clamp_vec(a[1].add(b[1])),
            self.clamp_vec(a[2].add(b[2])),
        ]
    }

    #[inline(always)]
    fn sub3(&self, a: &[V; 3], b: &[V; 3]) -> [V; 3] {
        [
            self.clamp_vec(a[0].sub(b[0])),
            self.clamp_vec(a[1].sub(b[1])),
            self.clamp_vec(a[2].sub(b[2])),
        ]
    }

    /// `Dot::scale`: `a·b` of two dot-format values, rounded half up (rule 7: `fd <= 15`).
    #[inline(always)]
    fn scale(&self, a: V, b: V) -> V {
        a.mul(b).add(self.fd_half).sra(self.fd)
    }

    /// `AttenuationUnit::attenuation(k, d)` of a distance `d` in `[0, 2^(vi+fv))`: the
    /// denominator's products and sums in unsigned lanes (rule 7), each cut at the format's
    /// largest value, then `1/q` by the reciprocal table, 1.0 for `q <= 1.0`.
    #[inline(always)]
    fn attenuation(&self, fl: &FactorLanes<'a, V>, k: &[V; 3], d: V) -> V {
        let linear = k[1].mul(d).add(self.fv_half).srl(self.fv).min_u(fl.att_max);
        let kqd = k[2].mul(d).add(self.fv_half).srl(self.fv).min_u(fl.att_max);
        let quadratic = kqd.mul(d).add(self.fv_half).srl(self.fv).min_u(fl.att_max);
        let q = k[0].add(linear).add(quadratic).min_u(fl.att_max);
        // q = 2^(e - af) (1 + f): 1/q = R·2^-ft·2^-(e - af), onto the dot format.
        let (e, mant) = self.leading_of(q, q.lzcnt24());
        let r = fl.recip.lookup(mant, self.zero);
        let shift = fl.recip_shift.add(e);
        let half = self.one.sll(shift).srl(self.one);
        let a = r.add(half).sra(shift).min(self.one_d);
        V::select(q.gt(fl.one_a), a, self.one_d)
    }

    /// `proof_shading::light_factor` of `L` and the distance `d = |P_p − P|`.
    #[inline(always)]
    fn light_factor(
        &self,
        fl: &FactorLanes<'a, V>,
        lf: &LaneLightFactor<'a, V>,
        l: &[V; 3],
        d: V,
    ) -> V {
        let cone = match &lf.spot {
            Some(sp) => {
                // −L·D clamped and rounded (rule 7: the sum fits), 0 below cos c, else (−L·D)^s.
                let ld = l[0]
                    .mul(sp.d[0])
                    .add(l[1].mul(sp.d[1]))
                    .add(l[2].mul(sp.d[2]));
                let c = self.round_dot(self.zero.sub(ld));
                let x = match sp.table {
                    Some(t) => self.pow_by(c, t),
                    None => self.pow(c, sp.s),
                };
                Some(V::select(sp.cutoff.gt(c), self.zero, x))
            }
            None => None,
        };
        let att = match &lf.attenuation {
            Some(k) => Some(self.attenuation(fl, k, d)),
            None => None,
        };
        match (cone, att) {
            (Some(c), Some(a)) => self.scale(c, a),
            (Some(x), None) | (None, Some(x)) => x,
            (None, None) => self.one_d,
        }
    }

    /// `Vector::dot` then `Dot::clamp_round`.
    #[inline(always)]
    fn dot(&self, n: &[V; 3], a: &[V; 3]) -> V {
        self.round_dot(n[0].mul(a[0]).add(n[1].mul(a[1])).add(n[2].mul(a[2])))
    }

    /// [`Lane::dot`] of vectors packed by [`pack_lanes`]: two `vpmaddwd`, the same wrapping
    /// sum `(n0·a0 + n1·a1) + n2·a2` of exact 32-bit products.
    #[inline(always)]
    fn dot_packed(&self, n: &[V; 2], a: &[V; 2]) -> V {
        self.round_dot(n[0].madd16(a[0]).add(n[1].madd16(a[1])))
    }

    /// `Dot::clamp_round` of an exact dot product.
    #[inline(always)]
    fn round_dot(&self, x: V) -> V {
        // `x <= 0` gives 0: then `x + half < 2^shift`, so the shifted sum is 0 or negative.
        x.add(self.dot_half)
            .sra(self.dot_shift)
            .min(self.one_d)
            .max(self.zero)
    }

    /// `ExponentUnit::pow` of a dot product `d` in `[0, 2^fd]`.
    #[inline(always)]
    fn pow(&self, d: V, m: V) -> V {
        let (e, mant) = self.leading_dot(d);
        let l = self.log.lookup(mant, self.zero);
        let lambda = self.fd.sub(e).sll(self.ft).sub(l).max(self.zero);
        let y = m.mul(lambda);
        let n = y.sra(self.ft);
        let g = y.and(self.frac_mask);
        let x = self.exp.lookup(g, self.zero);
        let shift = n.add(self.exp_shift).min(self.c31);
        let half = self.one.sll(shift).srl(self.one);
        let r = x.add(half).sra(shift).min(self.one_d);
        let r = V::select(n.gt(self.exp_limit), self.zero, r);
        // (`d >= 1.0` is `d == 1.0`: a dot product is at most 1.0.)
        let r = V::select(
            m.eq(self.zero),
            self.one_d,
            V::select(d.eq(self.one_d), self.one_d, r),
        );
        V::select(d.eq(self.zero), self.zero, r)
    }

    /// `Intensity::term` for one channel: `ki` is `k·I`, `dx` the dot product or its power.
    #[inline(always)]
    fn term(&self, ki: V, dx: V) -> V {
        ki.mul(dx).add(self.term_half).srl(self.term_shift)
    }

    /// A vector's components (each within 16 signed bits: rule 1) as two lanes of 16-bit
    /// pairs: `(c0, c1)` and `(c2, 0)`.
    #[inline(always)]
    fn pack(&self, v: &[V; 3]) -> [V; 2] {
        [
            v[0].and(self.lo16).add(v[1].sll(self.c16)),
            v[2].and(self.lo16),
        ]
    }

    /// The components of a vector packed by [`Lane::pack`], sign-extended.
    #[inline(always)]
    fn unpack(&self, p: [V; 2]) -> [V; 3] {
        [
            p[0].sll(self.c16).sra(self.c16),
            p[0].sra(self.c16),
            p[1].sll(self.c16).sra(self.c16),
        ]
    }

    /// A light pair's two processors on objects `k..k + V::N` of the block (those of `lit`):
    /// the diffuse term `k_d·I·d`, then the specular term `k_s·I·d_s^m`, each
    /// `Intensity::sat_add`ed. Every term is non-negative (interpretation 3), so saturating
    /// once after the pair equals saturating after each processor; the sum of the pair's two
    /// terms and `I_in` (each at most 2^intensity_bits <= 2^29) fits the unsigned lanes.
    /// Past the paper, a light factor `f` (the diffuse processor's, handed on) scales the
    /// power: `Dot::scale(d_s^m, f)`; the caller has scaled `d` already.
    #[inline(always)]
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)] // three channels of five arrays
    fn pair(
        &self,
        inp: &Inputs,
        b: &mut Scratch,
        k: usize,
        intensity: &[V; 3],
        lit: V::M,
        d: V,
        d_s: V,
        factor: Option<V>,
    ) {
        let dm = match inp.pow[k / V::N] {
            Some(t) => self.pow_by(d_s, t),
            None => self.pow(d_s, V::load(inp.m, k)),
        };
        let dm = match factor {
            Some(f) => self.scale(dm, f),
            None => dm,
        };
        let all = V::all(lit);
        for c in 0..3 {
            let acc = V::load(&b.acc[c], k);
            let kd = V::load(inp.kd[c], k);
            let ks = V::load(inp.ks[c], k);
            let after = acc
                .add(self.term(kd.madd16(intensity[c]), d))
                .add(self.term(ks.madd16(intensity[c]), dm))
                .min_u(self.one_b);
            let acc = if all {
                after
            } else {
                V::select(lit, after, acc)
            };
            acc.store(&mut b.acc[c], k);
        }
    }

    /// [`Lane::pair`] over the block's vectors with a lit object (bit `bit` of `word`), from
    /// the dot products `N·L` and `N·H` in `b.d`: the second pass over the block of a
    /// positional light, whose first pass normalized and made the dot products. One loop
    /// body with both normalizations, the power and the terms is longer than the window of
    /// the out-of-order core (about 200 vector instructions on AVX2), which then runs the
    /// vectors' dependency chains one after the other; two short bodies let it overlap them.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn pairs_from_dots(
        &self,
        inp: &Inputs,
        b: &mut Scratch,
        len: usize,
        word: &[i32],
        bit: u32,
        intensity: &[V; 3],
    ) {
        let mut k = 0;
        while k + V::N <= len {
            let lit = V::load(word, k).bit(bit);
            if V::any(lit) {
                let (d, d_s) = (V::load(&b.d[0], k), V::load(&b.d[1], k));
                self.pair(inp, b, k, intensity, lit, d, d_s, None);
            }
            k += V::N;
        }
    }
}

/// A vector's components as two 16-bit pairs (`Lane::pack` of one lane).
fn pack_lanes(v: &[i32; 3]) -> [i32; 2] {
    [(v[0] & 0xffff) + (v[1] << 16), v[2] & 0xffff]
}

/// One loaded light pair in lane form.
#[derive(Debug, Clone, Copy)]
enum PairLight {
    Directional {
        /// `L` and `H` packed for `Layout::dot_packed`.
        l: [i32; 2],
        h: [i32; 2],
        /// `L` as loaded, for a local viewer's `H = normalize(L + E)`.
        raw: [i32; 3],
    },
    Positional {
        p: [i32; 3],
        e: [i32; 3],
        /// `P_p` and `E` packed for the 16-bit adders.
        pp: [i32; 2],
        ep: [i32; 2],
        half: bool,
        /// Past the paper: the spot cone and the attenuation, if the light has either.
        factor: Option<LightFactor>,
    },
}

/// A positional light's spot cone and attenuation (raw values).
#[derive(Debug, Clone, Copy)]
struct LightFactor {
    spot: Option<Spot>,
    attenuation: Option<[i32; 3]>,
}

/// A spot cone in lanes: `D`, `s`, `cos c`, and `s`'s exponent table where it has one.
struct LaneSpot<'a, V> {
    d: [V; 3],
    s: V,
    cutoff: V,
    table: Option<&'a PowTable>,
}

/// A [`LightFactor`] in lanes.
struct LaneLightFactor<'a, V> {
    spot: Option<LaneSpot<'a, V>>,
    attenuation: Option<[V; 3]>,
}

impl<'a, V: Lanes> LaneLightFactor<'a, V> {
    /// The lanes of `f` for a block of `objects` objects (which count towards the spot
    /// exponent's table, as a material's objects count towards theirs).
    #[inline(always)]
    fn new(ln: &Lane<'a, V>, f: &LightFactor, objects: usize) -> Self {
        LaneLightFactor {
            spot: match f.spot {
                Some(sp) => Some(LaneSpot {
                    d: V::splat3(sp.direction.raw()),
                    s: V::splat(sp.exponent as i32),
                    cutoff: V::splat(sp.cutoff.0 as i32),
                    table: match ln.pow_tables {
                        Some(t) => t.get(ln, sp.exponent as i32, objects as u32, false),
                        None => None,
                    },
                }),
                None => None,
            },
            attenuation: f.attenuation.map(V::splat3),
        }
    }
}

/// The lights of a batch: processor 0's `I_a` and each loaded pair.
#[derive(Debug, Clone)]
pub struct Lights {
    ambient: Option<[i32; 3]>,
    /// Past the paper: the local viewer's eye point (processor 0 of the normalizing version).
    viewer: Option<[i32; 3]>,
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
            viewer: None,
            pairs: Vec::new(),
            normalizing,
        };
        let short = |v: [i32; 3]| normalizing || v.iter().all(|c| c.abs() <= lay.max_loaded);
        for (slot, l) in slots.iter().enumerate() {
            let Some(l) = l else { continue };
            let i = l.intensity().map(|x| x.0 as i32);
            match *l {
                LightData::Ambient { viewer, .. } => {
                    lights.ambient = Some(i);
                    // The golden model's processor 0 makes E only in the normalizing version.
                    if normalizing {
                        lights.viewer = viewer.map(|v| v.raw());
                    }
                }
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
                            l: pack_lanes(&l),
                            h: pack_lanes(&h),
                            raw: l,
                        },
                    ));
                }
                LightData::Positional {
                    position,
                    eye,
                    highlight,
                    spot,
                    attenuation,
                    ..
                } => {
                    let half = highlight == Highlight::Half;
                    // Rule 7: a light factor outside the lanes goes to the golden model.
                    let factor = match (&lay.factor, spot.is_some() || attenuation.is_some()) {
                        (_, false) => None,
                        (Some(f), true)
                            if (spot.is_none() || f.spot)
                                && (attenuation.is_none() || f.attenuation) =>
                        {
                            Some(LightFactor {
                                spot,
                                attenuation: attenuation.map(|k| k.map(|c| c.0 as i32)),
                            })
                        }
                        (_, true) => return None,
                    };
                    lights.pairs.push((
                        slot as u32 - 1,
                        i,
                        PairLight::Positional {
                            p: position.raw(),
                            e: eye.raw(),
                            pp: pack_lanes(&position.raw()),
                            ep: pack_lanes(&eye.raw()),
                            half,
                            factor,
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

/// Objects per block: the kernel runs light by light over a block's vectors, so that the
/// vectors' long dependency chains (normalizations, the exponent unit's two lookups) are
/// independent work for the out-of-order core and a light's constants stay loaded. 128
/// objects keep a block's inputs and scratch (about 110 bytes an object) in L1.
const BLOCK: usize = 128;

/// A block's values that live from processor 0 to the end of the pipeline.
struct Scratch {
    /// `N` after processor 0, as lanes and packed for `Layout::dot_packed`.
    n: [[i32; BLOCK]; 3],
    n_packed: [[i32; BLOCK]; 2],
    /// `P` packed for the 16-bit adders.
    p_packed: [[i32; BLOCK]; 2],
    /// `I_in` of the next processor, per channel.
    acc: [[i32; BLOCK]; 3],
    /// Past the paper: a local viewer's `E = normalize(eye − P)` from processor 0.
    e: [[i32; BLOCK]; 3],
    /// A light pair's dot products `N·L` and `N·H`, between its two passes.
    d: [[i32; BLOCK]; 2],
}

impl Scratch {
    fn new() -> Scratch {
        Scratch {
            n: [[0; BLOCK]; 3],
            n_packed: [[0; BLOCK]; 2],
            p_packed: [[0; BLOCK]; 2],
            acc: [[0; BLOCK]; 3],
            e: [[0; BLOCK]; 3],
            d: [[0; BLOCK]; 2],
        }
    }
}

/// A block's columns of the surfaces, each exactly the block's length (so that the loops'
/// loads need no bounds checks of their own).
struct Inputs<'a> {
    kd: [&'a [i32]; 3],
    ks: [&'a [i32]; 3],
    m: &'a [i32],
    /// Per vector of the block, the exponent table its objects share, if any.
    pow: [Option<&'a PowTable>; BLOCK],
}

#[inline(always)]
fn load3<V: Lanes>(a: &[[i32; BLOCK]; 3], k: usize) -> [V; 3] {
    [V::load(&a[0], k), V::load(&a[1], k), V::load(&a[2], k)]
}

#[inline(always)]
fn load2<V: Lanes>(a: &[[i32; BLOCK]; 2], k: usize) -> [V; 2] {
    [V::load(&a[0], k), V::load(&a[1], k)]
}

/// Shade objects `i..i + len` of `s` (`len` a multiple of `V::N`, at most [`BLOCK`]) into
/// `out[i - base..]`: the pipeline of equation (5), processor by processor over the block.
#[inline(always)]
#[allow(clippy::too_many_arguments, clippy::needless_range_loop)] // channels of several arrays
fn shade_block<'a, V: Lanes>(
    ln: &Lane<'a, V>,
    lights: &Lights,
    s: &'a Surfaces,
    i: usize,
    len: usize,
    out: &mut [[i32; 3]],
    base: usize,
    b: &mut Scratch,
) {
    let block = |col: &'a [i32]| &col[i..i + len];
    let mut inp = Inputs {
        kd: [block(&s.kd[0]), block(&s.kd[1]), block(&s.kd[2])],
        ks: [block(&s.ks[0]), block(&s.ks[1]), block(&s.ks[2])],
        m: block(&s.m),
        pow: [None; BLOCK],
    };
    // A vector whose objects share one exponent reads its powers from that exponent's table.
    if let Some(tables) = ln.pow_tables {
        let mut k = 0;
        while k + V::N <= len {
            let m = inp.m[k];
            if V::all(V::load(inp.m, k).eq(V::splat(m))) {
                inp.pow[k / V::N] = tables.get(ln, m, V::N as u32, false);
            }
            k += V::N;
        }
    }
    // Processor 0: normalize N (version including normalization), and past the paper a local
    // viewer's E = normalize(eye − P), then k_a·I_a.
    let viewer = lights.viewer.map(V::splat3);
    let mut k = 0;
    while k + V::N <= len {
        let mut n = V::load3(&s.normal, i + k);
        if lights.normalizing {
            n = ln.normalize(n);
        }
        let p = V::load3(&s.point, i + k);
        if let Some(eye) = &viewer {
            let e = ln.normalize(ln.sub3(eye, &p));
            for c in 0..3 {
                e[c].store(&mut b.e[c], k);
            }
        }
        let n_packed = ln.pack(&n);
        let p_packed = ln.pack(&p);
        let mut acc = [V::splat(0); 3];
        if let Some(ia) = lights.ambient {
            let ka = V::load3(&s.ka, i + k);
            for c in 0..3 {
                let t = ln.term(ka[c].madd16(V::splat(ia[c])), ln.one_d);
                acc[c] = t.min_u(ln.one_b);
            }
        }
        for c in 0..3 {
            n[c].store(&mut b.n[c], k);
            acc[c].store(&mut b.acc[c], k);
        }
        for c in 0..2 {
            n_packed[c].store(&mut b.n_packed[c], k);
            p_packed[c].store(&mut b.p_packed[c], k);
        }
        k += V::N;
    }
    // Each light pair (2l-1, 2l) over the block. The shadow counter: lanes inside a shadow
    // polyhedron keep I_in; a vector all in shadow is skipped.
    for &(bit, intensity, light) in &lights.pairs {
        let word = block(&s.lit[(bit / 32) as usize]);
        let bit = bit % 32;
        let intensity = V::splat3(intensity);
        // A of Table 2 for the diffuse (2l-1) and the specular (2l) processor, by light type;
        // one loop over the block each.
        match light {
            PairLight::Directional { l, raw, .. } if viewer.is_some() => {
                // A local viewer: N·L as without, N·H with H = normalize(L + E) per object.
                let (l, raw) = ([V::splat(l[0]), V::splat(l[1])], V::splat3(raw));
                let mut k = 0;
                while k + V::N <= len {
                    let lit = V::load(word, k).bit(bit);
                    if V::any(lit) {
                        let d = ln.dot_packed(&load2::<V>(&b.n_packed, k), &l);
                        let h = ln.normalize(ln.add3(&raw, &load3::<V>(&b.e, k)));
                        let d_s = ln.dot(&load3::<V>(&b.n, k), &h);
                        ln.pair(&inp, b, k, &intensity, lit, d, d_s, None);
                    }
                    k += V::N;
                }
            }
            PairLight::Positional {
                p: pp,
                e,
                half,
                factor,
                ..
            } if factor.is_some() || viewer.is_some() => {
                // Past the paper: the light factor f (diffuse processor, handed on to the
                // specular one) and the local viewer's E in place of the loaded one.
                let (pp, e) = (V::splat3(pp), V::splat3(e));
                let lf = match (&factor, &ln.factor) {
                    (Some(f), Some(fl)) => Some((LaneLightFactor::new(ln, f, len), fl)),
                    _ => None,
                };
                let mut k = 0;
                while k + V::N <= len {
                    let lit = V::load(word, k).bit(bit);
                    if V::any(lit) {
                        let v = ln.sub3(&pp, &V::load3(&s.point, i + k));
                        let (l, dist) = match &lf {
                            Some((f, _)) if f.attenuation.is_some() => ln.normalize_length(v),
                            _ => (ln.normalize(v), ln.zero),
                        };
                        let e = if viewer.is_some() {
                            load3::<V>(&b.e, k)
                        } else {
                            e
                        };
                        let w = ln.add3(&e, if half { &l } else { &v });
                        let n = load3::<V>(&b.n, k);
                        let (d, d_s) = (ln.dot(&n, &l), ln.dot(&n, &ln.normalize(w)));
                        match &lf {
                            Some((f, fl)) => {
                                let f = ln.light_factor(fl, f, &l, dist);
                                let d = ln.scale(d, f);
                                ln.pair(&inp, b, k, &intensity, lit, d, d_s, Some(f));
                            }
                            None => ln.pair(&inp, b, k, &intensity, lit, d, d_s, None),
                        }
                    }
                    k += V::N;
                }
            }
            PairLight::Directional { l, h, .. } => {
                let (l, h) = (
                    [V::splat(l[0]), V::splat(l[1])],
                    [V::splat(h[0]), V::splat(h[1])],
                );
                let mut k = 0;
                while k + V::N <= len {
                    let lit = V::load(word, k).bit(bit);
                    if V::any(lit) {
                        let n = load2::<V>(&b.n_packed, k);
                        let (d, d_s) = (ln.dot_packed(&n, &l), ln.dot_packed(&n, &h));
                        ln.pair(&inp, b, k, &intensity, lit, d, d_s, None);
                    }
                    k += V::N;
                }
            }
            PairLight::Positional {
                pp,
                ep,
                half: false,
                ..
            } if ln.vec16 => {
                // `P_p - P` and `E + (P_p - P)` by the saturating 16-bit subtracter and adder
                // on packed pairs: the vector adder's saturation is the 16-bit one.
                let (pp, ep) = (
                    [V::splat(pp[0]), V::splat(pp[1])],
                    [V::splat(ep[0]), V::splat(ep[1])],
                );
                let mut k = 0;
                while k + V::N <= len {
                    if V::any(V::load(word, k).bit(bit)) {
                        let p = load2::<V>(&b.p_packed, k);
                        let v = [pp[0].subs16(p[0]), pp[1].subs16(p[1])];
                        let w = [ep[0].adds16(v[0]), ep[1].adds16(v[1])];
                        let (l, h) = (ln.normalize_packed(v), ln.normalize_packed(w));
                        let n = load3::<V>(&b.n, k);
                        ln.dot(&n, &l).store(&mut b.d[0], k);
                        ln.dot(&n, &h).store(&mut b.d[1], k);
                    }
                    k += V::N;
                }
                ln.pairs_from_dots(&inp, b, len, word, bit, &intensity);
            }
            PairLight::Positional { p: pp, e, half, .. } => {
                let (pp, e) = (V::splat3(pp), V::splat3(e));
                let mut k = 0;
                while k + V::N <= len {
                    if V::any(V::load(word, k).bit(bit)) {
                        let p = V::load3(&s.point, i + k);
                        let v = [
                            ln.clamp_vec(pp[0].sub(p[0])),
                            ln.clamp_vec(pp[1].sub(p[1])),
                            ln.clamp_vec(pp[2].sub(p[2])),
                        ];
                        let l = ln.normalize(v);
                        let w_in = if half { l } else { v };
                        let w = [
                            ln.clamp_vec(e[0].add(w_in[0])),
                            ln.clamp_vec(e[1].add(w_in[1])),
                            ln.clamp_vec(e[2].add(w_in[2])),
                        ];
                        let n = load3::<V>(&b.n, k);
                        ln.dot(&n, &l).store(&mut b.d[0], k);
                        ln.dot(&n, &ln.normalize(w)).store(&mut b.d[1], k);
                    }
                    k += V::N;
                }
                ln.pairs_from_dots(&inp, b, len, word, bit, &intensity);
            }
        }
    }
    // The last processor's I_out, per object.
    for (k, o) in out[i - base..i - base + len].iter_mut().enumerate() {
        *o = [b.acc[0][k], b.acc[1][k], b.acc[2][k]];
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
        let mut b = Scratch::new();
        let ln = Lane::<S::I>::new(lay);
        let mut i = start;
        // Whole blocks, then the whole vectors left, then the rest one object at a time.
        while i < end {
            let len = (end - i).min(BLOCK) / S::I::N * S::I::N;
            if len == 0 {
                let ln = Lane::<i32>::new(lay);
                shade_block(&ln, lights, s, i, end - i, out, start, &mut b);
                break;
            }
            shade_block(&ln, lights, s, i, len, out, start, &mut b);
            i += len;
        }
    }
}

/// The exponent unit's powers `d^m` for every dot product `d` in `[0, 2^fd]`, as the kernel
/// at level `simd` reads them from its table (made at that level); `None` where the layout
/// keeps no table for `m`. For tests: the table against `ExponentUnit::pow` at every `d`.
#[doc(hidden)]
pub fn table_powers_at(simd: Simd, lay: &Layout, m: u32) -> Option<Vec<i32>> {
    struct Powers<'a> {
        lay: &'a Layout,
        m: u32,
    }
    impl Kernel for Powers<'_> {
        type Output = Option<Vec<i32>>;
        #[inline(always)]
        fn run<S: Isa>(self) -> Option<Vec<i32>> {
            let ln = Lane::<S::I>::new(self.lay);
            let t = ln
                .pow_tables?
                .get(&ln, i32::try_from(self.m).ok()?, S::I::N as u32, true)?;
            let n = ln.max_dot as usize + 1;
            let mut out = vec![0; n.next_multiple_of(S::I::N)];
            let mut d = 0;
            while d < n {
                ln.pow_by(ln.dots_from(d), t).store(&mut out, d);
                d += S::I::N;
            }
            out.truncate(n);
            Some(out)
        }
    }
    simd.dispatch(Powers { lay, m })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Lane::normalize_sq` at every level against the golden `RsqrtUnit` (its `rsqrt` and the
    /// rounding of `normalize`), at every `s` below 2^20, every segment boundary and its
    /// neighbours for each exponent, and the ends of the range, for components of both signs.
    #[test]
    fn the_normalization_is_the_golden_units_at_every_level() {
        struct Norm<'a> {
            lay: &'a Layout,
            s: &'a [i32],
            v: [i32; 3],
        }
        impl Kernel for Norm<'_> {
            type Output = Vec<[i32; 3]>;
            #[inline(always)]
            fn run<S: Isa>(self) -> Vec<[i32; 3]> {
                let ln = Lane::<S::I>::new(self.lay);
                let v = S::I::splat3(self.v);
                let mut out = vec![[0; 3]; self.s.len()];
                let mut c = [
                    vec![0; self.s.len()],
                    vec![0; self.s.len()],
                    vec![0; self.s.len()],
                ];
                let mut i = 0;
                while i + S::I::N <= self.s.len() {
                    let u = ln.normalize_sq(v, S::I::load(self.s, i));
                    for k in 0..3 {
                        u[k].store(&mut c[k], i);
                    }
                    i += S::I::N;
                }
                for (i, o) in out.iter_mut().enumerate() {
                    *o = [c[0][i], c[1][i], c[2][i]];
                }
                out
            }
        }
        for name in ["paper", "narrow", "wide"] {
            let p = Profile::load(name).unwrap();
            let Some(lay) = Layout::new(&p) else { continue };
            let f = &p.formats;
            let u = Units::new(&p);
            let mut s: Vec<u32> = (1..1 << 20).collect();
            for e in 0..32 {
                for j in 0..=64u64 {
                    let b = (1u64 << e) + ((j << e) >> 6);
                    for d in [-1i64, 0, 1] {
                        s.push((b as i64 + d).clamp(1, u32::MAX as i64) as u32);
                    }
                }
            }
            s.extend([3 << 30, u32::MAX, i32::MAX as u32]);
            s.truncate(s.len() / MAX_LANES * MAX_LANES);
            let s: Vec<i32> = s.iter().map(|&x| x as i32).collect();
            let v = [
                0x1234,
                -0x4321,
                -(1 << (f.vector_int_bits + f.vector_frac_bits)),
            ];
            let want: Vec<[i32; 3]> = s
                .iter()
                .map(|&x| {
                    let (t, k) = u.rsqrt.rsqrt(x as u32 as u64, f);
                    let shift = u.rsqrt.even.frac_bits as i32 + k;
                    v.map(|c| {
                        let n = proof_fixed::round::shift_round(c as i64 * t, shift);
                        match lay.norm_fits {
                            true => n as i32,
                            false => n.clamp(lay.vec_lo as i64, lay.vec_hi as i64) as i32,
                        }
                    })
                })
                .collect();
            for simd in Simd::available() {
                let zeros = [0; MAX_LANES];
                let zero = simd.dispatch(Norm {
                    lay: &lay,
                    s: &zeros,
                    v: [0; 3],
                });
                assert!(zero.iter().all(|u| *u == [0; 3]), "{name} {}", simd.level());
                let got = simd.dispatch(Norm {
                    lay: &lay,
                    s: &s,
                    v,
                });
                if let Some(i) = (0..s.len()).find(|&i| got[i] != want[i]) {
                    panic!(
                        "{name} {}: s = {:#x}: {:?}, golden {:?}",
                        simd.level(),
                        s[i],
                        got[i],
                        want[i]
                    );
                }
            }
        }
    }

    /// Rule 6 on the profiles: the bound covers every normalized component's magnitude, found
    /// here by brute force over every mantissa of both parities, and it admits the lane
    /// profiles' formats but not one whose range ends at 1.0 (where a unit vector saturates).
    #[test]
    fn the_normalization_bound_covers_every_mantissa() {
        for name in ["paper", "narrow"] {
            let p = Profile::load(name).unwrap();
            let f = &p.formats;
            let ft = p.tables.frac_bits;
            let u = Units::new(&p);
            let mut worst = 0f64;
            for (parity, t) in [(0u32, &u.rsqrt.even), (1, &u.rsqrt.odd)] {
                for m in 0..1u64 << ft {
                    let f_end = (m + 1) as f64 / (1u64 << ft) as f64;
                    let v = ((1u32 << parity) as f64 * (1.0 + f_end)).sqrt()
                        * t.lookup(m) as f64
                        * 2f64.powi(f.vector_frac_bits as i32 - ft as i32);
                    worst = worst.max(v);
                }
            }
            let bound = normalized_bound(&u.rsqrt.even, &u.rsqrt.odd, f.vector_frac_bits, ft);
            assert!(
                bound >= worst + 1.0,
                "{name}: bound {bound}, brute force {worst}"
            );
            assert!(Layout::new(&p).unwrap().norm_fits, "{name}");
            let mut unit_range = p.clone();
            unit_range.formats.vector_int_bits = 0;
            let lay = Layout::new(&unit_range).unwrap();
            assert!(!lay.norm_fits, "{name} with vectors in [-1, 1)");
        }
    }
}
