//! Both forms convert into each other bit for bit, and no input makes a reader panic.

use proof_stream::binary::{self, Reader, Writer};
use proof_stream::random::{random_stream, RandomConfig, Rng};
use proof_stream::{read_any, read_file, text, Location, ProcessorVersion, Stream};
use std::io::Read;

/// Fixed seeds, printed by every test that uses them so that a failure names its seed.
const SEEDS: [u64; 5] = [1, 2, 0x5eed, 0xdead_beef, 0x0123_4567_89ab_cdef];

fn configs() -> Vec<(&'static str, RandomConfig)> {
    let normalizing = RandomConfig::default();
    let simple = RandomConfig {
        processor: ProcessorVersion::Simple,
        positional: 0,
        ..RandomConfig::default()
    };
    let busy = RandomConfig {
        directional: 1,
        positional: 3,
        width: 5,
        height: 3,
        max_objects: 8,
        shadow_probability: 0.5,
        reload_probability: 0.5,
        ..RandomConfig::default()
    };
    let narrow = RandomConfig {
        profile: "narrow".into(),
        ..RandomConfig::default()
    };
    let wide = RandomConfig {
        profile: "wide".into(),
        processor: ProcessorVersion::Simple,
        positional: 0,
        ..RandomConfig::default()
    };
    vec![
        ("normalizing", normalizing),
        ("simple", simple),
        ("busy", busy),
        ("narrow", narrow),
        ("wide", wide),
    ]
}

#[test]
fn binary_text_binary_is_byte_identical() {
    for (name, cfg) in configs() {
        for seed in SEEDS {
            println!("config {name}, seed {seed:#x}");
            let s = random_stream(seed, &cfg);
            let bytes = binary::to_bytes(&s);
            let (from_bytes, profile) = binary::read(&bytes[..], "random.pst").unwrap();
            assert_eq!(from_bytes, s, "binary read gives back the stream written");
            assert_eq!(profile.name, cfg.profile);

            let t = text::to_string(&from_bytes);
            let (from_text, _) = text::parse(&t, "random.txt").unwrap();
            assert_eq!(
                binary::to_bytes(&from_text),
                bytes,
                "binary -> text -> binary"
            );
        }
    }
}

#[test]
fn text_binary_text_is_identical() {
    for (name, cfg) in configs() {
        for seed in SEEDS {
            println!("config {name}, seed {seed:#x}");
            let t = text::to_string(&random_stream(seed, &cfg));
            let (s, _) = text::parse(&t, "random.txt").unwrap();
            let (back, _) = binary::read(&binary::to_bytes(&s)[..], "random.pst").unwrap();
            assert_eq!(text::to_string(&back), t, "text -> binary -> text");
        }
    }
}

#[test]
fn random_streams_are_deterministic_and_seed_dependent() {
    let cfg = RandomConfig::default();
    assert_eq!(random_stream(7, &cfg), random_stream(7, &cfg));
    assert_ne!(random_stream(7, &cfg), random_stream(8, &cfg));
    // SplitMix64's first output for seed 0 (the published reference value).
    assert_eq!(Rng::new(0).next_u64(), 0xe220_a839_7b1d_cdaf);
}

#[test]
fn random_stream_has_the_configured_shape() {
    let cfg = RandomConfig {
        width: 3,
        height: 2,
        reload_probability: 0.0,
        ..RandomConfig::default()
    };
    let s = random_stream(3, &cfg);
    let st = proof_stream::stats::StreamStats::of(&s);
    assert_eq!((st.frames, st.scanlines, st.pixels), (1, 2, 6));
    assert_eq!(st.defines, 4, "one define per slot, ambient included");
    assert_eq!(st.redefines, 0);
    assert!(st.max_objects_per_pixel <= 4);
}

/// The canonical example of `docs/stream.md`.
const EXAMPLE: &str = "\
proof-stream 2
profile paper
processor normalizing
light-pairs 2
define 0 ambient I=26,26,26
define 1 directional I=256,256,200 L=0,0,8192 H=0,0,8192
define 2 positional I=128,128,128 P=100,-200,8192 E=0,0,8192 highlight=printed
frame
scanline
pixel
shadow light=2 opens tag=0x0
surface N=0,0,8192 P=0,0,0 ka=25,25,25 kd=200,100,50 ks=256,256,256 m=32 tag=0xffff
redefine 1 directional I=128,128,128 L=5793,0,5793 H=3135,0,7568
delete 2
end
";

#[test]
fn canonical_example_is_written_back_unchanged() {
    let (s, profile) = text::parse(EXAMPLE, "example.txt").unwrap();
    assert_eq!(profile.name, "paper");
    assert_eq!(s.commands.len(), 10);
    assert_eq!(text::to_string(&s), EXAMPLE);
}

#[test]
fn parser_accepts_comments_any_field_order_and_decimal_tags() {
    // Version 1 (the paper's light model), read as the version 2 stream it equals.
    let loose = "\
# a recorded stream
proof-stream 1   # format version

profile paper
processor normalizing
light-pairs 2
define 0 ambient I=26,26,26
define 1 directional H=0,0,8192 L=0,0,8192 I=256,256,200
define 2 positional highlight=printed E=0,0,8192 P=100,-200,8192 I=128,128,128
frame
  scanline
pixel
shadow tag=0 opens light=2
surface tag=65535 m=32 ks=256,256,256 kd=200,100,50 ka=25,25,25 P=0,0,0 N=0,0,8192
redefine 1 directional I=128,128,128 L=5793,0,5793 H=3135,0,7568
delete 2
end
# trailing comment
";
    let (s, _) = text::parse(loose, "loose.txt").unwrap();
    assert_eq!(text::to_string(&s), EXAMPLE);
}

#[test]
fn read_any_tells_the_forms_apart() {
    let s = random_stream(11, &RandomConfig::default());
    let (a, _) = read_any(&binary::to_bytes(&s), "a").unwrap();
    let (b, _) = read_any(text::to_string(&s).as_bytes(), "b").unwrap();
    assert_eq!(a, s);
    assert_eq!(b, s);
    let e = read_any(b"GIF89a....", "c.gif").unwrap_err();
    assert_eq!(e.location, Location::Offset(0));
    assert!(e.message.contains("not a PROOF stream"), "{e}");
}

#[test]
fn read_file_reads_both_forms_and_names_the_file() {
    let s = random_stream(12, &RandomConfig::default());
    let dir = std::env::temp_dir().join(format!("proof-stream-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bin = dir.join("s.pst");
    let txt = dir.join("s.txt");
    std::fs::write(&bin, binary::to_bytes(&s)).unwrap();
    std::fs::write(&txt, text::to_string(&s)).unwrap();
    assert_eq!(read_file(&bin).unwrap().0, s);
    assert_eq!(read_file(&txt).unwrap().0, s);

    let missing = dir.join("missing.pst");
    let e = read_file(&missing).unwrap_err();
    assert_eq!(e.location, Location::File);
    assert!(
        e.to_string().starts_with(&missing.display().to_string()),
        "{e}"
    );
    assert!(e.message.contains("cannot read"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A reader that hands out one byte per call, as a pipe may.
struct Trickle<'a>(&'a [u8]);

impl Read for Trickle<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        match (self.0.split_first(), buf.first_mut()) {
            (Some((b, rest)), Some(out)) => {
                *out = *b;
                self.0 = rest;
                Ok(1)
            }
            _ => Ok(0),
        }
    }
}

#[test]
fn streaming_reader_and_writer_match_the_whole_stream_functions() {
    let s = random_stream(
        13,
        &RandomConfig {
            max_objects: 6,
            ..RandomConfig::default()
        },
    );
    let mut w = Writer::new(Vec::new(), &s.header).unwrap();
    for c in &s.commands {
        w.command(c).unwrap();
    }
    let bytes = w.finish().unwrap();
    assert_eq!(bytes, binary::to_bytes(&s));

    let mut r = Reader::new(Trickle(&bytes), "pipe").unwrap();
    assert_eq!(r.header(), &s.header);
    assert_eq!(r.profile().name, "paper");
    let commands: Vec<_> = r.by_ref().map(Result::unwrap).collect();
    assert_eq!(commands, s.commands);
    assert!(r.next().is_none(), "the iterator stays ended");
    assert_eq!(r.offset(), bytes.len() as u64);
}

#[test]
fn with_profile_takes_the_named_profile() {
    let s = random_stream(14, &RandomConfig::default());
    let bytes = binary::to_bytes(&s);
    let paper = proof_fixed::Profile::load("paper").unwrap();
    let r = Reader::with_profile(&bytes[..], "x", paper).unwrap();
    assert_eq!(r.count(), s.commands.len());
}

fn small() -> Stream {
    random_stream(
        15,
        &RandomConfig {
            width: 3,
            height: 2,
            max_objects: 3,
            reload_probability: 0.3,
            ..RandomConfig::default()
        },
    )
}

/// Every prefix and many corruptions of a binary stream are refused with an error, never a
/// panic, and never accepted as a different valid stream by accident of a cut.
#[test]
fn no_panic_on_truncated_or_corrupted_binary() {
    let s = small();
    let bytes = binary::to_bytes(&s);
    for n in 0..bytes.len() {
        assert!(
            binary::read(&bytes[..n], "cut").is_err(),
            "a prefix of {n} bytes is refused"
        );
        let _ = read_any(&bytes[..n], "cut");
    }
    let mut rng = Rng::new(0xf1f0);
    println!("corruption seed 0xf1f0");
    for _ in 0..5000 {
        let mut b = bytes.clone();
        for _ in 0..=rng.below(3) {
            let i = rng.below(b.len() as u64) as usize;
            b[i] = rng.next_u64() as u8;
        }
        let _ = binary::read(&b[..], "flip");
        let _ = read_any(&b, "flip");
    }
}

#[test]
fn no_panic_on_corrupted_text() {
    let t = text::to_string(&small());
    let chars: Vec<char> = t.chars().collect();
    let alphabet: Vec<char> = "0123456789,=x- \n#abcdefghijklmnopqrstuvwxyzNPIELH\u{e9}"
        .chars()
        .collect();
    let mut rng = Rng::new(0x7e47);
    println!("corruption seed 0x7e47");
    for _ in 0..3000 {
        let mut c = chars.clone();
        for _ in 0..=rng.below(3) {
            let i = rng.below(c.len() as u64) as usize;
            match rng.below(3) {
                0 => c[i] = alphabet[rng.below(alphabet.len() as u64) as usize],
                1 => {
                    c.remove(i);
                }
                _ => c.insert(i, alphabet[rng.below(alphabet.len() as u64) as usize]),
            }
        }
        let s: String = c.into_iter().collect();
        let _ = text::parse(&s, "mutated");
        let _ = read_any(s.as_bytes(), "mutated");
    }
    // Every cut before the final newline loses at least part of the `end` line.
    for n in 0..t.len() - 1 {
        assert!(
            text::parse(&t[..n], "cut").is_err(),
            "a prefix of {n} bytes is refused"
        );
    }
}
