//! Each wall's shadow polygons are scanned only within its reach (the wall cut to the box of
//! the surfaces and the eye, `raster::wall_reach`): the object lists must be those of the
//! whole walls, pixel for pixel, on scenes where the walls reach far past the surfaces, the
//! eye sits among the volumes or inside them, and fields of view from narrow to wide.

use proof_object::{Band, ObjectStage};
use proof_scene::Scene;

fn bands(stage: &ObjectStage) -> Vec<Band> {
    (0..stage.bands()).map(|b| stage.band(b)).collect()
}

/// The demo seen from `eye` towards `target` with `fov_y`, at `w × h` and `samples`.
fn demo(eye: [f64; 3], target: [f64; 3], fov_y: f64, w: u32, h: u32, samples: u32) -> Scene {
    let mut s = Scene::demo().unwrap();
    (s.camera.eye, s.camera.target, s.camera.fov_y) = (eye, target, fov_y);
    (s.image.width, s.image.height, s.image.samples) = (w, h, samples);
    s
}

#[test]
fn the_walls_reach_leaves_every_list_as_it_was() {
    let views = [
        ("demo", [0.6, 6.0, 13.5], [0.0, 1.3, 0.0], 36.0),
        (
            "low among the volumes",
            [1.5, 0.35, 4.0],
            [0.0, 0.6, 0.0],
            36.0,
        ),
        ("orbited", [10.0, 4.0, -8.0], [0.0, 1.3, 0.0], 36.0),
        ("under the objects", [0.3, 0.15, 0.2], [3.0, 0.5, 3.0], 70.0),
        ("far, narrow", [40.0, 30.0, 50.0], [0.0, 1.0, 0.0], 10.0),
        ("wide", [-6.0, 2.0, 6.0], [0.0, 1.0, 0.0], 100.0),
    ];
    let mut fewer = 0;
    for (name, eye, target, fov) in views {
        for (w, h, samples) in [(96, 72, 1), (80, 60, 4), (160, 40, 4)] {
            let s = demo(eye, target, fov, w, h, samples);
            let cut = ObjectStage::new(&s, true).unwrap();
            let whole = ObjectStage::without_wall_reach(&s, true).unwrap();
            assert!(cut.shadow_pairs() <= whole.shadow_pairs(), "{name}");
            fewer += (cut.shadow_pairs() < whole.shadow_pairs()) as usize;
            for (b, (c, o)) in bands(&cut).iter().zip(bands(&whole)).enumerate() {
                assert_eq!(c.offsets, o.offsets, "{name} {w}x{h}x{samples}: band {b}");
                assert_eq!(
                    c.fragments, o.fragments,
                    "{name} {w}x{h}x{samples}: band {b}"
                );
            }
        }
    }
    // (Not vacuous: the reach does cut the walls' scan in most of these views.)
    assert!(
        fewer >= 12,
        "the reach cut the scan in only {fewer} of 18 views"
    );
}

/// A shadow world made at one camera (`ShadowWorld`) gives every other camera's stage the lists
/// of its own (`ObjectStage::new`): no camera plays a part in it (that the world's volumes
/// are right is `visibility.rs`'s to show). Among the views, one with the eye inside them.
#[test]
fn a_shadow_world_serves_every_camera() {
    use proof_object::ShadowWorld;
    let world = ShadowWorld::new(&Scene::demo().unwrap());
    let views = [
        ([0.6, 6.0, 13.5], [0.0, 1.3, 0.0], 36.0),
        ([10.0, 4.0, -8.0], [0.0, 1.3, 0.0], 36.0),
        ([0.3, 0.15, 0.2], [3.0, 0.5, 3.0], 70.0),
        ([-6.0, 2.0, 6.0], [0.0, 1.0, 0.0], 100.0),
    ];
    let mut eye_inside = false;
    for (k, (eye, target, fov)) in views.into_iter().enumerate() {
        let s = demo(eye, target, fov, 96, 72, 4);
        let own = ObjectStage::new(&s, true).unwrap();
        let taken = ObjectStage::with_world(&s, true, Some(&world)).unwrap();
        eye_inside |= own.casting.as_ref().is_some_and(|c| c.any_eye);
        assert_eq!(own.shadow_pairs(), taken.shadow_pairs(), "view {k}");
        for (b, (o, t)) in bands(&own).iter().zip(bands(&taken)).enumerate() {
            assert_eq!(o.offsets, t.offsets, "view {k}: band {b}");
            assert_eq!(o.fragments, t.fragments, "view {k}: band {b}");
        }
    }
    assert!(eye_inside, "no view has the eye inside a volume");
    // A world of another scene (the demo with an object less) is not taken.
    let mut fewer = Scene::demo().unwrap();
    fewer.objects.pop();
    let s = demo([0.6, 6.0, 13.5], [0.0, 1.3, 0.0], 36.0, 96, 72, 4);
    let other = ShadowWorld::new(&fewer);
    let own = ObjectStage::new(&s, true).unwrap();
    let taken = ObjectStage::with_world(&s, true, Some(&other)).unwrap();
    for (o, t) in bands(&own).iter().zip(bands(&taken)) {
        assert_eq!(o.fragments, t.fragments);
    }
}
