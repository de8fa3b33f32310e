//! The pipeline of `2(P+R)+1` shading processors (section 3.2) consuming a command stream.
//!
//! The golden model is functional: a command passes through every processor before the next
//! one enters. That is exactly what the systolic hardware computes, because each processor sees
//! the commands in stream order; a *redefine* therefore takes effect from the next object on,
//! in every processor. The timing model adds the when.

pub use crate::processor::Saturations;
use crate::processor::{InFlight, ShadingProcessor};
use proof_fixed::profile::Formats;
use proof_fixed::{Intensity, Profile, Units};
use proof_stream::{Command, Header, Object, Processor, Role, Stream, Surface};

/// The intensity of one surface object leaving the shading stage, with where it belongs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShadedObject {
    pub frame: u32,
    pub x: u32,
    pub y: u32,
    pub intensity: [Intensity; 3],
    pub tag: u64,
}

/// One processor's step on one surface object, for `--pixel` traces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Step {
    pub processor: usize,
    pub role: Role,
    pub slot: u16,
    pub loaded: bool,
    pub counter: i32,
    pub i_in: [Intensity; 3],
    pub i_out: [Intensity; 3],
}

#[derive(Debug, Clone)]
pub struct Pipeline {
    pub processors: Vec<ShadingProcessor>,
    pub units: Units,
    pub formats: Formats,
    pub saturations: Saturations,
    position: PixelPosition,
}

/// Where the pixel-mode markers have got to: *new frame* counts frames from 1, *new scanline*
/// rows from 0 within a frame, *new pixel* pixels from 0 within a row.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PixelPosition {
    pub frame: u32,
    pub x: u32,
    pub y: u32,
}

impl PixelPosition {
    /// Follow `c` if it is a marker; whether it was *new pixel*.
    pub fn advance(&mut self, c: &Command) -> bool {
        match c {
            Command::NewFrame => {
                self.frame += 1;
                self.y = u32::MAX; // the first scanline is y = 0
            }
            Command::NewScanline => {
                self.y = self.y.wrapping_add(1);
                self.x = u32::MAX;
            }
            Command::NewPixel => {
                self.x = self.x.wrapping_add(1);
                return true;
            }
            _ => {}
        }
        false
    }
}

impl Pipeline {
    /// A pipeline of `2·light_pairs + 1` processors of the header's version, all unloaded.
    pub fn new(header: &Header, profile: &Profile) -> Pipeline {
        Pipeline {
            processors: (0..header.processors())
                .map(|i| ShadingProcessor::new(i, header.processor))
                .collect(),
            units: Units::new(profile),
            formats: profile.formats.clone(),
            saturations: Saturations::default(),
            position: PixelPosition::default(),
        }
    }

    /// Feed one command; a surface object comes out shaded, everything else yields nothing
    /// (shadow polygons are removed from the stream after the last processor, section 3.3).
    pub fn command(&mut self, c: &Command) -> Option<ShadedObject> {
        self.command_traced(c, None)
    }

    /// As [`Pipeline::command`], recording each processor's step on a surface into `trace`.
    pub fn command_traced(
        &mut self,
        c: &Command,
        trace: Option<&mut Vec<Step>>,
    ) -> Option<ShadedObject> {
        match *c {
            Command::Define { slot, light } | Command::Redefine { slot, light } => {
                self.load(slot, Some(light))
            }
            Command::Delete { slot } => self.load(slot, None),
            Command::NewFrame | Command::NewScanline | Command::NewPixel => {
                if self.position.advance(c) {
                    self.processors
                        .iter_mut()
                        .for_each(ShadingProcessor::new_pixel);
                }
            }
            Command::Object(Object::Shadow(s)) => {
                for p in &mut self.processors {
                    p.shadow(&s, &self.formats, &mut self.saturations);
                }
            }
            Command::Object(Object::Surface(s)) => return Some(self.surface(&s, trace)),
        }
        None
    }

    /// Load (or, with `None`, delete) a light in slot 0 (processor 0) or a processor pair.
    /// Only the slot's own processors are visited ([`Processor::of_slot`]): a loading mode of
    /// `L` lights costs `O(L)`, not `O(L²)` (a stream may load 65,535 lights).
    fn load(&mut self, slot: u16, light: Option<proof_stream::LightData>) {
        let range = Processor::of_slot(slot);
        let end = range.end.min(self.processors.len());
        for p in &mut self.processors[range.start.min(end)..end] {
            p.light = light;
        }
    }

    fn surface(&mut self, s: &Surface, mut trace: Option<&mut Vec<Step>>) -> ShadedObject {
        // Processor 0 starts from I_in = 0.
        let mut obj = InFlight {
            eye: None,
            factor: None,
            surface: *s,
            normal: s.normal,
            intensity: [Intensity(0); 3],
        };
        for p in &self.processors {
            let i_in = obj.intensity;
            p.surface(&mut obj, &self.units, &self.formats, &mut self.saturations);
            if let Some(t) = trace.as_deref_mut() {
                t.push(Step {
                    processor: p.index,
                    role: p.role,
                    slot: p.slot,
                    loaded: p.light.is_some(),
                    counter: p.counter.value(),
                    i_in,
                    i_out: obj.intensity,
                });
            }
        }
        ShadedObject {
            frame: self.position.frame,
            x: self.position.x,
            y: self.position.y,
            intensity: obj.intensity,
            tag: s.tag,
        }
    }

    /// Run a whole stream, returning every shaded surface object in stream order.
    pub fn run(stream: &Stream, profile: &Profile) -> (Vec<ShadedObject>, Saturations) {
        let mut p = Pipeline::new(&stream.header, profile);
        let out = stream
            .commands
            .iter()
            .filter_map(|c| p.command(c))
            .collect();
        (out, p.saturations)
    }
}
