//! An independent check of the shadow polygons (docs/interpretations.md, "Shadow volumes"): for every covered pixel centre, the
//! object stage's interpolated surface point `P` is ray-cast towards each light against the
//! scene's triangles (a small BVH of its own, no code shared with the shadow-volume path), and
//! the result is compared with the lit mask that the shading stage's counters give for that
//! pixel's list (section 3.3: lit where the light's counter is 0).
//!
//! Disagreements are sorted into three kinds:
//! - *by design*: lit by the counters, shaded by the ray cast, on a surface seen from its front
//!   whose interpolated normal faces the light, and lit again when the ray cast leaves out the
//!   surface's own mesh but for its *deep* triangles (those that face away from the light with
//!   all their vertex normals): the terminator technique (docs/interpretations.md, entry 22).
//!   Those on a triangle that itself faces away from the light are counted apart again;
//! - *silhouette*: within a pixel of a ray-cast shadow edge (a pixel of the 3×3 neighbourhood
//!   whose ray-cast visibility of that light differs) or of an object edge: the shadow
//!   polygons are decided on the pixel centre at pixel resolution, as the paper's architecture
//!   does;
//! - *other*: none allowed beyond 0.01 % of the pairs.
//!
//! `PROOF_VISIBILITY_IMAGES=DIR` writes, per scene, the light reaching each pixel by the
//! counters and by the ray cast (ambient plus, for every light that reaches it, its colour
//! times `max(N·L, 0)` of the unit interpolated normal: white surfaces, diffuse only) and the
//! disagreements (red: other, yellow: silhouette, blue: by design), as PNGs.

use proof_object::{Fragment, ObjectStage};
use proof_scene::math::{add, cross, dot, normalize, scale, sub, V3};
use proof_scene::{Object, Scene};
use proof_stream::WorldLight;
use std::path::Path;

// ---- a small BVH of the scene's triangles ----

struct Bvh {
    tris: Vec<[V3; 3]>,
    /// Each triangle's index in the input.
    ids: Vec<u32>,
    /// Nodes: bounds, and either two children (`left`, `left + 1`) or a leaf range.
    nodes: Vec<Node>,
}

struct Node {
    lo: V3,
    hi: V3,
    /// Leaf: `count > 0` triangles from `first`; inner: children `first`, `first + 1`.
    first: u32,
    count: u32,
}

impl Bvh {
    fn new(tris: Vec<[V3; 3]>) -> Bvh {
        let mut nodes = Vec::new();
        let n = tris.len();
        let mut tris: Vec<([V3; 3], u32)> = tris.into_iter().zip(0..).collect();
        nodes.push(Node {
            lo: [0.0; 3],
            hi: [0.0; 3],
            first: 0,
            count: 0,
        });
        Self::build(&mut tris, &mut nodes, 0, 0, n);
        let (tris, ids) = tris.into_iter().unzip();
        Bvh { tris, ids, nodes }
    }

    fn bounds(tris: &[[V3; 3]]) -> (V3, V3) {
        Self::bounds_of(tris.iter())
    }

    fn bounds_of<'a>(tris: impl Iterator<Item = &'a [V3; 3]>) -> (V3, V3) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for t in tris {
            for p in t {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        }
        (lo, hi)
    }

    fn build(
        tris: &mut [([V3; 3], u32)],
        nodes: &mut Vec<Node>,
        at: usize,
        first: usize,
        end: usize,
    ) {
        let (lo, hi) = Self::bounds_of(tris[first..end].iter().map(|t| &t.0));
        nodes[at].lo = lo;
        nodes[at].hi = hi;
        if end - first <= 4 {
            nodes[at].first = first as u32;
            nodes[at].count = (end - first) as u32;
            return;
        }
        // Median split on the longest axis of the bounds.
        let axis = (0..3)
            .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
            .unwrap();
        let key = |t: &([V3; 3], u32)| t.0[0][axis] + t.0[1][axis] + t.0[2][axis];
        tris[first..end].sort_by(|a, b| key(a).total_cmp(&key(b)));
        let mid = (first + end) / 2;
        let left = nodes.len();
        for _ in 0..2 {
            nodes.push(Node {
                lo: [0.0; 3],
                hi: [0.0; 3],
                first: 0,
                count: 0,
            });
        }
        nodes[at].first = left as u32;
        Self::build(tris, nodes, left, first, mid);
        Self::build(tris, nodes, left + 1, mid, end);
    }

    /// Whether any triangle meets the ray `o + t·d`, `tmin < t < tmax`.
    fn occluded(&self, o: V3, d: V3, tmin: f64, tmax: f64) -> bool {
        self.occluded_but(o, d, tmin, tmax, |_| false)
    }

    /// `occluded`, the triangles (input indices) for which `skip` holds left out.
    fn occluded_but(
        &self,
        o: V3,
        d: V3,
        tmin: f64,
        tmax: f64,
        skip: impl Fn(usize) -> bool,
    ) -> bool {
        let inv = d.map(|x| 1.0 / x);
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i];
            // Slab test.
            let (mut t0, mut t1) = (tmin, tmax);
            for k in 0..3 {
                let (a, b) = ((n.lo[k] - o[k]) * inv[k], (n.hi[k] - o[k]) * inv[k]);
                let (a, b) = if a < b { (a, b) } else { (b, a) };
                t0 = t0.max(a);
                t1 = t1.min(b);
            }
            if t0 > t1 || t0.is_nan() || t1.is_nan() {
                continue;
            }
            if n.count == 0 {
                stack.push(n.first as usize);
                stack.push(n.first as usize + 1);
                continue;
            }
            let range = n.first as usize..(n.first + n.count) as usize;
            for (t, &id) in self.tris[range.clone()].iter().zip(&self.ids[range]) {
                if skip(id as usize) {
                    continue;
                }
                if let Some(t) = hit(o, d, t) {
                    if t > tmin && t < tmax {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// Möller-Trumbore: the ray parameter where `o + t·d` meets triangle `p`.
fn hit(o: V3, d: V3, p: &[V3; 3]) -> Option<f64> {
    let (e1, e2) = (sub(p[1], p[0]), sub(p[2], p[0]));
    let h = cross(d, e2);
    let det = dot(e1, h);
    if det.abs() < 1e-300 {
        return None;
    }
    let s = sub(o, p[0]);
    let u = dot(s, h) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = cross(s, e1);
    let v = dot(d, q) / det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(dot(e2, q) / det)
}

// ---- the check ----

#[derive(Debug, Default)]
struct Tally {
    pairs: u64,
    agree: u64,
    by_design: u64,
    /// Of those, the pairs on a triangle that faces away from the light.
    facing_away: u64,
    silhouette: u64,
    other: u64,
}

/// Per pixel: the surface's object (u32::MAX: none), the geometric "front faces away from
/// the light and is seen from the front" flags, the counters' and the ray cast's lit masks.
struct Pixel {
    object: u32,
    away: u64,
    /// By design: lit by the counters, shaded by the ray cast, seen from the front with the
    /// interpolated normal facing the light, and lit when the ray cast leaves out the
    /// surface's own mesh but for its deep triangles (the terminator technique, entry 22).
    design: u64,
    counters: u64,
    ray: u64,
    /// Per light `max(N·L, 0)` of the unit interpolated normal (for the pictures).
    diffuse: Vec<f32>,
}

fn check(name: &str, scene: &Scene) -> Tally {
    assert_eq!(
        scene.image.samples, 1,
        "{name}: the check works at pixel centres"
    );
    let stage = ObjectStage::new(scene, true).unwrap();
    let lights = &stage.lights;
    let nl = lights.len();
    assert!(nl <= 64);
    // The occluders: every triangle of every object that casts shadows, with its object,
    // its front normal (the side of its vertex normals) and its vertex normals.
    let mut tris = Vec::new();
    let mut info: Vec<(u32, V3, [V3; 3])> = Vec::new();
    for (oi, o) in scene
        .objects
        .iter()
        .enumerate()
        .filter(|o| o.1.casts_shadows)
    {
        let m = &o.mesh;
        for t in &m.triangles {
            let p = t.p.map(|i| m.positions[i as usize]);
            let vn = t.n.map(|i| m.normals[i as usize]);
            let mut g = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            if dot(g, add(add(vn[0], vn[1]), vn[2])) < 0.0 {
                g = scale(g, -1.0);
            }
            tris.push(p);
            info.push((oi as u32, g, vn));
        }
    }
    let tri_points = tris.clone();
    // Whether occluder `k` is in the deep set of the light `towards` (a function of the
    // point): it faces away from the light and so do its vertex normals.
    let deep = |k: usize, towards: &dyn Fn(V3) -> V3| {
        let p = &tri_points[k];
        let c = scale(add(add(p[0], p[1]), p[2]), 1.0 / 3.0);
        dot(info[k].1, towards(c)) < 0.0 && (0..3).all(|v| dot(info[k].2[v], towards(p[v])) <= 0.0)
    };
    let (lo, hi) = Bvh::bounds(&tris);
    let diameter = proof_scene::math::length(sub(hi, lo)).max(1e-6);
    let eps = 1e-7 * diameter;
    let bvh = Bvh::new(tris);
    let eye = scene.camera.eye;
    let (w, h) = (stage.width, stage.height);
    let mut pixels: Vec<Pixel> = Vec::with_capacity((w * h) as usize);
    for b in 0..stage.bands() {
        let band = stage.band(b);
        let rows = stage.band_rows;
        for y in b * rows..((b + 1) * rows).min(h) {
            for x in 0..w {
                let mut counter = vec![0i32; nl];
                let mut px = Pixel {
                    object: u32::MAX,
                    away: 0,
                    design: 0,
                    counters: 0,
                    ray: 0,
                    diffuse: Vec::new(),
                };
                for f in band.pixel(x, y) {
                    match f {
                        Fragment::Shadow(s) => {
                            counter[s.light as usize - 1] += if s.opens { 1 } else { -1 }
                        }
                        Fragment::Surface(sf) => {
                            assert_eq!(px.object, u32::MAX, "{name}: one surface per pixel");
                            let src = &stage.sources[sf.tri as usize];
                            px.object = src.object;
                            let (n_shading, p) = stage.interpolated(sf);
                            // The triangle's geometric normal on the side of its vertex
                            // normals (its front), and the side the eye sees.
                            let mut g = cross(sub(src.p[1], src.p[0]), sub(src.p[2], src.p[0]));
                            if dot(g, n_shading) < 0.0 {
                                g = scale(g, -1.0);
                            }
                            let front_seen = dot(g, sub(eye, src.p[0])) > 0.0;
                            let seen = if front_seen { g } else { scale(g, -1.0) };
                            let seen = normalize(seen).unwrap_or([0.0; 3]);
                            let origin = add(p, scale(seen, eps));
                            for (l, light) in lights.iter().enumerate() {
                                if counter[l] == 0 {
                                    px.counters |= 1 << l;
                                }
                                let (d, tmax) = match *light {
                                    WorldLight::Directional { direction, .. } => {
                                        (direction, f64::INFINITY)
                                    }
                                    WorldLight::Positional { position, .. } => {
                                        (sub(position, origin), 1.0)
                                    }
                                    WorldLight::Ambient { .. } => unreachable!(),
                                };
                                let ray_lit = !bvh.occluded(origin, d, eps / 1e3, tmax);
                                if ray_lit {
                                    px.ray |= 1 << l;
                                }
                                let smooth_lit = dot(n_shading, d) > 0.0;
                                if counter[l] == 0 && !ray_lit && front_seen && smooth_lit {
                                    let towards = |q: V3| match *light {
                                        WorldLight::Positional { position, .. } => sub(position, q),
                                        _ => d,
                                    };
                                    let own = src.object;
                                    let skip = |k: usize| info[k].0 == own && !deep(k, &towards);
                                    if !bvh.occluded_but(origin, d, eps / 1e3, tmax, skip) {
                                        px.design |= 1 << l;
                                    }
                                }
                                if front_seen && dot(g, d) < 0.0 {
                                    px.away |= 1 << l;
                                }
                                let (n, d) = (normalize(n_shading), normalize(d));
                                let nl = n.zip(d).map_or(0.0, |(n, d)| dot(n, d).max(0.0));
                                px.diffuse.push(nl as f32);
                            }
                        }
                    }
                }
                pixels.push(px);
            }
        }
    }
    // Sort the disagreements.
    let mut t = Tally::default();
    let mut image_c = vec![[0.0f64; 3]; pixels.len()];
    let mut image_r = vec![[0.0f64; 3]; pixels.len()];
    let mut image_d = vec![[0u8; 3]; pixels.len()];
    let ambient = stage.ambient.unwrap_or([0.0; 3]);
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let i = (y * w as i64 + x) as usize;
            let p = &pixels[i];
            if p.object == u32::MAX {
                continue;
            }
            image_c[i] = ambient;
            image_r[i] = ambient;
            for (l, light) in lights.iter().enumerate() {
                let intensity = match *light {
                    WorldLight::Directional { intensity, .. }
                    | WorldLight::Positional { intensity, .. } => intensity,
                    WorldLight::Ambient { .. } => unreachable!(),
                };
                let (c, r) = ((p.counters >> l) & 1 == 1, (p.ray >> l) & 1 == 1);
                let nl = p.diffuse[l] as f64;
                for k in 0..3 {
                    image_c[i][k] += c as u8 as f64 * intensity[k] * nl;
                    image_r[i][k] += r as u8 as f64 * intensity[k] * nl;
                }
                t.pairs += 1;
                if c == r {
                    t.agree += 1;
                    continue;
                }
                if (p.design >> l) & 1 == 1 {
                    t.by_design += 1;
                    t.facing_away += (p.away >> l) & 1;
                    image_d[i] = [60, 110, 255];
                    continue;
                }
                let mut edge = false;
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let (nx, ny) = (x + dx, y + dy);
                        if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                            continue;
                        }
                        let q = &pixels[(ny * w as i64 + nx) as usize];
                        edge |= q.object != p.object || ((q.ray >> l) & 1 == 1) != r;
                    }
                }
                if edge {
                    t.silhouette += 1;
                    image_d[i] = [255, 220, 0];
                } else {
                    t.other += 1;
                    image_d[i] = [255, 0, 0];
                }
            }
        }
    }
    if let Some(dir) = std::env::var_os("PROOF_VISIBILITY_IMAGES") {
        let dir = Path::new(&dir);
        std::fs::create_dir_all(dir).unwrap();
        let srgb = |v: f64| {
            let v = v.clamp(0.0, 1.0);
            let s = if v <= 0.003_130_8 {
                12.92 * v
            } else {
                1.055 * v.powf(1.0 / 2.4) - 0.055
            };
            (s * 255.0).round() as u8
        };
        // Each pixel shown as zoom × zoom (`PROOF_VISIBILITY_zoom`, default 3).
        let zoom = std::env::var("PROOF_VISIBILITY_zoom").map_or(3, |z| z.parse().unwrap());
        let save = |suffix: &str, rgb: &dyn Fn(usize) -> [u8; 3]| {
            let mut bytes = Vec::with_capacity((w * h * zoom * zoom * 3) as usize);
            for y in 0..h * zoom {
                for x in 0..w * zoom {
                    bytes.extend(rgb(((y / zoom) * w + x / zoom) as usize));
                }
            }
            let file = dir.join(format!("{name}-{suffix}.png"));
            image::save_buffer(
                file,
                &bytes,
                w * zoom,
                h * zoom,
                image::ExtendedColorType::Rgb8,
            )
            .unwrap();
        };
        save("counters", &|i| image_c[i].map(srgb));
        save("raycast", &|i| image_r[i].map(srgb));
        save("disagree", &|i| image_d[i]);
    }
    t
}

/// Assert the agreement figures of a scene, printing them.
fn assert_agrees(name: &str, scene: &Scene) -> Tally {
    let t = check(name, scene);
    let judged = t.pairs - t.by_design;
    let agree = t.agree as f64 / judged as f64;
    println!(
        "{name}: {} (pixel, light) pairs; agree {:.4} % of those not by design ({:.4} % of \
         all); by design {} ({} on triangles facing away from the light), silhouette {}, \
         other {}",
        t.pairs,
        100.0 * agree,
        100.0 * t.agree as f64 / t.pairs as f64,
        t.by_design,
        t.facing_away,
        t.silhouette,
        t.other
    );
    assert!(t.pairs > 1000, "{name}: too few pairs");
    assert!(agree >= 0.999, "{name}: {t:?}");
    assert!(
        t.other as f64 <= 1e-4 * judged as f64,
        "{name}: unexplained disagreements: {t:?}"
    );
    t
}

// ---- the scenes ----

fn scene(toml: &str) -> Scene {
    Scene::parse(toml, "visibility.toml", Path::new(".")).unwrap()
}

/// An OBJ mesh in world space as an object of the scene.
fn object(name: &str, obj: &str) -> Object {
    Object {
        name: name.into(),
        mesh: proof_scene::mesh::obj(obj.as_bytes(), name, None).unwrap(),
        casts_shadows: true,
    }
}

/// The box `[x0, x1] × [0, h] × [z0, z1]` without its top face, normals outwards.
fn open_box(x0: f64, x1: f64, z0: f64, z1: f64, h: f64) -> String {
    let mut s = String::new();
    for (x, y, z) in [
        (x0, 0.0, z0),
        (x1, 0.0, z0),
        (x1, 0.0, z1),
        (x0, 0.0, z1),
        (x0, h, z0),
        (x1, h, z0),
        (x1, h, z1),
        (x0, h, z1),
    ] {
        s += &format!("v {x} {y} {z}\n");
    }
    // Counter-clockwise seen from outside.
    s += "f 1 2 3 4\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
    s
}

/// A tube of radius `r` about the y axis at `(cx, cz)`, from y = 0 to `h`, without caps,
/// normals outwards; every other quad wound the other way (a file inconsistently wound: the
/// normals say which side is the front).
fn open_tube(cx: f64, cz: f64, r: f64, h: f64, segments: usize) -> String {
    let mut s = String::new();
    for i in 0..segments {
        let a = 2.0 * std::f64::consts::PI * i as f64 / segments as f64;
        let (x, z) = (cx + r * a.cos(), cz - r * a.sin());
        s += &format!("v {x} 0 {z}\nv {x} {h} {z}\n");
        s += &format!(
            "vn {} 0 {}\nvn {} 0 {}\n",
            a.cos(),
            -a.sin(),
            a.cos(),
            -a.sin()
        );
    }
    for i in 0..segments {
        let j = (i + 1) % segments;
        let (a0, a1, b0, b1) = (2 * i + 1, 2 * i + 2, 2 * j + 1, 2 * j + 2);
        if i % 2 == 0 {
            s += &format!("f {a0}//{a0} {b0}//{b0} {b1}//{b1} {a1}//{a1}\n");
        } else {
            s += &format!("f {a1}//{a1} {b1}//{b1} {b0}//{b0} {a0}//{a0}\n");
        }
    }
    s
}

const FLOOR: &str = r#"
[[object]]
mesh = "builtin:plane"
scale = 6.0
"#;

/// The scene at `w × h`, one subsample (the pixel centre), `P` interpolated
/// perspective-correct: the point the pixel centre's ray meets, where the shadow polygons are
/// decided (screen-linear `P`, PROOF's default, lies off the surface on large triangles).
fn small(mut s: Scene, w: u32, h: u32) -> Scene {
    (s.image.width, s.image.height, s.image.samples) = (w, h, 1);
    s.shading.interpolation = proof_scene::Interpolation::Perspective;
    s
}

#[test]
fn the_demo_agrees_with_the_ray_cast() {
    // `PROOF_VISIBILITY_SIZE=N`: at N × N (the docs' crops: 1024, the demo's own size).
    let n = std::env::var("PROOF_VISIBILITY_SIZE").map_or(192, |z| z.parse().unwrap());
    let demo = small(Scene::demo().unwrap(), n, n);
    assert_agrees("demo", &demo);
}

#[test]
fn an_open_box_and_an_inconsistently_wound_open_tube_shade_right() {
    let lit = r#"
[camera]
eye = [0.0, 6.0, 9.0]
target = [0.0, 0.5, 0.0]
[[light]]
type = "ambient"
intensity = [0.1, 0.1, 0.1]
[[light]]
type = "directional"
direction = [0.8, 1.0, 0.3]
intensity = [0.6, 0.5, 0.4]
[[light]]
type = "positional"
position = [-3.0, 4.0, 2.0]
intensity = [0.3, 0.4, 0.6]
"#;
    let mut s = small(scene(&format!("{lit}{FLOOR}")), 160, 120);
    s.objects
        .push(object("open box", &open_box(-2.5, -0.5, -1.0, 1.0, 1.5)));
    s.objects
        .push(object("open tube", &open_tube(1.8, 0.0, 0.9, 1.6, 32)));
    assert_agrees("open", &s);
}

#[test]
fn the_eye_inside_shadows_sees_them_the_right_way_round() {
    // A roof over the camera and the scene: the eye is inside its shadow, and inside the
    // volumes of a pillar for a light from behind.
    let toml = r#"
[camera]
eye = [0.0, 1.5, 5.0]
target = [0.0, 0.5, 0.0]
[[light]]
type = "ambient"
intensity = [0.15, 0.15, 0.15]
[[light]]
type = "directional"
direction = [0.3, 1.0, 0.1]
intensity = [0.6, 0.6, 0.5]
[[light]]
type = "positional"
position = [0.5, 2.0, 9.0]
intensity = [0.4, 0.3, 0.5]
[[object]]
mesh = "builtin:sphere"
translate = [0.0, 0.6, 0.0]
scale = 0.6
[[object]]
mesh = "builtin:cube"
translate = [0.3, 1.0, 7.0]
scale = [0.4, 1.0, 0.4]
"#;
    let mut s = small(scene(&format!("{toml}{FLOOR}")), 160, 120);
    // The roof: an open square at y = 3, facing down.
    s.objects.push(object(
        "roof",
        "v -3 3 -4\nv 3 3 -4\nv 3 3 7\nv -3 3 7\nf 1 2 3 4\n",
    ));
    let stage = ObjectStage::new(&s, true).unwrap();
    let eye = stage.casting.as_ref().unwrap().eye_total.clone();
    assert!(
        eye.iter().all(|&k| k > 0),
        "the eye is in no shadow: {eye:?}"
    );
    assert_agrees("eye-inside", &s);
}

#[test]
fn many_overlapping_volumes_count_right() {
    let mut toml = String::from(
        r#"
[camera]
eye = [0.5, 7.0, 8.0]
target = [0.0, 0.5, 0.0]
[[light]]
type = "ambient"
intensity = [0.05, 0.05, 0.05]
"#,
    );
    for (i, d) in [
        [0.5, 1.0, 0.2],
        [-0.6, 1.0, 0.4],
        [0.1, 1.0, -0.7],
        [0.0, 1.0, 0.05],
    ]
    .iter()
    .enumerate()
    {
        toml += &format!(
            "[[light]]\ntype = \"directional\"\ndirection = {d:?}\nintensity = [0.2, 0.2, 0.2]\n\
             # {i}\n"
        );
    }
    toml += "[[light]]\ntype = \"positional\"\nposition = [0.0, 5.0, 0.0]\nintensity = [0.3, 0.2, 0.2]\n";
    for gx in -1..=1 {
        for gz in -1..=1 {
            let (mesh, sc) = if (gx + gz) % 2 == 0 {
                ("sphere", 0.5)
            } else {
                ("cube", 0.4)
            };
            toml += &format!(
                "[[object]]\nmesh = \"builtin:{mesh}\"\ntranslate = [{}, {}, {}]\nscale = {sc}\n",
                1.6 * gx as f64,
                0.6 + 0.5 * ((gx + 1) as f64),
                1.6 * gz as f64
            );
        }
    }
    let s = small(scene(&format!("{toml}{FLOOR}")), 160, 120);
    assert_agrees("overlapping", &s);
}

#[test]
fn the_bvh_finds_what_a_loop_finds() {
    let mut seed = 0x0b_u64;
    let mut r = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0
    };
    let tris: Vec<[V3; 3]> = (0..300)
        .map(|_| {
            let c = [r(), r(), r()];
            [0, 1, 2].map(|_| [c[0] + 0.2 * r(), c[1] + 0.2 * r(), c[2] + 0.2 * r()])
        })
        .collect();
    let bvh = Bvh::new(tris.clone());
    for _ in 0..2000 {
        let (o, d) = ([r(), r(), r()], [r(), r(), r()]);
        let brute = tris
            .iter()
            .any(|t| hit(o, d, t).is_some_and(|t| t > 1e-9 && t < 1.0));
        assert_eq!(bvh.occluded(o, d, 1e-9, 1.0), brute);
    }
}
