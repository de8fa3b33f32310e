//! Shadow polygons (section 3.3, after Newman and Sproull, reference 7): the walls of the shadow
//! polyhedra of a mesh for one light, for any triangle mesh — closed or open, consistently
//! wound or not (docs/interpretations.md, "Shadow volumes of any mesh").
//!
//! **Per-triangle volumes, summed.** Each casting triangle `T` has its own polyhedron `V_T`:
//! the points whose segment towards the light crosses `T` (Bergeron's general shadow volumes).
//! The number of triangles of a set between a point and the light is `Σ [x ∈ V_T]`, and it is
//! non-zero exactly where the set shades the point, whatever the mesh's topology. The walls of
//! the `V_T` are summed edge by edge: each triangle is wound counter-clockwise as seen from the
//! light, so that two triangles which lie on either side of a shared edge (as the light sees
//! them) traverse it in opposite directions and their walls cancel, while two on the same side
//! (a fold: a silhouette) add up. An edge left with multiplicity `m` becomes `|m|` walls, each
//! oriented outwards of its volumes: seen from its front it *opens* (+1), from behind it
//! *closes* (-1). The shading stage's z-pass count in front of a surface is then the sum.
//!
//! **Sets per mesh component** (`Set`; each component is a group). A triangle's front is the
//! side its vertex normals point to (the side the shading lights), whatever its winding.
//! - *Deep*: its front and all its vertex normals face away from the light. Its walls count
//!   for every surface.
//! - *Band*: its front faces away from the light while a vertex normal faces it (the smooth
//!   surface's terminator band). Its walls are tagged with the component (`Wall::group`).
//! - *Front*: light-facing, made only where the component is open (a segment may enter
//!   through a hole and leave through a front triangle); tagged like the band. For a closed
//!   component they are redundant — a segment from a point outside a closed surface enters it
//!   (through a back triangle) as often as it leaves it (through a front one) — and not made.
//!
//! The walls of all three sets count for every surface; the band and front sets' walls are
//! made a second time, tagged with the component (`Wall::group`), and a surface of the
//! component seen from its front where its interpolated normal faces the light takes those off
//! its count: a smooth surface lit by its interpolated normal is not cut by its own faceted
//! silhouette nor by the coarse mesh's bumps (the terminator; the object stage,
//! `Casting::count`). No other surface sees a tagged wall, so the object stage collects them
//! only in pixels where the component shows. Where a tagged wall has the same edge and
//! multiplicity as a wall of every set (most of a silhouette), one wall is made for both
//! (`Wall::shared`): the object stage scans it once and counts it for both.
//!
//! The walls are finite: they reach `length` beyond the mesh, which the caller chooses past
//! every surface and past the eye. No caps are made: the near caps are the casting triangles
//! themselves, opaque surfaces that hide whatever lies behind them, and the far caps lie
//! beyond every surface and the eye.

use proof_scene::math::{add, cross, dot, normalize, scale, sub, V3};
use proof_scene::Mesh;
use proof_stream::WorldLight;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// The maps of this module are keyed by vertex and group numbers and by coordinates' bits, and
/// none of their results depends on their order: a multiplicative hash (FxHash's) serves, at a
/// fraction of the default SipHash's cost (the walls are found again for every frame).
#[derive(Default)]
struct NumberHasher(u64);

impl Hasher for NumberHasher {
    fn write(&mut self, bytes: &[u8]) {
        for c in bytes.chunks(8) {
            let mut w = [0u8; 8];
            w[..c.len()].copy_from_slice(c);
            self.write_u64(u64::from_le_bytes(w));
        }
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64);
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
    fn finish(&self) -> u64 {
        // (The product's high bits carry the key's; the table indexes by the low ones.)
        self.0.rotate_left(26)
    }
}

type Map<K, V> = HashMap<K, V, BuildHasherDefault<NumberHasher>>;

/// No group: a wall that counts for every surface.
pub const EVERYONE: u32 = u32::MAX;

/// A wall triangle of a shadow polyhedron: of every set (`EVERYONE`: it counts for every
/// surface), or a copy of a band- or front-set wall tagged with its component
/// (`Casters::group` numbering), which that component's lit surfaces take off their count
/// and no other surface sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    pub tri: [V3; 3],
    pub group: u32,
    /// A tagged wall that is also the wall of every set on its edge (the two made once).
    pub shared: bool,
}

/// An edge that bounds a light's volumes (`Casters::boundary`): welded vertices `lo < hi`,
/// the group whose walls it makes (`EVERYONE`: every set's), its multiplicity (signed: the
/// direction `lo → hi` its triangles traverse it in, counter-clockwise from the light, where
/// positive), and whether it is a tagged edge that is also every set's (`Wall::shared`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundary {
    pub lo: u32,
    pub hi: u32,
    pub group: u32,
    pub multiplicity: i32,
    pub shared: bool,
}

impl Wall {
    /// The wall triangles it stands for: two where it is shared.
    pub fn triangles(&self) -> usize {
        1 + self.shared as usize
    }
}

/// A mesh prepared for casting shadows: vertices welded by position, triangles with their
/// front (the side of their vertex normals), components, and whether each is closed.
#[derive(Debug, Clone)]
pub struct Casters {
    /// Welded vertex indices of each triangle, wound so that its front is counter-clockwise.
    pub tris: Vec<[u32; 3]>,
    /// The front normal (not unit; zero for a degenerate triangle).
    pub normals: Vec<V3>,
    /// Per triangle: its component's group (numbered from `first_group`), or `EVERYONE` for
    /// a degenerate triangle.
    pub group: Vec<u32>,
    /// The unit vertex normals of each triangle, in its (front) winding order.
    pub vertex_normals: Vec<[V3; 3]>,
    /// Per group (from `first`): whether its component is open.
    pub open: Vec<bool>,
    /// The first group's number.
    pub first: u32,
    pub positions: Vec<V3>,
    /// Open components.
    pub open_components: u32,
    /// Components, each a group.
    pub components: u32,
}

/// The set a triangle casts in for a light (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Set {
    /// Casts nothing: edge-on, degenerate, or light-facing in a closed component.
    None,
    /// Faces away from the light and so do all its vertex normals: casts for every surface.
    Deep,
    /// Faces away from the light while a vertex normal faces it (the smooth surface's lit
    /// side: the terminator band): casts for every surface but its own component's lit ones.
    Band,
    /// Faces the light, in an open component: as `Band`.
    Front,
}

impl Casters {
    /// Prepare `mesh`; its open components are numbered from `first_group` on.
    pub fn new(mesh: &Mesh, first_group: u32) -> Casters {
        // 0. Vertices welded by exact position: meshes built from patches (the teapot) repeat
        //    a seam's vertices, and an edge between two triangles must be one edge whatever
        //    indices the file gave its ends (and whichever sign its zero coordinates have).
        let mut canonical: Map<[u64; 3], u32> =
            Map::with_capacity_and_hasher(mesh.positions.len(), Default::default());
        let weld: Vec<u32> = mesh
            .positions
            .iter()
            .enumerate()
            .map(|(i, p)| {
                // (`+ 0.0` makes -0 and +0 one key: the same point.)
                let key = p.map(|x| (x + 0.0).to_bits());
                *canonical.entry(key).or_insert(i as u32)
            })
            .collect();
        // 1. Each triangle wound so that its vertex normals' side is its front.
        let n = mesh.triangles.len();
        let mut tris = Vec::with_capacity(n);
        let mut normals = Vec::with_capacity(n);
        let mut vertex_normals = Vec::with_capacity(n);
        for t in &mesh.triangles {
            let mut p = t.p.map(|i| weld[i as usize]);
            let mut vn = t.n.map(|i| mesh.normals[i as usize]);
            let [a, b, c] = p.map(|i| mesh.positions[i as usize]);
            let mut g = cross(sub(b, a), sub(c, a));
            let shading =
                t.n.iter()
                    .map(|&i| mesh.normals[i as usize])
                    .fold([0.0; 3], add);
            if dot(g, shading) < 0.0 {
                p.swap(1, 2);
                vn.swap(1, 2);
                g = scale(g, -1.0);
            }
            vertex_normals.push(vn);
            let degenerate = p[0] == p[1] || p[1] == p[2] || p[2] == p[0] || dot(g, g) == 0.0;
            tris.push(p);
            normals.push(if degenerate { [0.0; 3] } else { g });
        }
        // 2. Components (triangles joined by a shared vertex), by union-find.
        let mut parent: Vec<u32> = (0..mesh.positions.len() as u32).collect();
        fn find(parent: &mut [u32], mut x: u32) -> u32 {
            while parent[x as usize] != x {
                parent[x as usize] = parent[parent[x as usize] as usize];
                x = parent[x as usize];
            }
            x
        }
        for (t, g) in tris.iter().zip(&normals) {
            if *g == [0.0; 3] {
                continue;
            }
            let r0 = find(&mut parent, t[0]);
            for &v in &t[1..] {
                let r = find(&mut parent, v);
                parent[r as usize] = r0;
            }
        }
        // 3. A component is closed when every directed edge of its triangles is met once, and
        //    its reverse once (a consistently wound, closed, manifold surface).
        // (Made at its size: it would grow through several sizes otherwise.)
        let mut edges: Map<(u32, u32), i32> =
            Map::with_capacity_and_hasher(3 * tris.len(), Default::default());
        for (t, g) in tris.iter().zip(&normals) {
            if *g == [0.0; 3] {
                continue;
            }
            for (u, v) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *edges.entry((u, v)).or_insert(0) += 1;
            }
        }
        let mut root_open: Map<u32, bool> = Map::default();
        for t in tris.iter().zip(&normals).filter(|(_, g)| **g != [0.0; 3]) {
            let r = find(&mut parent, t.0[0]);
            root_open.entry(r).or_insert(false);
        }
        for (&(u, v), &k) in &edges {
            if k != 1 || edges.get(&(v, u)) != Some(&1) {
                let r = find(&mut parent, u);
                root_open.insert(r, true);
            }
        }
        // 4. Components numbered in order of their first triangle.
        let mut numbers: Map<u32, u32> = Map::default();
        let mut group = Vec::with_capacity(n);
        let mut open = Vec::new();
        for (t, g) in tris.iter().zip(&normals) {
            if *g == [0.0; 3] {
                group.push(EVERYONE);
                continue;
            }
            let r = find(&mut parent, t[0]);
            let k = *numbers.entry(r).or_insert_with(|| {
                open.push(root_open[&r]);
                first_group + open.len() as u32 - 1
            });
            group.push(k);
        }
        Casters {
            tris,
            normals,
            group,
            vertex_normals,
            open_components: open.iter().filter(|&&o| o).count() as u32,
            components: open.len() as u32,
            open,
            first: first_group,
            positions: mesh.positions.clone(),
        }
    }

    /// Whether triangle `i` is in the back set for `light`: its front faces away from the
    /// light (strictly; an edge-on triangle casts nothing).
    pub fn faces_away(&self, i: usize, light: &WorldLight) -> Option<bool> {
        let g = self.normals[i];
        if g == [0.0; 3] {
            return None;
        }
        let [a, b, c] = self.tris[i].map(|k| self.positions[k as usize]);
        let centre = scale(add(add(a, b), c), 1.0 / 3.0);
        let d = away(light, centre)?;
        let s = dot(g, d);
        if s == 0.0 {
            None
        } else {
            Some(s > 0.0)
        }
    }

    /// The set triangle `i` casts in for `light`.
    pub fn set(&self, i: usize, light: &WorldLight) -> Set {
        match self.faces_away(i, light) {
            None => Set::None,
            Some(true) => {
                let p = self.tris[i].map(|k| self.positions[k as usize]);
                let lit = (0..3).any(|k| {
                    towards(light, p[k]).is_some_and(|d| dot(self.vertex_normals[i][k], d) > 0.0)
                });
                if lit {
                    Set::Band
                } else {
                    Set::Deep
                }
            }
            Some(false) if self.open[(self.group[i] - self.first) as usize] => Set::Front,
            Some(false) => Set::None,
        }
    }

    /// Every triangle's set for `light` (`set`, once for `walls_of` and `containing_of`).
    pub fn sets(&self, light: &WorldLight) -> Vec<Set> {
        (0..self.tris.len()).map(|i| self.set(i, light)).collect()
    }

    /// The walls of the deep, band and (open components only) front sets for `light`.
    pub fn walls(&self, light: &WorldLight, length: f64) -> Vec<Wall> {
        self.walls_of(&self.sets(light), light, length)
    }

    /// `walls`, the triangles' sets given (`sets`).
    pub fn walls_of(&self, sets: &[Set], light: &WorldLight, length: f64) -> Vec<Wall> {
        if matches!(light, WorldLight::Ambient { .. }) {
            return Vec::new();
        }
        self.extrude(&self.boundary(sets), light, length)
    }

    /// The edges that bound the volumes of the triangles' sets `sets` (what `walls_of` makes
    /// walls of, no camera in it), in a stable order.
    pub fn boundary(&self, sets: &[Set]) -> Vec<Boundary> {
        // 1. Directed edges of each set's triangles, wound counter-clockwise as seen from the
        //    light; opposite pairs cancel, equal ones add (a fold: multiplicity 2).
        // (At most 6 entries a triangle, most shared: made at the size of 3, so that it need
        // not grow through several sizes.)
        let mut edges: Map<(u32, u32, u32), i32> =
            Map::with_capacity_and_hasher(3 * sets.len(), Default::default());
        for (i, set) in sets.iter().enumerate() {
            // Every set's walls count for every surface (`EVERYONE`); the band and front sets'
            // again, tagged with the group, for the group's lit surfaces to take off.
            let (back, tagged) = match set {
                Set::None => continue, // (a closed component's front set: redundant)
                Set::Deep => (true, None),
                Set::Band => (true, Some(self.group[i])),
                Set::Front => (false, Some(self.group[i])),
            };
            let mut t = self.tris[i];
            if back {
                t.swap(1, 2); // its front faces away: counter-clockwise seen from the light
            }
            for (u, v) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                let k = if u < v { 1 } else { -1 };
                *edges.entry((u.min(v), u.max(v), EVERYONE)).or_insert(0) += k;
                if let Some(g) = tagged {
                    *edges.entry((u.min(v), u.max(v), g)).or_insert(0) += k;
                }
            }
        }
        // 2. Each edge left with multiplicity m: |m| outward walls, in a stable order.
        let mut boundary: Vec<((u32, u32, u32), i32)> =
            edges.into_iter().filter(|e| e.1 != 0).collect();
        boundary.sort_unstable();
        // A tagged edge and the same edge of every set, with the same multiplicity, one wall:
        // an edge is of one component, so its tagged entry is just before its `EVERYONE` one.
        let mut merged: Vec<Boundary> = Vec::with_capacity(boundary.len());
        for ((lo, hi, group), m) in boundary {
            match merged.last_mut() {
                Some(e)
                    if group == EVERYONE
                        && !e.shared
                        && (e.lo, e.hi) == (lo, hi)
                        && e.multiplicity == m =>
                {
                    e.shared = true;
                }
                _ => merged.push(Boundary {
                    lo,
                    hi,
                    group,
                    multiplicity: m,
                    shared: false,
                }),
            }
        }
        merged
    }

    /// The walls of the edges `boundary` (`boundary`'s) of `light`'s volumes, `length` long.
    pub fn extrude(&self, boundary: &[Boundary], light: &WorldLight, length: f64) -> Vec<Wall> {
        let mut out = Vec::with_capacity(boundary.len() * 2);
        for &Boundary {
            lo,
            hi,
            group,
            multiplicity: m,
            shared,
        } in boundary
        {
            // The edge a → b as its triangles traverse it (counter-clockwise from the light).
            let (ia, ib) = if m > 0 { (lo, hi) } else { (hi, lo) };
            let (a, b) = (self.positions[ia as usize], self.positions[ib as usize]);
            let (Some(da), Some(db)) = (away(light, a), away(light, b)) else {
                continue;
            };
            let (a2, b2) = (add(a, scale(da, length)), add(b, scale(db, length)));
            for _ in 0..m.unsigned_abs() {
                out.push(Wall {
                    tri: [b, a, a2],
                    group,
                    shared,
                });
                out.push(Wall {
                    tri: [b, a2, b2],
                    group,
                    shared,
                });
            }
        }
        out
    }

    /// The volumes of `light` that contain the point `eye`, by set: `(deep, groups)`, the
    /// band and front sets' per group (`(group, count)`, non-zero counts only): the number of
    /// triangles of each set that the segment from `eye` towards the light crosses.
    pub fn containing(&self, light: &WorldLight, eye: V3) -> (i32, Vec<(u32, i32)>) {
        self.containing_of(&self.sets(light), light, eye)
    }

    /// `containing`, the triangles' sets given (`sets`).
    pub fn containing_of(
        &self,
        sets: &[Set],
        light: &WorldLight,
        eye: V3,
    ) -> (i32, Vec<(u32, i32)>) {
        let (dir, reach) = match *light {
            WorldLight::Ambient { .. } => return (0, Vec::new()),
            WorldLight::Directional { direction, .. } => (direction, f64::INFINITY),
            WorldLight::Positional { position, .. } => (sub(position, eye), 1.0),
        };
        let (mut back_count, mut front) = (0, Vec::<(u32, i32)>::new());
        for (i, set) in sets.iter().enumerate() {
            let group = match set {
                Set::None => continue,
                Set::Deep => EVERYONE,
                Set::Band | Set::Front => self.group[i],
            };
            let p = self.tris[i].map(|k| self.positions[k as usize]);
            if !crosses(eye, dir, reach, p) {
                continue;
            }
            if group == EVERYONE {
                back_count += 1;
            } else if let Some(e) = front.iter_mut().find(|e| e.0 == group) {
                e.1 += 1;
            } else {
                front.push((group, 1));
            }
        }
        (back_count, front)
    }
}

/// Direction towards the light from `p` (not unit; none for ambient light).
fn towards(light: &WorldLight, p: V3) -> Option<V3> {
    match *light {
        WorldLight::Ambient { .. } => None,
        WorldLight::Directional { direction, .. } => Some(direction),
        WorldLight::Positional { position, .. } => Some(sub(position, p)),
    }
}

/// Direction away from the light at `p` (none for ambient light, or at the light itself).
fn away(light: &WorldLight, p: V3) -> Option<V3> {
    match *light {
        WorldLight::Ambient { .. } => None,
        WorldLight::Directional { direction, .. } => normalize(scale(direction, -1.0)),
        WorldLight::Positional { position, .. } => normalize(sub(p, position)),
    }
}

/// Whether the segment `o + t·d`, `0 < t < reach`, crosses the triangle `p` (Möller-Trumbore;
/// either side).
fn crosses(o: V3, d: V3, reach: f64, p: [V3; 3]) -> bool {
    let (e1, e2) = (sub(p[1], p[0]), sub(p[2], p[0]));
    let h = cross(d, e2);
    let det = dot(e1, h);
    if det == 0.0 {
        return false;
    }
    let s = sub(o, p[0]);
    let u = dot(s, h) / det;
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let q = cross(s, e1);
    let v = dot(d, q) / det;
    if v < 0.0 || u + v > 1.0 {
        return false;
    }
    let t = dot(e2, q) / det;
    t > 0.0 && t < reach
}

#[cfg(test)]
mod tests {
    use super::*;

    fn up() -> WorldLight {
        WorldLight::Directional {
            direction: [0.0, 1.0, 0.0],
            intensity: [1.0; 3],
        }
    }

    #[test]
    fn cube_under_a_vertical_light_has_four_walls() {
        let cube = proof_scene::mesh::builtin("cube").unwrap();
        let c = Casters::new(&cube, 0);
        assert_eq!((c.components, c.open_components), (1, 0));
        let v = c.walls(&up(), 10.0);
        // The bottom face's 4 edges (the back set of a closed cube), two triangles each.
        assert_eq!(v.len(), 8);
        // Every wall is vertical, at |x| = 1 or |z| = 1, and its normal points outwards.
        for w in &v {
            let t = w.tri;
            assert_eq!(w.group, EVERYONE);
            let n = cross(sub(t[1], t[0]), sub(t[2], t[0]));
            let c = scale(add(add(t[0], t[1]), t[2]), 1.0 / 3.0);
            assert!(n[1].abs() < 1e-9);
            assert!(dot(n, [c[0], 0.0, c[2]]) > 0.0, "{t:?}");
        }
        // The eye above the cube is in no volume, below it in one.
        assert_eq!(c.containing(&up(), [0.0, 3.0, 0.0]).0, 0);
        assert_eq!(c.containing(&up(), [0.2, -3.0, 0.1]).0, 1);
    }

    #[test]
    fn an_open_box_casts_with_every_triangle() {
        // The cube without its top face: open, so the front set makes walls too.
        let mut open = proof_scene::mesh::builtin("cube").unwrap();
        open.triangles.retain(|t| {
            let ys = t.p.map(|i| open.positions[i as usize][1]);
            ys != [1.0; 3]
        });
        let c = Casters::new(&open, 7);
        assert_eq!((c.components, c.open_components), (1, 1));
        let slanted = WorldLight::Directional {
            direction: [0.3, 1.0, 0.2],
            intensity: [1.0; 3],
        };
        let v = c.walls(&slanted, 10.0);
        assert!(v.iter().any(|w| w.group == 7) && v.iter().any(|w| w.group == EVERYONE));
        // From below, the segment towards the light crosses the bottom (its front faces down:
        // the back set), then the side x = 1 from inside (its front faces the light: the
        // front set, the component's group).
        let (back, front) = c.containing(&slanted, [0.2, -3.0, 0.1]);
        assert_eq!((back, front), (1, vec![(7, 1)]));
    }

    #[test]
    fn the_builtin_solids_are_closed_and_the_plane_open() {
        // The teapot: three closed components once the OBJ reader drops the triangles whose
        // corners weld together (two before, when they were kept and joined two of them).
        for (name, components) in [("bunny", 1), ("teapot", 3), ("sphere", 1), ("cube", 1)] {
            let c = Casters::new(&proof_scene::mesh::builtin(name).unwrap(), 0);
            assert_eq!((c.components, c.open_components), (components, 0), "{name}");
        }
        let plane = Casters::new(&proof_scene::mesh::builtin("plane").unwrap(), 0);
        assert_eq!((plane.components, plane.open_components), (1, 1));
    }
}
