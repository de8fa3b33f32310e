//! The object stage's output as the command stream of section 3.2: *define* for each light,
//! *new frame*, then per scanline *new scanline* and per pixel *new pixel* followed by the
//! pixel's objects front to back, each a surface (with its coverage mask in the tag) or a
//! shadow polygon.
//!
//! The encoder wants every point in a cube centred at the origin: the whole scene (objects and
//! positional lights) is translated by its centre, which changes no shading (only `P_p - P`
//! enters equation 3), and the cube's half-size `extent` is the largest distance of a point
//! from that centre along an axis, and at least 1 (the printed highlight vector needs
//! `extent > 0.5` in the paper profile; 1 keeps small scenes from that edge).

use crate::{Fragment, ObjectStage, SurfaceFragment};
use proof_fixed::Profile;
use proof_scene::math::{sub, V3};
use proof_scene::{Camera, Highlight, Scene};
use proof_stream::{
    Command, EncodeError, Encoder, Header, Object, ProcessorVersion, ShadowPolygon, Surface,
    WorldLight, FORMAT_VERSION,
};

/// The world → stream encoding of one frame.
pub struct StreamEncoder {
    pub encoder: Encoder,
    /// The scene's centre, subtracted from every point before encoding.
    pub centre: V3,
    pub header: Header,
    /// Each source triangle's material, encoded once.
    materials: Vec<proof_stream::MaterialData>,
}

impl StreamEncoder {
    pub fn new(
        scene: &Scene,
        stage: &ObjectStage,
        profile: &Profile,
        processor: ProcessorVersion,
        highlight: Highlight,
    ) -> Result<StreamEncoder, EncodeError> {
        let (lo, hi) = crate::scene_bounds(scene, true);
        let centre = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
        let mut half = (0..3).map(|k| 0.5 * (hi[k] - lo[k])).fold(0.0, f64::max);
        // A local viewer's eye point may lie `reach` extents out (eye − P must fit the vector
        // format): the cube grows where the camera is farther than that.
        let viewer = (scene.shading.viewer == proof_scene::Viewer::Local)
            .then(|| sub(scene.camera.eye, centre));
        if let Some(v) = viewer {
            let reach = Encoder::viewer_reach(profile);
            half = half.max(v.iter().fold(0.0f64, |m, c| m.max(c.abs())) / reach);
        }
        // A little headroom so that rounding never pushes a point out of the cube.
        let extent = half.max(1.0) * (1.0 + 1e-6);
        let encoder = Encoder::new(
            profile.clone(),
            processor,
            eye(&scene.camera),
            extent,
            highlight,
        )?;
        let encoder = match viewer {
            Some(v) => encoder.with_viewer(v)?,
            None => encoder,
        };
        let header = Header {
            version: FORMAT_VERSION,
            profile: profile.name.clone(),
            processor,
            light_pairs: stage.lights.len() as u16,
        };
        // Each object's materials encoded once, on first use (a material no triangle uses is
        // never refused), per source triangle in the order of `stage.sources`.
        let mut materials = Vec::with_capacity(stage.sources.len());
        for (oi, o) in scene.objects.iter().enumerate() {
            let mesh = &o.mesh;
            let mut encoded: Vec<Option<proof_stream::MaterialData>> =
                vec![None; mesh.materials.len() + 1];
            for t in &mesh.triangles {
                let k = mesh.material_index(t);
                let e = match encoded[k] {
                    Some(e) => e,
                    None => {
                        let m = mesh.material(k);
                        let e =
                            encoder
                                .material(m.ka, m.kd, m.ks, m.m)
                                .map_err(|e| EncodeError {
                                    field: format!("object {oi}: {}", e.field),
                                    message: e.message,
                                })?;
                        *encoded[k].insert(e)
                    }
                };
                materials.push(e);
            }
        }
        debug_assert_eq!(materials.len(), stage.sources.len());
        Ok(StreamEncoder {
            encoder,
            centre,
            header,
            materials,
        })
    }

    /// Loading mode: slot 0 the (summed) ambient light, slot `l` the `l`-th other light.
    pub fn defines(&self, stage: &ObjectStage) -> Result<Vec<Command>, EncodeError> {
        let mut out = Vec::new();
        // A local viewer's eye point is loaded with the ambient light, so processor 0 is
        // loaded (with I_a = 0) even where the scene has no ambient light.
        let ambient = stage.ambient.or(self.encoder.viewer.map(|_| [0.0; 3]));
        if let Some(intensity) = ambient {
            out.push(Command::Define {
                slot: 0,
                light: self.encoder.light(&WorldLight::Ambient { intensity })?,
            });
        }
        for (i, l) in stage.lights.iter().enumerate() {
            let l = match *l {
                WorldLight::Positional {
                    position,
                    intensity,
                    spot,
                    attenuation,
                } => WorldLight::Positional {
                    position: sub(position, self.centre),
                    intensity,
                    spot,
                    attenuation,
                },
                other => other,
            };
            let light = self.encoder.light(&l).map_err(|e| EncodeError {
                field: format!("light {}: {}", i + 1, e.field),
                message: e.message,
            })?;
            out.push(Command::Define {
                slot: i as u16 + 1,
                light,
            });
        }
        Ok(out)
    }

    /// Source triangle `tri`'s encoded material.
    #[inline]
    pub fn material(&self, tri: u32) -> proof_stream::MaterialData {
        self.materials[tri as usize]
    }

    /// A surface fragment's object: its interpolated `N` and `P` (in the centred cube), its
    /// triangle's material, its coverage mask as the tag.
    #[inline]
    pub fn surface(
        &self,
        stage: &ObjectStage,
        s: &SurfaceFragment,
    ) -> Result<Surface, EncodeError> {
        let (n, p) = stage.interpolated(s);
        let material = self.materials[s.tri as usize];
        self.encoder
            .surface_with(n, sub(p, self.centre), material, s.mask)
    }

    /// The commands of one pixel: *new pixel* and its objects.
    pub fn pixel(
        &self,
        stage: &ObjectStage,
        list: &[Fragment],
        out: &mut Vec<Command>,
    ) -> Result<(), EncodeError> {
        out.push(Command::NewPixel);
        for f in list {
            out.push(Command::Object(match f {
                Fragment::Surface(s) => Object::Surface(self.surface(stage, s)?),
                Fragment::Shadow(s) => Object::Shadow(ShadowPolygon {
                    light: s.light,
                    opens: s.opens,
                    tag: 0,
                }),
            }));
        }
        Ok(())
    }
}

/// The paper's constant eye vector `E`: from the target towards the eye, unit.
pub fn eye(camera: &Camera) -> V3 {
    camera.eye_direction()
}
