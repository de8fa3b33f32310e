//! Triangle meshes: Wavefront OBJ with MTL materials (our own line parser: every refusal and
//! warning names its file and line), PLY in ASCII and binary (through `ply-rs-bw`), and a few
//! built-in meshes. Polygons are triangulated (convex ones as fans, concave ones by ear
//! clipping in their best plane),
//! positions are welded (bitwise equal coordinates become one vertex, so that adjacency and
//! smooth normals see through duplicated vertices), and vertex normals come from the file or
//! are computed as area-weighted smooth normals where the file has none.

use crate::math::{add, cross, length, normalize, sub, V3};
use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// A material of equations (1)-(3): `k_a`, `k_d`, `k_s` (RGB, in [0, 1]) and the exponent `m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    pub ka: V3,
    pub kd: V3,
    pub ks: V3,
    pub m: f64,
}

impl Default for Material {
    /// A light grey plastic: used where a file names no material.
    fn default() -> Material {
        Material {
            ka: [0.7; 3],
            kd: [0.7; 3],
            ks: [0.3; 3],
            m: 32.0,
        }
    }
}

/// One triangle: indices into the positions and into the normals, and its material.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Triangle {
    pub p: [u32; 3],
    pub n: [u32; 3],
    pub material: u32,
}

#[derive(Debug, Clone, Default)]
pub struct Mesh {
    pub positions: Vec<V3>,
    /// Unit vertex normals.
    pub normals: Vec<V3>,
    pub triangles: Vec<Triangle>,
    pub materials: Vec<Material>,
    /// Non-fatal problems met while loading (a missing MTL file, clamped values).
    pub warnings: Vec<String>,
}

/// A refused mesh: the file, the line where known, and the cause.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct MeshError {
    pub file: String,
    pub line: Option<usize>,
    pub message: String,
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.file, l, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

fn mesh_err(file: &str, line: Option<usize>, message: impl Into<String>) -> MeshError {
    MeshError {
        file: file.to_string(),
        line,
        message: message.into(),
    }
}

/// The most triangles one mesh may have (a guard against absurd headers and files).
pub const MAX_TRIANGLES: usize = 20_000_000;

/// Builds a [`Mesh`] from polygons: welds positions, triangulates, fills in normals.
#[derive(Default)]
struct Builder {
    positions: Vec<V3>,
    weld: HashMap<[u64; 3], u32>,
    normals: Vec<V3>,
    /// Triangles with `n[i] == u32::MAX` where the file gave no normal.
    triangles: Vec<Triangle>,
}

impl Builder {
    fn position(&mut self, p: V3) -> u32 {
        // (`+ 0.0` makes -0 and +0 one key: the same point.)
        let key = [
            (p[0] + 0.0).to_bits(),
            (p[1] + 0.0).to_bits(),
            (p[2] + 0.0).to_bits(),
        ];
        let next = self.positions.len() as u32;
        *self.weld.entry(key).or_insert_with(|| {
            self.positions.push(p);
            next
        })
    }

    /// A polygon of (welded position, normal or MAX) corners, triangulated: a convex polygon
    /// as a fan from its first corner, a concave one by ear clipping in its best plane
    /// ([`concave_triangles`]). Triangles with two equal corners are dropped (they cover
    /// nothing).
    fn polygon(&mut self, corners: &[(u32, u32)], material: u32) {
        let fan: Vec<[usize; 3]>;
        let tris: &[[usize; 3]] = match self.concave_triangles(corners) {
            Some(t) => {
                fan = t;
                &fan
            }
            None => {
                fan = (1..corners.len().saturating_sub(1))
                    .map(|i| [0, i, i + 1])
                    .collect();
                &fan
            }
        };
        for &[i, j, k] in tris {
            let c = [corners[i], corners[j], corners[k]];
            let p = [c[0].0, c[1].0, c[2].0];
            if p[0] == p[1] || p[1] == p[2] || p[0] == p[2] {
                continue;
            }
            self.triangles.push(Triangle {
                p,
                n: [c[0].1, c[1].1, c[2].1],
                material,
            });
        }
    }

    /// The ear-clipping triangles of a polygon of four or more corners that is not convex,
    /// projected onto the plane of its Newell normal (the best plane of a non-planar
    /// polygon); `None` for a convex polygon (a fan is right for it and keeps the triangles
    /// of earlier versions), a degenerate one, or one ear clipping cannot cut.
    fn concave_triangles(&self, corners: &[(u32, u32)]) -> Option<Vec<[usize; 3]>> {
        let n = corners.len();
        if n < 4 {
            return None;
        }
        let pts: Vec<V3> = corners
            .iter()
            .map(|c| self.positions[c.0 as usize])
            .collect();
        // Newell's normal: the polygon's area vector.
        let mut normal = [0.0; 3];
        for i in 0..n {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
            normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
            normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
        }
        let normal = normalize(normal)?;
        // Convex: every corner turns the same way as the normal.
        let convex = (0..n).all(|i| {
            let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
            let t = cross(sub(b, a), sub(c, b));
            t[0] * normal[0] + t[1] * normal[1] + t[2] * normal[2] >= 0.0
        });
        if convex {
            return None;
        }
        // Project onto the plane: drop the normal's largest axis, keeping the orientation.
        let axis = (0..3)
            .max_by(|&a, &b| normal[a].abs().total_cmp(&normal[b].abs()))
            .unwrap_or(2);
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let flat: Vec<f64> = pts.iter().flat_map(|p| [p[u], p[v]]).collect();
        let tris = earcutr::earcut(&flat, &[], 2).ok()?;
        if tris.len() != 3 * (n - 2) {
            return None;
        }
        // earcut's winding is its own: turn each triangle to face the polygon's normal.
        Some(
            tris.chunks_exact(3)
                .map(|t| {
                    let (a, b, c) = (pts[t[0]], pts[t[1]], pts[t[2]]);
                    let f = cross(sub(b, a), sub(c, a));
                    if f[0] * normal[0] + f[1] * normal[1] + f[2] * normal[2] < 0.0 {
                        [t[0], t[2], t[1]]
                    } else {
                        [t[0], t[1], t[2]]
                    }
                })
                .collect(),
        )
    }

    /// Fill in smooth normals where missing, and make every normal unit.
    fn finish(
        mut self,
        file: &str,
        materials: Vec<Material>,
        warnings: Vec<String>,
    ) -> Result<Mesh, MeshError> {
        if self.triangles.is_empty() {
            return Err(mesh_err(
                file,
                None,
                "the mesh has no triangles (no face with three distinct vertices)",
            ));
        }
        // Area-weighted smooth normals over welded positions, for corners without one.
        let mut smooth: Vec<V3> = Vec::new();
        if self.triangles.iter().any(|t| t.n.contains(&u32::MAX)) {
            smooth = vec![[0.0; 3]; self.positions.len()];
            for t in &self.triangles {
                let [a, b, c] = t.p.map(|i| self.positions[i as usize]);
                let n = cross(sub(b, a), sub(c, a));
                for &i in &t.p {
                    smooth[i as usize] = add(smooth[i as usize], n);
                }
            }
        }
        let base = self.normals.len() as u32;
        let mut smooth_index: HashMap<u32, u32> = HashMap::new();
        let mut extra: Vec<V3> = Vec::new();
        for t in &mut self.triangles {
            let [a, b, c] = t.p.map(|i| self.positions[i as usize]);
            let face = normalize(cross(sub(b, a), sub(c, a))).unwrap_or([0.0, 0.0, 1.0]);
            for k in 0..3 {
                if t.n[k] != u32::MAX {
                    continue;
                }
                let p = t.p[k];
                t.n[k] = *smooth_index.entry(p).or_insert_with(|| {
                    extra.push(normalize(smooth[p as usize]).unwrap_or(face));
                    base + extra.len() as u32 - 1
                });
            }
        }
        self.normals.extend(extra);
        // File normals of zero length (seen in real files) fall back to +z rather than NaN.
        for n in &mut self.normals {
            *n = normalize(*n).unwrap_or([0.0, 0.0, 1.0]);
        }
        let materials = if materials.is_empty() {
            vec![Material::default()]
        } else {
            materials
        };
        Ok(Mesh {
            positions: self.positions,
            normals: self.normals,
            triangles: self.triangles,
            materials,
            warnings,
        })
    }
}

fn finite3(v: V3) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Load a mesh file by its extension (`.obj` or `.ply`, any case).
pub fn load(path: &Path) -> Result<Mesh, MeshError> {
    let file = path.display().to_string();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let bytes = proof_fixed::input::read_regular(path, proof_fixed::input::MAX_DATA_BYTES)
        .map_err(|e| mesh_err(&file, None, format!("cannot read: {e}")))?;
    // The parsers are third-party: a panic inside one is turned into a refusal, never a crash.
    let r = std::panic::catch_unwind(|| match ext.as_str() {
        "obj" => obj(&bytes, &file, path.parent()),
        "ply" => ply(&bytes, &file),
        _ => Err(mesh_err(
            &file,
            None,
            "unknown mesh format (expected .obj or .ply)",
        )),
    });
    match r {
        Ok(r) => r,
        Err(_) => Err(mesh_err(
            &file,
            None,
            "the parser failed on this file (malformed input)",
        )),
    }
}

/// One line of a text file as characters: UTF-8 where it is, Latin-1 otherwise (every byte a
/// character; old exporters write material names in it). `latin1` says which.
fn decode_line(raw: &[u8]) -> (std::borrow::Cow<'_, str>, bool) {
    match std::str::from_utf8(raw) {
        Ok(s) => (std::borrow::Cow::Borrowed(s), false),
        Err(_) => (
            std::borrow::Cow::Owned(raw.iter().map(|&b| b as char).collect()),
            true,
        ),
    }
}

/// The logical lines of an OBJ or MTL file: (1-based first line, text without its comment),
/// a trailing `\` joining the next line. Lines that are not UTF-8 are read as Latin-1 with a
/// warning naming the first such line.
fn logical_lines(bytes: &[u8], file: &str, warnings: &mut Vec<String>) -> Vec<(usize, String)> {
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let mut out = Vec::new();
    let mut joined = String::new();
    let mut first = 0;
    let mut latin1_line = None;
    let mut raw_lines: Vec<&[u8]> = bytes.split(|&b| b == b'\n').collect();
    if raw_lines.last().is_some_and(|l| l.is_empty()) {
        raw_lines.pop();
    }
    for (i, raw) in raw_lines.iter().enumerate() {
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        let (text, latin1) = decode_line(raw);
        if latin1 && latin1_line.is_none() {
            latin1_line = Some(i + 1);
        }
        if joined.is_empty() {
            first = i + 1;
        }
        if let Some(s) = text.strip_suffix('\\') {
            joined.push_str(s);
            joined.push(' ');
            continue;
        }
        joined.push_str(&text);
        let line = std::mem::take(&mut joined);
        let line = line.split('#').next().unwrap_or("").to_string();
        out.push((first, line));
    }
    if !joined.is_empty() {
        warnings.push(format!(
            "{file}:{first}: a `\\` continuation at the end of the file (the line is read as it is)"
        ));
        let line = joined.split('#').next().unwrap_or("").to_string();
        out.push((first, line));
    }
    if let Some(l) = latin1_line {
        warnings.push(format!(
            "{file}:{l}: not UTF-8 text; lines that are not are read as Latin-1"
        ));
    }
    out
}

/// A material as an MTL file gives it, before clamping: each value with its text, so that a
/// warning prints the file's number, not a widened float.
#[derive(Default)]
struct MtlEntry {
    name: String,
    ka: Option<(V3, String)>,
    kd: Option<(V3, String)>,
    ks: Option<(V3, String)>,
    ns: Option<(f64, String)>,
}

/// Parse an MTL file (`newmtl`, `Ka`, `Kd`, `Ks`, `Ns`; other statements ignored). A malformed
/// line costs that value only (the material keeps its default), with a warning naming the file
/// and line; so does a value outside its range (clamped, once per material).
pub fn mtl(bytes: &[u8], file: &str, warnings: &mut Vec<String>) -> Vec<(String, Material)> {
    let mut entries: Vec<MtlEntry> = Vec::new();
    for (at, line) in logical_lines(bytes, file, warnings) {
        let words: Vec<&str> = line.split_whitespace().collect();
        let Some((&key, rest)) = words.split_first() else {
            continue;
        };
        if key == "newmtl" {
            let name = line.trim_start()[6..].trim().to_string();
            if name.is_empty() {
                warnings.push(format!(
                    "{file}:{at}: `newmtl` names no material; its values are ignored"
                ));
            }
            entries.push(MtlEntry {
                name,
                ..Default::default()
            });
            continue;
        }
        if !matches!(key, "Ka" | "Kd" | "Ks" | "Ns") {
            continue;
        }
        let Some(e) = entries.last_mut() else {
            warnings.push(format!("{file}:{at}: `{key}` before any `newmtl`; ignored"));
            continue;
        };
        let numbers: Option<Vec<f64>> = rest
            .iter()
            .map(|w| w.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect();
        let text = rest.join(" ");
        match (key, numbers) {
            // `Kd r [g b]`: g and b default to r (the MTL specification).
            ("Ka" | "Kd" | "Ks", Some(v)) if v.len() == 1 || v.len() == 3 => {
                let c = if v.len() == 1 { [v[0]; 3] } else { [v[0], v[1], v[2]] };
                let slot = match key {
                    "Ka" => &mut e.ka,
                    "Kd" => &mut e.kd,
                    _ => &mut e.ks,
                };
                *slot = Some((c, text));
            }
            ("Ns", Some(v)) if v.len() == 1 => e.ns = Some((v[0], text)),
            _ => warnings.push(format!(
                "{file}:{at}: `{}` is not {} finite number{}; material `{}` keeps its default {key}",
                line.trim(),
                if key == "Ns" { "one" } else { "one or three" },
                if key == "Ns" { "" } else { "s" },
                e.name
            )),
        }
    }
    let d = Material::default();
    let mut out = Vec::new();
    for e in entries {
        if e.name.is_empty() {
            continue;
        }
        let name = &e.name;
        let mut clamp = |v: &Option<(V3, String)>, what: &str, default: V3| -> V3 {
            let Some((c, text)) = v else { return default };
            if c.iter().any(|x| !(0.0..=1.0).contains(x)) {
                warnings.push(format!(
                    "{file}: material `{name}`: {what} {text} clamped to [0, 1]"
                ));
            }
            c.map(|x| x.clamp(0.0, 1.0))
        };
        let kd = clamp(&e.kd, "Kd", d.kd);
        let ka = clamp(&e.ka, "Ka", kd);
        let ks = clamp(&e.ks, "Ks", d.ks);
        let m = match &e.ns {
            None => d.m,
            Some((x, text)) => {
                let m = x.round().clamp(0.0, 1023.0);
                if !(0.0..=1023.0).contains(x) {
                    warnings.push(format!(
                        "{file}: material `{name}`: Ns {text} clamped to {m} (m is an integer in [0, 1023])"
                    ));
                } else if m != *x {
                    warnings.push(format!(
                        "{file}: material `{name}`: Ns {text} rounded to {m} (m is an integer)"
                    ));
                }
                m
            }
        };
        out.push((e.name.clone(), Material { ka, kd, ks, m }));
    }
    out
}

/// Wavefront OBJ, with its MTL files (`mtllib`) looked up beside it. Faces are polygons of
/// any size (triangulated by [`Builder::polygon`]); `l` and `p` are skipped with a warning
/// (lines and points are not surfaces); `vt` is checked and ignored. Every refusal names its
/// line.
pub fn obj(bytes: &[u8], file: &str, dir: Option<&Path>) -> Result<Mesh, MeshError> {
    if bytes.starts_with(&[0xfe, 0xff]) || bytes.starts_with(&[0xff, 0xfe]) {
        return Err(mesh_err(
            file,
            Some(1),
            "UTF-16 text (a byte order mark at offset 0); OBJ files are ASCII or UTF-8",
        ));
    }
    let mut warnings = Vec::new();
    let lines = logical_lines(bytes, file, &mut warnings);
    // Raw file vertices and normals; welded / appended on first use by a face, so that
    // unused vertices do not count in the mesh's bounds.
    let mut raw_v: Vec<V3> = Vec::new();
    let mut raw_n: Vec<V3> = Vec::new();
    let mut nt = 0i64;
    let mut used_v: Vec<u32> = Vec::new();
    let mut used_n: Vec<u32> = Vec::new();
    let mut materials: Vec<Material> = Vec::new();
    let mut by_name: HashMap<String, u32> = HashMap::new();
    let mut unknown: HashMap<String, usize> = HashMap::new();
    // Faces before any `usemtl`, and after an empty or unknown one: the default material.
    let default_material = u32::MAX;
    let mut material = default_material;
    let (mut lines_skipped, mut points_skipped) = (None, None);
    let mut b = Builder::default();
    let mut corners = Vec::new();
    for (at, line) in &lines {
        let at = *at;
        let words: Vec<&str> = line.split_whitespace().collect();
        let Some((&key, rest)) = words.split_first() else {
            continue;
        };
        let numbers = |n_min: usize, n_max: usize, what: &str| -> Result<Vec<f64>, MeshError> {
            match parse_numbers(rest) {
                Some(v) if (n_min..=n_max).contains(&v.len()) => Ok(v),
                _ => Err(mesh_err(
                    file,
                    Some(at),
                    format!("{what}: `{}`", line.trim()),
                )),
            }
        };
        match key {
            // `v x y z [w]`, or with a vertex colour `v x y z r g b`.
            "v" => {
                let v = numbers(3, 7, "vertex position needs three finite numbers")?;
                raw_v.push([v[0], v[1], v[2]]);
                used_v.push(u32::MAX);
            }
            "vn" => {
                let v = numbers(3, 3, "vertex normal needs three finite numbers")?;
                raw_n.push([v[0], v[1], v[2]]);
                used_n.push(u32::MAX);
            }
            "vt" => {
                numbers(1, 3, "texture coordinate needs one to three finite numbers")?;
                nt += 1;
            }
            "l" => {
                lines_skipped.get_or_insert(at);
            }
            "p" => {
                points_skipped.get_or_insert(at);
            }
            "usemtl" => {
                let name = line.trim_start()[6..].trim();
                material = if name.is_empty() {
                    warnings.push(format!(
                        "{file}:{at}: `usemtl` names no material; the default material is used"
                    ));
                    default_material
                } else if let Some(&k) = by_name.get(name) {
                    k
                } else {
                    unknown.entry(name.to_string()).or_insert(at);
                    default_material
                };
            }
            "mtllib" => {
                for lib in rest {
                    let path = dir.map(|d| d.join(lib)).unwrap_or_else(|| lib.into());
                    let shown = path.display().to_string();
                    match proof_fixed::input::read_regular(&path, proof_fixed::input::MAX_TEXT_BYTES) {
                        Err(e) => warnings.push(format!(
                            "{file}:{at}: material file {shown} not loaded ({e}); its materials are the default material"
                        )),
                        Ok(bytes) => {
                            for (name, m) in mtl(&bytes, &shown, &mut warnings) {
                                if let std::collections::hash_map::Entry::Vacant(e) =
                                    by_name.entry(name)
                                {
                                    e.insert(materials.len() as u32);
                                    materials.push(m);
                                }
                            }
                        }
                    }
                }
            }
            "f" | "fo" => {
                if rest.len() < 3 {
                    return Err(mesh_err(
                        file,
                        Some(at),
                        format!("face with fewer than three vertices: `{}`", line.trim()),
                    ));
                }
                corners.clear();
                for corner in rest {
                    let parts: Vec<&str> = corner.split('/').collect();
                    if parts.len() > 3 || parts[0].is_empty() {
                        return Err(mesh_err(
                            file,
                            Some(at),
                            format!("malformed face vertex `{corner}`"),
                        ));
                    }
                    let mut idx = [None; 3];
                    for (k, part) in parts.iter().enumerate() {
                        if part.is_empty() {
                            continue;
                        }
                        let (count, what) = [
                            (raw_v.len() as i64, "vertex"),
                            (nt, "texture coordinate"),
                            (raw_n.len() as i64, "normal"),
                        ][k];
                        let Ok(i) = part.parse::<i64>() else {
                            return Err(mesh_err(
                                file,
                                Some(at),
                                format!("face vertex `{corner}`: `{part}` is not an index"),
                            ));
                        };
                        let resolved = if i < 0 {
                            count.saturating_add(i).saturating_add(1)
                        } else {
                            i
                        };
                        if i == 0 || resolved < 1 || resolved > count {
                            return Err(mesh_err(
                                file,
                                Some(at),
                                format!("face vertex `{corner}` refers to {what} {i}, but {count} are defined so far"),
                            ));
                        }
                        idx[k] = Some(resolved as usize - 1);
                    }
                    let vi = idx[0].unwrap_or(0);
                    if used_v[vi] == u32::MAX {
                        used_v[vi] = b.position(raw_v[vi]);
                    }
                    let n = match idx[2] {
                        Some(ni) => {
                            if used_n[ni] == u32::MAX {
                                used_n[ni] = b.normals.len() as u32;
                                b.normals.push(raw_n[ni]);
                            }
                            used_n[ni]
                        }
                        None => u32::MAX,
                    };
                    corners.push((used_v[vi], n));
                }
                b.polygon(&corners, material);
                if b.triangles.len() > MAX_TRIANGLES {
                    return Err(mesh_err(
                        file,
                        Some(at),
                        format!("more than {MAX_TRIANGLES} triangles"),
                    ));
                }
            }
            _ => {}
        }
    }
    let mut unknown: Vec<(usize, String)> = unknown.into_iter().map(|(n, l)| (l, n)).collect();
    unknown.sort();
    for (at, name) in unknown {
        warnings.push(format!(
            "{file}:{at}: `usemtl {name}`: no material file defines it; the default material is used"
        ));
    }
    if let Some(at) = lines_skipped {
        warnings.push(format!(
            "{file}:{at}: `l` polylines skipped (lines are not surfaces)"
        ));
    }
    if let Some(at) = points_skipped {
        warnings.push(format!(
            "{file}:{at}: `p` points skipped (points are not surfaces)"
        ));
    }
    // The default material is the one after the file's (Mesh::material_index).
    let n = materials.len() as u32;
    for t in &mut b.triangles {
        t.material = t.material.min(n);
    }
    if n == 0 {
        // finish() gives a mesh without materials the default one, at index 0.
        for t in &mut b.triangles {
            t.material = 0;
        }
    }
    b.finish(file, materials, warnings)
}

fn parse_numbers(rest: &[&str]) -> Option<Vec<f64>> {
    rest.iter()
        .map(|s| s.parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect()
}

/// The `element NAME COUNT` lines of a PLY header, before the parser sees them: a count must
/// be a whole number no larger than the file's size (every entry takes at least a byte).
fn check_ply_header(bytes: &[u8], file: &str) -> Option<MeshError> {
    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line = String::from_utf8_lossy(raw);
        let words: Vec<&str> = line.split_whitespace().collect();
        // ply-rs parses every number of the header (the format's version too) as a u64 and
        // panics past it.
        // (Any run of digits: its grammar takes a number's digits wherever they start.)
        if let Some(w) = line
            .split(|c: char| !c.is_ascii_digit())
            .find(|w| !w.is_empty() && w.parse::<u64>().is_err())
        {
            return Some(mesh_err(
                file,
                Some(i + 1),
                format!("PLY header: the number {w} is larger than {}", u64::MAX),
            ));
        }
        match words.as_slice() {
            ["end_header", ..] => return None,
            ["element", name, count, ..] => {
                let ok = count
                    .parse::<u64>()
                    .ok()
                    .filter(|&c| c <= bytes.len() as u64);
                if ok.is_none() {
                    return Some(mesh_err(
                        file,
                        Some(i + 1),
                        format!("PLY header: element `{name}` count `{count}` is not a whole number of at most the file's {} bytes", bytes.len()),
                    ));
                }
            }
            ["element", ..] => {
                return Some(mesh_err(
                    file,
                    Some(i + 1),
                    "PLY header: `element` needs a name and a count",
                ))
            }
            _ => {}
        }
        if i > 10_000 {
            break;
        }
    }
    None
}

fn prop_f64(e: &ply_rs_bw::ply::DefaultElement, key: &str) -> Option<f64> {
    use ply_rs_bw::ply::Property as P;
    Some(match e.get(key)? {
        P::Char(v) => *v as f64,
        P::UChar(v) => *v as f64,
        P::Short(v) => *v as f64,
        P::UShort(v) => *v as f64,
        P::Int(v) => *v as f64,
        P::UInt(v) => *v as f64,
        P::Float(v) => *v as f64,
        P::Double(v) => *v,
        _ => return None,
    })
}

fn prop_list(e: &ply_rs_bw::ply::DefaultElement) -> Option<Vec<i64>> {
    use ply_rs_bw::ply::Property as P;
    let v = e.get("vertex_indices").or_else(|| e.get("vertex_index"))?;
    Some(match v {
        P::ListChar(l) => l.iter().map(|&x| x as i64).collect(),
        P::ListUChar(l) => l.iter().map(|&x| x as i64).collect(),
        P::ListShort(l) => l.iter().map(|&x| x as i64).collect(),
        P::ListUShort(l) => l.iter().map(|&x| x as i64).collect(),
        P::ListInt(l) => l.iter().map(|&x| x as i64).collect(),
        P::ListUInt(l) => l.iter().map(|&x| x as i64).collect(),
        _ => return None,
    })
}

/// PLY (ASCII or binary) through `ply-rs-bw`: `vertex` with `x y z` (and `nx ny nz` if
/// present), `face` with a `vertex_indices` (or `vertex_index`) list.
pub fn ply(bytes: &[u8], file: &str) -> Result<Mesh, MeshError> {
    use ply_rs_bw::parser::Parser;
    use ply_rs_bw::ply::{DefaultElement, Encoding};
    let parser = Parser::<DefaultElement>::new();
    let mut reader = std::io::BufReader::new(bytes);
    // ply-rs reports "Line N: what; String: '...'; Error: <parser state>": keep the line and
    // the cause, drop the parser's debug dump; a short read is a truncated file.
    let clean = |e: std::io::Error| {
        if e.kind() == std::io::ErrorKind::UnexpectedEof {
            return "the file ends inside this element's data (truncated)".to_string();
        }
        let text = e.to_string().replace("\n\t", "; ");
        let text = text.split("; Error:").next().unwrap_or(&text);
        let text = text.split("; String:").next().unwrap_or(text);
        text.trim().to_string()
    };
    // The header's element counts, checked before ply-rs reads them (it panics on a count
    // past usize, and would allocate by any count).
    if let Some(e) = check_ply_header(bytes, file) {
        return Err(e);
    }
    let header = parser
        .read_header(&mut reader)
        .map_err(|e| mesh_err(file, None, format!("PLY header: {}", clean(e))))?;
    // Every element takes at least one byte: a count beyond the file's size is a lie that
    // would otherwise make the parser allocate without bound.
    let consumed = bytes.len() - reader.get_ref().len() - reader.buffer().len();
    let header_lines = bytes[..consumed].iter().filter(|&&c| c == b'\n').count();
    for (name, el) in &header.elements {
        if el.count > bytes.len() {
            return Err(mesh_err(
                file,
                None,
                format!(
                    "PLY header: element `{name}` claims {} entries, more than the file's {} bytes",
                    el.count,
                    bytes.len()
                ),
            ));
        }
    }
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    let ascii = header.encoding == Encoding::Ascii;
    let mut first_line = header_lines + 1;
    for (name, el) in &header.elements {
        let items = parser
            .read_payload_for_element(&mut reader, el, &header)
            .map_err(|e| {
                let why = clean(e);
                // ply-rs counts lines from 0 within the element and says "Couln't read
                // element line": name the element's lines of the file instead.
                if ascii && why.contains("element line") {
                    let last = first_line + el.count.saturating_sub(1);
                    mesh_err(
                        file,
                        Some(first_line),
                        format!("PLY element `{name}`: an entry among lines {first_line} to {last} does not match the element's {} properties (or the file ends early)", el.properties.len()),
                    )
                } else {
                    mesh_err(file, None, format!("PLY element `{name}`: {why}"))
                }
            })?;
        first_line += el.count;
        match name.as_str() {
            "vertex" => vertices = items,
            "face" => faces = items,
            _ => {}
        }
    }
    let mut b = Builder::default();
    let mut pos = Vec::with_capacity(vertices.len());
    let has_normals = vertices
        .first()
        .is_some_and(|v| v.contains_key("nx") && v.contains_key("ny") && v.contains_key("nz"));
    for (i, v) in vertices.iter().enumerate() {
        let p = match (prop_f64(v, "x"), prop_f64(v, "y"), prop_f64(v, "z")) {
            (Some(x), Some(y), Some(z)) if finite3([x, y, z]) => [x, y, z],
            _ => {
                return Err(mesh_err(
                    file,
                    None,
                    format!("PLY vertex {i}: missing or non-finite x, y, z"),
                ))
            }
        };
        pos.push(b.position(p));
        if has_normals {
            let n = [prop_f64(v, "nx"), prop_f64(v, "ny"), prop_f64(v, "nz")];
            let n = [
                n[0].unwrap_or(0.0),
                n[1].unwrap_or(0.0),
                n[2].unwrap_or(0.0),
            ];
            b.normals.push(if finite3(n) { n } else { [0.0; 3] });
        }
    }
    let mut corners = Vec::new();
    for (i, f) in faces.iter().enumerate() {
        let Some(list) = prop_list(f) else {
            return Err(mesh_err(
                file,
                None,
                format!("PLY face {i}: no integer `vertex_indices` list"),
            ));
        };
        corners.clear();
        for &k in &list {
            if k < 0 || k as usize >= pos.len() {
                let line = ascii.then(|| header_lines + vertices.len() + i + 1);
                return Err(mesh_err(
                    file,
                    line,
                    format!(
                        "PLY face {i} refers to vertex {k}, but {} are defined",
                        pos.len()
                    ),
                ));
            }
            corners.push((
                pos[k as usize],
                if has_normals { k as u32 } else { u32::MAX },
            ));
        }
        b.polygon(&corners, 0);
        if b.triangles.len() > MAX_TRIANGLES {
            return Err(mesh_err(
                file,
                None,
                format!("more than {MAX_TRIANGLES} triangles"),
            ));
        }
    }
    b.finish(file, Vec::new(), Vec::new())
}

/// The built-in meshes, by the name after `builtin:` in a scene: `bunny` and `teapot` (the
/// assets of scenes/assets, embedded), `plane` (the square [-1, 1]² in the xz plane, facing
/// +y), `cube` ([-1, 1]³) and `sphere` (unit radius).
pub fn builtin(name: &str) -> Option<Mesh> {
    let file = format!("builtin:{name}");
    match name {
        "bunny" => obj(
            include_bytes!("../../../scenes/assets/bunny/bunny.obj"),
            &file,
            None,
        )
        .ok(),
        "teapot" => {
            let mut m = obj(
                include_bytes!("../../../scenes/assets/teapot/teapot.obj"),
                &file,
                None,
            )
            .ok()?;
            m.close_holes();
            Some(m)
        }
        "plane" => {
            let mut b = Builder::default();
            let c = [
                [-1.0, 0.0, -1.0],
                [-1.0, 0.0, 1.0],
                [1.0, 0.0, 1.0],
                [1.0, 0.0, -1.0],
            ]
            .map(|p| b.position(p));
            b.normals.push([0.0, 1.0, 0.0]);
            b.polygon(&c.map(|p| (p, 0)), 0);
            b.finish(&file, Vec::new(), Vec::new()).ok()
        }
        "cube" => {
            let mut b = Builder::default();
            // Each face: its normal axis and sign; corners counter-clockwise seen from outside.
            for axis in 0..3 {
                for sign in [-1.0, 1.0] {
                    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                    let mut n = [0.0; 3];
                    n[axis] = sign;
                    b.normals.push(n);
                    let ni = b.normals.len() as u32 - 1;
                    let quad = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
                    let mut corners: Vec<(u32, u32)> = quad
                        .iter()
                        .map(|&(a, c)| {
                            let mut p = [0.0; 3];
                            p[axis] = sign;
                            p[u] = a;
                            p[v] = c;
                            (b.position(p), ni)
                        })
                        .collect();
                    if sign < 0.0 {
                        corners.reverse();
                    }
                    b.polygon(&corners, 0);
                }
            }
            b.finish(&file, Vec::new(), Vec::new()).ok()
        }
        "sphere" => {
            let (rings, segments) = (24, 48);
            let mut b = Builder::default();
            let mut idx = vec![vec![0u32; segments + 1]; rings + 1];
            for (r, row) in idx.iter_mut().enumerate() {
                let theta = std::f64::consts::PI * r as f64 / rings as f64;
                for (s, slot) in row.iter_mut().enumerate() {
                    let phi = 2.0 * std::f64::consts::PI * (s % segments) as f64 / segments as f64;
                    let mut p = [
                        theta.sin() * phi.cos(),
                        theta.cos(),
                        -theta.sin() * phi.sin(),
                    ];
                    if r == 0 || r == rings {
                        p = [0.0, theta.cos().round(), 0.0];
                    }
                    *slot = b.position(p);
                }
            }
            for r in 0..rings {
                for s in 0..segments {
                    let q = [idx[r][s], idx[r + 1][s], idx[r + 1][s + 1], idx[r][s + 1]];
                    b.polygon(&q.map(|p| (p, u32::MAX)), 0);
                }
            }
            let mut m = b.finish(&file, Vec::new(), Vec::new()).ok()?;
            // Exact normals of the unit sphere.
            for t in &mut m.triangles {
                t.n = t.p;
            }
            m.normals = m
                .positions
                .iter()
                .map(|&p| normalize(p).unwrap_or([0.0, 1.0, 0.0]))
                .collect();
            Some(m)
        }
        _ => None,
    }
}

impl Mesh {
    /// Close the mesh's holes: each simple loop of boundary edges (an edge `u → v` of one
    /// triangle that no triangle has as `v → u`) filled with a fan from the loop's centroid,
    /// wound to match its neighbours and flat-shaded by the loop's (Newell) normal. Loops
    /// through a vertex with more than one boundary edge out are left open. Returns the
    /// number of loops filled. The built-in teapot is closed so (the real object is closed;
    /// the Newell model leaves the lid's seat and the spout open).
    pub fn close_holes(&mut self) -> usize {
        use std::collections::{HashMap, HashSet};
        let mut edges: HashSet<(u32, u32)> = HashSet::new();
        for t in &self.triangles {
            for k in 0..3 {
                edges.insert((t.p[k], t.p[(k + 1) % 3]));
            }
        }
        // Boundary edges, by their start.
        let mut next: HashMap<u32, Vec<u32>> = HashMap::new();
        for &(u, v) in &edges {
            if !edges.contains(&(v, u)) {
                next.entry(u).or_default().push(v);
            }
        }
        let mut starts: Vec<u32> = next.keys().copied().collect();
        starts.sort_unstable();
        let mut used: HashSet<u32> = HashSet::new();
        let mut filled = 0;
        for s in starts {
            if used.contains(&s) || next[&s].len() != 1 {
                continue;
            }
            // Walk the loop s → … → s.
            let mut lp = vec![s];
            let mut at = s;
            let closed = loop {
                let Some(n) = next.get(&at).filter(|n| n.len() == 1).map(|n| n[0]) else {
                    break false;
                };
                if n == s {
                    break true;
                }
                if lp.len() > next.len() || used.contains(&n) {
                    break false;
                }
                lp.push(n);
                at = n;
            };
            used.extend(lp.iter().copied());
            if !closed || lp.len() < 3 {
                continue;
            }
            // The fan: centre, then each boundary edge u → v as the triangle (centre, v, u).
            let k = lp.len() as f64;
            let centre = lp
                .iter()
                .fold([0.0; 3], |c, &i| add(c, self.positions[i as usize]));
            let centre = [centre[0] / k, centre[1] / k, centre[2] / k];
            let mut newell = [0.0; 3];
            for i in 0..lp.len() {
                let (a, b) = (
                    self.positions[lp[(i + 1) % lp.len()] as usize],
                    self.positions[lp[i] as usize],
                );
                newell = add(newell, cross(sub(a, centre), sub(b, centre)));
            }
            let c = self.positions.len() as u32;
            self.positions.push(centre);
            let n = self.normals.len() as u32;
            self.normals
                .push(normalize(newell).unwrap_or([0.0, 1.0, 0.0]));
            let material = self
                .triangles
                .iter()
                .find(|t| t.p.contains(&s))
                .map_or(0, |t| t.material);
            for i in 0..lp.len() {
                let (u, v) = (lp[i], lp[(i + 1) % lp.len()]);
                self.triangles.push(Triangle {
                    p: [c, v, u],
                    n: [n; 3],
                    material,
                });
            }
            filled += 1;
        }
        filled
    }

    /// The index into `materials` of triangle `t`'s material, or `materials.len()` for the
    /// default material (a triangle whose file named none).
    #[inline]
    pub fn material_index(&self, t: &Triangle) -> usize {
        (t.material as usize).min(self.materials.len())
    }

    /// Material `k` of [`Mesh::material_index`].
    #[inline]
    pub fn material(&self, k: usize) -> Material {
        self.materials.get(k).copied().unwrap_or_default()
    }

    /// Axis-aligned bounds of the positions.
    pub fn bounds(&self) -> (V3, V3) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &self.positions {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }

    /// The diagonal of the bounds.
    pub fn size(&self) -> f64 {
        let (lo, hi) = self.bounds();
        length(sub(hi, lo))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_text_that_is_not_utf8_is_read_as_latin1() {
        // A Latin-1 byte in a number is still not a number: refused on its line.
        let e = obj(b"v 0 0 0\nv 1 0 0\nv 0 1\xff 0\nf 1 2 3\n", "t.obj", None).unwrap_err();
        assert_eq!(e.line, Some(3), "{e}");
        assert!(e.message.contains("three finite numbers"), "{e}");
        let e = obj(&[0xfe, 0xff, 0, b'v'], "t.obj", None).unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(e.message.contains("UTF-16"), "{}", e.message);
        // In a material name it is a character (docs/render.md, "Scene file"), with a warning.
        let m = obj(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl caf\xe9\nf 1 2 3\n",
            "t.obj",
            None,
        )
        .unwrap();
        assert!(
            m.warnings
                .iter()
                .any(|w| w.contains("t.obj:4") && w.contains("Latin-1")),
            "{:?}",
            m.warnings
        );
        assert!(
            m.warnings.iter().any(|w| w.contains("usemtl café")),
            "{:?}",
            m.warnings
        );
    }

    #[test]
    fn obj_usemtl_without_a_name_is_the_default_material_with_a_warning() {
        let m = obj(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl \nf 1 2 3\n",
            "t.obj",
            None,
        )
        .unwrap();
        assert_eq!(m.triangles.len(), 1);
        assert_eq!(
            m.material(m.material_index(&m.triangles[0])),
            Material::default()
        );
        assert!(
            m.warnings
                .iter()
                .any(|w| w.starts_with("t.obj:4: `usemtl` names no material")),
            "{:?}",
            m.warnings
        );
    }

    /// A scratch folder under the target directory, removed when dropped.
    struct Scratch(std::path::PathBuf);
    impl Scratch {
        fn new(tag: &str) -> Scratch {
            let d = std::env::temp_dir().join(format!("proof-mesh-{tag}-{}", std::process::id()));
            let _ = std::fs::remove_dir_all(&d);
            std::fs::create_dir_all(&d).unwrap();
            Scratch(d)
        }
    }
    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    const TRI_MTL: &[u8] = b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";

    fn with_mtl(tag: &str, mtl_text: &[u8]) -> Mesh {
        let d = Scratch::new(tag);
        std::fs::write(d.0.join("m.mtl"), mtl_text).unwrap();
        obj(TRI_MTL, "t.obj", Some(&d.0)).unwrap()
    }

    #[test]
    fn mtl_colour_lines_with_one_or_no_number() {
        // `Kd r`: g and b are r (the MTL specification); tobj panicked on it (docs/fuzzing.md).
        let m = with_mtl("one", b"newmtl a\nKd 0.5\nKa Inf\nKs\n");
        assert_eq!(m.materials[0].kd, [0.5; 3]);
        // `Ka Inf` and `Ks` cost their value only, with the MTL file and line.
        assert_eq!(m.materials[0].ka, [0.5; 3]);
        assert_eq!(m.materials[0].ks, Material::default().ks);
        let w = m.warnings.join("\n");
        assert!(
            w.contains("m.mtl:3: `Ka Inf` is not one or three finite numbers"),
            "{w}"
        );
        assert!(w.contains("m.mtl:4: `Ks`"), "{w}");
    }

    #[test]
    fn mtl_ns_rounding_and_clamping_warn_once_with_the_files_numbers() {
        let m = with_mtl("ns", b"newmtl a\nNs 33.4\nKs 1.2 0.5 0.5\n");
        assert_eq!(m.materials[0].m, 33.0);
        assert_eq!(m.materials[0].ks, [1.0, 0.5, 0.5]);
        let w = m.warnings.join("\n");
        assert!(w.contains("material `a`: Ns 33.4 rounded to 33"), "{w}");
        assert!(
            w.contains("material `a`: Ks 1.2 0.5 0.5 clamped to [0, 1]"),
            "{w}"
        );
        assert!(!w.contains("1.2000000476837158"), "{w}");
        let m = with_mtl("clamp", b"newmtl a\nNs 2000\n");
        assert_eq!(m.materials[0].m, 1023.0);
        assert!(
            m.warnings.join("\n").contains("Ns 2000 clamped to 1023"),
            "{:?}",
            m.warnings
        );
    }

    #[test]
    fn mtllib_naming_a_device_fifo_or_directory_costs_its_materials_only() {
        let d = Scratch::new("dev");
        std::os::unix::fs::symlink("/dev/zero", d.0.join("m.mtl")).unwrap();
        let m = obj(TRI_MTL, "t.obj", Some(&d.0)).unwrap();
        assert!(
            m.warnings.join("\n").contains("character device"),
            "{:?}",
            m.warnings
        );
        let m = obj(
            b"mtllib .\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            "t.obj",
            Some(&d.0),
        )
        .unwrap();
        assert!(
            m.warnings.join("\n").contains("directory"),
            "{:?}",
            m.warnings
        );
    }

    #[test]
    fn lines_and_points_are_skipped_with_a_warning() {
        let e = obj(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\np 1\n", "l.obj", None).unwrap_err();
        assert!(e.message.contains("no triangles"), "{e}");
        let m = obj(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nl 1 2 3 4 1\nf 1 2 3\n",
            "l.obj",
            None,
        )
        .unwrap();
        assert_eq!(m.triangles.len(), 1);
        assert!(
            m.warnings
                .iter()
                .any(|w| w.starts_with("l.obj:5: `l` polylines skipped")),
            "{:?}",
            m.warnings
        );
    }

    #[test]
    fn concave_polygons_are_ear_clipped() {
        // An L-shaped hexagon (area 3): a fan from corner 1 would cover the notch.
        let m = obj(
            b"v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n",
            "c.obj",
            None,
        )
        .unwrap();
        assert_eq!(m.triangles.len(), 4);
        let mut area = 0.0;
        for t in &m.triangles {
            let [a, b, c] = t.p.map(|i| m.positions[i as usize]);
            let n = cross(sub(b, a), sub(c, a));
            assert!(n[2] > 0.0, "every triangle faces the polygon's way");
            area += n[2] / 2.0;
            // No triangle covers the notch's centre (1.5, 1.5).
            let inside = |p: V3| {
                let s =
                    |u: V3, v: V3| (v[0] - u[0]) * (p[1] - u[1]) - (v[1] - u[1]) * (p[0] - u[0]);
                s(a, b) > 0.0 && s(b, c) > 0.0 && s(c, a) > 0.0
            };
            assert!(!inside([1.5, 1.5, 0.0]));
        }
        assert!((area - 3.0).abs() < 1e-12, "{area}");
    }

    #[test]
    fn obj_continuations_and_short_texture_coordinates() {
        let m = obj(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0\nf 1 2 \\\n3 \\\n",
            "t.obj",
            None,
        )
        .unwrap();
        assert_eq!(m.triangles.len(), 1);
        assert!(
            m.warnings
                .iter()
                .any(|w| w.starts_with("t.obj:5: a `\\` continuation")),
            "{:?}",
            m.warnings
        );
        let e = obj(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nl a b\nvt\nf 1 2 3\n",
            "t.obj",
            None,
        )
        .unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
    }

    #[test]
    fn obj_quad_is_triangulated_with_smooth_normals() {
        let m = obj(
            b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
            "q.obj",
            None,
        )
        .unwrap();
        assert_eq!(m.triangles.len(), 2);
        for n in &m.normals {
            assert!((n[2] - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn obj_errors_name_the_line() {
        let e = obj(b"v 0 0 0\nv 1 0 0\nf 1 2 3\n", "bad.obj", None).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.to_string().starts_with("bad.obj:3: "), "{e}");
        let e = obj(b"v 0 0 x\n", "bad.obj", None).unwrap_err();
        assert_eq!(e.line, Some(1));
        let e = obj(b"v 0 0 nan\n", "bad.obj", None).unwrap_err();
        assert_eq!(e.line, Some(1));
        let e = obj(b"v 0 0 0\n", "empty.obj", None).unwrap_err();
        assert!(e.message.contains("no triangles"));
    }

    #[test]
    fn obj_negative_indices_and_file_normals() {
        let m = obj(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nf -3//1 -2//1 -1//1\n",
            "n.obj",
            None,
        )
        .unwrap();
        assert_eq!(m.normals, vec![[0.0, 0.0, 1.0]]);
    }

    #[test]
    fn ply_ascii_and_bad_index() {
        let good = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
        let m = ply(good, "t.ply").unwrap();
        assert_eq!(m.triangles.len(), 1);
        let bad = String::from_utf8_lossy(good).replace("3 0 1 2", "3 0 1 7");
        let e = ply(bad.as_bytes(), "t.ply").unwrap_err();
        assert_eq!(e.line, Some(13), "{e}");
        let huge = String::from_utf8_lossy(good).replace("vertex 3", "vertex 4000000000");
        assert!(ply(huge.as_bytes(), "t.ply").is_err());
    }

    #[test]
    fn ply_header_counts_and_body_errors_name_their_lines() {
        let good = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
        // 2^64 panicked inside ply-rs (docs/fuzzing.md, "Runs"), and so did a huge format version (fuzz).
        let e = ply(
            good.replace("ascii 1.0", "ascii 11111111111111111111111.0")
                .as_bytes(),
            "t.ply",
        )
        .unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
        let e = ply(
            good.replace("vertex 3", "vertex 18446744073709551616")
                .as_bytes(),
            "t.ply",
        )
        .unwrap_err();
        assert_eq!(e.line, Some(3), "{e}");
        assert!(e.message.contains("18446744073709551616"), "{e}");
        let e = ply(good.replace("1 0 0\n", "1 0\n").as_bytes(), "t.ply").unwrap_err();
        assert_eq!(e.line, Some(10), "{e}");
        assert!(e.message.contains("lines 10 to 12"), "{e}");
        assert!(!e.message.contains("Line 0"), "{e}");
    }

    #[test]
    fn builtins_load() {
        for name in ["bunny", "teapot", "plane", "cube", "sphere"] {
            let m = builtin(name).unwrap_or_else(|| panic!("{name}"));
            assert!(!m.triangles.is_empty());
        }
    }
}
