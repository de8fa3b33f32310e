//! Per-pixel maps of a frame for the explorer (docs/explore.md): the error of the exact result
//! against the f64 reference in LSB, the objects per pixel (`o`, shadow polygons included) and
//! the saturations of the golden processors.

use crate::{lit_surfaces, Frame, FrameError};
use proof_object::Fragment;
use rayon::prelude::*;

/// A frame's maps, row-major, top row first, `width × height` each.
#[derive(Debug, Clone)]
pub struct Maps {
    pub width: u32,
    pub height: u32,
    /// Per pixel, the largest `|exact − reference|` over its surfaces and channels, in units of
    /// the intensity's last bit (the reference clamped to [0, 1]); 0 where nothing is shaded.
    pub error_lsb: Vec<f32>,
    /// Per pixel, `o`: the objects of its list (surfaces and shadow polygons).
    pub objects: Vec<u32>,
    /// Per pixel, the saturations the golden processors counted on its surfaces (all kinds).
    pub saturations: Vec<u32>,
}

/// One band's rows of the three maps.
type BandMaps = (Vec<f32>, Vec<u32>, Vec<u32>);

impl Frame {
    /// The frame's maps, from the golden model (`exact` or `simple`: the frame's processor
    /// version) and the f64 reference, bands in parallel.
    pub fn maps(&self) -> Result<Maps, FrameError> {
        let (w, h) = (self.width as usize, self.height as usize);
        let one = (1u64 << self.profile.formats.intensity_bits) as f64;
        let base = self.golden_pipeline();
        let bands: Vec<Result<BandMaps, FrameError>> = (0..self.stage.bands())
            .into_par_iter()
            .map(|b| {
                // 1. The band's lists, and a golden pipeline after the loading mode.
                let band = self.stage.band(b);
                let rows = (band.y1 - band.y0) as usize;
                let mut error = vec![0.0f32; rows * w];
                let mut objects = vec![0u32; rows * w];
                let mut saturations = vec![0u32; rows * w];
                let mut pipe = base.clone();
                let mut cmds = Vec::new();
                let mut exact = Vec::new();
                for y in band.y0..band.y1 {
                    pipe.command(&proof_stream::Command::NewScanline);
                    for x in 0..band.width {
                        let i = (y - band.y0) as usize * w + x as usize;
                        let list = band.pixel(x, y);
                        objects[i] = list.len() as u32;
                        if !list.iter().any(|f| matches!(f, Fragment::Surface(_))) {
                            continue;
                        }
                        // 2. The golden processors on the pixel's commands.
                        cmds.clear();
                        self.enc
                            .pixel(&self.stage, list, &mut cmds)
                            .map_err(|source| FrameError::Pixel { x, y, source })?;
                        let before = pipe.saturations.total();
                        exact.clear();
                        exact.extend(cmds.iter().filter_map(|c| pipe.command(c)));
                        saturations[i] = (pipe.saturations.total() - before) as u32;
                        // 3. The reference on the same surfaces, lit as their counters say.
                        let mut k = 0;
                        let mut worst = 0.0f64;
                        lit_surfaces(self.lights.len(), list, |s, counters| {
                            let lit: Vec<bool> =
                                counters.values().iter().map(|&c| c == 0).collect();
                            let r = self.model.shade(&self.world_surface(s), &self.lights, &lit);
                            if let Some(o) = exact.get(k) {
                                for (got, want) in o.intensity.iter().zip(r) {
                                    let want = want.clamp(0.0, 1.0) * one;
                                    worst = worst.max((got.0 as f64 - want).abs());
                                }
                            }
                            k += 1;
                        });
                        error[i] = worst as f32;
                    }
                }
                Ok((error, objects, saturations))
            })
            .collect();
        let mut maps = Maps {
            width: self.width,
            height: self.height,
            error_lsb: Vec::with_capacity(w * h),
            objects: Vec::with_capacity(w * h),
            saturations: Vec::with_capacity(w * h),
        };
        for b in bands {
            let (e, o, s) = b?;
            maps.error_lsb.extend(e);
            maps.objects.extend(o);
            maps.saturations.extend(s);
        }
        Ok(maps)
    }
}
