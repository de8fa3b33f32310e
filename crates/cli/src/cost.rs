//! `proof cost`: Table 5 (section 4) for any `M`, frame rate, `R`, `P`, `o`, `Δt` and processor
//! version, as a table or as JSON. With no options it is the paper's worked example.

use anyhow::{bail, Context, Result};
use proof_fixed::Profile;
use proof_stream::ProcessorVersion;
use proof_timing::cost::trim;
use proof_timing::device::{Design, Device};
use proof_timing::{table5, CostInput, CostModel};

/// Negative numbers are values, not options (`--fps -1` is refused by range, not as an
/// unknown argument).
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// M, pixels per frame: a count (1000000, 1e6, 1M = 10^6, 1Mi = 2^20) or WxH (1280x1024).
    #[arg(long, short = 'M', default_value = "1M", allow_hyphen_values = true)]
    pixels: String,
    /// Frames per second.
    #[arg(long, default_value_t = 30.0)]
    fps: f64,
    /// R, directional light sources.
    #[arg(long, short = 'R', default_value_t = 5)]
    directional: u32,
    /// P, positional light sources [default: 5, or 0 with --version simple].
    #[arg(long, short = 'P')]
    positional: Option<u32>,
    /// S, spot lights (past the paper: positional lights with a cone or attenuation).
    #[arg(long, short = 'S', default_value_t = 0)]
    spot: u32,
    /// Past the paper: a local viewer (E normalized per object in processor 0).
    #[arg(long)]
    local_viewer: bool,
    /// o, the average objects per pixel.
    #[arg(long, short = 'o', default_value_t = 3.0)]
    objects: f64,
    /// Clock of a processor in MHz (1/Δt) [default: the profile's, 20 in the paper].
    #[arg(long, conflicts_with = "cycle_ns")]
    clock_mhz: Option<f64>,
    /// Δt, the cycle time of a processor in ns (instead of --clock-mhz).
    #[arg(long)]
    cycle_ns: Option<f64>,
    /// Processor version: `simple` (without normalization) or `normalizing` (including it).
    #[arg(long, default_value = "normalizing")]
    version: String,
    /// Profile whose Table 4 cycle counts are used (name or .toml path).
    #[arg(long, default_value = "paper")]
    profile: String,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// An FPGA (ecp5-85f, ecp5-85f-bg756, ecp5-45f, ecp5-25f): print the chips the configuration takes with
    /// --design (docs/rtl.md "Chips for real time").
    #[arg(long, requires = "design")]
    device: Option<String>,
    /// A measured design (multicycle-normalizing, ...): its resources and fmax; the clock is
    /// its fmax unless --clock-mhz or --cycle-ns says otherwise.
    #[arg(long, requires = "device")]
    design: Option<String>,
    /// Pipelines per chip, instead of what the design's resources give.
    #[arg(long, requires = "device")]
    per_chip: Option<u32>,
    /// The share of a chip's LUT4s a design may use.
    #[arg(long, default_value_t = 0.9)]
    fill: f64,
    /// Write an SVG plot of chips for real time against light count, every measured design on
    /// the --device.
    #[arg(long, requires = "device")]
    plot: Option<std::path::PathBuf>,
}

/// `1000000`, `1e6`, `1M`, `1.5k`, `1Mi`, `1280x1024`.
pub fn parse_pixels(s: &str) -> Result<f64> {
    let bad = || format!("pixels `{s}`: write a count (1000000, 1e6, 1M, 1Mi) or WxH (1280x1024)");
    if let Some((w, h)) = s.split_once('x') {
        let w: u64 = w.trim().parse().with_context(bad)?;
        let h: u64 = h.trim().parse().with_context(bad)?;
        let m = w
            .checked_mul(h)
            .filter(|&m| m >= 1)
            .with_context(|| format!("pixels `{s}`: W × H must lie in [1, {}]", u64::MAX))?;
        return Ok(m as f64);
    }
    let (num, scale) = if let Some(n) = s.strip_suffix("Mi") {
        (n, (1u64 << 20) as f64)
    } else if let Some(n) = s.strip_suffix("Ki") {
        (n, 1024.0)
    } else if let Some(n) = s.strip_suffix(['M', 'm']) {
        (n, 1e6)
    } else if let Some(n) = s.strip_suffix(['k', 'K']) {
        (n, 1e3)
    } else {
        (s, 1.0)
    };
    let v: f64 = num.trim().parse().with_context(bad)?;
    let v = v * scale;
    if !(v.is_finite() && v >= 1.0) {
        bail!("{}: M must be at least 1 pixel", bad());
    }
    Ok(v.round())
}

pub fn parse_version(s: &str) -> Result<ProcessorVersion> {
    ProcessorVersion::from_name(s)
        .with_context(|| format!("unknown processor version `{s}`: use simple or normalizing"))
}

/// A figure with at most `decimals` decimals and no trailing zeros.
pub fn num(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

pub fn run(a: Args) -> Result<()> {
    // Step 1: the parameters, defaults from the paper and the profile.
    let profile = Profile::load(&a.profile)?;
    let version = parse_version(&a.version)?;
    let device = match &a.device {
        Some(n) => Some(proof_timing::device::device(n).with_context(|| {
            let names: Vec<_> = proof_timing::device::DEVICES
                .iter()
                .map(|d| d.name)
                .collect();
            format!("unknown device `{n}`: use one of {}", names.join(", "))
        })?),
        None => None,
    };
    let design = match &a.design {
        Some(n) => Some(proof_timing::device::design(n).with_context(|| {
            let names: Vec<_> = proof_timing::device::DESIGNS
                .iter()
                .map(|d| d.name)
                .collect();
            format!("unknown design `{n}`: use one of {}", names.join(", "))
        })?),
        None => None,
    };
    let clock_mhz = match (a.clock_mhz, a.cycle_ns) {
        (Some(c), _) => c,
        (None, Some(ns)) if ns > 0.0 && ns.is_finite() => 1e3 / ns,
        (None, Some(ns)) => bail!("cycle time {ns} ns: must be positive"),
        (None, None) => design.map_or(profile.timing.clock_mhz, |d| d.fmax_mhz),
    };
    let positional = a.positional.unwrap_or(match version {
        ProcessorVersion::Simple => 0,
        ProcessorVersion::Normalizing => 5,
    });
    let input = CostInput {
        pixels: parse_pixels(&a.pixels)?,
        fps: a.fps,
        directional: a.directional,
        positional,
        spot: a.spot,
        local_viewer: a.local_viewer,
        objects: a.objects,
        clock_mhz,
        version,
    };

    // Step 2: Table 5, with one cycle an object for a fully pipelined design.
    let timing = match design.map(|d| d.throughput) {
        Some(proof_timing::device::Throughput::OnePerCycle) => {
            proof_timing::pipelined::one_per_cycle(&profile.timing)
        }
        _ => profile.timing.clone(),
    };
    let m = table5(&input, &timing)?;
    // Step 3: with a device and a design, the chips.
    let chips = match (device, design) {
        (Some(dev), Some(d)) => Some(proof_timing::device::chips(
            &input,
            &profile.timing,
            dev,
            d,
            a.per_chip,
            a.fill,
        )?),
        _ => None,
    };
    if a.json {
        let mut v = json(&m, &profile.name);
        if let (Some(c), Some(dev), Some(d)) = (&chips, device, design) {
            v["chips"] = serde_json::json!({
                "device": dev.name,
                "design": d.name,
                "fmax_mhz": d.fmax_mhz,
                "estimated": d.estimated,
                "pipeline": { "lut4": c.pipeline.lut4, "ff": c.pipeline.ff, "multipliers": c.pipeline.multipliers },
                "pipelines_per_chip": c.per_chip,
                "chips_per_pipeline": c.chips_per_pipeline,
                "segment_pairs": c.segment_pairs,
                "chips": c.chips,
                "link_pins": c.link_pins,
                "io": dev.io,
                "link_fits": c.link_fits,
            });
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print!("{}", table(&m, &profile.name));
        if let (Some(c), Some(dev), Some(d)) = (&chips, device, design) {
            print!("{}", chips_text(c, dev, d, a.fill));
        }
    }
    if let (Some(path), Some(dev)) = (&a.plot, device) {
        plot(path, &input, &profile.timing, dev, a.fill)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn version_name(v: ProcessorVersion) -> &'static str {
    match v {
        ProcessorVersion::Simple => "processor without normalization",
        ProcessorVersion::Normalizing => "processor including normalization",
    }
}

/// How `p` is rounded, in words, with this configuration's numbers.
pub fn rounding_note(m: &CostModel) -> String {
    format!(
        "the paper quotes Δt_due to two significant figures ({} ns) and rounds p up to whole pipelines: \
         ⌈{} / {}⌉ = ⌈{}⌉ = {}; with the exact due time the quotient is {}, so {} pipelines suffice",
        num(m.due_ns_paper, 3),
        num(m.pixel_ns, 2),
        num(m.due_ns_paper, 3),
        num(m.pixel_ns / m.due_ns_paper, 2),
        m.pipelines_paper,
        num(m.pipelines_exact, 3),
        m.pipelines_min
    )
}

/// Table 5 as text.
pub fn table(m: &CostModel, profile: &str) -> String {
    let i = &m.input;
    let mut s = format!(
        "Table 5, {} (profile {profile})\nM = {} pixels, {} frames/s, R = {}, P = {}{}{}, o = {}, Δt = {} ns ({} MHz)\n\n",
        version_name(i.version),
        trim(i.pixels),
        trim(i.fps),
        i.directional,
        i.positional,
        if i.spot > 0 {
            format!(", S = {} (spot lights)", i.spot)
        } else {
            String::new()
        },
        if i.local_viewer { ", local viewer" } else { "" },
        trim(i.objects),
        num(m.cycle_ns, 3),
        num(i.clock_mhz, 3)
    );
    let rows = [
        (
            "maximum time per pixel",
            "Δt_pixel",
            m.pixel_formula(),
            format!(
                "{} ns ({} cycles)",
                num(m.pixel_ns, 2),
                num(m.pixel_cycles, 2)
            ),
        ),
        (
            "maximum throughput time per pipeline",
            "Δt_tp",
            m.throughput_formula(),
            format!(
                "{} ns ({} cycles)",
                num(m.throughput_ns, 2),
                num(m.throughput_cycles, 2)
            ),
        ),
        (
            "due time per pixel",
            "Δt_due",
            m.due_formula(),
            format!("{} ns (≈ {} ns)", num(m.due_ns, 3), num(m.due_ns_paper, 3)),
        ),
        (
            "number of parallel pipelines",
            "p",
            "Δt_pixel / Δt_due".to_string(),
            format!(
                "≈ {} (exact quotient {}; {} suffice)",
                m.pipelines_paper,
                num(m.pipelines_exact, 3),
                m.pipelines_min
            ),
        ),
        (
            "number of shading processors needed",
            "L",
            m.processors_formula().to_string(),
            format!(
                "{} = {} · {} ({} with p = {})",
                m.processors_paper,
                m.pipelines_paper,
                m.processors_per_pipeline,
                m.processors_min,
                m.pipelines_min
            ),
        ),
    ];
    s += &format!(
        "{:<38} {:<10} {:<26} {}\n",
        "quantity", "symbol", "formula", "value"
    );
    for (q, sym, f, v) in rows {
        s += &format!("{q:<38} {sym:<10} {f:<26} {v}\n");
    }
    s += &format!("\nRounding: {}.\n", rounding_note(m));
    s
}

/// Table 5 as JSON.
pub fn json(m: &CostModel, profile: &str) -> serde_json::Value {
    let i = &m.input;
    serde_json::json!({
        "profile": profile,
        "version": i.version.name(),
        "input": {
            "pixels": i.pixels,
            "fps": i.fps,
            "directional": i.directional,
            "positional": i.positional,
            "spot": i.spot,
            "local_viewer": i.local_viewer,
            "objects_per_pixel": i.objects,
            "clock_mhz": i.clock_mhz,
            "cycle_ns": m.cycle_ns,
        },
        "pixel": { "formula": m.pixel_formula(), "cycles": m.pixel_cycles, "ns": m.pixel_ns },
        "throughput": {
            "formula": m.throughput_formula(),
            "cycles": m.throughput_cycles,
            "ns": m.throughput_ns,
            "object_latency_cycles": m.object_latency,
        },
        "due": { "formula": m.due_formula(), "ns": m.due_ns, "ns_as_quoted": m.due_ns_paper },
        "pipelines": { "exact": m.pipelines_exact, "paper": m.pipelines_paper, "min": m.pipelines_min },
        "processors": {
            "formula": m.processors_formula(),
            "per_pipeline": m.processors_per_pipeline,
            "paper": m.processors_paper,
            "min": m.processors_min,
        },
        "rounding": rounding_note(m),
    })
}

/// `--device` / `--design`: the chips of the configuration (crates/timing device.rs).
pub fn chips_text(c: &proof_timing::device::Chips, dev: &Device, d: &Design, fill: f64) -> String {
    let m = &c.model;
    let fit = if c.per_chip >= 1 {
        format!("{} pipelines per chip", c.per_chip)
    } else if let Some(pairs) = c.segment_pairs {
        format!(
            "a pipeline over {} chips ({pairs} light pairs a chip, from the measured segment)",
            c.chips_per_pipeline
        )
    } else {
        format!("a pipeline over {} chips", c.chips_per_pipeline)
    };
    let link = match (c.link_pins, c.link_fits.zip(dev.io), d.link) {
        (Some(p), Some((fits, io)), Some(l)) => format!(
            "link: {p} pins a chip between two of the package's {io} I/O balls: {} ({})\n",
            if fits {
                "fits"
            } else {
                "DOES NOT FIT (a package with more balls, or 4:1 serialization)"
            },
            l.measured
        ),
        (Some(p), None, Some(l)) => format!(
            "link: {p} pins a chip between two; the package's I/O balls not measured ({})\n",
            l.measured
        ),
        _ => String::new(),
    };
    format!(
        "\nChips: {} pipelines of design {}{} ({}; figures: {})\n\
         on {} ({}: {} LUT4, {} multipliers; at most {} % of the LUT4s used)\n\
         a pipeline of {} light pairs: {} LUT4, {} FF, {} multipliers → {fit}\n\
         clock {} MHz: p = {} pipelines → {} chips\n{link}",
        m.pipelines_min,
        d.name,
        if d.estimated { " (ESTIMATE)" } else { "" },
        d.description,
        d.measured,
        dev.name,
        dev.description,
        dev.lut4,
        dev.multipliers,
        num(fill * 100.0, 1),
        m.input.directional + m.input.positional,
        num(c.pipeline.lut4, 0),
        num(c.pipeline.ff, 0),
        num(c.pipeline.multipliers, 0),
        num(m.input.clock_mhz, 3),
        m.pipelines_min,
        c.chips
    )
}

/// `--plot FILE.svg`: chips for real time against light count for every measured design on
/// `dev` (the configuration's M, frame rate and o; a normalizing design's lights half
/// positional, half directional, a simple design's all directional).
pub fn plot(
    path: &std::path::Path,
    base: &CostInput,
    timing: &proof_fixed::profile::Timing,
    dev: &Device,
    fill: f64,
) -> Result<()> {
    let lights: Vec<u32> = (1..=20).collect();
    let mut series = Vec::new();
    for d in proof_timing::device::DESIGNS {
        let mut pts = Vec::new();
        for &n in &lights {
            let (r, p) = match d.version {
                ProcessorVersion::Simple => (n, 0),
                ProcessorVersion::Normalizing => (n.div_ceil(2), n / 2),
            };
            let input = CostInput {
                directional: r,
                positional: p,
                clock_mhz: d.fmax_mhz,
                version: d.version,
                ..*base
            };
            let c = proof_timing::device::chips(&input, timing, dev, d, None, fill)?;
            pts.push((n, c.chips));
        }
        series.push((d, pts));
    }
    let title = format!(
        "{} chips for real time ({} pixels, {} frames/s, o = {}) against lights R + P",
        dev.name,
        trim(base.pixels),
        trim(base.fps),
        trim(base.objects)
    );
    let labels = crate::plot::Labels {
        title: &title,
        x: "lights R + P",
        y: "chips",
    };
    let series: Vec<(String, Vec<(u32, u64)>)> = series
        .into_iter()
        .map(|(d, pts)| (format!("{} ({} MHz)", d.name, num(d.fmax_mhz, 1)), pts))
        .collect();
    let s = crate::plot::lines(&labels, &series)?;
    std::fs::write(path, s).with_context(|| path.display().to_string())?;
    Ok(())
}
