//! One shading processor (Figures 1 and 2): equation (5) with the instantiations of Table 2,
//! the shadow-polygon counter of section 3.3, and the normalization of `N` in processor 0 of
//! the version including normalization.

use proof_fixed::profile::Formats;
use proof_fixed::{Dot, Intensity, Units, Vector};
use proof_stream::{
    Highlight, LightData, Processor, ProcessorVersion, Role, ShadowCounter, ShadowPolygon, Surface,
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
}

impl Saturations {
    /// Count `o`'s events too (a frame's bands, shaded apart).
    pub fn add(&mut self, o: &Saturations) {
        self.intensity += o.intensity;
        self.dot += o.dot;
        self.vector += o.vector;
        self.counter += o.counter;
    }
    pub fn total(&self) -> u64 {
        self.intensity + self.dot + self.vector + self.counter
    }
}

/// A surface object as it travels down the pipeline: its data, the intensity so far, and its
/// normal (replaced by the normalized one after processor 0 of the normalizing version).
#[derive(Debug, Clone, Copy)]
pub struct InFlight {
    pub surface: Surface,
    pub normal: Vector,
    pub intensity: [Intensity; 3],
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
        }
        let Some(light) = self.light else { return };
        // Inside a shadow polyhedron of this light: I_in passes on (section 3.3).
        if !self.counter.lit() {
            return;
        }
        // (N·A)^x and the coefficient k of Table 2.
        let m = &obj.surface.material;
        let (dx, k) = match self.role {
            Role::Ambient => (Dot::one(f), m.ka),
            Role::Diffuse => (self.diffuse_dot(&light, obj, u, f, sat), m.kd),
            Role::Specular => {
                let d = self.specular_dot(&light, obj, u, f, sat);
                (u.exponent.pow(d, m.m as u32, f), m.ks)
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
    fn diffuse_dot(
        &self,
        light: &LightData,
        obj: &InFlight,
        u: &Units,
        f: &Formats,
        sat: &mut Saturations,
    ) -> Dot {
        let a = match *light {
            LightData::Directional { direction, .. } => direction,
            LightData::Positional { position, .. } => {
                normalized(u, light_vector(position, obj, f, sat), f, sat)
            }
            LightData::Ambient { .. } => unreachable!("validated: slot 0 only"),
        };
        clamp(obj.normal.dot(a), f, sat)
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
            LightData::Directional { highlight, .. } => highlight,
            LightData::Positional {
                position,
                eye,
                highlight,
                ..
            } => {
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
