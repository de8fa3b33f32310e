//! The exact fast path against the golden model, bit for bit, at the active SIMD level (each
//! level this CPU has is run by `tests/levels.rs`): random streams of the stream crate's
//! generator (encoded from world values, with shadows and reloads), and streams of raw values
//! drawn over the formats' whole ranges, for both processor versions and every profile.

mod common;

use proof_fast::exact::{Layout, Lights};
use proof_fast::FastPipeline;
use proof_fixed::{Coefficient, LightIntensity, Profile, VecComp, Vector};
use proof_shading::Pipeline;
use proof_stream::{
    Command, Header, LightData, MaterialData, Object, ProcessorVersion, Stream, Surface,
    FORMAT_VERSION,
};

fn check(stream: &Stream, profile: &Profile, what: &str) {
    let (golden, _) = Pipeline::run(stream, profile);
    for threads in [1, 2] {
        let fast = FastPipeline::new(profile).with_threads(threads).run(stream);
        assert_eq!(golden.len(), fast.len(), "{what}: number of outputs");
        if let Some(i) = (0..golden.len()).find(|&i| golden[i] != fast[i]) {
            panic!(
                "{what} ({threads} threads, {}): object {i} differs: golden {:?}, fast {:?}",
                proof_fast::Simd::active().level(),
                golden[i],
                fast[i]
            );
        }
    }
}

#[test]
fn random_encoded_streams_match_the_golden_model() {
    for (what, s, p) in common::random_encoded_streams() {
        check(&s, &p, &what);
    }
}

#[test]
fn raw_streams_over_the_whole_formats_match_the_golden_model() {
    for (what, s, p) in common::raw_streams() {
        check(&s, &p, &what);
    }
}

#[test]
fn the_paper_profile_runs_on_the_lanes() {
    assert!(FastPipeline::new(&Profile::load("paper").unwrap()).is_fast());
    assert!(FastPipeline::new(&Profile::load("narrow").unwrap()).is_fast());
    // 24-bit vectors do not fit 32-bit lanes: the golden model serves that profile.
    assert!(!FastPipeline::new(&Profile::load("wide").unwrap()).is_fast());
}

#[test]
fn the_simple_versions_loaded_vector_bound_is_the_widths() {
    // Rule 4 of exact.rs: with the most negative N (each component -2^(vi+vf)) and a loaded L of
    // components -A, the dot product is 3·2^(vi+vf)·A. At the bound it fits i32 and the lanes
    // shade; one more and `Lights::new` must send the light to the golden model.
    for name in ["paper", "narrow"] {
        let p = Profile::load(name).unwrap();
        let f = &p.formats;
        let lay = Layout::new(&p).unwrap();
        let a = lay.max_loaded();
        let bits = f.vector_int_bits + f.vector_frac_bits;
        assert!(
            (3 * a as i64) << bits <= i32::MAX as i64,
            "{name}: bound {a} too large"
        );
        assert!(
            (3 * (a as i64 + 1)) << bits > i32::MAX as i64,
            "{name}: bound {a} too small"
        );
        let (lo, _) = VecComp::bounds(f);
        let one_l = LightIntensity(1 << f.light_intensity_bits);
        let light = |c: i32| LightData::Directional {
            intensity: [one_l; 3],
            direction: Vector::from_raw([-c; 3]),
            highlight: Vector::from_raw([-c; 3]),
        };
        let version = ProcessorVersion::Simple;
        assert!(Lights::new(&lay, version, &[None, Some(light(a))]).is_some());
        assert!(Lights::new(&lay, version, &[None, Some(light(a + 1))]).is_none());
        // At the bound the lanes' integers are the golden model's.
        let one_c = Coefficient(1 << f.coefficient_bits);
        let surface = Surface {
            normal: Vector::from_raw([lo as i32; 3]),
            point: Vector::from_raw([0; 3]),
            material: MaterialData {
                ka: [one_c; 3],
                kd: [one_c; 3],
                ks: [one_c; 3],
                m: 1,
            },
            tag: 0,
        };
        let mut commands = vec![
            Command::Define {
                slot: 1,
                light: light(a),
            },
            Command::NewFrame,
            Command::NewScanline,
        ];
        for _ in 0..40 {
            commands.push(Command::NewPixel);
            commands.push(Command::Object(Object::Surface(surface)));
        }
        let s = Stream {
            header: Header {
                version: FORMAT_VERSION,
                profile: p.name.clone(),
                processor: version,
                light_pairs: 1,
            },
            commands,
        };
        // The lanes shade it (not the golden model), and their integers are the golden ones.
        let fast = FastPipeline::new(&p);
        assert!(fast.loaded(&s.header, s.commands[..1].iter()).is_some());
        check(&s, &p, &format!("{name}: a loaded vector at the bound"));
    }
}

#[test]
fn past_the_paper_streams_run_on_the_lanes() {
    // Spot cones, attenuation and the local viewer are shaded by the lanes (not handed to the
    // golden model) for the lane profiles, so that the comparisons above test the lanes.
    let mut seen = 0;
    for (what, s, p) in common::random_encoded_streams()
        .into_iter()
        .chain(common::raw_streams())
        .filter(|(w, _, p)| w.contains("past the paper") && p.name != "wide")
    {
        let defines: Vec<&Command> = s
            .commands
            .iter()
            .take_while(|c| matches!(c, Command::Define { .. }))
            .collect();
        let lights = || {
            defines.iter().filter_map(|c| match c {
                Command::Define { light, .. } => Some(light),
                _ => None,
            })
        };
        assert!(
            lights().any(|l| l.has_factor()),
            "{what}: no light with a factor"
        );
        if !what.starts_with("raw") {
            assert!(lights().any(|l| l.viewer().is_some()), "{what}: no viewer");
        }
        let fast = FastPipeline::new(&p);
        assert!(
            fast.loaded(&s.header, defines.iter().copied()).is_some(),
            "{what}: the lanes refuse its lights"
        );
        seen += 1;
    }
    assert_eq!(seen, 12);
}
