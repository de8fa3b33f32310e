//! The shading modes of a band (docs/render.md), one module each behind [`Shader`]: the band's
//! walk over its pixels ([`crate::Frame`]'s `band`) is the same for all; what a mode does with
//! a pixel's object list, and after the band's last pixel, is its own.
//!
//! - [`lanes`]: `exact` and `simple` on the fast bit-exact lanes, fed straight from the lists
//!   (each surface encoded as its *object* command would be), shaded in bulk at the end;
//! - [`golden`]: the same on the golden processors, command by command (it counts
//!   saturations);
//! - [`float`]: the float lanes, in bulk at the end;
//! - [`gouraud`]: the lights' terms at the vertices, interpolated, pixel by pixel.

pub(crate) mod float;
pub(crate) mod golden;
pub(crate) mod gouraud;
pub(crate) mod lanes;

use crate::{BandOut, Frame, FrameError};
use proof_object::{Band, Fragment};
use proof_stream::Command;

/// One pixel of a band as a mode sees it.
pub(crate) struct Pixel<'a> {
    /// The object list, front to back.
    pub list: &'a [Fragment],
    /// The list's index of its first fragment in the band's fragments.
    pub first: u32,
    /// Surfaces in the list.
    pub surfaces: u32,
    /// The pixel's commands (*new pixel* and its objects), where [`Shader::needs_commands`]
    /// or the stream is recorded; else empty.
    pub commands: &'a [Command],
}

/// A shading mode over one band.
pub(crate) trait Shader {
    /// Whether it shades the pixels' commands (else it reads the lists only).
    fn needs_commands(&self) -> bool {
        false
    }

    /// A *new scanline*.
    fn scanline(&mut self) {}

    /// Pixel `p`: shade it into `entries` now, or keep its surfaces for [`Shader::finish`];
    /// the number of entries it gives.
    fn pixel(&mut self, frame: &Frame, p: &Pixel, entries: &mut Vec<([f32; 3], u64)>) -> u32;

    /// After the band's last pixel: what was kept, shaded into `out`.
    fn finish(self, frame: &Frame, band: &Band, out: &mut BandOut) -> Result<(), FrameError>;
}
