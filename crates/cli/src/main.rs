//! `proof`: the command-line face of the PROOF shading system.

use proof_cli::{accuracy, cost, explore, render, shade, simulate, stream_cmd, tables};

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "proof",
    version,
    about = "PROOF real-time Phong shading (Claussen): golden model, streams, tools"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene (or the built-in demo) through the object, shading and filter stages.
    Render(render::Args),
    /// Shade a JSON document of lights and pixels through the golden processors; print JSON.
    Shade(shade::Args),
    /// Convert a command stream between its binary and text forms and print its statistics.
    Stream(stream_cmd::Args),
    /// Measure the error of the fixed-point result against the f64 reference on random inputs.
    Accuracy(accuracy::Args),
    /// Print Table 5 (the cost model) for any M, frame rate, R, P, o, cycle time and version.
    Cost(cost::Args),
    /// Write the look-up tables of a profile as hex files for the RTL ($readmemh).
    Tables(tables::Args),
    /// Run the cycle-accurate timing model of the shading pipeline on a recorded stream.
    Simulate(simulate::Args),
    /// Explore a scene in the browser: a local server for the view, the pixel inspector, maps and costs.
    Explore(explore::Args),
}

fn main() -> ExitCode {
    // A closed pipe ends the program quietly, as it does `cat` (`proof render --stats | head`):
    // Rust ignores SIGPIPE, and the next print would panic on the broken pipe.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of a signal, before any thread is started.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    // A bad PROOF_SIMD is refused before any work (the fast paths would otherwise panic).
    if let Err(e) = proof_fast::Simd::from_env() {
        eprintln!("proof: error: {e}");
        return ExitCode::FAILURE;
    }
    let result = match cli.command {
        Command::Render(a) => render::run(a),
        Command::Tables(a) => tables::run(a),
        Command::Shade(a) => shade::run(a),
        Command::Stream(a) => stream_cmd::run(a),
        Command::Accuracy(a) => accuracy::run(a),
        Command::Cost(a) => cost::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Explore(a) => explore::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("proof: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
