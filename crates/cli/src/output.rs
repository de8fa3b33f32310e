//! Writing results without ever leaving a half-written file or clobbering one that is not a
//! plain output. Every output of a run is staged first ([`Outputs::stage`]): a regular file
//! (new, or existing, also through a symbolic link) into a temporary file created exclusively
//! beside its target (`tempfile`: an unpredictable name, `O_EXCL`, so a planted link is never
//! followed); standard output (`-`), a FIFO or a device into memory. Only when every output
//! has been written does [`Outputs::commit`] rename the temporary files over their targets
//! (atomic on one file system; an existing file's permissions are kept, a new one gets the
//! umask's) and write the others through. A failure before that leaves every target as it
//! was and removes the temporary files.

use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Where one staged output goes.
enum Target {
    /// A regular file, replaced by renaming the temporary file over it.
    Replace {
        tmp: tempfile::NamedTempFile,
        path: PathBuf,
        mode: u32,
    },
    /// Standard output, a FIFO or a device: written through at commit.
    Through {
        bytes: Vec<u8>,
        path: Option<PathBuf>,
    },
}

/// The outputs of one run, staged until [`Outputs::commit`].
#[derive(Default)]
pub struct Outputs {
    staged: Vec<(String, Target)>,
}

/// The process's umask (Linux: `/proc/self/status`), for the mode of a new file.
fn umask() -> u32 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("Umask:"))
                .and_then(|v| u32::from_str_radix(v.trim(), 8).ok())
        })
        .unwrap_or(0o022)
}

impl Outputs {
    /// Write the bytes `fill` produces for `path` (`-`: standard output), staged.
    pub fn stage(
        &mut self,
        path: &Path,
        fill: impl FnOnce(&mut dyn Write) -> Result<()>,
    ) -> Result<()> {
        use std::os::unix::fs::{FileTypeExt, PermissionsExt};
        let shown = path.display().to_string();
        if path == Path::new("-") {
            let mut bytes = Vec::new();
            fill(&mut bytes)?;
            self.staged
                .push((shown, Target::Through { bytes, path: None }));
            return Ok(());
        }
        if path.as_os_str().to_string_lossy().ends_with('/') {
            bail!("{shown}: names a directory, not a file to write");
        }
        // What the path names now: nothing, a regular file (also through a symbolic link, whose
        // target is then replaced and the link kept), or something written through.
        let mut target = path.to_path_buf();
        let mut mode = 0o666 & !umask();
        match std::fs::symlink_metadata(path) {
            Err(_) => {}
            Ok(m) => {
                if m.file_type().is_symlink() {
                    target = std::fs::canonicalize(path).with_context(|| {
                        format!("{shown}: a symbolic link whose target cannot be resolved")
                    })?;
                }
                let m = std::fs::metadata(&target)
                    .with_context(|| format!("{shown}: cannot inspect"))?;
                let ft = m.file_type();
                if ft.is_dir() {
                    bail!("{shown}: is a directory, not a file to write");
                } else if ft.is_fifo() || ft.is_char_device() || ft.is_block_device() {
                    let mut bytes = Vec::new();
                    fill(&mut bytes)?;
                    self.staged.push((
                        shown,
                        Target::Through {
                            bytes,
                            path: Some(target),
                        },
                    ));
                    return Ok(());
                } else if !ft.is_file() {
                    bail!("{shown}: is not a regular file (a socket?); refusing to replace it");
                }
                mode = m.permissions().mode() & 0o7777;
            }
        }
        let dir = target
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        if target.file_name().is_none() {
            bail!("{shown}: not a file name");
        }
        let tmp = tempfile::Builder::new()
            .prefix(".proof-")
            .suffix(".tmp")
            .tempfile_in(dir)
            .map_err(|e| {
                // tempfile's error names the hidden file; the user named `path`.
                let e = e.to_string();
                let e = e.split(" at path ").next().unwrap_or(&e).to_string();
                anyhow::anyhow!(
                    "{shown}: cannot create a file in {} (the output's folder): {e}",
                    dir.display()
                )
            })?;
        let mut w = std::io::BufWriter::new(tmp);
        fill(&mut w)?;
        let tmp = w
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("{shown}: write failed"))?;
        tmp.as_file()
            .sync_all()
            .with_context(|| format!("{shown}: write failed"))?;
        self.staged.push((
            shown,
            Target::Replace {
                tmp,
                path: target,
                mode,
            },
        ));
        Ok(())
    }

    /// Commit every staged output: temporary files renamed over their targets first, then the
    /// outputs written through (standard output, FIFOs, devices).
    pub fn commit(self) -> Result<()> {
        use std::os::unix::fs::PermissionsExt;
        let mut through = Vec::new();
        for (shown, t) in self.staged {
            match t {
                Target::Replace { tmp, path, mode } => {
                    tmp.as_file()
                        .set_permissions(std::fs::Permissions::from_mode(mode))
                        .with_context(|| format!("{shown}: cannot set its permissions"))?;
                    tmp.persist(&path)
                        .map_err(|e| e.error)
                        .with_context(|| format!("{shown}: cannot replace"))?;
                }
                Target::Through { bytes, path } => through.push((shown, bytes, path)),
            }
        }
        for (shown, bytes, path) in through {
            match path {
                None => {
                    let mut out = std::io::stdout().lock();
                    out.write_all(&bytes)
                        .and_then(|_| out.flush())
                        .context("<stdout>: write failed")?;
                }
                Some(p) => {
                    let mut f = std::fs::OpenOptions::new()
                        .write(true)
                        .open(&p)
                        .with_context(|| format!("{shown}: cannot open for writing"))?;
                    f.write_all(&bytes)
                        .with_context(|| format!("{shown}: write failed"))?;
                }
            }
        }
        Ok(())
    }
}

/// Read a whole input: a regular file of bounded size, or standard input for `None` or `-`.
pub fn read_input(path: Option<&Path>) -> Result<(Vec<u8>, String)> {
    use proof_fixed::input::{read_regular, MAX_DATA_BYTES};
    use std::io::Read;
    match path {
        Some(p) if p != Path::new("-") => {
            let bytes = read_regular(p, MAX_DATA_BYTES)
                .with_context(|| format!("{}: cannot read", p.display()))?;
            Ok((bytes, p.display().to_string()))
        }
        _ => {
            let mut bytes = Vec::new();
            std::io::stdin()
                .take(MAX_DATA_BYTES + 1)
                .read_to_end(&mut bytes)
                .context("<stdin>: cannot read")?;
            if bytes.len() as u64 > MAX_DATA_BYTES {
                bail!("<stdin>: more than {MAX_DATA_BYTES} bytes");
            }
            Ok((bytes, "<stdin>".to_string()))
        }
    }
}
