//! `exact` and `simple` on the fast bit-exact lanes: each surface of a pixel's list encoded as
//! its *object* command would be (in bulk, after the band's last pixel) with the lit mask its
//! shadow counters give, so that no command is built unless the stream is recorded.

use super::{Pixel, Shader};
use crate::{BandOut, Frame, FrameError};
use proof_fast::encode::WorldSurfaces;
use proof_fast::exact::Surfaces;
use proof_fast::pipeline::Loaded;
use proof_fixed::Intensity;
use proof_object::{Band, Fragment};
use proof_stream::ShadowCounters;

/// The lanes' working vectors, kept per thread from band to band (no allocation per band); a
/// band that fails leaves fresh ones to the next.
#[derive(Default)]
struct Scratch {
    world: WorldSurfaces,
    lanes: Surfaces,
    /// Each surface's index in the band's fragments (to name a refused one's pixel).
    places: Vec<u32>,
    masks: Vec<u64>,
    rgb: Vec<[i32; 3]>,
}

impl Scratch {
    fn clear(&mut self) {
        self.world.clear();
        self.lanes.clear();
        self.places.clear();
        self.masks.clear();
        self.rgb.clear();
    }
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

pub(crate) struct Lanes<'a> {
    loaded: &'a Loaded<'a>,
    counters: ShadowCounters,
    scratch: Scratch,
}

impl<'a> Lanes<'a> {
    /// The lanes with the frame's lights, for a band of `fragments` fragments.
    pub fn new(loaded: &'a Loaded<'a>, fragments: usize) -> Lanes<'a> {
        let mut scratch = SCRATCH.with(|s| std::mem::take(&mut *s.borrow_mut()));
        scratch.clear();
        scratch.world.reserve(fragments);
        scratch.masks.reserve(fragments);
        scratch.places.reserve(fragments);
        Lanes {
            loaded,
            counters: loaded.counters(),
            scratch,
        }
    }
}

impl Shader for Lanes<'_> {
    fn pixel(&mut self, frame: &Frame, p: &Pixel, _: &mut Vec<([f32; 3], u64)>) -> u32 {
        // A pixel without surfaces gives no output, and its shadow polygons only move
        // counters that the next *new pixel* resets.
        if p.surfaces == 0 {
            return 0;
        }
        let s = &mut self.scratch;
        self.counters.reset();
        for (k, f) in p.list.iter().enumerate() {
            match f {
                Fragment::Shadow(sh) => {
                    self.counters.count(sh.light, sh.opens);
                }
                Fragment::Surface(sf) => {
                    // What `enc.surface` encodes, encoded in bulk in `finish`.
                    let (n, pt) = frame.stage.interpolated(sf);
                    let pt = [0, 1, 2].map(|k| pt[k] - frame.enc.centre[k]);
                    let m = frame.enc.material(sf.tri);
                    s.world.push(n, pt, m, self.counters.lit_mask());
                    s.masks.push(sf.mask);
                    s.places.push(p.first + k as u32);
                }
            }
        }
        p.surfaces
    }

    fn finish(mut self, frame: &Frame, band: &Band, out: &mut BandOut) -> Result<(), FrameError> {
        let formats = &frame.profile.formats;
        let s = &mut self.scratch;
        // 1. The band's surfaces encoded; a refused one is named by its pixel.
        s.lanes.reserve(s.world.len());
        if let Err(i) = s.world.encode_into(&frame.enc.encoder, &mut s.lanes) {
            let at = s.places[i];
            let pixel = band.offsets.partition_point(|&o| o <= at) as u32 - 1;
            let (x, y) = (pixel % band.width, band.y0 + pixel / band.width);
            let source = match band.fragments[at as usize] {
                Fragment::Surface(sf) => frame.enc.surface(&frame.stage, &sf).err(),
                Fragment::Shadow(_) => None,
            }
            .expect("the bulk encoding refuses a surface the encoder refuses");
            return Err(FrameError::Pixel { x, y, source });
        }
        // 2. Shaded on the lanes, into the band's entries.
        s.rgb.resize(s.lanes.len(), [0; 3]);
        self.loaded.shade(&s.lanes, &mut s.rgb);
        out.entries = s
            .rgb
            .iter()
            .zip(&s.masks)
            .map(|(c, &m)| (c.map(|v| Intensity(v as u32).to_f64(formats) as f32), m))
            .collect();
        // 3. The working vectors back to the thread.
        SCRATCH.with(|t| *t.borrow_mut() = self.scratch);
        Ok(())
    }
}
