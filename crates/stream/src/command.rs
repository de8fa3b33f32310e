//! The commands of section 3.2, with the raw fixed-point data they carry.
//!
//! Loading mode: *define*, *redefine*, *delete* a light in a processor pair (slot). Pixel mode:
//! *new frame*, *new scanline*, *new pixel*, and *new object*, which carries the object's data
//! (a surface or a shadow polygon). Slot 0 is processor 0 (the ambient light); slot `l` in
//! `1..=light_pairs` is the processor pair `2l-1` (diffuse), `2l` (specular).

use proof_fixed::{AttenuationCoefficient, Coefficient, Dot, LightIntensity, Vector};

/// Version of the stream file format (both forms). Bumped on any incompatible change. Version
/// 2 added spot lights, attenuation and the local viewer; a version 1 stream is read as the
/// version 2 stream it equals (version 2 only adds to it).
pub const FORMAT_VERSION: u16 = 2;

/// The oldest format version the readers read.
pub const OLDEST_VERSION: u16 = 1;

/// The two processor versions of Table 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ProcessorVersion {
    /// "without normalization": ambient and directional lights on the unnormalized `N`.
    Simple,
    /// "including normalization": `N` normalized in processor 0; directional and positional.
    Normalizing,
}

impl ProcessorVersion {
    pub fn name(self) -> &'static str {
        match self {
            ProcessorVersion::Simple => "simple",
            ProcessorVersion::Normalizing => "normalizing",
        }
    }
    pub fn from_name(s: &str) -> Option<ProcessorVersion> {
        match s {
            "simple" => Some(ProcessorVersion::Simple),
            "normalizing" => Some(ProcessorVersion::Normalizing),
            _ => None,
        }
    }
}

/// What the highlight vector of a positional light is (docs/interpretations.md, 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Highlight {
    /// Equation (3) as printed: `H = (E + P_p - P) / |E + P_p - P|`, `E` scaled like the points.
    Printed,
    /// The true half vector `H = normalize(E + normalize(P_p - P))`, `E` a unit vector.
    Half,
}

impl Highlight {
    pub fn name(self) -> &'static str {
        match self {
            Highlight::Printed => "printed",
            Highlight::Half => "half",
        }
    }
    pub fn from_name(s: &str) -> Option<Highlight> {
        match s {
            "printed" => Some(Highlight::Printed),
            "half" => Some(Highlight::Half),
            _ => None,
        }
    }
}

/// An RGB triple of light intensities (`I_a`, `I_d` or `I_p`).
pub type Rgb<T> = [T; 3];

/// A spot light's cone (past the paper, docs/shading.md): the factor `(−L·D)^s` where the
/// rounded `−L·D` is at least `cos c`, 0 outside.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Spot {
    /// `D`, the unit vector the light shines along.
    pub direction: Vector,
    /// `s`, an integer in the exponent format (as `m`).
    pub exponent: u16,
    /// `cos c` in the dot format (`c` at most 90°; a light with `c = 180°` has no cone).
    pub cutoff: Dot,
}

/// Distance attenuation `1/(k_c + k_l·d + k_q·d²)` (past the paper): `[k_c, k_l, k_q]`, with
/// `d` in vector units.
pub type Attenuation = [AttenuationCoefficient; 3];

/// The data a light loads into its processor(s) (Table 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LightData {
    /// `I_a`, loaded into processor 0, and for a local viewer the eye point (past the paper:
    /// processor 0 then normalizes `E = eye − P` per object and hands it on with `N`).
    Ambient {
        intensity: Rgb<LightIntensity>,
        viewer: Option<Vector>,
    },
    /// `I_d` with the unit vectors `L` (towards the light) and `H` (half vector with `E`),
    /// both constant for a directional light and an infinite viewer.
    Directional {
        intensity: Rgb<LightIntensity>,
        direction: Vector,
        highlight: Vector,
    },
    /// `I_p` with the position `P_p` and the eye vector `E` (scaled like the points for the
    /// printed highlight vector, unit for the half vector); past the paper, a spot cone and
    /// distance attenuation, whose factor the diffuse processor hands to the specular one.
    Positional {
        intensity: Rgb<LightIntensity>,
        position: Vector,
        eye: Vector,
        highlight: Highlight,
        spot: Option<Spot>,
        attenuation: Option<Attenuation>,
    },
}

impl LightData {
    pub fn intensity(&self) -> Rgb<LightIntensity> {
        match *self {
            LightData::Ambient { intensity, .. }
            | LightData::Directional { intensity, .. }
            | LightData::Positional { intensity, .. } => intensity,
        }
    }
    pub fn kind(&self) -> &'static str {
        match self {
            LightData::Ambient { .. } => "ambient",
            LightData::Directional { .. } => "directional",
            LightData::Positional { spot: None, .. } => "positional",
            LightData::Positional { spot: Some(_), .. } => "spot",
        }
    }

    /// Whether the light has a light factor `f` (a spot cone or attenuation), computed by the
    /// diffuse processor and handed to the specular one.
    pub fn has_factor(&self) -> bool {
        matches!(
            self,
            LightData::Positional { spot, attenuation, .. } if spot.is_some() || attenuation.is_some()
        )
    }

    /// The eye point of a local viewer, loaded with the ambient light.
    pub fn viewer(&self) -> Option<Vector> {
        match *self {
            LightData::Ambient { viewer, .. } => viewer,
            _ => None,
        }
    }
}

/// A surface's material as a stream carries it (raw fixed point, as [`LightData`] a light's):
/// `k_a`, `k_d`, `k_s` (RGB) and the highlight exponent `m`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct MaterialData {
    pub ka: Rgb<Coefficient>,
    pub kd: Rgb<Coefficient>,
    pub ks: Rgb<Coefficient>,
    pub m: u16,
}

/// A surface object of one pixel: the interpolated (unnormalized) `N`, the point `P`, its
/// material, and an opaque tag the shading stage passes through to the filter stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Surface {
    pub normal: Vector,
    pub point: Vector,
    pub material: MaterialData,
    pub tag: u64,
}

/// A shadow polygon of one pixel (section 3.3): the light slot whose shadow polyhedron it
/// bounds and whether it opens (+1, front-facing) or closes (-1, back-facing) the polyhedron.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShadowPolygon {
    pub light: u16,
    pub opens: bool,
    pub tag: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Object {
    Surface(Surface),
    Shadow(ShadowPolygon),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Command {
    Define {
        slot: u16,
        light: LightData,
    },
    Redefine {
        slot: u16,
        light: LightData,
    },
    Delete {
        slot: u16,
    },
    NewFrame,
    NewScanline,
    NewPixel,
    /// *new object*: the next object of the current pixel, front to back.
    Object(Object),
}

impl Command {
    /// The command's name as the text form writes it.
    pub fn name(&self) -> &'static str {
        match self {
            Command::Define { .. } => "define",
            Command::Redefine { .. } => "redefine",
            Command::Delete { .. } => "delete",
            Command::NewFrame => "frame",
            Command::NewScanline => "scanline",
            Command::NewPixel => "pixel",
            Command::Object(Object::Surface(_)) => "surface",
            Command::Object(Object::Shadow(_)) => "shadow",
        }
    }
}

/// The stream header: format version, number-format profile, processor version and the
/// number of light processor pairs of the pipeline (`P + R`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Header {
    pub version: u16,
    pub profile: String,
    pub processor: ProcessorVersion,
    pub light_pairs: u16,
}

impl Header {
    /// Processors of the pipeline: `2(P + R) + 1`.
    pub fn processors(&self) -> usize {
        2 * self.light_pairs as usize + 1
    }
}

/// A whole stream in memory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stream {
    pub header: Header,
    pub commands: Vec<Command>,
}
