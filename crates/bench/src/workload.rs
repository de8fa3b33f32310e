//! The shading workload of docs/bench.md: the paper's example of section 4 (1 M pixels, `o = 3`
//! objects per pixel, `R = P = 5`), generated from a seed, as every face shades it: the golden
//! model (through [`Workload::to_commands`]), the fast paths, and the peer harness (through the
//! file [`Workload::write`] makes, docs/bench.md "The workload file").
//!
//! Every value is chosen on the grid of the paper profile's formats, so that encoding it for the
//! fixed-point pipeline loses nothing and all faces start from the same numbers: intensities
//! and coefficients are multiples of 1/256 (8-bit colours), normals, points and light positions
//! multiples of 2^-13 (the vector format's LSB). Light directions stay real: the encoder rounds
//! `L` and `H = normalize(L + E)` once, as the host of loading mode does.

use proof_fixed::Profile;
use proof_stream::random::Rng;
use proof_stream::{
    Command, EncodeError, Encoder, Header, Highlight, Object, ProcessorVersion, Stream, WorldLight,
    WorldSpot, WorldSurface, FORMAT_VERSION,
};
use std::ops::Range;
use std::path::Path;

/// The seed of the benchmarks' workload (printed with every figure).
pub const PAPER_SEED: u64 = 1990;

/// The material every object of the workload has: the scene's (equations (1)-(3)).
pub use proof_scene::Material;

/// `width × height` pixels of `objects_per_pixel` surface samples each, lit by an ambient light
/// and `lights` (the directional ones first, then the positional ones).
#[derive(Debug, Clone, PartialEq)]
pub struct Workload {
    pub width: u32,
    pub height: u32,
    pub objects_per_pixel: u32,
    /// Constant unit eye direction `E` (infinite viewer, docs/interpretations.md 6).
    pub eye: [f64; 3],
    /// `I_a`.
    pub ambient: [f64; 3],
    /// The directional lights, then the positional ones.
    pub lights: Vec<WorldLight>,
    pub material: Material,
    /// Unnormalized normals `N` (a unit vector times a length in `[0.5, 2]`), one per fragment,
    /// pixel-major: pixel 0's objects, then pixel 1's, row by row.
    pub normals: Vec<[f32; 3]>,
    /// Points `P` in `[-1, 1]^3`, in the same order.
    pub points: Vec<[f32; 3]>,
}

/// A workload file that could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum WorkloadError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Format { path: String, message: String },
}

/// The file's first 8 bytes; the version follows.
pub const MAGIC: &[u8; 8] = b"PROOFWL1";
pub const FILE_VERSION: u32 = 1;

/// Round to the nearest multiple of `2^-bits` (exact in f32 for the ranges used here).
fn grid(x: f64, bits: u32) -> f64 {
    let s = (1u64 << bits) as f64;
    (x * s).round() / s
}

/// The vector format's LSB of the paper profile: 13 fraction bits.
const VECTOR_GRID: u32 = 13;
/// 8-bit colours.
const COLOUR_GRID: u32 = 8;

fn colour(rng: &mut Rng, lo: f64, hi: f64) -> [f64; 3] {
    [(); 3].map(|_| grid(rng.uniform(lo, hi), COLOUR_GRID))
}

fn point(rng: &mut Rng) -> [f64; 3] {
    [(); 3].map(|_| grid(rng.uniform(-1.0, 1.0), VECTOR_GRID))
}

impl Workload {
    /// The paper's example (section 4): 1024 × 1024 pixels, 3 objects per pixel, 5 directional
    /// and 5 positional lights, `m = 32`.
    pub fn paper(seed: u64) -> Workload {
        Workload::new(1024, 1024, 3, 5, 5, seed)
    }

    /// `width × height` pixels of `objects` fragments, `r` directional and `p` positional
    /// lights. The same arguments give the same workload on every machine.
    ///
    /// Light intensities are coloured, each channel in `[0.04, 0.16]`: with `k_d ≤ 0.8` and ten
    /// lights, a sum reaches 1.0 only where most lights line up with `N` (rare; the benchmark
    /// prints the golden model's saturation count).
    pub fn new(width: u32, height: u32, objects: u32, r: u32, p: u32, seed: u64) -> Workload {
        let mut rng = Rng::new(seed);
        // 1. The lights: directions uniform on the sphere, positions in the unit cube.
        let mut lights = Vec::with_capacity((r + p) as usize);
        for _ in 0..r {
            lights.push(WorldLight::Directional {
                direction: rng.unit_vector(),
                intensity: colour(&mut rng, 0.04, 0.16),
            });
        }
        for _ in 0..p {
            let position = point(&mut rng);
            lights.push(WorldLight::point(position, colour(&mut rng, 0.04, 0.16)));
        }
        // 2. The fragments: a direction times a length in [0.5, 2], a point in the cube.
        let n = width as usize * height as usize * objects as usize;
        let mut normals = Vec::with_capacity(n);
        let mut points = Vec::with_capacity(n);
        for _ in 0..n {
            let d = rng.unit_vector();
            let len = rng.uniform(0.5, 2.0);
            normals.push(d.map(|c| grid(c * len, VECTOR_GRID) as f32));
            points.push(point(&mut rng).map(|c| c as f32));
        }
        Workload {
            width,
            height,
            objects_per_pixel: objects,
            eye: [0.0, 0.0, 1.0],
            ambient: [16.0 / 256.0, 16.0 / 256.0, 18.0 / 256.0],
            lights,
            material: Material {
                ka: [0.75, 0.75, 0.75],
                kd: [0.75, 0.7, 0.625],
                ks: [0.5, 0.5, 0.5],
                m: 32.0,
            },
            normals,
            points,
        }
    }

    /// Past the paper (docs/shading.md): every positional light made a spot light aimed at the
    /// cube's centre (exponent 8, cutoff 60°) with attenuation `[1, 0.5, 0.25]`, so that every
    /// positional pair runs the light factor's steps; for the cost of those steps in the fast
    /// paths (`kernels -- … spots`).
    pub fn with_spots(mut self) -> Workload {
        for l in &mut self.lights {
            if let WorldLight::Positional {
                position,
                spot,
                attenuation,
                ..
            } = l
            {
                *spot = Some(WorldSpot {
                    direction: position.map(|c| -c),
                    exponent: 8.0,
                    cutoff: 60.0,
                });
                *attenuation = Some([1.0, 0.5, 0.25]);
            }
        }
        self
    }

    /// Fragments: `width · height · objects_per_pixel`.
    pub fn fragments(&self) -> usize {
        self.width as usize * self.height as usize * self.objects_per_pixel as usize
    }

    /// Fragments of one row of pixels.
    pub fn row_fragments(&self) -> usize {
        self.width as usize * self.objects_per_pixel as usize
    }

    /// `(R, P)`.
    pub fn light_counts(&self) -> (usize, usize) {
        let r = self
            .lights
            .iter()
            .filter(|l| matches!(l, WorldLight::Directional { .. }))
            .count();
        (r, self.lights.len() - r)
    }

    /// All lights as the reference model takes them: the ambient light first.
    pub fn world_lights(&self) -> Vec<WorldLight> {
        let mut v = vec![WorldLight::Ambient {
            intensity: self.ambient,
        }];
        v.extend(self.lights.iter().copied());
        v
    }

    /// Fragment `i` as a world-unit surface sample.
    pub fn surface(&self, i: usize) -> WorldSurface {
        WorldSurface {
            normal: self.normals[i].map(f64::from),
            point: self.points[i].map(f64::from),
            ka: self.material.ka,
            kd: self.material.kd,
            ks: self.material.ks,
            m: self.material.m,
        }
    }

    /// The encoder of the stream: the normalizing processor, `E`, extent 1 (the points already
    /// lie in the unit cube), the highlight vector as printed (docs/interpretations.md 8).
    pub fn encoder(&self, profile: &Profile) -> Result<Encoder, EncodeError> {
        Encoder::new(
            profile.clone(),
            ProcessorVersion::Normalizing,
            self.eye,
            1.0,
            Highlight::Printed,
        )
    }

    /// The whole workload as one frame of a command stream (section 3.2): *define* the ambient
    /// light (slot 0) and every light (slots `1..=R+P`), then *new frame*, and per row *new
    /// scanline*, per pixel *new pixel* and its objects. A surface's tag is its fragment index.
    pub fn to_commands(&self, profile: &Profile) -> Result<Stream, EncodeError> {
        self.to_commands_rows(profile, 0..self.height)
    }

    /// As [`Workload::to_commands`], for the rows `rows` only (a slice of the frame, for timing
    /// the golden model on part of the work); tags stay the fragment indices of the whole frame.
    pub fn to_commands_rows(
        &self,
        profile: &Profile,
        rows: Range<u32>,
    ) -> Result<Stream, EncodeError> {
        let enc = self.encoder(profile)?;
        let rows = rows.start.min(self.height)..rows.end.min(self.height);
        let o = self.objects_per_pixel as usize;
        let pixels = rows.len() * self.width as usize;
        let light_pairs = u16::try_from(self.lights.len()).map_err(|_| EncodeError {
            field: "lights".into(),
            message: format!("{} lights; a stream has at most 65535", self.lights.len()),
        })?;
        let mut commands =
            Vec::with_capacity(self.lights.len() + 2 + rows.len() + pixels * (o + 1));
        // 1. Loading mode: every slot once.
        for (slot, light) in self.world_lights().iter().enumerate() {
            commands.push(Command::Define {
                slot: slot as u16,
                light: enc.light(light)?,
            });
        }
        // 2. Pixel mode: the rows, pixel-major.
        commands.push(Command::NewFrame);
        for y in rows {
            commands.push(Command::NewScanline);
            for x in 0..self.width as usize {
                commands.push(Command::NewPixel);
                let first = (y as usize * self.width as usize + x) * o;
                for i in first..first + o {
                    let s = enc.surface(&self.surface(i), i as u64)?;
                    commands.push(Command::Object(Object::Surface(s)));
                }
            }
        }
        let stream = Stream {
            header: Header {
                version: FORMAT_VERSION,
                profile: profile.name.clone(),
                processor: ProcessorVersion::Normalizing,
                light_pairs,
            },
            commands,
        };
        stream.debug_check(&profile.formats);
        Ok(stream)
    }

    /// The workload file (docs/bench.md): little-endian, header, lights, then the normals and
    /// the points as f32 triples.
    pub fn to_bytes(&self) -> Vec<u8> {
        let (r, p) = self.light_counts();
        let mut b = Vec::with_capacity(256 + self.fragments() * 24);
        b.extend_from_slice(MAGIC);
        for v in [
            FILE_VERSION,
            self.width,
            self.height,
            self.objects_per_pixel,
            r as u32,
            p as u32,
        ] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        let f64s = |b: &mut Vec<u8>, v: &[f64]| {
            v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes()))
        };
        f64s(&mut b, &self.eye);
        f64s(&mut b, &self.ambient);
        f64s(&mut b, &self.material.ka);
        f64s(&mut b, &self.material.kd);
        f64s(&mut b, &self.material.ks);
        f64s(&mut b, &[self.material.m]);
        // Directional lights first, then positional: the order of `lights` (checked by new/read).
        for l in &self.lights {
            match *l {
                WorldLight::Directional {
                    direction,
                    intensity,
                } => {
                    f64s(&mut b, &direction);
                    f64s(&mut b, &intensity);
                }
                WorldLight::Positional {
                    position,
                    intensity,
                    ..
                } => {
                    f64s(&mut b, &position);
                    f64s(&mut b, &intensity);
                }
                WorldLight::Ambient { .. } => {}
            }
        }
        b.extend_from_slice(&(self.fragments() as u64).to_le_bytes());
        for v in self.normals.iter().chain(&self.points) {
            v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes()));
        }
        b
    }

    /// Write the workload file.
    pub fn write(&self, path: &Path) -> Result<(), WorkloadError> {
        std::fs::write(path, self.to_bytes()).map_err(|source| WorkloadError::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// Read a workload file.
    pub fn read(path: &Path) -> Result<Workload, WorkloadError> {
        let bytes = std::fs::read(path).map_err(|source| WorkloadError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Workload::from_bytes(&bytes).map_err(|message| WorkloadError::Format {
            path: path.display().to_string(),
            message,
        })
    }

    /// Parse the workload file format; the error says what is wrong and where.
    pub fn from_bytes(bytes: &[u8]) -> Result<Workload, String> {
        let mut r = Cursor { bytes, at: 0 };
        if r.take(8, "the magic")? != MAGIC {
            return Err("not a PROOF workload file (no PROOFWL1 magic)".into());
        }
        let version = r.u32("the version")?;
        if version != FILE_VERSION {
            return Err(format!(
                "format version {version}; this build reads {FILE_VERSION}"
            ));
        }
        let width = r.u32("the width")?;
        let height = r.u32("the height")?;
        let objects = r.u32("objects per pixel")?;
        let nr = r.u32("the directional light count")?;
        let np = r.u32("the positional light count")?;
        if nr.saturating_add(np) > 65535 {
            return Err(format!("{nr} + {np} lights; at most 65535"));
        }
        let eye = r.vec3("the eye")?;
        let ambient = r.vec3("the ambient light")?;
        let material = Material {
            ka: r.vec3("k_a")?,
            kd: r.vec3("k_d")?,
            ks: r.vec3("k_s")?,
            m: r.f64("m")?,
        };
        let mut lights = Vec::with_capacity((nr + np) as usize);
        for i in 0..nr + np {
            let what = format!("light {i}");
            let (v, intensity) = (r.vec3(&what)?, r.vec3(&what)?);
            lights.push(if i < nr {
                WorldLight::Directional {
                    direction: v,
                    intensity,
                }
            } else {
                WorldLight::point(v, intensity)
            });
        }
        let fragments = r.u64("the fragment count")?;
        let expect = width as u64 * height as u64 * objects as u64;
        if fragments != expect {
            return Err(format!(
                "{fragments} fragments, but {width}x{height} pixels x {objects} objects is {expect}"
            ));
        }
        let need = fragments
            .checked_mul(24)
            .filter(|&n| n == (bytes.len() - r.at) as u64);
        if need.is_none() {
            return Err(format!(
                "{} bytes after the header, but {fragments} fragments need {}",
                bytes.len() - r.at,
                fragments as u128 * 24
            ));
        }
        let mut triples = |n: u64| -> Vec<[f32; 3]> {
            (0..n)
                .map(|_| {
                    let t = r.take(12, "").expect("length checked above");
                    [0, 4, 8].map(|k| f32::from_le_bytes(t[k..k + 4].try_into().unwrap()))
                })
                .collect()
        };
        let normals = triples(fragments);
        let points = triples(fragments);
        Ok(Workload {
            width,
            height,
            objects_per_pixel: objects,
            eye,
            ambient,
            lights,
            material,
            normals,
            points,
        })
    }
}

struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        if self.bytes.len() - self.at < n {
            return Err(format!("the file ends inside {what} (byte {})", self.at));
        }
        self.at += n;
        Ok(&self.bytes[self.at - n..self.at])
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4, what)?.try_into().unwrap()))
    }
    fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }
    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }
    fn vec3(&mut self, what: &str) -> Result<[f64; 3], String> {
        Ok([self.f64(what)?, self.f64(what)?, self.f64(what)?])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proof_shading::Pipeline;

    fn small() -> Workload {
        Workload::new(7, 5, 3, 2, 3, 42)
    }

    #[test]
    fn same_seed_same_workload_other_seed_other() {
        assert_eq!(small(), small());
        assert_ne!(small().normals, Workload::new(7, 5, 3, 2, 3, 43).normals);
    }

    #[test]
    fn values_lie_in_their_ranges_and_on_the_grid() {
        let w = small();
        assert_eq!(w.normals.len(), 7 * 5 * 3);
        assert_eq!(w.light_counts(), (2, 3));
        for (n, p) in w.normals.iter().zip(&w.points) {
            let len = n.iter().map(|&c| (c as f64).powi(2)).sum::<f64>().sqrt();
            // [0.5, 2] before rounding each component to 2^-13
            assert!((0.499..=2.001).contains(&len), "{n:?}");
            for c in n.iter().chain(p) {
                assert_eq!((*c as f64 * 8192.0).fract(), 0.0, "{c} off the vector grid");
            }
            assert!(p.iter().all(|c| (-1.0..=1.0).contains(c)), "{p:?}");
        }
        for l in &w.lights {
            let (WorldLight::Directional { intensity, .. }
            | WorldLight::Positional { intensity, .. }) = l
            else {
                panic!("an ambient light among the lights")
            };
            assert!(intensity
                .iter()
                .all(|&c| (0.04..=0.16).contains(&c) && (c * 256.0).fract() == 0.0));
        }
        let paper = Workload::new(4, 4, 3, 5, 5, PAPER_SEED);
        assert_eq!(paper.material.m, 32.0);
    }

    #[test]
    fn file_round_trip() {
        let w = small();
        let bytes = w.to_bytes();
        assert_eq!(bytes.len(), 8 + 6 * 4 + 16 * 8 + 5 * 48 + 8 + 105 * 24);
        assert_eq!(Workload::from_bytes(&bytes).unwrap(), w);
        let dir = std::env::temp_dir().join(format!("proof-bench-{}.bin", std::process::id()));
        w.write(&dir).unwrap();
        let back = Workload::read(&dir);
        std::fs::remove_file(&dir).ok();
        assert_eq!(back.unwrap(), w);
    }

    #[test]
    fn malformed_files_are_refused_with_a_reason() {
        let bytes = small().to_bytes();
        let e = Workload::from_bytes(&bytes[..bytes.len() - 1]).unwrap_err();
        assert!(e.contains("bytes after the header"), "{e}");
        let e = Workload::from_bytes(&bytes[..20]).unwrap_err();
        assert!(e.contains("ends inside"), "{e}");
        let mut bad = bytes.clone();
        bad[0] = b'X';
        assert!(Workload::from_bytes(&bad).unwrap_err().contains("magic"));
        let mut bad = bytes.clone();
        bad[8] = 9;
        assert!(Workload::from_bytes(&bad)
            .unwrap_err()
            .contains("version 9"));
        let mut bad = bytes;
        bad[12] = 8; // width 8: the fragment count no longer matches
        assert!(Workload::from_bytes(&bad)
            .unwrap_err()
            .contains("fragments"));
        assert!(Workload::read(Path::new("/nonexistent/w.bin")).is_err());
    }

    #[test]
    fn commands_have_the_expected_counts_and_shade() {
        let w = small();
        let profile = Profile::load("paper").unwrap();
        let s = w.to_commands(&profile).unwrap();
        s.check(&profile.formats).unwrap();
        assert_eq!(s.header.light_pairs, 5);
        assert_eq!(s.header.processors(), 11);
        let count = |f: fn(&Command) -> bool| s.commands.iter().filter(|c| f(c)).count();
        assert_eq!(count(|c| matches!(c, Command::Define { .. })), 6);
        assert_eq!(count(|c| matches!(c, Command::NewFrame)), 1);
        assert_eq!(count(|c| matches!(c, Command::NewScanline)), 5);
        assert_eq!(count(|c| matches!(c, Command::NewPixel)), 35);
        assert_eq!(count(|c| matches!(c, Command::Object(_))), 105);
        assert_eq!(s.commands.len(), 6 + 1 + 5 + 35 + 105);
        let (out, _) = Pipeline::run(&s, &profile);
        assert_eq!(out.len(), 105);
        // Tags are fragment indices, in order; pixel (x, y) of fragment i is i / o.
        for (i, o) in out.iter().enumerate() {
            assert_eq!(o.tag, i as u64);
            assert_eq!((o.x as usize, o.y as usize), ((i / 3) % 7, i / 21));
        }
        // A slice of rows: its fragments, with the whole frame's tags.
        let slice = w.to_commands_rows(&profile, 2..4).unwrap();
        slice.check(&profile.formats).unwrap();
        let (part, _) = Pipeline::run(&slice, &profile);
        assert_eq!(part.len(), 42);
        assert_eq!(part[0].tag, 42);
        assert!(part
            .iter()
            .zip(&out[42..84])
            .all(|(a, b)| a.intensity == b.intensity));
    }
}
