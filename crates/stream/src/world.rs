//! Encoding real-valued lights and surfaces into the stream's fixed-point data: the host's part
//! of loading mode, and what the object stage does for every object it emits.
//!
//! Points are scaled by `1/extent` so that every point and light position lies in `[-1, 1]`
//! (full precision of the vector format whatever the scene's units). The printed highlight
//! vector `E + P_p - P` is not scale-invariant, so its `E` is scaled by `1/extent` too: the
//! processor then computes `(E + P_p - P) / extent`, which has the direction of the world-unit
//! vector of equation (3).

use crate::command::{Highlight, LightData, MaterialData, ProcessorVersion, Surface};
use proof_fixed::format::RangeError;
use proof_fixed::{Coefficient, LightIntensity, Profile, Vector};

/// A light in world units, as a scene or a `proof shade` document gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WorldLight {
    Ambient {
        intensity: [f64; 3],
    },
    /// `direction` points towards the light; it need not be unit.
    Directional {
        direction: [f64; 3],
        intensity: [f64; 3],
    },
    Positional {
        position: [f64; 3],
        intensity: [f64; 3],
    },
}

/// A surface sample in world units: `N` need not be unit; coefficients in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldSurface {
    pub normal: [f64; 3],
    pub point: [f64; 3],
    pub ka: [f64; 3],
    pub kd: [f64; 3],
    pub ks: [f64; 3],
    pub m: f64,
}

/// An encoding failure: which field, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct EncodeError {
    pub field: String,
    pub message: String,
}

fn err(field: &str, message: impl Into<String>) -> EncodeError {
    EncodeError {
        field: field.to_string(),
        message: message.into(),
    }
}

fn range(field: &str, e: RangeError) -> EncodeError {
    err(field, e.to_string())
}

pub fn length(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[inline]
fn finite(field: &str, v: &[f64]) -> Result<(), EncodeError> {
    if v.iter().all(|x| x.is_finite()) {
        return Ok(());
    }
    Err(not_finite(field, v))
}

#[cold]
fn not_finite(field: &str, v: &[f64]) -> EncodeError {
    let x = v
        .iter()
        .find(|x| !x.is_finite())
        .copied()
        .unwrap_or(f64::NAN);
    err(field, format!("{x} is not a finite number"))
}

fn unit(field: &str, v: [f64; 3]) -> Result<[f64; 3], EncodeError> {
    finite(field, &v)?;
    let l = length(v);
    if l == 0.0 {
        return Err(err(field, "the zero vector has no direction"));
    }
    Ok([v[0] / l, v[1] / l, v[2] / l])
}

/// The frame-constant parameters of the encoding.
#[derive(Debug, Clone)]
pub struct Encoder {
    pub profile: Profile,
    pub processor: ProcessorVersion,
    /// Unit eye direction `E` (towards the viewer).
    pub eye: [f64; 3],
    /// Half-size of the cube centred at the origin holding every point and light position.
    pub extent: f64,
    pub highlight: Highlight,
}

impl Encoder {
    pub fn new(
        profile: Profile,
        processor: ProcessorVersion,
        eye: [f64; 3],
        extent: f64,
        highlight: Highlight,
    ) -> Result<Encoder, EncodeError> {
        let eye = unit("eye", eye)?;
        if !(extent.is_finite() && extent > 0.0) {
            return Err(err("extent", format!("{extent} must be a positive number")));
        }
        // |E/extent| + |P_p - P| (at most 2 per component) must fit the vector range 2^int_bits.
        let min_extent = 1.0 / ((1u64 << profile.formats.vector_int_bits) as f64 - 2.0);
        if highlight == Highlight::Printed
            && processor == ProcessorVersion::Normalizing
            && extent <= min_extent
        {
            return Err(err(
                "extent",
                format!("{extent} is too small for the printed highlight vector E + P_p - P: E/extent would leave the vector range; use an extent above {min_extent} or the half-vector highlight"),
            ));
        }
        Ok(Encoder {
            profile,
            processor,
            eye,
            extent,
            highlight,
        })
    }

    /// An RGB triple in `[0, 1]`, each channel encoded by `encode` (field named per channel).
    fn rgb<T: Copy + Default>(
        field: &str,
        v: [f64; 3],
        encode: impl Fn(f64) -> Result<T, RangeError>,
    ) -> Result<[T; 3], EncodeError> {
        finite(field, &v)?;
        let mut out = [T::default(); 3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = encode(v[i]).map_err(|e| range(&format!("{field}[{i}]"), e))?;
        }
        Ok(out)
    }

    fn rgb_light(&self, field: &str, v: [f64; 3]) -> Result<[LightIntensity; 3], EncodeError> {
        Encoder::rgb(field, v, |x| {
            LightIntensity::encode(x, &self.profile.formats)
        })
    }

    fn rgb_coef(&self, field: &str, v: [f64; 3]) -> Result<[Coefficient; 3], EncodeError> {
        Encoder::rgb(field, v, |x| Coefficient::encode(x, &self.profile.formats))
    }

    /// A point, scaled into the extent cube.
    #[inline]
    fn point(&self, field: &str, p: [f64; 3]) -> Result<Vector, EncodeError> {
        finite(field, &p)?;
        if let Some(c) = p.iter().find(|c| c.abs() > self.extent) {
            return Err(err(
                field,
                format!(
                    "coordinate {c} lies outside the extent cube [-{e}, {e}]",
                    e = self.extent
                ),
            ));
        }
        let s = [p[0] / self.extent, p[1] / self.extent, p[2] / self.extent];
        Vector::encode(s, &self.profile.formats).map_err(|e| range(field, e))
    }

    #[inline]
    fn vector(&self, field: &str, v: [f64; 3]) -> Result<Vector, EncodeError> {
        finite(field, &v)?;
        Vector::encode(v, &self.profile.formats).map_err(|e| range(field, e))
    }

    /// The data *define* loads for `light`.
    pub fn light(&self, light: &WorldLight) -> Result<LightData, EncodeError> {
        match *light {
            WorldLight::Ambient { intensity } => Ok(LightData::Ambient {
                intensity: self.rgb_light("intensity", intensity)?,
            }),
            WorldLight::Directional {
                direction,
                intensity,
            } => {
                let l = unit("direction", direction)?;
                let e = self.eye;
                // H = normalize(L + E); L = -E has no half vector: H = 0 lights nothing.
                let sum = [l[0] + e[0], l[1] + e[1], l[2] + e[2]];
                let len = length(sum);
                let h = if len < 1e-12 {
                    [0.0; 3]
                } else {
                    [sum[0] / len, sum[1] / len, sum[2] / len]
                };
                Ok(LightData::Directional {
                    intensity: self.rgb_light("intensity", intensity)?,
                    direction: self.vector("direction", l)?,
                    highlight: self.vector("highlight", h)?,
                })
            }
            WorldLight::Positional {
                position,
                intensity,
            } => {
                if self.processor == ProcessorVersion::Simple {
                    return Err(err("type", "positional light asked of the processor without normalization (Table 3: it has ambient and directional lights only)"));
                }
                let e = match self.highlight {
                    Highlight::Printed => [
                        self.eye[0] / self.extent,
                        self.eye[1] / self.extent,
                        self.eye[2] / self.extent,
                    ],
                    Highlight::Half => self.eye,
                };
                Ok(LightData::Positional {
                    intensity: self.rgb_light("intensity", intensity)?,
                    position: self.point("position", position)?,
                    eye: self.vector("eye", e)?,
                    highlight: self.highlight,
                })
            }
        }
    }

    /// A surface object's data.
    pub fn surface(&self, s: &WorldSurface, tag: u64) -> Result<Surface, EncodeError> {
        let material = self.material(s.ka, s.kd, s.ks, s.m)?;
        self.surface_with(s.normal, s.point, material, tag)
    }

    /// A material's data: `k_a`, `k_d`, `k_s` in `[0, 1]` and the integer exponent `m`. The
    /// object stage encodes each triangle's material once and reuses it for its fragments.
    pub fn material(
        &self,
        ka: [f64; 3],
        kd: [f64; 3],
        ks: [f64; 3],
        m: f64,
    ) -> Result<MaterialData, EncodeError> {
        let f = &self.profile.formats;
        let m_max = (1u64 << f.exponent_bits) - 1;
        if !(m.is_finite() && m >= 0.0 && m.fract() == 0.0 && m <= m_max as f64) {
            return Err(err(
                "m",
                format!("{m} must be an integer in [0, {m_max}] (section 3.1: the highlight exponent is an integer of {} bits)", f.exponent_bits),
            ));
        }
        Ok(MaterialData {
            ka: self.rgb_coef("ka", ka)?,
            kd: self.rgb_coef("kd", kd)?,
            ks: self.rgb_coef("ks", ks)?,
            m: m as u16,
        })
    }

    /// A surface object from its normal, point and an already encoded material.
    #[inline]
    pub fn surface_with(
        &self,
        normal: [f64; 3],
        point: [f64; 3],
        material: MaterialData,
        tag: u64,
    ) -> Result<Surface, EncodeError> {
        Ok(Surface {
            normal: self.vector("normal", normal)?,
            point: self.point("point", point)?,
            material,
            tag,
        })
    }
}
