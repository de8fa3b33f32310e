//! `proof simulate`: the cycle-accurate timing model of the shading stage on a recorded stream
//! (docs/timing.md). Per frame: the measured objects per pixel, the cycles of one pipeline, the
//! pipelines and processors needed for the frame rate at the profile's clock, set beside Table 5
//! with the measured `o`; with `--out DIR`, a per-pixel cycle heat map (PNG), a histogram of
//! objects per pixel, per-processor utilisation and the pipelines' finish times (SVG).

use crate::cost::{num, rounding_note};
use crate::output::Outputs;
use crate::plot::{self, Labels};
use crate::render;
use anyhow::{bail, Context, Result};
use proof_fixed::Profile;
use proof_scene::{Overrides, ShadingChoice};
use proof_stream::{Processor, ProcessorVersion, Stream};
use proof_timing::frame::Summary;
use proof_timing::{
    fewest_pipelines, simulate, table5, CostInput, CostModel, Deal, Feed, FrameReport, Report,
    SimConfig,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Negative numbers are values, not options (`--fps -1` is refused by range, not as an
/// unknown argument).
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// A scene to render first (as `proof render` does); without one and without --stream, the
    /// built-in demo.
    scene: Option<PathBuf>,
    /// A recorded command stream (binary or text form) instead of a scene.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["scene", "size", "samples", "shading", "no_shadows"])]
    stream: Option<PathBuf>,
    /// Image size WIDTHxHEIGHT of the scene's render (as `proof render --size`).
    #[arg(long, allow_hyphen_values = true)]
    size: Option<String>,
    /// Subsamples per pixel of the scene's render (as `proof render --samples`).
    #[arg(long)]
    samples: Option<u32>,
    /// Shading choice of the scene's render (`simple` records the processor without
    /// normalization; as `proof render --shading`).
    #[arg(long, value_enum)]
    shading: Option<ShadingChoice>,
    /// Render the scene without shadow polygons (as `proof render --no-shadows`).
    #[arg(long)]
    no_shadows: bool,
    /// Profile for the cycle counts instead of the one the stream's header names.
    #[arg(long)]
    profile: Option<String>,
    /// Parallel pipelines p: a number, or `auto` for the fewest that meet the frame rate.
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    pipelines: String,
    /// How pixels are dealt to the pipelines: pixels, scanlines, tiles (8x8) or tiles:WxH.
    #[arg(long, default_value = "pixels")]
    deal: String,
    /// Commands that may wait between two processors (0: the systolic hand-over).
    #[arg(long, default_value_t = 0)]
    buffer: usize,
    /// How the stream reaches a pipeline: saturated, beat, objects:N or pixels:N (N cycles apart).
    #[arg(long, default_value = "saturated")]
    feed: String,
    /// Frame rate to meet.
    #[arg(long, default_value_t = 30.0)]
    fps: f64,
    /// Directory for the pictures (created if missing).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

fn parse_feed(s: &str) -> Result<Feed> {
    let interval = |v: &str| -> Result<u64> {
        match v.parse::<u64>() {
            Ok(n) if n > 0 => Ok(n),
            _ => bail!("feed `{s}`: the interval must be a positive number of cycles"),
        }
    };
    Ok(match s {
        "saturated" => Feed::Saturated,
        "beat" => Feed::Beat,
        _ => {
            if let Some(v) = s.strip_prefix("objects:") {
                Feed::Objects(interval(v)?)
            } else if let Some(v) = s.strip_prefix("pixels:") {
                Feed::Pixels(interval(v)?)
            } else {
                bail!("unknown feed `{s}`: use saturated, beat, objects:N or pixels:N")
            }
        }
    })
}

/// The most pipelines simulated (Table 5's p is about 60 for the paper's example; each pipeline
/// keeps its own processors' state).
const MAX_PIPELINES: usize = 100_000;
/// The most processors simulated at once, all pipelines together (`p · (2·pairs + 1)`): each
/// keeps about 70 bytes of state, so this is under a GB however the two are combined.
const MAX_PROCESSORS: usize = 10_000_000;
/// The deepest buffer between two processors simulated.
const MAX_BUFFER: usize = 4096;

/// Record `a.scene`'s (or the built-in demo's) command stream in memory, with the scene
/// options `proof render` takes and every other value the scene's.
fn render_stream(a: &Args) -> Result<(Stream, Profile)> {
    let scene = render::scene_with(
        a.scene.as_deref(),
        a.size.as_deref(),
        Overrides {
            choice: a.shading,
            samples: a.samples,
            ..Overrides::default()
        },
    )?;
    render::check_memory(&scene, true, None)?;
    let profile = render::load_profile(&scene, false)?;
    let stream = proof_render::record_stream(&scene, &profile, !a.no_shadows)
        .map_err(|e| render::frame_error(&scene, &profile, e))?;
    Ok((stream, profile))
}

/// What the simulation found for one frame.
struct FrameResult<'a> {
    single: &'a FrameReport,
    parallel: &'a FrameReport,
    formula: Option<CostModel>,
}

pub fn run(a: Args) -> Result<()> {
    // Step 1: the configuration (checked before anything is rendered or read), then the stream:
    // recorded, or recorded now by rendering the scene.
    if !(a.fps.is_finite() && a.fps > 0.0) {
        bail!(
            "frame rate {}: must be a positive number of frames per second",
            a.fps
        );
    }
    if a.buffer > MAX_BUFFER {
        bail!(
            "--buffer {}: at most {MAX_BUFFER} commands may wait between two processors",
            a.buffer
        );
    }
    let deal = Deal::parse(&a.deal).map_err(anyhow::Error::msg)?;
    let feed = parse_feed(&a.feed)?;
    let fixed = match a.pipelines.as_str() {
        "auto" => None,
        s => match s.parse::<usize>() {
            Ok(p) if p > MAX_PIPELINES => {
                bail!("--pipelines {p}: at most {MAX_PIPELINES} pipelines can be simulated")
            }
            Ok(p) if p > 0 => Some(p),
            _ => bail!("--pipelines `{s}`: give a positive number or auto"),
        },
    };
    let cycle_profile = a.profile.as_deref().map(Profile::load).transpose()?;
    let (stream, stream_profile, label) = match &a.stream {
        Some(path) => {
            let (stream, profile) = proof_stream::read_file(path)?;
            (stream, profile, path.display().to_string())
        }
        None => {
            let (stream, profile) = render_stream(&a)?;
            let label = a
                .scene
                .as_ref()
                .map_or("demo".into(), |p| p.display().to_string());
            (stream, profile, label)
        }
    };
    let path = Path::new(&label);
    let profile = cycle_profile.unwrap_or(stream_profile);
    // Limits are checked together: pipelines times the processors of each.
    let per_pipeline = stream.header.processors();
    let most_pipelines = (MAX_PROCESSORS / per_pipeline).clamp(1, MAX_PIPELINES);
    if let Some(p) = fixed {
        if p > most_pipelines {
            bail!(
                "--pipelines {p}: {p} pipelines of {per_pipeline} processors ({} light pairs in {}) is {} processors, more than the {MAX_PROCESSORS} simulated at once (at most {most_pipelines} pipelines here)",
                stream.header.light_pairs,
                path.display(),
                p as u64 * per_pipeline as u64
            );
        }
    }
    let base = SimConfig {
        pipelines: 1,
        deal,
        buffer_depth: a.buffer,
        feed,
        record_pixels: false,
    };
    let budget = profile.timing.clock_mhz * 1e6 / a.fps;

    // Step 2: one pipeline, recording every pixel's cycles.
    let single = simulate(
        &stream,
        &profile.timing,
        &SimConfig {
            record_pixels: true,
            ..base
        },
    )?;
    if single.frames.is_empty() {
        bail!(
            "{}: the stream has no frame (no `new frame` command)",
            path.display()
        );
    }

    // Step 3: p pipelines: given, or the fewest whose every frame meets the frame rate.
    let (p, met) = match fixed {
        Some(p) => (p, None),
        None => {
            let (p, met) = fewest_pipelines(
                &stream,
                &profile.timing,
                &base,
                &single,
                budget,
                most_pipelines,
            )?;
            (p, Some(met))
        }
    };
    let parallel = simulate(
        &stream,
        &profile.timing,
        &SimConfig {
            pipelines: p,
            ..base
        },
    )?;

    // Step 4: Table 5 with the measured o of each frame.
    let results: Vec<FrameResult> = single
        .frames
        .iter()
        .zip(&parallel.frames)
        .map(|(s, par)| FrameResult {
            single: s,
            parallel: par,
            formula: formula(s, &stream, &profile, a.fps),
        })
        .collect();

    // Step 5: report and pictures.
    let ctx = Context_ {
        path,
        stream: &stream,
        profile: &profile,
        budget,
        fps: a.fps,
        p,
        met,
        config: &base,
    };
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the directory", dir.display()))?;
        // Every picture of every frame is written before any is committed.
        let mut o = Outputs::default();
        for r in &results {
            pictures(&mut o, dir, r, budget)?;
        }
        o.commit()?;
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json(&ctx, &single, &results))?
        );
    } else {
        print!("{}", text(&ctx, &single, &results));
    }
    Ok(())
}

struct Context_<'a> {
    path: &'a Path,
    stream: &'a Stream,
    profile: &'a Profile,
    budget: f64,
    fps: f64,
    p: usize,
    met: Option<bool>,
    config: &'a SimConfig,
}

/// Table 5 for a frame's pixels, lights and measured `o` (surfaces and shadow polygons).
fn formula(f: &FrameReport, stream: &Stream, profile: &Profile, fps: f64) -> Option<CostModel> {
    let (r, p, spot) = f.lights;
    let input = CostInput {
        pixels: f.pixels.max(1) as f64,
        fps,
        directional: r,
        positional: p,
        spot,
        local_viewer: f.local_viewer,
        objects: f.objects_mean(),
        clock_mhz: profile.timing.clock_mhz,
        version: stream.header.processor,
    };
    table5(&input, &profile.timing).ok()
}

fn version_name(v: ProcessorVersion) -> &'static str {
    match v {
        ProcessorVersion::Simple => "without normalization",
        ProcessorVersion::Normalizing => "including normalization",
    }
}

fn summary(s: &Summary) -> String {
    if s.count == 0 {
        "none".into()
    } else {
        format!("min {} / mean {} / max {}", s.min, num(s.mean(), 1), s.max)
    }
}

fn ms(cycles: f64, clock_mhz: f64) -> String {
    num(cycles / (clock_mhz * 1e3), 2)
}

fn text(c: &Context_, single: &Report, results: &[FrameResult]) -> String {
    let clock = c.profile.timing.clock_mhz;
    let h = &c.stream.header;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: processor {}, {} processors per pipeline, profile {} ({} MHz); feed {:?}, buffer depth {}",
        c.path.display(),
        version_name(h.processor),
        single.processors,
        c.profile.name,
        num(clock, 3),
        c.config.feed,
        c.config.buffer_depth
    );
    if let Some(setup) = &single.setup {
        let _ = writeln!(
            s,
            "loading before the first frame: {} commands, {} cycles",
            setup.loads, setup.cycles
        );
    }
    for r in results {
        let f = r.single;
        let par = r.parallel;
        let _ = writeln!(
            s,
            "\nframe {}: {} x {}, {} pixels, R = {}, P = {}{}{}",
            f.frame,
            f.width,
            f.height,
            f.pixels,
            f.lights.0,
            f.lights.1,
            match f.lights.2 {
                0 => String::new(),
                s => format!(", S = {s} (spot lights)"),
            },
            if f.local_viewer { ", local viewer" } else { "" }
        );
        let px = f.pixels.max(1) as f64;
        let _ = writeln!(
            s,
            "  objects per pixel o = {} (surfaces {}, shadow polygons {}); loading commands in the frame: {}",
            num(f.objects_mean(), 3),
            num(f.surfaces as f64 / px, 3),
            num(f.shadows as f64 / px, 3),
            f.loads
        );
        let _ = writeln!(
            s,
            "  one pipeline: {} cycles = {} ms; beat {} cycles; surface latency {} cycles",
            f.cycles,
            ms(f.cycles as f64, clock),
            f.beat,
            f.surface_latency
        );
        let _ = writeln!(s, "    time per pixel:   {}", summary(&f.pixel_time));
        let _ = writeln!(s, "    pixel latency:    {}", summary(&f.pixel_latency));
        let _ = writeln!(s, "    object latency:   {}", summary(&f.object_latency));
        let _ = writeln!(
            s,
            "    throughput time:  {} (Table 5's Δt_tp: its objects' latencies)",
            summary(&f.throughput_time)
        );
        match &r.formula {
            Some(m) => {
                let _ = writeln!(
                    s,
                    "  Table 5 with the measured o: Δt_pixel = {} = {} cycles, Δt_tp = {} = {} cycles; frame {} cycles; p = {} (≈ {}, {} suffice), L = {}",
                    m.pixel_formula(),
                    num(m.pixel_cycles, 2),
                    m.throughput_formula(),
                    num(m.throughput_cycles, 2),
                    num(m.pixel_cycles * f.pixels as f64, 0),
                    num(m.pipelines_exact, 3),
                    m.pipelines_paper,
                    m.pipelines_min,
                    m.processors_paper
                );
                let _ = writeln!(s, "    rounding: {}", rounding_note(m));
            }
            None => {
                let _ = writeln!(s, "  Table 5: not applicable to this frame");
            }
        }
        let finish: Vec<u64> = par.pipelines.iter().map(|p| p.finish).collect();
        let mean = finish.iter().sum::<u64>() as f64 / finish.len().max(1) as f64;
        let needed = match c.met {
            Some(true) => format!(
                "the fewest for {} frames/s ({} cycles a frame)",
                num(c.fps, 3),
                num(c.budget, 0)
            ),
            Some(false) => format!(
                "{} frames/s cannot be met even with {} pipelines (one per pixel, or the most simulated)",
                num(c.fps, 3),
                c.p
            ),
            None => "as given".into(),
        };
        let _ = writeln!(
            s,
            "  simulated: p = {} pipelines ({}), dealt by {}, {} processors: frame {} cycles = {} ms",
            c.p,
            needed,
            c.config.deal.name(),
            c.p * single.processors,
            par.cycles,
            ms(par.cycles as f64, clock)
        );
        let _ = writeln!(
            s,
            "    pipelines finish: min {} / mean {} / max {}; imbalance {}% (latest over mean)",
            finish.iter().min().unwrap_or(&0),
            num(mean, 1),
            finish.iter().max().unwrap_or(&0),
            num(par.imbalance() * 100.0, 2)
        );
        let _ = writeln!(
            s,
            "    processor  busy%   stalled%  idle%   (summed over the {} pipelines)",
            c.p
        );
        for i in 0..single.processors {
            let t = par.processor_total(i);
            let all = (t.busy + t.stalled + t.idle).max(1) as f64;
            let _ = writeln!(
                s,
                "    {:<9}  {:>6}  {:>8}  {:>6}",
                Processor::of(i).label(),
                num(100.0 * t.busy as f64 / all, 1),
                num(100.0 * t.stalled as f64 / all, 1),
                num(100.0 * t.idle as f64 / all, 1)
            );
        }
    }
    s
}

fn summary_json(s: &Summary) -> serde_json::Value {
    serde_json::json!({ "count": s.count, "min": s.min, "mean": s.mean(), "max": s.max })
}

fn json(c: &Context_, single: &Report, results: &[FrameResult]) -> serde_json::Value {
    let frames: Vec<_> = results
        .iter()
        .map(|r| {
            let f = r.single;
            let par = r.parallel;
            let processors: Vec<_> = (0..single.processors)
                .map(|i| {
                    let t = par.processor_total(i);
                    let one = f.processor_total(i);
                    serde_json::json!({
                        "processor": i,
                        "role": Processor::of(i).label(),
                        "one_pipeline": { "busy": one.busy, "stalled": one.stalled, "idle": one.idle },
                        "pipelines": { "busy": t.busy, "stalled": t.stalled, "idle": t.idle },
                    })
                })
                .collect();
            serde_json::json!({
                "frame": f.frame,
                "width": f.width,
                "height": f.height,
                "pixels": f.pixels,
                "surfaces": f.surfaces,
                "shadows": f.shadows,
                "loads": f.loads,
                "directional": f.lights.0,
                "positional": f.lights.1,
                "spot": f.lights.2,
                "local_viewer": f.local_viewer,
                "objects_per_pixel": f.objects_mean(),
                "objects_histogram": f.objects_per_pixel,
                "beat": f.beat,
                "surface_latency": f.surface_latency,
                "one_pipeline": {
                    "cycles": f.cycles,
                    "pixel_time": summary_json(&f.pixel_time),
                    "pixel_latency": summary_json(&f.pixel_latency),
                    "object_latency": summary_json(&f.object_latency),
                    "throughput_time": summary_json(&f.throughput_time),
                },
                "formula": r.formula.as_ref().map(|m| crate::cost::json(m, &c.profile.name)),
                "pipelines": {
                    "p": c.p,
                    "fewest_for_fps": c.met,
                    "processors": c.p * single.processors,
                    "cycles": par.cycles,
                    "finish": par.pipelines.iter().map(|p| p.finish).collect::<Vec<_>>(),
                    "imbalance": par.imbalance(),
                },
                "processors": processors,
            })
        })
        .collect();
    serde_json::json!({
        "stream": c.path.display().to_string(),
        "profile": c.profile.name,
        "version": c.stream.header.processor.name(),
        "processors_per_pipeline": single.processors,
        "clock_mhz": c.profile.timing.clock_mhz,
        "fps": c.fps,
        "frame_budget_cycles": c.budget,
        "deal": c.config.deal.name(),
        "buffer_depth": c.config.buffer_depth,
        "feed": format!("{:?}", c.config.feed),
        "setup_cycles": single.setup.as_ref().map(|s| s.cycles),
        "frames": frames,
    })
}

/// A colour ramp black → purple → orange → yellow for `t` in `[0, 1]`.
fn ramp(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [0.0, 0.0, 4.0],
        [87.0, 16.0, 110.0],
        [188.0, 55.0, 84.0],
        [249.0, 142.0, 9.0],
        [252.0, 255.0, 164.0],
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let mut c = [0u8; 3];
    for k in 0..3 {
        c[k] = (STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k])).round() as u8;
    }
    c
}

fn pictures(o: &mut Outputs, dir: &Path, r: &FrameResult, budget: f64) -> Result<()> {
    let f = r.single;
    let n = f.frame;
    // The per-pixel cycle heat map, scaled to the slowest pixel.
    if f.width > 0 && f.height > 0 && !f.pixel_cycles.is_empty() {
        let max = f.pixel_cycles.iter().copied().max().unwrap_or(0).max(1) as f64;
        let mut rgb = Vec::with_capacity(f.pixel_cycles.len() * 3);
        for &c in &f.pixel_cycles {
            rgb.extend_from_slice(&ramp(c as f64 / max));
        }
        o.stage(&dir.join(format!("frame-{n}-cycles.png")), |w| {
            use image::ImageEncoder;
            image::codecs::png::PngEncoder::new(w)
                .write_image(&rgb, f.width, f.height, image::ExtendedColorType::Rgb8)
                .context("PNG encoding failed")
        })?;
    }
    // Objects per pixel.
    let bars: Vec<(String, f64)> = f
        .objects_per_pixel
        .iter()
        .enumerate()
        .map(|(i, &c)| (i.to_string(), c as f64))
        .collect();
    let title = format!(
        "frame {n}: pixels by objects (surfaces + shadow polygons); mean o = {}",
        num(f.objects_mean(), 3)
    );
    let labels = Labels {
        title: &title,
        x: "objects",
        y: "pixels",
    };
    let svg = plot::bars(&labels, &bars, None)?;
    stage_svg(o, &dir.join(format!("frame-{n}-objects.svg")), svg)?;
    // Per-processor utilisation over the p pipelines.
    let par = r.parallel;
    let stacks: Vec<(String, Vec<f64>)> =
        (0..f.pipelines.first().map_or(0, |p| p.processors.len()))
            .map(|i| {
                let t = par.processor_total(i);
                let all = (t.busy + t.stalled + t.idle).max(1) as f64;
                let shares = [t.busy, t.stalled, t.idle].map(|c| c as f64 / all);
                (Processor::of(i).label(), shares.to_vec())
            })
            .collect();
    let title = format!(
        "frame {n}: each processor's cycles, summed over {} pipelines",
        par.pipelines.len()
    );
    let labels = Labels {
        title: &title,
        x: "processor",
        y: "share of the frame",
    };
    let svg = plot::stacked(&labels, &stacks, &plot::BUSY_STALLED_IDLE)?;
    stage_svg(o, &dir.join(format!("frame-{n}-utilisation.svg")), svg)?;
    // The pipelines' finish times against the frame's due time.
    let finish: Vec<(String, f64)> = par
        .pipelines
        .iter()
        .enumerate()
        .map(|(i, p)| (i.to_string(), p.finish as f64))
        .collect();
    let title = format!("frame {n}: finish of each pipeline (dashed: the frame's due time)");
    let labels = Labels {
        title: &title,
        x: "pipeline",
        y: "cycles",
    };
    let svg = plot::bars(&labels, &finish, Some(budget))?;
    stage_svg(o, &dir.join(format!("frame-{n}-pipelines.svg")), svg)
}

fn stage_svg(o: &mut Outputs, path: &Path, svg: String) -> Result<()> {
    o.stage(path, |w| Ok(w.write_all(svg.as_bytes())?))
}
