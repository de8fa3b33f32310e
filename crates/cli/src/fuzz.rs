//! The bodies of the fuzz targets (`fuzz/fuzz_targets/*.rs`, cargo-fuzz): each takes any bytes
//! and must return — an `Err` is a refusal, which is fine; a panic, a hang or an abort is a
//! finding. The same functions run every committed corpus and crash input in the normal test
//! suite (`crates/cli/tests/fuzz_regressions.rs`), so a finding once fixed stays fixed.

use std::path::Path;

/// A fuzz target's body.
pub type Target = fn(&[u8]);

/// The targets by name, as `fuzz/` and `scripts/fuzz` name them.
pub const TARGETS: &[(&str, Target)] = &[
    ("obj", obj),
    ("ply", ply),
    ("scene", scene),
    ("profile", profile),
    ("shade", shade),
    ("stream", stream),
    ("render", render),
];

/// An OBJ file (no material files: `mtllib` finds none) and the same bytes as an MTL file.
pub fn obj(data: &[u8]) {
    let _ = proof_scene::mesh::obj(data, "fuzz.obj", Some(Path::new("/nonexistent")));
    let _ = proof_scene::mesh::mtl(data, "fuzz.mtl", &mut Vec::new());
}

/// A PLY file, ASCII or binary.
pub fn ply(data: &[u8]) {
    let _ = proof_scene::mesh::ply(data, "fuzz.ply");
}

/// A scene file (its meshes built in; a mesh file is not found).
pub fn scene(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = proof_scene::Scene::parse(text, "fuzz.toml", Path::new("/nonexistent"));
    }
}

/// A profile file.
pub fn profile(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(p) = proof_fixed::Profile::parse(text, "fuzz.toml") {
            // A valid profile must build its units.
            let _ = proof_fixed::Units::new(&p);
        }
    }
}

/// A `proof shade` document: prepared, and shaded when it is valid.
pub fn shade(data: &[u8]) {
    if let Ok(p) = crate::shade::prepare(data, "fuzz.json") {
        // Bounded work: shading is linear in pixels × objects × lights.
        let objects: usize = p.stream.commands.len();
        if objects.saturating_mul(p.stream.header.processors()) < 1 << 22 {
            let _ = crate::shade::shade(&p);
        }
    }
}

/// A command stream in either form, run through the golden model when it reads.
pub fn stream(data: &[u8]) {
    if let Ok((s, profile)) = proof_stream::read_any(data, "fuzz.stream") {
        if s.commands.len().saturating_mul(s.header.processors()) < 1 << 22 {
            let _ = proof_shading::Pipeline::run(&s, &profile);
        }
    }
}

/// A scene rendered at 8×8 pixels and 4 subsamples (its own size ignored) through the three
/// stages.
pub fn render(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut scene) = proof_scene::Scene::parse(text, "fuzz.toml", Path::new("/nonexistent"))
    else {
        return;
    };
    scene.image.width = scene.image.width.min(8);
    scene.image.height = scene.image.height.min(8);
    scene.image.samples = scene.image.samples.min(4);
    // Bounded work: a few lights and triangles.
    let triangles: usize = scene.objects.iter().map(|o| o.mesh.triangles.len()).sum();
    if scene.lights.len() > 8 || triangles > 20_000 {
        return;
    }
    let Ok(profile) = proof_fixed::Profile::load(&scene.shading.profile) else {
        return;
    };
    if let Ok(frame) = proof_render::Frame::new(&scene, &profile, true) {
        let _ = frame.render(proof_render::Options::default(), &|| {});
    }
}
