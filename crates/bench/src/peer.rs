//! The peer harness (bench/peer/peer.c): built with the system C compiler into `target/peer/`
//! when missing or older than its source, run, and its `key=value` output parsed. docs/bench.md
//! describes both modes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

/// A failure of the peer harness, naming the step (`build`, `run`, `parse`) and the cause.
#[derive(Debug, thiserror::Error)]
pub enum PeerError {
    #[error("peer harness: installing its Debian packages (scripts/peer-deps) failed: {0}")]
    Deps(String),
    #[error("peer harness: compiling {source_file} failed:\n{message}")]
    Build {
        source_file: String,
        message: String,
    },
    #[error("peer harness: `{command}` failed: {message}")]
    Run { command: String, message: String },
    #[error("peer harness: {file}: {message}")]
    Output { file: String, message: String },
}

/// The repository root (this crate is `crates/bench`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("crates/bench lies two levels below the root")
        .to_path_buf()
}

/// `target/peer/` (under `CARGO_TARGET_DIR` where set): the harness binary and its files.
pub fn peer_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"));
    target.join("peer")
}

fn modified(p: &Path) -> Option<SystemTime> {
    std::fs::metadata(p).and_then(|m| m.modified()).ok()
}

/// What one run printed: every `key=value` line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Report {
    pub values: BTreeMap<String, String>,
}

impl Report {
    /// Parse the harness's stdout; lines without `=` are ignored.
    pub fn parse(text: &str) -> Report {
        let values = text
            .lines()
            .filter_map(|l| l.split_once('='))
            .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
            .collect();
        Report { values }
    }

    pub fn get(&self, key: &str) -> Option<&str> {
        self.values.get(key).map(String::as_str)
    }

    fn number(&self, key: &str) -> Result<f64, String> {
        let v = self.get(key).ok_or_else(|| format!("no `{key}` line"))?;
        v.parse::<f64>()
            .map_err(|_| format!("`{key}={v}` is not a number"))
    }

    /// `GL_RENDERER` as the harness printed it.
    pub fn renderer(&self) -> &str {
        self.get("gl_renderer").unwrap_or("unknown")
    }

    /// Whether the run was on Mesa's llvmpipe (the figure is only a peer figure then).
    pub fn is_llvmpipe(&self) -> bool {
        self.renderer().starts_with("llvmpipe")
    }

    /// The timed frames, in milliseconds.
    pub fn frame_ms(&self) -> Result<Vec<f64>, String> {
        let v = self.get("frame_ms").ok_or("no `frame_ms` line")?;
        let ms: Result<Vec<f64>, _> = v.split_whitespace().map(str::parse::<f64>).collect();
        match ms {
            Ok(ms) if !ms.is_empty() => Ok(ms),
            _ => Err(format!("`frame_ms={v}` is not a list of numbers")),
        }
    }
}

/// The median of `v` (the mean of the middle two for an even count); NaN for none.
pub fn median(v: &[f64]) -> f64 {
    let mut s: Vec<f64> = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => s[n / 2],
        n => 0.5 * (s[n / 2 - 1] + s[n / 2]),
    }
}

/// A `shade` run: its report, the frame times and the shaded fragments (pixel-major, RGB,
/// unclamped, as the GLSL pass wrote them).
#[derive(Debug, Clone)]
pub struct ShadeRun {
    pub report: Report,
    pub fragments: u64,
    pub frame_ms: Vec<f64>,
    pub results: Vec<[f32; 3]>,
}

impl ShadeRun {
    /// Fragments per second at the median frame time.
    pub fn fragments_per_second(&self) -> f64 {
        self.fragments as f64 / (median(&self.frame_ms) * 1e-3)
    }
}

/// A `mesh` run: its report, the frame times and the image (sRGB 8-bit, top row first).
#[derive(Debug, Clone)]
pub struct MeshRun {
    pub report: Report,
    pub frame_ms: Vec<f64>,
    pub width: u32,
    pub height: u32,
    pub rgb8: Vec<u8>,
}

impl MeshRun {
    pub fn frames_per_second(&self) -> f64 {
        1e3 / median(&self.frame_ms)
    }
}

/// The built harness.
#[derive(Debug, Clone)]
pub struct Peer {
    pub binary: PathBuf,
}

impl Peer {
    /// Install the harness's Debian packages where missing (scripts/peer-deps), then compile
    /// bench/peer/peer.c into `target/peer/peer` unless that is newer than the source.
    pub fn build() -> Result<Peer, PeerError> {
        let root = workspace_root();
        // 1. Packages: the script does nothing when every probe file exists.
        let deps = root.join("scripts/peer-deps");
        let out = Command::new("bash")
            .arg(&deps)
            .output()
            .map_err(|e| PeerError::Deps(format!("cannot run {}: {e}", deps.display())))?;
        if !out.status.success() {
            return Err(PeerError::Deps(
                String::from_utf8_lossy(&out.stderr).trim().to_string(),
            ));
        }
        // 2. The binary, rebuilt when stale.
        let source = root.join("bench/peer/peer.c");
        let dir = peer_dir();
        let binary = dir.join("peer");
        let fresh = match (modified(&binary), modified(&source)) {
            (Some(b), Some(s)) => b >= s,
            _ => false,
        };
        if !fresh {
            Peer::compile(&source, &dir, &binary)?;
        }
        Ok(Peer { binary })
    }

    fn compile(source: &Path, dir: &Path, binary: &Path) -> Result<(), PeerError> {
        let fail = |message: String| PeerError::Build {
            source_file: source.display().to_string(),
            message,
        };
        std::fs::create_dir_all(dir)
            .map_err(|e| fail(format!("cannot create {}: {e}", dir.display())))?;
        // Compile to a private name and rename, so that concurrent builds never run half a file;
        // the name is private to the thread too (two tests of one binary build side by side).
        static BUILD: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = BUILD.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let tmp = dir.join(format!("peer.{}.{n}.tmp", std::process::id()));
        let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
        let out = Command::new(&cc)
            .args(["-O2", "-std=c11", "-Wall", "-Wextra", "-o"])
            .arg(&tmp)
            .arg(source)
            .args(["-lEGL", "-lm"])
            .output()
            .map_err(|e| {
                fail(format!(
                    "cannot run the C compiler `{cc}`: {e} (set CC, or install gcc)"
                ))
            })?;
        if !out.status.success() {
            std::fs::remove_file(&tmp).ok();
            return Err(fail(
                String::from_utf8_lossy(&out.stderr).trim().to_string(),
            ));
        }
        std::fs::rename(&tmp, binary)
            .map_err(|e| fail(format!("cannot move the binary into place: {e}")))
    }

    fn run(&self, args: &[String]) -> Result<Report, PeerError> {
        let command = format!("{} {}", self.binary.display(), args.join(" "));
        let out = Command::new(&self.binary)
            .args(args)
            .env("GALLIUM_DRIVER", "llvmpipe")
            .env("LIBGL_ALWAYS_SOFTWARE", "1")
            .output()
            .map_err(|e| PeerError::Run {
                command: command.clone(),
                message: e.to_string(),
            })?;
        if !out.status.success() {
            let stderr = String::from_utf8_lossy(&out.stderr);
            return Err(PeerError::Run {
                command,
                message: format!("{}; {}", out.status, stderr.trim()),
            });
        }
        Ok(Report::parse(&String::from_utf8_lossy(&out.stdout)))
    }

    /// `peer shade WORKLOAD OUT --frames N --warmup W`, and the results file read back.
    pub fn shade(
        &self,
        workload: &Path,
        out: &Path,
        frames: u32,
        warmup: u32,
    ) -> Result<ShadeRun, PeerError> {
        let args = vec![
            "shade".to_string(),
            workload.display().to_string(),
            out.display().to_string(),
            "--frames".into(),
            frames.to_string(),
            "--warmup".into(),
            warmup.to_string(),
        ];
        let report = self.run(&args)?;
        let bad = |message: String| PeerError::Output {
            file: "stdout".into(),
            message,
        };
        let frame_ms = report.frame_ms().map_err(bad)?;
        let fragments = report.number("fragments").map_err(bad)? as u64;
        let results = read_results(out)?;
        if results.len() as u64 != fragments {
            return Err(PeerError::Output {
                file: out.display().to_string(),
                message: format!("{} results for {fragments} fragments", results.len()),
            });
        }
        Ok(ShadeRun {
            report,
            fragments,
            frame_ms,
            results,
        })
    }

    /// `peer mesh MESH W H SAMPLES OUT --frames N --warmup W [--config FILE]`, and the image.
    #[allow(clippy::too_many_arguments)]
    pub fn mesh(
        &self,
        mesh: &Path,
        width: u32,
        height: u32,
        samples: u32,
        out: &Path,
        frames: u32,
        warmup: u32,
        config: Option<&Path>,
    ) -> Result<MeshRun, PeerError> {
        let mut args = vec![
            "mesh".to_string(),
            mesh.display().to_string(),
            width.to_string(),
            height.to_string(),
            samples.to_string(),
            out.display().to_string(),
            "--frames".into(),
            frames.to_string(),
            "--warmup".into(),
            warmup.to_string(),
        ];
        if let Some(c) = config {
            args.push("--config".into());
            args.push(c.display().to_string());
        }
        let report = self.run(&args)?;
        let frame_ms = report.frame_ms().map_err(|message| PeerError::Output {
            file: "stdout".into(),
            message,
        })?;
        let (w, h, rgb8) = read_ppm(out)?;
        Ok(MeshRun {
            report,
            frame_ms,
            width: w,
            height: h,
            rgb8,
        })
    }
}

/// The peer's result file (docs/bench.md): `PROOFPR1`, width, height, objects (u32 LE), then
/// RGB f32 triples, pixel-major like the workload.
pub fn read_results(path: &Path) -> Result<Vec<[f32; 3]>, PeerError> {
    let bad = |message: String| PeerError::Output {
        file: path.display().to_string(),
        message,
    };
    let b = std::fs::read(path).map_err(|e| bad(e.to_string()))?;
    if b.len() < 20 || &b[..8] != b"PROOFPR1" {
        return Err(bad("not a peer result file (no PROOFPR1 header)".into()));
    }
    let u = |i: usize| u32::from_le_bytes(b[8 + 4 * i..12 + 4 * i].try_into().unwrap()) as u64;
    let n = u(0) * u(1) * u(2);
    if (b.len() - 20) as u64 != n * 12 {
        return Err(bad(format!(
            "{} data bytes for {}x{}x{} RGB f32 results",
            b.len() - 20,
            u(0),
            u(1),
            u(2)
        )));
    }
    Ok(b[20..]
        .chunks_exact(12)
        .map(|t| [0, 4, 8].map(|k| f32::from_le_bytes(t[k..k + 4].try_into().unwrap())))
        .collect())
}

/// A binary PPM (P6, maxval 255) as the harness writes it.
pub fn read_ppm(path: &Path) -> Result<(u32, u32, Vec<u8>), PeerError> {
    let bad = |message: String| PeerError::Output {
        file: path.display().to_string(),
        message,
    };
    let b = std::fs::read(path).map_err(|e| bad(e.to_string()))?;
    // Header: "P6", width, height, maxval, each followed by whitespace.
    let mut fields = Vec::new();
    let mut at = 0;
    while fields.len() < 4 {
        while at < b.len() && b[at].is_ascii_whitespace() {
            at += 1;
        }
        let start = at;
        while at < b.len() && !b[at].is_ascii_whitespace() {
            at += 1;
        }
        if start == at {
            return Err(bad("truncated PPM header".into()));
        }
        fields.push(String::from_utf8_lossy(&b[start..at]).to_string());
    }
    at += 1;
    let num = |s: &str| {
        s.parse::<u32>()
            .map_err(|_| bad(format!("`{s}` in the PPM header")))
    };
    if fields[0] != "P6" || num(&fields[3])? != 255 {
        return Err(bad("not an 8-bit binary PPM".into()));
    }
    let (w, h) = (num(&fields[1])?, num(&fields[2])?);
    let data = b.get(at..).unwrap_or_default();
    if data.len() as u64 != w as u64 * h as u64 * 3 {
        return Err(bad(format!("{} bytes of pixels for {w}x{h}", data.len())));
    }
    Ok((w, h, data.to_vec()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_parses_key_values_and_frame_times() {
        let r = Report::parse(
            "mode=shade\ngl_renderer=llvmpipe (LLVM 15.0.6, 256 bits)\nframe_ms=3.0 1.0 2.0\nfragments=30\nnoise\n",
        );
        assert!(r.is_llvmpipe());
        assert_eq!(r.frame_ms().unwrap(), vec![3.0, 1.0, 2.0]);
        assert_eq!(r.number("fragments").unwrap(), 30.0);
        assert!(r.number("nothing").unwrap_err().contains("no `nothing`"));
        assert!(Report::parse("frame_ms=a b").frame_ms().is_err());
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), 2.5);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn result_and_ppm_files_are_checked() {
        let dir = std::env::temp_dir();
        let p = dir.join(format!("proof-peer-{}.bin", std::process::id()));
        let mut b = b"PROOFPR1".to_vec();
        for v in [2u32, 1, 1] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        for x in [0.5f32, 1.0, 2.0, 0.0, 0.25, -1.0] {
            b.extend_from_slice(&x.to_le_bytes());
        }
        std::fs::write(&p, &b).unwrap();
        assert_eq!(
            read_results(&p).unwrap(),
            vec![[0.5, 1.0, 2.0], [0.0, 0.25, -1.0]]
        );
        std::fs::write(&p, &b[..b.len() - 1]).unwrap();
        assert!(read_results(&p)
            .unwrap_err()
            .to_string()
            .contains("data bytes"));
        std::fs::write(&p, b"P6\n2 1\n255\n\x01\x02\x03\x04\x05\x06").unwrap();
        assert_eq!(read_ppm(&p).unwrap(), (2, 1, vec![1, 2, 3, 4, 5, 6]));
        std::fs::write(&p, b"P6\n2 1\n255\n\x01").unwrap();
        assert!(read_ppm(&p).is_err());
        std::fs::write(&p, b"P3").unwrap();
        assert!(read_ppm(&p).is_err());
        std::fs::remove_file(&p).ok();
    }
}
