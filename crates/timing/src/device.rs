//! Chips for a configuration (`proof cost --device --design`, docs/rtl.md "Chips for real
//! time"): Table 5's `p` pipelines at a design's measured clock, packed onto FPGAs by the
//! design's measured resources.
//!
//! A design's resources are measured by `rtl/synth/run.sh` (Yosys, nextpnr) for two pipeline
//! sizes, one and ten light pairs; a pipeline of `n = R + P` pairs is taken as the straight line
//! through them, `base + n · pair` (every light pair is the same two processors; the base is
//! the decoder, processor 0 and the synthesis wrapper). A chip holds
//! `⌊min(fill · LUT4s / LUT4s per pipeline, fill · FFs / FFs per pipeline, multipliers /
//! multipliers per pipeline)⌋` pipelines; where a pipeline does not fit one chip it is split at
//! processor boundaries over `⌈max(LUT4s / (fill · chip LUT4s), FFs / (fill · chip FFs),
//! multipliers / chip multipliers)⌉` chips (the bus between two processors crosses between
//! chips), or, where a segment of the design (the decoder, processor 0 and `k` pairs, the whole
//! bus out) was measured on the device, `⌈n / j⌉` chips of `j <= k` whole pairs, the most that
//! fit within the fill (the segment less `k - j` of the line's pairs). A design's throughput is Table 4's cycles per object, or one object per cycle for
//! the fully pipelined processor (crate::pipelined). The clock is the design's measured fmax for the
//! full R = P = 5 pipeline at every pipeline size (the critical path lies inside a processor).

use crate::cost::{table5, CostInput, CostModel};
use crate::TimingError;
use proof_fixed::profile::Timing;
use proof_stream::ProcessorVersion;

/// An FPGA's resources.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Device {
    pub name: &'static str,
    /// The die (devices of one die in different packages share its measured figures).
    pub die: &'static str,
    pub description: &'static str,
    pub lut4: u32,
    pub ff: u32,
    /// 18 × 18 multipliers (ECP5 MULT18X18D).
    pub multipliers: u32,
    /// The I/O balls of its package: the balls nextpnr-ecp5 takes as I/O sites
    /// (rtl/synth/package-pins.sh, rtl/synth/pins-PACKAGE.txt); `None`: not measured.
    pub io: Option<u32>,
}

/// The devices with figures: the ECP5 family that `rtl/synth/run.sh` places and routes on.
pub const DEVICES: [Device; 4] = [
    Device {
        name: "ecp5-85f",
        die: "LFE5U-85F",
        description: "Lattice LFE5U-85F (CABGA381)",
        lut4: 83_640,
        ff: 83_640,
        multipliers: 156,
        io: Some(205),
    },
    // The same die in the package that bonds all of its 365 I/O sites.
    Device {
        name: "ecp5-85f-bg756",
        die: "LFE5U-85F",
        description: "Lattice LFE5U-85F (CABGA756)",
        lut4: 83_640,
        ff: 83_640,
        multipliers: 156,
        io: Some(365),
    },
    Device {
        name: "ecp5-45f",
        die: "LFE5U-45F",
        description: "Lattice LFE5U-45F",
        lut4: 43_848,
        ff: 43_848,
        multipliers: 72,
        io: None,
    },
    Device {
        name: "ecp5-25f",
        die: "LFE5U-25F",
        description: "Lattice LFE5U-25F",
        lut4: 24_288,
        ff: 24_288,
        multipliers: 28,
        io: None,
    },
];

/// A device by name.
pub fn device(name: &str) -> Option<&'static Device> {
    DEVICES.iter().find(|d| d.name == name)
}

/// Resources of a pipeline (or a part of one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resources {
    pub lut4: f64,
    pub ff: f64,
    pub multipliers: f64,
}

/// A synthesized design with its measured figures on the ECP5 (docs/rtl.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design {
    pub name: &'static str,
    pub description: &'static str,
    pub version: ProcessorVersion,
    /// Pipelines of one and of ten light pairs, as measured (LUT4, FF, MULT18X18D).
    pub one_pair: Resources,
    pub ten_pairs: Resources,
    /// fmax of the ten-pair pipeline (MHz).
    pub fmax_mhz: f64,
    /// Where the figures come from.
    pub measured: &'static str,
    /// Whether the ten-pair figures (and so the fmax used) are an estimate, not a place and
    /// route of that pipeline.
    pub estimated: bool,
    /// How fast its processors take objects: Table 4's cycles (the paper's multi-cycle
    /// processor) or one per cycle (the fully pipelined processor, crate::pipelined).
    pub throughput: Throughput,
    /// One chip's share of a pipeline too large for one chip, measured on its own (`None`:
    /// the split comes from the line's resources alone).
    pub segment: Option<Segment>,
    /// The link between the chips of a split pipeline, where built (`None`: the split counts
    /// chips only, no pins checked).
    pub link: Option<Link>,
}

/// The inter-chip link of a design split over chips (rtl/proof_link_tx.sv, proof_link_rx.sv).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// The pins of a chip between two others: the link in and out, the clock and the reset.
    pub pins: u32,
    /// Where the figure comes from.
    pub measured: &'static str,
}

/// A measured segment of a pipeline split at processor boundaries: the decoder, processor 0
/// and `pairs` light pairs, with the whole bus out (the next chip's input). The chips after
/// it hold as many pairs without processor 0 (less than the segment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub device: &'static str,
    pub pairs: u32,
    pub resources: Resources,
    /// Whether it placed (false: nextpnr found no legal placement; a chip holds fewer pairs).
    pub places: bool,
}

/// Cycles per object of a design's processors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Throughput {
    /// The profile's Table 4 cycles (and hand-over): Table 5 as the paper has it.
    Table4,
    /// One object per cycle in every processor: `Δt_pixel = o·Δt`
    /// ([`crate::pipelined::one_per_cycle`]).
    OnePerCycle,
}

impl Design {
    /// The resources of a pipeline of `pairs` light pairs (the line through the two measured).
    pub fn pipeline(&self, pairs: u32) -> Resources {
        let line = |one: f64, ten: f64| {
            let per = (ten - one) / 9.0;
            (one - per) + per * pairs as f64
        };
        Resources {
            lut4: line(self.one_pair.lut4, self.ten_pairs.lut4),
            ff: line(self.one_pair.ff, self.ten_pairs.ff),
            multipliers: line(self.one_pair.multipliers, self.ten_pairs.multipliers),
        }
    }
}

/// The measured designs (Yosys 0.71 and nextpnr-ecp5 0.11 on the LFE5U-85F, paper profile;
/// docs/rtl.md gives which run each figure comes from).
pub const DESIGNS: &[Design] = &[
    Design {
        name: "multicycle-normalizing",
        description: "the paper's multi-cycle processor including normalization (Table 4 cycles, one shared bank of 3 multipliers)",
        version: ProcessorVersion::Normalizing,
        // Measured: rtl/synth/run.sh pipe-norm-r1 and pipe-norm-r10 (LightModel = 0, the
        // paper's light model; RTL of commit 4a09035), placed and routed.
        one_pair: Resources {
            lut4: 8_208.0,
            ff: 2_270.0,
            multipliers: 9.0,
        },
        ten_pairs: Resources {
            lut4: 61_195.0,
            ff: 14_816.0,
            multipliers: 63.0,
        },
        fmax_mhz: 25.9,
        measured: "Yosys 0.71 / nextpnr-ecp5 0.11 on the LFE5U-85F, rtl/synth/run.sh pipe-norm-r1 and pipe-norm-r10 (LightModel = 0), both placed and routed (docs/rtl.md, \"Chips for real time\")",
        estimated: false,
        throughput: Throughput::Table4,
        segment: None,
        link: None,
    },
    Design {
        name: "multicycle-normalizing-lm",
        description: "the multi-cycle processor including normalization with LookupMuls (the table interpolations on multipliers of their own) and ReadyLookahead; same Table 4 cycles",
        version: ProcessorVersion::Normalizing,
        // Measured: rtl/synth/run.sh pipe-norm-r1-lm (LightModel = 0, RTL of commit 4a09035),
        // placed and routed, 36.0 MHz.
        one_pair: Resources {
            lut4: 8_698.0,
            ff: 2_270.0,
            multipliers: 14.0,
        },
        // rtl/synth/run.sh pipe-norm-r10-fast (LookupMuls, ReadyLookahead, LightModel = 0):
        // Yosys 45,203 LUT4 + 7,754 CCU2C; packed and placed by nextpnr-ecp5 (63,937
        // TRELLIS_COMB, 14,816 TRELLIS_FF, 104 MULT18X18D), its routing cut off by run.sh's
        // bound of one hour with 43,407 of 240,280 arcs left. fmax nextpnr's estimate after
        // placement, 20.9 MHz (the shared-bank pipe-norm-r10 gave 23.2 there, 25.9 routed):
        // ESTIMATED. The one pair's 36.0 MHz is not kept by ten pairs.
        ten_pairs: Resources {
            lut4: 63_937.0,
            ff: 14_816.0,
            multipliers: 104.0,
        },
        fmax_mhz: 20.9,
        measured: "rtl/synth/run.sh pipe-norm-r1-lm placed and routed; pipe-norm-r10-fast packed and placed, not routed (cut off): fmax nextpnr's post-placement ESTIMATE",
        estimated: true,
        throughput: Throughput::Table4,
        segment: None,
        link: None,
    },
    Design {
        name: "multicycle-simple",
        description: "the paper's multi-cycle processor without normalization (Table 4 cycles, one shared bank of 3 multipliers; every light directional, Table 3)",
        version: ProcessorVersion::Simple,
        // Measured: rtl/synth/run.sh pipe-simple-r1 (RTL of commit 8403e82: 2,408 LUT4,
        // 1,740 FF, 7 MULT18X18D, 39.8 MHz) and pipe-simple-r10 (R = 10, 21 processors; the
        // RTL of issue 12's branch, the same multi-cycle processor), placed and routed:
        // 19,605 LUT4, 11,359 FF, 61 MULT18X18D, 34.7 MHz.
        one_pair: Resources {
            lut4: 2_408.0,
            ff: 1_740.0,
            multipliers: 7.0,
        },
        ten_pairs: Resources {
            lut4: 19_605.0,
            ff: 11_359.0,
            multipliers: 61.0,
        },
        fmax_mhz: 34.7,
        measured: "one pair and ten pairs placed and routed (rtl/synth/run.sh pipe-simple-r1, pipe-simple-r10)",
        estimated: false,
        throughput: Throughput::Table4,
        segment: None,
        link: None,
    },
    PIPELINED_NORMALIZING,
];

/// The fully pipelined processor including normalization (rtl/proof_pipelined_processor.sv,
/// `Pipelined = 1`): one object per cycle, a multiplier per product, latency 13 / 15 / 35.
pub const PIPELINED_NORMALIZING: Design = Design {
    name: "pipelined-normalizing",
    description: "the fully pipelined processor including normalization (one object per cycle, a multiplier per product, 50 stages a light pair)",
    version: ProcessorVersion::Normalizing,
    // Measured: rtl/synth/run.sh pipe-norm-r1-pipelined (commit 195fde8), placed and routed,
    // 64.0 MHz.
    one_pair: Resources {
        lut4: 12_281.0,
        ff: 22_028.0,
        multipliers: 53.0,
    },
    // Synthesized (Yosys 0.71, pipe-norm-r10-pipelined, not placed and routed): 75,111 LUT4 +
    // 9,132 CCU2C, 229,631 TRELLIS_FF, 440 MULT18X18D; LUT4 after packing estimated as the
    // one pair's ratio of packed to Yosys's LUT4 + 2 CCU2C (12,281 / 11,871) times 93,375.
    // More flip-flops a pair than the one-pair pipeline has in all: there the last processor
    // carries only the fields the end of the stage takes (Yosys removes the rest of its delay
    // lines); every processor before the last carries the whole 335-bit bus. fmax the one
    // pair's (every processor's output is a register: no path crosses a processor).
    ten_pairs: Resources {
        lut4: 96_600.0,
        ff: 229_631.0,
        multipliers: 440.0,
    },
    // The slower of the chips placed and routed one by one: the first chip's segment
    // (seg-norm-r2-pipelined: the decoder, processor 0, 2 pairs) 62.2 MHz, a linked chip between
    // two (chip-norm-r2-linked: the link's receiver, 2 pairs, its transmitter; CABGA756) 63.2.
    // (The one pair's pipeline: 64.0.)
    fmax_mhz: 62.2,
    measured: "one pair placed and routed (rtl/synth/run.sh pipe-norm-r1-pipelined); ten pairs synthesized only (Yosys, pipe-norm-r10-pipelined); one chip's segment of 3 pairs packed, no legal placement (seg-norm-r3-pipelined, 95 % of the FF): 2 pairs a chip, as the segment of 2 pairs placed and routed (seg-norm-r2-pipelined, 65 % of the FF); fmax the slower of the first chip (seg-norm-r2-pipelined, 62.2 MHz) and a linked chip (chip-norm-r2-linked, 63.2 MHz), each placed and routed alone",
    estimated: true,
    throughput: Throughput::OnePerCycle,
    // rtl/synth/run.sh seg-norm-r3-pipelined (RTL of commit 4a09035, the wrapper's Unit = 2):
    // the decoder, processor 0 and 3 pairs with the whole bus out, packed by nextpnr-ecp5
    // (Yosys: 24,852 LUT4 + 2,876 CCU2C, 79,614 TRELLIS_FF, 139 MULT18X18D): 95 % of the
    // flip-flops, over the 90 %, and nextpnr finds no legal placement for it: 2 pairs a chip.
    segment: Some(Segment {
        device: "ecp5-85f",
        pairs: 3,
        resources: Resources {
            lut4: 31_694.0,
            ff: 79_614.0,
            multipliers: 139.0,
        },
        places: false,
    }),
    // rtl/synth/run.sh chip-norm-r2-linked (proof_synth_chip: the receiver, 2 pairs, the
    // transmitter): 153 DDR pins a direction (306 bits a cycle, two a pin), the clock and the
    // reset, every pin located on a ball of the package.
    link: Some(Link {
        pins: 308,
        measured: "a chip between two placed and routed with its pins located (rtl/synth/run.sh chip-norm-r2-linked): 2 × 153 DDR pins (ODDRX1F / IDDRX1F, 2 bits a pin a cycle), clock, reset",
    }),
};

/// A design by name.
pub fn design(name: &str) -> Option<&'static Design> {
    DESIGNS.iter().find(|d| d.name == name)
}

/// The chips of one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Chips {
    pub model: CostModel,
    pub pipeline: Resources,
    /// Pipelines per chip (0: a pipeline needs several chips).
    pub per_chip: u32,
    /// Chips per pipeline where one does not fit (1 otherwise).
    pub chips_per_pipeline: u32,
    /// The light pairs a chip holds where a measured segment split the pipeline (`None`: the
    /// split is the line's resources over the chip's).
    pub segment_pairs: Option<u32>,
    /// Chips for `model.pipelines_min` pipelines.
    pub chips: u64,
    /// Where a pipeline is split over chips and the design has a link: the pins of a chip
    /// between two others.
    pub link_pins: Option<u32>,
    /// Whether those pins fit the package's I/O balls (`None`: no link, or the package's balls
    /// not measured).
    pub link_fits: Option<bool>,
}

/// Table 5 for `input` at the design's clock (or `input.clock_mhz` where `fmax` is given as
/// `Some`), and the chips of `device` that its pipelines take; `per_chip` overrides the
/// pipelines per chip the resources give; `fill` is the share of the LUT4s a design may use.
pub fn chips(
    input: &CostInput,
    timing: &Timing,
    device: &Device,
    design: &Design,
    per_chip: Option<u32>,
    fill: f64,
) -> Result<Chips, TimingError> {
    if input.version != design.version {
        return Err(TimingError::Input(format!(
            "design {} is the processor {}, the configuration asks for {}",
            design.name,
            design.version.name(),
            input.version.name()
        )));
    }
    if !(fill > 0.0 && fill <= 1.0) {
        return Err(TimingError::Input(format!(
            "fill {fill}: must lie in (0, 1]"
        )));
    }
    let model = match design.throughput {
        Throughput::Table4 => table5(input, timing)?,
        Throughput::OnePerCycle => table5(input, &crate::pipelined::one_per_cycle(timing))?,
    };
    let pipe = design.pipeline(input.directional + input.positional);
    // The share `fill` of the LUT4s and of the flip-flops (the pipelined design's registers
    // are most of it), every multiplier.
    let (luts, ffs) = (fill * device.lut4 as f64, fill * device.ff as f64);
    let fits = (luts / pipe.lut4)
        .min(ffs / pipe.ff)
        .min(device.multipliers as f64 / pipe.multipliers);
    let per = per_chip.unwrap_or(fits.floor() as u32);
    // A measured segment on this device: the most whole pairs `k <= pairs` a chip holds within
    // the fill, the segment less `pairs - k` of the line's pairs (measured where k = pairs).
    let pairs = input.directional + input.positional;
    let per_pair = design.pipeline(1);
    let step = Resources {
        lut4: design.pipeline(2).lut4 - per_pair.lut4,
        ff: design.pipeline(2).ff - per_pair.ff,
        multipliers: design.pipeline(2).multipliers - per_pair.multipliers,
    };
    let segment_k = design
        .segment
        .filter(|s| self::device(s.device).map(|d| d.die) == Some(device.die))
        .and_then(|s| {
            let most = if s.places { s.pairs } else { s.pairs - 1 };
            (1..=most).rev().find(|&k| {
                let less = (s.pairs - k) as f64;
                s.resources.lut4 - less * step.lut4 <= luts
                    && s.resources.ff - less * step.ff <= ffs
                    && s.resources.multipliers - less * step.multipliers
                        <= device.multipliers as f64
            })
        });
    let (per, split, segment_pairs) = if per >= 1 {
        (per, 1, None)
    } else if let Some(k) = segment_k {
        (0, pairs.div_ceil(k).max(1), Some(k))
    } else {
        let n = (pipe.lut4 / luts)
            .max(pipe.ff / ffs)
            .max(pipe.multipliers / device.multipliers as f64)
            .ceil() as u32;
        (0, n.max(1), None)
    };
    let chips = if per >= 1 {
        model.pipelines_min.div_ceil(per as u64)
    } else {
        model.pipelines_min * split as u64
    };
    let link_pins = design.link.filter(|_| split > 1).map(|l| l.pins);
    let link_fits = link_pins.zip(device.io).map(|(p, io)| p <= io);
    Ok(Chips {
        model,
        pipeline: pipe,
        per_chip: per,
        chips_per_pipeline: split,
        segment_pairs,
        chips,
        link_pins,
        link_fits,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> Timing {
        proof_fixed::Profile::default_profile().timing
    }

    /// Design `name` and the paper's example configuration at the design's own fmax.
    fn at_fmax(name: &str) -> (&'static Design, CostInput) {
        let d = design(name).unwrap();
        let input = CostInput {
            clock_mhz: d.fmax_mhz,
            ..CostInput::paper_example()
        };
        (d, input)
    }

    /// `chips` on the LFE5U-85F at 90 % fill, the paper's timing.
    fn on_85f(input: &CostInput, d: &Design) -> Chips {
        chips(input, &paper(), device("ecp5-85f").unwrap(), d, None, 0.9).unwrap()
    }

    #[test]
    fn the_paper_machine_on_ecp5_85f() {
        // R = P = 5, o = 3, 10^6 pixels at 30 frames/s, 13 cycles per object at 25.9 MHz:
        // p = 39 · 30 · 10^6 / 25.9 · 10^6 = 45.2, 46 pipelines, one per chip (73 % of LUT4s).
        let (d, input) = at_fmax("multicycle-normalizing");
        let c = on_85f(&input, d);
        assert_eq!(c.model.pipelines_min, 46);
        assert_eq!((c.per_chip, c.chips), (1, 46));
        // The measured ten-pair pipeline is the line's end.
        assert!((c.pipeline.lut4 - 61_195.0).abs() < 1e-6);
        // On the 25F a pipeline needs several chips (63 multipliers of its 28: 2.25; 61,195
        // LUT4 of 0.9 · 24,288 = 21,859: 2.8).
        let c = chips(&input, &paper(), device("ecp5-25f").unwrap(), d, None, 0.9).unwrap();
        assert_eq!((c.per_chip, c.chips_per_pipeline), (0, 3));
        assert_eq!(c.chips, 46 * 3);
    }

    #[test]
    fn the_paper_machine_fully_pipelined() {
        // One object per cycle at 62.2 MHz (the slower measured chip): Δt_pixel = 3 cycles =
        // 48.2 ns > 33.3 ns, so p = 3 · 30 · 10^6 / 62.2 · 10^6 = 1.45, 2 pipelines; a pipeline
        // takes 5 chips of 2 pairs (the measured segment: below): 10 chips.
        let d = design("pipelined-normalizing").unwrap();
        assert_eq!(d.throughput, Throughput::OnePerCycle);
        assert_eq!(d.fmax_mhz, 62.2);
        let input = CostInput {
            clock_mhz: d.fmax_mhz,
            ..CostInput::paper_example()
        };
        let c = on_85f(&input, d);
        assert_eq!(c.model.beat, 1);
        assert_eq!(c.model.pipelines_min, 2);
        assert!((c.pipeline.multipliers - 440.0).abs() < 1e-6);
        assert_eq!((c.per_chip, c.chips_per_pipeline, c.chips), (0, 5, 10));
        // At 90 MHz one pipeline meets the due time: 5 chips.
        let fast = CostInput {
            clock_mhz: 90.0,
            ..input
        };
        let c = on_85f(&fast, d);
        assert_eq!((c.model.pipelines_min, c.chips), (1, 5));
        // One pair (53 multipliers, 22,028 FF): two pipelines a chip.
        let one = CostInput {
            directional: 1,
            positional: 0,
            ..input
        };
        let c = on_85f(&one, d);
        assert_eq!(c.per_chip, 2);
        assert_eq!((c.link_pins, c.link_fits), (None, None));
    }

    #[test]
    fn the_link_needs_the_larger_package() {
        // A chip between two takes 308 pins: more than the CABGA381's 205 I/O balls, fewer
        // than the CABGA756's 365; the same die, so the same 10 chips.
        let (d, input) = at_fmax("pipelined-normalizing");
        let c = on_85f(&input, d);
        assert_eq!(
            (c.chips, c.link_pins, c.link_fits),
            (10, Some(308), Some(false))
        );
        let big = device("ecp5-85f-bg756").unwrap();
        let c = chips(&input, &paper(), big, d, None, 0.9).unwrap();
        assert_eq!(
            (c.chips, c.link_pins, c.link_fits),
            (10, Some(308), Some(true))
        );
        // The multi-cycle design has no link: on the 25F its split counts chips only.
        let (m, input) = at_fmax("multicycle-normalizing");
        let c = chips(&input, &paper(), device("ecp5-25f").unwrap(), m, None, 0.9).unwrap();
        assert_eq!(
            (c.chips_per_pipeline, c.link_pins, c.link_fits),
            (3, None, None)
        );
    }

    #[test]
    fn the_version_without_normalization_ten_directional_lights() {
        // R = 10 directional (Table 3: no positional light), o = 3, 7 cycles an object (the
        // directional specular term) at 34.7 MHz: p = 7 · 3 · 30 · 10^6 / 34.7 · 10^6 = 18.16,
        // 19 pipelines; a pipeline 19,605 LUT4, 11,359 FF, 61 multipliers: 156 / 61 = 2.6, so
        // two a chip (the multipliers; LUT4 3.8, FF 6.6), ⌈19 / 2⌉ = 10 chips.
        let (d, input) = at_fmax("multicycle-simple");
        let input = CostInput {
            version: ProcessorVersion::Simple,
            directional: 10,
            positional: 0,
            ..input
        };
        let c = on_85f(&input, d);
        assert_eq!(c.model.pipelines_min, 19);
        assert!((c.pipeline.lut4 - 19_605.0).abs() < 1e-6);
        assert_eq!((c.per_chip, c.chips), (2, 10));
    }

    #[test]
    fn lookup_multipliers_ten_pairs() {
        // 20.9 MHz (the placed ten-pair pipeline's estimate): p = 39 · 30 / 20.9 = 55.98, 56
        // pipelines; 63,937 of 75,276 LUT4s and 104 of 156 multipliers: one a chip, 56 chips.
        let d = design("multicycle-normalizing-lm").unwrap();
        assert!(d.estimated);
        let input = CostInput {
            clock_mhz: d.fmax_mhz,
            ..CostInput::paper_example()
        };
        let c = on_85f(&input, d);
        assert_eq!(c.model.pipelines_min, 56);
        assert_eq!((c.per_chip, c.chips), (1, 56));
    }

    #[test]
    fn the_measured_segment_splits_by_whole_pairs() {
        // The segment of 3 pairs has 79,614 FF, over 0.9 · 83,640 = 75,276; less a pair of
        // the line (23,067 FF, (96,600 - 12,281) / 9 = 9,368.8 LUT4, 43 multipliers) it is
        // 56,547 FF, 22,325 LUT4, 96 multipliers: 2 pairs a chip, ⌈10 / 2⌉ = 5 chips a
        // pipeline. With every flip-flop (fill 1) still 2: the 3 pairs did not place.
        let (d, input) = at_fmax("pipelined-normalizing");
        let dev = device("ecp5-85f").unwrap();
        let c = chips(&input, &paper(), dev, d, None, 0.9).unwrap();
        assert_eq!(
            (c.chips_per_pipeline, c.segment_pairs, c.chips),
            (5, Some(2), 10)
        );
        let c = chips(&input, &paper(), dev, d, None, 1.0).unwrap();
        assert_eq!(
            (c.chips_per_pipeline, c.segment_pairs, c.chips),
            (5, Some(2), 10)
        );
        // Had it placed, 3 pairs a chip at fill 1: ⌈10 / 3⌉ = 4 chips.
        let mut placed = *d;
        placed.segment = d.segment.map(|s| Segment { places: true, ..s });
        let c = chips(&input, &paper(), dev, &placed, None, 1.0).unwrap();
        assert_eq!(
            (c.chips_per_pipeline, c.segment_pairs, c.chips),
            (4, Some(3), 8)
        );
        // Seven pairs at 90 %: ⌈7 / 2⌉ = 4.
        let seven = CostInput {
            directional: 4,
            positional: 3,
            ..input
        };
        let c = chips(&seven, &paper(), dev, d, None, 0.9).unwrap();
        assert_eq!((c.chips_per_pipeline, c.segment_pairs), (4, Some(2)));
        // On the 45F (not the segment's device) the line: 440 multipliers over 72 = 6.1, 7.
        let c = chips(&input, &paper(), device("ecp5-45f").unwrap(), d, None, 0.9).unwrap();
        assert_eq!((c.chips_per_pipeline, c.segment_pairs), (7, None));
    }

    #[test]
    fn small_pipelines_share_a_chip() {
        let (d, paper_input) = at_fmax("multicycle-normalizing");
        let input = CostInput {
            directional: 1,
            positional: 0,
            ..paper_input
        };
        let c = on_85f(&input, d);
        // 8,208 LUT4s and 9 multipliers a pipeline: 9 fit the 75,276 LUT4s of 90 % (9.17).
        assert_eq!(c.per_chip, 9);
        assert_eq!(c.chips, c.model.pipelines_min.div_ceil(9));
    }
}
