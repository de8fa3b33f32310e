//! Building the Verilator model of rtl/tb/proof_tb_top.sv for a profile and running the test
//! bench on prepared files. One build holds both processor versions (one compile per profile).

use anyhow::{bail, Context, Result};
use proof_fixed::Profile;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository root (this crate lives in crates/rtl-cosim).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("repository root")
}

/// Whether `verilator` is on the PATH.
pub fn available() -> bool {
    Command::new("verilator")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// The RTL sources of the design (not the test bench), in the order of the one file list
/// `rtl/proof.f` that every flow reads.
pub fn design_sources(root: &Path) -> Vec<PathBuf> {
    file_list(root, "proof.f")
}

/// The simulation-only sources, after the design's: behavioural models of the vendor
/// primitives the design instantiates (the inter-chip link's ECP5 DDR I/O), listed in
/// `rtl/sim.f`; the synthesis never reads them.
pub fn sim_sources(root: &Path) -> Vec<PathBuf> {
    file_list(root, "sim.f")
}

/// The files a list under `rtl/` names, in its order (`//` comments and blank lines skipped).
fn file_list(root: &Path, name: &str) -> Vec<PathBuf> {
    let list = root.join("rtl").join(name);
    let text = std::fs::read_to_string(&list).unwrap_or_else(|e| panic!("rtl/{name}: {e}"));
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("//"))
        .map(|f| root.join("rtl").join(f))
        .collect()
}

/// A built test bench.
#[derive(Debug, Clone)]
pub struct Build {
    pub binary: PathBuf,
    pub tables: PathBuf,
    pub simple_pairs: u16,
    pub normalizing_pairs: u16,
    /// The processors' `LookupMuls` (rtl/proof_processor.sv): the table interpolations on
    /// multipliers of their own instead of the shared bank.
    pub lookup_muls: bool,
    /// The pipelines' `ReadyLookahead` (rtl/proof_pipeline.sv): every processor's ready from a
    /// parallel-prefix network instead of a chain.
    pub ready_lookahead: bool,
    /// The pipelines' `Pipelined` (rtl/proof_pipeline.sv): fully pipelined processors
    /// (rtl/proof_pipelined_processor.sv), a command per cycle; its expectations come from
    /// [`crate::expect::Design::Pipelined`].
    pub pipelined: bool,
    /// The processors' `LightModel` (rtl/proof_processor.sv): 0 the paper's light model (a
    /// stream past it is refused: [`crate::expect::check_light_model`]), 1 past it (spot
    /// cones, distance attenuation, a local viewer).
    pub light_model: u8,
    /// With `pipelined`: the light pairs a chip of the linked pipeline holds (the test bench's
    /// `ChipPairs`, rtl/proof_linked_pipeline.sv: the normalizing pipeline split over chips and
    /// chained through the inter-chip link, run by [`run_linked`]); 0: none built.
    pub chip_pairs: u16,
}

/// Generate the tables of `profile` into `dir/tables` and build the test bench into `dir/obj`
/// with pipelines of `simple_pairs` and `normalizing_pairs` light pairs.
pub fn build(
    profile: &Profile,
    dir: &Path,
    simple_pairs: u16,
    normalizing_pairs: u16,
) -> Result<Build> {
    build_variant(profile, dir, simple_pairs, normalizing_pairs, false, false)
}

/// [`build`] of the processors with `LightModel` = `light_model` (0: the paper's light model,
/// without the hardware past it; 1: past it, as [`build`]).
pub fn build_light_model(
    profile: &Profile,
    dir: &Path,
    simple_pairs: u16,
    normalizing_pairs: u16,
    light_model: u8,
) -> Result<Build> {
    build_inner(
        profile,
        dir,
        simple_pairs,
        normalizing_pairs,
        Params {
            light_model,
            ..Params::default()
        },
    )
}

/// [`build`] of the processors with `LookupMuls` = `lookup_muls` and the pipelines with
/// `ReadyLookahead` = `ready_lookahead`.
pub fn build_variant(
    profile: &Profile,
    dir: &Path,
    simple_pairs: u16,
    normalizing_pairs: u16,
    lookup_muls: bool,
    ready_lookahead: bool,
) -> Result<Build> {
    build_inner(
        profile,
        dir,
        simple_pairs,
        normalizing_pairs,
        Params {
            lookup_muls,
            ready_lookahead,
            ..Params::default()
        },
    )
}

/// [`build`] of the fully pipelined processors (`Pipelined` = 1 in both pipelines) with, beside
/// them, the normalizing one split over chips of `chip_pairs` light pairs and chained through
/// the inter-chip link (rtl/proof_linked_pipeline.sv; its expectations come from
/// [`crate::expect::Design::Linked`]).
pub fn build_linked(
    profile: &Profile,
    dir: &Path,
    simple_pairs: u16,
    normalizing_pairs: u16,
    chip_pairs: u16,
) -> Result<Build> {
    build_inner(
        profile,
        dir,
        simple_pairs,
        normalizing_pairs,
        Params {
            pipelined: true,
            chip_pairs,
            ..Params::default()
        },
    )
}

/// The structural parameters of a build besides the pipelines' sizes (the RTL's defaults:
/// the shared bank, the ready chain, the multi-cycle processor, past the paper's light model).
struct Params {
    lookup_muls: bool,
    ready_lookahead: bool,
    pipelined: bool,
    light_model: u8,
    chip_pairs: u16,
}

impl Default for Params {
    fn default() -> Params {
        Params {
            lookup_muls: false,
            ready_lookahead: false,
            pipelined: false,
            light_model: 1,
            chip_pairs: 0,
        }
    }
}

fn build_inner(
    profile: &Profile,
    dir: &Path,
    simple_pairs: u16,
    normalizing_pairs: u16,
    params: Params,
) -> Result<Build> {
    let Params {
        lookup_muls,
        ready_lookahead,
        pipelined,
        light_model,
        chip_pairs,
    } = params;
    let root = repo_root();
    let tables = dir.join("tables");
    crate::tables::write(profile, &tables).context("writing the RTL tables")?;
    let obj = dir.join("obj");
    let mut cmd = Command::new("verilator");
    cmd.args([
        "--cc",
        "--exe",
        "--build",
        "-j",
        "2",
        "--assert",
        "-Wno-fatal",
        "-Wno-lint",
        "-Wno-style",
        // The elaboration checks ($fatal in a generate block) stop the build.
        "-Werror-USERFATAL",
    ])
    .args(["--top-module", "proof_tb_top", "-o", "proof_tb"])
    .arg(format!("-GSimplePairs={simple_pairs}"))
    .arg(format!("-GNormalizingPairs={normalizing_pairs}"))
    .arg(format!("-GLookupMuls={}", lookup_muls as u8))
    .arg(format!("-GReadyLookahead={}", ready_lookahead as u8))
    .arg(format!("-GPipelined={}", pipelined as u8))
    .arg(format!("-GLightModel={light_model}"))
    .arg(format!("-GChipPairs={chip_pairs}"))
    .arg(format!("+incdir+{}", root.join("rtl").display()))
    .arg(format!("+incdir+{}", tables.display()))
    .arg("-CFLAGS")
    .arg(format!(
        "-DPROOF_INTENSITY_W={}",
        profile.formats.intensity_bits + 1
    ))
    .arg("-Mdir")
    .arg(&obj)
    .args(design_sources(&root))
    .args(sim_sources(&root))
    .arg(root.join("rtl/tb/proof_tb_top.sv"))
    .arg(root.join("rtl/tb/tb_main.cpp"));
    let out = cmd.output().context("running verilator")?;
    if !out.status.success() {
        bail!(
            "verilator build failed:\n{}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(Build {
        binary: obj.join("proof_tb"),
        tables,
        simple_pairs,
        normalizing_pairs,
        lookup_muls,
        ready_lookahead,
        pipelined,
        light_model,
        chip_pairs,
    })
}

/// [`build`], reused where `dir` holds a build of the same profile, pipeline sizes and
/// sources (a stamp of their text beside it).
pub fn build_cached(
    profile: &Profile,
    dir: &Path,
    simple_pairs: u16,
    normalizing_pairs: u16,
) -> Result<Build> {
    use std::hash::{Hash, Hasher};
    let root = repo_root();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    format!("{profile:?} {simple_pairs} {normalizing_pairs}").hash(&mut h);
    let mut files = design_sources(&root);
    files.extend(sim_sources(&root));
    files.extend(
        [
            "rtl/tb/proof_tb_top.sv",
            "rtl/tb/tb_main.cpp",
            "rtl/proof.f",
            "rtl/sim.f",
        ]
        .map(|f| root.join(f)),
    );
    for f in files {
        std::fs::read(&f)
            .with_context(|| f.display().to_string())?
            .hash(&mut h);
    }
    let stamp = format!("{:016x}\n", h.finish());
    let stamp_path = dir.join("stamp");
    let tables = dir.join("tables");
    let binary = dir.join("obj/proof_tb");
    if binary.exists() && std::fs::read_to_string(&stamp_path).ok().as_deref() == Some(&stamp) {
        crate::tables::write(profile, &tables).context("writing the RTL tables")?;
        return Ok(Build {
            binary,
            tables,
            simple_pairs,
            normalizing_pairs,
            lookup_muls: false,
            ready_lookahead: false,
            pipelined: false,
            light_model: 1,
            chip_pairs: 0,
        });
    }
    let b = build(profile, dir, simple_pairs, normalizing_pairs)?;
    std::fs::write(&stamp_path, stamp)?;
    Ok(b)
}

/// The outcome of one test bench run: whether it passed and what it printed.
#[derive(Debug, Clone)]
pub struct Run {
    pub passed: bool,
    pub output: String,
}

/// Run the test bench on `NAME.cmd` / `NAME.exp`; `normalizing` selects the pipeline.
pub fn run(b: &Build, cmd: &Path, exp: &Path, normalizing: bool) -> Result<Run> {
    run_to(b, cmd, exp, normalizing, None)
}

/// [`run`], writing the surfaces the pipeline puts out to `out` ("cycle tag r g b" in hex).
pub fn run_to(
    b: &Build,
    cmd: &Path,
    exp: &Path,
    normalizing: bool,
    out: Option<&Path>,
) -> Result<Run> {
    run_sel(b, cmd, exp, normalizing as u8, out)
}

/// [`run`] on the linked pipeline of a [`build_linked`] (the normalizing version over chips).
pub fn run_linked(b: &Build, cmd: &Path, exp: &Path) -> Result<Run> {
    if b.chip_pairs == 0 || !b.pipelined {
        bail!("this build has no linked pipeline (build_linked)");
    }
    run_sel(b, cmd, exp, 2, None)
}

/// The test bench on pipeline `sel` (0 without, 1 including normalization, 2 linked).
fn run_sel(b: &Build, cmd: &Path, exp: &Path, sel: u8, out: Option<&Path>) -> Result<Run> {
    let mut c = Command::new(&b.binary);
    if let Some(o) = out {
        c.arg("--out").arg(o);
    }
    let out = c
        .arg("--cmd")
        .arg(cmd)
        .arg("--exp")
        .arg(exp)
        .arg("--sel")
        .arg(sel.to_string())
        .output()
        .context("running the test bench")?;
    let output = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    Ok(Run {
        passed: out.status.success() && output.contains("PASS"),
        output,
    })
}

/// `verilator --lint-only -Wall` of the design with its waiver file, with the generated profile
/// include of `tables` (a [`Build`]'s); the messages, empty if clean.
pub fn lint(root: &Path, tables: &Path) -> Result<String> {
    lint_with(root, tables, &[])
}

/// [`lint`] of `proof_pipeline` with parameters (`-GName=value`), e.g. the pipelined processors.
pub fn lint_with(root: &Path, tables: &Path, params: &[&str]) -> Result<String> {
    lint_top(root, tables, "proof_pipeline", params)
}

/// [`lint_with`] of another top module (e.g. `proof_linked_pipeline`), with the simulation-only
/// models of the vendor primitives ([`sim_sources`]).
pub fn lint_top(root: &Path, tables: &Path, top: &str, params: &[&str]) -> Result<String> {
    let out = Command::new("verilator")
        .args(["--lint-only", "-Wall", "--top-module", top])
        .args(params)
        .arg(format!("+incdir+{}", root.join("rtl").display()))
        .arg(format!("+incdir+{}", tables.display()))
        .arg(root.join("rtl/lint.vlt"))
        .args(design_sources(root))
        .args(sim_sources(root))
        .output()
        .context("running verilator --lint-only")?;
    Ok(format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
    .trim()
    .to_string())
}
