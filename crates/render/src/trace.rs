//! One pixel followed through the object stage and the shading stage (`proof render --pixel`,
//! the explorer's pixel inspector): its object list front to back and, per surface, each
//! golden processor's `I_in → I_out` (section 3), with the cycles each command takes in the
//! timing model (Table 4).

use crate::{Frame, FrameError};
use proof_object::Fragment;
use proof_scene::math::V3;
use proof_shading::Step;
use proof_timing::Cycles;
use std::fmt;

/// One object of a pixel's list, as the shading stage receives it.
#[derive(Debug, Clone)]
pub enum TracedObject {
    Surface {
        depth: f64,
        mask: u64,
        /// The scene's object (index into `Scene::objects`).
        object: u32,
        normal: V3,
        point: V3,
        kd: V3,
        m: f64,
        /// Each processor's step on the surface, processor 0 first.
        steps: Vec<Step>,
        /// The cycles of its *object* command in each processor (Table 4), processor 0 first.
        cycles: Vec<u32>,
    },
    Shadow {
        depth: f64,
        light: u16,
        opens: bool,
        /// The cycles of its *object* command in each processor.
        cycles: Vec<u32>,
    },
}

/// A pixel's trace: what `proof render --pixel X,Y` prints ([`fmt::Display`]).
#[derive(Debug, Clone)]
pub struct PixelTrace {
    pub x: u32,
    pub y: u32,
    /// Subsamples per pixel (a coverage mask's width).
    pub samples: u32,
    /// Bits of an intensity's fraction: `1.0 = 1 << intensity_bits`.
    pub intensity_bits: u32,
    pub objects: Vec<TracedObject>,
}

impl PixelTrace {
    /// The cycles the pixel's objects take in each processor of the pipeline, summed: the
    /// busiest processor's figure is the pixel's `Δt_pixel` in cycles (section 4).
    pub fn cycles_per_processor(&self) -> Vec<u64> {
        let mut sum: Vec<u64> = Vec::new();
        for o in &self.objects {
            let c = match o {
                TracedObject::Surface { cycles, .. } | TracedObject::Shadow { cycles, .. } => {
                    cycles
                }
            };
            sum.resize(sum.len().max(c.len()), 0);
            for (s, &c) in sum.iter_mut().zip(c) {
                *s += c as u64;
            }
        }
        sum
    }
}

impl Frame {
    /// Pixel `x,y` through the object stage (its list, front to back) and the golden
    /// processors, with each command's cycles in the timing model.
    pub fn trace(&self, x: u32, y: u32) -> Result<PixelTrace, FrameError> {
        // 1. The pixel's object list, and its commands as the stream carries them.
        let stage = &self.stage;
        let band = stage.band(y / stage.band_rows);
        let list = band.pixel(x, y);
        let mut cmds = Vec::new();
        self.enc
            .pixel(stage, list, &mut cmds)
            .map_err(|source| FrameError::Pixel { x, y, source })?;
        // 2. The golden pipeline and the cycle table after the loading mode.
        let mut pipe = self.golden_pipeline();
        let mut cycles = Cycles::new(&self.enc.header, &self.profile.timing);
        for c in &self.defines {
            // The loading mode was accepted by the encoder: the cycle table takes it too.
            let _ = cycles.command(c);
        }
        let mut cost = |c| match cycles.command(c) {
            Ok(Some(k)) => k.to_vec(),
            _ => Vec::new(),
        };
        // 3. Each object (the first command is *new pixel*).
        let mut objects = Vec::with_capacity(list.len());
        for (f, c) in list.iter().zip(cmds.iter().skip(1)) {
            objects.push(match f {
                Fragment::Surface(s) => {
                    let (n, p, m) = stage.surface(s);
                    let mut steps = Vec::new();
                    pipe.command_traced(c, Some(&mut steps));
                    TracedObject::Surface {
                        depth: s.depth,
                        mask: s.mask,
                        object: stage.sources[s.tri as usize].object,
                        normal: n,
                        point: p,
                        kd: m.kd,
                        m: m.m,
                        steps,
                        cycles: cost(c),
                    }
                }
                Fragment::Shadow(s) => {
                    pipe.command(c);
                    TracedObject::Shadow {
                        depth: s.depth,
                        light: s.light,
                        opens: s.opens,
                        cycles: cost(c),
                    }
                }
            });
        }
        Ok(PixelTrace {
            x,
            y,
            samples: stage.samples,
            intensity_bits: self.profile.formats.intensity_bits,
            objects,
        })
    }
}

impl fmt::Display for PixelTrace {
    /// The text of `proof render --pixel` (docs/render.md).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "pixel {},{}: {} objects, front to back",
            self.x,
            self.y,
            self.objects.len()
        )?;
        for o in &self.objects {
            match o {
                TracedObject::Surface {
                    depth,
                    mask,
                    object,
                    normal,
                    point,
                    kd,
                    m,
                    steps,
                    ..
                } => {
                    writeln!(
                        f,
                        "  surface  depth {:.6}  mask {:#018x} ({} of {})  object {}  N {:.4?}  P {:.4?}  k_d {:.3?} m {}",
                        depth,
                        mask,
                        mask.count_ones(),
                        self.samples,
                        object,
                        normal,
                        point,
                        kd,
                        m
                    )?;
                    for st in steps {
                        let v = |i: [proof_fixed::Intensity; 3]| i.map(|v| v.0);
                        writeln!(
                            f,
                            "    processor {:2} {:<9} slot {} {} counter {}: I_in {:?} -> I_out {:?} (1.0 = {})",
                            st.processor,
                            format!("{:?}", st.role),
                            st.slot,
                            if st.loaded { "loaded  " } else { "unloaded" },
                            st.counter,
                            v(st.i_in),
                            v(st.i_out),
                            1u32 << self.intensity_bits
                        )?;
                    }
                }
                TracedObject::Shadow {
                    depth,
                    light,
                    opens,
                    ..
                } => writeln!(
                    f,
                    "  shadow   depth {:.6}  light {}  {}",
                    depth,
                    light,
                    if *opens { "opens" } else { "closes" }
                )?,
            }
        }
        Ok(())
    }
}
