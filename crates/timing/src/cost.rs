//! Table 5 as functions: the cost model of section 4, from the profile's Table 4 cycles.
//!
//! | quantity | without normalization | including normalization |
//! |---|---|---|
//! | `Δt_pixel` | `7·o·Δt` | `13·o·Δt` |
//! | `Δt_tp` | `(14R + 4)·o·Δt` | `(14R + 26P + 6)·o·Δt` |
//! | `Δt_due` | `1/(30·M)` s | `1/(30·M)` s |
//! | `p` | `Δt_pixel / Δt_due` | `Δt_pixel / Δt_due` |
//! | `L` | `p(2R + 1)` | `p(2R + 2P + 1)` |
//!
//! The constants come from the profile: `7` and `13` are the most cycles a processor of the
//! version needs per object, the hand-over into a light pair included (`max(4, 6+1, 7)`,
//! `max(6, 6+1, 7, 12+1, 13)`); `14 = 6 + 7 + 1` and `26 = 12 + 13 + 1` are a light pair's cycles
//! plus its hand-over cycle, `4` and `6` processor 0's (docs/timing.md).
//!
//! Past the paper (docs/shading.md): `S` spot lights (positional lights with a cone or
//! attenuation) cost a pair of `spot_diffuse + handover + spot_specular` cycles (26 in the
//! paper profile), and a local viewer makes processor 0 `ambient_viewer` and every directional
//! specular processor `directional_specular_viewer`: `(16R + 26P + 26S + 8)·o·Δt`, with
//! `L = p(2R + 2P + 2S + 1)`.
//!
//! Rounding of `p`: the paper's worked example quotes `Δt_due = 33 ns` (two significant
//! figures of 33.3 ns) and `p ≈ 60`, `L = 1260 = 60·21`, where the exact quotient is
//! `1950 / 33.33 = 58.5`. `⌈1950 / 33⌉ = ⌈59.09⌉ = 60`: the paper rounded the due time to two
//! significant figures and then the pipelines up to a whole number. [`CostModel`] gives that
//! figure (`pipelines_paper`) beside the exact quotient and the fewest whole pipelines that meet
//! the exact due time (`pipelines_min`, 59 in the example).

use crate::TimingError;
use proof_fixed::profile::Timing;
use proof_stream::ProcessorVersion;

/// The parameters of Table 5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostInput {
    /// `M`, pixels per frame.
    pub pixels: f64,
    /// Frames per second (30 in the paper).
    pub fps: f64,
    /// `R`, directional light sources.
    pub directional: u32,
    /// `P`, positional light sources.
    pub positional: u32,
    /// `S`, spot lights (past the paper: positional lights with a cone or attenuation).
    pub spot: u32,
    /// Past the paper: a local viewer (`E` normalized per object in processor 0).
    pub local_viewer: bool,
    /// `o`, the average objects per pixel.
    pub objects: f64,
    /// `1/Δt` in MHz (20 in the paper).
    pub clock_mhz: f64,
    pub version: ProcessorVersion,
}

impl CostInput {
    /// The worked example of section 4: 30 frames/s, 1 M = 10^6 pixels (hence 33 ns), R = P = 5,
    /// o = 3, 20 MHz, the processor including normalization.
    pub fn paper_example() -> CostInput {
        CostInput {
            pixels: 1e6,
            fps: 30.0,
            directional: 5,
            positional: 5,
            spot: 0,
            local_viewer: false,
            objects: 3.0,
            clock_mhz: 20.0,
            version: ProcessorVersion::Normalizing,
        }
    }
}

/// Every row of Table 5 for one configuration, in cycles and in nanoseconds.
#[derive(Debug, Clone, PartialEq)]
pub struct CostModel {
    pub input: CostInput,
    /// `Δt` in ns.
    pub cycle_ns: f64,
    /// The most cycles a processor of this version needs per object (7 or 13).
    pub beat: u32,
    /// Cycles of processor 0 and of one directional and one positional light pair, each with
    /// its hand-over: `Δt_tp / (o·Δt) = ambient + R·directional + P·positional`.
    pub ambient_cycles: u32,
    pub directional_pair_cycles: u32,
    pub positional_pair_cycles: u32,
    pub spot_pair_cycles: u32,
    /// `Δt_tp / (o·Δt)`: the latency of one object through an empty pipeline, in cycles.
    pub object_latency: u64,
    /// `Δt_pixel` in cycles and ns.
    pub pixel_cycles: f64,
    pub pixel_ns: f64,
    /// `Δt_tp` in cycles and ns.
    pub throughput_cycles: f64,
    pub throughput_ns: f64,
    /// `Δt_due` exactly, and as the paper quotes it (two significant figures).
    pub due_ns: f64,
    pub due_ns_paper: f64,
    /// `p = Δt_pixel / Δt_due` exactly.
    pub pipelines_exact: f64,
    /// `⌈Δt_pixel / Δt_due⌉` with the paper's rounded due time (the worked example's 60).
    pub pipelines_paper: u64,
    /// `⌈Δt_pixel / Δt_due⌉` with the exact due time: the fewest pipelines that suffice.
    pub pipelines_min: u64,
    /// Processors of one pipeline, `2R + 1` or `2R + 2P + 1`.
    pub processors_per_pipeline: u64,
    /// `L` for `pipelines_paper` and for `pipelines_min`.
    pub processors_paper: u64,
    pub processors_min: u64,
}

impl CostModel {
    /// `Δt_pixel` as a formula with this profile's constant, e.g. `13·o·Δt`.
    pub fn pixel_formula(&self) -> String {
        format!("{}·o·Δt", self.beat)
    }

    /// `Δt_tp` as a formula, e.g. `(14R + 26P + 6)·o·Δt`.
    pub fn throughput_formula(&self) -> String {
        match self.input.version {
            ProcessorVersion::Simple => format!(
                "({}R + {})·o·Δt",
                self.directional_pair_cycles, self.ambient_cycles
            ),
            ProcessorVersion::Normalizing if self.input.spot > 0 => format!(
                "({}R + {}P + {}S + {})·o·Δt",
                self.directional_pair_cycles,
                self.positional_pair_cycles,
                self.spot_pair_cycles,
                self.ambient_cycles
            ),
            ProcessorVersion::Normalizing => format!(
                "({}R + {}P + {})·o·Δt",
                self.directional_pair_cycles, self.positional_pair_cycles, self.ambient_cycles
            ),
        }
    }

    /// `Δt_due` as a formula, e.g. `1/(30·M) s`.
    pub fn due_formula(&self) -> String {
        format!("1/({}·M) s", trim(self.input.fps))
    }

    /// `L` as a formula, e.g. `p(2R + 2P + 1)`.
    pub fn processors_formula(&self) -> &'static str {
        match self.input.version {
            ProcessorVersion::Simple => "p(2R + 1)",
            ProcessorVersion::Normalizing if self.input.spot > 0 => "p(2R + 2P + 2S + 1)",
            ProcessorVersion::Normalizing => "p(2R + 2P + 1)",
        }
    }
}

/// A number without a needless fraction: `30` rather than `30.0`.
pub fn trim(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

/// `⌈x⌉`, taking a quotient within rounding noise of a whole number as that number.
fn ceil_whole(x: f64) -> u64 {
    let r = x.round();
    if (x - r).abs() <= 1e-9 * x.abs().max(1.0) {
        r as u64
    } else {
        x.ceil() as u64
    }
}

/// `v` to two significant figures, as the paper quotes `Δt_due` (33.3 ns → 33 ns).
fn two_figures(v: f64) -> f64 {
    if v <= 0.0 || !v.is_finite() {
        return v;
    }
    // Decimals to keep: 1 for 8.33, 0 for 33.3, -2 for 1666.
    let decimals = 1 - v.log10().floor() as i32;
    if decimals >= 0 {
        let s = 10f64.powi(decimals);
        (v * s).round() / s
    } else {
        let s = 10f64.powi(-decimals);
        (v / s).round() * s
    }
}

/// Table 5 for `input`, with the cycle counts of `timing`.
/// A number as a user wrote it: plainly, or in e-notation past 10^15 (`1e308`, not 309 digits).
fn short(x: f64) -> String {
    if x.is_finite() && x.abs() >= 1e15 {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The most pipelines a cost model counts: 10^12, far past any machine, and exact in f64.
pub const MAX_PIPELINES: u64 = 1_000_000_000_000;

pub fn table5(input: &CostInput, timing: &Timing) -> Result<CostModel, TimingError> {
    // Step 1: the parameters must make sense.
    let bad = |m: String| Err(TimingError::Input(m));
    if !(input.pixels.is_finite() && input.pixels >= 1.0) {
        return bad(format!("M = {} pixels: must be at least 1", input.pixels));
    }
    if !(input.fps.is_finite() && input.fps > 0.0) {
        return bad(format!(
            "frame rate {}: must be a positive number of frames per second",
            input.fps
        ));
    }
    if !(input.objects.is_finite() && input.objects > 0.0) {
        return bad(format!(
            "o = {}: the objects per pixel must be a positive number (a pixel has at least one object to shade)",
            input.objects
        ));
    }
    if !(input.fps * input.pixels).is_finite() {
        return bad(format!(
            "frame rate {} × M = {} pixels: the pixel rate is beyond any number",
            short(input.fps),
            short(input.pixels)
        ));
    }
    if !(input.clock_mhz.is_finite() && input.clock_mhz > 0.0) {
        return bad(format!("clock {} MHz: must be positive", input.clock_mhz));
    }
    if input.version == ProcessorVersion::Simple && input.positional > 0 {
        return bad(format!(
            "P = {}: the processor without normalization has ambient and directional lights only (Table 3)",
            input.positional
        ));
    }
    if input.version == ProcessorVersion::Simple && (input.spot > 0 || input.local_viewer) {
        return bad(
            "spot lights and a local viewer need the processor including normalization (docs/shading.md)"
                .into(),
        );
    }
    let lights = input.directional as u64 + input.positional as u64 + input.spot as u64;
    if lights > u16::MAX as u64 {
        return bad(format!(
            "R + P + S = {lights}: a pipeline has at most {} light pairs",
            u16::MAX
        ));
    }

    // Step 2: the constants of Table 5 from Table 4 and the hand-over cycle.
    let t = timing;
    let (r, p, s) = (
        input.directional as u64,
        input.positional as u64,
        input.spot as u64,
    );
    let directional_specular = if input.local_viewer {
        t.directional_specular_viewer
    } else {
        t.directional_specular
    };
    let directional_pair = t.directional_diffuse + t.handover + directional_specular;
    let positional_pair = t.positional_diffuse + t.handover + t.positional_specular;
    let spot_pair = t.spot_diffuse + t.handover + t.spot_specular;
    let (ambient, beat) = match input.version {
        ProcessorVersion::Simple => (
            t.ambient,
            t.ambient
                .max(t.directional_diffuse + t.handover)
                .max(t.directional_specular),
        ),
        ProcessorVersion::Normalizing => {
            let ambient = if input.local_viewer {
                t.ambient_viewer
            } else {
                t.ambient_normalize
            };
            let spot = if s > 0 {
                (t.spot_diffuse + t.handover).max(t.spot_specular)
            } else {
                0
            };
            (
                ambient,
                ambient
                    .max(t.directional_diffuse + t.handover)
                    .max(directional_specular)
                    .max(t.positional_diffuse + t.handover)
                    .max(t.positional_specular)
                    .max(spot),
            )
        }
    };
    let object_latency = ambient as u64
        + r * directional_pair as u64
        + p * positional_pair as u64
        + s * spot_pair as u64;

    // Step 3: the rows, in cycles and ns.
    let cycle_ns = 1e3 / input.clock_mhz;
    let pixel_cycles = beat as f64 * input.objects;
    let throughput_cycles = object_latency as f64 * input.objects;
    let due_ns = 1e9 / (input.fps * input.pixels);
    let due_ns_paper = two_figures(due_ns);
    // p = Δt_pixel / Δt_due = beat · o · fps · M / clock, computed in that order so that the
    // worked example's 39 · 30 · 10^6 / (20 · 10^6) = 58.5 is exact.
    let pipelines_exact = pixel_cycles * input.fps * input.pixels / (input.clock_mhz * 1e6);
    let pixel_ns = pixel_cycles * cycle_ns;
    let pipelines_paper = ceil_whole(pixel_ns / due_ns_paper);
    let pipelines_min = ceil_whole(pipelines_exact);
    let per_pipeline = match input.version {
        ProcessorVersion::Simple => 2 * r + 1,
        ProcessorVersion::Normalizing => 2 * r + 2 * p + 2 * s + 1,
    };
    // Step 4: whole numbers of pipelines and processors that can be counted (no wrap).
    let paper_quotient = pixel_ns / due_ns_paper;
    for (what, q) in [
        ("p", pipelines_exact),
        ("p (the paper's rounding)", paper_quotient),
    ] {
        if !(q.is_finite() && q <= MAX_PIPELINES as f64) {
            return bad(format!(
                "{what} = {} pipelines: more than {MAX_PIPELINES} (M = {}, {} frames per second, o = {}, {} MHz)",
                short(q),
                short(input.pixels),
                short(input.fps),
                short(input.objects),
                short(input.clock_mhz)
            ));
        }
    }
    let processors = |pipelines: u64| {
        pipelines.checked_mul(per_pipeline).ok_or_else(|| {
            TimingError::Input(format!(
                "L = {pipelines} pipelines × {per_pipeline} processors: more than {} processors",
                u64::MAX
            ))
        })
    };
    let (processors_paper, processors_min) =
        (processors(pipelines_paper)?, processors(pipelines_min)?);
    Ok(CostModel {
        input: *input,
        cycle_ns,
        beat,
        ambient_cycles: ambient,
        directional_pair_cycles: directional_pair,
        positional_pair_cycles: positional_pair,
        spot_pair_cycles: spot_pair,
        object_latency,
        pixel_cycles,
        pixel_ns,
        throughput_cycles,
        throughput_ns: throughput_cycles * cycle_ns,
        due_ns,
        due_ns_paper,
        pipelines_exact,
        pipelines_paper,
        pipelines_min,
        processors_per_pipeline: per_pipeline,
        processors_paper,
        processors_min,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proof_fixed::Profile;

    fn paper() -> Timing {
        Profile::default_profile().timing
    }

    #[test]
    fn products_past_any_machine_are_refused_not_wrapped() {
        let mut i = CostInput::paper_example();
        i.objects = 1e308;
        let e = table5(&i, &paper()).unwrap_err().to_string();
        assert!(e.contains("o = 1e308"), "{e}");
        let mut i = CostInput::paper_example();
        i.fps = 1e308;
        let e = table5(&i, &paper()).unwrap_err().to_string();
        assert!(e.contains("beyond any number"), "{e}");
        let mut i = CostInput::paper_example();
        i.objects = 0.0;
        assert!(table5(&i, &paper()).is_err());
        let mut i = CostInput::paper_example();
        i.pixels = 1.8e19;
        let e = table5(&i, &paper()).unwrap_err().to_string();
        assert!(e.contains("more than 1000000000000"), "{e}");
    }

    #[test]
    fn worked_example_of_section_4() {
        let m = table5(&CostInput::paper_example(), &paper()).unwrap();
        // Δt = 50 ns at 20 MHz; Δt_pixel = 13 · 3 · 50 ns = 1950 ns.
        assert_eq!(m.cycle_ns, 50.0);
        assert_eq!(m.pixel_ns, 1950.0);
        // Δt_due = 1 / (30 · 10^6) s = 33.33 ns, quoted as 33 ns.
        assert!((m.due_ns - 33.333_333).abs() < 1e-5, "{}", m.due_ns);
        assert_eq!(m.due_ns_paper, 33.0);
        // p = 1950 / 33.33 = 58.5 exactly; ≈ 60 as the paper rounds; 59 suffice.
        assert_eq!(m.pipelines_exact, 58.5);
        assert_eq!(m.pipelines_paper, 60);
        assert_eq!(m.pipelines_min, 59);
        // L = p (2R + 2P + 1) = 60 · 21 = 1260 (59 · 21 = 1239).
        assert_eq!(m.processors_per_pipeline, 21);
        assert_eq!(m.processors_paper, 1260);
        assert_eq!(m.processors_min, 1239);
        // Δt_tp = (14·5 + 26·5 + 6) · 3 · 50 ns = 206 · 150 ns = 30900 ns.
        assert_eq!(m.object_latency, 206);
        assert_eq!(m.throughput_ns, 30900.0);
    }

    #[test]
    fn formulas_print_the_papers_constants() {
        let m = table5(&CostInput::paper_example(), &paper()).unwrap();
        assert_eq!(m.pixel_formula(), "13·o·Δt");
        assert_eq!(m.throughput_formula(), "(14R + 26P + 6)·o·Δt");
        assert_eq!(m.due_formula(), "1/(30·M) s");
        let simple = CostInput {
            positional: 0,
            version: ProcessorVersion::Simple,
            ..CostInput::paper_example()
        };
        let m = table5(&simple, &paper()).unwrap();
        assert_eq!(m.pixel_formula(), "7·o·Δt");
        assert_eq!(m.throughput_formula(), "(14R + 4)·o·Δt");
        assert_eq!(m.processors_formula(), "p(2R + 1)");
    }

    #[test]
    fn simple_version_rows() {
        // R = 3, o = 2, M = 10^6, 30 fps, 20 MHz: Δt_pixel = 7·2·50 = 700 ns; Δt_tp = (42 + 4)·2·50
        // = 4600 ns; p = 700 / 33.33 = 21 exactly; L = 21 · 7 = 147.
        let input = CostInput {
            directional: 3,
            positional: 0,
            objects: 2.0,
            version: ProcessorVersion::Simple,
            ..CostInput::paper_example()
        };
        let m = table5(&input, &paper()).unwrap();
        assert_eq!((m.pixel_ns, m.throughput_ns), (700.0, 4600.0));
        assert_eq!(m.pipelines_exact, 21.0);
        assert_eq!(m.pipelines_min, 21);
        // 700 / 33 = 21.2: the paper's rounding needs 22.
        assert_eq!(m.pipelines_paper, 22);
        assert_eq!(m.processors_min, 147);
    }

    #[test]
    fn bad_parameters_are_refused_with_reasons() {
        let e = |i: CostInput| table5(&i, &paper()).unwrap_err().to_string();
        let ex = CostInput::paper_example();
        assert!(e(CostInput {
            version: ProcessorVersion::Simple,
            ..ex
        })
        .contains("Table 3"));
        assert!(e(CostInput { pixels: 0.0, ..ex }).contains("M = 0"));
        assert!(e(CostInput { fps: -1.0, ..ex }).contains("frame rate"));
        assert!(e(CostInput {
            objects: f64::NAN,
            ..ex
        })
        .contains("o = NaN"));
        assert!(e(CostInput {
            clock_mhz: 0.0,
            ..ex
        })
        .contains("clock"));
    }

    #[test]
    fn two_significant_figures() {
        assert_eq!(two_figures(33.333), 33.0);
        assert_eq!(two_figures(8.333), 8.3);
        assert_eq!(two_figures(1666.6), 1700.0);
    }

    #[test]
    fn spot_lights_and_a_local_viewer_generalize_table_5() {
        // The design's figures (docs/shading.md): the paper's machine with its 5 positional
        // lights made spot lights keeps beat 13, p = 60, L = 1260 (26 cycles a spot pair);
        // a local viewer makes it (16R + 26P + 26S + 8)·o·Δt, worked by hand:
        // 16·5 + 26·5 + 8 = 218 cycles an object, 654 with o = 3.
        let mut i = CostInput::paper_example();
        i.positional = 0;
        i.spot = 5;
        let c = table5(&i, &paper()).unwrap();
        assert_eq!(
            (c.beat, c.pipelines_paper, c.processors_paper),
            (13, 60, 1260)
        );
        assert_eq!(c.throughput_formula(), "(14R + 26P + 26S + 6)·o·Δt");
        assert_eq!(c.processors_formula(), "p(2R + 2P + 2S + 1)");
        i.local_viewer = true;
        let c = table5(&i, &paper()).unwrap();
        assert_eq!(c.beat, 13);
        assert_eq!(c.object_latency, 218);
        assert_eq!(c.throughput_cycles, 654.0);
        // Both need the version including normalization.
        i.version = ProcessorVersion::Simple;
        i.positional = 0;
        let e = table5(&i, &paper()).unwrap_err().to_string();
        assert!(e.contains("including normalization"), "{e}");
    }
}
