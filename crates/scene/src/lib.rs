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
mod overrides;
pub mod samples;

use math::{mul, mul3, mul_point, normal_matrix, rotate_axis, scaling, translate, V3};
pub use mesh::{Material, Mesh, MeshError, Triangle};
pub use overrides::{OverrideError, Overrides};
pub use proof_stream::Highlight;
use proof_stream::{WorldLight, WorldSpot};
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
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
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
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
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
    pub viewer: Viewer,
}

/// Where the eye vector `E` comes from (past the paper: docs/shading.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Viewer {
    /// The paper's constant `E`, the camera's viewing direction reversed.
    Infinite,
    /// `E = normalize(eye − P)` per object, the camera's position as the eye point.
    Local,
}

impl Viewer {
    pub fn name(self) -> &'static str {
        match self {
            Viewer::Infinite => "infinite",
            Viewer::Local => "local",
        }
    }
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
    /// Where each part came from, for messages about it after loading.
    pub origin: Origin,
}

/// The scene file and the lines of its parts (`None`: built in, or a default).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Origin {
    pub file: String,
    /// The `[[light]]` of each light, in file order.
    pub lights: Vec<Option<usize>>,
    /// The `mesh = ` of each object.
    pub objects: Vec<Option<usize>>,
    /// The `[shading] profile = ` line.
    pub profile: Option<usize>,
}

impl Origin {
    /// `file:line: ` of a message about the part an encoder's field names (`object N: ...`,
    /// `light N: ...`, where light `N` counts the lights that are not ambient from 1), or
    /// `file: ` where the part is not known.
    pub fn locate(&self, scene: &Scene, field: &str) -> String {
        let index = |prefix: &str| -> Option<usize> {
            field
                .strip_prefix(prefix)?
                .split(':')
                .next()?
                .trim()
                .parse()
                .ok()
        };
        let line = if let Some(i) = index("object ") {
            self.objects.get(i).copied().flatten()
        } else if let Some(n) = index("light ") {
            scene
                .lights
                .iter()
                .zip(&self.lights)
                .filter(|(l, _)| !matches!(l, WorldLight::Ambient { .. }))
                .nth(n.wrapping_sub(1))
                .and_then(|(_, line)| *line)
        } else {
            None
        };
        match line {
            Some(l) => format!("{}:{l}: ", self.file),
            None => format!("{}: ", self.file),
        }
    }
}

/// The largest coordinate a mesh (after its transform) or a light position may have: far past
/// any scene, and small enough that squares and cross products stay finite in f64.
pub const MAX_COORDINATE: f64 = 1e30;

/// The most lights that are not ambient: the stream's `light-pairs` is 16 bits.
pub const MAX_LIGHTS: usize = u16::MAX as usize;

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
    profile: Option<Spanned<String>>,
    highlight: Option<Spanned<String>>,
    viewer: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileLight {
    #[serde(rename = "type")]
    kind: Spanned<String>,
    intensity: Spanned<V3>,
    direction: Option<Spanned<V3>>,
    position: Option<Spanned<V3>>,
    /// Spot lights: `s` (as GL_SPOT_EXPONENT, an integer here), default 0.
    exponent: Option<Spanned<f64>>,
    /// Spot lights: the cutoff angle in degrees (as GL_SPOT_CUTOFF), default 180.
    cutoff: Option<Spanned<f64>>,
    /// Positional and spot lights: `[k_c, k_l, k_q]` (as GL_*_ATTENUATION).
    attenuation: Option<Spanned<V3>>,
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

/// The 1-based line of a byte offset, from the offsets where lines start (found once per
/// file: a scene of 65,535 lights asks for a line per light).
struct Lines(Vec<usize>);

impl Lines {
    fn new(text: &str) -> Lines {
        let starts = std::iter::once(0)
            .chain(
                text.bytes()
                    .enumerate()
                    .filter(|(_, c)| *c == b'\n')
                    .map(|(i, _)| i + 1),
            )
            .collect();
        Lines(starts)
    }

    fn of(&self, offset: usize) -> usize {
        self.0.partition_point(|&s| s <= offset)
    }
}

struct Ctx<'a> {
    lines: Lines,
    file: &'a str,
}

impl Ctx<'_> {
    fn err<T>(
        &self,
        span: Option<std::ops::Range<usize>>,
        message: impl Into<String>,
    ) -> Result<T, SceneError> {
        let line = span.filter(|s| s.end > 0).map(|s| self.lines.of(s.start));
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
        let cx = Ctx {
            lines: Lines::new(text),
            file,
        };
        // Syntax, unknown keys and wrong types: toml's message names line and column.
        let f: FileScene = toml::from_str(text).map_err(|e| SceneError {
            file: file.to_string(),
            line: e.span().map(|s| cx.lines.of(s.start)),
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
                    overrides::check_side(x)
                        .or_else(|m| cx.err(Some(v.span()), format!("image.{what} {x} {m}")))
                };
                let width = side(&i.width, "width")?;
                let height = side(&i.height, "height")?;
                let samples = match &i.samples {
                    None => 16,
                    Some(s) => {
                        let x = *s.get_ref();
                        overrides::check_samples(x).or_else(|m| {
                            cx.err(
                                Some(s.span()),
                                format!("image.samples {x} {m} (the coverage mask is 64 bits)"),
                            )
                        })?
                    }
                };
                if let Err(m) = overrides::check_frame(width, height, samples) {
                    return cx.err(Some(i.width.span()), m);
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
            viewer: Viewer::Infinite,
        };
        let mut profile_line = None;
        if let Some(s) = &f.shading {
            shading.choice = s.choice.unwrap_or(shading.choice);
            shading.interpolation = s.interpolation.unwrap_or(shading.interpolation);
            if let Some(p) = &s.profile {
                let name = p.get_ref();
                // A profile file is found beside the scene, as its meshes are.
                shading.profile = if name.contains('/') || name.ends_with(".toml") {
                    dir.join(name).display().to_string()
                } else {
                    name.clone()
                };
                profile_line = Some(cx.lines.of(p.span().start));
            }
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
            if let Some(v) = &s.viewer {
                shading.viewer = match v.get_ref().as_str() {
                    "infinite" => Viewer::Infinite,
                    "local" => Viewer::Local,
                    other => {
                        return cx.err(
                            Some(v.span()),
                            format!("shading.viewer `{other}`: expected `infinite` or `local`"),
                        )
                    }
                };
                // The printed H = (E + P_p − P)/|…| needs a constant E: a local viewer takes
                // the half vector (as OpenGL's GL_LIGHT_MODEL_LOCAL_VIEWER does).
                if shading.viewer == Viewer::Local {
                    match &s.highlight {
                        None => shading.highlight = Highlight::Half,
                        Some(h) if shading.highlight == Highlight::Printed => {
                            return cx.err(
                                Some(h.span()),
                                "shading.highlight `printed` with viewer `local`: the printed highlight vector E + P_p - P needs a constant E; a local viewer takes `half`",
                            )
                        }
                        Some(_) => {}
                    }
                }
            }
        }
        // Lights.
        let mut lights = Vec::new();
        let mut light_lines = Vec::new();
        let mut pairs = 0usize;
        for l in &f.light {
            let intensity = cx.unit_rgb(&l.intensity, "light intensity")?;
            if l.kind.get_ref() != "ambient" {
                pairs += 1;
                if pairs > MAX_LIGHTS {
                    return cx.err(
                        Some(l.kind.span()),
                        format!("light {pairs}: more than {MAX_LIGHTS} lights that are not ambient (the stream's light-pairs is 16 bits)"),
                    );
                }
            }
            let light = match (l.kind.get_ref().as_str(), &l.direction, &l.position) {
                ("ambient", None, None) => WorldLight::Ambient { intensity },
                ("directional", Some(d), None) => {
                    let mut direction = cx.finite3(d, "light direction")?;
                    if math::normalize(direction).is_none() {
                        // Huge components overflow the length: only the direction matters.
                        let big = direction.iter().fold(0.0f64, |m, c| m.max(c.abs()));
                        if big == 0.0 {
                            return cx.err(Some(d.span()), "light direction: the zero vector has no direction");
                        }
                        direction = direction.map(|c| c / big);
                    }
                    WorldLight::Directional { direction, intensity }
                }
                ("positional" | "spot", d, Some(p)) if (d.is_some()) == (l.kind.get_ref() == "spot") => {
                    let position = cx.finite3(p, "light position")?;
                    if position.iter().any(|c| c.abs() > MAX_COORDINATE) {
                        return cx.err(Some(p.span()), format!("light position {position:?}: every coordinate must lie within ±{MAX_COORDINATE:e}"));
                    }
                    let spot = match d {
                        Some(d) => {
                            let direction = cx.finite3(d, "spot direction")?;
                            if direction.iter().all(|c| *c == 0.0) {
                                return cx.err(Some(d.span()), "spot direction: the zero vector has no direction");
                            }
                            let exponent = l.exponent.as_ref().map(|e| (*e.get_ref(), e.span()));
                            let cutoff = l.cutoff.as_ref().map(|e| (*e.get_ref(), e.span()));
                            if let Some((e, span)) = exponent.clone() {
                                if !(e.is_finite() && e >= 0.0 && e.fract() == 0.0) {
                                    return cx.err(Some(span), format!("spot exponent {e}: must be a non-negative integer (docs/interpretations.md: s is an integer, as m)"));
                                }
                            }
                            if let Some((c, span)) = cutoff.clone() {
                                if !(c.is_finite() && ((0.0..=90.0).contains(&c) || c == 180.0)) {
                                    return cx.err(Some(span), format!("spot cutoff {c}: degrees in [0, 90], or 180 for no cone (as GL_SPOT_CUTOFF)"));
                                }
                            }
                            Some(WorldSpot {
                                direction,
                                exponent: exponent.map_or(0.0, |e| e.0),
                                cutoff: cutoff.map_or(180.0, |c| c.0),
                            })
                        }
                        None => {
                            if let Some(e) = l.exponent.as_ref().map(|e| e.span()).or(l.cutoff.as_ref().map(|c| c.span())) {
                                return cx.err(Some(e), "exponent and cutoff belong to a spot light (type = \"spot\")");
                            }
                            None
                        }
                    };
                    let attenuation = match &l.attenuation {
                        Some(a) => {
                            let k = cx.finite3(a, "light attenuation")?;
                            if k.iter().any(|c| *c < 0.0) || k.iter().all(|c| *c == 0.0) {
                                return cx.err(Some(a.span()), format!("light attenuation {k:?}: [k_c, k_l, k_q] must be non-negative and not all 0"));
                            }
                            Some(k)
                        }
                        None => None,
                    };
                    WorldLight::Positional { position, intensity, spot, attenuation }
                }
                ("ambient" | "directional" | "positional" | "spot", _, _) => {
                    return cx.err(Some(l.kind.span()), format!("light `{}`: ambient takes only intensity, directional a direction (towards the light), positional a position, spot a position and a direction (the one it shines along)", l.kind.get_ref()))
                }
                (other, _, _) => return cx.err(Some(l.kind.span()), format!("light type `{other}`: expected ambient, directional, positional or spot")),
            };
            if l.attenuation.is_some() && !matches!(light, WorldLight::Positional { .. }) {
                return cx.err(
                    Some(l.kind.span()),
                    "attenuation belongs to positional and spot lights",
                );
            }
            if !matches!(light, WorldLight::Positional { .. })
                && (l.exponent.is_some() || l.cutoff.is_some())
            {
                return cx.err(
                    Some(l.kind.span()),
                    "exponent and cutoff belong to a spot light (type = \"spot\")",
                );
            }
            lights.push(light);
            light_lines.push(Some(cx.lines.of(l.kind.span().start)));
        }
        // Objects.
        let mut objects = Vec::new();
        let mut object_lines = Vec::new();
        let mut warnings = Vec::new();
        // Each mesh file is loaded once (its warnings said once), however many objects use it.
        let mut loaded: std::collections::HashMap<String, Mesh> = Default::default();
        for o in &f.object {
            let name = o.mesh.get_ref().clone();
            let mut mesh = if let Some(m) = loaded.get(&name) {
                m.clone()
            } else {
                let mut m = match name.strip_prefix("builtin:") {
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
                        // A file that cannot be read is blamed on the scene line naming it.
                        mesh::load(&path).map_err(|e| {
                            match e.message.strip_prefix("cannot read: ") {
                                Some(why) if e.line.is_none() => SceneError {
                                    file: file.to_string(),
                                    line: Some(cx.lines.of(o.mesh.span().start)),
                                    message: format!("mesh file `{}`: {why}", path.display()),
                                },
                                _ => SceneError::from(e),
                            }
                        })?
                    }
                };
                warnings.append(&mut m.warnings);
                loaded.insert(name.clone(), m.clone());
                m
            };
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
            let scale_span = o.scale.as_ref().map(|s| s.span()).or(Some(o.mesh.span()));
            if s.contains(&0.0) {
                return cx.err(
                    scale_span,
                    format!(
                        "object scale {s:?}: a zero scale flattens the mesh (singular transform)"
                    ),
                );
            }
            let Some(nm) = normal_matrix(&m) else {
                return cx.err(
                    scale_span,
                    format!("object scale {s:?}: the transform cannot be inverted in f64 (each scale within about 1e-100 to 1e100)"),
                );
            };
            for p in &mut mesh.positions {
                *p = mul_point(&m, *p);
            }
            let big = mesh.positions.iter().flatten().fold(0.0f64, |m, c| {
                if c.is_nan() {
                    f64::INFINITY
                } else {
                    m.max(c.abs())
                }
            });
            if big > MAX_COORDINATE {
                return cx.err(
                    Some(o.mesh.span()),
                    format!("mesh `{name}`: a coordinate reaches {big:e} after the object's transform; every coordinate must lie within ±{MAX_COORDINATE:e}"),
                );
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
            object_lines.push(Some(cx.lines.of(o.mesh.span().start)));
        }
        Ok(Scene {
            camera,
            image,
            shading,
            lights,
            objects,
            warnings,
            origin: Origin {
                file: file.to_string(),
                lights: light_lines,
                objects: object_lines,
                profile: profile_line,
            },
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
    fn spot_lights_attenuation_and_the_local_viewer() {
        let t = format!(
            "{MIN}[shading]\nviewer = \"local\"\n[[light]]\ntype = \"spot\"\nposition = [0, 3, 0]\ndirection = [0, -1, 0]\nexponent = 8\ncutoff = 30\nattenuation = [1, 0.1, 0.01]\nintensity = [1, 1, 1]\n[[light]]\ntype = \"positional\"\nposition = [1, 1, 1]\nattenuation = [1, 0, 0.5]\nintensity = [1, 1, 1]\n"
        );
        let s = parse(&t).unwrap();
        assert_eq!(s.shading.viewer, Viewer::Local);
        // A local viewer takes the half vector when the scene names none.
        assert_eq!(s.shading.highlight, Highlight::Half);
        assert_eq!(
            s.lights[0],
            WorldLight::Positional {
                position: [0.0, 3.0, 0.0],
                intensity: [1.0; 3],
                spot: Some(WorldSpot {
                    direction: [0.0, -1.0, 0.0],
                    exponent: 8.0,
                    cutoff: 30.0
                }),
                attenuation: Some([1.0, 0.1, 0.01]),
            }
        );
        assert!(matches!(
            s.lights[1],
            WorldLight::Positional {
                spot: None,
                attenuation: Some(_),
                ..
            }
        ));
        // A spot's defaults: exponent 0, cutoff 180 (no cone).
        let t = format!("{MIN}[[light]]\ntype = \"spot\"\nposition = [0, 3, 0]\ndirection = [0, -1, 0]\nintensity = [1, 1, 1]\n");
        let s = parse(&t).unwrap();
        assert!(matches!(
            s.lights[0],
            WorldLight::Positional {
                spot: Some(WorldSpot {
                    exponent: 0.0,
                    cutoff: 180.0,
                    ..
                }),
                ..
            }
        ));
    }

    #[test]
    fn bad_spot_lights_are_refused_on_their_line() {
        let light = "[[light]]\ntype = \"spot\"\nposition = [0, 3, 0]\nintensity = [1, 1, 1]\n";
        for (extra, want, line) in [
            (
                "direction = [0, -1, 0]\ncutoff = 95\n",
                "spot cutoff 95",
                14,
            ),
            (
                "direction = [0, -1, 0]\nexponent = 2.5\n",
                "spot exponent 2.5",
                14,
            ),
            (
                "direction = [0, 0, 0]\n",
                "the zero vector has no direction",
                13,
            ),
            (
                "direction = [0, -1, 0]\nattenuation = [0, 0, 0]\n",
                "not all 0",
                14,
            ),
            (
                "direction = [0, -1, 0]\nattenuation = [1, -1, 0]\n",
                "must be non-negative",
                14,
            ),
            ("", "spot a position and a direction", 10),
        ] {
            let e = parse(&format!("{MIN}{light}{extra}")).unwrap_err();
            assert!(e.message.contains(want), "{extra}: {}", e.message);
            assert_eq!(e.line, Some(line), "{extra}: {}", e.message);
        }
        // Cone fields on a light that has no cone.
        let e = parse(&format!("{MIN}[[light]]\ntype = \"positional\"\nposition = [0, 3, 0]\ncutoff = 20\nintensity = [1, 1, 1]\n")).unwrap_err();
        assert!(
            e.message.contains("belong to a spot light"),
            "{}",
            e.message
        );
        let e = parse(&format!("{MIN}[[light]]\ntype = \"directional\"\ndirection = [0, 3, 0]\nattenuation = [1, 0, 0]\nintensity = [1, 1, 1]\n")).unwrap_err();
        assert!(
            e.message
                .contains("attenuation belongs to positional and spot lights"),
            "{}",
            e.message
        );
        // The printed highlight vector needs a constant E.
        let e = parse(&format!(
            "{MIN}[shading]\nviewer = \"local\"\nhighlight = \"printed\"\n"
        ))
        .unwrap_err();
        assert!(
            e.message.contains("a local viewer takes `half`"),
            "{}",
            e.message
        );
        let e = parse(&format!("{MIN}[shading]\nviewer = \"near\"\n")).unwrap_err();
        assert!(
            e.message.contains("expected `infinite` or `local`"),
            "{}",
            e.message
        );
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
    fn huge_numbers_are_named_for_what_they_are() {
        // A direction of huge components is a direction (its length overflowed).
        let s = parse(&format!(
            "{MIN}[[light]]\ntype = \"directional\"\ndirection = [1e308, 1e308, 0]\nintensity = [1, 1, 1]\n"
        ))
        .unwrap();
        match s.lights[0] {
            WorldLight::Directional { direction, .. } => assert_eq!(direction, [1.0, 1.0, 0.0]),
            _ => unreachable!(),
        }
        let e = parse(&format!("{MIN}scale = 1e300\n")).unwrap_err();
        assert!(e.message.contains("cannot be inverted"), "{e}");
        assert!(!e.message.contains("zero scale"), "{e}");
        let e = parse(&format!("{MIN}scale = 1e31\n")).unwrap_err();
        assert_eq!(e.line, Some(8), "{e}");
        assert!(e.message.contains("within ±1e30"), "{e}");
        let e = parse(&format!(
            "{MIN}[[light]]\ntype = \"positional\"\nposition = [1e200, 0, 0]\nintensity = [1, 1, 1]\n"
        ))
        .unwrap_err();
        assert_eq!(e.line, Some(11), "{e}");
    }

    #[test]
    fn too_many_lights_names_the_light_and_the_limit() {
        let mut t = MIN.to_string();
        for _ in 0..=MAX_LIGHTS {
            t +=
                "[[light]]\ntype = \"directional\"\ndirection = [0, 1, 0]\nintensity = [0, 0, 0]\n";
        }
        let e = parse(&t).unwrap_err();
        assert_eq!(e.line, Some(10 + 4 * MAX_LIGHTS), "{e}");
        assert!(e.message.contains("light 65536: more than 65535"), "{e}");
    }

    #[test]
    fn origin_locates_objects_lights_and_the_profile() {
        let s = parse(&format!(
            "{MIN}[shading]\nprofile = \"narrow\"\n[[light]]\ntype = \"ambient\"\nintensity = [1, 1, 1]\n[[light]]\ntype = \"positional\"\nposition = [0, 1, 0]\nintensity = [1, 1, 1]\n"
        ))
        .unwrap();
        assert_eq!(s.origin.profile, Some(10));
        assert_eq!(s.origin.locate(&s, "object 0: m"), "t.toml:8: ");
        assert_eq!(s.origin.locate(&s, "light 1: type"), "t.toml:15: ");
        assert_eq!(s.origin.locate(&s, "extent"), "t.toml: ");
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
