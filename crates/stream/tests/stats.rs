//! Stats on a small hand-built stream, every expected value counted by hand.

use proof_fixed::{LightIntensity, Vector};
use proof_stream::stats::StreamStats;
use proof_stream::{
    Command, Header, LightData, Object, ProcessorVersion, ShadowPolygon, Stream, Surface,
    FORMAT_VERSION,
};

fn stream() -> Stream {
    let z = Vector::from_raw([0, 0, 8192]);
    let dir = LightData::Directional {
        intensity: [LightIntensity(256); 3],
        direction: z,
        highlight: z,
    };
    let surface = Command::Object(Object::Surface(Surface::default()));
    let shadow = |opens| {
        Command::Object(Object::Shadow(ShadowPolygon {
            light: 1,
            opens,
            tag: 0,
        }))
    };
    Stream {
        header: Header {
            version: FORMAT_VERSION,
            profile: "paper".into(),
            processor: ProcessorVersion::Simple,
            light_pairs: 1,
        },
        commands: vec![
            Command::Define {
                slot: 0,
                light: LightData::Ambient {
                    intensity: [LightIntensity(26); 3],
                    viewer: None,
                },
            },
            Command::Define {
                slot: 1,
                light: dir,
            },
            Command::NewFrame,
            Command::NewScanline,
            Command::NewPixel, // pixel 1: surface, shadow (opens), surface
            surface,
            shadow(true),
            surface,
            Command::NewPixel, // pixel 2: empty
            Command::Redefine {
                slot: 1,
                light: dir,
            },
            Command::NewPixel, // pixel 3: one shadow (closes), no surface
            shadow(false),
            Command::NewScanline,
            Command::NewPixel, // pixel 4: one surface
            surface,
            Command::Delete { slot: 1 },
        ],
    }
}

#[test]
fn hand_counted_stats() {
    let st = StreamStats::of(&stream());
    assert_eq!((st.frames, st.scanlines, st.pixels), (1, 2, 4));
    assert_eq!(
        (st.surfaces, st.shadows, st.shadow_opens, st.shadow_closes),
        (3, 2, 1, 1)
    );
    assert_eq!(st.objects(), 5);
    assert_eq!((st.defines, st.redefines, st.deletes), (2, 1, 1));
    assert_eq!(
        (
            st.max_surfaces_per_pixel,
            st.max_shadows_per_pixel,
            st.max_objects_per_pixel
        ),
        (2, 1, 3)
    );
    assert_eq!(st.pixels_covered, 2, "pixels 1 and 4 have a surface");
    // Means over all 4 pixels, the empty one included: 3/4, 2/4, 5/4.
    assert_eq!(st.mean_surfaces_per_pixel(), 0.75);
    assert_eq!(st.mean_shadows_per_pixel(), 0.5);
    assert_eq!(st.mean_objects_per_pixel(), 1.25);
}

#[test]
fn incremental_stats_match_at_every_step() {
    let s = stream();
    let mut st = StreamStats::new();
    for (k, c) in s.commands.iter().enumerate() {
        st.add(c);
        let prefix = Stream {
            header: s.header.clone(),
            commands: s.commands[..=k].to_vec(),
        };
        assert_eq!(st, StreamStats::of(&prefix), "after command {k}");
    }
    // The stream is valid: the readers take it, so stats of a read stream are these.
    let (read, _) =
        proof_stream::binary::read(&proof_stream::binary::to_bytes(&s)[..], "s").unwrap();
    assert_eq!(StreamStats::of(&read), st);
}

#[test]
fn json_and_table() {
    let st = StreamStats::of(&stream());
    assert_eq!(
        st.to_json(),
        "{\"frames\": 1, \"scanlines\": 2, \"pixels\": 4, \"pixels_covered\": 2, \"surfaces\": 3, \
         \"shadows\": 2, \"shadow_opens\": 1, \"shadow_closes\": 1, \"objects\": 5, \"defines\": 2, \
         \"redefines\": 1, \"deletes\": 1, \"max_surfaces_per_pixel\": 2, \"max_shadows_per_pixel\": 1, \
         \"max_objects_per_pixel\": 3, \"mean_surfaces_per_pixel\": 0.75, \"mean_shadows_per_pixel\": 0.5, \
         \"mean_objects_per_pixel\": 1.25}"
    );
    let table = st.to_string();
    println!("{table}");
    assert!(
        table.contains("pixels covered                  2\n"),
        "{table}"
    );
    assert!(
        table.contains("  objects (o)               1.250        3\n"),
        "{table}"
    );
    // Every row has the same width: an aligned table.
    let widths: Vec<usize> = table.lines().map(str::len).collect();
    assert!(widths[..11].iter().all(|w| *w == widths[0]), "{widths:?}");
}

#[test]
fn empty_stream_has_zero_means() {
    let s = Stream {
        header: stream().header,
        commands: vec![],
    };
    let st = StreamStats::of(&s);
    assert_eq!(st.mean_objects_per_pixel(), 0.0);
    assert!(st.to_json().contains("\"mean_objects_per_pixel\": 0}"));
}
