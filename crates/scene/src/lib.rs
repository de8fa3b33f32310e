//! PROOF scenes: a TOML scene file (camera, image, lights, objects) with OpenGL's conventions,
//! meshes from OBJ/MTL and PLY files, object transforms. See docs/render.md for the format.
//!
//! Conventions (OpenGL's, so that any OpenGL program can render the same scene): a
//! right-handed world; the camera is `gluLookAt(eye, target, up)` and
//! `gluPerspective(fov_y, width/height, near, far)`; pixel centres lie at half-integers;
//! row 0 of the image is the top row of the PNG (OpenGL's window row `height-1`). An object's
//! model matrix is `T·Rz·Ry·Rx·S`, i.e. `glTranslate(t); glRotate(rz, z); glRotate(ry, y);
//! glRotate(rx, x); glScale(s)`.

pub mod math;
pub mod mesh;
pub mod samples;

use math::{mul, mul3, mul_point, normal_matrix, rotate_axis, scaling, translate, V3};
pub use mesh::{Material, Mesh, MeshError, Triangle};
pub use proof_stream::Highlight;
use proof_stream::WorldLight;
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// The built-in demo scene (`proof render` without a scene); its meshes are `builtin:`.
pub const DEMO: &str = include_str!("../../../scenes/demo.toml");

/// The largest image side, and the most subsamples in a frame (width × height × samples).
pub const MAX_SIDE: u32 = 16384;
pub const MAX_FRAME_SAMPLES: u64 = 1 << 30;
/// Subsamples per pixel: the coverage mask travels in the stream's 64-bit tag.
pub const MAX_SAMPLES: u32 = 64;

/// A refused scene: the file, the line where known, and the cause.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct SceneError {
    pub file: String,
    pub line: Option<usize>,
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.file, l, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl From<MeshError> for SceneError {
    fn from(e: MeshError) -> SceneError {
        SceneError {
            file: e.file,
            line: e.line,
            message: e.message,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub eye: V3,
    pub target: V3,
    pub up: V3,
    /// Vertical field of view in degrees.
    pub fov_y: f64,
    pub near: f64,
    pub far: f64,
}

impl Camera {
    /// The paper's constant eye vector `E` (infinite viewer): the unit vector from the
    /// target towards the eye.
    pub fn eye_direction(&self) -> V3 {
        math::normalize(math::sub(self.eye, self.target)).unwrap_or([0.0, 0.0, 1.0])
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Filter {
    /// Equal weight to every subsample of the pixel.
    Box,
    /// The tent (triangle) filter of radius 1 pixel: reaches into the 8 neighbours.
    Tent,
    /// Mitchell-Netravali (B = C = 1/3) of radius 2 pixels.
    Mitchell,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Encoding {
    /// sRGB transfer function, 8 bits per channel.
    Srgb8,
    /// Linear intensities, 16 bits per channel.
    Linear16,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    /// Linear RGB in [0, 1].
    pub background: V3,
    pub filter: Filter,
    pub encoding: Encoding,
}

/// The four shading choices, all through the same object and filter stages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShadingChoice {
    /// The golden processors including normalization.
    Exact,
    /// The golden processors without normalization (ambient and directional lights only).
    Simple,
    /// The f64 reference, equations (1)-(3), per pixel.
    Float,
    /// The same light model per vertex, interpolated (what the paper replaces).
    Gouraud,
}

impl ShadingChoice {
    pub fn name(self) -> &'static str {
        match self {
            ShadingChoice::Exact => "exact",
            ShadingChoice::Simple => "simple",
            ShadingChoice::Float => "float",
            ShadingChoice::Gouraud => "gouraud",
        }
    }
}

/// How `N` and `P` are interpolated across a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// Linearly in screen space, as PROOF does (section 5 names the flaw).
    Linear,
    /// Perspective-correct (linear in world space), as OpenGL interpolates varyings.
    Perspective,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Shading {
    pub choice: ShadingChoice,
    pub interpolation: Interpolation,
    pub profile: String,
    pub highlight: Highlight,
}

/// An object in world space: its transformed mesh and whether it casts shadows.
#[derive(Debug, Clone)]
pub struct Object {
    pub name: String,
    pub mesh: Mesh,
    pub casts_shadows: bool,
}

#[derive(Debug, Clone)]
pub struct Scene {
    pub camera: Camera,
    pub image: Image,
    pub shading: Shading,
    /// In file order; ambient lights among them.
    pub lights: Vec<WorldLight>,
    pub objects: Vec<Object>,
    pub warnings: Vec<String>,
}

// ---- the TOML form ----

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileScene {
    camera: FileCamera,
    image: Option<FileImage>,
    shading: Option<FileShading>,
    #[serde(default)]
    light: Vec<FileLight>,
    #[serde(default)]
    object: Vec<FileObject>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileCamera {
    eye: Spanned<V3>,
    target: V3,
    #[serde(default = "default_up")]
    up: V3,
    #[serde(default = "default_fov")]
    fov_y: Spanned<f64>,
    #[serde(default = "default_near")]
    near: Spanned<f64>,
    #[serde(default = "default_far")]
    far: f64,
}

fn default_up() -> V3 {
    [0.0, 1.0, 0.0]
}
fn default_fov() -> Spanned<f64> {
    Spanned::new(0..0, 45.0)
}
fn default_near() -> Spanned<f64> {
    Spanned::new(0..0, 0.1)
}
fn default_far() -> f64 {
    100.0
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileImage {
    width: Spanned<i64>,
    height: Spanned<i64>,
    samples: Option<Spanned<i64>>,
    background: Option<Spanned<V3>>,
    filter: Option<Filter>,
    encoding: Option<Encoding>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileShading {
    choice: Option<ShadingChoice>,
    interpolation: Option<Interpolation>,
    profile: Option<String>,
    highlight: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileLight {
    #[serde(rename = "type")]
    kind: Spanned<String>,
    intensity: Spanned<V3>,
    direction: Option<Spanned<V3>>,
    position: Option<Spanned<V3>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileObject {
    mesh: Spanned<String>,
    #[serde(default)]
    translate: V3,
    /// Degrees about x, then y, then z.
    #[serde(default)]
    rotate: V3,
    scale: Option<Spanned<ScaleSpec>>,
    material: Option<FileMaterial>,
    #[serde(default = "yes")]
    casts_shadows: bool,
}

fn yes() -> bool {
    true
}

#[derive(Deserialize, Clone, Copy)]
#[serde(untagged)]
enum ScaleSpec {
    Uniform(f64),
    Axes(V3),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileMaterial {
    ka: Spanned<V3>,
    kd: Spanned<V3>,
    ks: Spanned<V3>,
    m: Spanned<f64>,
}

/// The 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&c| c == b'\n')
        .count()
        + 1
}

struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
}

impl Ctx<'_> {
    fn err<T>(
        &self,
        span: Option<std::ops::Range<usize>>,
        message: impl Into<String>,
    ) -> Result<T, SceneError> {
        let line = span
            .filter(|s| s.end > 0)
            .map(|s| line_of(self.text, s.start));
        Err(SceneError {
            file: self.file.to_string(),
            line,
            message: message.into(),
        })
    }

    fn unit_rgb(&self, v: &Spanned<V3>, what: &str) -> Result<V3, SceneError> {
        let x = *v.get_ref();
        if x.iter()
            .any(|c| !(c.is_finite() && (0.0..=1.0).contains(c)))
        {
            return self.err(
                Some(v.span()),
                format!("{what} {x:?}: every component must lie in [0, 1]"),
            );
        }
        Ok(x)
    }

    fn finite3(&self, v: &Spanned<V3>, what: &str) -> Result<V3, SceneError> {
        let x = *v.get_ref();
        if x.iter().any(|c| !c.is_finite()) {
            return self.err(Some(v.span()), format!("{what} {x:?} must be finite"));
        }
        Ok(x)
    }
}

impl Scene {
    /// Load a scene file; mesh paths are relative to the file's folder.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let text = proof_fixed::input::read_regular_text(path, proof_fixed::input::MAX_TEXT_BYTES)
            .map_err(|e| SceneError {
                file: file.clone(),
                line: None,
                message: format!("cannot read: {e}"),
            })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Scene::parse(&text, &file, &dir)
    }

    /// The built-in demo scene.
    pub fn demo() -> Result<Scene, SceneError> {
        Scene::parse(DEMO, "builtin:demo.toml", Path::new("."))
    }

    /// Parse a scene's text; `file` names it in errors, `dir` resolves mesh paths.
    pub fn parse(text: &str, file: &str, dir: &Path) -> Result<Scene, SceneError> {
        let cx = Ctx { text, file };
        // Syntax, unknown keys and wrong types: toml's message names line and column.
        let f: FileScene = toml::from_str(text).map_err(|e| SceneError {
            file: file.to_string(),
            line: e.span().map(|s| line_of(text, s.start)),
            message: e.message().to_string(),
        })?;
        // Camera.
        let c = &f.camera;
        let eye = cx.finite3(&c.eye, "camera.eye")?;
        let camera = Camera {
            eye,
            target: c.target,
            up: c.up,
            fov_y: *c.fov_y.get_ref(),
            near: *c.near.get_ref(),
            far: c.far,
        };
        if math::look_at(camera.eye, camera.target, camera.up).is_none()
            || [camera.target, camera.up]
                .iter()
                .flatten()
                .any(|x| !x.is_finite())
        {
            return cx.err(Some(c.eye.span()), "camera: eye, target and up must be finite, eye != target, and up not parallel to the view direction");
        }
        if !(camera.fov_y > 0.0 && camera.fov_y < 180.0) {
            return cx.err(
                Some(c.fov_y.span()),
                format!("camera.fov_y {} must lie in (0, 180) degrees", camera.fov_y),
            );
        }
        if !(camera.near > 0.0 && camera.far > camera.near && camera.far.is_finite()) {
            return cx.err(
                Some(c.near.span()),
                format!(
                    "camera: need 0 < near < far, got near {} far {}",
                    camera.near, camera.far
                ),
            );
        }
        // Image.
        let image = match &f.image {
            None => Image {
                width: 640,
                height: 480,
                samples: 16,
                background: [0.0; 3],
                filter: Filter::Box,
                encoding: Encoding::Srgb8,
            },
            Some(i) => {
                let side = |v: &Spanned<i64>, what: &str| -> Result<u32, SceneError> {
                    let x = *v.get_ref();
                    if !(1..=MAX_SIDE as i64).contains(&x) {
                        return cx.err(
                            Some(v.span()),
                            format!("image.{what} {x} must lie in [1, {MAX_SIDE}]"),
                        );
                    }
                    Ok(x as u32)
                };
                let width = side(&i.width, "width")?;
                let height = side(&i.height, "height")?;
                let samples = match &i.samples {
                    None => 16,
                    Some(s) => {
                        let x = *s.get_ref();
                        if !(1..=MAX_SAMPLES as i64).contains(&x) {
                            return cx.err(Some(s.span()), format!("image.samples {x} must lie in [1, {MAX_SAMPLES}] (the coverage mask is 64 bits)"));
                        }
                        x as u32
                    }
                };
                if width as u64 * height as u64 * samples as u64 > MAX_FRAME_SAMPLES {
                    return cx.err(Some(i.width.span()), format!("image {width}×{height} with {samples} subsamples exceeds {MAX_FRAME_SAMPLES} subsamples per frame"));
                }
                let background = match &i.background {
                    Some(b) => cx.unit_rgb(b, "image.background")?,
                    None => [0.0; 3],
                };
                Image {
                    width,
                    height,
                    samples,
                    background,
                    filter: i.filter.unwrap_or(Filter::Box),
                    encoding: i.encoding.unwrap_or(Encoding::Srgb8),
                }
            }
        };
        // Shading.
        let mut shading = Shading {
            choice: ShadingChoice::Exact,
            interpolation: Interpolation::Linear,
            profile: "paper".into(),
            highlight: Highlight::Printed,
        };
        if let Some(s) = &f.shading {
            shading.choice = s.choice.unwrap_or(shading.choice);
            shading.interpolation = s.interpolation.unwrap_or(shading.interpolation);
            shading.profile = s.profile.clone().unwrap_or(shading.profile);
            if let Some(h) = &s.highlight {
                shading.highlight = match Highlight::from_name(h.get_ref()) {
                    Some(h) => h,
                    None => {
                        return cx.err(
                            Some(h.span()),
                            format!(
                                "shading.highlight `{}`: expected `printed` or `half`",
                                h.get_ref()
                            ),
                        )
                    }
                };
            }
        }
        // Lights.
        let mut lights = Vec::new();
        for l in &f.light {
            let intensity = cx.unit_rgb(&l.intensity, "light intensity")?;
            let light = match (l.kind.get_ref().as_str(), &l.direction, &l.position) {
                ("ambient", None, None) => WorldLight::Ambient { intensity },
                ("directional", Some(d), None) => {
                    let direction = cx.finite3(d, "light direction")?;
                    if math::normalize(direction).is_none() {
                        return cx.err(Some(d.span()), "light direction: the zero vector has no direction");
                    }
                    WorldLight::Directional { direction, intensity }
                }
                ("positional", None, Some(p)) => WorldLight::Positional { position: cx.finite3(p, "light position")?, intensity },
                ("ambient" | "directional" | "positional", _, _) => {
                    return cx.err(Some(l.kind.span()), format!("light `{}`: ambient takes only intensity, directional a direction (towards the light), positional a position", l.kind.get_ref()))
                }
                (other, _, _) => return cx.err(Some(l.kind.span()), format!("light type `{other}`: expected ambient, directional or positional")),
            };
            lights.push(light);
        }
        // Objects.
        let mut objects = Vec::new();
        let mut warnings = Vec::new();
        for o in &f.object {
            let name = o.mesh.get_ref().clone();
            let mut mesh = match name.strip_prefix("builtin:") {
                Some(b) => match mesh::builtin(b) {
                    Some(m) => m,
                    None => {
                        return cx.err(
                            Some(o.mesh.span()),
                            format!(
                            "unknown built-in mesh `{name}` (bunny, teapot, plane, cube, sphere)"
                        ),
                        )
                    }
                },
                None => {
                    let path: PathBuf = dir.join(&name);
                    if !path.exists() {
                        return cx.err(
                            Some(o.mesh.span()),
                            format!("mesh file `{}` not found", path.display()),
                        );
                    }
                    mesh::load(&path)?
                }
            };
            warnings.append(&mut mesh.warnings);
            // Model matrix T·Rz·Ry·Rx·S.
            let s = match o.scale.as_ref().map(|s| *s.get_ref()) {
                None => [1.0; 3],
                Some(ScaleSpec::Uniform(x)) => [x; 3],
                Some(ScaleSpec::Axes(v)) => v,
            };
            let all = [o.translate, o.rotate, s];
            if all.iter().flatten().any(|x| !x.is_finite()) {
                return cx.err(
                    Some(o.mesh.span()),
                    "object transform: translate, rotate and scale must be finite",
                );
            }
            let m = [
                translate(o.translate),
                rotate_axis(o.rotate[2], 2),
                rotate_axis(o.rotate[1], 1),
                rotate_axis(o.rotate[0], 0),
                scaling(s),
            ]
            .iter()
            .fold(math::identity(), |acc, x| mul(&acc, x));
            let Some(nm) = normal_matrix(&m) else {
                return cx.err(
                    o.scale.as_ref().map(|s| s.span()).or(Some(o.mesh.span())),
                    "object scale: a zero scale flattens the mesh (singular transform)",
                );
            };
            for p in &mut mesh.positions {
                *p = mul_point(&m, *p);
            }
            for n in &mut mesh.normals {
                *n = math::normalize(mul3(&nm, *n)).unwrap_or([0.0, 0.0, 1.0]);
            }
            // A determinant < 0 mirrors the mesh: keep its triangles counter-clockwise outside.
            let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
            if det < 0.0 {
                for t in &mut mesh.triangles {
                    t.p.swap(1, 2);
                    t.n.swap(1, 2);
                }
            }
            if let Some(mat) = &o.material {
                let mm = *mat.m.get_ref();
                if !(mm.is_finite() && (0.0..=1023.0).contains(&mm) && mm.fract() == 0.0) {
                    return cx.err(
                        Some(mat.m.span()),
                        format!("material.m {mm}: must be an integer in [0, 1023]"),
                    );
                }
                let material = Material {
                    ka: cx.unit_rgb(&mat.ka, "material.ka")?,
                    kd: cx.unit_rgb(&mat.kd, "material.kd")?,
                    ks: cx.unit_rgb(&mat.ks, "material.ks")?,
                    m: mm,
                };
                mesh.materials = vec![material];
                for t in &mut mesh.triangles {
                    t.material = 0;
                }
            }
            objects.push(Object {
                name,
                mesh,
                casts_shadows: o.casts_shadows,
            });
        }
        Ok(Scene {
            camera,
            image,
            shading,
            lights,
            objects,
            warnings,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MIN: &str = "[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\n[image]\nwidth = 64\nheight = 48\n[[object]]\nmesh = \"builtin:cube\"\n";

    fn parse(t: &str) -> Result<Scene, SceneError> {
        Scene::parse(t, "t.toml", Path::new("."))
    }

    #[test]
    fn minimal_scene_and_demo_parse() {
        let s = parse(MIN).unwrap();
        assert_eq!(
            (s.image.width, s.image.height, s.image.samples),
            (64, 48, 16)
        );
        let d = Scene::demo().unwrap();
        assert!(d.objects.len() >= 3);
    }

    #[test]
    fn errors_name_file_line_and_cause() {
        let e = parse(&MIN.replace("height = 48", "height = 48\nbogus = 1")).unwrap_err();
        assert_eq!(e.line, Some(7), "{e}");
        assert!(e.message.contains("bogus"), "{e}");
        let e = parse(&MIN.replace("width = 64", "width = \"wide\"")).unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
        let e = parse(&MIN.replace("width = 64", "width = 0")).unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
        let e = parse(&MIN.replace("width = 64", "width = 100000000")).unwrap_err();
        assert!(e.message.contains("16384"), "{e}");
        let e = parse(&MIN.replace("builtin:cube", "missing.obj")).unwrap_err();
        assert_eq!(e.line, Some(8), "{e}");
        assert!(e.message.contains("not found"), "{e}");
        let e = parse(&format!("{MIN}scale = 0.0\n")).unwrap_err();
        assert!(e.message.contains("zero scale"), "{e}");
        let e = parse(&format!(
            "{MIN}[[light]]\ntype = \"spot\"\nintensity = [1, 1, 1]\n"
        ))
        .unwrap_err();
        assert_eq!(e.line, Some(10), "{e}");
        assert!(e.to_string().starts_with("t.toml:10: "), "{e}");
    }
}
