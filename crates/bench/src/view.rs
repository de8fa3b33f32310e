//! The view of the `render` benchmark: the dragon (scenes/assets/dragon) framed by an OpenGL
//! camera (gluLookAt, gluPerspective), 5 directional lights, one material; written as the peer's
//! `--config` file (docs/bench.md) so that both sides render the same picture. The same view
//! with [`Lighting::FixedFunction`] drives the peer's OpenGL 1.x pass: positional and spot
//! lights, attenuation, a local viewer (the light-model validation, docs/bench.md).

use proof_scene::mesh;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The benchmark mesh: the Stanford dragon, 47,794 triangles.
pub fn dragon_path() -> PathBuf {
    crate::peer::workspace_root().join("scenes/assets/dragon/dragon.ply")
}

/// Which pass of the peer's mesh mode shades (docs/bench.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Lighting {
    /// The benchmarks' pass: directional lights, constant `E`, host-computed `H`.
    #[default]
    BlinnPhong,
    /// The OpenGL 1.x lighting equations per pixel (`lighting fixed-function`): directional,
    /// positional and spot lights, attenuation, GL_LIGHT_MODEL_LOCAL_VIEWER.
    FixedFunction,
}

/// A spot light's cone, as GL_SPOT_DIRECTION, GL_SPOT_EXPONENT and GL_SPOT_CUTOFF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spot {
    /// The direction the light shines along.
    pub direction: [f64; 3],
    pub exponent: f64,
    /// Degrees: [0, 90], or 180 for no cone.
    pub cutoff: f64,
}

/// A positional light of the fixed-function pass, with an optional cone and attenuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLight {
    pub position: [f64; 3],
    pub intensity: [f64; 3],
    pub spot: Option<Spot>,
    /// `[k_c, k_l, k_q]` (GL_CONSTANT/LINEAR/QUADRATIC_ATTENUATION); none: `[1, 0, 0]`.
    pub attenuation: Option<[f64; 3]>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct MeshView {
    pub eye: [f64; 3],
    pub target: [f64; 3],
    pub up: [f64; 3],
    /// Vertical field of view, degrees.
    pub fov_y: f64,
    pub near: f64,
    pub far: f64,
    pub background: [f64; 3],
    pub ambient: [f64; 3],
    /// `(direction towards the light, intensity)`.
    pub directional: Vec<([f64; 3], [f64; 3])>,
    pub ka: [f64; 3],
    pub kd: [f64; 3],
    pub ks: [f64; 3],
    pub m: f64,
    /// The peer's pass; the two fields below need [`Lighting::FixedFunction`].
    pub lighting: Lighting,
    /// Positional and spot lights.
    pub point_lights: Vec<PointLight>,
    /// `E = normalize(eye − P)` per point (GL_LIGHT_MODEL_LOCAL_VIEWER) instead of constant.
    pub local_viewer: bool,
}

impl MeshView {
    /// Frame the mesh of `path` from the front, a little above: its bounding sphere fills the
    /// vertical field of view. Lights: the 5 directional lights of scenes/demo.toml.
    pub fn framing(path: &Path) -> Result<MeshView, mesh::MeshError> {
        let m = mesh::load(path)?;
        let (lo, hi) = m.bounds();
        let target = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
        let radius = 0.5 * (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt();
        let fov_y: f64 = 30.0;
        let distance = radius / (fov_y.to_radians() / 2.0).sin() * 1.02;
        let d = proof_scene::math::normalize([0.0, 0.35, 1.0]).expect("a non-zero direction");
        let eye = [0, 1, 2].map(|k| target[k] + distance * d[k]);
        Ok(MeshView {
            eye,
            target,
            up: [0.0, 1.0, 0.0],
            fov_y,
            near: distance - 1.5 * radius,
            far: distance + 1.5 * radius,
            background: [0.0; 3],
            ambient: [0.08; 3],
            directional: vec![
                ([-0.6, 1.0, 0.5], [0.30, 0.28, 0.25]),
                ([0.8, 0.9, 0.4], [0.05, 0.10, 0.22]),
                ([0.1, 1.5, -0.8], [0.12, 0.12, 0.10]),
                ([-1.0, 0.6, -0.3], [0.14, 0.04, 0.10]),
                ([0.4, 0.7, 1.0], [0.10, 0.10, 0.03]),
            ],
            ka: [0.7; 3],
            kd: [0.7; 3],
            ks: [0.3; 3],
            m: 32.0,
            lighting: Lighting::BlinnPhong,
            point_lights: Vec::new(),
            local_viewer: false,
        })
    }

    /// The peer's `--config` text: one `key values...` per line. The fixed-function pass's
    /// keys (`lighting`, `viewer`, `positional`, `spot`, `attenuation`) are written only for
    /// [`Lighting::FixedFunction`], so the benchmarks' file is what it was.
    pub fn to_peer_config(&self) -> String {
        let v = |x: [f64; 3]| format!("{} {} {}", x[0], x[1], x[2]);
        let mut s = String::from("# written by proof-bench (crates/bench/src/view.rs)\n");
        let fixed = self.lighting == Lighting::FixedFunction;
        if fixed {
            // `lighting` comes before every light line.
            let viewer = if self.local_viewer {
                "local"
            } else {
                "infinite"
            };
            let _ = writeln!(s, "lighting fixed-function\nviewer {viewer}");
        }
        let _ = writeln!(
            s,
            "eye {}\ntarget {}\nup {}",
            v(self.eye),
            v(self.target),
            v(self.up)
        );
        let _ = writeln!(
            s,
            "fov_y {}\nnear {}\nfar {}",
            self.fov_y, self.near, self.far
        );
        let _ = writeln!(
            s,
            "background {}\nambient {}",
            v(self.background),
            v(self.ambient)
        );
        let _ = writeln!(
            s,
            "ka {}\nkd {}\nks {}\nm {}",
            v(self.ka),
            v(self.kd),
            v(self.ks),
            self.m
        );
        for (d, i) in &self.directional {
            let _ = writeln!(s, "directional {} {}", v(*d), v(*i));
        }
        if fixed {
            for l in &self.point_lights {
                match l.spot {
                    None => {
                        let _ = writeln!(s, "positional {} {}", v(l.position), v(l.intensity));
                    }
                    Some(sp) => {
                        let _ = writeln!(
                            s,
                            "spot {} {} {} {} {}",
                            v(l.position),
                            v(sp.direction),
                            v(l.intensity),
                            sp.exponent,
                            sp.cutoff
                        );
                    }
                }
                if let Some(k) = l.attenuation {
                    let _ = writeln!(s, "attenuation {}", v(k));
                }
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dragon_loads_and_is_framed() {
        let m = mesh::load(&dragon_path()).unwrap();
        assert_eq!(m.triangles.len(), 47_794);
        let v = MeshView::framing(&dragon_path()).unwrap();
        assert!(v.near > 0.0 && v.far > v.near);
        let c = v.to_peer_config();
        assert_eq!(
            c.lines().filter(|l| l.starts_with("directional ")).count(),
            5
        );
        assert!(c.contains("\nm 32\n"));
        assert!(!c.contains("lighting") && !c.contains("viewer"));
    }

    #[test]
    fn the_fixed_function_keys_come_first_and_follow_their_light() {
        let mut v = MeshView::framing(&dragon_path()).unwrap();
        v.lighting = Lighting::FixedFunction;
        v.local_viewer = true;
        v.point_lights = vec![
            PointLight {
                position: [0.0, 2.0, 0.0],
                intensity: [1.0, 0.5, 0.25],
                spot: Some(Spot {
                    direction: [0.0, -1.0, 0.0],
                    exponent: 8.0,
                    cutoff: 30.0,
                }),
                attenuation: Some([1.0, 0.5, 0.25]),
            },
            PointLight {
                position: [1.0, 1.0, 1.0],
                intensity: [0.5; 3],
                spot: None,
                attenuation: None,
            },
        ];
        let c = v.to_peer_config();
        let lines: Vec<&str> = c.lines().collect();
        assert_eq!(lines[1..3], ["lighting fixed-function", "viewer local"]);
        let spot = lines.iter().position(|l| l.starts_with("spot ")).unwrap();
        assert_eq!(lines[spot], "spot 0 2 0 0 -1 0 1 0.5 0.25 8 30");
        assert_eq!(lines[spot + 1], "attenuation 1 0.5 0.25");
        assert_eq!(lines[spot + 2], "positional 1 1 1 0.5 0.5 0.5");
        assert_eq!(lines.len(), spot + 3);
    }
}
