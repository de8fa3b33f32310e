//! Benchmark: one 1024 x 1024 frame (1 M pixels, three surfaces each) through a pipeline of
//! R = P = 5 lights (21 processors), systolic hand-over, saturated feed. Prints the median of
//! several runs. Run with `cargo bench -p proof-timing --bench frame`.

use proof_fixed::{Profile, Vector};
use proof_stream::{
    Command, Header, Highlight, LightData, Object, ProcessorVersion, Stream, Surface,
    FORMAT_VERSION,
};
use proof_timing::{simulate, SimConfig};
use std::time::Instant;

fn stream(width: u32, height: u32, objects: u32) -> Stream {
    let (r, p) = (5u16, 5u16);
    let mut c = vec![Command::Define {
        slot: 0,
        light: LightData::Ambient {
            intensity: Default::default(),
            viewer: None,
        },
    }];
    for slot in 1..=r {
        let light = LightData::Directional {
            intensity: Default::default(),
            direction: Vector::default(),
            highlight: Vector::default(),
        };
        c.push(Command::Define { slot, light });
    }
    for slot in r + 1..=r + p {
        let light = LightData::Positional {
            intensity: Default::default(),
            position: Vector::default(),
            eye: Vector::default(),
            highlight: Highlight::Printed,
            spot: None,
            attenuation: None,
        };
        c.push(Command::Define { slot, light });
    }
    c.push(Command::NewFrame);
    for _ in 0..height {
        c.push(Command::NewScanline);
        for _ in 0..width {
            c.push(Command::NewPixel);
            c.extend((0..objects).map(|_| Command::Object(Object::Surface(Surface::default()))));
        }
    }
    let header = Header {
        version: FORMAT_VERSION,
        profile: "paper".into(),
        processor: ProcessorVersion::Normalizing,
        light_pairs: r + p,
    };
    Stream {
        header,
        commands: c,
    }
}

fn main() {
    let timing = Profile::default_profile().timing;
    let s = stream(1024, 1024, 3);
    let runs = 7;
    for (name, config) in [
        ("1 pipeline", SimConfig::default()),
        (
            "60 pipelines, interleaved pixels",
            SimConfig {
                pipelines: 60,
                ..SimConfig::default()
            },
        ),
    ] {
        let mut times = Vec::new();
        let mut cycles = 0;
        for _ in 0..runs {
            let t = Instant::now();
            let report = simulate(&s, &timing, &config).expect("the benchmark stream is valid");
            times.push(t.elapsed().as_secs_f64());
            cycles = report.frames[0].cycles;
        }
        times.sort_by(f64::total_cmp);
        println!(
            "simulate 1024x1024 pixels, o = 3, R = P = 5 (21 processors), {name}: median {:.1} ms of {runs} runs (min {:.1}, max {:.1}); frame = {cycles} cycles",
            times[runs / 2] * 1e3,
            times[0] * 1e3,
            times[runs - 1] * 1e3
        );
    }
}
