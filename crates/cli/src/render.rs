//! `proof render`: a scene (or the built-in demo) through the object stage, the shading stage
//! and the filter stage, into a PNG. See docs/render.md.

use crate::output::Outputs;
use anyhow::{bail, Context, Result};
use proof_filter::encode_png;
use proof_fixed::Profile;
use proof_render::{Frame, FrameStats, Options};
use proof_scene::{Encoding, Filter, Overrides, Scene, ShadingChoice};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// Negative numbers are values, not options (`--fps -1` is refused by range, not as an
/// unknown argument).
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The scene file (TOML); without one, the built-in demo.
    pub scene: Option<PathBuf>,
    /// The PNG to write (atomically: a failed render leaves any old file as it was; `-`:
    /// standard output).
    #[arg(short, long, default_value = "render.png")]
    pub output: PathBuf,
    /// Shading choice (overrides the scene's).
    #[arg(long, value_enum)]
    pub shading: Option<ShadingChoice>,
    /// Image size WIDTHxHEIGHT (overrides the scene's).
    #[arg(long, allow_hyphen_values = true)]
    pub size: Option<String>,
    /// Subsamples per pixel, 1 to 64 (overrides the scene's).
    #[arg(long)]
    pub samples: Option<u32>,
    /// Reconstruction filter (overrides the scene's).
    #[arg(long, value_enum)]
    pub filter: Option<Filter>,
    /// Write a linear 16-bit PNG instead of sRGB 8-bit.
    #[arg(long)]
    pub linear16: bool,
    /// Perspective-correct interpolation of N and P (PROOF interpolates in screen space).
    #[arg(long)]
    pub perspective: bool,
    /// Make no shadow polygons.
    #[arg(long)]
    pub no_shadows: bool,
    /// Number-format profile (name or file; overrides the scene's).
    #[arg(long)]
    pub profile: Option<String>,
    /// Record the command stream to this file (binary; text if it ends in .txt).
    #[arg(long)]
    pub stream: Option<PathBuf>,
    /// Print the stream's figures: objects per pixel, pixels covered, saturations.
    #[arg(long)]
    pub stats: bool,
    /// Print pixel X,Y's object list and each processor's I_in -> I_out.
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub pixel: Option<String>,
    /// The most memory the render may use, e.g. `2G`, `512M` (default: the machine's
    /// available memory); a render whose estimate exceeds it is refused before it starts.
    #[arg(long, value_name = "BYTES")]
    pub max_memory: Option<String>,
    /// Shade on the RTL: the frame's stream through Verilator models of the pipeline (every
    /// processor checked against the golden and timing models), its cycles reported.
    #[arg(long)]
    pub rtl: bool,
    /// With --rtl: the parallel pipelines p.
    #[arg(long, default_value_t = 1, requires = "rtl")]
    pub pipelines: usize,
    /// With --rtl: how pixels are dealt to the pipelines (pixels, scanlines, tiles, tiles:WxH).
    #[arg(long, default_value = "pixels", requires = "rtl")]
    pub deal: String,
}

/// A byte count with an optional binary suffix: `4096`, `512K`, `64M`, `2G`, `1T`.
pub fn parse_bytes(s: &str) -> Result<u64> {
    let t = s.trim();
    let (digits, shift) = match t.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => {
            let shift = match c.to_ascii_uppercase() {
                'K' => 10,
                'M' => 20,
                'G' => 30,
                'T' => 40,
                _ => bail!(
                    "--max-memory {s}: expected a number of bytes with an optional K, M, G or T"
                ),
            };
            (&t[..i], shift)
        }
        _ => (t, 0),
    };
    let n: u64 = digits.parse().ok().with_context(|| {
        format!("--max-memory {s}: expected a number of bytes with an optional K, M, G or T")
    })?;
    n.checked_mul(1u64 << shift)
        .filter(|&b| b > 0)
        .with_context(|| format!("--max-memory {s}: must lie in [1, {}] bytes", u64::MAX))
}

/// The machine's available memory (`MemAvailable` of /proc/meminfo), where known.
fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kb: u64 = text
        .lines()
        .find_map(|l| l.strip_prefix("MemAvailable:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    kb.checked_mul(1024)
}

/// A lower estimate of a render's memory, in bytes, from what it must hold whatever the scene
/// looks like: the meshes' source triangles, the frame's linear image (3 × f32 per pixel), the
/// encoded pixels (3 or 6 bytes), the filter stage's frame of surfaces for the neighbourhood
/// filters (an offset and at least one 24-byte entry per pixel), and the recorded stream
/// (at least a *new pixel* and one object per pixel).
pub fn memory_estimate(scene: &Scene, record: bool) -> u64 {
    let img = &scene.image;
    let pixels = img.width as u64 * img.height as u64;
    let mut per_pixel = 12 + 3;
    if img.encoding == Encoding::Linear16 {
        per_pixel += 3;
    }
    if img.filter != Filter::Box {
        per_pixel += 4 + 24;
    }
    if record {
        per_pixel += 2 * std::mem::size_of::<proof_stream::Command>() as u64;
    }
    // Source and screen triangles (positions, normals, material; vertices, depths, weights).
    let triangles: u64 = scene
        .objects
        .iter()
        .map(|o| o.mesh.triangles.len() as u64)
        .sum();
    pixels
        .saturating_mul(per_pixel)
        .saturating_add(triangles.saturating_mul(600))
}

/// Refuse a render whose [`memory_estimate`] exceeds the budget (`--max-memory`, else the
/// machine's available memory).
pub fn check_memory(scene: &Scene, record: bool, max: Option<&str>) -> Result<()> {
    let estimate = memory_estimate(scene, record);
    let (budget, from) = match max {
        Some(m) => (parse_bytes(m)?, "--max-memory"),
        None => match available_memory() {
            Some(b) => (b, "the available memory; set another with --max-memory"),
            None => return Ok(()),
        },
    };
    if estimate > budget {
        let mib = |b: u64| b as f64 / (1u64 << 20) as f64;
        bail!(
            "this render needs at least {estimate} bytes ({:.0} MiB: {}x{} pixels{}), more than the budget of {budget} bytes ({:.0} MiB, {from})",
            mib(estimate),
            scene.image.width,
            scene.image.height,
            if record { " and the recorded stream" } else { "" },
            mib(budget)
        );
    }
    Ok(())
}

pub fn parse_pair(s: &str, sep: char, what: &str) -> Result<(u32, u32)> {
    let bad = || {
        format!(
            "{what} {s}: expected A{sep}B with integers in [0, {}]",
            u32::MAX
        )
    };
    let (a, b) = s.split_once(sep).with_context(bad)?;
    Ok((
        a.trim().parse().ok().with_context(bad)?,
        b.trim().parse().ok().with_context(bad)?,
    ))
}

/// An override refused by the scene, named by its option (`--size 0x3: ...`).
pub fn override_error(e: proof_scene::OverrideError) -> anyhow::Error {
    match e {
        proof_scene::OverrideError::Frame(m) => anyhow::anyhow!("{m}"),
        option => anyhow::anyhow!("--{option}"),
    }
}

/// The scene's profile; one named by the scene is blamed on its `[shading] profile` line.
pub fn load_profile(scene: &Scene, from_command_line: bool) -> Result<Profile> {
    let name = &scene.shading.profile;
    Profile::load(name).map_err(|e| {
        let o = &scene.origin;
        match (from_command_line, o.profile) {
            (false, Some(line)) => anyhow::anyhow!("{}:{line}: shading.profile: {e}", o.file),
            _ => anyhow::anyhow!("profile `{name}`: {e}"),
        }
    })
}

/// A frame's refusal with the scene file and line of the part it names, and the profile.
pub fn frame_error(scene: &Scene, profile: &Profile, e: proof_render::FrameError) -> anyhow::Error {
    use proof_render::FrameError as F;
    let at = |field: &str| scene.origin.locate(scene, field);
    let p = if scene.shading.profile == profile.name {
        format!("profile `{}`", profile.name)
    } else {
        format!("profile `{}` from {}", profile.name, scene.shading.profile)
    };
    match e {
        F::Encode(e) | F::Lights(e) => anyhow::anyhow!("{}{e} ({p})", at(&e.field)),
        other => anyhow::anyhow!("{}{other} ({p})", at("")),
    }
}

/// The scene at `path` (the built-in demo without one), its warnings printed, with `--size`
/// and the other command-line `overrides` applied under the scene file's own checks.
pub fn scene_with(
    path: Option<&std::path::Path>,
    size: Option<&str>,
    overrides: Overrides,
) -> Result<Scene> {
    let mut scene = match path {
        Some(p) => Scene::load(p)?,
        None => Scene::demo()?,
    };
    for w in &scene.warnings {
        eprintln!("proof: warning: {w}");
    }
    let size = size.map(|s| parse_pair(s, 'x', "--size")).transpose()?;
    scene
        .apply(&Overrides { size, ..overrides })
        .map_err(override_error)?;
    Ok(scene)
}

pub fn run(a: Args) -> Result<()> {
    let start = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    // 1. The scene, with the command line's overrides.
    let scene = scene_with(
        a.scene.as_deref(),
        a.size.as_deref(),
        Overrides {
            choice: a.shading,
            samples: a.samples,
            filter: a.filter,
            linear16: a.linear16,
            perspective: a.perspective,
            profile: a.profile.clone(),
            ..Overrides::default()
        },
    )?;
    let pixel = a
        .pixel
        .as_deref()
        .map(|s| parse_pair(s, ',', "--pixel"))
        .transpose()?;
    if let Some((x, y)) = pixel {
        if x >= scene.image.width || y >= scene.image.height {
            bail!(
                "--pixel {x},{y} lies outside the {}x{} image",
                scene.image.width,
                scene.image.height
            );
        }
    }
    if a.output == std::path::Path::new("-") && (a.stats || pixel.is_some()) {
        bail!("-o - writes the PNG to standard output: --stats and --pixel would print into it");
    }
    check_memory(&scene, a.stream.is_some(), a.max_memory.as_deref())?;
    let choice = scene.shading.choice;
    let profile = load_profile(&scene, a.profile.is_some())?;

    // 2. Object stage set-up, and the stream's header and loading mode.
    let phase = |what: &str| {
        if std::env::var_os("PROOF_TIMING").is_some() {
            eprintln!("proof: {what}: {:.3} s", start.elapsed().as_secs_f64());
        }
    };
    phase("scene loaded");
    let frame = Frame::new(&scene, &profile, !a.no_shadows)
        .map_err(|e| frame_error(&scene, &profile, e))?;
    phase("object stage set up");

    // 3. Bands: object stage → shading stage, in parallel, in order (crates/render). --stats
    // shades on the golden model, which counts saturations.
    let bar = if terminal {
        indicatif::ProgressBar::new(frame.stage().bands() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} bands")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message("rendering");
    let deal = proof_timing::Deal::parse(&a.deal).map_err(|e| anyhow::anyhow!("--deal: {e}"))?;
    if a.rtl && !matches!(choice, ShadingChoice::Exact | ShadingChoice::Simple) {
        bail!(
            "--rtl shades exact or simple (the processors' fixed point), not {}",
            choice.name()
        );
    }
    let options = Options {
        golden: a.stats,
        record: a.stream.is_some() || a.rtl,
    };
    // 4. Filter stage (with the box filter, band by band as the bands are shaded), and the PNG.
    let shaded = frame.render(options, &|| bar.inc(1))?;
    bar.finish_and_clear();
    phase("object, shading and filter stages");
    let rtl_image = if a.rtl {
        let image = crate::rtl::render(&frame, &profile, &shaded.commands, a.pipelines, deal)?;
        println!(
            "rtl: the image is {} the shading path's",
            if image == shaded.image {
                "identical to"
            } else {
                "DIFFERENT from"
            }
        );
        Some(image)
    } else {
        None
    };
    let pixels = rtl_image.as_ref().unwrap_or(&shaded.image);
    let encoding = match scene.image.encoding {
        Encoding::Srgb8 => proof_filter::Encoding::Srgb8,
        Encoding::Linear16 => proof_filter::Encoding::Linear16,
    };
    // Every output is written before any is committed: a failed `--stream` leaves the PNG
    // as it was, and the other way round.
    let mut outputs = Outputs::default();
    outputs.stage(&a.output, |w| {
        encode_png(pixels, scene.image.width, scene.image.height, encoding, w)
            .with_context(|| format!("{}: PNG encoding failed", a.output.display()))
    })?;
    if let Some(path) = &a.stream {
        // The form follows the extension, as everywhere a stream is written (`.txt`: text).
        crate::stream_cmd::stage_commands(
            &mut outputs,
            path,
            crate::stream_cmd::form_of(path),
            frame.header(),
            shaded.commands.iter(),
        )?;
    }
    outputs.commit()?;
    let elapsed = start.elapsed().as_secs_f64();
    if terminal {
        eprintln!(
            "proof: {} {}x{}, {} subsamples, {} shading: {} in {elapsed:.2} s",
            a.scene
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| "demo".into()),
            scene.image.width,
            scene.image.height,
            scene.image.samples,
            choice.name(),
            a.output.display()
        );
    }
    let (stage, header) = (frame.stage(), frame.header());
    let FrameStats {
        covered,
        surfaces,
        shadows,
        max_surfaces: max_s,
        max_shadows: max_sh,
        saturations: sat,
    } = shaded.stats;
    // 5. --stats and --pixel.
    if a.stats {
        let c = covered.max(1) as f64;
        println!(
            "pixels covered: {covered} of {}",
            scene.image.width as u64 * scene.image.height as u64
        );
        println!(
            "surfaces per covered pixel: mean {:.3}, max {max_s}",
            surfaces as f64 / c
        );
        println!(
            "shadow polygons per covered pixel: mean {:.3}, max {max_sh}",
            shadows as f64 / c
        );
        // Table 5's o averages over every pixel of the frame (M); the stream's cost per pixel
        // that carries objects is the mean over covered pixels. Both, each named.
        let m = (scene.image.width as u64 * scene.image.height as u64).max(1) as f64;
        println!(
            "objects per covered pixel: mean {:.3}",
            (surfaces + shadows) as f64 / c
        );
        println!(
            "objects per pixel (Table 5's o, over all {} pixels): mean {:.3}",
            m as u64,
            (surfaces + shadows) as f64 / m
        );
        println!(
            "surface triangles on screen: {}; shadow-volume triangles: {}",
            stage.surface_triangles(),
            stage.shadow_triangles
        );
        println!(
            "lights: {} processor pairs + ambient; processors: {}",
            header.light_pairs,
            header.processors()
        );
        println!(
            "saturations: intensity {}, dot {}, vector {}, counter {}, attenuation {}",
            sat.intensity, sat.dot, sat.vector, sat.counter, sat.attenuation
        );
        println!(
            "SIMD level of the fast lanes: {} (detected: {})",
            frame.simd().level(),
            proof_fast::Simd::detected().level()
        );
        println!("time: {elapsed:.3} s");
    }
    if let Some((x, y)) = pixel {
        let trace = frame.trace(x, y).map_err(|e| anyhow::anyhow!("{e}"))?;
        print!("{trace}");
    }
    Ok(())
}
