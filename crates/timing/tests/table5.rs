//! The timing model against the paper's Table 5 and hand-worked cycle counts. Every expected
//! number here is written from the paper's formulas or worked by hand, never computed by the
//! code under test.

use proof_fixed::profile::Timing;
use proof_fixed::{Profile, Vector};
use proof_stream::{
    Command, Header, Highlight, LightData, Object, ProcessorVersion, ShadowPolygon, Stream,
    Surface, FORMAT_VERSION,
};
use proof_timing::{fewest_pipelines, simulate, Deal, Feed, FrameReport, SimConfig};

use ProcessorVersion::{Normalizing, Simple};

fn timing() -> Timing {
    Profile::default_profile().timing
}

fn header(version: ProcessorVersion, pairs: u16) -> Header {
    Header {
        version: FORMAT_VERSION,
        profile: "paper".into(),
        processor: version,
        light_pairs: pairs,
    }
}

fn directional() -> LightData {
    LightData::Directional {
        intensity: Default::default(),
        direction: Vector::default(),
        highlight: Vector::default(),
    }
}

fn positional() -> LightData {
    LightData::Positional {
        intensity: Default::default(),
        position: Vector::default(),
        eye: Vector::default(),
        highlight: Highlight::Printed,
        spot: None,
        attenuation: None,
    }
}

/// Loading commands for the ambient light and `r` directional then `p` positional lights.
fn lights(r: u16, p: u16) -> Vec<Command> {
    let mut c = vec![Command::Define {
        slot: 0,
        light: LightData::Ambient {
            intensity: Default::default(),
            viewer: None,
        },
    }];
    c.extend((1..=r).map(|slot| Command::Define {
        slot,
        light: directional(),
    }));
    c.extend((r + 1..=r + p).map(|slot| Command::Define {
        slot,
        light: positional(),
    }));
    c
}

fn surface() -> Command {
    Command::Object(Object::Surface(Surface::default()))
}

fn shadow(light: u16) -> Command {
    Command::Object(Object::Shadow(ShadowPolygon {
        light,
        opens: true,
        tag: 0,
    }))
}

/// A frame of `width × height` pixels whose pixel `(x, y)` has `objects(x, y)` surfaces.
fn frame(width: u32, height: u32, objects: impl Fn(u32, u32) -> u32) -> Vec<Command> {
    let mut c = vec![Command::NewFrame];
    for y in 0..height {
        c.push(Command::NewScanline);
        for x in 0..width {
            c.push(Command::NewPixel);
            c.extend((0..objects(x, y)).map(|_| surface()));
        }
    }
    c
}

fn constant_stream(
    version: ProcessorVersion,
    r: u16,
    p: u16,
    o: u32,
    width: u32,
    height: u32,
) -> Stream {
    let mut commands = lights(r, p);
    commands.extend(frame(width, height, |_, _| o));
    Stream {
        header: header(version, r + p),
        commands,
    }
}

fn run(stream: &Stream, config: SimConfig) -> FrameReport {
    let report = simulate(stream, &timing(), &config).unwrap();
    assert_eq!(report.frames.len(), 1);
    report.frames.into_iter().next().unwrap()
}

/// `(version, R, P, o, Δt_pixel / Δt, Δt_tp / Δt)`, the last two from Table 5 by hand.
const CASES: &[(ProcessorVersion, u16, u16, u32, u64, u64)] = &[
    (Simple, 1, 0, 1, 7, 18),        // 7·1; (14 + 4)·1
    (Simple, 3, 0, 2, 14, 92),       // 7·2; (42 + 4)·2
    (Simple, 5, 0, 3, 21, 222),      // 7·3; (70 + 4)·3
    (Simple, 8, 0, 5, 35, 580),      // 7·5; (112 + 4)·5
    (Normalizing, 5, 5, 3, 39, 618), // 13·3; (70 + 130 + 6)·3: the worked example
    (Normalizing, 0, 1, 2, 26, 64),  // 13·2; (26 + 6)·2
    (Normalizing, 1, 1, 1, 13, 46),  // 13·1; (14 + 26 + 6)·1
    (Normalizing, 2, 3, 4, 52, 448), // 13·4; (28 + 78 + 6)·4
    (Normalizing, 4, 2, 6, 78, 684), // 13·6; (56 + 52 + 6)·6
];

#[test]
fn saturated_time_per_pixel_is_table_5s_delta_t_pixel() {
    for &(version, r, p, o, pixel, tp) in CASES {
        let (w, h) = (7, 5);
        let config = SimConfig {
            record_pixels: true,
            ..SimConfig::default()
        };
        let f = run(&constant_stream(version, r, p, o, w, h), config);
        let beat = pixel / o as u64;
        let latency = tp / o as u64;
        let case = format!("{version:?} R={r} P={p} o={o}");
        // Every pixel after the first leaves the pipeline Δt_pixel after the one before it.
        assert_eq!(f.pixel_time.min, pixel, "{case}: fastest pixel");
        let later: Vec<_> = f.pixel_cycles_or_times();
        assert!(later[1..].iter().all(|&t| t == pixel), "{case}: {later:?}");
        // The first fills the pipeline: one object's latency, then a beat per further object.
        assert_eq!(
            later[0],
            latency + (o as u64 - 1) * beat,
            "{case}: first pixel"
        );
        // The frame: the first object's latency, then one beat per further object.
        let objects = (w * h * o) as u64;
        assert_eq!(
            f.cycles,
            latency + (objects - 1) * beat,
            "{case}: frame cycles"
        );
        assert_eq!(f.beat as u64, beat, "{case}");
    }
}

#[test]
fn paced_pipeline_latency_is_table_5s_delta_t_tp() {
    for &(version, r, p, o, pixel, tp) in CASES {
        let config = SimConfig {
            feed: Feed::Beat,
            ..SimConfig::default()
        };
        let f = run(&constant_stream(version, r, p, o, 6, 4), config);
        let case = format!("{version:?} R={r} P={p} o={o}");
        // Each object passes an empty pipeline: Δt_tp / o, without a stall.
        assert_eq!(
            (f.object_latency.min, f.object_latency.max),
            (tp / o as u64, tp / o as u64),
            "{case}"
        );
        // Table 5's throughput time: the pixel's o objects' latencies together.
        assert_eq!(
            (f.throughput_time.min, f.throughput_time.max),
            (tp, tp),
            "{case}"
        );
        assert_eq!(f.throughput_time.count, 24, "{case}");
        // The pixel itself, overlapped: one object's latency and a beat per further object.
        let overlapped = tp / o as u64 + (o as u64 - 1) * (pixel / o as u64);
        assert_eq!(
            (f.pixel_latency.min, f.pixel_latency.max),
            (overlapped, overlapped),
            "{case}"
        );
        assert!(
            f.pipelines[0].processors.iter().all(|s| s.stalled == 0),
            "{case}: no stalls"
        );
    }
}

#[test]
fn normalizing_processor_without_positional_lights_beats_at_7() {
    // Table 5's 13·o is the version's maximum; with P = 0 the slowest processor is the
    // directional specular one (7) and the diffuse one with its hand-over (6 + 1).
    let f = run(
        &constant_stream(Normalizing, 3, 0, 2, 4, 4),
        SimConfig::default(),
    );
    assert_eq!(f.beat, 7);
    assert_eq!(f.pixel_time.min, 14);
    assert_eq!(f.surface_latency, 14 * 3 + 6);
}

#[test]
fn systolic_first_processor_stalls_and_a_fifo_absorbs_it() {
    // Simple, R = 1: processors of 4, 1 + 6, 7 cycles. Saturated, N objects: processor 0 holds
    // each object after the first until processor 1 takes it, 7 - 4 = 3 cycles (worked in
    // pipeline.rs); with room for N objects it never waits. The frame takes 18 + 7(N - 1) both ways.
    let n = 12u64;
    let stream = constant_stream(Simple, 1, 0, 1, 12, 1);
    let systolic = run(&stream, SimConfig::default());
    let fifo = run(
        &stream,
        SimConfig {
            buffer_depth: 12,
            ..SimConfig::default()
        },
    );
    assert_eq!(systolic.cycles, 18 + 7 * (n - 1));
    assert_eq!(fifo.cycles, 18 + 7 * (n - 1));
    let s0 = systolic.pipelines[0].processors[0];
    assert_eq!(
        (s0.busy, s0.stalled, s0.idle),
        (4 * n, 3 * (n - 1), 18 + 7 * (n - 1) - 4 * n - 3 * (n - 1))
    );
    assert_eq!(fifo.pipelines[0].processors[0].stalled, 0);
    // The last processor is the bottleneck: busy 7 per object, never stalled.
    let last = systolic.pipelines[0].processors[2];
    assert_eq!((last.busy, last.stalled), (7 * n, 0));
    // With the FIFO the objects wait in it instead: the latency grows from 18 + 3 to more.
    assert_eq!(systolic.object_latency.max, 21);
    assert!(fifo.object_latency.max > 21);
}

#[test]
fn loading_commands_cost_their_cycles() {
    // Setup of a simple R = 1 pipeline, worked by hand. define slot 0 (ambient, 3 words):
    // p0 0..3; p1 (after its hand-over cycle) 4..5, passing it on; p2 5..6. define slot 1
    // (directional: 6 words each): p0 3..4 passes it, waits for p1 to 5; p1 6..12; p2 12..18.
    let stream = Stream {
        header: header(Simple, 1),
        commands: lights(1, 0),
    };
    let report = simulate(&stream, &timing(), &SimConfig::default()).unwrap();
    let setup = report.setup.expect("a setup run");
    assert_eq!(setup.cycles, 18);
    let p = &setup.pipelines[0].processors;
    assert_eq!((p[0].busy, p[0].stalled), (3 + 1, 1));
    assert_eq!((p[1].busy, p[2].busy), (1 + 6, 1 + 6));
    assert_eq!(setup.loads, 2);

    // A positional light's specular processor loads I_p, P_p and E: 9 words, so 12..21.
    let stream = Stream {
        header: header(Normalizing, 1),
        commands: lights(0, 1),
    };
    let setup = simulate(&stream, &timing(), &SimConfig::default())
        .unwrap()
        .setup
        .unwrap();
    assert_eq!(setup.cycles, 21);

    // A redefine between two one-object pixels (simple, R = 1). Without it: 18, then the second
    // surface p0 4..8 (waits to 11), p1 12..18, p2 18..25. With it (1, 6, 6 cycles): p0 4..5
    // waits to 11, p1 12..18, p2 18..24; the second surface p0 11..15 waits to 18, p1 19..25,
    // p2 25..32.
    let mut commands = lights(1, 0);
    commands.extend(frame(2, 1, |_, _| 1));
    let plain = Stream {
        header: header(Simple, 1),
        commands: commands.clone(),
    };
    let at = commands.len() - 2; // before the second pixel
    commands.insert(
        at,
        Command::Redefine {
            slot: 1,
            light: directional(),
        },
    );
    let reloaded = Stream {
        header: header(Simple, 1),
        commands,
    };
    assert_eq!(run(&plain, SimConfig::default()).cycles, 25);
    let f = run(&reloaded, SimConfig::default());
    assert_eq!(f.cycles, 32);
    assert_eq!(f.loads, 1);
}

#[test]
fn shadow_polygons_cost_two_cycles_in_every_processor() {
    // Normalizing, R = P = 1 (five processors): a pixel of n shadow polygons. Each costs every
    // processor 2 cycles; through an empty pipeline 2 + (1 + 2) + 2 + (1 + 2) + 2 = 12; the
    // pipeline takes one every 1 + 2 = 3 cycles.
    let n = 10u64;
    let mut commands = lights(1, 1);
    commands.extend([Command::NewFrame, Command::NewScanline, Command::NewPixel]);
    commands.extend((0..n).map(|i| shadow(1 + (i % 2) as u16)));
    let f = run(
        &Stream {
            header: header(Normalizing, 2),
            commands,
        },
        SimConfig::default(),
    );
    for s in &f.pipelines[0].processors {
        assert_eq!(s.busy, 2 * n);
    }
    assert_eq!(f.cycles, 12 + 3 * (n - 1));
    assert_eq!((f.shadows, f.surfaces), (n, 0));
    assert_eq!(
        f.objects_per_pixel,
        vec![0; 10].into_iter().chain([1]).collect::<Vec<_>>()
    );
}

#[test]
fn parallel_pipelines_finish_apart_when_dealt_by_scanline() {
    // Simple, R = 1 (latency 18, beat 7), 4 × 2 pixels: row 0 of two objects, row 1 of one.
    let stream = {
        let mut c = lights(1, 0);
        c.extend(frame(4, 2, |_, y| if y == 0 { 2 } else { 1 }));
        Stream {
            header: header(Simple, 1),
            commands: c,
        }
    };
    let dealt = |deal| {
        run(
            &stream,
            SimConfig {
                pipelines: 2,
                deal,
                ..SimConfig::default()
            },
        )
    };
    // Scanlines: pipeline 0 gets row 0 (8 objects), pipeline 1 row 1 (4 objects).
    let f = dealt(Deal::Scanlines);
    let finish: Vec<u64> = f.pipelines.iter().map(|p| p.finish).collect();
    assert_eq!(finish, vec![18 + 7 * 7, 18 + 7 * 3]);
    assert_eq!(f.cycles, 67);
    assert!((f.imbalance() - (67.0 / 53.0 - 1.0)).abs() < 1e-12);
    // Interleaved pixels and 2 × 2 tiles: each pipeline gets 2 + 2 + 1 + 1 = 6 objects.
    for deal in [
        Deal::Pixels,
        Deal::Tiles {
            width: 2,
            height: 2,
        },
    ] {
        let f = dealt(deal);
        assert_eq!(
            f.pipelines.iter().map(|p| p.finish).collect::<Vec<_>>(),
            vec![53, 53],
            "{deal:?}"
        );
        assert_eq!(f.imbalance(), 0.0);
        assert_eq!(
            f.pipelines.iter().map(|p| p.pixels).collect::<Vec<_>>(),
            vec![4, 4]
        );
    }
}

#[test]
fn objects_per_pixel_as_the_stream_has_them() {
    let stream = {
        let mut c = lights(1, 0);
        c.extend(frame(3, 2, |x, y| x + y)); // 0 1 2 / 1 2 3
        Stream {
            header: header(Simple, 1),
            commands: c,
        }
    };
    let f = run(
        &stream,
        SimConfig {
            record_pixels: true,
            ..SimConfig::default()
        },
    );
    assert_eq!(f.objects_per_pixel, vec![1, 2, 2, 1]);
    assert_eq!((f.width, f.height, f.pixels, f.surfaces), (3, 2, 6, 9));
    assert_eq!(f.objects_mean(), 1.5);
    // Pixel cycles: (0,0) none; (1,0) the first object 18; later ones 7 per object.
    assert_eq!(f.pixel_cycles, vec![0, 18, 14, 7, 14, 21]);
    assert_eq!(
        f.pixel_cycles.iter().map(|&c| c as u64).sum::<u64>(),
        f.cycles
    );
}

#[test]
fn pixels_fed_at_an_interval() {
    // Simple, R = 1, one object per pixel, a pixel every 10 cycles: each leaves 18 after it came.
    let f = run(
        &constant_stream(Simple, 1, 0, 1, 5, 1),
        SimConfig {
            feed: Feed::Pixels(10),
            ..SimConfig::default()
        },
    );
    assert_eq!(f.cycles, 40 + 18);
    assert_eq!((f.pixel_latency.min, f.pixel_latency.max), (18, 18));
    assert_eq!(f.pixel_time.max, 18);
    assert_eq!(f.pixel_time.min, 10);
}

#[test]
fn bad_streams_and_configurations_are_errors() {
    let t = timing();
    let cfg = SimConfig::default();
    let err = |commands: Vec<Command>, version, pairs| {
        simulate(
            &Stream {
                header: header(version, pairs),
                commands,
            },
            &t,
            &cfg,
        )
        .unwrap_err()
        .to_string()
    };
    assert!(err(
        vec![
            Command::NewFrame,
            Command::NewScanline,
            Command::NewPixel,
            shadow(3)
        ],
        Simple,
        1
    )
    .contains("shadow polygon of light slot 3"));
    assert!(err(
        vec![
            Command::NewFrame,
            Command::NewScanline,
            Command::NewPixel,
            shadow(0)
        ],
        Simple,
        1
    )
    .contains("slot 0"));
    assert!(err(vec![Command::NewFrame, surface()], Simple, 1).contains("object before any pixel"));
    assert!(err(vec![Command::NewPixel], Simple, 1).contains("pixel before any scanline"));
    assert!(err(lights(0, 1), Simple, 1).contains("Table 3"));
    assert!(err(vec![Command::Delete { slot: 4 }], Simple, 1).contains("slot 4 does not exist"));
    let e = simulate(
        &constant_stream(Simple, 1, 0, 1, 2, 2),
        &t,
        &SimConfig {
            pipelines: 0,
            ..cfg
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("at least 1"));
}

/// Time per pixel in stream order (pixel_cycles is recorded only on request).
trait PixelTimes {
    fn pixel_cycles_or_times(&self) -> Vec<u64>;
}

impl PixelTimes for FrameReport {
    fn pixel_cycles_or_times(&self) -> Vec<u64> {
        assert!(
            !self.pixel_cycles.is_empty() || self.pixels == 0,
            "record_pixels"
        );
        self.pixel_cycles.iter().map(|&c| c as u64).collect()
    }
}

#[test]
fn light_order_changes_latency_not_frame_cycles() {
    // Normalizing, R = P = 1, 20 one-object pixels, saturated, no buffers: the beat is 13. Every
    // processor ahead of the last 13-cycle one holds each object a beat (12 after a hand-over
    // cycle). Directional first: 13 + 1 + 12 + 13 + 1 + 12 + 13 = 65. Positional first:
    // 13 + 1 + 12 + 13, then the directional pair unhindered, 1 + 6 + 7: 53. The frame takes
    // 46 + 19 · 13 cycles either way.
    let directional_first = constant_stream(Normalizing, 1, 1, 1, 20, 1);
    let mut positional_first = directional_first.clone();
    positional_first.commands[1] = Command::Define {
        slot: 1,
        light: positional(),
    };
    positional_first.commands[2] = Command::Define {
        slot: 2,
        light: directional(),
    };
    let a = run(&directional_first, SimConfig::default());
    let b = run(&positional_first, SimConfig::default());
    assert_eq!((a.object_latency.max, b.object_latency.max), (65, 53));
    assert_eq!((a.cycles, b.cycles), (46 + 19 * 13, 46 + 19 * 13));
}

#[test]
fn the_fewest_pipelines_are_the_fewest_that_meet_the_budget() {
    // 64 pixels of one surface each, one directional light: 7 cycles a surface (Table 4).
    let stream = constant_stream(Simple, 1, 0, 1, 8, 8);
    let base = SimConfig::default();
    let single = simulate(&stream, &timing(), &base).unwrap();
    let cycles = |p: usize| {
        let c = SimConfig {
            pipelines: p,
            ..base
        };
        simulate(&stream, &timing(), &c).unwrap().frames[0].cycles as f64
    };
    // A budget one pipeline meets.
    let one = cycles(1);
    assert_eq!(
        fewest_pipelines(&stream, &timing(), &base, &single, one, 1000).unwrap(),
        (1, true)
    );
    // A budget nothing meets: one pipeline per pixel, not met.
    assert_eq!(
        fewest_pipelines(&stream, &timing(), &base, &single, 1.0, 1000).unwrap(),
        (64, false)
    );
    // Between: the answer meets the budget, one fewer does not.
    for budget in [one / 3.0, one / 7.0, 100.0] {
        let (p, met) = fewest_pipelines(&stream, &timing(), &base, &single, budget, 1000).unwrap();
        assert!(met && p > 1, "budget {budget}: p = {p}");
        assert!(cycles(p) <= budget, "budget {budget}: p = {p}");
        assert!(cycles(p - 1) > budget, "budget {budget}: p = {p}");
    }
}
