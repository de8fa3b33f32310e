//! The fast shading stage on a command stream: the same interface and the same outputs as
//! `proof_shading::Pipeline::run`.
//!
//! The stream is cut into batches at every loading command (a batch shares one set of lights);
//! each surface carries its lit mask (which pairs' shadow counters are 0 when it arrives), so
//! shadow polygons need no lanes. Batches are shaded a lane vector at a time (16 objects on
//! AVX-512, 8 on AVX2, 4 on NEON), split over the available cores.

use crate::exact::{self, Layout, Lights, Surfaces};
use crate::simd::Simd;
use proof_fixed::{Intensity, Profile};
use proof_shading::{Pipeline, PixelPosition, ShadedObject};
use proof_stream::{Command, Header, LightData, Object, ShadowCounters, Stream};

/// The fast shading stage for one profile.
#[derive(Debug, Clone)]
pub struct FastPipeline {
    layout: Option<Layout>,
    profile: Profile,
    threads: usize,
    simd: Simd,
}

/// Where each shaded object belongs.
#[derive(Debug, Clone, Copy)]
struct Place {
    at: PixelPosition,
    tag: u64,
}

impl FastPipeline {
    pub fn new(profile: &Profile) -> FastPipeline {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        FastPipeline {
            layout: Layout::new(profile),
            profile: profile.clone(),
            threads,
            simd: Simd::active(),
        }
    }

    /// Run the lanes at the level `simd` (default [`Simd::active`]).
    pub fn with_simd(mut self, simd: Simd) -> FastPipeline {
        self.simd = simd;
        self
    }

    /// The SIMD level the lanes run at.
    pub fn simd(&self) -> Simd {
        self.simd
    }

    /// [`Layout::with_exponent_tables_after`] (for tests).
    #[doc(hidden)]
    pub fn with_exponent_tables_after(mut self, objects: u32) -> FastPipeline {
        self.layout = self.layout.map(|l| l.with_exponent_tables_after(objects));
        self
    }

    /// Use at most `n` threads (1: single core).
    pub fn with_threads(mut self, n: usize) -> FastPipeline {
        self.threads = n.max(1);
        self
    }

    /// Whether the profile runs on the lanes (else every stream goes to the golden model).
    pub fn is_fast(&self) -> bool {
        self.layout.is_some()
    }

    /// Shade a stream: every surface object in stream order, bit-identical to the golden model.
    pub fn run(&self, stream: &Stream) -> Vec<ShadedObject> {
        self.run_commands(&stream.header, stream.commands.iter())
    }

    /// Shade commands under `header` (e.g. a frame's loading commands chained with one band of
    /// its pixels), as [`FastPipeline::run`].
    pub fn run_commands<'a>(
        &self,
        header: &Header,
        commands: impl Iterator<Item = &'a Command> + Clone,
    ) -> Vec<ShadedObject> {
        self.try_fast(header, commands.clone()).unwrap_or_else(|| {
            let mut p = Pipeline::new(header, &self.profile);
            commands.filter_map(|c| p.command(c)).collect()
        })
    }

    fn try_fast<'a>(
        &self,
        h: &Header,
        commands: impl Iterator<Item = &'a Command>,
    ) -> Option<Vec<ShadedObject>> {
        let layout = self.layout.as_ref()?;
        let counter_bits = self.profile.formats.shadow_counter_bits;
        let mut slots: Vec<Option<LightData>> = vec![None; h.light_pairs as usize + 1];
        let mut lights = Lights::new(layout, h.processor, &slots)?;
        let mut counters = ShadowCounters::new(slots.len() - 1, counter_bits);
        let mut at = PixelPosition::default();
        let mut batch = Surfaces::default();
        let mut places = Vec::new();
        let mut out: Vec<ShadedObject> = Vec::new();
        for c in commands {
            match *c {
                Command::Define { slot, light } | Command::Redefine { slot, light } => {
                    self.flush(layout, &lights, &mut batch, &mut places, &mut out);
                    slots[slot as usize] = Some(light);
                    lights = Lights::new(layout, h.processor, &slots)?;
                }
                Command::Delete { slot } => {
                    self.flush(layout, &lights, &mut batch, &mut places, &mut out);
                    slots[slot as usize] = None;
                    lights = Lights::new(layout, h.processor, &slots)?;
                }
                Command::NewFrame | Command::NewScanline | Command::NewPixel => {
                    if at.advance(c) {
                        counters.reset();
                    }
                }
                Command::Object(Object::Shadow(s)) => {
                    // The pair's counter, one per light (both processors count alike).
                    counters.count(s.light, s.opens);
                }
                Command::Object(Object::Surface(s)) => {
                    batch.push(&s, counters.lit_mask());
                    places.push(Place { at, tag: s.tag });
                }
            }
        }
        self.flush(layout, &lights, &mut batch, &mut places, &mut out);
        Some(out)
    }

    /// The lanes of a frame whose lights are all loaded by `loading` (its *define*,
    /// *redefine* and *delete* commands) before its first pixel, for a caller that lays out
    /// the surfaces itself (the renderer: straight from the object stage's lists, with no
    /// commands); `None` where [`FastPipeline::run_commands`] would use the golden model.
    pub fn loaded<'a>(
        &self,
        header: &Header,
        loading: impl Iterator<Item = &'a Command>,
    ) -> Option<Loaded<'_>> {
        let layout = self.layout.as_ref()?;
        let mut slots: Vec<Option<LightData>> = vec![None; header.light_pairs as usize + 1];
        for c in loading {
            match *c {
                Command::Define { slot, light } | Command::Redefine { slot, light } => {
                    slots[slot as usize] = Some(light)
                }
                Command::Delete { slot } => slots[slot as usize] = None,
                _ => {}
            }
        }
        Some(Loaded {
            layout,
            lights: Lights::new(layout, header.processor, &slots)?,
            counter_bits: self.profile.formats.shadow_counter_bits,
            pairs: slots.len() - 1,
            threads: self.threads,
            simd: self.simd,
        })
    }

    fn flush(
        &self,
        layout: &Layout,
        lights: &Lights,
        batch: &mut Surfaces,
        places: &mut Vec<Place>,
        out: &mut Vec<ShadedObject>,
    ) {
        if batch.is_empty() {
            return;
        }
        let mut rgb = vec![[0i32; 3]; batch.len()];
        shade_parallel(self.simd, layout, lights, batch, &mut rgb, self.threads);
        out.extend(places.iter().zip(&rgb).map(|(p, c)| ShadedObject {
            frame: p.at.frame,
            x: p.at.x,
            y: p.at.y,
            intensity: c.map(|v| Intensity(v as u32)),
            tag: p.tag,
        }));
        batch.clear();
        places.clear();
    }
}

/// The fast path with a frame's lights loaded ([`FastPipeline::loaded`]).
#[derive(Debug, Clone)]
pub struct Loaded<'a> {
    layout: &'a Layout,
    lights: Lights,
    counter_bits: u32,
    pairs: usize,
    threads: usize,
    simd: Simd,
}

impl Loaded<'_> {
    /// Shadow counters for a new pixel, of the profile's width: slot 0 (ambient, never
    /// counted) and one per pair.
    pub fn counters(&self) -> ShadowCounters {
        ShadowCounters::new(self.pairs, self.counter_bits)
    }

    /// Shade `s` into `out` (one RGB per surface, raw intensities), bit-identical to the
    /// golden model.
    pub fn shade(&self, s: &Surfaces, out: &mut [[i32; 3]]) {
        shade_parallel(self.simd, self.layout, &self.lights, s, out, self.threads);
    }
}

/// Run `f(start, out_part)` over contiguous parts of `out` on `threads` scoped threads, each
/// part a multiple of 16 objects (whole lane vectors at every level); small jobs stay on one
/// thread. The parts are dealt out as the threads ask for them (about 16 a thread), not one
/// fixed half each: a core that is slower for a while (another process on it, a smaller core)
/// then takes fewer parts instead of holding up the frame.
pub fn split<T: Send>(out: &mut [T], threads: usize, f: impl Fn(usize, &mut [T]) + Sync) {
    const MIN_PER_THREAD: usize = 4096;
    const MIN_PART: usize = 2048;
    const PARTS_PER_THREAD: usize = 16;
    let n = out.len();
    let threads = threads.min(n.div_ceil(MIN_PER_THREAD)).max(1);
    if threads == 1 {
        return f(0, out);
    }
    let per = n
        .div_ceil(threads * PARTS_PER_THREAD)
        .max(MIN_PART)
        .div_ceil(16)
        * 16;
    let parts = std::sync::Mutex::new(out.chunks_mut(per).enumerate());
    let (f, parts) = (&f, &parts);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(move || loop {
                // (The lock is held only to take the next part.)
                let next = parts.lock().unwrap_or_else(|e| e.into_inner()).next();
                let Some((k, part)) = next else { break };
                f(k * per, part);
            });
        }
    });
}

/// Shade a batch of the exact path over `threads` cores, at the level `simd`.
pub fn shade_parallel(
    simd: Simd,
    layout: &Layout,
    lights: &Lights,
    s: &Surfaces,
    out: &mut [[i32; 3]],
    threads: usize,
) {
    split(out, threads, |start, part| {
        exact::shade_at(simd, layout, lights, s, start, part)
    });
}

#[cfg(test)]
mod tests {
    use super::split;

    /// Every element is written once, by the part that starts at a whole lane vector and
    /// holds it, whatever the threads and the length.
    #[test]
    fn split_covers_every_element_once_in_whole_vectors() {
        for (n, threads) in [
            (0, 2),
            (17, 2),
            (4096, 2),
            (100_003, 2),
            (100_003, 3),
            (9000, 8),
        ] {
            let mut out = vec![usize::MAX; n];
            let calls = std::sync::atomic::AtomicUsize::new(0);
            split(&mut out, threads, |start, part| {
                assert_eq!(start % 16, 0, "part at {start}");
                calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                for (i, v) in part.iter_mut().enumerate() {
                    assert_eq!(*v, usize::MAX, "element {} written twice", start + i);
                    *v = start + i;
                }
            });
            assert!(out.iter().enumerate().all(|(i, &v)| v == i), "n = {n}");
            let parts = calls.into_inner();
            if n >= 100_000 {
                assert!(
                    parts > threads,
                    "{parts} parts for {threads} threads: not dealt out"
                );
            }
        }
    }
}
