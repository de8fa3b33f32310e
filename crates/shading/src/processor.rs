//! One shading processor (Figures 1 and 2): equation (5) with the instantiations of Table 2,
//! the shadow-polygon counter of section 3.3, and the normalization of `N` in processor 0 of
//! the version including normalization.

use proof_fixed::profile::Formats;
use proof_fixed::{Dot, Intensity, Units, Vector};
use proof_stream::{
    Attenuation, Highlight, LightData, Processor, ProcessorVersion, Role, ShadowCounter,
    ShadowPolygon, Spot, Surface,
};

/// Saturation events, counted rather than hidden (`--stats`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Saturations {
    /// `I_in + term` reached 1.0 and was cut there.
    pub intensity: u64,
    /// A dot product with an unnormalized `N` exceeded 1.0.
    pub dot: u64,
    /// A vector adder or normalization left the vector format.
    pub vector: u64,
    /// A shadow counter hit its bounds.
    pub counter: u64,
    /// Past the paper: a distance left the vector format, or the attenuation's denominator
    /// `q` its format (the light is then attenuated by the format's largest `q`).
    pub attenuation: u64,
}

impl Saturations {
    /// Count `o`'s events too (a frame's bands, shaded apart).
    pub fn add(&mut self, o: &Saturations) {
        self.intensity += o.intensity;
        self.dot += o.dot;
        self.vector += o.vector;
        self.counter += o.counter;
        self.attenuation += o.attenuation;
    }
    pub fn total(&self) -> u64 {
        self.intensity + self.dot + self.vector + self.counter + self.attenuation
    }
}

/// A surface object as it travels down the pipeline: its data, the intensity so far, and its
/// normal (replaced by the normalized one after processor 0 of the normalizing version).
/// Past the paper, two more words travel with it: the local viewer's `E = normalize(eye − P)`
/// from processor 0, and a light pair's factor `f` from its diffuse to its specular processor.
#[derive(Debug, Clone, Copy)]
pub struct InFlight {
    pub surface: Surface,
    pub normal: Vector,
    pub intensity: [Intensity; 3],
    pub eye: Option<Vector>,
    pub factor: Option<Dot>,
}

#[derive(Debug, Clone)]
pub struct ShadingProcessor {
    pub index: usize,
    pub role: Role,
    /// The light slot this processor belongs to (0 for the ambient processor).
    pub slot: u16,
    pub version: ProcessorVersion,
    /// The loaded light data; `None` after *delete* or before *define*: `I_in` passes unchanged.
    pub light: Option<LightData>,
    /// The shadow-polygon counter (section 3.3): 0 means lit.
    pub counter: ShadowCounter,
}

impl ShadingProcessor {
    pub fn new(index: usize, version: ProcessorVersion) -> ShadingProcessor {
        let Processor { index, role, slot } = Processor::of(index);
        ShadingProcessor {
            index,
            role,
            slot,
            version,
            light: None,
            counter: ShadowCounter::default(),
        }
    }

    /// *new pixel*: the counter starts from zero in every pixel.
    pub fn new_pixel(&mut self) {
        self.counter.reset();
    }

    /// A shadow polygon passing by: count it if it belongs to this processor's light.
    pub fn shadow(&mut self, s: &ShadowPolygon, f: &Formats, sat: &mut Saturations) {
        if self.role == Role::Ambient || s.light != self.slot {
            return;
        }
        if !self.counter.count(s.opens, f.shadow_counter_bits) {
            sat.counter += 1;
        }
    }

    /// Equation (5) for one surface object: `I_out = I_in + k·I·(N·A)^x`, per colour channel.
    pub fn surface(&self, obj: &mut InFlight, u: &Units, f: &Formats, sat: &mut Saturations) {
        // Processor 0 of the normalizing version normalizes N for everyone downstream (Table 4).
        if self.role == Role::Ambient && self.version == ProcessorVersion::Normalizing {
            obj.normal = normalized(u, obj.normal, f, sat);
            // A local viewer: E = normalize(eye − P), handed on as N is (docs/shading.md).
            if let Some(eye) = self.light.and_then(|l| l.viewer()) {
                let (v, s) = eye.sat_sub(obj.surface.point, f);
                sat.vector += s as u64;
                obj.eye = Some(normalized(u, v, f, sat));
            }
        }
        // The factor word is the diffuse processor's to write: none unless its light has one.
        if self.role == Role::Diffuse {
            obj.factor = None;
        }
        let Some(light) = self.light else { return };
        // Inside a shadow polyhedron of this light: I_in passes on (section 3.3).
        if !self.counter.lit() {
            return;
        }
        // (N·A)^x and the coefficient k of Table 2.
        let m = obj.surface.material;
        let (dx, k) = match self.role {
            Role::Ambient => (Dot::one(f), m.ka),
            Role::Diffuse => (self.diffuse_dot(&light, obj, u, f, sat), m.kd),
            Role::Specular => {
                let d = self.specular_dot(&light, obj, u, f, sat);
                let x = u.exponent.pow(d, m.m as u32, f);
                match obj.factor {
                    Some(factor) if light.has_factor() => (x.scale(factor, f), m.ks),
                    _ => (x, m.ks),
                }
            }
        };
        // k·I·(N·A)^x added to I_in, per channel, saturating at 1.0.
        let intensity = light.intensity();
        for c in 0..3 {
            let (v, s) = obj.intensity[c].sat_add(Intensity::term(k[c], intensity[c], dx, f), f);
            obj.intensity[c] = v;
            sat.intensity += s as u64;
        }
    }

    /// `N·L` (directional) or `N·(P_p - P)/|P_p - P|` (positional), clamped to `[0, 1]`.
    /// Past the paper, for a light with a spot cone or attenuation, the dot product comes out
    /// scaled by the light factor `f`, which is also handed on to the specular processor.
    fn diffuse_dot(
        &self,
        light: &LightData,
        obj: &mut InFlight,
        u: &Units,
        f: &Formats,
        sat: &mut Saturations,
    ) -> Dot {
        match *light {
            LightData::Directional { direction, .. } => clamp(obj.normal.dot(direction), f, sat),
            LightData::Positional {
                position,
                spot,
                attenuation,
                ..
            } => {
                let v = light_vector(position, obj, f, sat);
                let l = normalized(u, v, f, sat);
                let d = clamp(obj.normal.dot(l), f, sat);
                if !light.has_factor() {
                    return d;
                }
                let factor = light_factor(u, v, l, spot, attenuation, f, sat);
                obj.factor = Some(factor);
                d.scale(factor, f)
            }
            LightData::Ambient { .. } => unreachable!("validated: slot 0 only"),
        }
    }

    /// `N·H`: the loaded `H` (directional) or `(E + P_p - P)/|E + P_p - P|` (positional, as
    /// printed in equation 3), or the true half vector when the light was loaded with it.
    fn specular_dot(
        &self,
        light: &LightData,
        obj: &InFlight,
        u: &Units,
        f: &Formats,
        sat: &mut Saturations,
    ) -> Dot {
        let a = match *light {
            // A local viewer: H = normalize(L + E) per object.
            LightData::Directional {
                direction,
                highlight,
                ..
            } => match obj.eye {
                Some(e) => {
                    let (w, s) = direction.sat_add(e, f);
                    sat.vector += s as u64;
                    normalized(u, w, f, sat)
                }
                None => highlight,
            },
            LightData::Positional {
                position,
                eye,
                highlight,
                ..
            } => {
                let eye = obj.eye.unwrap_or(eye);
                let v = light_vector(position, obj, f, sat);
                let v = match highlight {
                    Highlight::Printed => v,
                    Highlight::Half => normalized(u, v, f, sat),
                };
                let (w, s) = eye.sat_add(v, f);
                sat.vector += s as u64;
                normalized(u, w, f, sat)
            }
            LightData::Ambient { .. } => unreachable!("validated: slot 0 only"),
        };
        clamp(obj.normal.dot(a), f, sat)
    }
}

/// Past the paper (docs/shading.md): the light factor `f = spot·att` of a positional light,
/// from `v = P_p − P` and its normalization `L`.
/// - Spot: `−L·D` clamped at 0 and rounded; below `cos c` the factor is 0, else
///   `(−L·D)^s` by the exponent unit.
/// - Attenuation: `d = |v|` from `v·v` and the 1/sqrt unit, then `1/(k_c + k_l·d + k_q·d²)`.
/// - Either alone is the factor; both are multiplied, rounded half up onto the dot format.
pub fn light_factor(
    u: &Units,
    v: Vector,
    l: Vector,
    spot: Option<Spot>,
    attenuation: Option<Attenuation>,
    f: &Formats,
    sat: &mut Saturations,
) -> Dot {
    let cone = spot.map(|s| {
        let c = clamp(-l.dot(s.direction), f, sat);
        if c < s.cutoff {
            Dot(0)
        } else {
            u.exponent.pow(c, s.exponent as u32, f)
        }
    });
    let att = attenuation.map(|k| {
        let (d, s1) = u.rsqrt.length(v.dot(v) as u64, f);
        let (a, s2) = u.attenuation.attenuation(k, d, f);
        sat.attenuation += (s1 | s2) as u64;
        a
    });
    match (cone, att) {
        (Some(c), Some(a)) => c.scale(a, f),
        (Some(x), None) | (None, Some(x)) => x,
        (None, None) => Dot::one(f),
    }
}

/// `P_p - P` (the vector subtractor), saturating.
fn light_vector(position: Vector, obj: &InFlight, f: &Formats, sat: &mut Saturations) -> Vector {
    let (v, s) = position.sat_sub(obj.surface.point, f);
    sat.vector += s as u64;
    v
}

/// `v / |v|` by the 1/sqrt unit, counting a saturation.
fn normalized(u: &Units, v: Vector, f: &Formats, sat: &mut Saturations) -> Vector {
    let n = u.rsqrt.normalize(v, f);
    sat.vector += n.saturated as u64;
    n.vector
}

fn clamp(exact: i64, f: &Formats, sat: &mut Saturations) -> Dot {
    let (d, s) = Dot::clamp_round(exact, f);
    sat.dot += s as u64;
    d
}
