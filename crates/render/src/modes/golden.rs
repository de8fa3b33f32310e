//! `exact` and `simple` on the golden processors: every pixel's commands in stream order, the
//! saturations counted (`--stats`, or where the lanes do not serve the profile or lights).

use super::{Pixel, Shader};
use crate::{BandOut, Frame, FrameError};
use proof_object::Band;
use proof_shading::Pipeline;
use proof_stream::Command;

pub(crate) struct Golden {
    /// The band's pipeline, from the frame's after the loading mode and *new frame*.
    pipe: Pipeline,
}

impl Golden {
    pub fn new(base: &Pipeline) -> Golden {
        Golden { pipe: base.clone() }
    }
}

impl Shader for Golden {
    fn needs_commands(&self) -> bool {
        true
    }

    fn scanline(&mut self) {
        self.pipe.command(&Command::NewScanline);
    }

    fn pixel(&mut self, frame: &Frame, p: &Pixel, entries: &mut Vec<([f32; 3], u64)>) -> u32 {
        let formats = &frame.profile.formats;
        let before = entries.len();
        for c in p.commands {
            if let Some(o) = self.pipe.command(c) {
                let rgb = o.intensity.map(|i| i.to_f64(formats) as f32);
                entries.push((rgb, o.tag));
            }
        }
        (entries.len() - before) as u32
    }

    fn finish(self, _: &Frame, _: &Band, out: &mut BandOut) -> Result<(), FrameError> {
        out.stats.saturations = self.pipe.saturations;
        Ok(())
    }
}
