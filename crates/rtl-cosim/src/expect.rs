//! What the RTL must do with a stream: the command words it is fed ([`crate::words`]) and, for
//! every surface, each processor's `I_out` (the golden model, `proof_shading`) and the cycle at
//! which it leaves that processor (the timing model, `proof_timing`, systolic hand-over: buffer
//! depth 0, the stream waiting at cycle 0). Files: `NAME.cmd` and `NAME.exp` (docs/rtl.md).

use crate::words::{marker_flag, pack, BusLayout};
use anyhow::{bail, Context, Result};
use proof_fixed::Profile;
use proof_shading::pipeline::{Pipeline, Step};
use proof_stream::{Command, Object, ProcessorVersion, Stream};
use proof_timing::{Cycles, Pipelined, TimedPipeline};
use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A deliberate error in the expectations, to show that the checker can fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mutation {
    None,
    /// Expect one cycle more of every directional specular term than the RTL's profile has.
    SpecularCycle,
    /// Expect one cycle less of every inter-chip link than the RTL has (a link of 1 cycle).
    LinkCycle,
}

/// Which processor design the expected cycles are of (docs/rtl.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Design {
    /// The paper's multi-cycle processor: Table 4's cycles, the systolic hand-over
    /// (`proof_timing::Pipeline`, buffer depth 0).
    #[default]
    Multicycle,
    /// The fully pipelined processor: a command per cycle, each processor a fixed latency
    /// (`proof_timing::Pipelined`; rtl/proof_pipelined_processor.sv).
    Pipelined,
    /// The fully pipelined processors split over chips of `chip_pairs` light pairs and chained
    /// through the inter-chip link (rtl/proof_linked_pipeline.sv): [`Design::Pipelined`] with
    /// the link's latency into the first processor of every chip but the first
    /// (`proof_timing::pipelined::linked_latencies`, `LINK_LATENCY`).
    Linked { chip_pairs: u16 },
}

impl Design {
    /// One command per cycle (the fully pipelined processors, linked or not).
    pub fn pipelined(self) -> bool {
        matches!(self, Design::Pipelined | Design::Linked { .. })
    }
}

/// What was written.
#[derive(Debug, Clone)]
pub struct Prepared {
    pub cmd: PathBuf,
    pub exp: PathBuf,
    pub commands: usize,
    pub surfaces: usize,
    pub processors: usize,
    /// The cycle at which the last surface leaves the pipeline.
    pub last_cycle: u64,
    /// With a drain ([`prepare_drained`]): the cycle the frame starts at, on an empty pipeline.
    pub frame_start: u64,
    /// The cycle at which the last command of any kind leaves the last processor.
    pub last_leave: u64,
}

/// [`prepare`], with the pipeline drained before command `drain` (a *new frame*): the test
/// bench holds that command back until every earlier one has left the last processor, and the
/// timing model starts the frame from empty pipelines at that cycle (`Prepared::frame_start`),
/// as crates/timing frame.rs times a frame.
pub fn prepare_drained(
    stream: &Stream,
    profile: &Profile,
    dir: &Path,
    name: &str,
    drain: usize,
) -> Result<Prepared> {
    prepare_design(
        stream,
        profile,
        dir,
        name,
        Mutation::None,
        Some(drain),
        Design::Multicycle,
    )
}

/// Write `dir/NAME.cmd` and `dir/NAME.exp` for `stream`.
pub fn prepare(
    stream: &Stream,
    profile: &Profile,
    dir: &Path,
    name: &str,
    mutation: Mutation,
) -> Result<Prepared> {
    prepare_design(
        stream,
        profile,
        dir,
        name,
        mutation,
        None,
        Design::Multicycle,
    )
}

/// The first light of `stream` past the paper's light model (a spot cone, distance attenuation
/// or a local viewer, docs/shading.md), as a message naming the command; `None` if it has none.
pub fn past_the_paper(stream: &Stream) -> Option<String> {
    stream
        .commands
        .iter()
        .enumerate()
        .find_map(|(i, c)| match c {
            Command::Define { slot, light } | Command::Redefine { slot, light }
                if light.has_factor() || light.viewer().is_some() =>
            {
                let what = if light.viewer().is_some() {
                    "a local viewer"
                } else {
                    "a spot cone or distance attenuation"
                };
                Some(format!(
                    "command {i} ({}) loads slot {slot} with {what}",
                    c.name()
                ))
            }
            _ => None,
        })
}

/// The refusal of the fully pipelined processors (rtl/proof_pipelined_processor.sv): they have
/// the paper's light model only, so a stream past it is refused rather than shaded wrongly.
pub fn check_design(stream: &Stream, design: Design) -> Result<()> {
    if let Design::Linked { chip_pairs } = design {
        // rtl/tb/proof_tb_top.sv links the normalizing pipeline only.
        if stream.header.processor != ProcessorVersion::Normalizing || chip_pairs == 0 {
            bail!("the linked pipeline is the version including normalization, a pair a chip at least");
        }
    }
    if design.pipelined() {
        if let Some(m) = past_the_paper(stream) {
            bail!(
                "the fully pipelined RTL (Pipelined = 1) has the paper's light model only: {m}; \
                 the multi-cycle processors (Pipelined = 0) shade it"
            );
        }
    }
    Ok(())
}

/// The refusal of the multi-cycle processors built with the paper's light model only
/// (`LightModel` = 0, rtl/proof_processor.sv: no factor path, reciprocal unit or local viewer;
/// its assertion `NoFactorWithoutLightModel`): a stream past it is refused rather than shaded
/// wrongly.
pub fn check_light_model(stream: &Stream, light_model: u8) -> Result<()> {
    if light_model == 0 {
        if let Some(m) = past_the_paper(stream) {
            bail!(
                "the RTL built with LightModel = 0 has the paper's light model only: {m}; \
                 LightModel = 1 shades it"
            );
        }
    }
    Ok(())
}

/// [`prepare`] (with a drain before command `drain` where given) for the processors of `design`.
pub fn prepare_design(
    stream: &Stream,
    profile: &Profile,
    dir: &Path,
    name: &str,
    mutation: Mutation,
    drain: Option<usize>,
    design: Design,
) -> Result<Prepared> {
    if profile.timing.marker != 0 {
        bail!("the RTL carries new frame / scanline / pixel as flags: profile timing.marker must be 0");
    }
    check_design(stream, design)?;
    std::fs::create_dir_all(dir)?;
    let layout = BusLayout::new(profile);
    let header = &stream.header;
    let n = header.processors();
    let mut timing = profile.timing.clone();
    if mutation == Mutation::SpecularCycle {
        timing.directional_specular += 1;
    }
    let mut cycles = Cycles::new(header, &timing);
    let mut check = TimedPipeline::new(cycles.handover(), 0);
    let handover: Vec<u64> = cycles.handover().iter().map(|&h| h as u64).collect();
    let mut leave = vec![0u64; n];
    // The pipelined design's latencies (the mutation: one cycle more in every specular one).
    let latency: Vec<u32> = match design {
        Design::Linked { chip_pairs } => {
            let link =
                proof_timing::pipelined::LINK_LATENCY - (mutation == Mutation::LinkCycle) as u32;
            proof_timing::pipelined::linked_latencies(
                header.processor,
                header.light_pairs,
                chip_pairs,
                link,
            )
        }
        _ => proof_timing::pipelined::latencies(header.processor, header.light_pairs),
    }
    .into_iter()
    .enumerate()
    .map(|(i, l)| {
        let specular = proof_stream::Processor::of(i).role == proof_stream::Role::Specular;
        l + (mutation == Mutation::SpecularCycle && specular) as u32
    })
    .collect();
    let mut pipelined = Pipelined::new(&latency);
    let mut golden = Pipeline::new(header, profile);
    let mut steps: Vec<Step> = Vec::with_capacity(n);

    let version = match header.processor {
        ProcessorVersion::Simple => "simple",
        ProcessorVersion::Normalizing => "normalizing",
    };
    let mut cmd = String::new();
    let mut exp = String::new();
    let _ = writeln!(
        cmd,
        "# proof-rtl-cosim commands 1 {} {version} {} {}",
        profile.name,
        header.light_pairs,
        layout.cmd_bits()
    );
    let _ = writeln!(
        exp,
        "# proof-rtl-cosim expected 1 {} {version} {} {}",
        profile.name, header.light_pairs, n
    );
    let (mut flags, mut commands, mut surfaces, mut last) = (0u64, 0usize, 0usize, 0u64);
    // The cycle the stream waits from (0, or the frame's start after a drain).
    let (mut base, mut frame_start, mut last_leave) = (0u64, 0u64, 0u64);
    for (index, c) in stream.commands.iter().enumerate() {
        if drain == Some(index) {
            // Every earlier command has left the last processor: the frame starts one cycle
            // later on an empty pipeline, the stream waiting from then on.
            base = leave[n - 1] + 1;
            frame_start = base;
            leave.iter_mut().for_each(|l| *l = base);
            check = TimedPipeline::new(cycles.handover(), 0);
            pipelined = Pipelined::new(&latency);
            let _ = writeln!(cmd, "D {base}");
        }
        // The golden model: every command, in order.
        steps.clear();
        let shaded = golden.command_traced(c, Some(&mut steps));
        // Markers become flags of the next command (no cycles: timing.marker = 0).
        let Some(word) = pack(c, flags, &layout) else {
            flags |= marker_flag(c);
            continue;
        };
        flags = 0;
        cmd.push_str(&word);
        cmd.push('\n');
        commands += 1;
        // The timing model's cycles of this command in each processor, then the systolic
        // recurrences of proof_timing::pipeline, keeping each processor's leave time.
        let cost = cycles
            .command(c)
            .map_err(|m| anyhow::anyhow!("command {index} ({}): {m}", c.name()))?
            .with_context(|| format!("command {index} costs no cycles"))?
            .to_vec();
        if design.pipelined() {
            // One command per cycle, each processor its latency (proof_timing::Pipelined).
            pipelined.push(base, &mut leave);
        } else {
            let mut arrive = base;
            for i in 0..n {
                let start = arrive.max(leave[i]);
                let finish = start + cost[i] as u64;
                leave[i] = if i + 1 < n {
                    finish.max(leave[i + 1])
                } else {
                    finish
                };
                if i + 1 < n {
                    arrive = leave[i] + handover[i + 1];
                }
            }
            let (_, out) = check.push(&cost, 0);
            assert_eq!(
                out + base,
                leave[n - 1],
                "the leave times agree with proof_timing::TimedPipeline"
            );
        }
        last_leave = leave[n - 1];
        if let (Some(s), Command::Object(Object::Surface(_))) = (shaded, c) {
            let _ = writeln!(
                exp,
                "S {surfaces} {index} {} {} {} {:x}",
                s.frame, s.x as i64 as i32, s.y as i64 as i32, s.tag
            );
            for (i, st) in steps.iter().enumerate() {
                let o = st.i_out;
                let _ = writeln!(
                    exp,
                    "P {i} {} {:x} {:x} {:x}",
                    leave[i], o[0].0, o[1].0, o[2].0
                );
            }
            surfaces += 1;
            last = leave[n - 1];
        }
    }
    let cmd_path = dir.join(format!("{name}.cmd"));
    let exp_path = dir.join(format!("{name}.exp"));
    std::fs::File::create(&cmd_path)?.write_all(cmd.as_bytes())?;
    std::fs::File::create(&exp_path)?.write_all(exp.as_bytes())?;
    Ok(Prepared {
        cmd: cmd_path,
        exp: exp_path,
        commands,
        surfaces,
        processors: n,
        last_cycle: last,
        frame_start,
        last_leave,
    })
}
