//! The same PNG at every SIMD level: the demo scene (small) rendered with the fast lanes at
//! each level this CPU has — the exact choice, bit for bit the golden model's, and the float
//! choice, the same f32 operations in the same order at every level — and its PNG bytes
//! compared with the portable level's. Each level run is printed; a level the CPU lacks is
//! not run here (tests/levels.rs of proof-fast reports those as ignored; the aarch64 run of
//! scripts/test-aarch64 runs NEON).

use proof_fast::{Level, Simd};
use proof_filter::{encode_png, Encoding};
use proof_fixed::Profile;
use proof_render::{Frame, Options};
use proof_scene::{Scene, ShadingChoice};

fn png(frame: &Frame, scene: &Scene) -> Vec<u8> {
    let image = frame.render(Options::default(), &|| {}).unwrap().image;
    let mut bytes = Vec::new();
    encode_png(
        &image,
        scene.image.width,
        scene.image.height,
        Encoding::Srgb8,
        &mut bytes,
    )
    .unwrap();
    bytes
}

/// `scene` at every level the CPU has, exact and float, against the portable level's PNG,
/// and the portable exact PNG against the golden model's; `tag` names the failure evidence.
/// The exact lanes must shade the frame's lights themselves (not hand them to the golden
/// model), so that the comparison tests the lanes.
fn levels_agree(mut scene: Scene, tag: &str) {
    let profile = Profile::load("paper").unwrap();
    let portable = Simd::new(Level::Portable).unwrap();
    for choice in [ShadingChoice::Exact, ShadingChoice::Float] {
        scene.shading.choice = choice;
        let frame = |simd| Frame::new(&scene, &profile, true).unwrap().with_simd(simd);
        let f = frame(portable);
        let want = png(&f, &scene);
        if choice == ShadingChoice::Exact {
            let fast = proof_fast::FastPipeline::new(&profile);
            assert!(
                fast.loaded(f.header(), f.defines().iter()).is_some(),
                "{tag}: the lanes refuse the frame's lights"
            );
            // The portable lanes are the golden model's integers (the PNG of its entries).
            let golden = f
                .shade(
                    Options {
                        golden: true,
                        record: false,
                    },
                    &|| {},
                )
                .unwrap();
            let mut bytes = Vec::new();
            encode_png(
                &f.filter(&golden.resolved),
                scene.image.width,
                scene.image.height,
                Encoding::Srgb8,
                &mut bytes,
            )
            .unwrap();
            // The golden model's image is the expected one.
            proof_filter::evidence::assert_png(
                &format!("{tag}-exact-portable"),
                &want,
                &bytes,
                None,
            );
        }
        for simd in Simd::available() {
            let got = png(&frame(simd), &scene);
            let name = format!("{tag}-{}-{}", choice.name(), simd.level());
            proof_filter::evidence::assert_png(&name, &got, &want, None);
            println!(
                "{tag}: {choice:?}: {} gives the portable level's PNG ({} bytes)",
                simd.level(),
                got.len()
            );
        }
    }
}

#[test]
fn every_level_renders_the_same_png() {
    let mut scene = Scene::demo().unwrap();
    (scene.image.width, scene.image.height, scene.image.samples) = (120, 96, 4);
    levels_agree(scene, "levels");
}

/// The demo scene past the paper: a local viewer (with the half vector it needs), every
/// positional light a spot aimed at the scene's centre (cutoffs 25° to 65°, exponents 0 to
/// 32) and every one attenuated.
fn past_the_paper_demo() -> Scene {
    use proof_stream::{WorldLight, WorldSpot};
    let mut scene = Scene::demo().unwrap();
    (scene.image.width, scene.image.height, scene.image.samples) = (120, 96, 4);
    scene.shading.viewer = proof_scene::Viewer::Local;
    scene.shading.highlight = proof_stream::Highlight::Half;
    let mut k = 0;
    for l in &mut scene.lights {
        if let WorldLight::Positional {
            position,
            spot,
            attenuation,
            ..
        } = l
        {
            *spot = Some(WorldSpot {
                direction: position.map(|c| -c),
                exponent: [0.0, 4.0, 32.0][k % 3],
                cutoff: 25.0 + 10.0 * k as f64,
            });
            *attenuation = Some([1.0, 0.02 * k as f64, 0.005]);
            k += 1;
        }
    }
    assert!(k > 0, "the demo scene has positional lights");
    scene
}

#[test]
fn every_level_renders_the_same_png_past_the_paper() {
    // Spot cones, attenuation and the local viewer: the exact lanes (not the golden model:
    // `FastPipeline::loaded` takes the frame's lights) at every level give the golden model's
    // PNG, and the float lanes the portable level's.
    levels_agree(past_the_paper_demo(), "levels-past");
}

#[test]
fn float_and_gouraud_frames_take_more_than_64_lights() {
    // 70 dim directional lights (the float lit mask once had 64 bits: `FloatSurfaces::push_counters`); the last
    // one, a bright one, must show in the image.
    use proof_stream::WorldLight;
    let mut scene = Scene::demo().unwrap();
    (scene.image.width, scene.image.height, scene.image.samples) = (48, 40, 1);
    scene
        .lights
        .retain(|l| matches!(l, WorldLight::Ambient { .. }));
    for k in 0..69 {
        let a = k as f64 * 0.37;
        scene.lights.push(WorldLight::Directional {
            direction: [a.cos(), 1.0, a.sin()],
            intensity: [0.005; 3],
        });
    }
    let last = WorldLight::Directional {
        direction: [0.0, 0.3, 1.0],
        intensity: [0.8, 0.2, 0.2],
    };
    let profile = Profile::load("paper").unwrap();
    for choice in [ShadingChoice::Float, ShadingChoice::Gouraud] {
        scene.shading.choice = choice;
        let render = |scene: &Scene| {
            let f = Frame::new(scene, &profile, true).unwrap();
            f.render(Options::default(), &|| {}).unwrap().image
        };
        let without = render(&scene);
        let mut with = scene.clone();
        with.lights.push(last);
        let with = render(&with);
        let brighter = with
            .iter()
            .zip(&without)
            .filter(|(a, b)| a[0] > b[0] + 0.01)
            .count();
        assert!(
            brighter > 100,
            "{choice:?}: the 70th light reaches {brighter} pixels"
        );
    }
}
