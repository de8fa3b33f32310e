//! The fully pipelined design point (docs/rtl.md "The fully pipelined processor";
//! rtl/proof_pipelined_processor.sv): every processor takes a command in every cycle and hands
//! each on exactly its latency later, whatever the command (a surface of any light, a shadow
//! polygon, a load). Not the paper's multi-cycle processor of Table 4: the cycles per object are
//! 1, the latency of a processor is its register stages.
//!
//! With one command taken per cycle and no stall (the end of the pipeline takes every result,
//! as the last processor of [`crate::Pipeline`] does), command `k` enters processor 0 at
//!
//! ```text
//! start[k]    = max(available[k], start[k-1] + 1)
//! leave[i][k] = start[k] + latency[0] + ... + latency[i]
//! ```
//!
//! The stages of each role (processor 0 ambient, `2l-1` diffuse, `2l` specular), as the RTL has
//! them: the command registered (1), PREP (1), a normalization (9) where the version includes
//! normalization, the half vector's addition and second normalization (1 + 9) in a specular
//! processor including normalization, DOT (2) in a light processor, the exponent unit (10) in a
//! specular processor, TERM (2).

use proof_fixed::profile::Timing;
use proof_stream::ProcessorVersion;
use proof_stream::{Processor, Role};

/// Register stages of each part of a pipelined processor (rtl/proof_pipelined_processor.sv).
pub mod stages {
    /// The command's input register and PREP (`k·I`, the vector adders).
    pub const INPUT_AND_PREP: u32 = 2;
    /// proof_normalize_pipe.sv: squares, sum, leading one, mantissa, table read, its product,
    /// `1/sqrt`, `v·T`, rounding.
    pub const NORMALIZE: u32 = 9;
    /// The half vector's addition `E + normalize(P_p − P)`.
    pub const HALF_ADD: u32 = 1;
    /// `N·A`: the products, then the sum, clamp and rounding.
    pub const DOT: u32 = 2;
    /// proof_exponent_pipe.sv: leading one, log table (read, product), `lambda`, `m·lambda`,
    /// `y`, antilog table (read, product), value, shift.
    pub const EXPONENT: u32 = 10;
    /// TERM: `k I (N·A)^x`, then rounded, `+ I_in`, saturated.
    pub const TERM: u32 = 2;
}

/// The latency in cycles of processor `role` of `version`: 4, 6, 16 without normalization
/// (ambient, diffuse, specular), 13, 15, 35 including it.
pub fn latency(role: Role, version: ProcessorVersion) -> u32 {
    use stages::*;
    let norm = version == ProcessorVersion::Normalizing;
    let n = |b: bool| b as u32;
    let (dot, exp, half) = match role {
        Role::Ambient => (false, false, false),
        Role::Diffuse => (true, false, false),
        Role::Specular => (true, true, norm),
    };
    INPUT_AND_PREP
        + n(norm) * NORMALIZE
        + n(half) * (HALF_ADD + NORMALIZE)
        + n(dot) * DOT
        + n(exp) * EXPONENT
        + TERM
}

/// The latency of every processor of a pipeline of `light_pairs` pairs.
pub fn latencies(version: ProcessorVersion, light_pairs: u16) -> Vec<u32> {
    (0..2 * light_pairs as usize + 1)
        .map(|i| latency(Processor::of(i).role, version))
        .collect()
}

/// The inter-chip link's latency (rtl/proof_link_tx.sv, proof_link_rx.sv; docs/rtl.md "The
/// inter-chip link"): between the last processor of one chip and the first of the next, the
/// sending pins' DDR output registers (one clock edge) and the receiving pins' DDR input
/// registers (one more), two cycles beside the one register a processor hands on through on one
/// chip. Throughput is kept: a word a cycle.
pub const LINK_LATENCY: u32 = 2;

/// The latency of every processor of a pipeline of `light_pairs` pairs split over chips of
/// `chip_pairs` pairs (chip 0 the decoder, processor 0 and pairs `1..=chip_pairs`; chip `c > 0`
/// pairs `c·chip_pairs + 1 ..`) and chained through links of `link` cycles: the first processor
/// of every chip but the first takes its command `link` cycles later.
pub fn linked_latencies(
    version: ProcessorVersion,
    light_pairs: u16,
    chip_pairs: u16,
    link: u32,
) -> Vec<u32> {
    assert!(chip_pairs > 0, "a chip holds a pair at least");
    let per_chip = 2 * chip_pairs as usize;
    latencies(version, light_pairs)
        .into_iter()
        .enumerate()
        .map(|(i, l)| {
            let first_of_a_chip = i > 1 && (i - 1) % per_chip == 0;
            l + first_of_a_chip as u32 * link
        })
        .collect()
}

/// The cycles of Table 4 as the pipelined design has them for Table 5's throughput: every
/// object one cycle in every processor and no hand-over, so that `table5` gives
/// `Δt_pixel = 1·o·Δt` and the pipelines `p` at the design's clock. (Its `Δt_tp` then counts a
/// cycle a processor, not the pipeline's latency, which is [`Pipelined::latency`]: latency is
/// not throughput here.)
pub fn one_per_cycle(timing: &Timing) -> Timing {
    Timing {
        ambient: 1,
        ambient_normalize: 1,
        directional_diffuse: 1,
        directional_specular: 1,
        positional_diffuse: 1,
        positional_specular: 1,
        spot_diffuse: 1,
        spot_specular: 1,
        ambient_viewer: 1,
        directional_specular_viewer: 1,
        shadow: 1,
        handover: 0,
        load_word: 1,
        pass: 1,
        ..timing.clone()
    }
}

/// One pipeline of fully pipelined processors between two commands.
#[derive(Debug, Clone)]
pub struct Pipelined {
    /// `latency[0] + ... + latency[i]`: when a command leaves processor `i` after entering.
    prefix: Vec<u64>,
    /// When the last command entered processor 0 (`None`: none yet).
    last_start: Option<u64>,
}

impl Pipelined {
    /// An empty pipeline of processors with these latencies.
    pub fn new(latency: &[u32]) -> Pipelined {
        let mut sum = 0u64;
        let prefix = latency
            .iter()
            .map(|&l| {
                sum += l as u64;
                sum
            })
            .collect();
        Pipelined {
            prefix,
            last_start: None,
        }
    }

    /// Processors of the pipeline.
    pub fn processors(&self) -> usize {
        self.prefix.len()
    }

    /// The latency of the whole pipeline: a command's cycles from entering to leaving it.
    pub fn latency(&self) -> u64 {
        self.prefix.last().copied().unwrap_or(0)
    }

    /// Pass one command (any command that is not a marker) available at `available`: when it
    /// enters processor 0, and when it leaves each processor (`leave[i]`, written into `leave`).
    pub fn push(&mut self, available: u64, leave: &mut [u64]) -> u64 {
        assert_eq!(leave.len(), self.prefix.len(), "a leave time per processor");
        let start = match self.last_start {
            Some(s) => available.max(s + 1),
            None => available,
        };
        self.last_start = Some(start);
        for (l, p) in leave.iter_mut().zip(&self.prefix) {
            *l = start + p;
        }
        start
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latencies_of_the_roles() {
        let s = ProcessorVersion::Simple;
        let n = ProcessorVersion::Normalizing;
        assert_eq!(latencies(s, 1), vec![4, 6, 16]);
        assert_eq!(latencies(n, 2), vec![13, 15, 35, 15, 35]);
        // R = P = 5: 13 + 10 · 50 cycles from entering to leaving.
        assert_eq!(Pipelined::new(&latencies(n, 10)).latency(), 513);
    }

    #[test]
    fn linked_pipeline_of_five_chips() {
        let n = ProcessorVersion::Normalizing;
        let l = linked_latencies(n, 10, 2, LINK_LATENCY);
        // Chips: processors 0..=4, 5..=8, 9..=12, 13..=16, 17..=20; a link into 5, 9, 13, 17.
        let plain = latencies(n, 10);
        for i in 0..21 {
            let linked = [5, 9, 13, 17].contains(&i);
            assert_eq!(l[i], plain[i] + 2 * linked as u32, "processor {i}");
        }
        // 513 cycles on one chip, 4 links of 2 cycles more.
        assert_eq!(Pipelined::new(&l).latency(), 521);
        // One pair a chip: the version without normalization, R = 2, over 2 chips.
        let s = linked_latencies(ProcessorVersion::Simple, 2, 1, 2);
        assert_eq!(s, vec![4, 6, 16, 6 + 2, 16]);
    }

    #[test]
    fn one_command_per_cycle() {
        let mut p = Pipelined::new(&[4, 6, 16]);
        let mut leave = [0u64; 3];
        // Three commands waiting at 0 enter in cycles 0, 1, 2.
        for k in 0..3 {
            assert_eq!(p.push(0, &mut leave), k);
            assert_eq!(leave, [k + 4, k + 10, k + 26]);
        }
        // A command that arrives late enters when it arrives.
        assert_eq!(p.push(100, &mut leave), 100);
        assert_eq!(leave[2], 126);
    }
}
