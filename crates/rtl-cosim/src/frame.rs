//! A whole frame through the RTL (`proof render --rtl`, docs/rtl.md "A frame rendered by the
//! RTL"): the frame's command stream dealt to `p` pipelines exactly as the timing model deals it
//! (crates/timing frame.rs: loads, *new frame* and *new scanline* to every pipeline, a pixel and
//! its objects to the pipeline of its [`Deal`]), each pipeline's share run through the Verilator
//! model of `proof_pipeline` (every processor's output checked against the golden model and
//! the timing model as in the co-simulation), and the surfaces the RTL puts out, with their
//! pixels, handed back for the filter stage. Each pipeline is loaded, drained, and then starts
//! the frame on empty processors at a known cycle, so that its cycles are the frame's as
//! `proof_timing::simulate` counts them.

use crate::expect::prepare_drained;
use crate::verilator::{self, Build};
use anyhow::{bail, Context, Result};
use proof_filter::{Entry, Resolved};
use proof_fixed::{Intensity, Profile};
use proof_render::Frame;
use proof_stream::{Command, Object, Stream};
use proof_timing::{simulate, Deal, SimConfig};
use std::path::Path;

/// One surface as the RTL put it out: its pixel, tag (the coverage mask) and `I_out`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Output {
    pub x: u32,
    pub y: u32,
    pub tag: u64,
    pub rgb: [u32; 3],
}

/// One pipeline's share of the frame.
#[derive(Debug, Clone)]
pub struct PipelineRun {
    /// Its surfaces in the order the RTL put them out.
    pub outputs: Vec<Output>,
    /// Commands it was fed (loading mode included).
    pub commands: usize,
    /// The frame's cycles in the RTL: from the frame's start on empty processors to the last
    /// surface leaving the last processor (the test bench checks every processor's leave cycle
    /// against the timing model, so this is also the timing model's figure).
    pub rtl_cycles: u64,
    /// The frame's cycles by `proof_timing::simulate` (`PipelineReport::finish`: the last
    /// command of any kind leaving, shadow polygons included).
    pub model_cycles: u64,
}

/// The frame's run.
#[derive(Debug, Clone)]
pub struct FrameRun {
    pub width: u32,
    pub height: u32,
    pub pipelines: Vec<PipelineRun>,
}

impl FrameRun {
    /// The frame's cycles in the RTL: the slowest pipeline.
    pub fn rtl_cycles(&self) -> u64 {
        self.pipelines
            .iter()
            .map(|p| p.rtl_cycles)
            .max()
            .unwrap_or(0)
    }
    /// The frame's cycles by the timing model (`FrameReport::cycles`).
    pub fn model_cycles(&self) -> u64 {
        self.pipelines
            .iter()
            .map(|p| p.model_cycles)
            .max()
            .unwrap_or(0)
    }
    /// The frame's image (linear RGB, row-major) from the RTL's surfaces: the filter stage of
    /// `frame` (the frame whose stream ran) over them, pixel by pixel.
    pub fn image(&self, frame: &Frame, profile: &Profile) -> Vec<[f32; 3]> {
        let (counts, outs) = self.by_pixel();
        let entries: Vec<Entry> = outs
            .iter()
            .map(|o| {
                let rgb = o.rgb.map(|v| Intensity(v).to_f64(&profile.formats) as f32);
                (rgb, o.tag)
            })
            .collect();
        let resolved = Resolved::from_bands(self.width, self.height, &[(&counts, &entries)]);
        frame.filter(&resolved)
    }

    /// Every surface, row-major by pixel and in stream order within a pixel: `counts[k]` of
    /// pixel `k`, then the surfaces.
    pub fn by_pixel(&self) -> (Vec<u32>, Vec<Output>) {
        let n = self.width as usize * self.height as usize;
        let mut counts = vec![0u32; n];
        for o in self.pipelines.iter().flat_map(|p| &p.outputs) {
            counts[o.y as usize * self.width as usize + o.x as usize] += 1;
        }
        let mut at: Vec<u32> = Vec::with_capacity(n + 1);
        let mut sum = 0;
        for c in &counts {
            at.push(sum);
            sum += c;
        }
        let mut out = vec![
            Output {
                x: 0,
                y: 0,
                tag: 0,
                rgb: [0; 3]
            };
            sum as usize
        ];
        for o in self.pipelines.iter().flat_map(|p| &p.outputs) {
            let k = o.y as usize * self.width as usize + o.x as usize;
            out[at[k] as usize] = *o;
            at[k] += 1;
        }
        (counts, out)
    }
}

/// One pipeline's commands: the stream's share, with the index of its *new frame* (where the
/// pipeline drains) and each surface's pixel.
struct Share {
    stream: Stream,
    frame_at: usize,
    pixels: Vec<(u32, u32)>,
}

/// Deal a one-frame stream to `p` pipelines by `deal` (crates/timing frame.rs's rule).
fn split(stream: &Stream, p: usize, deal: Deal) -> Result<(Vec<Share>, u32, u32)> {
    // The frame's size: the longest scanline and the scanlines.
    let (mut width, mut height, mut x, mut frames) = (0u32, 0u32, 0u32, 0usize);
    for c in &stream.commands {
        match c {
            Command::NewFrame => frames += 1,
            Command::NewScanline => (height, x) = (height + 1, 0),
            Command::NewPixel => (x, width) = (x + 1, width.max(x + 1)),
            _ => {}
        }
    }
    if frames != 1 {
        bail!("a frame through the RTL needs a stream of one frame (it has {frames})");
    }
    let mut shares: Vec<Share> = (0..p)
        .map(|_| Share {
            stream: Stream {
                header: stream.header.clone(),
                commands: Vec::new(),
            },
            frame_at: 0,
            pixels: Vec::new(),
        })
        .collect();
    let (mut y, mut x, mut j): (Option<u32>, Option<u32>, Option<usize>) = (None, None, None);
    for (index, c) in stream.commands.iter().enumerate() {
        match c {
            Command::Define { .. }
            | Command::Redefine { .. }
            | Command::Delete { .. }
            | Command::NewFrame
            | Command::NewScanline => {
                if let Command::NewScanline = c {
                    (y, x, j) = (Some(y.map_or(0, |y| y + 1)), None, None);
                }
                for s in &mut shares {
                    if let Command::NewFrame = c {
                        s.frame_at = s.stream.commands.len();
                    }
                    s.stream.commands.push(*c);
                }
            }
            Command::NewPixel => {
                let row = y.with_context(|| format!("command {index}: pixel before a scanline"))?;
                let col = x.map_or(0, |x| x + 1);
                x = Some(col);
                let k = deal.pipeline(col, row, width, p);
                j = Some(k);
                shares[k].stream.commands.push(*c);
            }
            Command::Object(o) => {
                let k = j.with_context(|| format!("command {index}: object before a pixel"))?;
                if let Object::Surface(_) = o {
                    shares[k].pixels.push((x.unwrap_or(0), y.unwrap_or(0)));
                }
                shares[k].stream.commands.push(*c);
            }
        }
    }
    Ok((shares, width, height))
}

/// Run the one-frame `stream` through `p` RTL pipelines of `build` (its pipeline of the
/// stream's version must have the stream's light pairs), dealt by `deal`; files go to `dir`.
/// Fails at the first mismatch of any processor against the golden or the timing model.
pub fn run(
    build: &Build,
    stream: &Stream,
    profile: &Profile,
    p: usize,
    deal: Deal,
    dir: &Path,
) -> Result<FrameRun> {
    let normalizing = stream.header.processor == proof_stream::ProcessorVersion::Normalizing;
    let pairs = if normalizing {
        build.normalizing_pairs
    } else {
        build.simple_pairs
    };
    if pairs != stream.header.light_pairs {
        bail!(
            "the RTL build has {pairs} light pairs, the stream {}",
            stream.header.light_pairs
        );
    }
    if p == 0 {
        bail!("the number of pipelines p must be at least 1");
    }
    if build.pipelined {
        crate::expect::check_design(stream, crate::expect::Design::Pipelined)?;
    }
    crate::expect::check_light_model(stream, build.light_model)?;
    // Step 1: the timing model's frame, and each pipeline's share of the stream.
    let config = SimConfig {
        pipelines: p,
        deal,
        ..SimConfig::default()
    };
    let report = simulate(stream, &profile.timing, &config)?;
    let frame = report.frames.first().context("the stream has no frame")?;
    let (shares, width, height) = split(stream, p, deal)?;
    std::fs::create_dir_all(dir)?;

    // Step 2: each share through the RTL, two at a time (two cores).
    let runs: Vec<Result<PipelineRun>> = std::thread::scope(|scope| {
        let mut done = Vec::new();
        for chunk in shares.chunks(2).enumerate() {
            let (c, group) = chunk;
            let handles: Vec<_> = group
                .iter()
                .enumerate()
                .map(|(i, share)| {
                    let j = 2 * c + i;
                    scope.spawn(move || run_share(build, share, profile, dir, j, normalizing))
                })
                .collect();
            done.extend(
                handles
                    .into_iter()
                    .map(|h| h.join().expect("a pipeline thread")),
            );
        }
        done
    });
    let mut pipelines = Vec::with_capacity(p);
    for (j, r) in runs.into_iter().enumerate() {
        let mut r = r.with_context(|| format!("pipeline {j}"))?;
        r.model_cycles = frame.pipelines[j].finish;
        pipelines.push(r);
    }
    Ok(FrameRun {
        width,
        height,
        pipelines,
    })
}

fn run_share(
    build: &Build,
    share: &Share,
    profile: &Profile,
    dir: &Path,
    j: usize,
    normalizing: bool,
) -> Result<PipelineRun> {
    let name = format!("frame-p{j}");
    let prep = prepare_drained(&share.stream, profile, dir, &name, share.frame_at)?;
    let out_path = dir.join(format!("{name}.out"));
    let r = verilator::run_to(build, &prep.cmd, &prep.exp, normalizing, Some(&out_path))?;
    if !r.passed {
        bail!("the RTL disagrees with the models: {}", r.output.trim());
    }
    let text = std::fs::read_to_string(&out_path)?;
    let mut outputs = Vec::with_capacity(share.pixels.len());
    let mut last = prep.frame_start;
    for (line, &(x, y)) in text.lines().zip(&share.pixels) {
        let f: Vec<u64> = line
            .split_whitespace()
            .enumerate()
            .map(|(i, v)| {
                if i == 0 {
                    v.parse::<u64>()
                } else {
                    u64::from_str_radix(v, 16)
                }
            })
            .collect::<std::result::Result<_, _>>()
            .with_context(|| format!("{}: `{line}`", out_path.display()))?;
        if f.len() != 5 {
            bail!("{}: `{line}`", out_path.display());
        }
        last = f[0];
        outputs.push(Output {
            x,
            y,
            tag: f[1],
            rgb: [f[2] as u32, f[3] as u32, f[4] as u32],
        });
    }
    if outputs.len() != share.pixels.len() {
        bail!(
            "the RTL put out {} surfaces of {}",
            outputs.len(),
            share.pixels.len()
        );
    }
    Ok(PipelineRun {
        outputs,
        commands: prep.commands,
        rtl_cycles: last - prep.frame_start,
        model_cycles: 0,
    })
}
