//! `proof accuracy`: the measured error distribution of the golden model against the f64
//! reference (max, 99.9th percentile, mean, in LSB of the intensity bus) on seeded random
//! inputs, per profile and processor version. `docs/accuracy.md` is written from its output.

use anyhow::{anyhow, bail, Result};
use proof_fixed::Profile;
use proof_reference::accuracy::{distribution, sample, Config};
use proof_stream::{Highlight, ProcessorVersion};

/// Negative numbers are values, not options (`--fps -1` is refused by range, not as an
/// unknown argument).
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Profiles to measure (built-in names or .toml paths).
    #[arg(long, value_delimiter = ',', default_value = "paper,wide,narrow")]
    profiles: Vec<String>,
    /// Random surfaces per profile and version.
    #[arg(long, default_value_t = 100_000)]
    samples: usize,
    /// Seed of the random inputs (printed with the results).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Directional lights R.
    #[arg(long, default_value_t = 5)]
    directional: usize,
    /// Positional lights P (the normalizing version only).
    #[arg(long, default_value_t = 5)]
    positional: usize,
    /// Range of the highlight exponent m, `LO..HI` inclusive (default 1..128, or up to the
    /// largest m a profile's `exponent_bits` hold, whichever is less).
    #[arg(long, allow_hyphen_values = true)]
    m: Option<String>,
    /// Use the true half vector for positional lights instead of equation (3) as printed.
    #[arg(long)]
    half_vector: bool,
    /// Past the paper: how many of the positional lights are spot lights (the normalizing
    /// version only).
    #[arg(long, default_value_t = 0)]
    spot: usize,
    /// Past the paper: every positional and spot light with distance attenuation.
    #[arg(long)]
    attenuation: bool,
    /// Past the paper: a local viewer (needs --half-vector).
    #[arg(long)]
    local_viewer: bool,
}

/// The most surfaces times processors one run shades (each surface passes every processor of
/// its pipeline): about a minute of the golden model.
pub const MAX_WORK: u64 = 200_000_000;

/// The largest `m` a profile's exponent format holds (`exponent_bits` bits, section 3.1).
fn max_m(profile: &Profile) -> u32 {
    ((1u64 << profile.formats.exponent_bits) - 1).min(u32::MAX as u64) as u32
}

pub fn run(args: Args) -> Result<()> {
    let m_range = match &args.m {
        None => None,
        Some(m) => Some(
            m.split_once("..")
                .and_then(|(a, b)| Some((a.parse::<u32>().ok()?, b.parse::<u32>().ok()?)))
                .filter(|(a, b)| a <= b)
                .ok_or_else(|| anyhow!("--m {m}: expected LO..HI with integers 0 <= LO <= HI"))?,
        ),
    };
    if args.samples == 0 {
        bail!("--samples 0: at least one sample is needed");
    }
    if args.spot > args.positional {
        bail!(
            "--spot {}: the spot lights are some of the --positional {} lights",
            args.spot,
            args.positional
        );
    }
    if args.local_viewer && !args.half_vector {
        bail!("--local-viewer: a local viewer takes the half vector (add --half-vector); equation (3)'s printed E + P_p - P needs a constant E");
    }
    let lights = args.directional as u64 + args.positional as u64;
    if lights > u16::MAX as u64 {
        bail!(
            "--directional {} --positional {}: {lights} lights, more than the stream's {} processor pairs",
            args.directional,
            args.positional,
            u16::MAX
        );
    }
    // Two rows (processor versions) per profile, each surface through 2·lights + 1 processors.
    let rows = 2 * args.profiles.len() as u64;
    let work = (args.samples as u64)
        .saturating_mul(2 * lights + 1)
        .saturating_mul(rows);
    if work > MAX_WORK {
        bail!(
            "--samples {} with {lights} lights over {rows} rows: {work} surface-processor steps, more than the {MAX_WORK} this command allows (fewer samples, lights or profiles)",
            args.samples
        );
    }
    // Every profile is loaded and its m range checked before anything is printed.
    let mut profiles = Vec::new();
    for name in &args.profiles {
        let profile = Profile::load(name).map_err(|e| anyhow!("{e}"))?;
        let top = max_m(&profile);
        let (lo, hi) = match m_range {
            Some((lo, hi)) if hi > top => bail!(
                "--m {lo}..{hi}: profile `{}` has exponent_bits = {}, so m must lie in [0, {top}]",
                profile.name,
                profile.formats.exponent_bits
            ),
            Some(r) => r,
            None => (1, 128.min(top)),
        };
        profiles.push((profile, lo, hi));
    }
    // The tables' own error over every input, then the error of the whole datapath.
    println!("| profile | table | segments | interpolation | max error (LSB of 2^-frac_bits) | storage bits |");
    println!("|---|---|---:|---|---:|---:|");
    for (profile, _, _) in &profiles {
        let u = proof_fixed::Units::new(profile);
        for t in [
            &u.exponent.log,
            &u.exponent.exp,
            &u.rsqrt.even,
            &u.rsqrt.odd,
            &u.attenuation.reciprocal,
        ] {
            println!(
                "| {} | {} | {} | {} | {:.2} (2^-{}) | {} |",
                profile.name,
                t.function.name(),
                t.base.len(),
                if t.interpolation { "linear" } else { "none" },
                t.max_error_lsb(),
                t.frac_bits,
                t.storage_bits()
            );
        }
    }
    println!();
    // One range for all profiles, as before, unless a profile's exponent format cuts it.
    let mut ranges: Vec<String> = profiles
        .iter()
        .map(|(p, lo, hi)| format!("[{lo}, {hi}] ({})", p.name))
        .collect();
    if let Some((_, lo, hi)) = profiles.first() {
        if profiles.iter().all(|(_, l, h)| (l, h) == (lo, hi)) {
            ranges = vec![format!("[{lo}, {hi}]")];
        }
    }
    println!(
        "seed {}, {} samples per row, R = {}, P = {}{}, m in {}",
        args.seed,
        args.samples,
        args.directional,
        args.positional,
        [
            (args.spot > 0).then(|| format!(" ({} spot)", args.spot)),
            args.attenuation.then(|| ", attenuated".to_string()),
            args.local_viewer
                .then(|| ", local viewer (normalizing only)".to_string()),
        ]
        .into_iter()
        .flatten()
        .collect::<String>(),
        ranges.join(", ")
    );
    println!();
    println!("| profile | processor | channels | max (LSB) | 99.9% (LSB) | 99% (LSB) | mean (LSB) | LSB |");
    println!("|---|---|---:|---:|---:|---:|---:|---|");
    for (profile, lo, hi) in &profiles {
        let (lo, hi) = (*lo, *hi);
        for processor in [ProcessorVersion::Simple, ProcessorVersion::Normalizing] {
            let cfg = Config {
                profile: profile.clone(),
                processor,
                highlight: if args.half_vector {
                    Highlight::Half
                } else {
                    Highlight::Printed
                },
                directional: args.directional,
                positional: if processor == ProcessorVersion::Normalizing {
                    args.positional
                } else {
                    0
                },
                m: (lo, hi),
                samples: args.samples,
                seed: args.seed,
                batch: 100,
                // The simple version has the paper's light model only (no normalized L or E).
                spot: if processor == ProcessorVersion::Normalizing {
                    args.spot
                } else {
                    0
                },
                attenuated: args.attenuation && processor == ProcessorVersion::Normalizing,
                local_viewer: args.local_viewer && processor == ProcessorVersion::Normalizing,
            };
            let d = distribution(&sample(&cfg), profile);
            println!(
                "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.3} | 2^-{} |",
                profile.name,
                processor.name(),
                d.channels,
                d.max,
                d.p999,
                d.p99,
                d.mean,
                profile.formats.intensity_bits
            );
        }
    }
    Ok(())
}
