//! `proof shade [FILE]`: shade a JSON document of lights and pixels through the golden
//! processors, without any renderer, and print the exact and the f64 results as JSON.

use crate::output::read_input;
use anyhow::{anyhow, bail, Context, Result};
use proof_fixed::Profile;
use proof_reference::Model;
use proof_shading::Pipeline;
use proof_stream::{
    Command, Encoder, Header, Highlight, Object, ProcessorVersion, ShadowPolygon, WorldLight,
    WorldSurface, FORMAT_VERSION,
};
use serde::Deserialize;
use serde_json::{json, Value};
use std::path::PathBuf;

/// Negative numbers are values, not options (`--fps -1` is refused by range, not as an
/// unknown argument).
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The JSON document (standard input when absent or `-`).
    file: Option<PathBuf>,
    /// Also record the command stream the document becomes (binary, or text if it ends in .txt).
    #[arg(long, value_name = "FILE")]
    stream: Option<PathBuf>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Document {
    processor: String,
    profile: Option<String>,
    eye: Option<[f64; 3]>,
    extent: Option<f64>,
    highlight: Option<String>,
    /// Past the paper: a local viewer's eye point (`E = normalize(eye − P)` per object).
    viewer: Option<[f64; 3]>,
    lights: Vec<Value>,
    pixels: Vec<Pixel>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Pixel {
    objects: Vec<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, tag = "type", rename_all = "lowercase")]
enum JsonLight {
    Ambient {
        intensity: [f64; 3],
    },
    Directional {
        direction: [f64; 3],
        intensity: [f64; 3],
    },
    Positional {
        position: [f64; 3],
        intensity: [f64; 3],
        attenuation: Option<[f64; 3]>,
    },
    /// Past the paper: `direction` is the one the light shines along; `cutoff` in degrees
    /// (default 180, no cone), `exponent` an integer (default 0), as OpenGL's.
    Spot {
        position: [f64; 3],
        direction: [f64; 3],
        intensity: [f64; 3],
        exponent: Option<f64>,
        cutoff: Option<f64>,
        attenuation: Option<[f64; 3]>,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonSurface {
    normal: [f64; 3],
    point: [f64; 3],
    ka: [f64; 3],
    kd: [f64; 3],
    ks: [f64; 3],
    m: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonShadow {
    shadow: ShadowFields,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ShadowFields {
    light: usize,
    opens: bool,
}

enum Item {
    Surface(WorldSurface),
    /// Index into the document's lights, and opens/closes.
    Shadow(usize, bool),
}

/// The document turned into a stream plus what the reference needs.
pub struct Prepared {
    pub stream: proof_stream::Stream,
    pub profile: Profile,
    model: Model,
    lights: Vec<WorldLight>,
    pixels: Vec<Vec<Item>>,
}

pub fn run(args: Args) -> Result<()> {
    let (bytes, source) = read_input(args.file.as_deref())?;
    let prepared = prepare(&bytes, &source)?;
    if let Some(path) = &args.stream {
        crate::stream_cmd::write_stream(path, &prepared.stream)?;
    }
    print!("{}", to_lines(&shade(&prepared)));
    Ok(())
}

fn parse<T: for<'de> Deserialize<'de>>(v: &Value, source: &str, at: &str) -> Result<T> {
    T::deserialize(v).map_err(|e| anyhow!("{source}: {at}: {e}"))
}

/// Parse and validate the document and encode it as a command stream.
pub fn prepare(bytes: &[u8], source: &str) -> Result<Prepared> {
    let doc: Document = serde_json::from_slice(bytes).map_err(|e| anyhow!("{source}: {e}"))?;
    let processor = ProcessorVersion::from_name(&doc.processor).ok_or_else(|| {
        anyhow!(
            "{source}: processor: `{}` is neither \"normalizing\" nor \"simple\"",
            doc.processor
        )
    })?;
    let highlight = match doc.highlight.as_deref() {
        None => Highlight::Printed,
        Some(h) => Highlight::from_name(h).ok_or_else(|| {
            anyhow!("{source}: highlight: `{h}` is neither \"printed\" nor \"half\"")
        })?,
    };
    let profile = Profile::load(
        doc.profile
            .as_deref()
            .unwrap_or(proof_fixed::profile::DEFAULT),
    )
    .map_err(|e| anyhow!("{source}: profile: {e}"))?;
    let eye = doc.eye.unwrap_or([0.0, 0.0, 1.0]);
    let encoder = Encoder::new(
        profile.clone(),
        processor,
        eye,
        doc.extent.unwrap_or(1.0),
        highlight,
    )
    .map_err(|e| anyhow!("{source}: {e}"))?;
    let encoder = match doc.viewer {
        Some(v) => encoder
            .with_viewer(v)
            .map_err(|e| anyhow!("{source}: {e}"))?,
        None => encoder,
    };

    // Lights: the ambient one loads processor 0, the others processor pairs 1, 2, ... in order.
    let mut lights = Vec::new();
    let mut slot_of = Vec::new();
    let mut defines = Vec::new();
    let mut pairs = 0u16;
    let mut ambient_seen = false;
    for (i, v) in doc.lights.iter().enumerate() {
        let at = format!("lights[{i}]");
        let light = match parse::<JsonLight>(v, source, &at)? {
            JsonLight::Ambient { intensity } => WorldLight::Ambient { intensity },
            JsonLight::Directional {
                direction,
                intensity,
            } => WorldLight::Directional {
                direction,
                intensity,
            },
            JsonLight::Positional {
                position,
                intensity,
                attenuation,
            } => WorldLight::Positional {
                position,
                intensity,
                spot: None,
                attenuation,
            },
            JsonLight::Spot {
                position,
                direction,
                intensity,
                exponent,
                cutoff,
                attenuation,
            } => WorldLight::Positional {
                position,
                intensity,
                spot: Some(proof_stream::WorldSpot {
                    direction,
                    exponent: exponent.unwrap_or(0.0),
                    cutoff: cutoff.unwrap_or(180.0),
                }),
                attenuation,
            },
        };
        let data = encoder
            .light(&light)
            .map_err(|e| anyhow!("{source}: {at}.{e}"))?;
        let slot = if let WorldLight::Ambient { .. } = light {
            if ambient_seen {
                bail!("{source}: {at}: a second ambient light; processor 0 holds one (add their intensities)");
            }
            ambient_seen = true;
            0
        } else {
            pairs = pairs.checked_add(1).with_context(|| {
                format!(
                    "{source}: {at}: more than {} lights that are not ambient (the stream's light-pairs is 16 bits)",
                    u16::MAX
                )
            })?;
            pairs
        };
        slot_of.push(slot);
        defines.push(Command::Define { slot, light: data });
        lights.push(light);
    }
    // A local viewer's eye point is loaded with the ambient light: processor 0 is loaded
    // (I_a = 0) even where the document has no ambient light.
    if doc.viewer.is_some() && !ambient_seen {
        let data = encoder
            .light(&WorldLight::Ambient {
                intensity: [0.0; 3],
            })
            .map_err(|e| anyhow!("{source}: {e}"))?;
        defines.insert(
            0,
            Command::Define {
                slot: 0,
                light: data,
            },
        );
    }
    let header = Header {
        version: FORMAT_VERSION,
        profile: profile.name.clone(),
        processor,
        light_pairs: pairs,
    };

    // Pixels: one scanline of them, objects front to back.
    let mut commands = defines;
    commands.push(Command::NewFrame);
    commands.push(Command::NewScanline);
    let mut pixels = Vec::new();
    for (p, pixel) in doc.pixels.iter().enumerate() {
        commands.push(Command::NewPixel);
        let mut items = Vec::new();
        for (o, v) in pixel.objects.iter().enumerate() {
            let at = format!("pixels[{p}].objects[{o}]");
            let tag = ((p as u64) << 32) | o as u64;
            if v.get("shadow").is_some() {
                let s = parse::<JsonShadow>(v, source, &at)?.shadow;
                let slot = match slot_of.get(s.light) {
                    None => bail!("{source}: {at}.shadow.light: {} names no light (the document has {})", s.light, lights.len()),
                    Some(0) => bail!("{source}: {at}.shadow.light: {} is the ambient light, which casts no shadow", s.light),
                    Some(&slot) => slot,
                };
                commands.push(Command::Object(Object::Shadow(ShadowPolygon {
                    light: slot,
                    opens: s.opens,
                    tag,
                })));
                items.push(Item::Shadow(s.light, s.opens));
            } else {
                let s = parse::<JsonSurface>(v, source, &at)?;
                let w = WorldSurface {
                    normal: s.normal,
                    point: s.point,
                    ka: s.ka,
                    kd: s.kd,
                    ks: s.ks,
                    m: s.m,
                };
                let data = encoder
                    .surface(&w, tag)
                    .map_err(|e| anyhow!("{source}: {at}.{e}"))?;
                commands.push(Command::Object(Object::Surface(data)));
                items.push(Item::Surface(w));
            }
        }
        pixels.push(items);
    }
    let model = Model {
        eye,
        highlight,
        normalize: processor == ProcessorVersion::Normalizing,
        viewer: doc.viewer,
    };
    let stream = proof_stream::Stream { header, commands };
    stream.debug_check(&profile.formats);
    Ok(Prepared {
        stream,
        profile,
        model,
        lights,
        pixels,
    })
}

/// The output JSON with one surface object per line: compact, yet readable and diffable.
fn to_lines(out: &Value) -> String {
    let pixels = out["pixels"]
        .as_array()
        .map(Vec::as_slice)
        .unwrap_or_default();
    let mut s = String::from("{\"pixels\": [\n");
    for (i, p) in pixels.iter().enumerate() {
        let objects = p["objects"]
            .as_array()
            .map(Vec::as_slice)
            .unwrap_or_default();
        s.push_str("  {\"objects\": [");
        for (j, o) in objects.iter().enumerate() {
            s.push_str(if j == 0 { "\n    " } else { ",\n    " });
            s.push_str(&o.to_string());
        }
        s.push_str(if objects.is_empty() { "]}" } else { "\n  ]}" });
        s.push_str(if i + 1 < pixels.len() { ",\n" } else { "\n" });
    }
    s.push_str("]}\n");
    s
}

/// Run the golden pipeline on the stream and the reference on the document's values.
pub fn shade(p: &Prepared) -> Value {
    let (shaded, _) = Pipeline::run(&p.stream, &p.profile);
    let one = (1u64 << p.profile.formats.intensity_bits) as f64;
    let mut shaded = shaded.into_iter();
    let pixels: Vec<Value> = p
        .pixels
        .iter()
        .map(|items| {
            // The reference's own shadow count: a light reaches a surface when the shadow
            // polygons of that light in front of it open and close equally often.
            let mut count = vec![0i64; p.lights.len()];
            let mut objects = Vec::new();
            for item in items {
                match item {
                    Item::Shadow(l, opens) => count[*l] += if *opens { 1 } else { -1 },
                    Item::Surface(s) => {
                        let lit: Vec<bool> = count.iter().map(|&c| c == 0).collect();
                        let float = p.model.shade(s, &p.lights, &lit);
                        let raw = shaded
                            .next()
                            .expect("one output per surface")
                            .intensity
                            .map(|v| v.0);
                        objects.push(json!({
                            "exact": raw.map(|v| v as f64 / one),
                            "exact_raw": raw,
                            "float": float,
                        }));
                    }
                }
            }
            json!({ "objects": objects })
        })
        .collect();
    json!({ "pixels": pixels })
}
