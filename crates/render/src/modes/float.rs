//! `float`: the f32 lanes of `proof_fast::float` on the band's surfaces in world units, lit as
//! their (never saturating) counters say, shaded in bulk after the band's last pixel.

use super::{Pixel, Shader};
use crate::{lit_surfaces, BandOut, Frame, FrameError};
use proof_fast::float::FloatSurfaces;
use proof_object::Band;

#[derive(Default)]
pub(crate) struct Float {
    surfaces: FloatSurfaces,
    /// Each surface's coverage mask.
    masks: Vec<u64>,
}

impl Shader for Float {
    fn pixel(&mut self, frame: &Frame, p: &Pixel, _: &mut Vec<([f32; 3], u64)>) -> u32 {
        lit_surfaces(frame.lights.len(), p.list, |s, counters| {
            self.surfaces
                .push_counters(&frame.world_surface(s), counters.values());
            self.masks.push(s.mask);
        });
        p.surfaces
    }

    fn finish(self, frame: &Frame, _: &Band, out: &mut BandOut) -> Result<(), FrameError> {
        let mut rgb = vec![[0.0f32; 3]; self.surfaces.len()];
        let lights = frame
            .float_lights
            .as_ref()
            .expect("the float choice's lights");
        proof_fast::float::shade_at(frame.simd, lights, &self.surfaces, 0, &mut rgb);
        out.entries = rgb
            .iter()
            .zip(&self.masks)
            .map(|(c, &m)| (c.map(|v| v.clamp(0.0, 1.0)), m))
            .collect();
        Ok(())
    }
}
