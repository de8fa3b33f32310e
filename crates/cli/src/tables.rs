//! `proof tables`: the look-up tables of a profile for the RTL ($readmemh: `{slope, base}` per
//! segment) and a Verilog parameter-list fragment of the profile's widths, table sizes and
//! Table 4 cycles (`proof_profile.vh`). The one generator: it writes the golden model's own
//! tables (crates/rtl-cosim tables.rs, docs/rtl.md).

use std::path::PathBuf;

/// Negative numbers are values, not options (`--fps -1` is refused by range, not as an
/// unknown argument).
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Number-format profile (name or file).
    #[arg(long, default_value = proof_fixed::profile::DEFAULT)]
    profile: String,
    /// Directory to write into (created).
    #[arg(short, long, default_value = "target/rtl/tables")]
    out: PathBuf,
    /// Write the table paths in proof_profile.vh relative to this directory (the WebAssembly
    /// synthesis tools see only their working directory); absolute by default.
    #[arg(long)]
    relative_to: Option<PathBuf>,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let p = proof_fixed::Profile::load(&a.profile)?;
    let out = a.out.display();
    if a.out.exists() && !a.out.is_dir() {
        anyhow::bail!(
            "{out}: not a directory (-o names the directory the tables are written into)"
        );
    }
    let files = proof_rtl_cosim::tables::write_relative(&p, &a.out, a.relative_to.as_deref())
        .map_err(|e| anyhow::anyhow!("{out}: cannot write the tables there: {e}"))?;
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}
