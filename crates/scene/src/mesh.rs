//! Triangle meshes: Wavefront OBJ with MTL materials (through `tobj`), PLY in ASCII and
//! binary (through `ply-rs-bw`), and a few built-in meshes. Polygons are fan-triangulated,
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

    /// A polygon of (welded position, normal or MAX) corners, fan-triangulated; triangles with
    /// two equal corners are dropped (they cover nothing).
    fn polygon(&mut self, corners: &[(u32, u32)], material: u32) {
        for i in 1..corners.len().saturating_sub(1) {
            let c = [corners[0], corners[i], corners[i + 1]];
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
    let bytes =
        std::fs::read(path).map_err(|e| mesh_err(&file, None, format!("cannot read: {e}")))?;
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

fn clamp_unit(v: [f32; 3], what: &str, name: &str, warnings: &mut Vec<String>) -> V3 {
    let v = v.map(|x| x as f64);
    if v.iter().any(|x| !(0.0..=1.0).contains(x)) {
        warnings.push(format!("material {name}: {what} {v:?} clamped to [0, 1]"));
    }
    v.map(|x| {
        if x.is_finite() {
            x.clamp(0.0, 1.0)
        } else {
            0.0
        }
    })
}

/// `Ka`, `Kd`, `Ks`, `Ns` → `k_a`, `k_d`, `k_s`, `m` (rounded to an integer in [0, 1023]).
fn mtl_material(m: &tobj::Material, warnings: &mut Vec<String>) -> Material {
    let d = Material::default();
    let name = &m.name;
    let kd = m
        .diffuse
        .map(|v| clamp_unit(v, "Kd", name, warnings))
        .unwrap_or(d.kd);
    Material {
        ka: m
            .ambient
            .map(|v| clamp_unit(v, "Ka", name, warnings))
            .unwrap_or(kd),
        kd,
        ks: m
            .specular
            .map(|v| clamp_unit(v, "Ks", name, warnings))
            .unwrap_or(d.ks),
        m: m.shininess
            .map(|s| {
                if s.is_finite() {
                    (s as f64).round().clamp(0.0, 1023.0)
                } else {
                    d.m
                }
            })
            .unwrap_or(d.m),
    }
}

/// Wavefront OBJ through `tobj`, with its MTL files looked up beside the OBJ.
pub fn obj(bytes: &[u8], file: &str, dir: Option<&Path>) -> Result<Mesh, MeshError> {
    // tobj reads UTF-8 lines and says only "read error" otherwise: name the line here.
    if bytes.starts_with(&[0xfe, 0xff]) || bytes.starts_with(&[0xff, 0xfe]) {
        return Err(mesh_err(
            file,
            Some(1),
            "UTF-16 text (a byte order mark at offset 0); OBJ files are ASCII or UTF-8",
        ));
    }
    if let Some(i) = bytes
        .split(|&b| b == b'\n')
        .position(|l| std::str::from_utf8(l).is_err())
    {
        return Err(mesh_err(file, Some(i + 1), "not UTF-8 text"));
    }
    let text = String::from_utf8_lossy(bytes);
    // Refuse what tobj would take silently or fail on without a line number.
    if let Some((line, message)) = check_obj(&text) {
        return Err(mesh_err(file, Some(line), message));
    }
    let opts = tobj::LoadOptions {
        triangulate: false,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut warnings = Vec::new();
    let mut reader = std::io::BufReader::new(bytes);
    // A material file that does not parse costs its materials, not the mesh: tobj would fail
    // the whole OBJ with "material parse error" and no file or line.
    let mtl_warnings = std::cell::RefCell::new(Vec::new());
    let (models, mats) = tobj::load_obj_buf(&mut reader, &opts, |p| {
        let full = dir.map(|d| d.join(p)).unwrap_or_else(|| p.to_path_buf());
        let f = std::fs::File::open(&full).map_err(|_| tobj::LoadError::OpenFileFailed)?;
        tobj::load_mtl_buf(&mut std::io::BufReader::new(f)).or_else(|e| {
            mtl_warnings.borrow_mut().push(format!(
                "{}: material file not loaded ({e}); using the default material",
                full.display()
            ));
            Ok((Vec::new(), Default::default()))
        })
    })
    .map_err(|e| mesh_err(file, None, format!("OBJ parse error: {e}")))?;
    warnings.extend(mtl_warnings.into_inner());
    let materials: Vec<Material> = match mats {
        Ok(ms) => ms.iter().map(|m| mtl_material(m, &mut warnings)).collect(),
        Err(e) => {
            warnings.push(format!(
                "{file}: materials not loaded ({e}); using the default material"
            ));
            Vec::new()
        }
    };
    let mut b = Builder::default();
    for model in &models {
        let m = &model.mesh;
        let npos = m.positions.len() / 3;
        let nnorm = m.normals.len() / 3;
        let material = m.material_id.filter(|&i| i < materials.len()).unwrap_or(0) as u32;
        // Positions and normals of this model, welded / appended.
        let pos: Vec<u32> = (0..npos)
            .map(|i| {
                let p = [
                    m.positions[3 * i] as f64,
                    m.positions[3 * i + 1] as f64,
                    m.positions[3 * i + 2] as f64,
                ];
                b.position(p)
            })
            .collect();
        let nbase = b.normals.len() as u32;
        for i in 0..nnorm {
            b.normals.push([
                m.normals[3 * i] as f64,
                m.normals[3 * i + 1] as f64,
                m.normals[3 * i + 2] as f64,
            ]);
        }
        let arities: Vec<u32> = if m.face_arities.is_empty() {
            vec![3; m.indices.len() / 3]
        } else {
            m.face_arities.clone()
        };
        let mut start = 0usize;
        let mut corners = Vec::new();
        for &arity in &arities {
            let end = start + arity as usize;
            if end > m.indices.len() {
                return Err(mesh_err(
                    file,
                    None,
                    "OBJ parse error: face list shorter than its arities",
                ));
            }
            corners.clear();
            for k in start..end {
                let pi = m.indices[k] as usize;
                let p = *pos.get(pi).ok_or_else(|| {
                    mesh_err(
                        file,
                        None,
                        format!("face refers to vertex {} of {npos}", pi + 1),
                    )
                })?;
                let n = match m.normal_indices.get(k) {
                    Some(&ni) if (ni as usize) < nnorm => nbase + ni,
                    _ => u32::MAX,
                };
                corners.push((p, n));
            }
            b.polygon(&corners, material);
            start = end;
            if b.triangles.len() > MAX_TRIANGLES {
                return Err(mesh_err(
                    file,
                    None,
                    format!("more than {MAX_TRIANGLES} triangles"),
                ));
            }
        }
    }
    b.finish(file, materials, warnings)
}

fn parse_numbers(rest: &[&str]) -> Option<Vec<f64>> {
    rest.iter()
        .map(|s| s.parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect()
}

/// A line-by-line check of an OBJ file for what `tobj` reports without a line number (or
/// accepts silently): unparsable or non-finite numbers, faces with too few corners, and face
/// indices that are zero or out of range. Returns the 1-based line and the cause.
pub fn check_obj(text: &str) -> Option<(usize, String)> {
    let (mut nv, mut nt, mut nn) = (0i64, 0i64, 0i64);
    let mut joined = String::new();
    let mut first_line = 0;
    for (i, raw) in text.lines().enumerate() {
        // Backslash continuation joins lines, as tobj does.
        if joined.is_empty() {
            first_line = i + 1;
        }
        if let Some(s) = raw.strip_suffix('\\') {
            joined.push_str(s);
            joined.push(' ');
            continue;
        }
        joined.push_str(raw);
        let line = std::mem::take(&mut joined);
        let line = line.split('#').next().unwrap_or("");
        let words: Vec<&str> = line.split_whitespace().collect();
        let Some((&key, rest)) = words.split_first() else {
            continue;
        };
        let at = first_line;
        match key {
            "v" => {
                match parse_numbers(rest) {
                    Some(v) if v.len() >= 3 => {}
                    _ => {
                        return Some((
                            at,
                            format!(
                                "vertex position needs three finite numbers: `{}`",
                                line.trim()
                            ),
                        ))
                    }
                }
                nv += 1;
            }
            "vn" => {
                match parse_numbers(rest) {
                    Some(v) if v.len() == 3 => {}
                    _ => {
                        return Some((
                            at,
                            format!(
                                "vertex normal needs three finite numbers: `{}`",
                                line.trim()
                            ),
                        ))
                    }
                }
                nn += 1;
            }
            "usemtl" | "mtllib" if rest.is_empty() => {
                return Some((at, format!("`{key}` names no material")))
            }
            "vt" => {
                match parse_numbers(rest) {
                    Some(v) if !v.is_empty() && v.len() <= 3 => {}
                    _ => {
                        return Some((
                            at,
                            format!(
                                "texture coordinate needs one to three numbers: `{}`",
                                line.trim()
                            ),
                        ))
                    }
                }
                nt += 1;
            }
            "f" => {
                if rest.len() < 3 {
                    return Some((
                        at,
                        format!("face with fewer than three vertices: `{}`", line.trim()),
                    ));
                }
                for corner in rest {
                    let parts: Vec<&str> = corner.split('/').collect();
                    if parts.len() > 3 || parts[0].is_empty() {
                        return Some((at, format!("malformed face vertex `{corner}`")));
                    }
                    for (k, (part, count, what)) in parts
                        .iter()
                        .zip([(nv, "vertex"), (nt, "texture coordinate"), (nn, "normal")])
                        .map(|(p, (c, w))| (p, c, w))
                        .enumerate()
                    {
                        if part.is_empty() && k > 0 {
                            continue;
                        }
                        let Ok(idx) = part.parse::<i64>() else {
                            return Some((
                                at,
                                format!("face vertex `{corner}`: `{part}` is not an index"),
                            ));
                        };
                        let resolved = if idx < 0 { count + idx + 1 } else { idx };
                        if idx == 0 || resolved < 1 || resolved > count {
                            return Some((at, format!("face vertex `{corner}` refers to {what} {idx}, but {count} are defined so far")));
                        }
                    }
                }
            }
            _ => {}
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
    for (name, el) in &header.elements {
        let items = parser
            .read_payload_for_element(&mut reader, el, &header)
            .map_err(|e| mesh_err(file, None, format!("PLY element `{name}`: {}", clean(e))))?;
        match name.as_str() {
            "vertex" => vertices = items,
            "face" => faces = items,
            _ => {}
        }
    }
    let ascii = header.encoding == Encoding::Ascii;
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
    fn obj_text_that_is_not_utf8_is_refused_with_its_line() {
        let e = obj(b"v 0 0 0\nv 1 0 0\nv 0 1\xff 0\nf 1 2 3\n", "t.obj", None).unwrap_err();
        assert_eq!((e.line, e.message.as_str()), (Some(3), "not UTF-8 text"));
        let e = obj(&[0xfe, 0xff, 0, b'v'], "t.obj", None).unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(e.message.contains("UTF-16"), "{}", e.message);
    }

    #[test]
    fn obj_usemtl_without_a_name_is_refused_with_its_line() {
        let e = obj(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl \nf 1 2 3\n",
            "t.obj",
            None,
        )
        .unwrap_err();
        assert_eq!(e.line, Some(4));
        assert!(e.message.contains("usemtl"), "{}", e.message);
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
    fn builtins_load() {
        for name in ["bunny", "teapot", "plane", "cube", "sphere"] {
            let m = builtin(name).unwrap_or_else(|| panic!("{name}"));
            assert!(!m.triangles.is_empty());
        }
    }
}
