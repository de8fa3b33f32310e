//! The renderer's fast path (object lists straight into the exact lanes, no commands) against
//! the golden model fed the frame's command stream: the same shaded surfaces, bit for bit, for
//! every profile, both processor versions, with and without shadows.

use proof_fixed::Profile;
use proof_render::{Frame, Options, Shaded};
use proof_scene::{Filter, Scene, ShadingChoice};
use proof_shading::Pipeline;
use std::path::Path;

fn scenes() -> Vec<(&'static str, Scene)> {
    let mut demo = Scene::demo().unwrap();
    (demo.image.width, demo.image.height, demo.image.samples) = (96, 80, 4);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../cli/tests/scenes");
    let mut simple = Scene::load(&dir.join("small-directional.toml")).unwrap();
    simple.shading.choice = ShadingChoice::Simple;
    vec![("demo", demo), ("small-directional simple", simple)]
}

fn shade(frame: &Frame, golden: bool, record: bool) -> Shaded {
    frame.shade(Options { golden, record }, &|| {}).unwrap()
}

/// The entries as bits, so that the comparison is exact.
fn bits(s: &Shaded) -> Vec<([u32; 3], u64)> {
    let r = &s.resolved;
    r.entries
        .iter()
        .map(|(c, m)| (c.map(f32::to_bits), *m))
        .collect()
}

#[test]
fn fast_frames_are_the_golden_models() {
    for (name, scene) in scenes() {
        for profile in ["paper", "narrow", "wide"] {
            for shadows in [true, false] {
                let p = Profile::load(profile).unwrap();
                let frame = Frame::new(&scene, &p, shadows).unwrap();
                let (fast, golden) = (shade(&frame, false, false), shade(&frame, true, false));
                let what = format!("{name}, {profile}, shadows {shadows}");
                assert!(!fast.resolved.entries.is_empty(), "{what}: nothing shaded");
                assert_eq!(fast.resolved.offsets, golden.resolved.offsets, "{what}");
                assert_eq!(bits(&fast), bits(&golden), "{what}");
                assert_eq!(fast.stats.surfaces, golden.stats.surfaces, "{what}");
                assert_eq!(fast.stats.shadows, golden.stats.shadows, "{what}");
                if shadows && name == "demo" {
                    assert!(
                        fast.stats.shadows > 0,
                        "{what}: no shadow polygon reached a pixel"
                    );
                }
            }
        }
    }
}

#[test]
fn the_recorded_stream_shades_to_the_frames_entries() {
    for (name, scene) in scenes() {
        let p = Profile::load("paper").unwrap();
        let frame = Frame::new(&scene, &p, true).unwrap();
        let shaded = shade(&frame, false, true);
        assert!(
            shaded.commands.len() > shaded.resolved.entries.len(),
            "{name}"
        );
        proof_stream::validate::check_commands(frame.header(), &shaded.commands, &p.formats)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut golden = Pipeline::new(frame.header(), &p);
        let out: Vec<([u32; 3], u64)> = shaded
            .commands
            .iter()
            .filter_map(|c| golden.command(c))
            .map(|o| {
                let rgb = o.intensity.map(|i| (i.to_f64(&p.formats) as f32).to_bits());
                (rgb, o.tag)
            })
            .collect();
        assert_eq!(out, bits(&shaded), "{name}");
    }
}

#[test]
fn render_is_shade_then_filter() {
    for (name, mut scene) in scenes() {
        for filter in [Filter::Box, Filter::Mitchell] {
            scene.image.filter = filter;
            let p = Profile::load("paper").unwrap();
            let frame = Frame::new(&scene, &p, true).unwrap();
            let two = frame.filter(&shade(&frame, false, false).resolved);
            let one = frame.render(Options::default(), &|| {}).unwrap().image;
            let bits = |v: &[[f32; 3]]| v.iter().map(|c| c.map(f32::to_bits)).collect::<Vec<_>>();
            assert_eq!(one.len(), (scene.image.width * scene.image.height) as usize);
            assert!(one.iter().any(|c| c[0] > 0.0), "{name}: a black image");
            assert_eq!(bits(&one), bits(&two), "{name} {filter:?}");
        }
    }
}

#[test]
fn the_filter_and_the_object_stage_share_the_subpixel_unit() {
    // The filter stage reads subsample offsets in the object stage's units (`proof_filter::SUBSAMPLE_UNIT`).
    assert_eq!(proof_filter::SUBSAMPLE_UNIT, proof_scene::samples::SUBPIXEL);
}
