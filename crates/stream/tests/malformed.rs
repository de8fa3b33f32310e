//! One test per malformed input: each error names where (byte offset or line) and what.

use proof_fixed::{AttenuationCoefficient, Coefficient, Dot, LightIntensity, Profile, Vector};
use proof_stream::binary::{self, Reader, Writer};
use proof_stream::{
    text, Command, Header, Highlight, LightData, Location, MaterialData, Object, ProcessorVersion,
    ShadowPolygon, Spot, Stream, StreamError, Surface, FORMAT_VERSION,
};

fn header(processor: ProcessorVersion, light_pairs: u16) -> Header {
    Header {
        version: FORMAT_VERSION,
        profile: "paper".into(),
        processor,
        light_pairs,
    }
}

fn ambient() -> LightData {
    LightData::Ambient {
        intensity: [LightIntensity(26); 3],
        viewer: None,
    }
}

fn directional() -> LightData {
    let z = Vector::from_raw([0, 0, 8192]);
    LightData::Directional {
        intensity: [LightIntensity(256); 3],
        direction: z,
        highlight: z,
    }
}

fn positional() -> LightData {
    LightData::Positional {
        intensity: [LightIntensity(128); 3],
        position: Vector::from_raw([100, -200, 8192]),
        eye: Vector::from_raw([0, 0, 8192]),
        highlight: Highlight::Printed,
        spot: None,
        attenuation: None,
    }
}

fn surface() -> Surface {
    Surface {
        normal: Vector::from_raw([0, 0, 8192]),
        point: Vector::ZERO,
        material: MaterialData {
            ka: [Coefficient(25); 3],
            kd: [Coefficient(200), Coefficient(100), Coefficient(50)],
            ks: [Coefficient(256); 3],
            m: 32,
        },
        tag: 0xffff,
    }
}

fn obj(s: Surface) -> Command {
    Command::Object(Object::Surface(s))
}

fn shadow(light: u16) -> Command {
    Command::Object(Object::Shadow(ShadowPolygon {
        light,
        opens: true,
        tag: 0,
    }))
}

/// A valid stream: lights in slots 0..=2, then one frame, scanline and pixel with a surface.
fn valid() -> Stream {
    Stream {
        header: header(ProcessorVersion::Normalizing, 2),
        commands: vec![
            Command::Define {
                slot: 0,
                light: ambient(),
            },
            Command::Define {
                slot: 1,
                light: directional(),
            },
            Command::Define {
                slot: 2,
                light: positional(),
            },
            Command::NewFrame,
            Command::NewScanline,
            Command::NewPixel,
            obj(surface()),
        ],
    }
}

/// The lights of `valid`, then `tail`.
fn with(tail: Vec<Command>) -> Stream {
    let mut s = valid();
    s.commands.truncate(3);
    s.commands.extend(tail);
    s
}

/// Byte offset of command `k` in the binary form of `s`.
fn offset_of(s: &Stream, k: usize) -> u64 {
    let prefix = Stream {
        header: s.header.clone(),
        commands: s.commands[..k].to_vec(),
    };
    binary::to_bytes(&prefix).len() as u64 - 1
}

fn read_bin(bytes: &[u8]) -> StreamError {
    binary::read(bytes, "bad.pst").expect_err("the stream is refused")
}

fn read_text(t: &str) -> StreamError {
    text::parse(t, "bad.txt").expect_err("the stream is refused")
}

fn has(e: &StreamError, needles: &[&str]) {
    let shown = e.to_string();
    for n in needles {
        assert!(shown.contains(n), "error `{shown}` should mention `{n}`");
    }
}

/// `s` is refused at its last command in both forms, naming the command's byte offset in the
/// binary form and its line in the text form (4 header lines, then one line per command).
fn refused_at_last(s: &Stream, needles: &[&str]) {
    let k = s.commands.len() - 1;
    let e = read_bin(&binary::to_bytes(s));
    println!("binary: {e}");
    assert_eq!(e.location, Location::Offset(offset_of(s, k)));
    has(&e, needles);
    has(
        &e,
        &[&format!("bad.pst: byte offset {}: ", offset_of(s, k))],
    );

    let e = read_text(&text::to_string(s));
    println!("text: {e}");
    assert_eq!(e.location, Location::Line(4 + k + 1));
    has(&e, needles);
    has(&e, &[&format!("bad.txt:{}: ", 4 + k + 1)]);
}

#[test]
fn the_valid_base_stream_reads() {
    let s = valid();
    assert_eq!(binary::read(&binary::to_bytes(&s)[..], "ok").unwrap().0, s);
    assert_eq!(text::parse(&text::to_string(&s), "ok").unwrap().0, s);
}

// ---- binary framing ----------------------------------------------------------------------

#[test]
fn truncated_header() {
    let bytes = binary::to_bytes(&valid());
    let e = read_bin(&bytes[..12]);
    assert_eq!(e.location, Location::Offset(0));
    has(
        &e,
        &[
            "byte offset 0",
            "truncated header",
            "needs at least 14 bytes, 12 left",
        ],
    );
    // Inside the profile name: 14 fixed bytes + "paper".
    let e = read_bin(&bytes[..16]);
    has(&e, &["truncated header", "needs 19 bytes, 16 left"]);
    let e = read_bin(&[]);
    has(&e, &["truncated header", "0 left"]);
}

#[test]
fn truncated_inside_a_surface() {
    let s = valid();
    let at = offset_of(&s, 6);
    let bytes = binary::to_bytes(&s);
    let e = read_bin(&bytes[..at as usize + 17]);
    assert_eq!(e.location, Location::Offset(at));
    assert_eq!(
        e.to_string(),
        format!("bad.pst: byte offset {at}: truncated surface: needs 53 bytes, 17 left")
    );
}

#[test]
fn truncated_inside_a_light() {
    let s = valid();
    let at = offset_of(&s, 2);
    let bytes = binary::to_bytes(&s);
    // Opcode, slot, kind and 10 of the 31 bytes of a positional light's data.
    let e = read_bin(&bytes[..at as usize + 14]);
    assert_eq!(e.location, Location::Offset(at));
    has(&e, &["truncated define: needs 35 bytes, 14 left"]);
    let e = read_bin(&bytes[..at as usize + 2]);
    has(&e, &["truncated define: needs at least 10 bytes, 2 left"]);
}

#[test]
fn missing_end_marker() {
    let bytes = binary::to_bytes(&valid());
    let e = read_bin(&bytes[..bytes.len() - 1]);
    assert_eq!(e.location, Location::Offset(bytes.len() as u64 - 1));
    has(&e, &["truncated: no end-of-stream marker"]);
}

#[test]
fn trailing_bytes_after_the_end_marker() {
    let mut bytes = binary::to_bytes(&valid());
    let end = bytes.len() as u64 - 1;
    bytes.extend_from_slice(&[0x10, 0x00]);
    let e = read_bin(&bytes);
    assert_eq!(e.location, Location::Offset(end + 1));
    has(
        &e,
        &[
            "trailing bytes after the end-of-stream marker",
            &format!("at byte offset {end}"),
            "0x10",
        ],
    );
}

#[test]
fn bad_magic() {
    let mut bytes = binary::to_bytes(&valid());
    bytes[7] = b'X';
    let e = read_bin(&bytes);
    assert_eq!(e.location, Location::Offset(0));
    has(&e, &["bad magic", "PROOFSTX", "PROOFSTM"]);
}

#[test]
fn wrong_version() {
    for v in [0u8, 3] {
        let mut bytes = binary::to_bytes(&valid());
        bytes[8] = v;
        let e = read_bin(&bytes);
        assert_eq!(e.location, Location::Offset(8));
        has(
            &e,
            &[&format!("format version {v}"), "reads versions 1 to 2"],
        );
        // The text form says the same.
        let t =
            text::to_string(&valid()).replacen("proof-stream 2", &format!("proof-stream {v}"), 1);
        let e = read_text(&t);
        assert_eq!(e.location, Location::Line(1));
        has(
            &e,
            &[&format!("format version {v}"), "reads versions 1 to 2"],
        );
    }
}

#[test]
fn a_version_1_stream_reads_as_the_version_2_stream_it_equals() {
    // Version 2 only adds light data: a version 1 file's bytes (the same but for the version
    // field) read to the same stream, in both forms.
    let s = valid();
    let mut bytes = binary::to_bytes(&s);
    assert_eq!(bytes[8], 2);
    bytes[8] = 1;
    assert_eq!(binary::read(&bytes[..], "v1.pst").unwrap().0, s);
    let t = text::to_string(&s).replacen("proof-stream 2", "proof-stream 1", 1);
    assert_eq!(text::parse(&t, "v1.txt").unwrap().0, s);
}

fn spot_light() -> LightData {
    LightData::Positional {
        intensity: [LightIntensity(200); 3],
        position: Vector::from_raw([100, -200, 8192]),
        eye: Vector::from_raw([0, 0, 8192]),
        highlight: Highlight::Half,
        spot: Some(Spot {
            direction: Vector::from_raw([0, 0, -8192]),
            exponent: 12,
            cutoff: Dot(23170),
        }),
        attenuation: Some([1024, 300, 77].map(AttenuationCoefficient)),
    }
}

#[test]
fn spot_attenuation_and_viewer_round_trip_in_both_forms() {
    let mut s = valid();
    if let Command::Define { light, .. } = &mut s.commands[2] {
        *light = spot_light();
    }
    if let Command::Define { light, .. } = &mut s.commands[0] {
        *light = LightData::Ambient {
            intensity: [LightIntensity(26); 3],
            viewer: Some(Vector::from_raw([-5000, 300, 20000])),
        };
    }
    let bytes = binary::to_bytes(&s);
    assert_eq!(binary::read(&bytes[..], "x.pst").unwrap().0, s);
    let t = text::to_string(&s);
    assert!(
        t.contains(" D=0,0,-8192 s=12 cutoff=23170 attenuation=1024,300,77"),
        "{t}"
    );
    assert!(t.contains("viewer=-5000,300,20000"), "{t}");
    assert!(t.contains("define 2 spot "), "{t}");
    assert_eq!(text::parse(&t, "x.txt").unwrap().0, s);
}

#[test]
fn past_the_paper_lights_are_refused_where_they_cannot_be() {
    // The simple version has no normalized L: no spot, no attenuation, no local viewer.
    let simple = || Stream {
        header: header(ProcessorVersion::Simple, 1),
        commands: valid().commands[..2].to_vec(),
    };
    let mut s = simple();
    s.commands.push(Command::Redefine {
        slot: 1,
        light: spot_light(),
    });
    refused_at_last(
        &s,
        &["spot light asked of the processor without normalization"],
    );
    let mut s = simple();
    s.commands.push(Command::Redefine {
        slot: 0,
        light: LightData::Ambient {
            intensity: [LightIntensity(26); 3],
            viewer: Some(Vector::from_raw([0, 0, 8192])),
        },
    });
    refused_at_last(
        &s,
        &["a local viewer asked of the processor without normalization"],
    );
    // Values past their formats.
    let mut s = valid();
    let mut l = spot_light();
    if let LightData::Positional { attenuation, .. } = &mut l {
        *attenuation = Some([70000, 0, 0].map(AttenuationCoefficient));
    }
    s.commands.push(Command::Redefine { slot: 1, light: l });
    refused_at_last(&s, &["attenuation coefficient raw value 70000 does not fit the 16-bit attenuation format (at most 65535)"]);
    let mut s = valid();
    let mut l = spot_light();
    if let LightData::Positional { spot: Some(sp), .. } = &mut l {
        sp.cutoff = Dot(40000);
    }
    s.commands.push(Command::Redefine { slot: 1, light: l });
    refused_at_last(
        &s,
        &["spot cutoff cos c raw value 40000 exceeds 1.0 = 32768"],
    );
}

#[test]
fn unknown_light_flags_are_refused_at_their_byte() {
    // A directional light takes no flags; 0x20 is no flag at all.
    for byte in [0x01u8 | 0x04, 0x02 | 0x20, 0x08, 0x03] {
        let s = valid();
        let bytes = binary::to_bytes(&s);
        // The first command is the ambient define: opcode, slot (2), kind.
        let at = offset_of(&s, 0) as usize + 1 + 2;
        let mut bad = bytes.clone();
        bad[at] = byte;
        let e = read_bin(&bad);
        has(&e, &[&format!("unknown light kind 0x{byte:02x}")]);
    }
}

#[test]
fn unknown_processor_byte() {
    let mut bytes = binary::to_bytes(&valid());
    bytes[10] = 7;
    let e = read_bin(&bytes);
    assert_eq!(e.location, Location::Offset(10));
    has(&e, &["unknown processor byte 0x07"]);
}

#[test]
fn unknown_opcode() {
    let s = valid();
    let at = offset_of(&s, 4);
    let mut bytes = binary::to_bytes(&s);
    bytes[at as usize] = 0x42;
    let e = read_bin(&bytes);
    assert_eq!(e.location, Location::Offset(at));
    has(&e, &["unknown opcode 0x42"]);
}

#[test]
fn unknown_light_kind() {
    let s = valid();
    let at = offset_of(&s, 1);
    let mut bytes = binary::to_bytes(&s);
    bytes[at as usize + 3] = 9;
    let e = read_bin(&bytes);
    assert_eq!(e.location, Location::Offset(at));
    has(
        &e,
        &[
            "define: unknown light kind 0x09",
            &format!("at byte offset {}", at + 3),
        ],
    );
}

#[test]
fn bad_opens_byte() {
    let s = with(vec![
        Command::NewFrame,
        Command::NewScanline,
        Command::NewPixel,
        shadow(1),
    ]);
    let at = offset_of(&s, 6);
    let mut bytes = binary::to_bytes(&s);
    bytes[at as usize + 3] = 2;
    let e = read_bin(&bytes);
    assert_eq!(e.location, Location::Offset(at));
    has(&e, &["shadow: opens/closes byte 0x02"]);
}

#[test]
fn unknown_profile() {
    let mut s = valid();
    s.header.profile = "nope".into();
    let e = read_bin(&binary::to_bytes(&s));
    assert_eq!(e.location, Location::Header);
    has(&e, &["bad.pst: header: ", "unknown profile `nope`"]);
    let e = read_text(&text::to_string(&s));
    assert_eq!(e.location, Location::Line(2));
    has(&e, &["unknown profile `nope`"]);
}

#[test]
fn explicit_profile_must_carry_the_header_name() {
    let bytes = binary::to_bytes(&valid());
    let wide = Profile::load("wide").unwrap();
    let e = Reader::with_profile(&bytes[..], "bad.pst", wide)
        .err()
        .expect("refused");
    assert_eq!(e.location, Location::Header);
    has(
        &e,
        &["written for profile `paper`", "profile `wide` was given"],
    );
}

#[test]
fn writers_refuse_an_unwritable_header() {
    let mut h = header(ProcessorVersion::Simple, 0);
    h.profile = "has space".into();
    assert!(Writer::new(Vec::new(), &h).is_err());
    assert!(text::Writer::new(Vec::new(), &h).is_err());
    h.profile = "x".repeat(256);
    assert!(Writer::new(Vec::new(), &h).is_err());
    h.profile = "paper".into();
    h.version = 3;
    assert!(Writer::new(Vec::new(), &h).is_err());
}

// ---- values (validate::check), both forms -------------------------------------------------

#[test]
fn slot_out_of_range() {
    let mut s = valid();
    s.commands.push(Command::Define {
        slot: 3,
        light: directional(),
    });
    refused_at_last(&s, &["define: light slot 3 does not exist", "1..=2"]);
}

#[test]
fn positional_light_with_the_simple_processor() {
    let s = Stream {
        header: header(ProcessorVersion::Simple, 1),
        commands: vec![
            Command::Define {
                slot: 0,
                light: ambient(),
            },
            Command::Define {
                slot: 1,
                light: positional(),
            },
        ],
    };
    refused_at_last(&s, &["define: positional light", "without normalization"]);
}

#[test]
fn shadow_naming_slot_0() {
    let mut s = valid();
    s.commands.push(shadow(0));
    refused_at_last(&s, &["shadow: shadow polygon names slot 0"]);
}

#[test]
fn shadow_naming_a_nonexistent_slot() {
    let mut s = valid();
    s.commands.push(shadow(5));
    refused_at_last(&s, &["shadow: light slot 5 does not exist"]);
}

#[test]
fn coefficient_above_one() {
    let mut s = valid();
    let mut bad = surface();
    bad.material.kd[1] = Coefficient(257);
    s.commands.push(obj(bad));
    refused_at_last(&s, &["surface: kd raw value 257 exceeds 1.0 = 256"]);
}

#[test]
fn light_intensity_above_one() {
    let mut s = valid();
    s.commands.push(Command::Redefine {
        slot: 0,
        light: LightData::Ambient {
            intensity: [LightIntensity(300); 3],
            viewer: None,
        },
    });
    refused_at_last(
        &s,
        &["redefine: light intensity raw value 300 exceeds 1.0 = 256"],
    );
}

#[test]
fn vector_component_out_of_range() {
    let mut s = valid();
    let mut bad = surface();
    bad.normal = Vector::from_raw([0, 40000, 0]);
    s.commands.push(obj(bad));
    refused_at_last(
        &s,
        &["surface: normal N raw [0, 40000, 0] outside the 16-bit vector format"],
    );
}

#[test]
fn m_too_wide() {
    let mut s = valid();
    let mut bad = surface();
    bad.material.m = 1024;
    s.commands.push(obj(bad));
    refused_at_last(
        &s,
        &["surface: highlight exponent m = 1024 does not fit 10 bits"],
    );
}

// ---- ordering rules (validate::Order), both forms -----------------------------------------

#[test]
fn scanline_before_any_frame() {
    refused_at_last(
        &with(vec![Command::NewScanline]),
        &["scanline before any frame"],
    );
}

#[test]
fn pixel_before_any_scanline() {
    refused_at_last(
        &with(vec![Command::NewPixel]),
        &["pixel before any scanline"],
    );
    // A new frame starts without a scanline.
    let s = with(vec![
        Command::NewFrame,
        Command::NewScanline,
        Command::NewPixel,
        Command::NewFrame,
        Command::NewPixel,
    ]);
    refused_at_last(&s, &["pixel before any scanline of the current frame"]);
}

#[test]
fn object_before_any_pixel() {
    refused_at_last(
        &with(vec![
            Command::NewFrame,
            Command::NewScanline,
            obj(surface()),
        ]),
        &["surface before any pixel"],
    );
    // A new scanline starts without a pixel.
    let s = with(vec![
        Command::NewFrame,
        Command::NewScanline,
        Command::NewPixel,
        Command::NewScanline,
        shadow(1),
    ]);
    refused_at_last(
        &s,
        &["shadow polygon before any pixel of the current scanline"],
    );
}

#[test]
fn loading_commands_may_come_anywhere() {
    let s = with(vec![
        Command::Delete { slot: 2 },
        Command::NewFrame,
        Command::Redefine {
            slot: 1,
            light: directional(),
        },
        Command::NewScanline,
        Command::Define {
            slot: 2,
            light: positional(),
        },
        Command::NewPixel,
        obj(surface()),
        Command::Delete { slot: 1 },
        obj(surface()),
    ]);
    assert_eq!(binary::read(&binary::to_bytes(&s)[..], "ok").unwrap().0, s);
    assert_eq!(text::parse(&text::to_string(&s), "ok").unwrap().0, s);
}

#[test]
fn redefine_of_an_empty_slot() {
    let s = with(vec![
        Command::Delete { slot: 2 },
        Command::Redefine {
            slot: 2,
            light: positional(),
        },
    ]);
    refused_at_last(
        &s,
        &["redefine of slot 2, which holds no light: use define"],
    );
}

#[test]
fn delete_of_an_empty_slot() {
    let s = with(vec![
        Command::Delete { slot: 1 },
        Command::Delete { slot: 1 },
    ]);
    refused_at_last(&s, &["delete of slot 1, which holds no light"]);
}

#[test]
fn define_of_a_loaded_slot() {
    let s = with(vec![Command::Define {
        slot: 1,
        light: directional(),
    }]);
    refused_at_last(
        &s,
        &["define of slot 1, which already holds a light: use redefine or delete it first"],
    );
}

// ---- text syntax ----------------------------------------------------------------------------

/// The text of `valid()` with `line` (1-based) replaced.
fn text_with(line: usize, replacement: &str) -> String {
    let t = text::to_string(&valid());
    let mut lines: Vec<&str> = t.lines().collect();
    lines[line - 1] = replacement;
    lines.join("\n") + "\n"
}

/// Line 11 of `valid()`'s text is its surface.
const SURFACE_LINE: usize = 11;

#[test]
fn text_unknown_command() {
    let e = read_text(&text_with(SURFACE_LINE, "surfce N=0,0,8192"));
    assert_eq!(e.location, Location::Line(SURFACE_LINE));
    has(&e, &["bad.txt:11: unknown command \"surfce\""]);
}

#[test]
fn text_missing_field() {
    let e = read_text(&text_with(
        SURFACE_LINE,
        "surface N=0,0,8192 P=0,0,0 ka=25,25,25 ks=256,256,256 m=32 tag=0x1",
    ));
    assert_eq!(e.location, Location::Line(SURFACE_LINE));
    has(&e, &["missing field `kd` in surface"]);
}

#[test]
fn text_duplicate_field() {
    let e = read_text(&text_with(
        SURFACE_LINE,
        "surface N=0,0,8192 P=0,0,0 ka=25,25,25 kd=1,1,1 kd=2,2,2 ks=256,256,256 m=32 tag=0x1",
    ));
    assert_eq!(e.location, Location::Line(SURFACE_LINE));
    has(&e, &["duplicate field `kd` in surface"]);
}

#[test]
fn text_bad_number() {
    let e = read_text(&text_with(
        SURFACE_LINE,
        "surface N=0,0,8192 P=0,0,0 ka=25,25,25 kd=1,1,1 ks=256,256,256 m=x12 tag=0x1",
    ));
    assert_eq!(e.location, Location::Line(SURFACE_LINE));
    has(&e, &["bad integer `x12` in field `m`"]);
    let e = read_text(&text_with(
        SURFACE_LINE,
        "surface N=0,0,8192 P=0,0,0 ka=25,25,25 kd=1,1,1 ks=256,256,256 m=1 tag=0xfg",
    ));
    has(&e, &["bad integer `0xfg` in field `tag`"]);
    let e = read_text(&text_with(
        SURFACE_LINE,
        "surface N=0,0,8192 P=0,0,0 ka=25,25,25 kd=1,1,70000 ks=256,256,256 m=1 tag=1",
    ));
    has(&e, &["`70000` in field `kd` is out of range 0..=65535"]);
}

#[test]
fn text_wrong_component_count() {
    let e = read_text(&text_with(
        SURFACE_LINE,
        "surface N=0,8192 P=0,0,0 ka=25,25,25 kd=1,1,1 ks=256,256,256 m=1 tag=1",
    ));
    assert_eq!(e.location, Location::Line(SURFACE_LINE));
    has(&e, &["field `N` needs 3 components, found 2"]);
}

#[test]
fn text_unknown_field_and_stray_word() {
    let e = read_text(&text_with(
        6,
        "define 1 directional I=1,1,1 L=0,0,1 H=0,0,1 P=0,0,0",
    ));
    assert_eq!(e.location, Location::Line(6));
    has(
        &e,
        &["unknown field `P` in define directional (its fields: I, L, H)"],
    );
    let e = read_text(&text_with(
        SURFACE_LINE,
        "shadow light=1 opens closes tag=1",
    ));
    has(&e, &["not both"]);
    let e = read_text(&text_with(SURFACE_LINE, "shadow light=1 tag=1"));
    has(&e, &["needs the keyword `opens` or `closes`"]);
    let e = read_text(&text_with(SURFACE_LINE, "frame now"));
    has(&e, &["`frame` takes no arguments, found `now`"]);
}

#[test]
fn text_header_out_of_order() {
    let e = read_text(&text_with(3, "light-pairs 2"));
    assert_eq!(e.location, Location::Line(3));
    has(
        &e,
        &["expected the header line `processor simple|normalizing`, found `light-pairs 2`"],
    );
}

#[test]
fn text_missing_end() {
    let t = text::to_string(&valid()).replace("end\n", "");
    let e = read_text(&t);
    assert_eq!(e.location, Location::Line(11));
    has(&e, &["truncated: the text ends without the `end` line"]);
}

#[test]
fn text_command_after_end() {
    let t = text::to_string(&valid()) + "frame\n";
    let e = read_text(&t);
    assert_eq!(e.location, Location::Line(13));
    has(&e, &["`frame` after `end` (line 12)"]);
}
