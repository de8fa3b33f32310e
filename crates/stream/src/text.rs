//! The readable form of a stream (`docs/stream.md`): one command per line, every value the raw
//! integer the binary form carries, so the two forms convert into each other bit for bit.
//!
//! The writer writes one canonical form (fields in a fixed order, tags in hex, no comments);
//! the parser also takes comments, blank lines, fields in any order and decimal tags.

use crate::binary::{check_header, check_profile_name, load_profile};
use crate::command::{
    Attenuation, Command, Header, Highlight, LightData, MaterialData, Object, ProcessorVersion,
    ShadowPolygon, Spot, Stream, Surface, FORMAT_VERSION, OLDEST_VERSION,
};
use crate::error::StreamError;
use crate::validate::{self, Order};
use proof_fixed::{AttenuationCoefficient, Coefficient, Dot, LightIntensity, Profile, Vector};
use std::fmt::Display;
use std::io::{self, BufWriter, Write};
use std::num::{IntErrorKind, ParseIntError};
use std::str::FromStr;

// ---------------------------------------------------------------------------------------------
// Writing

/// Writes the canonical text form command by command; [`Writer::finish`] writes `end`.
pub struct Writer<W: Write> {
    w: BufWriter<W>,
}

impl<W: Write> Writer<W> {
    /// Write the four header lines. Refuses (`InvalidInput`) the headers the binary writer
    /// refuses, so that every text stream written converts to binary.
    pub fn new(w: W, h: &Header) -> io::Result<Writer<W>> {
        check_header(h)?;
        let mut w = BufWriter::new(w);
        writeln!(w, "proof-stream {}", h.version)?;
        writeln!(w, "profile {}", h.profile)?;
        writeln!(w, "processor {}", h.processor.name())?;
        writeln!(w, "light-pairs {}", h.light_pairs)?;
        Ok(Writer { w })
    }

    /// Write one command as one line. The writer does not validate: readers do.
    pub fn command(&mut self, c: &Command) -> io::Result<()> {
        write_command(&mut self.w, c)
    }

    /// Write `end`, flush, and hand back the inner writer.
    pub fn finish(mut self) -> io::Result<W> {
        writeln!(self.w, "end")?;
        let mut w = self.w.into_inner().map_err(|e| e.into_error())?;
        w.flush()?;
        Ok(w)
    }
}

/// `a,b,c`
struct Triple<T>([T; 3]);

impl<T: Display> Display for Triple<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{},{}", self.0[0], self.0[1], self.0[2])
    }
}

fn intensity(i: [LightIntensity; 3]) -> Triple<u16> {
    Triple(i.map(|c| c.0))
}

fn coefficients(k: [Coefficient; 3]) -> Triple<u16> {
    Triple(k.map(|c| c.0))
}

fn vector(v: Vector) -> Triple<i32> {
    Triple(v.raw())
}

fn write_command<W: Write>(w: &mut W, c: &Command) -> io::Result<()> {
    match c {
        Command::Define { slot, light } | Command::Redefine { slot, light } => {
            write!(
                w,
                "{} {slot} {} I={}",
                c.name(),
                light.kind(),
                intensity(light.intensity())
            )?;
            match *light {
                LightData::Ambient { viewer: None, .. } => writeln!(w),
                LightData::Ambient {
                    viewer: Some(v), ..
                } => writeln!(w, " viewer={}", vector(v)),
                LightData::Directional {
                    direction,
                    highlight,
                    ..
                } => {
                    writeln!(w, " L={} H={}", vector(direction), vector(highlight))
                }
                LightData::Positional {
                    position,
                    eye,
                    highlight,
                    spot,
                    attenuation,
                    ..
                } => {
                    write!(
                        w,
                        " P={} E={} highlight={}",
                        vector(position),
                        vector(eye),
                        highlight.name()
                    )?;
                    if let Some(s) = spot {
                        write!(
                            w,
                            " D={} s={} cutoff={}",
                            vector(s.direction),
                            s.exponent,
                            s.cutoff.0
                        )?;
                    }
                    if let Some(a) = attenuation {
                        write!(w, " attenuation={}", Triple(a.map(|k| k.0)))?;
                    }
                    writeln!(w)
                }
            }
        }
        Command::Delete { slot } => writeln!(w, "delete {slot}"),
        Command::NewFrame | Command::NewScanline | Command::NewPixel => writeln!(w, "{}", c.name()),
        Command::Object(Object::Surface(s)) => {
            let m = &s.material;
            writeln!(
                w,
                "surface N={} P={} ka={} kd={} ks={} m={} tag={:#x}",
                vector(s.normal),
                vector(s.point),
                coefficients(m.ka),
                coefficients(m.kd),
                coefficients(m.ks),
                m.m,
                s.tag
            )
        }
        Command::Object(Object::Shadow(s)) => {
            let dir = if s.opens { "opens" } else { "closes" };
            writeln!(w, "shadow light={} {dir} tag={:#x}", s.light, s.tag)
        }
    }
}

/// Write a whole stream in the canonical text form.
pub fn write<W: Write>(w: W, s: &Stream) -> io::Result<()> {
    let mut writer = Writer::new(w, &s.header)?;
    for c in &s.commands {
        writer.command(c)?;
    }
    writer.finish().map(|_| ())
}

/// A whole stream in the canonical text form.
///
/// # Panics
/// If the header cannot be written (see [`crate::binary::to_bytes`]).
pub fn to_string(s: &Stream) -> String {
    let mut out = Vec::new();
    if let Err(e) = write(&mut out, s) {
        panic!("stream cannot be written: {e}");
    }
    // Every byte written above comes from ASCII text and a checked-ASCII profile name.
    String::from_utf8_lossy(&out).into_owned()
}

// ---------------------------------------------------------------------------------------------
// Parsing

/// The four header lines, in order, as the messages show them.
const HEADER_LINES: [&str; 4] = [
    "proof-stream VERSION",
    "profile NAME",
    "processor simple|normalizing",
    "light-pairs N",
];

const COMMANDS: &str = "define, redefine, delete, frame, scanline, pixel, surface, shadow, end";

/// Parse a whole text stream and load the profile its header names. `source` names it in errors.
pub fn parse(text: &str, source: &str) -> Result<(Stream, Profile), StreamError> {
    let at = |line: usize, m: String| StreamError::at_line(source, line, m);
    // Line numbers count every line; comments and blank lines are dropped after numbering.
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty());
    let last_line = text.lines().count().max(1);

    // The header: four lines `KEYWORD VALUE` in a fixed order.
    let mut values = [(0usize, ""); 4];
    for (i, expected) in HEADER_LINES.iter().enumerate() {
        let keyword = expected.split(' ').next().unwrap_or("");
        let Some((n, line)) = lines.next() else {
            return Err(at(
                last_line,
                format!("truncated header: the text ends before the `{expected}` line"),
            ));
        };
        let tokens: Vec<&str> = line.split_whitespace().collect();
        match tokens.as_slice() {
            [k, v] if *k == keyword => values[i] = (n, v),
            [k, ..] if *k == keyword => {
                return Err(at(
                    n,
                    format!("the `{keyword}` line takes exactly one value: `{expected}`"),
                ))
            }
            _ => {
                return Err(at(
                    n,
                    format!("expected the header line `{expected}`, found `{line}`"),
                ))
            }
        }
    }
    let [(version_line, version), (profile_line, profile_name), (processor_line, processor), (pairs_line, pairs)] =
        values;
    let version: u16 =
        int("proof-stream", version, "0..=65535").map_err(|m| at(version_line, m))?;
    if !(OLDEST_VERSION..=FORMAT_VERSION).contains(&version) {
        return Err(at(
            version_line,
            format!(
                "format version {version}, but this reader reads versions {OLDEST_VERSION} to {FORMAT_VERSION} only"
            ),
        ));
    }
    check_profile_name(profile_name).map_err(|m| at(profile_line, m))?;
    let profile = load_profile(profile_name).map_err(|m| at(profile_line, m))?;
    let processor = ProcessorVersion::from_name(processor).ok_or_else(|| {
        at(
            processor_line,
            format!("unknown processor `{processor}` (simple or normalizing)"),
        )
    })?;
    let light_pairs: u16 = int("light-pairs", pairs, "0..=65535").map_err(|m| at(pairs_line, m))?;
    // An older version is read as the current version it equals (each version only adds).
    let header = Header {
        version: FORMAT_VERSION,
        profile: profile_name.to_string(),
        processor,
        light_pairs,
    };

    // The commands up to `end`, each checked as the binary reader checks it.
    let mut order = Order::new(&header);
    let mut commands = Vec::new();
    let mut end_line = None;
    for (n, line) in lines.by_ref() {
        let tokens: Vec<&str> = line.split_whitespace().collect();
        if tokens.first() == Some(&"end") {
            if tokens.len() > 1 {
                return Err(at(n, "`end` takes no arguments".into()));
            }
            end_line = Some(n);
            break;
        }
        let c = command(&tokens).map_err(|m| at(n, m))?;
        validate::check(&c, &header, &profile.formats)
            .map_err(|m| at(n, format!("{}: {m}", c.name())))?;
        order.step(&c).map_err(|m| at(n, m))?;
        commands.push(c);
    }
    let Some(end_line) = end_line else {
        return Err(at(
            last_line,
            "truncated: the text ends without the `end` line".into(),
        ));
    };
    if let Some((n, line)) = lines.next() {
        return Err(at(
            n,
            format!("`{line}` after `end` (line {end_line}): the stream ends there"),
        ));
    }
    Ok((Stream { header, commands }, profile))
}

/// One command line (not `end`), already split into words.
fn command(tokens: &[&str]) -> Result<Command, String> {
    let Some((&name, args)) = tokens.split_first() else {
        return Err("empty command".into());
    };
    let no_args = |c: Command| {
        if let Some(a) = args.first() {
            Err(format!("`{name}` takes no arguments, found `{a}`"))
        } else {
            Ok(c)
        }
    };
    match name {
        "frame" => no_args(Command::NewFrame),
        "scanline" => no_args(Command::NewScanline),
        "pixel" => no_args(Command::NewPixel),
        "define" | "redefine" => {
            let usage = format!("`{name} SLOT ambient|directional|positional|spot FIELD=VALUE...`");
            let [slot, kind, fields @ ..] = args else {
                return Err(format!("{name} needs a slot and a light kind: {usage}"));
            };
            let slot: u16 = int("slot", slot, "0..=65535")?;
            let light = light(name, kind, fields)?;
            Ok(if name == "define" {
                Command::Define { slot, light }
            } else {
                Command::Redefine { slot, light }
            })
        }
        "delete" => match args {
            [slot] => Ok(Command::Delete {
                slot: int("slot", slot, "0..=65535")?,
            }),
            _ => Err("delete takes exactly one slot number: `delete SLOT`".into()),
        },
        "surface" => {
            let f = Fields::parse(name, args, &["N", "P", "ka", "kd", "ks", "m", "tag"], &[])?;
            let material = MaterialData {
                ka: f.triple("ka", "0..=65535")?.map(Coefficient),
                kd: f.triple("kd", "0..=65535")?.map(Coefficient),
                ks: f.triple("ks", "0..=65535")?.map(Coefficient),
                m: int("m", f.get("m")?, "0..=65535")?,
            };
            Ok(Command::Object(Object::Surface(Surface {
                normal: f.vector("N")?,
                point: f.vector("P")?,
                material,
                tag: tag(f.get("tag")?)?,
            })))
        }
        "shadow" => {
            let f = Fields::parse(name, args, &["light", "tag"], &["opens", "closes"])?;
            let opens = match f.keywords.as_slice() {
                ["opens"] => true,
                ["closes"] => false,
                [] => return Err("shadow needs the keyword `opens` or `closes`".into()),
                _ => return Err("shadow takes one of `opens` and `closes`, not both".into()),
            };
            Ok(Command::Object(Object::Shadow(ShadowPolygon {
                light: int("light", f.get("light")?, "0..=65535")?,
                opens,
                tag: tag(f.get("tag")?)?,
            })))
        }
        other => Err(format!(
            "unknown command \"{other}\" (commands: {COMMANDS})"
        )),
    }
}

/// The light data of a define or redefine.
fn light(name: &str, kind: &str, args: &[&str]) -> Result<LightData, String> {
    let what = format!("{name} {kind}");
    match kind {
        "ambient" => {
            let f = Fields::parse(&what, args, &["I", "viewer"], &[])?;
            Ok(LightData::Ambient {
                intensity: f.triple("I", "0..=65535")?.map(LightIntensity),
                viewer: f.has("viewer").then(|| f.vector("viewer")).transpose()?,
            })
        }
        "directional" => {
            let f = Fields::parse(&what, args, &["I", "L", "H"], &[])?;
            Ok(LightData::Directional {
                intensity: f.triple("I", "0..=65535")?.map(LightIntensity),
                direction: f.vector("L")?,
                highlight: f.vector("H")?,
            })
        }
        "positional" | "spot" => {
            let spot = kind == "spot";
            let fields: &[&str] = if spot {
                &[
                    "I",
                    "P",
                    "E",
                    "highlight",
                    "D",
                    "s",
                    "cutoff",
                    "attenuation",
                ]
            } else {
                &["I", "P", "E", "highlight", "attenuation"]
            };
            let f = Fields::parse(&what, args, fields, &[])?;
            let h = f.get("highlight")?;
            let attenuation: Option<Attenuation> = f
                .has("attenuation")
                .then(|| f.triple::<u32>("attenuation", "0..=4294967295"))
                .transpose()?
                .map(|k| k.map(AttenuationCoefficient));
            Ok(LightData::Positional {
                intensity: f.triple("I", "0..=65535")?.map(LightIntensity),
                position: f.vector("P")?,
                eye: f.vector("E")?,
                highlight: Highlight::from_name(h).ok_or_else(|| {
                    format!("bad highlight `{h}` in field `highlight` (printed or half)")
                })?,
                spot: spot
                    .then(|| -> Result<Spot, String> {
                        Ok(Spot {
                            direction: f.vector("D")?,
                            exponent: int("s", f.get("s")?, "0..=65535")?,
                            cutoff: Dot(int("cutoff", f.get("cutoff")?, "0..=4294967295")?),
                        })
                    })
                    .transpose()?,
                attenuation,
            })
        }
        other => Err(format!(
            "unknown light kind `{other}` in {name} (ambient, directional, positional or spot)"
        )),
    }
}

/// The `key=value` fields and bare keywords of one command, each at most once.
struct Fields<'a> {
    what: String,
    pairs: Vec<(&'a str, &'a str)>,
    keywords: Vec<&'a str>,
}

impl<'a> Fields<'a> {
    fn parse(
        what: &str,
        args: &[&'a str],
        fields: &[&str],
        keywords: &[&str],
    ) -> Result<Fields<'a>, String> {
        let mut f = Fields {
            what: what.to_string(),
            pairs: Vec::new(),
            keywords: Vec::new(),
        };
        for &arg in args {
            if let Some((k, v)) = arg.split_once('=') {
                if !fields.contains(&k) {
                    return Err(format!(
                        "unknown field `{k}` in {what} (its fields: {})",
                        fields.join(", ")
                    ));
                }
                if f.pairs.iter().any(|(seen, _)| *seen == k) {
                    return Err(format!("duplicate field `{k}` in {what}"));
                }
                f.pairs.push((k, v));
            } else if keywords.contains(&arg) {
                if f.keywords.contains(&arg) {
                    return Err(format!("duplicate keyword `{arg}` in {what}"));
                }
                f.keywords.push(arg);
            } else {
                return Err(format!(
                    "unexpected word `{arg}` in {what}: fields are written KEY=VALUE"
                ));
            }
        }
        Ok(f)
    }

    /// Whether an optional field is given.
    fn has(&self, key: &str) -> bool {
        self.pairs.iter().any(|(k, _)| *k == key)
    }

    fn get(&self, key: &str) -> Result<&'a str, String> {
        self.pairs
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| *v)
            .ok_or_else(|| format!("missing field `{key}` in {}", self.what))
    }

    /// `a,b,c`, each an integer of `T`.
    fn triple<T>(&self, key: &str, range: &str) -> Result<[T; 3], String>
    where
        T: FromStr<Err = ParseIntError> + Copy + Default,
    {
        let v = self.get(key)?;
        let parts: Vec<&str> = v.split(',').collect();
        if parts.len() != 3 {
            return Err(format!(
                "field `{key}` needs 3 components, found {} in `{v}`",
                parts.len()
            ));
        }
        let mut out = [T::default(); 3];
        for (o, p) in out.iter_mut().zip(parts) {
            *o = int(key, p, range)?;
        }
        Ok(out)
    }

    fn vector(&self, key: &str) -> Result<Vector, String> {
        self.triple::<i32>(key, "-2147483648..=2147483647")
            .map(Vector::from_raw)
    }
}

/// A decimal integer of `T`; `range` is `T`'s range for the message.
fn int<T: FromStr<Err = ParseIntError>>(field: &str, s: &str, range: &str) -> Result<T, String> {
    s.parse().map_err(|e: ParseIntError| match e.kind() {
        IntErrorKind::PosOverflow | IntErrorKind::NegOverflow => {
            format!("`{s}` in field `{field}` is out of range {range}")
        }
        _ => format!("bad integer `{s}` in field `{field}`"),
    })
}

/// A tag: `0x` and hex digits, or decimal.
fn tag(s: &str) -> Result<u64, String> {
    let hex = s.strip_prefix("0x").or_else(|| s.strip_prefix("0X"));
    let r = match hex {
        Some(h) if h.starts_with(['+', '-']) => {
            return Err(format!("bad integer `{s}` in field `tag`"))
        }
        Some(h) => u64::from_str_radix(h, 16),
        None => s.parse(),
    };
    r.map_err(|e| match e.kind() {
        IntErrorKind::PosOverflow => format!("`{s}` in field `tag` is out of range for 64 bits"),
        _ => format!("bad integer `{s}` in field `tag`"),
    })
}
