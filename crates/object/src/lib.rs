//! The object stage (paper, section 2: "the object processor pipeline ... a distributed
//! z-buffer system"): transform, clip, rasterize with subpixel coverage, resolve depth per
//! subsample, and hand the shading stage, per pixel, the front-to-back list of the objects
//! visible in at least one subsample (each with its coverage mask) and of the shadow polygons
//! (section 3.3) in front of them. See docs/object.md.
//!
//! The stage works on bands of scanlines that are independent of each other, so that a
//! caller can run them in parallel and still produce exactly the stream a sequential run
//! would.

pub mod raster;
pub mod shadow;
pub mod stream;

use proof_scene::math::{self, V3};
use proof_scene::{Interpolation, Material, Scene};
use proof_stream::WorldLight;
use raster::ScreenTri;
pub use raster::{Band, Fragment, ShadowFragment, SurfaceFragment};

/// The most rows a band has (`ObjectStage::band_rows`).
pub const MAX_BAND_ROWS: u32 = 16;

/// Rows per band, the unit of work of one thread, at `width` pixels of `samples` subsamples:
/// 16 where a band's z-buffer stays within 4,096 subsamples a row (each shadow polygon's
/// set-up is made once a band it touches: 16 rows make the explorer's 512 × 512 × 4 frame a
/// few per cent cheaper than 8), 8 where it is wider (the dragon's 1280 × 1024 × 4 frame: its
/// z-buffer no longer in the cache). The lists are the same either way.
pub fn band_rows(width: u32, samples: u32) -> u32 {
    if width as u64 * samples as u64 <= 4096 {
        MAX_BAND_ROWS
    } else {
        MAX_BAND_ROWS / 2
    }
}

/// A triangle of the scene in world space, as the shading stage's inputs need it.
#[derive(Debug, Clone, Copy)]
pub struct SourceTri {
    pub p: [V3; 3],
    /// Unit vertex normals.
    pub n: [V3; 3],
    pub material: Material,
    pub object: u32,
}

/// The object stage of one frame, prepared: every surface and shadow triangle transformed,
/// clipped and set up for rasterization, and binned by band.
pub struct ObjectStage {
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    /// Rows per band (`band_rows`).
    pub band_rows: u32,
    /// Subsample offsets in 1/256 pixel.
    pub pattern: Vec<(i64, i64)>,
    pub interpolation: Interpolation,
    pub sources: Vec<SourceTri>,
    /// Lights that take a processor pair, in scene order: slot `i + 1` is `lights[i]`.
    pub lights: Vec<WorldLight>,
    /// The sum of the scene's ambient lights (slot 0), if it has any.
    pub ambient: Option<[f64; 3]>,
    pub(crate) surfaces: Tris,
    pub(crate) shadows: Tris,
    pub(crate) surface_bins: Vec<Vec<u32>>,
    pub(crate) shadow_bins: Vec<Vec<u32>>,
    /// Shadow triangles before clipping (for statistics).
    pub shadow_triangles: usize,
    /// What the lists need of the casting triangles (with shadows on).
    pub casting: Option<Casting>,
}

/// Per source triangle and light, what decides which shadow volumes count for a surface of
/// that triangle (shadow.rs; docs/interpretations.md, "Shadow volumes of any mesh"), and the
/// volumes that contain the eye.
#[derive(Debug, Clone)]
pub struct Casting {
    /// Whether the eye sees the triangle's front (the side of its vertex normals).
    pub front_seen: Vec<bool>,
    /// Its component's group (`shadow::EVERYONE`: a degenerate triangle or a mesh that
    /// casts no shadow).
    pub group: Vec<u32>,
    /// `words` words per triangle: bit `l` where it is in light `l`'s deep set.
    pub back: Vec<u64>,
    pub words: usize,
    /// Per light (slot − 1): the volumes that contain the eye, all sets.
    pub eye_total: Vec<i32>,
    /// Per group and light (`group · lights + l`): the group's band- and front-set volumes
    /// that contain the eye.
    pub eye_group: Vec<i32>,
    pub lights: usize,
    /// Whether the eye is inside any volume.
    pub any_eye: bool,
}

impl Casting {
    /// Whether a surface of source triangle `tri` may be spared its own volumes at all: the
    /// eye sees its front and it belongs to a casting mesh.
    #[inline]
    pub fn spares(&self, tri: usize) -> bool {
        self.front_seen[tri] && self.group[tri] != shadow::EVERYONE
    }

    /// The count a surface of source triangle `tri` must see for light `l` (slot − 1), from
    /// the walls in front of it: `walls` of every set, `own` of the triangle's own group.
    /// `faces`: whether its interpolated normal faces the light (the smooth surface is lit
    /// there); only then is it spared its own volumes (the terminator technique). It is asked
    /// only where that would spare it something (most surfaces, for most lights, have no own
    /// volume in front of them: the dot product is not made).
    #[inline]
    pub fn count(
        &self,
        tri: usize,
        l: usize,
        walls: i32,
        own: i32,
        faces: impl FnOnce() -> bool,
    ) -> i32 {
        let mut d = self.eye_total[l] + walls;
        // (Only a surface that may be spared anything: `spares`.)
        if self.spares(tri) {
            // Its own component's band and front sets (its own triangle's volume among them
            // where that is in the band set), and its own deep triangle's volume, which the
            // eye ray enters before it.
            let g = self.group[tri] as usize;
            let own_sets = self.eye_group[g * self.lights + l] + own;
            let deep = ((self.back[tri * self.words + l / 64] >> (l % 64)) & 1) as i32;
            let spared = own_sets + deep;
            if spared != 0 && faces() {
                d -= spared;
            }
        }
        // (A count below 0 is rounding at a silhouette: the walls of a volume the surface
        // lies in missed the pixel centre.)
        d.max(0)
    }
}

impl ObjectStage {
    /// Whether the interpolated normal `n` at `p` (`interpolated`) faces light `l` (slot − 1):
    /// `N·L > 0`, `L` towards the light from `P` (never the ambient light).
    #[inline]
    pub fn faces_light(&self, (n, p): &(V3, V3), l: usize) -> bool {
        let towards = match self.lights[l] {
            WorldLight::Directional { direction, .. } => direction,
            WorldLight::Positional { position, .. } => math::sub(position, *p),
            WorldLight::Ambient { .. } => return false,
        };
        math::dot(*n, towards) > 0.0
    }
}

impl ObjectStage {
    /// Prepare the stage for `scene` (with `shadows` off, no shadow polygon is made).
    ///
    /// Refused only past [`MAX_SCREEN_TRIANGLES`] screen triangles (surfaces or shadow
    /// polygons), far more than memory holds.
    pub fn new(scene: &Scene, shadows: bool) -> Result<ObjectStage, TooManyTriangles> {
        Self::build(scene, shadows, true, None)
    }

    /// `new`, the shadow polygons made from `world` where given (`ShadowWorld::new` of a
    /// scene that differs from `scene` in its camera alone, as the explorer's frames do): the
    /// same stage. A `world` whose casting meshes' triangle counts or lights' number differ
    /// from the scene's is not taken (it is made anew); the rest the caller vouches for.
    pub fn with_world(
        scene: &Scene,
        shadows: bool,
        world: Option<&ShadowWorld>,
    ) -> Result<ObjectStage, TooManyTriangles> {
        Self::build(scene, shadows, true, world)
    }

    /// `new` with each wall's shadow polygons scanned over the whole wall, not only within
    /// its reach (`raster::wall_reach`): the same lists, for the tests to show it.
    #[doc(hidden)]
    pub fn without_wall_reach(
        scene: &Scene,
        shadows: bool,
    ) -> Result<ObjectStage, TooManyTriangles> {
        Self::build(scene, shadows, false, None)
    }

    /// The (shadow polygon, band) pairs the bands scan (for the tests).
    #[doc(hidden)]
    pub fn shadow_pairs(&self) -> usize {
        self.shadow_bins.iter().map(|b| b.len()).sum()
    }

    fn build(
        scene: &Scene,
        shadows: bool,
        reach: bool,
        world: Option<&ShadowWorld>,
    ) -> Result<ObjectStage, TooManyTriangles> {
        let img = &scene.image;
        let cam = &scene.camera;
        // Clip-space transform: gluPerspective · gluLookAt.
        let view = math::look_at(cam.eye, cam.target, cam.up).unwrap_or_else(math::identity);
        let proj = math::perspective(
            cam.fov_y,
            img.width as f64 / img.height as f64,
            cam.near,
            cam.far,
        );
        let clip = math::mul(&proj, &view);
        let rows_a_band = band_rows(img.width, img.samples);
        let mut stage = ObjectStage {
            width: img.width,
            height: img.height,
            samples: img.samples,
            pattern: proof_scene::samples::pattern(img.samples),
            interpolation: scene.shading.interpolation,
            sources: Vec::new(),
            lights: Vec::new(),
            ambient: None,
            surfaces: Tris::default(),
            shadows: Tris::default(),
            band_rows: rows_a_band,
            surface_bins: vec![Vec::new(); img.height.div_ceil(rows_a_band) as usize],
            shadow_bins: vec![Vec::new(); img.height.div_ceil(rows_a_band) as usize],
            shadow_triangles: 0,
            casting: None,
        };
        // Lights: ambient ones summed into slot 0, the others one pair each.
        for l in &scene.lights {
            if let WorldLight::Ambient { intensity } = *l {
                let a = stage.ambient.get_or_insert([0.0; 3]);
                for c in 0..3 {
                    a[c] = (a[c] + intensity[c]).min(1.0);
                }
            }
        }
        stage.lights = paired_lights(scene).copied().collect();
        // Surfaces: every triangle of every object, set up in parallel chunks and binned in
        // order (the same screen triangles, in the same order, as one thread's). The set-up
        // reads the meshes, not `sources`, so that the two are built side by side.
        let (w, h) = (img.width, img.height);
        let bands = stage.surface_bins.len();
        let mut jobs = vec![Job::Sources];
        let mut first = 0u32;
        for (oi, o) in scene.objects.iter().enumerate() {
            let n = o.mesh.triangles.len();
            for a in (0..n).step_by(SETUP_CHUNK) {
                let b = (a + SETUP_CHUNK).min(n);
                jobs.push(Job::Setup(oi, a..b, first));
                first += (b - a) as u32;
            }
        }
        let done = par_map(&jobs, |job| match job {
            Job::Sources => Done::Sources(sources(scene)),
            Job::Setup(oi, range, first) => {
                let m = &scene.objects[*oi].mesh;
                let mut out = Chunk::with_capacity(range.len());
                for (i, t) in m.triangles[range.clone()].iter().enumerate() {
                    let q = &m.positions;
                    let p = [
                        &q[t.p[0] as usize],
                        &q[t.p[1] as usize],
                        &q[t.p[2] as usize],
                    ];
                    let from = out.tris.len();
                    raster::setup_refs(&clip, p, w, h, first + i as u32, None, &mut out.tris);
                    out.bin_from(from, bands, rows_a_band);
                }
                Done::Setup(out)
            }
        });
        reserve_bins(
            &mut stage.surface_bins,
            done.iter().filter_map(|d| match d {
                Done::Setup(out) => Some(&out.bands[..]),
                Done::Sources(_) => None,
            }),
        );
        for d in done {
            match d {
                Done::Sources(s) => stage.sources = s,
                Done::Setup(out) => {
                    stage
                        .surfaces
                        .push(out, &mut stage.surface_bins, "surfaces")?
                }
            }
        }
        // Shadow polygons: per light and casting object, the walls of its triangles' volumes
        // (shadow.rs); the pairs in parallel, binned in order. The walls reach past every
        // surface and past the eye, so that no far cap lies in front of either.
        if shadows {
            let cam = &scene.camera;
            let (lo, hi) = scene_bounds(scene, false);
            let centre = math::scale(math::add(lo, hi), 0.5);
            let diameter = scene_diameter(scene);
            let length = 2.0 * (diameter + math::length(math::sub(cam.eye, centre)));
            let reach = reach.then(|| raster::ReachBox::new(lo, hi, cam.eye, cam.fov_y, h));
            // 1–2. The casting meshes, and per light and mesh its sets and boundary edges.
            let made;
            let world = match world.filter(|w| w.fits(scene)) {
                Some(w) => w,
                None => {
                    made = ShadowWorld::new(scene);
                    &made
                }
            };
            let (casting, casters, groups) = (&world.casting, &world.casters, world.groups);
            // 3. Per light and casting mesh: the walls (the boundary extruded past every
            //    surface and the eye), the volumes that contain the eye, and which triangles
            //    are in the back set.
            let nl = stage.lights.len();
            let walls = par_map(&world.made, |(li, ci, sets, boundary)| {
                let (li, light, c) = (*li, &stage.lights[*li], &casters[*ci]);
                let walls = c.extrude(boundary, light, length);
                let mut out = Chunk::with_capacity(walls.len());
                for wall in &walls {
                    // Only the screen triangles within the wall's reach, cut to it.
                    let [cols, rows] = match &reach {
                        Some(b) => match raster::wall_reach(&clip, wall.tri, b, w, h) {
                            Some(r) => r,
                            None => continue,
                        },
                        None => [(i32::MIN, i32::MAX); 2],
                    };
                    let slot = Some(raster::Slot {
                        light: li as u16 + 1,
                        opens: true,
                        shared: wall.shared,
                    });
                    let from = out.tris.len();
                    raster::setup_into(&clip, wall.tri, w, h, wall.group, slot, &mut out.tris);
                    let mut kept = from;
                    for i in from..out.tris.len() {
                        let mut t = out.tris[i];
                        t.rows = (t.rows.0.max(rows.0), t.rows.1.min(rows.1));
                        t.cols = cols;
                        if t.rows.0 <= t.rows.1 {
                            out.tris[kept] = t;
                            kept += 1;
                        }
                    }
                    out.tris.truncate(kept);
                    out.bin_from(from, bands, rows_a_band);
                }
                let eye = c.containing_of(sets, light, cam.eye);
                let back: Vec<bool> = sets.iter().map(|&s| s == shadow::Set::Deep).collect();
                let triangles = walls.iter().map(|w| w.triangles()).sum::<usize>();
                (triangles, out, eye, back)
            });
            // 4. Per source triangle: the side the eye sees, its group, its back set lights.
            let words = nl.div_ceil(64).max(1);
            let total = stage.sources.len();
            let mut cast = Casting {
                front_seen: vec![false; total],
                group: vec![shadow::EVERYONE; total],
                back: vec![0; total * words],
                words,
                eye_total: vec![0; nl],
                eye_group: vec![0; groups as usize * nl],
                lights: nl,
                any_eye: false,
            };
            let mut first = vec![0usize; scene.objects.len() + 1];
            for (oi, o) in scene.objects.iter().enumerate() {
                first[oi + 1] = first[oi] + o.mesh.triangles.len();
            }
            for (ci, c) in casters.iter().enumerate() {
                let base = first[casting[ci]];
                for (i, (t, g)) in c.tris.iter().zip(&c.normals).enumerate() {
                    let p0 = c.positions[t[0] as usize];
                    cast.front_seen[base + i] = math::dot(*g, math::sub(cam.eye, p0)) > 0.0;
                    cast.group[base + i] = c.group[i];
                }
            }
            reserve_bins(&mut stage.shadow_bins, walls.iter().map(|w| &w.1.bands[..]));
            for (&(li, ci, ..), (count, sts, (back, front), faces)) in world.made.iter().zip(walls)
            {
                stage.shadow_triangles += count;
                stage
                    .shadows
                    .push(sts, &mut stage.shadow_bins, "shadow polygons")?;
                cast.eye_total[li] += back + front.iter().map(|f| f.1).sum::<i32>();
                for (g, k) in front {
                    cast.eye_group[g as usize * nl + li] += k;
                }
                let base = first[casting[ci]];
                for (i, _) in faces.iter().enumerate().filter(|f| *f.1) {
                    cast.back[(base + i) * words + li / 64] |= 1 << (li % 64);
                }
            }
            cast.any_eye = cast.eye_total.iter().any(|&k| k != 0);
            stage.casting = Some(cast);
        }
        Ok(stage)
    }

    pub fn bands(&self) -> u32 {
        self.height.div_ceil(self.band_rows)
    }

    /// The world-space `N` (interpolated, not normalized), `P` and material of a fragment.
    pub fn surface(&self, f: &SurfaceFragment) -> (V3, V3, Material) {
        let (n, p) = self.interpolated(f);
        (n, p, self.sources[f.tri as usize].material)
    }

    /// The world-space `N` (interpolated, not normalized) and `P` of a fragment.
    #[inline]
    pub fn interpolated(&self, f: &SurfaceFragment) -> (V3, V3) {
        let s = &self.sources[f.tri as usize];
        let w = f.weights;
        let lerp = |v: [V3; 3]| -> V3 {
            [0, 1, 2].map(|k| w[0] * v[0][k] + w[1] * v[1][k] + w[2] * v[2][k])
        };
        (lerp(s.n), lerp(s.p))
    }

    /// Number of surface triangles after clipping.
    pub fn surface_triangles(&self) -> usize {
        self.surfaces.len()
    }
}

/// What the shadow polygons need of a scene that no camera changes (`ObjectStage::with_world`):
/// the casting meshes prepared (`shadow::Casters`), their open components numbered across the
/// scene, and per light and casting mesh its triangles' sets and its volumes' boundary edges.
/// A frame that differs from another in its camera alone (the explorer's, as the view turns)
/// takes the other's instead of making it again.
pub struct ShadowWorld {
    /// The objects that cast shadows, and their meshes prepared.
    casting: Vec<usize>,
    casters: Vec<shadow::Casters>,
    groups: u32,
    /// Per (light, casting mesh) pair, light-major: the light (slot − 1), the mesh (in
    /// `casting`), its triangles' sets and its volumes' boundary edges.
    made: Vec<(usize, usize, Vec<shadow::Set>, Vec<shadow::Boundary>)>,
    /// Per casting mesh its triangles, and the lights that take a pair: what `fits` checks.
    triangles: Vec<usize>,
    lights: usize,
}

impl ShadowWorld {
    /// The world of `scene`'s casting meshes and lights (its camera plays no part).
    pub fn new(scene: &Scene) -> ShadowWorld {
        let lights: Vec<WorldLight> = paired_lights(scene).copied().collect();
        // 1. The casting meshes, their open components numbered across the scene.
        let casting: Vec<usize> = casting_objects(scene).collect();
        let mut casters = par_map(&casting, |&o| {
            shadow::Casters::new(&scene.objects[o].mesh, 0)
        });
        let mut groups = 0u32;
        for c in &mut casters {
            for g in c.group.iter_mut().filter(|g| **g != shadow::EVERYONE) {
                *g += groups;
            }
            c.first = groups;
            groups += c.components;
        }
        // 2. Per light and casting mesh: which set each triangle is in, and the edges that
        //    bound the sets' volumes.
        let pairs: Vec<(usize, usize)> = (0..lights.len())
            .flat_map(|li| (0..casters.len()).map(move |ci| (li, ci)))
            .collect();
        let made = par_map(&pairs, |&(li, ci)| {
            let sets = casters[ci].sets(&lights[li]);
            let boundary = casters[ci].boundary(&sets);
            (li, ci, sets, boundary)
        });
        let triangles = casting
            .iter()
            .map(|&o| scene.objects[o].mesh.triangles.len())
            .collect();
        ShadowWorld {
            casting,
            casters,
            groups,
            made,
            triangles,
            lights: lights.len(),
        }
    }

    /// Whether `scene` has the casting meshes (by their triangles' counts) and the lights
    /// (by their number) the world was made of: a check against a world of another scene,
    /// not a proof that it is this one's (which the caller vouches for).
    fn fits(&self, scene: &Scene) -> bool {
        paired_lights(scene).count() == self.lights
            && casting_objects(scene)
                .map(|o| scene.objects[o].mesh.triangles.len())
                .eq(self.triangles.iter().copied())
    }
}

/// The lights of `scene` that take a processor pair (every one but the ambient ones, which
/// slot 0 sums), in scene order: slot `i + 1` is the `i`-th.
fn paired_lights(scene: &Scene) -> impl Iterator<Item = &WorldLight> {
    scene
        .lights
        .iter()
        .filter(|l| !matches!(l, WorldLight::Ambient { .. }))
}

/// The objects of `scene` that cast shadows, by index.
fn casting_objects(scene: &Scene) -> impl Iterator<Item = usize> + '_ {
    (0..scene.objects.len()).filter(|&o| scene.objects[o].casts_shadows)
}

/// Source triangles per job of the parallel set-up.
const SETUP_CHUNK: usize = 4096;

/// A job of the parallel set-up: the source triangles, or the screen triangles of
/// `triangles[range]` of an object, the first of which is source triangle `first`.
enum Job {
    Sources,
    Setup(usize, std::ops::Range<usize>, u32),
}

enum Done {
    Sources(Vec<SourceTri>),
    Setup(Chunk),
}

/// The screen triangles of a set-up job, each with the bands it touches (`first..=last`,
/// none where `first > last`), found while the triangle is at hand.
struct Chunk {
    tris: Vec<ScreenTri>,
    bands: Vec<(u32, u32)>,
}

impl Chunk {
    fn with_capacity(n: usize) -> Chunk {
        Chunk {
            tris: Vec::with_capacity(n),
            bands: Vec::with_capacity(n),
        }
    }

    /// The bands of the triangles from `from` on, of `bins` bands of `rows` rows.
    fn bin_from(&mut self, from: usize, bins: usize, rows: u32) {
        for t in &self.tris[from..] {
            let first = (t.rows.0 / rows as i32).max(0);
            let last = (t.rows.1 / rows as i32).min(bins as i32 - 1);
            self.bands.push(if last < first {
                (1, 0)
            } else {
                (first as u32, last as u32)
            });
        }
    }
}

/// Every triangle of every object, as `sources` holds them.
fn sources(scene: &Scene) -> Vec<SourceTri> {
    let total: usize = scene.objects.iter().map(|o| o.mesh.triangles.len()).sum();
    let mut out = Vec::with_capacity(total);
    for (oi, o) in scene.objects.iter().enumerate() {
        let m = &o.mesh;
        let (p, n) = (&m.positions[..], &m.normals[..]);
        out.extend(m.triangles.iter().map(|t| {
            // (Arrays written element by element: an array `map` here goes through a copy
            // on the stack that stalls on store forwarding.)
            let material = m.material(m.material_index(t));
            SourceTri {
                p: [p[t.p[0] as usize], p[t.p[1] as usize], p[t.p[2] as usize]],
                n: [n[t.n[0] as usize], n[t.n[1] as usize], n[t.n[2] as usize]],
                material,
                object: oi as u32,
            }
        }));
    }
    out
}

/// Bits of a screen triangle's index within its chunk in its id.
const CHUNK_BITS: u32 = 16;

/// The most chunks of screen triangles (u32::MAX is no id).
const MAX_CHUNKS: u32 = (1 << (32 - CHUNK_BITS)) - 1;

/// A chunk of screen triangles that is not appended to a chunk of at least as many: it is
/// kept as made (`Tris::push`).
const MIN_CHUNK: usize = 2048;

/// The fewest screen triangles (of one kind: surfaces, or shadow polygons) the ids always
/// hold. A chunk is begun after one of fewer than `MIN_CHUNK` triangles only where the new
/// one does not fit in it, so has more than `2^CHUNK_BITS - MIN_CHUNK`: counted in pairs, every
/// chunk but the last holds `MIN_CHUNK` on average. (About 134 million: 31 GB of screen
/// triangles, more than the memory of the machines it runs on.)
pub const MAX_SCREEN_TRIANGLES: u64 = (MAX_CHUNKS as u64 - 1) * MIN_CHUNK as u64;

/// More screen triangles than the object stage's 32-bit ids hold.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("more screen triangles ({kind}) than the object stage holds: {count} set up, the limit is at least {MAX_SCREEN_TRIANGLES} (fewer objects, lights or triangles)")]
pub struct TooManyTriangles {
    pub kind: &'static str,
    pub count: u64,
}

/// Screen triangles in the chunks their parallel set-up made them in (kept, not copied into
/// one vector): a triangle's id is `chunk << CHUNK_BITS | index`, so that ids ascend in
/// set-up order, the order of the bins and of a sequential set-up's indices.
#[derive(Default)]
pub(crate) struct Tris {
    chunks: Vec<Vec<ScreenTri>>,
    len: usize,
}

impl Tris {
    #[inline]
    pub(crate) fn get(&self, id: u32) -> &ScreenTri {
        &self.chunks[(id >> CHUNK_BITS) as usize][(id & ((1 << CHUNK_BITS) - 1)) as usize]
    }

    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Append `chunk`'s triangles (in order), each id in its bands' bins: into the last
    /// chunk while it has room (many small objects, or lights × objects shadow volumes, would
    /// otherwise use up the chunk ids), else as chunks of their own.
    fn push(
        &mut self,
        chunk: Chunk,
        bins: &mut [Vec<u32>],
        kind: &'static str,
    ) -> Result<(), TooManyTriangles> {
        const MAX: usize = 1 << CHUNK_BITS;
        if chunk.tris.len() > MAX {
            for (tris, bands) in chunk.tris.chunks(MAX).zip(chunk.bands.chunks(MAX)) {
                let (tris, bands) = (tris.to_vec(), bands.to_vec());
                self.push(Chunk { tris, bands }, bins, kind)?;
            }
            return Ok(());
        }
        let n = chunk.tris.len();
        // Appended to the last chunk where it fits and one of the two is small; else kept as
        // a chunk of its own, moved, not copied (a whole set-up job's triangles, 230 bytes
        // each: the copy took a few milliseconds of a frame).
        let append = self
            .chunks
            .last()
            .is_some_and(|last| last.len() + n <= MAX && (n < MIN_CHUNK || last.len() < MIN_CHUNK));
        if !append && self.chunks.len() as u64 >= MAX_CHUNKS as u64 {
            return Err(TooManyTriangles {
                kind,
                count: (self.len + n) as u64,
            });
        }
        let c = (self.chunks.len() - append as usize) as u32;
        let base = if append {
            self.chunks[c as usize].len() as u32
        } else {
            0
        };
        for (i, &(first, end)) in chunk.bands.iter().enumerate() {
            for b in &mut bins[first as usize..=end as usize] {
                b.push(c << CHUNK_BITS | (base + i as u32));
            }
        }
        self.len += n;
        if append {
            self.chunks[c as usize].extend(chunk.tris);
        } else {
            self.chunks.push(chunk.tris);
        }
        Ok(())
    }
}

/// Room in each of `bins` for the triangles of `chunks` (their bands, `Chunk::bands`) that
/// `Tris::push` will bin there: made at once, not grown through a dozen sizes each frame.
fn reserve_bins<'a>(bins: &mut [Vec<u32>], chunks: impl Iterator<Item = &'a [(u32, u32)]>) {
    // (Per band the triangles from it on, less those past it: a running sum.)
    let mut starts = vec![0i64; bins.len() + 1];
    for &(first, last) in chunks.flatten().filter(|b| b.0 <= b.1) {
        starts[first as usize] += 1;
        starts[last as usize + 1] -= 1;
    }
    let mut n = 0;
    for (bin, d) in bins.iter_mut().zip(starts) {
        n += d;
        bin.reserve(n as usize);
    }
}

/// `items.iter().map(f).collect()`, the items shared among the threads of rayon's pool one at
/// a time (their sizes vary: a light's walls, a chunk of triangles), the results in order. The
/// pool is the one the bands run on, so the set-up does not compete with idle workers of
/// another set of threads.
fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use rayon::prelude::*;
    items.par_iter().with_max_len(1).map(&f).collect()
}

/// The diagonal of the bounds of every object.
pub fn scene_diameter(scene: &Scene) -> f64 {
    let (lo, hi) = scene_bounds(scene, false);
    math::length(math::sub(hi, lo)).max(1e-6)
}

/// Bounds of every object's positions, and with `lights` of the positional lights too.
pub fn scene_bounds(scene: &Scene, lights: bool) -> (V3, V3) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut add = |p: V3| {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    };
    for o in &scene.objects {
        o.mesh.positions.iter().for_each(|&p| add(p));
    }
    if lights {
        for l in &scene.lights {
            if let WorldLight::Positional { position, .. } = l {
                add(*position);
            }
        }
    }
    if lo[0] > hi[0] {
        return ([0.0; 3], [0.0; 3]);
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(src: u32, band: i32) -> ScreenTri {
        ScreenTri {
            v: [[0, 0], [256, 0], [0, 256]],
            area2: 65536,
            z: [0.5; 3],
            inv_w: [1.0; 3],
            bary: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            src,
            shadow: None,
            rows: (band * 8, band * 8),
            cols: (0, 0),
            zplane: [0.0, 0.0, 0.5],
        }
    }

    /// Chunks of every size pushed in turn (small ones, set-up jobs, more than a chunk holds):
    /// each id names the triangle pushed at its place, the bins list them in order, and every
    /// chunk but the last holds `MIN_CHUNK` on average (what `MAX_SCREEN_TRIANGLES` counts on).
    #[test]
    fn pushed_chunks_keep_order_ids_and_fill() {
        let mut sizes = vec![
            3, 4096, 4096, 17, 2047, 2048, 1, 65536, 5, 70000, 4000, 60000, 65000, 9, 2048, 0, 12,
        ];
        sizes.extend([1; 200]); // (per light and object: many small shadow volumes)
        let bands = 4;
        let (mut tris, mut bins) = (Tris::default(), vec![Vec::new(); bands]);
        let mut next = 0u32;
        for (k, &n) in sizes.iter().enumerate() {
            let mut chunk = Chunk::with_capacity(n);
            for _ in 0..n {
                chunk.tris.push(tri(next, (next % bands as u32) as i32));
                next += 1;
            }
            chunk.bin_from(0, bands, 8);
            tris.push(chunk, &mut bins, "test")
                .unwrap_or_else(|e| panic!("chunk {k}: {e}"));
        }
        assert_eq!(tris.len(), next as usize);
        let mut seen = 0u32;
        for (b, bin) in bins.iter().enumerate() {
            assert!(
                bin.windows(2).all(|w| w[0] < w[1]),
                "band {b}: ids not ascending"
            );
            for &id in bin {
                let t = tris.get(id);
                assert_eq!(t.src % bands as u32, b as u32, "id {id:#x} in band {b}");
                seen += 1;
            }
        }
        assert_eq!(seen, next, "every triangle in exactly one band's bin");
        // Ids ascend in push order: the bins merged are the pushed order.
        let mut all: Vec<u32> = bins.concat();
        all.sort_unstable();
        let order: Vec<u32> = all.iter().map(|&id| tris.get(id).src).collect();
        assert!(order.iter().enumerate().all(|(i, &s)| s == i as u32));
        let chunks = tris.chunks.len();
        assert!(tris.chunks.iter().all(|c| c.len() <= 1 << CHUNK_BITS));
        assert!(
            tris.len() >= (chunks - 1) * MIN_CHUNK,
            "{} triangles in {chunks} chunks",
            tris.len()
        );
    }
}
