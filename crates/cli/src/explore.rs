//! `proof explore`: the explorer's server (crates/explore) on a scene or the built-in demo.
//! See docs/explore.md.

use anyhow::{anyhow, Result};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML); without one, the built-in demo.
    pub scene: Option<PathBuf>,
    /// The address to listen on (loopback by default: the page is for this machine).
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: String,
    /// The port (0: any free port).
    #[arg(long, default_value_t = 8015)]
    pub port: u16,
    /// Threads answering requests (each frame runs on the render crate's thread pool).
    #[arg(long, default_value_t = 4)]
    pub threads: usize,
}

pub fn run(a: Args) -> Result<()> {
    proof_render::reuse_freed_memory();
    let explorer = proof_explore::Explorer::open(a.scene.as_deref()).map_err(|e| anyhow!("{e}"))?;
    for w in &explorer.scene.warnings {
        eprintln!("proof: warning: {w}");
    }
    let server =
        proof_explore::Server::bind(explorer, &a.bind, a.port).map_err(|e| anyhow!("{e}"))?;
    // The URL on stdout (a script or a test reads it), flushed before serving.
    println!("proof explore: {}", server.url());
    std::io::stdout().flush()?;
    server.run(a.threads);
    Ok(())
}
