//! `proof tables`: the look-up tables of a profile for the RTL ($readmemh: `{slope, base}` per
//! segment) and a Verilog parameter-list fragment of the profile's widths, table sizes and
//! Table 4 cycles (`proof_profile.vh`). The one generator: it writes the golden model's own
//! tables (crates/rtl-cosim tables.rs, docs/rtl.md).

use std::path::PathBuf;

#[derive(clap::Args)]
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
    for f in proof_rtl_cosim::tables::write_relative(&p, &a.out, a.relative_to.as_deref())? {
        println!("{}", f.display());
    }
    Ok(())
}
