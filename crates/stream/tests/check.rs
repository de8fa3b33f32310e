//! `Stream::check`: a stream made in memory meets the readers' contract, and a broken one is
//! named by its command.

use proof_fixed::Profile;
use proof_stream::random::{random_stream, RandomConfig};
use proof_stream::{Command, Location, Object, ProcessorVersion, ShadowPolygon};

#[test]
fn random_streams_pass_the_check() {
    for (seed, processor, positional) in [
        (1, ProcessorVersion::Normalizing, 2),
        (2, ProcessorVersion::Simple, 0),
    ] {
        let cfg = RandomConfig {
            processor,
            positional,
            shadow_probability: 0.5,
            reload_probability: 0.3,
            ..RandomConfig::default()
        };
        let s = random_stream(seed, &cfg);
        let f = Profile::load(&cfg.profile).unwrap().formats;
        s.check(&f).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    }
}

#[test]
fn the_check_names_the_first_broken_command() {
    let cfg = RandomConfig::default();
    let f = Profile::load(&cfg.profile).unwrap().formats;
    let mut s = random_stream(3, &cfg);
    // A shadow polygon of a slot the pipeline lacks, after the loading mode.
    let at = s.header.light_pairs as usize + 1;
    s.commands.insert(
        at + 3,
        Command::Object(Object::Shadow(ShadowPolygon {
            light: s.header.light_pairs + 1,
            opens: true,
            tag: 0,
        })),
    );
    let e = s.check(&f).unwrap_err();
    assert_eq!(e.location, Location::Command(at + 3), "{e}");
    assert!(e.message.contains("does not exist"), "{e}");
    // An object before any pixel: the order's rule.
    let mut s = random_stream(3, &cfg);
    assert_eq!(s.commands[at], Command::NewFrame);
    let shadow = ShadowPolygon {
        light: 1,
        opens: true,
        tag: 0,
    };
    s.commands
        .insert(at + 1, Command::Object(Object::Shadow(shadow)));
    let e = s.check(&f).unwrap_err();
    assert_eq!(e.location, Location::Command(at + 1), "{e}");
}
