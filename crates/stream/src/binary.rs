//! The binary form of a stream (`docs/stream.md`): little endian, a header, then one opcode byte
//! and a fixed-size payload per command, then the end-of-stream marker.
//!
//! The [`Reader`] streams: it holds one command at a time, so a recorded stream of any length
//! replays in constant memory. Every command it yields has passed [`validate::check`] and the
//! ordering rules of [`Order`], so a consumer never sees a value its formats cannot hold.

use crate::command::{
    Command, Header, Highlight, LightData, MaterialData, Object, ProcessorVersion, ShadowPolygon,
    Spot, Stream, Surface, FORMAT_VERSION, OLDEST_VERSION,
};
use crate::error::StreamError;
use crate::validate::{self, Order};
use proof_fixed::{
    AttenuationCoefficient, Coefficient, Dot, LightIntensity, Profile, VecComp, Vector,
};
use std::io::{self, BufReader, BufWriter, Read, Write};

/// The first 8 bytes of every binary stream.
pub const MAGIC: &[u8; 8] = b"PROOFSTM";

/// The opcode byte that starts each command.
pub mod opcode {
    pub const DEFINE: u8 = 0x01;
    pub const REDEFINE: u8 = 0x02;
    pub const DELETE: u8 = 0x03;
    pub const FRAME: u8 = 0x10;
    pub const SCANLINE: u8 = 0x11;
    pub const PIXEL: u8 = 0x12;
    pub const SURFACE: u8 = 0x20;
    pub const SHADOW: u8 = 0x21;
    pub const END: u8 = 0xFF;
}

/// The light-kind byte of *define* and *redefine*: the kind in the low two bits, and from
/// format version 2 flags for the data past the paper that follows the kind's own.
pub mod light_kind {
    pub const AMBIENT: u8 = 0;
    pub const DIRECTIONAL: u8 = 1;
    pub const POSITIONAL: u8 = 2;
    pub const KIND: u8 = 0x03;
    /// A positional light's spot cone: `D`, `s` (u16), `cos c` (u32) follow.
    pub const SPOT: u8 = 0x04;
    /// A positional light's attenuation: `k_c`, `k_l`, `k_q` (u32 each) follow.
    pub const ATTENUATION: u8 = 0x08;
    /// The ambient light's local-viewer eye point follows.
    pub const VIEWER: u8 = 0x10;
}

/// Fixed header bytes before the profile name: magic, version, processor, light pairs, name length.
const HEADER_FIXED: usize = 8 + 2 + 1 + 2 + 1;
/// Slot and light kind, the part of a light command read before its size is known.
const LIGHT_HEAD: usize = 2 + 1;
const INTENSITY: usize = 3 * 2;
const VECTOR: usize = 3 * 4;
/// `N`, `P`, nine coefficients, `m`, tag.
const SURFACE: usize = 2 * VECTOR + 9 * 2 + 2 + 8;
/// Light slot, opens/closes, tag.
const SHADOW: usize = 2 + 1 + 8;
const SPOT: usize = VECTOR + 2 + 4;
const ATTENUATION: usize = 3 * 4;
/// The data of the largest light (a spot light with attenuation) after its head.
const LIGHT_MAX: usize = INTENSITY + 2 * VECTOR + 1 + SPOT + ATTENUATION;
/// The largest payload of any command (a surface).
const MAX_PAYLOAD: usize = if SURFACE > LIGHT_HEAD + LIGHT_MAX {
    SURFACE
} else {
    LIGHT_HEAD + LIGHT_MAX
};

/// Whether a profile name can be written in both forms: 1..=255 bytes of printable ASCII with
/// no space (the text form ends it at whitespace) and no `#` (the text form's comment).
pub(crate) fn check_profile_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("the profile name is empty".into());
    }
    if name.len() > 255 {
        return Err(format!(
            "the profile name is {} bytes long; at most 255 fit its length byte",
            name.len()
        ));
    }
    if let Some(c) = name.chars().find(|c| !c.is_ascii_graphic() || *c == '#') {
        return Err(format!(
            "the profile name {name:?} contains {c:?}: a profile name is printable ASCII without spaces or `#`"
        ));
    }
    Ok(())
}

/// Whether a header can be written: this writer writes [`FORMAT_VERSION`] only.
pub(crate) fn check_header(h: &Header) -> io::Result<()> {
    let invalid = |m: String| io::Error::new(io::ErrorKind::InvalidInput, m);
    if h.version != FORMAT_VERSION {
        return Err(invalid(format!(
            "header has format version {}, but this writer writes version {FORMAT_VERSION}",
            h.version
        )));
    }
    check_profile_name(&h.profile).map_err(invalid)
}

// ---------------------------------------------------------------------------------------------
// Writing

/// Writes a binary stream command by command; [`Writer::finish`] writes the end marker. A
/// writer dropped without `finish` leaves a stream every reader refuses as truncated.
pub struct Writer<W: Write> {
    w: BufWriter<W>,
    scratch: Vec<u8>,
}

impl<W: Write> Writer<W> {
    /// Write the header. Refuses (`InvalidInput`) a header of another format version or with a
    /// profile name that cannot be written (see `docs/stream.md`).
    pub fn new(w: W, h: &Header) -> io::Result<Writer<W>> {
        check_header(h)?;
        let mut w = BufWriter::new(w);
        w.write_all(MAGIC)?;
        w.write_all(&h.version.to_le_bytes())?;
        w.write_all(&[processor_byte(h.processor)])?;
        w.write_all(&h.light_pairs.to_le_bytes())?;
        // check_profile_name bounds the length to 255.
        w.write_all(&[h.profile.len() as u8])?;
        w.write_all(h.profile.as_bytes())?;
        Ok(Writer {
            w,
            scratch: Vec::with_capacity(1 + MAX_PAYLOAD),
        })
    }

    /// Write one command. The writer does not validate: readers do.
    pub fn command(&mut self, c: &Command) -> io::Result<()> {
        self.scratch.clear();
        encode(c, &mut self.scratch);
        self.w.write_all(&self.scratch)
    }

    /// Write the end-of-stream marker, flush, and hand back the inner writer.
    pub fn finish(mut self) -> io::Result<W> {
        self.w.write_all(&[opcode::END])?;
        let mut w = self.w.into_inner().map_err(|e| e.into_error())?;
        w.flush()?;
        Ok(w)
    }
}

fn processor_byte(p: ProcessorVersion) -> u8 {
    match p {
        ProcessorVersion::Simple => 0,
        ProcessorVersion::Normalizing => 1,
    }
}

fn put_u16(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn put_vector(out: &mut Vec<u8>, v: Vector) {
    for c in v.raw() {
        out.extend_from_slice(&c.to_le_bytes());
    }
}

fn put_intensity(out: &mut Vec<u8>, i: [LightIntensity; 3]) {
    for c in i {
        put_u16(out, c.0);
    }
}

fn put_coefficients(out: &mut Vec<u8>, k: [Coefficient; 3]) {
    for c in k {
        put_u16(out, c.0);
    }
}

/// Append the bytes of one command.
fn encode(c: &Command, out: &mut Vec<u8>) {
    match c {
        Command::Define { slot, light } | Command::Redefine { slot, light } => {
            out.push(if matches!(c, Command::Define { .. }) {
                opcode::DEFINE
            } else {
                opcode::REDEFINE
            });
            put_u16(out, *slot);
            match *light {
                LightData::Ambient { intensity, viewer } => {
                    out.push(
                        light_kind::AMBIENT
                            | if viewer.is_some() {
                                light_kind::VIEWER
                            } else {
                                0
                            },
                    );
                    put_intensity(out, intensity);
                    if let Some(v) = viewer {
                        put_vector(out, v);
                    }
                }
                LightData::Directional {
                    intensity,
                    direction,
                    highlight,
                } => {
                    out.push(light_kind::DIRECTIONAL);
                    put_intensity(out, intensity);
                    put_vector(out, direction);
                    put_vector(out, highlight);
                }
                LightData::Positional {
                    intensity,
                    position,
                    eye,
                    highlight,
                    spot,
                    attenuation,
                } => {
                    out.push(
                        light_kind::POSITIONAL
                            | if spot.is_some() { light_kind::SPOT } else { 0 }
                            | if attenuation.is_some() {
                                light_kind::ATTENUATION
                            } else {
                                0
                            },
                    );
                    put_intensity(out, intensity);
                    put_vector(out, position);
                    put_vector(out, eye);
                    out.push(match highlight {
                        Highlight::Printed => 0,
                        Highlight::Half => 1,
                    });
                    if let Some(s) = spot {
                        put_vector(out, s.direction);
                        put_u16(out, s.exponent);
                        out.extend_from_slice(&s.cutoff.0.to_le_bytes());
                    }
                    if let Some(a) = attenuation {
                        for k in a {
                            out.extend_from_slice(&k.0.to_le_bytes());
                        }
                    }
                }
            }
        }
        Command::Delete { slot } => {
            out.push(opcode::DELETE);
            put_u16(out, *slot);
        }
        Command::NewFrame => out.push(opcode::FRAME),
        Command::NewScanline => out.push(opcode::SCANLINE),
        Command::NewPixel => out.push(opcode::PIXEL),
        Command::Object(Object::Surface(s)) => {
            out.push(opcode::SURFACE);
            put_vector(out, s.normal);
            put_vector(out, s.point);
            put_coefficients(out, s.material.ka);
            put_coefficients(out, s.material.kd);
            put_coefficients(out, s.material.ks);
            put_u16(out, s.material.m);
            out.extend_from_slice(&s.tag.to_le_bytes());
        }
        Command::Object(Object::Shadow(s)) => {
            out.push(opcode::SHADOW);
            put_u16(out, s.light);
            out.push(u8::from(s.opens));
            out.extend_from_slice(&s.tag.to_le_bytes());
        }
    }
}

/// Write a whole stream.
pub fn write<W: Write>(w: W, s: &Stream) -> io::Result<()> {
    let mut writer = Writer::new(w, &s.header)?;
    for c in &s.commands {
        writer.command(c)?;
    }
    writer.finish().map(|_| ())
}

/// A whole stream as bytes.
///
/// # Panics
/// If the header cannot be written (another format version, or a profile name that is not
/// 1..=255 printable ASCII characters); a stream from any reader of this crate never has one.
pub fn to_bytes(s: &Stream) -> Vec<u8> {
    let mut out = Vec::new();
    if let Err(e) = write(&mut out, s) {
        panic!("stream cannot be written: {e}");
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Reading

/// Reads a binary stream command by command, checking each one (see the module docs).
///
/// The iterator yields each command, then ends after the end-of-stream marker. It yields an
/// error at most once and ends after it: a stream is not read past its first fault.
pub struct Reader<R: Read> {
    r: BufReader<R>,
    source: String,
    header: Header,
    profile: Profile,
    order: Order,
    /// Offset of the next byte to read.
    offset: u64,
    done: bool,
}

/// Read until `buf` is full or the input ends; the count says how far it got.
fn fill<R: Read>(r: &mut R, buf: &mut [u8]) -> io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

fn read_error(source: &str, offset: u64, e: io::Error) -> StreamError {
    StreamError::at_offset(source, offset, format!("read error: {e}"))
}

/// Read and check the header; returns it with its length in bytes.
fn read_header<R: Read>(r: &mut R, source: &str) -> Result<(Header, u64), StreamError> {
    let at = |o: u64, m: String| StreamError::at_offset(source, o, m);
    let mut fixed = [0u8; HEADER_FIXED];
    let got = fill(r, &mut fixed).map_err(|e| read_error(source, 0, e))?;
    let truncated = |needs: String, left: usize| {
        at(
            0,
            format!("truncated header: needs {needs} bytes, {left} left"),
        )
    };

    // Magic first: a file that is no stream at all should say so, not that it is short.
    let seen = &fixed[..got.min(MAGIC.len())];
    if seen != &MAGIC[..seen.len()] {
        return Err(at(
            0,
            format!(
                "bad magic: expected \"PROOFSTM\", found \"{}\": not a binary PROOF stream",
                seen.escape_ascii()
            ),
        ));
    }
    if got < 10 {
        return Err(truncated(format!("at least {HEADER_FIXED}"), got));
    }
    let version = u16::from_le_bytes([fixed[8], fixed[9]]);
    if !(OLDEST_VERSION..=FORMAT_VERSION).contains(&version) {
        return Err(at(
            8,
            format!(
                "format version {version}, but this reader reads versions {OLDEST_VERSION} to {FORMAT_VERSION} only"
            ),
        ));
    }
    if got < HEADER_FIXED {
        return Err(truncated(format!("at least {HEADER_FIXED}"), got));
    }
    let processor = match fixed[10] {
        0 => ProcessorVersion::Simple,
        1 => ProcessorVersion::Normalizing,
        b => {
            return Err(at(
                10,
                format!("unknown processor byte 0x{b:02x} (0 simple, 1 normalizing)"),
            ))
        }
    };
    let light_pairs = u16::from_le_bytes([fixed[11], fixed[12]]);
    let name_len = fixed[13] as usize;

    // The profile name.
    let mut name = [0u8; 255];
    let name = &mut name[..name_len];
    let got = fill(r, name).map_err(|e| read_error(source, HEADER_FIXED as u64, e))?;
    if got < name_len {
        return Err(truncated(
            (HEADER_FIXED + name_len).to_string(),
            HEADER_FIXED + got,
        ));
    }
    let profile = match std::str::from_utf8(name) {
        Ok(s) => s.to_string(),
        Err(_) => {
            return Err(at(
                HEADER_FIXED as u64,
                format!("the profile name \"{}\" is not ASCII", name.escape_ascii()),
            ))
        }
    };
    check_profile_name(&profile).map_err(|m| at(HEADER_FIXED as u64, m))?;
    // An older version is read as the current version it equals (each version only adds).
    let header = Header {
        version: FORMAT_VERSION,
        profile,
        processor,
        light_pairs,
    };
    Ok((header, (HEADER_FIXED + name_len) as u64))
}

/// Resolve the profile a header names.
pub(crate) fn load_profile(name: &str) -> Result<Profile, String> {
    Profile::load(name).map_err(|e| format!("the profile the stream names cannot be loaded: {e}"))
}

/// Little-endian fields of a payload read in order. The buffer sizes are the payload sizes
/// above, so no read runs past its end.
struct Fields<'a> {
    b: &'a [u8],
    at: usize,
}

impl Fields<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0u8; N];
        out.copy_from_slice(&self.b[self.at..self.at + N]);
        self.at += N;
        out
    }
    fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.take())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }
    fn vector(&mut self) -> Vector {
        let mut v = [VecComp(0); 3];
        for c in &mut v {
            *c = VecComp(i32::from_le_bytes(self.take()));
        }
        Vector(v)
    }
    fn intensity(&mut self) -> [LightIntensity; 3] {
        [
            LightIntensity(self.u16()),
            LightIntensity(self.u16()),
            LightIntensity(self.u16()),
        ]
    }
    fn coefficients(&mut self) -> [Coefficient; 3] {
        [
            Coefficient(self.u16()),
            Coefficient(self.u16()),
            Coefficient(self.u16()),
        ]
    }
}

impl<R: Read> Reader<R> {
    /// Read the header and load the profile it names (a built-in name or a profile file).
    pub fn new(r: R, source: &str) -> Result<Reader<R>, StreamError> {
        let mut r = BufReader::new(r);
        let (header, offset) = read_header(&mut r, source)?;
        let profile =
            load_profile(&header.profile).map_err(|m| StreamError::in_header(source, m))?;
        Ok(Reader::start(r, source, header, profile, offset))
    }

    /// Read the header and use `profile`, which must carry the name the header gives.
    pub fn with_profile(r: R, source: &str, profile: Profile) -> Result<Reader<R>, StreamError> {
        let mut r = BufReader::new(r);
        let (header, offset) = read_header(&mut r, source)?;
        if profile.name != header.profile {
            return Err(StreamError::in_header(
                source,
                format!(
                    "the stream was written for profile `{}`, but profile `{}` was given",
                    header.profile, profile.name
                ),
            ));
        }
        Ok(Reader::start(r, source, header, profile, offset))
    }

    fn start(
        r: BufReader<R>,
        source: &str,
        header: Header,
        profile: Profile,
        offset: u64,
    ) -> Reader<R> {
        let order = Order::new(&header);
        Reader {
            r,
            source: source.to_string(),
            header,
            profile,
            order,
            offset,
            done: false,
        }
    }

    pub fn header(&self) -> &Header {
        &self.header
    }

    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// The file name errors carry.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Byte offset of the next command.
    pub fn offset(&self) -> u64 {
        self.offset
    }

    /// Fill `buf` with the next bytes of the command at `start`; `needs` and `name` describe
    /// that command for the truncation error.
    fn take(
        &mut self,
        buf: &mut [u8],
        start: u64,
        name: &str,
        needs: &str,
    ) -> Result<(), StreamError> {
        let got = fill(&mut self.r, buf).map_err(|e| read_error(&self.source, self.offset, e))?;
        self.offset += got as u64;
        if got < buf.len() {
            let left = self.offset - start;
            return Err(StreamError::at_offset(
                &self.source,
                start,
                format!("truncated {name}: needs {needs} bytes, {left} left"),
            ));
        }
        Ok(())
    }

    fn fail(&self, offset: u64, message: impl Into<String>) -> StreamError {
        StreamError::at_offset(&self.source, offset, message)
    }

    /// The next command, `None` after the end marker.
    fn read_command(&mut self) -> Result<Option<Command>, StreamError> {
        let start = self.offset;

        // The opcode: the input may end only after the end marker.
        let mut op = [0u8; 1];
        let got = fill(&mut self.r, &mut op).map_err(|e| read_error(&self.source, start, e))?;
        if got == 0 {
            return Err(self.fail(
                start,
                "truncated: no end-of-stream marker (0xff) after the last command",
            ));
        }
        self.offset += 1;

        // Its payload.
        let command = match op[0] {
            opcode::END => {
                self.expect_eof(start)?;
                return Ok(None);
            }
            opcode::DEFINE => {
                let (slot, light) = self.read_light(start, "define")?;
                Command::Define { slot, light }
            }
            opcode::REDEFINE => {
                let (slot, light) = self.read_light(start, "redefine")?;
                Command::Redefine { slot, light }
            }
            opcode::DELETE => {
                let mut b = [0u8; 2];
                self.take(&mut b, start, "delete", "3")?;
                Command::Delete {
                    slot: u16::from_le_bytes(b),
                }
            }
            opcode::FRAME => Command::NewFrame,
            opcode::SCANLINE => Command::NewScanline,
            opcode::PIXEL => Command::NewPixel,
            opcode::SURFACE => Command::Object(Object::Surface(self.read_surface(start)?)),
            opcode::SHADOW => Command::Object(Object::Shadow(self.read_shadow(start)?)),
            b => {
                return Err(self.fail(
                    start,
                    format!("unknown opcode 0x{b:02x} (docs/stream.md lists the opcodes)"),
                ))
            }
        };

        // Values in range for the header and profile, then in an allowed place (the ordering
        // messages name their command already).
        validate::check(&command, &self.header, &self.profile.formats)
            .map_err(|m| self.fail(start, format!("{}: {m}", command.name())))?;
        self.order.step(&command).map_err(|m| self.fail(start, m))?;
        Ok(Some(command))
    }

    /// After the end marker at `end`, the input must end.
    fn expect_eof(&mut self, end: u64) -> Result<(), StreamError> {
        let mut extra = [0u8; 1];
        let got =
            fill(&mut self.r, &mut extra).map_err(|e| read_error(&self.source, self.offset, e))?;
        if got > 0 {
            let first = extra[0];
            return Err(self.fail(
                self.offset,
                format!("trailing bytes after the end-of-stream marker at byte offset {end} (the first is 0x{first:02x})"),
            ));
        }
        Ok(())
    }

    /// The slot and light data of a define or redefine at `start`.
    fn read_light(&mut self, start: u64, name: &str) -> Result<(u16, LightData), StreamError> {
        // Slot and kind first: the kind gives the size of the rest.
        let mut head = [0u8; LIGHT_HEAD];
        self.take(
            &mut head,
            start,
            name,
            &format!("at least {}", 1 + LIGHT_HEAD + INTENSITY),
        )?;
        let slot = u16::from_le_bytes([head[0], head[1]]);
        let byte = head[2];
        let (kind, flags) = (byte & light_kind::KIND, byte & !light_kind::KIND);
        let allowed = match kind {
            light_kind::AMBIENT => light_kind::VIEWER,
            light_kind::POSITIONAL => light_kind::SPOT | light_kind::ATTENUATION,
            _ => 0,
        };
        if kind == light_kind::KIND || flags & !allowed != 0 {
            return Err(self.fail(
                start,
                format!(
                    "{name}: unknown light kind 0x{byte:02x} at byte offset {} (0 ambient, 1 directional, 2 positional; flags 0x04 spot and 0x08 attenuation on a positional light, 0x10 viewer on the ambient one)",
                    start + 1 + 2
                ),
            ));
        }
        let has = |flag: u8| flags & flag != 0;
        let rest = match kind {
            light_kind::AMBIENT => INTENSITY + if has(light_kind::VIEWER) { VECTOR } else { 0 },
            light_kind::DIRECTIONAL => INTENSITY + 2 * VECTOR,
            _ => {
                INTENSITY
                    + 2 * VECTOR
                    + 1
                    + if has(light_kind::SPOT) { SPOT } else { 0 }
                    + if has(light_kind::ATTENUATION) {
                        ATTENUATION
                    } else {
                        0
                    }
            }
        };

        // The light's data.
        let mut buf = [0u8; LIGHT_MAX];
        let buf = &mut buf[..rest];
        self.take(buf, start, name, &(1 + LIGHT_HEAD + rest).to_string())?;
        let mut f = Fields { b: buf, at: 0 };
        let intensity = f.intensity();
        let light = match kind {
            light_kind::AMBIENT => LightData::Ambient {
                intensity,
                viewer: has(light_kind::VIEWER).then(|| f.vector()),
            },
            light_kind::DIRECTIONAL => LightData::Directional {
                intensity,
                direction: f.vector(),
                highlight: f.vector(),
            },
            _ => {
                let (position, eye) = (f.vector(), f.vector());
                let highlight = match f.u8() {
                    0 => Highlight::Printed,
                    1 => Highlight::Half,
                    b => {
                        return Err(self.fail(
                            start,
                            format!("{name}: unknown highlight byte 0x{b:02x} of a positional light (0 printed, 1 half)"),
                        ))
                    }
                };
                let spot = has(light_kind::SPOT).then(|| Spot {
                    direction: f.vector(),
                    exponent: f.u16(),
                    cutoff: Dot(f.u32()),
                });
                let attenuation = has(light_kind::ATTENUATION)
                    .then(|| [(); 3].map(|_| AttenuationCoefficient(f.u32())));
                LightData::Positional {
                    intensity,
                    position,
                    eye,
                    highlight,
                    spot,
                    attenuation,
                }
            }
        };
        Ok((slot, light))
    }

    fn read_surface(&mut self, start: u64) -> Result<Surface, StreamError> {
        let mut buf = [0u8; SURFACE];
        self.take(&mut buf, start, "surface", &(1 + SURFACE).to_string())?;
        let mut f = Fields { b: &buf, at: 0 };
        let normal = f.vector();
        let point = f.vector();
        let material = MaterialData {
            ka: f.coefficients(),
            kd: f.coefficients(),
            ks: f.coefficients(),
            m: f.u16(),
        };
        Ok(Surface {
            normal,
            point,
            material,
            tag: f.u64(),
        })
    }

    fn read_shadow(&mut self, start: u64) -> Result<ShadowPolygon, StreamError> {
        let mut buf = [0u8; SHADOW];
        self.take(&mut buf, start, "shadow", &(1 + SHADOW).to_string())?;
        let mut f = Fields { b: &buf, at: 0 };
        let light = f.u16();
        let opens = match f.u8() {
            1 => true,
            0 => false,
            b => {
                return Err(self.fail(
                    start,
                    format!("shadow: opens/closes byte 0x{b:02x}, must be 1 (opens) or 0 (closes)"),
                ))
            }
        };
        Ok(ShadowPolygon {
            light,
            opens,
            tag: f.u64(),
        })
    }
}

impl<R: Read> Iterator for Reader<R> {
    type Item = Result<Command, StreamError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.read_command() {
            Ok(Some(c)) => Some(Ok(c)),
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// Read a whole binary stream into memory, with the profile its header names.
pub fn read<R: Read>(r: R, source: &str) -> Result<(Stream, Profile), StreamError> {
    let mut reader = Reader::new(r, source)?;
    let commands = reader.by_ref().collect::<Result<Vec<_>, _>>()?;
    let Reader {
        header, profile, ..
    } = reader;
    Ok((Stream { header, commands }, profile))
}
