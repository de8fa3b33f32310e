//! The floating-point reference: equations (1)-(3) in f64 on the same world-unit inputs the
//! fixed-point pipeline is given, used to measure the error of the golden model (and, with
//! Gouraud interpolation in the renderer, to show what PROOF replaces).

pub mod accuracy;

use proof_stream::world::length;
use proof_stream::{Highlight, WorldLight, WorldSurface};

/// The frame-constant part of the illumination model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Model {
    /// Constant eye direction `E` (need not be unit; it is normalized).
    pub eye: [f64; 3],
    pub highlight: Highlight,
    /// Normalize the interpolated `N` (the version including normalization) or use it as given
    /// (the version without: "cheap" Phong).
    pub normalize: bool,
    /// Past the paper: the eye point of a local viewer, `E = normalize(eye − P)` per sample
    /// in place of the constant `eye`.
    pub viewer: Option<[f64; 3]>,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `v / |v|`, and the zero vector for the zero vector (no direction lights nothing).
pub fn normalize(v: [f64; 3]) -> [f64; 3] {
    let l = length(v);
    if l == 0.0 {
        [0.0; 3]
    } else {
        [v[0] / l, v[1] / l, v[2] / l]
    }
}

/// `max(x, 0)^m`, with a non-positive base contributing nothing for every `m` (docs/interpretations.md, 4).
fn pow_clamped(x: f64, m: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else {
        x.powf(m)
    }
}

/// Past the paper, the OpenGL 1.x factor of a positional light: the spot factor
/// `max(−L·D, 0)^s` inside the cone (`−L·D >= cos c`), 0 outside, 1 without a cone, times
/// `1/(k_c + k_l·d + k_q·d²)` (at most 1, docs/interpretations.md), `d = |v|`.
pub fn light_factor(
    v: [f64; 3],
    l: [f64; 3],
    spot: Option<proof_stream::WorldSpot>,
    attenuation: Option<[f64; 3]>,
) -> f64 {
    let cone = match spot {
        Some(sp) if sp.cutoff != 180.0 => {
            let c = -dot(l, normalize(sp.direction));
            if c < sp.cutoff.to_radians().cos() {
                0.0
            } else {
                pow_clamped(c, sp.exponent)
            }
        }
        _ => 1.0,
    };
    let att = match attenuation {
        Some(k) => {
            let d = length(v);
            (1.0 / (k[0] + k[1] * d + k[2] * d * d)).min(1.0)
        }
        None => 1.0,
    };
    cone * att
}

impl Model {
    /// The colour of one surface sample, unclamped: `C_amb + C_dir + C_pos`, where `lit[i]`
    /// says whether light `i` reaches the sample (no shadow polyhedron of it encloses the
    /// sample). Ambient lights are never shadowed.
    pub fn shade(&self, s: &WorldSurface, lights: &[WorldLight], lit: &[bool]) -> [f64; 3] {
        let e = match self.viewer {
            Some(p) => normalize(sub(p, s.point)),
            None => normalize(self.eye),
        };
        let n = if self.normalize {
            normalize(s.normal)
        } else {
            s.normal
        };
        let mut c = [0.0; 3];
        for (i, light) in lights.iter().enumerate() {
            // Equation (1), or the two terms of equation (2) or (3): the light's intensity (I_d or I_p) and
            // the (diffuse, specular) dots.
            let (intensity, diffuse, specular, factor) = match *light {
                WorldLight::Ambient { intensity } => {
                    for ch in 0..3 {
                        c[ch] += s.ka[ch] * intensity[ch];
                    }
                    continue;
                }
                _ if !lit.get(i).copied().unwrap_or(true) => continue,
                WorldLight::Directional {
                    direction,
                    intensity,
                } => {
                    let l = normalize(direction);
                    let h = normalize(add(l, e));
                    (intensity, dot(n, l), dot(n, h), 1.0)
                }
                WorldLight::Positional {
                    position,
                    intensity,
                    spot,
                    attenuation,
                } => {
                    let v = sub(position, s.point);
                    let l = normalize(v);
                    let h = match self.highlight {
                        Highlight::Printed => normalize(add(e, v)),
                        Highlight::Half => normalize(add(e, l)),
                    };
                    (
                        intensity,
                        dot(n, l),
                        dot(n, h),
                        light_factor(v, l, spot, attenuation),
                    )
                }
            };
            let d = pow_clamped(diffuse, 1.0) * factor;
            let sp = pow_clamped(specular, s.m) * factor;
            for ch in 0..3 {
                c[ch] += s.kd[ch] * intensity[ch] * d + s.ks[ch] * intensity[ch] * sp;
            }
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surface(normal: [f64; 3]) -> WorldSurface {
        WorldSurface {
            normal,
            point: [0.0; 3],
            ka: [0.1; 3],
            kd: [0.5; 3],
            ks: [0.25; 3],
            m: 2.0,
        }
    }

    #[test]
    fn hand_worked_directional() {
        // N = z, L = (0, 0.6, 0.8) -> N·L = 0.8; E = z, H = normalize(0, 0.6, 1.8) -> N·H =
        // 1.8 / sqrt(3.6) = 0.948683; C = 0.1*0.2 + 0.5*0.8 + 0.25*0.948683^2 = 0.02 + 0.4 + 0.225
        let m = Model {
            eye: [0.0, 0.0, 1.0],
            highlight: Highlight::Printed,
            normalize: true,
            viewer: None,
        };
        let lights = [
            WorldLight::Ambient {
                intensity: [0.2; 3],
            },
            WorldLight::Directional {
                direction: [0.0, 0.6, 0.8],
                intensity: [1.0; 3],
            },
        ];
        let c = m.shade(&surface([0.0, 0.0, 2.0]), &lights, &[true, true]);
        assert!((c[0] - 0.645).abs() < 1e-12, "{c:?}");
        // in shadow: only the ambient term
        let c = m.shade(&surface([0.0, 0.0, 2.0]), &lights, &[true, false]);
        assert!((c[0] - 0.02).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn unnormalized_normal_scales_without_normalization() {
        let m = Model {
            eye: [0.0, 0.0, 1.0],
            highlight: Highlight::Printed,
            normalize: false,
            viewer: None,
        };
        let lights = [WorldLight::Directional {
            direction: [0.0, 0.0, 1.0],
            intensity: [1.0; 3],
        }];
        // N = 0.5 z: diffuse 0.5*0.5, specular 0.25*0.5^2
        let c = m.shade(&surface([0.0, 0.0, 0.5]), &lights, &[true]);
        assert!((c[1] - (0.25 + 0.0625)).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn positional_printed_and_half_highlight() {
        // Light at (0, 3, 4) above P = 0, N = z: L = (0, .6, .8), N·L = 0.8.
        // printed: H ~ E + (0,3,4) = (0,3,5): N·H = 5/sqrt(34); half: (0,.6,1.8): 1.8/sqrt(3.6)
        let lights = [WorldLight::point([0.0, 3.0, 4.0], [1.0; 3])];
        let s = WorldSurface {
            ks: [1.0; 3],
            kd: [0.0; 3],
            ka: [0.0; 3],
            m: 1.0,
            ..surface([0.0, 0.0, 1.0])
        };
        let mut m = Model {
            eye: [0.0, 0.0, 1.0],
            highlight: Highlight::Printed,
            normalize: true,
            viewer: None,
        };
        assert!((m.shade(&s, &lights, &[true])[2] - 5.0 / 34f64.sqrt()).abs() < 1e-12);
        m.highlight = Highlight::Half;
        assert!((m.shade(&s, &lights, &[true])[2] - 1.8 / 3.6f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn facing_away_contributes_nothing() {
        let m = Model {
            eye: [0.0, 0.0, 1.0],
            highlight: Highlight::Printed,
            normalize: true,
            viewer: None,
        };
        let lights = [WorldLight::Directional {
            direction: [0.0, 0.0, -1.0],
            intensity: [1.0; 3],
        }];
        let s = WorldSurface {
            m: 0.0,
            ..surface([0.0, 0.0, 1.0])
        };
        assert_eq!(m.shade(&s, &lights, &[true]), [0.0; 3]);
    }
}
