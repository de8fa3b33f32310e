//! `proof stream IN [-o OUT]`: convert a command stream between its binary and text forms
//! (the form of OUT follows its extension, or `--to`) and print the stream's statistics.

use crate::output::Outputs;
use anyhow::{anyhow, Result};
use proof_stream::stats::StreamStats;
use proof_stream::{binary, text, Command, Header, Stream};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Form {
    Binary,
    Text,
}

/// Negative numbers are values, not options (`--fps -1` is refused by range, not as an
/// unknown argument).
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The stream to read (either form; detected from its first bytes).
    input: PathBuf,
    /// Write the stream here, converted.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Form of the output (default: text for a `.txt` file, binary otherwise).
    #[arg(long, value_enum)]
    to: Option<Form>,
    /// Print the statistics as JSON.
    #[arg(long)]
    json: bool,
}

/// The form a path's extension asks for.
pub fn form_of(path: &Path) -> Form {
    match path.extension().and_then(|e| e.to_str()) {
        Some("txt") | Some("text") => Form::Text,
        _ => Form::Binary,
    }
}

/// Write `stream` to `path` atomically, in the form its extension names.
pub fn write_stream(path: &Path, stream: &Stream) -> Result<()> {
    write_commands(path, form_of(path), &stream.header, stream.commands.iter())
}

/// Write a header and commands to `path` atomically, streamed (no whole `Stream` in memory),
/// in the given form.
pub fn write_commands<'a>(
    path: &Path,
    form: Form,
    header: &Header,
    commands: impl Iterator<Item = &'a Command>,
) -> Result<()> {
    let mut o = Outputs::default();
    stage_commands(&mut o, path, form, header, commands)?;
    o.commit()
}

/// [`write_commands`] staged among a run's outputs (committed with them).
pub fn stage_commands<'a>(
    o: &mut Outputs,
    path: &Path,
    form: Form,
    header: &Header,
    commands: impl Iterator<Item = &'a Command>,
) -> Result<()> {
    o.stage(path, |w| {
        match form {
            Form::Binary => {
                let mut sw = binary::Writer::new(w, header)?;
                for c in commands {
                    sw.command(c)?;
                }
                sw.finish()?;
            }
            Form::Text => {
                let mut sw = text::Writer::new(w, header)?;
                for c in commands {
                    sw.command(c)?;
                }
                sw.finish()?;
            }
        }
        Ok(())
    })
}

pub fn run(args: Args) -> Result<()> {
    let (stream, _profile) = proof_stream::read_file(&args.input).map_err(|e| anyhow!("{e}"))?;
    if let Some(out) = &args.output {
        let form = args.to.unwrap_or_else(|| form_of(out));
        write_commands(out, form, &stream.header, stream.commands.iter())?;
    }
    let stats = StreamStats::of(&stream);
    if args.json {
        println!("{}", stats.to_json());
    } else {
        println!("{stats}");
    }
    Ok(())
}
