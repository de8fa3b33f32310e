//! `proof render`: a scene (or the built-in demo) through the object stage, the shading stage
//! and the filter stage, into a PNG. See docs/render.md.

use crate::output::write_atomic;
use anyhow::{bail, Context, Result};
use proof_filter::encode_png;
use proof_fixed::Profile;
use proof_render::{Frame, Options, Stats};
use proof_scene::{Encoding, Filter, Interpolation, Scene, ShadingChoice};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ChoiceArg {
    Exact,
    Simple,
    Float,
    Gouraud,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum FilterArg {
    Box,
    Tent,
    Mitchell,
}

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML); without one, the built-in demo.
    pub scene: Option<PathBuf>,
    /// The PNG to write (atomically: a failed render leaves any old file as it was).
    #[arg(short, long, default_value = "render.png")]
    pub output: PathBuf,
    /// Shading choice (overrides the scene's).
    #[arg(long, value_enum)]
    pub shading: Option<ChoiceArg>,
    /// Image size WIDTHxHEIGHT (overrides the scene's).
    #[arg(long)]
    pub size: Option<String>,
    /// Subsamples per pixel, 1 to 64 (overrides the scene's).
    #[arg(long)]
    pub samples: Option<u32>,
    /// Reconstruction filter (overrides the scene's).
    #[arg(long, value_enum)]
    pub filter: Option<FilterArg>,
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
    #[arg(long, value_name = "X,Y")]
    pub pixel: Option<String>,
}

fn parse_pair(s: &str, sep: char, what: &str) -> Result<(u32, u32)> {
    let (a, b) = s
        .split_once(sep)
        .with_context(|| format!("{what} `{s}`: expected A{sep}B"))?;
    Ok((
        a.trim().parse().with_context(|| format!("{what} `{s}`"))?,
        b.trim().parse().with_context(|| format!("{what} `{s}`"))?,
    ))
}

pub fn run(a: Args) -> Result<()> {
    let start = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    // 1. The scene, with the command line's overrides.
    let mut scene = match &a.scene {
        Some(p) => Scene::load(p)?,
        None => Scene::demo()?,
    };
    for w in &scene.warnings {
        eprintln!("proof: warning: {w}");
    }
    if let Some(c) = a.shading {
        scene.shading.choice = match c {
            ChoiceArg::Exact => ShadingChoice::Exact,
            ChoiceArg::Simple => ShadingChoice::Simple,
            ChoiceArg::Float => ShadingChoice::Float,
            ChoiceArg::Gouraud => ShadingChoice::Gouraud,
        };
    }
    if let Some(s) = &a.size {
        let (w, h) = parse_pair(s, 'x', "--size")?;
        if !(1..=proof_scene::MAX_SIDE).contains(&w) || !(1..=proof_scene::MAX_SIDE).contains(&h) {
            bail!(
                "--size {s}: each side must lie in [1, {}]",
                proof_scene::MAX_SIDE
            );
        }
        (scene.image.width, scene.image.height) = (w, h);
    }
    if let Some(n) = a.samples {
        if !(1..=proof_scene::MAX_SAMPLES).contains(&n) {
            bail!(
                "--samples {n}: must lie in [1, {}]",
                proof_scene::MAX_SAMPLES
            );
        }
        scene.image.samples = n;
    }
    let img = &scene.image;
    if img.width as u64 * img.height as u64 * img.samples as u64 > proof_scene::MAX_FRAME_SAMPLES {
        bail!(
            "{}x{} with {} subsamples exceeds {} subsamples per frame",
            img.width,
            img.height,
            img.samples,
            proof_scene::MAX_FRAME_SAMPLES
        );
    }
    if let Some(f) = a.filter {
        scene.image.filter = match f {
            FilterArg::Box => Filter::Box,
            FilterArg::Tent => Filter::Tent,
            FilterArg::Mitchell => Filter::Mitchell,
        };
    }
    if a.linear16 {
        scene.image.encoding = Encoding::Linear16;
    }
    if a.perspective {
        scene.shading.interpolation = Interpolation::Perspective;
    }
    if let Some(p) = &a.profile {
        scene.shading.profile = p.clone();
    }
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
    let choice = scene.shading.choice;
    let profile = Profile::load(&scene.shading.profile)
        .with_context(|| format!("profile `{}`", scene.shading.profile))?;

    // 2. Object stage set-up, and the stream's header and loading mode.
    let phase = |what: &str| {
        if std::env::var_os("PROOF_TIMING").is_some() {
            eprintln!("proof: {what}: {:.3} s", start.elapsed().as_secs_f64());
        }
    };
    phase("scene loaded");
    let frame = Frame::new(&scene, &profile, !a.no_shadows)?;
    phase("object stage set up");

    // 3. Bands: object stage → shading stage, in parallel, in order (crates/render). --stats
    // shades on the golden model, which counts saturations.
    let bar = if terminal {
        indicatif::ProgressBar::new(frame.stage.bands() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} bands")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message("rendering");
    let options = Options {
        golden: a.stats,
        record: a.stream.is_some(),
    };
    // 4. Filter stage (with the box filter, band by band as the bands are shaded), and the PNG.
    let shaded = frame.render(options, &|| bar.inc(1))?;
    bar.finish_and_clear();
    phase("object, shading and filter stages");
    let pixels = &shaded.image;
    let encoding = match scene.image.encoding {
        Encoding::Srgb8 => proof_filter::Encoding::Srgb8,
        Encoding::Linear16 => proof_filter::Encoding::Linear16,
    };
    write_atomic(&a.output, |w| {
        encode_png(pixels, scene.image.width, scene.image.height, encoding, w)
            .with_context(|| format!("{}: PNG encoding failed", a.output.display()))
    })?;
    if let Some(path) = &a.stream {
        // The form follows the extension, as everywhere a stream is written (`.txt`: text).
        crate::stream_cmd::write_commands(
            path,
            crate::stream_cmd::form_of(path),
            &frame.enc.header,
            shaded.commands.iter(),
        )?;
    }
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
    let (stage, enc) = (&frame.stage, &frame.enc);
    let Stats {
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
        println!(
            "objects per covered pixel (o): mean {:.3}",
            (surfaces + shadows) as f64 / c
        );
        println!(
            "surface triangles on screen: {}; shadow-volume triangles: {}",
            stage.surface_triangles(),
            stage.shadow_triangles
        );
        println!(
            "lights: {} processor pairs + ambient; processors: {}",
            enc.header.light_pairs,
            enc.header.processors()
        );
        println!(
            "saturations: intensity {}, dot {}, vector {}, counter {}",
            sat.intensity, sat.dot, sat.vector, sat.counter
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
