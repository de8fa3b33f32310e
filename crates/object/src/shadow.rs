//! Shadow polygons (section 3.3, after Newman and Sproull, reference 7): the sides of the shadow
//! polyhedron of a mesh for one light, its silhouette edges extruded away from the light.
//!
//! The polyhedron is the union of the light-facing triangles swept away from the light. Its
//! side walls rise from the boundary of the light-facing set: the directed edges of the
//! light-facing triangles that no other light-facing triangle has in the opposite direction.
//! For a closed, consistently oriented mesh these are exactly the silhouette edges; for an
//! open mesh (the bunny's holes, the teapot's rim) the mesh boundary joins them, so the
//! count stays right. Each wall is oriented outwards, so that a wall seen from its front
//! *opens* (+1) the polyhedron and one seen from behind *closes* it (-1).
//!
//! The walls are finite: they reach `length` beyond the mesh, which the caller chooses past
//! every surface (twice the scene's diameter). The caps are not needed: the shading stage
//! counts the walls in front of each surface (the "z-pass" count), and the light cap is the
//! mesh itself, which hides what lies behind it; the far cap lies beyond every surface.

use proof_scene::math::{add, cross, dot, normalize, scale, sub, V3};
use proof_scene::Mesh;
use proof_stream::WorldLight;
use std::collections::HashMap;

/// The wall triangles of `mesh`'s shadow polyhedron for `light` (none for ambient light).
pub fn volume(mesh: &Mesh, light: &WorldLight, length: f64) -> Vec<[V3; 3]> {
    // Direction away from the light at a point.
    let away = |p: V3| -> Option<V3> {
        match *light {
            WorldLight::Ambient { .. } => None,
            WorldLight::Directional { direction, .. } => normalize(scale(direction, -1.0)),
            WorldLight::Positional { position, .. } => normalize(sub(p, position)),
        }
    };
    if matches!(light, WorldLight::Ambient { .. }) {
        return Vec::new();
    }
    // 0. Vertices welded by exact position: meshes built from patches (the teapot) repeat a
    //    seam's vertices, and an edge between two light-facing triangles must cancel whatever
    //    indices the file gave its ends, or a wall rises along every seam.
    let mut canonical: HashMap<[u64; 3], u32> = HashMap::new();
    let weld: Vec<u32> = mesh
        .positions
        .iter()
        .enumerate()
        .map(|(i, p)| *canonical.entry(p.map(f64::to_bits)).or_insert(i as u32))
        .collect();
    // 1. Directed edges of the light-facing triangles; opposite pairs cancel.
    let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
    for t in &mesh.triangles {
        let t_p = t.p.map(|i| weld[i as usize]);
        let [a, b, c] = t.p.map(|i| mesh.positions[i as usize]);
        let n = cross(sub(b, a), sub(c, a));
        let centre = scale(add(add(a, b), c), 1.0 / 3.0);
        let Some(d) = away(centre) else { continue };
        if dot(n, d) >= 0.0 {
            continue; // faces away from the light (or edge-on)
        }
        for (u, v) in [(t_p[0], t_p[1]), (t_p[1], t_p[2]), (t_p[2], t_p[0])] {
            if u == v {
                continue; // a degenerate edge after welding
            }
            if let Some(k) = edges.get_mut(&(v, u)) {
                *k -= 1;
                if *k == 0 {
                    edges.remove(&(v, u));
                }
            } else {
                *edges.entry((u, v)).or_insert(0) += 1;
            }
        }
    }
    // 2. Each boundary edge a → b (counter-clockwise in its light-facing triangle) becomes the
    //    outward wall (b, a, a', b'), in a stable order.
    let mut boundary: Vec<((u32, u32), i32)> = edges.into_iter().collect();
    boundary.sort_unstable();
    let mut out = Vec::with_capacity(boundary.len() * 2);
    for ((ia, ib), count) in boundary {
        let (a, b) = (mesh.positions[ia as usize], mesh.positions[ib as usize]);
        let (Some(da), Some(db)) = (away(a), away(b)) else {
            continue;
        };
        let (a2, b2) = (add(a, scale(da, length)), add(b, scale(db, length)));
        for _ in 0..count {
            out.push([b, a, a2]);
            out.push([b, a2, b2]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_under_a_vertical_light_has_four_walls() {
        let cube = proof_scene::mesh::builtin("cube").unwrap();
        let l = WorldLight::Directional {
            direction: [0.0, 1.0, 0.0],
            intensity: [1.0; 3],
        };
        let v = volume(&cube, &l, 10.0);
        // The top face's 4 edges, two triangles each.
        assert_eq!(v.len(), 8);
        // Every wall is vertical, at |x| = 1 or |z| = 1, and its normal points outwards.
        for t in &v {
            let n = cross(sub(t[1], t[0]), sub(t[2], t[0]));
            let c = scale(add(add(t[0], t[1]), t[2]), 1.0 / 3.0);
            assert!(n[1].abs() < 1e-9);
            assert!(dot(n, [c[0], 0.0, c[2]]) > 0.0, "{t:?}");
        }
    }
}
