//! `gouraud`: per surface the vertices' terms of the lights that reach it, interpolated (what
//! the paper replaces), pixel by pixel.

use super::{Pixel, Shader};
use crate::{lit_surfaces, BandOut, Frame, FrameError};
use proof_object::Band;

pub(crate) struct Gouraud;

impl Shader for Gouraud {
    fn pixel(&mut self, frame: &Frame, p: &Pixel, entries: &mut Vec<([f32; 3], u64)>) -> u32 {
        let n = frame.lights.len();
        let before = entries.len();
        lit_surfaces(n, p.list, |s, counters| {
            // Light 0 (ambient) always reaches; light l > 0 where its counter is 0.
            let reaches = |li: usize| li == 0 || counters.get(li).lit();
            let base = s.tri as usize * 3 * n;
            let mut c = [0.0f32; 3];
            for li in (0..n).filter(|&li| reaches(li)) {
                for (k, &w) in s.weights.iter().enumerate() {
                    let v = frame.gouraud[base + k * n + li];
                    for ch in 0..3 {
                        c[ch] += w as f32 * v[ch];
                    }
                }
            }
            entries.push((c.map(|c| c.clamp(0.0, 1.0)), s.mask));
        });
        (entries.len() - before) as u32
    }

    fn finish(self, _: &Frame, _: &Band, _: &mut BandOut) -> Result<(), FrameError> {
        Ok(())
    }
}
