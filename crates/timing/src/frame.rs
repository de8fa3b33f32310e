//! A command stream through `p` parallel pipelines (Table 5's `p`), frame by frame.
//!
//! Each frame (the commands from one *new frame* to the next) runs on `p` pipelines that start
//! empty at cycle 0 (the filter stage needs a frame whole, so a frame ends when its last pixel
//! has left every pipeline). The frame's pixels are dealt to the pipelines by a [`Deal`]:
//! interleaved pixels, interleaved scanlines or interleaved tiles. Loading commands go to
//! every pipeline (each has its own processors to load), as do *new frame* and *new scanline*;
//! a *new pixel* and the pixel's objects go to its pipeline only. Commands before the first
//! *new frame* (the initial loading) are timed the same way as a setup run.
//!
//! Measured per frame: its cycles (the last pipeline's finish), each pipeline's finish and
//! per-processor busy / stalled / idle cycles, the objects per pixel as the stream has them,
//! each pixel's cycles (the time its pipeline's output advanced for it), the latency of each
//! object and pixel, and Table 5's throughput time per pixel (the sum of the latencies of its
//! objects; see `docs/timing.md`).

use crate::cycles::{command_error, Cycles};
use crate::pipeline::{Feed, ProcessorStats, TimedPipeline};
use crate::TimingError;
use proof_fixed::profile::Timing;
use proof_stream::{Command, Object, Stream};

/// How the pixels of a frame are dealt to `p` pipelines.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Deal {
    /// Pixel `y·W + x` goes to pipeline `(y·W + x) mod p`.
    Pixels,
    /// Scanline `y` goes to pipeline `y mod p`.
    Scanlines,
    /// Tile `(x / w, y / h)`, numbered row by row, goes to pipeline `tile mod p`.
    Tiles { width: u32, height: u32 },
}

impl Deal {
    pub fn name(&self) -> String {
        match self {
            Deal::Pixels => "pixels".into(),
            Deal::Scanlines => "scanlines".into(),
            Deal::Tiles { width, height } => format!("tiles:{width}x{height}"),
        }
    }

    /// `pixels`, `scanlines`, `tiles` (8x8) or `tiles:WxH`.
    pub fn parse(s: &str) -> Result<Deal, String> {
        match s {
            "pixels" => Ok(Deal::Pixels),
            "scanlines" => Ok(Deal::Scanlines),
            "tiles" => Ok(Deal::Tiles {
                width: 8,
                height: 8,
            }),
            _ => {
                let size = s.strip_prefix("tiles:").ok_or_else(|| {
                    format!("unknown dealing `{s}`: use pixels, scanlines, tiles or tiles:WxH")
                })?;
                let (w, h) = size
                    .split_once('x')
                    .ok_or_else(|| format!("tile size `{size}`: write it WxH, e.g. 8x8"))?;
                let parse = |v: &str| match v.parse::<u32>() {
                    Ok(v) if v > 0 => Ok(v),
                    _ => Err(format!(
                        "tile size `{size}`: width and height must be positive integers"
                    )),
                };
                Ok(Deal::Tiles {
                    width: parse(w)?,
                    height: parse(h)?,
                })
            }
        }
    }

    /// The pipeline of pixel (x, y) of a frame `width` pixels wide, of `p`.
    pub fn pipeline(&self, x: u32, y: u32, width: u32, p: usize) -> usize {
        let index = match *self {
            Deal::Pixels => y as u64 * width as u64 + x as u64,
            Deal::Scanlines => y as u64,
            Deal::Tiles {
                width: w,
                height: h,
            } => {
                let per_row = width.div_ceil(w).max(1) as u64;
                (y / h) as u64 * per_row + (x / w) as u64
            }
        };
        (index % p as u64) as usize
    }
}

/// The largest frame (longest scanline × scanlines) whose pixels' cycles are recorded: 2^28
/// (16384 × 16384, 1 GiB). A stream of a few long scanlines among many empty ones would
/// otherwise ask for a huge heat map.
pub const MAX_RECORDED_PIXELS: u64 = 1 << 28;

/// How to run the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SimConfig {
    /// `p`, the parallel pipelines (at least 1).
    pub pipelines: usize,
    pub deal: Deal,
    /// Commands that may wait between two processors (0: systolic hand-over).
    pub buffer_depth: usize,
    pub feed: Feed,
    /// Keep each pixel's cycles (for the heat map), for frames of at most
    /// [`MAX_RECORDED_PIXELS`] (width × height).
    pub record_pixels: bool,
}

impl Default for SimConfig {
    fn default() -> SimConfig {
        SimConfig {
            pipelines: 1,
            deal: Deal::Pixels,
            buffer_depth: 0,
            feed: Feed::Saturated,
            record_pixels: false,
        }
    }
}

/// Minimum, maximum and mean of a measured quantity (in cycles).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Summary {
    pub count: u64,
    pub min: u64,
    pub max: u64,
    pub sum: u64,
}

impl Summary {
    fn add(&mut self, v: u64) {
        if self.count == 0 || v < self.min {
            self.min = v;
        }
        self.max = self.max.max(v);
        self.sum += v;
        self.count += 1;
    }
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum as f64 / self.count as f64
        }
    }
}

/// One pipeline's share of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineReport {
    /// When its last command left its last processor.
    pub finish: u64,
    pub pixels: u64,
    /// Commands that cost cycles (objects and loading commands).
    pub commands: u64,
    pub processors: Vec<ProcessorStats>,
}

/// The timing of one frame (or of the setup before the first frame: `frame == 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameReport {
    /// 1 for the first frame; 0 for the commands before it.
    pub frame: usize,
    /// The longest scanline and the scanlines of the frame.
    pub width: u32,
    pub height: u32,
    pub pixels: u64,
    pub surfaces: u64,
    pub shadows: u64,
    /// Define, redefine and delete commands.
    pub loads: u64,
    /// `(R, P, S)` loaded when the frame began (`Cycles::lights`).
    pub lights: (u32, u32, u32),
    /// Whether a local viewer's eye point was loaded when the frame began (past the paper).
    pub local_viewer: bool,
    /// The beat (slowest processor per surface, with hand-over) when the frame began.
    pub beat: u32,
    /// The empty-pipeline latency of a surface when the frame began.
    pub surface_latency: u64,
    /// The frame's cycles: the latest pipeline finish.
    pub cycles: u64,
    pub pipelines: Vec<PipelineReport>,
    /// `objects_per_pixel[n]`: pixels with `n` objects (surfaces and shadow polygons).
    pub objects_per_pixel: Vec<u64>,
    pub surfaces_per_pixel: Vec<u64>,
    /// Each pixel's cycles, row-major `width × height`, when recorded (pixels the stream has
    /// not got are 0); empty when not recorded or larger than [`MAX_RECORDED_PIXELS`].
    pub pixel_cycles: Vec<u32>,
    /// The cycles by which a pixel's pipeline output advanced for it (time per pixel).
    pub pixel_time: Summary,
    /// From its first object's start in processor 0 to its last object's leaving the last
    /// processor, over pixels with objects.
    pub pixel_latency: Summary,
    /// From an object's start in processor 0 to its leaving the last processor.
    pub object_latency: Summary,
    /// The sum of the latencies of a pixel's objects: Table 5's `Δt_tp` (`docs/timing.md`).
    pub throughput_time: Summary,
}

impl FrameReport {
    /// Objects per pixel, `o` (surfaces and shadow polygons).
    pub fn objects_mean(&self) -> f64 {
        if self.pixels == 0 {
            0.0
        } else {
            (self.surfaces + self.shadows) as f64 / self.pixels as f64
        }
    }

    /// Latest pipeline finish over the mean finish, minus 1: 0 when the pipelines are balanced.
    pub fn imbalance(&self) -> f64 {
        let mean = self.pipelines.iter().map(|p| p.finish as f64).sum::<f64>()
            / self.pipelines.len().max(1) as f64;
        if mean == 0.0 {
            0.0
        } else {
            self.cycles as f64 / mean - 1.0
        }
    }

    /// Busy, stalled and idle cycles of processor `i` summed over the pipelines.
    pub fn processor_total(&self, i: usize) -> ProcessorStats {
        let mut t = ProcessorStats::default();
        for p in &self.pipelines {
            t.busy += p.processors[i].busy;
            t.stalled += p.processors[i].stalled;
            t.idle += p.processors[i].idle;
        }
        t
    }
}

/// A whole stream's timing.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    pub processors: usize,
    pub config: SimConfig,
    /// The commands before the first *new frame*, if any.
    pub setup: Option<FrameReport>,
    pub frames: Vec<FrameReport>,
}

/// The pixel being fed (one at a time: a pixel's commands are consecutive in the stream).
#[derive(Debug, Clone, Copy)]
struct OpenPixel {
    pipeline: usize,
    x: u32,
    y: u32,
    objects: u64,
    surfaces: u64,
    first_start: Option<u64>,
    last_out: Option<u64>,
    latency_sum: u64,
}

/// One frame on `p` pipelines, being fed.
struct Run {
    report: FrameReport,
    pipes: Vec<TimedPipeline>,
    /// Per pipeline: commands pushed and pixels begun (for the feed), and when its output last
    /// completed a pixel.
    fed: Vec<(u64, u64)>,
    done: Vec<u64>,
    pixels_dealt: Vec<u64>,
    interval: Option<(bool, u64)>,
    x: Option<u32>,
    y: Option<u32>,
    pixel: Option<OpenPixel>,
}

impl Run {
    fn new(frame: usize, size: (u32, u32), cycles: &Cycles, config: &SimConfig) -> Run {
        let p = config.pipelines;
        let beat = cycles.beat();
        let interval = match config.feed {
            Feed::Saturated => None,
            Feed::Objects(i) => Some((false, i)),
            Feed::Pixels(i) => Some((true, i)),
            Feed::Beat => Some((false, beat as u64)),
        };
        let (width, height) = size;
        Run {
            report: FrameReport {
                frame,
                width,
                height,
                pixels: 0,
                surfaces: 0,
                shadows: 0,
                loads: 0,
                lights: cycles.lights(),
                local_viewer: cycles.local_viewer(),
                beat,
                surface_latency: cycles.latency(),
                cycles: 0,
                pipelines: Vec::new(),
                objects_per_pixel: Vec::new(),
                surfaces_per_pixel: Vec::new(),
                pixel_cycles: if config.record_pixels
                    && width as u64 * height as u64 <= MAX_RECORDED_PIXELS
                {
                    vec![0; width as usize * height as usize]
                } else {
                    Vec::new()
                },
                pixel_time: Summary::default(),
                pixel_latency: Summary::default(),
                object_latency: Summary::default(),
                throughput_time: Summary::default(),
            },
            pipes: (0..p)
                .map(|_| TimedPipeline::new(cycles.handover(), config.buffer_depth))
                .collect(),
            fed: vec![(0, 0); p],
            done: vec![0; p],
            pixels_dealt: vec![0; p],
            interval,
            x: None,
            y: None,
            pixel: None,
        }
    }

    /// When the next command of pipeline `j` reaches it.
    fn available(&self, j: usize) -> u64 {
        match self.interval {
            None => 0,
            Some((false, i)) => self.fed[j].0 * i,
            Some((true, i)) => self.fed[j].1.saturating_sub(1) * i,
        }
    }

    fn push(&mut self, j: usize, cycles: &[u32]) -> (u64, u64) {
        let at = self.available(j);
        self.fed[j].0 += 1;
        self.pipes[j].push(cycles, at)
    }

    fn broadcast(&mut self, cycles: &[u32]) {
        for j in 0..self.pipes.len() {
            self.push(j, cycles);
        }
    }

    /// Close the pixel being fed: its statistics and its cycles.
    fn close_pixel(&mut self) {
        let Some(px) = self.pixel.take() else { return };
        let r = &mut self.report;
        bump(&mut r.objects_per_pixel, px.objects);
        bump(&mut r.surfaces_per_pixel, px.surfaces);
        let time = match (px.first_start, px.last_out) {
            (Some(first), Some(last)) => {
                r.pixel_latency.add(last - first);
                if px.objects > 0 {
                    r.throughput_time.add(px.latency_sum);
                }
                let t = last - self.done[px.pipeline];
                self.done[px.pipeline] = last;
                t
            }
            _ => 0,
        };
        r.pixel_time.add(time);
        if !r.pixel_cycles.is_empty() && px.x < r.width && px.y < r.height {
            r.pixel_cycles[px.y as usize * r.width as usize + px.x as usize] =
                time.min(u32::MAX as u64) as u32;
        }
    }

    fn finish(mut self) -> FrameReport {
        self.close_pixel();
        let mut r = self.report;
        r.pipelines = self
            .pipes
            .iter()
            .zip(&self.pixels_dealt)
            .map(|(p, &pixels)| PipelineReport {
                finish: p.finish(),
                pixels,
                commands: p.commands(),
                processors: p.stats(),
            })
            .collect();
        r.cycles = r.pipelines.iter().map(|p| p.finish).max().unwrap_or(0);
        r
    }
}

fn bump(hist: &mut Vec<u64>, n: u64) {
    let n = n as usize;
    if hist.len() <= n {
        hist.resize(n + 1, 0);
    }
    hist[n] += 1;
}

/// The width (longest scanline) and height (scanlines) of every frame, in order.
fn frame_sizes(commands: &[Command]) -> Vec<(u32, u32)> {
    let mut sizes = Vec::new();
    let (mut w, mut h, mut x) = (0u32, 0u32, 0u32);
    let mut in_frame = false;
    for c in commands {
        match c {
            Command::NewFrame => {
                if in_frame {
                    sizes.push((w, h));
                }
                in_frame = true;
                (w, h, x) = (0, 0, 0);
            }
            Command::NewScanline => {
                h += 1;
                x = 0;
            }
            Command::NewPixel => {
                x += 1;
                w = w.max(x);
            }
            _ => {}
        }
    }
    if in_frame {
        sizes.push((w, h));
    }
    sizes
}

/// Simulate `stream` with the cycle counts of `timing` (Table 4 and the keys of
/// `docs/timing.md`) on `config.pipelines` pipelines.
pub fn simulate(
    stream: &Stream,
    timing: &Timing,
    config: &SimConfig,
) -> Result<Report, TimingError> {
    // Step 1: check the configuration.
    if config.pipelines == 0 {
        return Err(TimingError::Input(
            "the number of pipelines p must be at least 1".into(),
        ));
    }
    if matches!(config.feed, Feed::Objects(0) | Feed::Pixels(0)) {
        return Err(TimingError::Input(
            "a feed interval must be at least 1 cycle".into(),
        ));
    }
    if let Deal::Tiles { width: 0, .. } | Deal::Tiles { height: 0, .. } = config.deal {
        return Err(TimingError::Input(
            "tiles must be at least 1x1 pixels".into(),
        ));
    }
    let mut cycles = Cycles::new(&stream.header, timing);
    let sizes = frame_sizes(&stream.commands);
    let mut report = Report {
        processors: cycles.processors(),
        config: *config,
        setup: None,
        frames: Vec::new(),
    };

    // Step 2: feed the commands, one frame at a time.
    let mut run = Run::new(0, (0, 0), &cycles, config);
    let mut in_frame = false;
    let mut started = 0;
    for (index, c) in stream.commands.iter().enumerate() {
        // A new frame closes the run before it and starts one on empty pipelines.
        if let Command::NewFrame = c {
            let next = Run::new(started + 1, sizes[started], &cycles, config);
            started += 1;
            let done = std::mem::replace(&mut run, next).finish();
            if in_frame {
                report.frames.push(done);
            } else if done.pipelines.iter().any(|p| p.commands > 0) {
                report.setup = Some(done);
            }
            in_frame = true;
        }
        let cost = cycles.command(c).map_err(|m| command_error(index, c, m))?;
        match c {
            Command::Define { .. } | Command::Redefine { .. } | Command::Delete { .. } => {
                run.report.loads += 1;
                if let Some(cost) = cost {
                    run.broadcast(cost);
                }
            }
            Command::NewFrame => {
                if let Some(cost) = cost {
                    run.broadcast(cost);
                }
            }
            Command::NewScanline => {
                if !in_frame {
                    return Err(command_error(index, c, "scanline before any frame".into()));
                }
                run.close_pixel();
                run.y = Some(run.y.map_or(0, |y| y + 1));
                run.x = None;
                if let Some(cost) = cost {
                    run.broadcast(cost);
                }
            }
            Command::NewPixel => {
                let Some(y) = run.y else {
                    return Err(command_error(
                        index,
                        c,
                        "pixel before any scanline of the frame".into(),
                    ));
                };
                run.close_pixel();
                let x = run.x.map_or(0, |x| x + 1);
                run.x = Some(x);
                let j = config
                    .deal
                    .pipeline(x, y, run.report.width, config.pipelines);
                run.report.pixels += 1;
                run.pixels_dealt[j] += 1;
                run.fed[j].1 += 1;
                let mut px = OpenPixel {
                    pipeline: j,
                    x,
                    y,
                    objects: 0,
                    surfaces: 0,
                    first_start: None,
                    last_out: None,
                    latency_sum: 0,
                };
                if let Some(cost) = cost {
                    let (start, out) = run.push(j, cost);
                    px.first_start = Some(start);
                    px.last_out = Some(out);
                }
                run.pixel = Some(px);
            }
            Command::Object(o) => {
                let Some(mut px) = run.pixel else {
                    return Err(command_error(
                        index,
                        c,
                        "object before any pixel of the scanline".into(),
                    ));
                };
                let cost = cost.expect("objects always cost cycles");
                let (start, out) = run.push(px.pipeline, cost);
                px.objects += 1;
                match o {
                    Object::Surface(_) => {
                        px.surfaces += 1;
                        run.report.surfaces += 1;
                    }
                    Object::Shadow(_) => run.report.shadows += 1,
                }
                px.first_start.get_or_insert(start);
                px.last_out = Some(out);
                px.latency_sum += out - start;
                run.report.object_latency.add(out - start);
                run.pixel = Some(px);
            }
        }
    }

    // Step 3: close the last frame (or the setup run of a stream without frames).
    let done = run.finish();
    if in_frame {
        report.frames.push(done);
    } else if done.pipelines.iter().any(|p| p.commands > 0) {
        report.setup = Some(done);
    }
    Ok(report)
}
