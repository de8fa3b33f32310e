//! One frame through the paper's three stages (section 2): the object stage's per-pixel lists,
//! the shading stage, the filter stage. `proof render` and the `render` benchmark both run
//! frames through here, so that the benchmark measures what the command does. See
//! docs/render.md.
//!
//! The shading stage runs, per band of rows and bands in parallel:
//! - `exact` and `simple`: the fast bit-exact lanes (`proof_fast`), fed straight from the
//!   object lists — each surface encoded as its *object* command would be, with the lit mask
//!   its shadow counters give — so no command is built unless the stream is recorded;
//! - the same on the golden model (`Options::golden`: it counts saturations), or where the
//!   lanes do not serve the profile or the lights;
//! - `float` on the fast float path, `gouraud` from the terms at the vertices.

mod maps;
mod modes;
mod trace;
pub use maps::Maps;
pub use trace::{PixelTrace, TracedObject};

use modes::{float::Float, golden::Golden, gouraud::Gouraud, lanes::Lanes, Pixel, Shader};
use proof_fast::float::FloatLights;
use proof_fast::pipeline::Loaded;
use proof_fast::{FastPipeline, Simd};
use proof_filter::{BoxFilter, FilterStage, ReconstructionFilter, Resolved};
use proof_fixed::Profile;
use proof_object::stream::StreamEncoder;
pub use proof_object::ShadowWorld;
use proof_object::{Band, Fragment, ObjectStage, SurfaceFragment};
use proof_reference::Model;
use proof_scene::math::V3;
use proof_scene::{Filter, Material, Scene, ShadingChoice};
use proof_shading::{Pipeline, Saturations};
use proof_stream::{
    Command, EncodeError, Header, ProcessorVersion, ShadowCounters, Stream, WorldLight,
    WorldSurface, UNBOUNDED_COUNTER_BITS,
};
use rayon::prelude::*;

/// Keep the memory that frames free for the next frames: glibc's allocator otherwise serves
/// blocks above 128 KiB (a frame's lists, its resolved surfaces, its image) by fresh `mmap`s
/// and gives freed memory back, so that every frame pays the kernel for zeroed pages again (a
/// fifth of a dragon frame's time in `perf`, as `clear_page`). For a program that renders
/// frame after frame; elsewhere nothing is done.
pub fn reuse_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn mallopt(param: i32, value: i32) -> i32;
        }
        const M_TRIM_THRESHOLD: i32 = -1;
        const M_MMAP_THRESHOLD: i32 = -3;
        // SAFETY: mallopt only sets allocator parameters; 32 MiB is glibc's largest threshold
        // for `mmap` on 64-bit targets.
        unsafe {
            mallopt(M_MMAP_THRESHOLD, 32 << 20);
            mallopt(M_TRIM_THRESHOLD, i32::MAX);
        }
    }
}

/// Why a frame could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FrameError {
    #[error("stream encoding: {0}")]
    Encode(EncodeError),
    #[error("loading the lights: {0}")]
    Lights(EncodeError),
    #[error("pixel {x},{y}: {source}")]
    Pixel { x: u32, y: u32, source: EncodeError },
    #[error("object stage: {0}")]
    Triangles(#[from] proof_object::TooManyTriangles),
}

/// What to do besides the image.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// Shade `exact` and `simple` on the golden model, which counts saturations.
    pub golden: bool,
    /// Keep the frame's command stream (loading mode, *new frame*, every pixel).
    pub record: bool,
}

/// The stream's figures over a frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct FrameStats {
    /// Pixels with at least one surface.
    pub covered: u64,
    pub surfaces: u64,
    pub shadows: u64,
    pub max_surfaces: u32,
    pub max_shadows: u32,
    /// Counted by the golden model only (`Options::golden`).
    pub saturations: Saturations,
}

impl FrameStats {
    fn pixel(&mut self, surfaces: u32, shadows: u32) {
        self.covered += (surfaces > 0) as u64;
        self.surfaces += surfaces as u64;
        self.shadows += shadows as u64;
        self.max_surfaces = self.max_surfaces.max(surfaces);
        self.max_shadows = self.max_shadows.max(shadows);
    }

    fn add(&mut self, o: &FrameStats) {
        self.covered += o.covered;
        self.surfaces += o.surfaces;
        self.shadows += o.shadows;
        self.max_surfaces = self.max_surfaces.max(o.max_surfaces);
        self.max_shadows = self.max_shadows.max(o.max_shadows);
        self.saturations.add(&o.saturations);
    }
}

/// The shading stage's output over a frame.
pub struct Shaded {
    /// Every pixel's shaded surfaces with their coverage masks, for the filter stage.
    pub resolved: Resolved,
    /// With `Options::record`: the frame's command stream from its loading mode on.
    pub commands: Vec<Command>,
    pub stats: FrameStats,
}

/// A frame's image (linear RGB, row-major, top row first) and its stream.
pub struct Rendered {
    pub image: Vec<[f32; 3]>,
    /// With `Options::record`: the frame's command stream from its loading mode on.
    pub commands: Vec<Command>,
    pub stats: FrameStats,
}

/// A frame prepared: the object stage set up, the stream encoding and loading mode fixed.
pub struct Frame {
    stage: ObjectStage,
    enc: StreamEncoder,
    /// Loading mode: a *define* per light, slot 0 the summed ambient light.
    defines: Vec<Command>,
    profile: Profile,
    choice: ShadingChoice,
    /// The frame's light list as the f64 reference sees it: the ambient light, then slots 1...
    lights: Vec<WorldLight>,
    model: Model,
    width: u32,
    height: u32,
    filter_stage: FilterStage,
    /// `exact` and `simple`: the fast lanes (their tables are made once per frame).
    fast: Option<FastPipeline>,
    /// `float`: the lights in f32.
    float_lights: Option<FloatLights>,
    /// Gouraud: each light's term at every vertex (triangle-major), evaluated once.
    gouraud: Vec<[f32; 3]>,
    /// The SIMD level of the fast lanes (`exact`, `simple`, `float`).
    simd: Simd,
}

/// What one band gives back.
#[derive(Default)]
struct BandOut {
    commands: Vec<Command>,
    entries: Vec<([f32; 3], u64)>,
    counts: Vec<u32>,
    stats: FrameStats,
}

impl Frame {
    /// Set up the object stage for `scene` (with `shadows` off it makes no shadow polygon) and
    /// the stream's encoding under `profile`.
    pub fn new(scene: &Scene, profile: &Profile, shadows: bool) -> Result<Frame, FrameError> {
        Self::with_world(scene, profile, shadows, None)
    }

    /// `new`, the shadow polygons made from `world` where given, the `ShadowWorld` of a
    /// scene that differs from `scene` in its camera alone (`ObjectStage::with_world`): the
    /// same frame.
    pub fn with_world(
        scene: &Scene,
        profile: &Profile,
        shadows: bool,
        world: Option<&ShadowWorld>,
    ) -> Result<Frame, FrameError> {
        let stage = ObjectStage::with_world(scene, shadows, world)?;
        let choice = scene.shading.choice;
        let processor = if choice == ShadingChoice::Simple {
            ProcessorVersion::Simple
        } else {
            ProcessorVersion::Normalizing
        };
        let enc = StreamEncoder::new(scene, &stage, profile, processor, scene.shading.highlight)
            .map_err(FrameError::Encode)?;
        let defines = enc.defines(&stage).map_err(FrameError::Lights)?;
        let model = Model {
            eye: scene.camera.eye_direction(),
            highlight: scene.shading.highlight,
            normalize: true,
            viewer: (scene.shading.viewer == proof_scene::Viewer::Local)
                .then_some(scene.camera.eye),
        };
        let mut lights = vec![WorldLight::Ambient {
            intensity: stage.ambient.unwrap_or([0.0; 3]),
        }];
        lights.extend(stage.lights.iter().copied());
        let gouraud = if choice == ShadingChoice::Gouraud {
            vertex_terms(&stage, &lights, &model)
        } else {
            Vec::new()
        };
        let float_lights = (choice == ShadingChoice::Float)
            .then(|| FloatLights::new(&lights, model.eye, model.highlight, true, model.viewer));
        let exact = matches!(choice, ShadingChoice::Exact | ShadingChoice::Simple);
        Ok(Frame {
            width: scene.image.width,
            height: scene.image.height,
            filter_stage: FilterStage::new(
                scene.image.width,
                scene.image.height,
                &stage.pattern,
                match scene.image.filter {
                    Filter::Box => ReconstructionFilter::Box,
                    Filter::Tent => ReconstructionFilter::Tent,
                    Filter::Mitchell => ReconstructionFilter::Mitchell,
                },
                scene.image.background,
            ),
            // Bands run in parallel: each shades on its own thread.
            fast: exact.then(|| FastPipeline::new(profile).with_threads(1)),
            stage,
            enc,
            defines,
            profile: profile.clone(),
            choice,
            lights,
            model,
            float_lights,
            gouraud,
            simd: Simd::active(),
        })
    }

    /// Shade on the fast lanes at the level `simd` (default [`Simd::active`]): the same image
    /// at every level.
    pub fn with_simd(mut self, simd: Simd) -> Frame {
        self.simd = simd;
        self.fast = self.fast.map(|f| f.with_simd(simd));
        self
    }

    /// The SIMD level the fast lanes run at.
    pub fn simd(&self) -> Simd {
        self.simd
    }

    /// The object stage, set up for the scene.
    pub fn stage(&self) -> &ObjectStage {
        &self.stage
    }

    /// The stream's header: profile, processor version, light pairs.
    pub fn header(&self) -> &Header {
        &self.enc.header
    }

    /// The loading mode: a *define* per light, slot 0 the summed ambient light.
    pub fn defines(&self) -> &[Command] {
        &self.defines
    }

    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// The frame's lights as the f64 reference sees them: the ambient light, then slots 1...
    pub fn lights(&self) -> &[WorldLight] {
        &self.lights
    }

    /// The frame's command stream (section 3.2) made in memory, as `proof render --stream`
    /// records it: the header, the loading mode, *new frame*, every scanline and pixel.
    pub fn record_stream(&self) -> Result<Stream, FrameError> {
        let opts = Options {
            golden: false,
            record: true,
        };
        let shaded = self.shade(opts, &|| {})?;
        Ok(Stream {
            header: self.enc.header.clone(),
            commands: shaded.commands,
        })
    }

    /// The golden pipeline after the loading mode and *new frame*.
    pub fn golden_pipeline(&self) -> Pipeline {
        let mut p = Pipeline::new(&self.enc.header, &self.profile);
        for c in self.defines.iter().chain([&Command::NewFrame]) {
            p.command(c);
        }
        p
    }

    /// The shading stage over every band, in parallel; `progress` is called once per band.
    pub fn shade(&self, opts: Options, progress: &(dyn Fn() + Sync)) -> Result<Shaded, FrameError> {
        let lanes = self.lanes(opts);
        let base = self.golden_base(&lanes);
        let outs: Vec<Result<BandOut, FrameError>> = (0..self.stage.bands())
            .into_par_iter()
            .map(|b| {
                let out = self.shade_band(b, &lanes, &base, opts);
                progress();
                out
            })
            .collect();
        let outs = outs.into_iter().collect::<Result<Vec<_>, _>>()?;
        let (stats, commands) = self.gather(&outs, opts);
        let bands: Vec<_> = outs
            .iter()
            .map(|o| (&o.counts[..], &o.entries[..]))
            .collect();
        let resolved = Resolved::from_bands(self.width, self.height, &bands);
        Ok(Shaded {
            resolved,
            commands,
            stats,
        })
    }

    /// The filter stage: the image in linear RGB, row-major, top row first.
    pub fn filter(&self, resolved: &Resolved) -> Vec<[f32; 3]> {
        self.filter_stage.image(resolved)
    }

    /// The shading and filter stages: [`Frame::shade`] then [`Frame::filter`], except that with
    /// the box filter, which reads no neighbour, each band is filtered into its rows of the
    /// image as soon as it is shaded (the same pixels, without assembling the frame's
    /// surfaces first).
    pub fn render(
        &self,
        opts: Options,
        progress: &(dyn Fn() + Sync),
    ) -> Result<Rendered, FrameError> {
        if self.filter_stage.filter != ReconstructionFilter::Box {
            let shaded = self.shade(opts, progress)?;
            return Ok(Rendered {
                image: self.filter(&shaded.resolved),
                commands: shaded.commands,
                stats: shaded.stats,
            });
        }
        let lanes = self.lanes(opts);
        let base = self.golden_base(&lanes);
        let w = self.width as usize;
        let mut image = vec![[0.0f32; 3]; w * self.height as usize];
        let outs: Vec<Result<BandOut, FrameError>> = image
            .par_chunks_mut(w * self.stage.band_rows as usize)
            .enumerate()
            .map(|(b, rows)| {
                let mut out = self.shade_band(b as u32, &lanes, &base, opts)?;
                let mut boxed = BoxFilter::new(&self.filter_stage);
                let mut at = 0;
                for (px, &n) in rows.iter_mut().zip(&out.counts) {
                    *px = boxed.pixel(&out.entries[at..at + n as usize]);
                    at += n as usize;
                }
                out.entries = Vec::new();
                progress();
                Ok(out)
            })
            .collect();
        let outs = outs.into_iter().collect::<Result<Vec<_>, _>>()?;
        let (stats, commands) = self.gather(&outs, opts);
        Ok(Rendered {
            image,
            commands,
            stats,
        })
    }

    /// The golden pipeline the bands start from, where they shade on it.
    fn golden_base(&self, lanes: &Option<Loaded>) -> Option<Pipeline> {
        let golden = matches!(self.choice, ShadingChoice::Exact | ShadingChoice::Simple);
        (golden && lanes.is_none()).then(|| self.golden_pipeline())
    }

    /// The fast lanes with the frame's lights, where they serve the choice and the profile.
    fn lanes(&self, opts: Options) -> Option<Loaded<'_>> {
        match &self.fast {
            Some(fast) if !opts.golden => fast.loaded(&self.enc.header, self.defines.iter()),
            _ => None,
        }
    }

    /// Band `b` through the object stage and the shading stage, in the frame's mode.
    fn shade_band(
        &self,
        b: u32,
        lanes: &Option<Loaded>,
        base: &Option<Pipeline>,
        opts: Options,
    ) -> Result<BandOut, FrameError> {
        let band = self.stage.band(b);
        let record = opts.record;
        match (lanes, base, self.choice) {
            (Some(l), _, _) => self.band(&band, Lanes::new(l, band.fragments.len()), record),
            (None, Some(base), _) => self.band(&band, Golden::new(base), record),
            (None, None, ShadingChoice::Float) => self.band(&band, Float::default(), record),
            (None, None, _) => self.band(&band, Gouraud, record),
        }
    }

    /// The frame's figures and (recorded) command stream from its bands.
    fn gather(&self, outs: &[BandOut], opts: Options) -> (FrameStats, Vec<Command>) {
        let mut stats = FrameStats::default();
        let mut commands = Vec::new();
        if opts.record {
            commands.extend(self.defines.iter().copied());
            commands.push(Command::NewFrame);
        }
        for o in outs {
            stats.add(&o.stats);
            commands.extend_from_slice(&o.commands);
        }
        if opts.record {
            proof_stream::validate::debug_check_commands(
                &self.enc.header,
                &commands,
                &self.profile.formats,
            );
        }
        (stats, commands)
    }

    /// One band through the shading stage in the mode `shader`: per row its *new scanline*,
    /// per pixel its figures, its commands (where the mode shades them or the stream is
    /// recorded) and its entries, then what the mode kept for the band's end.
    fn band<S: Shader>(
        &self,
        band: &Band,
        mut shader: S,
        record: bool,
    ) -> Result<BandOut, FrameError> {
        let mut out = BandOut::default();
        out.counts
            .resize(((band.y1 - band.y0) * band.width) as usize, 0);
        let commands = record || shader.needs_commands();
        let mut cmds = Vec::new();
        for y in band.y0..band.y1 {
            // 1. The row.
            if record {
                out.commands.push(Command::NewScanline);
            }
            shader.scanline();
            let row = ((y - band.y0) * band.width) as usize;
            let offsets = &band.offsets[row..=row + band.width as usize];
            if !commands && offsets[0] == offsets[band.width as usize] {
                continue; // a row without objects: nothing to shade, count or record
            }
            for x in 0..band.width {
                // 2. The pixel: its figures, its commands, its entries.
                let (a, b) = (offsets[x as usize], offsets[x as usize + 1]);
                if a == b && !commands {
                    continue; // most pixels: nothing to shade, count or record
                }
                let list = &band.fragments[a as usize..b as usize];
                let surfaces = list
                    .iter()
                    .filter(|f| matches!(f, Fragment::Surface(_)))
                    .count() as u32;
                out.stats.pixel(surfaces, list.len() as u32 - surfaces);
                if commands {
                    cmds.clear();
                    self.enc
                        .pixel(&self.stage, list, &mut cmds)
                        .map_err(|source| FrameError::Pixel { x, y, source })?;
                }
                let pixel = Pixel {
                    list,
                    first: a,
                    surfaces,
                    commands: &cmds,
                };
                out.counts[row + x as usize] = shader.pixel(self, &pixel, &mut out.entries);
                if record {
                    out.commands.extend_from_slice(&cmds);
                }
            }
        }
        // 3. What the mode kept, shaded.
        shader.finish(self, band, &mut out)?;
        Ok(out)
    }

    /// A surface fragment in world units.
    fn world_surface(&self, s: &SurfaceFragment) -> WorldSurface {
        let (n, p, m) = self.stage.surface(s);
        world_surface(n, p, &m)
    }
}

/// `scene`'s frame under `profile` (with `shadows` off, no shadow polygon) recorded as a
/// command stream in memory ([`Frame::record_stream`]).
pub fn record_stream(
    scene: &Scene,
    profile: &Profile,
    shadows: bool,
) -> Result<Stream, FrameError> {
    Frame::new(scene, profile, shadows)?.record_stream()
}

/// A surface sample with normal `n`, point `p` and material `m`, as the reference takes it.
fn world_surface(n: V3, p: V3, m: &Material) -> WorldSurface {
    WorldSurface {
        normal: n,
        point: p,
        ka: m.ka,
        kd: m.kd,
        ks: m.ks,
        m: m.m,
    }
}

/// Each light's term at every vertex of every source triangle, on the f64 reference.
fn vertex_terms(stage: &ObjectStage, lights: &[WorldLight], model: &Model) -> Vec<[f32; 3]> {
    stage
        .sources
        .par_iter()
        .flat_map_iter(|t| {
            (0..3).flat_map(move |k| {
                let ws = world_surface(t.n[k], t.p[k], &t.material);
                lights.iter().map(move |l| {
                    model
                        .shade(&ws, std::slice::from_ref(l), &[true])
                        .map(|c| c as f32)
                })
            })
        })
        .collect()
}

/// `f` of a pixel's surfaces front to back, each with the shadow counters it arrives with
/// (one per light of the list: light `l` reaches it where its counter is 0), never saturating
/// (the float and Gouraud paths; the exact paths count at the profile's width, as the
/// processors do).
fn lit_surfaces<'a>(
    lights: usize,
    list: &'a [Fragment],
    mut f: impl FnMut(&'a SurfaceFragment, &ShadowCounters),
) {
    let mut counters = ShadowCounters::new(lights.saturating_sub(1), UNBOUNDED_COUNTER_BITS);
    for frag in list {
        match frag {
            Fragment::Shadow(s) => {
                counters.count(s.light, s.opens);
            }
            Fragment::Surface(s) => f(s, &counters),
        }
    }
}
