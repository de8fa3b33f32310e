//! Writing results without ever leaving a half-written file: write beside the target, flush,
//! then rename over it (atomic on one file system). A failed write removes its temporary file
//! and leaves any existing file untouched.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Write the bytes produced by `fill` to `path` atomically.
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .with_context(|| format!("{}: not a file name", path.display()))?;
    let tmp: PathBuf = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let file = std::fs::File::create(&tmp)
            .with_context(|| format!("{}: cannot create", tmp.display()))?;
        let mut w = std::io::BufWriter::new(file);
        fill(&mut w)?;
        let file = w
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("{}: write failed", path.display()))?;
        file.sync_all()
            .with_context(|| format!("{}: write failed", path.display()))?;
        std::fs::rename(&tmp, path).with_context(|| format!("{}: cannot replace", path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Read a whole input: a file, or standard input for `None` or `-`.
pub fn read_input(path: Option<&Path>) -> Result<(Vec<u8>, String)> {
    use std::io::Read;
    match path {
        Some(p) if p != Path::new("-") => {
            let bytes = proof_fixed::input::read_regular(p, proof_fixed::input::MAX_DATA_BYTES)
                .with_context(|| format!("{}: cannot read", p.display()))?;
            Ok((bytes, p.display().to_string()))
        }
        _ => {
            let mut bytes = Vec::new();
            std::io::stdin()
                .read_to_end(&mut bytes)
                .context("<stdin>: cannot read")?;
            Ok((bytes, "<stdin>".to_string()))
        }
    }
}
