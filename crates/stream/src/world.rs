//! Encoding real-valued lights and surfaces into the stream's fixed-point data: the host's part
//! of loading mode, and what the object stage does for every object it emits.
//!
//! Points are scaled by `1/extent` so that every point and light position lies in `[-1, 1]`
//! (full precision of the vector format whatever the scene's units). The printed highlight
//! vector `E + P_p - P` is not scale-invariant, so its `E` is scaled by `1/extent` too: the
//! processor then computes `(E + P_p - P) / extent`, which has the direction of the world-unit
//! vector of equation (3).

use crate::command::{Highlight, LightData, MaterialData, ProcessorVersion, Spot, Surface};
use proof_fixed::format::RangeError;
use proof_fixed::{AttenuationCoefficient, Coefficient, Dot, LightIntensity, Profile, Vector};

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
    /// A point light; past the paper, with a spot cone and distance attenuation
    /// `[k_c, k_l, k_q]` in world units (`d` the world distance).
    Positional {
        position: [f64; 3],
        intensity: [f64; 3],
        spot: Option<WorldSpot>,
        attenuation: Option<[f64; 3]>,
    },
}

/// A spot light's cone in world terms, as `GL_SPOT_DIRECTION`, `GL_SPOT_EXPONENT` and
/// `GL_SPOT_CUTOFF` give it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldSpot {
    /// The direction the light shines along; it need not be unit.
    pub direction: [f64; 3],
    /// `s`, an integer (docs/interpretations.md).
    pub exponent: f64,
    /// The cutoff angle `c` in degrees: `[0, 90]`, or 180 for no cone.
    pub cutoff: f64,
}

impl WorldLight {
    /// A positional light without the additions past the paper.
    pub fn point(position: [f64; 3], intensity: [f64; 3]) -> WorldLight {
        WorldLight::Positional {
            position,
            intensity,
            spot: None,
            attenuation: None,
        }
    }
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
    /// The eye point of a local viewer (world units, in the same frame as the points), loaded
    /// with the ambient light; `None` for the paper's infinite viewer.
    pub viewer: Option<[f64; 3]>,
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
            viewer: None,
        })
    }

    /// The encoder of a local viewer at `eye_point` (past the paper, docs/shading.md): `E` is
    /// `normalize(eye − P)` per object. The point may lie outside the extent cube, as far as
    /// `eye − P` stays inside the vector format.
    pub fn with_viewer(mut self, eye_point: [f64; 3]) -> Result<Encoder, EncodeError> {
        if self.processor == ProcessorVersion::Simple {
            return Err(err("viewer", "a local viewer asked of the processor without normalization (its E = eye - P must be normalized per object)"));
        }
        if self.highlight == Highlight::Printed {
            return Err(err("viewer", "a local viewer with the printed highlight vector: E + P_p - P of equation (3) needs a constant E; a local viewer takes the half vector (highlight \"half\")"));
        }
        finite("viewer", &eye_point)?;
        let reach = Encoder::viewer_reach(&self.profile);
        if let Some(c) = eye_point.iter().find(|c| c.abs() > reach * self.extent) {
            return Err(err(
                "viewer",
                format!(
                    "the eye point's coordinate {c} lies more than {reach} extents ({}) from the scene's centre: eye - P would leave the vector format",
                    reach * self.extent
                ),
            ));
        }
        self.viewer = Some(eye_point);
        Ok(self)
    }

    /// How many extents from the centre a local viewer's eye may lie: `eye − P` with `P` in
    /// the unit cube must stay inside the vector format's `2^int_bits`.
    pub fn viewer_reach(p: &Profile) -> f64 {
        (1u64 << p.formats.vector_int_bits) as f64 - 1.0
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
                viewer: match self.viewer {
                    Some(p) => Some(self.vector(
                        "viewer",
                        [p[0] / self.extent, p[1] / self.extent, p[2] / self.extent],
                    )?),
                    None => None,
                },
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
                spot,
                attenuation,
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
                    spot: match spot {
                        Some(s) => self.spot(&s)?,
                        None => None,
                    },
                    attenuation: match attenuation {
                        Some(k) => Some(self.attenuation(k)?),
                        None => None,
                    },
                })
            }
        }
    }

    /// A spot cone's data; a cutoff of 180° is no cone (a point light). The exponent and
    /// the direction are checked with or without a cone (OpenGL refuses a bad exponent at any
    /// cutoff), the direction's length only where a cone uses it.
    fn spot(&self, s: &WorldSpot) -> Result<Option<Spot>, EncodeError> {
        let f = &self.profile.formats;
        finite("spot cutoff", &[s.cutoff])?;
        if s.cutoff != 180.0 && !(0.0..=90.0).contains(&s.cutoff) {
            return Err(err(
                "cutoff",
                format!("{} degrees: a spot cutoff is in [0, 90], or 180 for no cone (as GL_SPOT_CUTOFF)", s.cutoff),
            ));
        }
        let s_max = (1u64 << f.exponent_bits) - 1;
        if !(s.exponent.is_finite()
            && s.exponent >= 0.0
            && s.exponent.fract() == 0.0
            && s.exponent <= s_max as f64)
        {
            return Err(err(
                "exponent",
                format!("{} must be an integer in [0, {s_max}] (the spot exponent is an integer of the exponent format, as m)", s.exponent),
            ));
        }
        finite("spot direction", &s.direction)?;
        if s.cutoff == 180.0 {
            return Ok(None);
        }
        let d = unit("direction", s.direction)?;
        Ok(Some(Spot {
            direction: self.vector("direction", d)?,
            exponent: s.exponent as u16,
            cutoff: Dot::encode(s.cutoff.to_radians().cos().clamp(0.0, 1.0), f)
                .map_err(|e| range("cutoff", e))?,
        }))
    }

    /// `[k_c, k_l, k_q]` for `d` in vector units: `k_l` times the extent, `k_q` its square.
    fn attenuation(&self, k: [f64; 3]) -> Result<[AttenuationCoefficient; 3], EncodeError> {
        finite("attenuation", &k)?;
        let scaled = [k[0], k[1] * self.extent, k[2] * self.extent * self.extent];
        let mut out = [AttenuationCoefficient(0); 3];
        for (i, o) in out.iter_mut().enumerate() {
            let name = ["k_c", "k_l", "k_q"][i];
            if k[i] < 0.0 {
                return Err(err("attenuation", format!("{name} = {} is negative", k[i])));
            }
            *o = AttenuationCoefficient::encode(scaled[i], &self.profile.formats).map_err(|e| {
                err(
                    "attenuation",
                    format!(
                        "{name} = {} (in the stream's units, {name} times the extent{}: {}) does not fit: {e}",
                        k[i],
                        ["^0", "", "^2"][i],
                        scaled[i]
                    ),
                )
            })?;
        }
        if out.iter().all(|k| k.0 == 0) {
            return Err(err(
                "attenuation",
                "k_c = k_l = k_q = 0: 1/0 attenuates nothing; leave attenuation out for none",
            ));
        }
        Ok(out)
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
