//! The explorer's JSON API, without HTTP: a [`View`] (what the page's controls set) made into
//! a scene, a profile and a frame, and each answer the page asks for (docs/explore.md).
//!
//! A view becomes a scene by editing the scene file's own TOML (camera, image, shading, the
//! lights left on) and parsing that text with the scene loader, so that the scene file the page
//! exports (`/api/export`) renders in `proof render` to the same bytes as the page's frame.

use proof_fixed::Profile;
use proof_render::{Frame, Options, PixelTrace, ShadowWorld, TracedObject};
use proof_scene::{Scene, ShadingChoice};
use proof_stream::{Stream, WorldLight};
use proof_timing::{simulate, table5, CostInput, SimConfig};
use serde::Deserialize;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The largest side of a frame the page may ask for (the page shows 512×512 by default).
pub const MAX_SIDE: u32 = 2048;

/// Why a request was refused: its message goes to the page as `{"error": ...}`.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Refused(pub String);

fn refuse<T>(m: impl Into<String>) -> Result<T, Refused> {
    Err(Refused(m.into()))
}

/// What the page's controls set.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct View {
    pub eye: [f64; 3],
    pub target: [f64; 3],
    pub up: [f64; 3],
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    /// `exact`, `simple`, `float` or `gouraud`.
    pub choice: String,
    /// `box`, `tent` or `mitchell`.
    pub filter: String,
    pub perspective: bool,
    pub shadows: bool,
    /// `printed` or `half`.
    pub highlight: String,
    /// `infinite` or `local` (past the paper: docs/shading.md).
    #[serde(default = "infinite")]
    pub viewer: String,
    /// A built-in profile's name, or a profile file inside the scene's folder.
    pub profile: String,
    /// A profile's TOML text edited in the page (instead of `profile`).
    #[serde(default)]
    pub custom_profile: Option<String>,
    /// Per light of the scene file, in its order: on or off.
    pub lights: Vec<bool>,
    /// Per light of the scene file, in its order: its values (empty: the file's).
    #[serde(default)]
    pub light_values: Vec<LightValues>,
}

fn infinite() -> String {
    "infinite".into()
}

/// A light's values as the page edits them (the scene loader checks them).
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct LightValues {
    pub intensity: [f64; 3],
    /// Directional lights: towards the light; spot lights: the direction they shine along.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 3]>,
    /// Positional lights.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<[f64; 3]>,
}

impl LightValues {
    fn of(l: &WorldLight) -> LightValues {
        match *l {
            WorldLight::Ambient { intensity } => LightValues {
                intensity,
                direction: None,
                position: None,
            },
            WorldLight::Directional {
                direction,
                intensity,
            } => LightValues {
                intensity,
                direction: Some(direction),
                position: None,
            },
            // A spot light's direction is the one it shines along.
            WorldLight::Positional {
                position,
                intensity,
                spot,
                ..
            } => LightValues {
                intensity,
                direction: spot.map(|s| s.direction),
                position: Some(position),
            },
        }
    }
}

/// The scene the explorer serves: its TOML text and the folder its meshes are read from.
pub struct Explorer {
    /// The scene file's name as printed in errors.
    pub file: String,
    pub text: String,
    /// The scene's folder (canonical); meshes and profile files are read only from inside it.
    pub dir: PathBuf,
    /// The scene as its file says.
    pub scene: Scene,
    /// The last scene parsed at the file's camera, by its text ([`Explorer::scene`]).
    cache: Mutex<Option<(String, Scene)>>,
    /// The shadow world of the last scene framed with shadows, by the same text: the views
    /// of one scene differ in their cameras alone, which play no part in it.
    world: Mutex<Option<(String, Arc<ShadowWorld>)>>,
}

impl Explorer {
    /// The scene file `path`, or the built-in demo.
    pub fn open(path: Option<&Path>) -> Result<Explorer, Refused> {
        let (file, text, dir) = match path {
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .map_err(|e| Refused(format!("{}: cannot read: {e}", p.display())))?;
                let dir = p.parent().map(Path::to_path_buf).unwrap_or_default();
                let dir = if dir.as_os_str().is_empty() {
                    PathBuf::from(".")
                } else {
                    dir
                };
                (p.display().to_string(), text, dir)
            }
            None => (
                "builtin:demo.toml".to_string(),
                proof_scene::DEMO.to_string(),
                PathBuf::from("."),
            ),
        };
        let dir = dir
            .canonicalize()
            .map_err(|e| Refused(format!("{}: {e}", dir.display())))?;
        let scene = Scene::parse(&text, &file, &dir).map_err(|e| Refused(e.to_string()))?;
        Ok(Explorer {
            file,
            text,
            dir,
            scene,
            cache: Mutex::new(None),
            world: Mutex::new(None),
        })
    }

    /// The view of the scene file as it is (the page's starting state), at `side`×`side` or
    /// less (the file's aspect kept) with at most 4 subsamples.
    pub fn initial_view(&self, side: u32) -> View {
        let s = &self.scene;
        let (w, h) = (s.image.width as f64, s.image.height as f64);
        let k = (side as f64 / w.max(h)).min(1.0);
        View {
            eye: s.camera.eye,
            target: s.camera.target,
            up: s.camera.up,
            width: ((w * k).round() as u32).max(1),
            height: ((h * k).round() as u32).max(1),
            samples: s.image.samples.min(4),
            choice: s.shading.choice.name().into(),
            filter: filter_name(s.image.filter).into(),
            perspective: s.shading.interpolation == proof_scene::Interpolation::Perspective,
            shadows: true,
            highlight: s.shading.highlight.name().into(),
            viewer: s.shading.viewer.name().into(),
            profile: s.shading.profile.clone(),
            custom_profile: None,
            lights: vec![true; s.lights.len()],
            light_values: s.lights.iter().map(LightValues::of).collect(),
        }
    }

    /// `GET /api/scene`: the scene's lights, the built-in profiles' texts and the first view.
    pub fn describe(&self) -> Value {
        let lights: Vec<Value> = self
            .scene
            .lights
            .iter()
            .map(|l| match *l {
                WorldLight::Ambient { intensity } => {
                    json!({"kind": "ambient", "intensity": intensity})
                }
                WorldLight::Directional {
                    direction,
                    intensity,
                } => {
                    json!({"kind": "directional", "direction": direction, "intensity": intensity})
                }
                WorldLight::Positional {
                    position,
                    intensity,
                    spot,
                    ..
                } => {
                    let kind = if spot.is_some() { "spot" } else { "positional" };
                    json!({"kind": kind, "position": position, "intensity": intensity})
                }
            })
            .collect();
        let profiles: Vec<Value> = proof_fixed::profile::BUILTIN
            .iter()
            .map(|(n, t)| json!({"name": n, "text": t}))
            .collect();
        let v = self.initial_view(512);
        json!({
            "file": self.file,
            "lights": lights,
            "profiles": profiles,
            "view": view_json(&v),
        })
    }

    /// The scene file's text with the view's settings: what `/api/export` hands out and what
    /// every frame is made from.
    pub fn scene_text(&self, v: &View) -> Result<String, Refused> {
        // 1. The values the scene loader does not check itself.
        if v.lights.len() != self.scene.lights.len() {
            return refuse(format!(
                "the view names {} lights; the scene has {}",
                v.lights.len(),
                self.scene.lights.len()
            ));
        }
        if !v.light_values.is_empty() && v.light_values.len() != self.scene.lights.len() {
            return refuse(format!(
                "the view gives values of {} lights; the scene has {}",
                v.light_values.len(),
                self.scene.lights.len()
            ));
        }
        if !(1..=MAX_SIDE).contains(&v.width) || !(1..=MAX_SIDE).contains(&v.height) {
            return refuse(format!(
                "image {}x{}: each side must lie in [1, {MAX_SIDE}] in the explorer",
                v.width, v.height
            ));
        }
        // 2. The file's tables, edited.
        let mut doc: toml::Table = self
            .text
            .parse()
            .map_err(|e| Refused(format!("{}: {e}", self.file)))?;
        let arr =
            |x: [f64; 3]| toml::Value::Array(x.iter().map(|&c| toml::Value::Float(c)).collect());
        let table = |doc: &mut toml::Table, key: &str| -> Result<toml::Table, Refused> {
            match doc.remove(key) {
                None => Ok(toml::Table::new()),
                Some(toml::Value::Table(t)) => Ok(t),
                Some(_) => refuse(format!("{}: `{key}` is not a table", self.file)),
            }
        };
        let mut camera = table(&mut doc, "camera")?;
        camera.insert("eye".into(), arr(v.eye));
        camera.insert("target".into(), arr(v.target));
        camera.insert("up".into(), arr(v.up));
        doc.insert("camera".into(), toml::Value::Table(camera));
        let mut image = table(&mut doc, "image")?;
        image.insert("width".into(), toml::Value::Integer(v.width as i64));
        image.insert("height".into(), toml::Value::Integer(v.height as i64));
        image.insert("samples".into(), toml::Value::Integer(v.samples as i64));
        image.insert("filter".into(), toml::Value::String(v.filter.clone()));
        // The page shows sRGB 8-bit PNGs.
        image.insert("encoding".into(), toml::Value::String("srgb8".into()));
        doc.insert("image".into(), toml::Value::Table(image));
        let mut shading = table(&mut doc, "shading")?;
        shading.insert("choice".into(), toml::Value::String(v.choice.clone()));
        let interpolation = if v.perspective {
            "perspective"
        } else {
            "linear"
        };
        shading.insert(
            "interpolation".into(),
            toml::Value::String(interpolation.into()),
        );
        shading.insert("highlight".into(), toml::Value::String(v.highlight.clone()));
        shading.insert("viewer".into(), toml::Value::String(v.viewer.clone()));
        let profile = if v.custom_profile.is_some() {
            "custom.toml".to_string()
        } else {
            v.profile.clone()
        };
        shading.insert("profile".into(), toml::Value::String(profile));
        doc.insert("shading".into(), toml::Value::Table(shading));
        if let Some(toml::Value::Array(lights)) = doc.remove("light") {
            let on: Vec<toml::Value> = lights
                .into_iter()
                .enumerate()
                .zip(&v.lights)
                .filter(|(_, &on)| on)
                .map(|((i, mut l), _)| {
                    // The page's values where it gives them; a key the light lacks stays
                    // absent (the loader names a wrong one).
                    if let (Some(e), toml::Value::Table(t)) = (v.light_values.get(i), &mut l) {
                        t.insert("intensity".into(), arr(e.intensity));
                        for (key, val) in [("direction", e.direction), ("position", e.position)] {
                            if let Some(x) = val {
                                t.insert(key.into(), arr(x));
                            }
                        }
                    }
                    l
                })
                .collect();
            doc.insert("light".into(), toml::Value::Array(on));
        }
        let objects = doc.remove("object");
        if let Some(o) = objects {
            // Objects last: toml writes an array of tables after the plain tables anyway.
            doc.insert("object".into(), o);
        }
        toml::to_string(&doc).map_err(|e| Refused(format!("writing the scene: {e}")))
    }

    /// The view's scene (through the scene loader: its messages on a bad value).
    ///
    /// The loader only stores the camera, so the scene of the view's other settings is parsed
    /// once (meshes, transforms: a tenth of a 512×512 frame) and a moved camera is set on a
    /// copy, checked as the loader checks it; a camera it would refuse goes through the loader
    /// for its message.
    pub fn scene(&self, v: &View) -> Result<Scene, Refused> {
        self.scene_keyed(v).map(|(scene, _)| scene)
    }

    /// `scene`, and the text at the file's camera it was parsed from where it is that scene
    /// at the view's camera (`None`: parsed from the view's own text).
    fn scene_keyed(&self, v: &View) -> Result<(Scene, Option<String>), Refused> {
        // 1. The scene at the file's camera, from the cache or the loader.
        let file = &self.scene.camera;
        let mut at_file = v.clone();
        (at_file.eye, at_file.target, at_file.up) = (file.eye, file.target, file.up);
        let key = self.scene_text(&at_file)?;
        let cached = {
            let c = self.cache.lock().unwrap_or_else(|e| e.into_inner());
            c.as_ref()
                .filter(|(k, _)| *k == key)
                .map(|(_, s)| s.clone())
        };
        let mut scene = match cached {
            Some(s) => s,
            None => {
                let s = Scene::parse(&key, &self.file, &self.dir)
                    .map_err(|e| Refused(e.to_string()))?;
                *self.cache.lock().unwrap_or_else(|e| e.into_inner()) =
                    Some((key.clone(), s.clone()));
                s
            }
        };
        // 2. The view's camera where the loader takes it.
        let finite = [v.eye, v.target, v.up]
            .iter()
            .flatten()
            .all(|x| x.is_finite());
        if finite && proof_scene::math::look_at(v.eye, v.target, v.up).is_some() {
            (scene.camera.eye, scene.camera.target, scene.camera.up) = (v.eye, v.target, v.up);
            return Ok((scene, Some(key)));
        }
        let text = self.scene_text(v)?;
        let scene =
            Scene::parse(&text, &self.file, &self.dir).map_err(|e| Refused(e.to_string()))?;
        Ok((scene, None))
    }

    /// The view's scene (`scene`) and, where the view casts shadows, its shadow world: the
    /// last one made where only the camera differs, or made anew (and kept).
    pub fn scene_and_world(&self, v: &View) -> Result<(Scene, Option<Arc<ShadowWorld>>), Refused> {
        let (scene, key) = self.scene_keyed(v)?;
        let Some(key) = key.filter(|_| v.shadows) else {
            return Ok((scene, None));
        };
        let kept = {
            let w = self.world.lock().unwrap_or_else(|e| e.into_inner());
            w.as_ref()
                .filter(|(k, _)| *k == key)
                .map(|(_, w)| w.clone())
        };
        let world = kept.unwrap_or_else(|| {
            let made = Arc::new(ShadowWorld::new(&scene));
            *self.world.lock().unwrap_or_else(|e| e.into_inner()) = Some((key, made.clone()));
            made
        });
        Ok((scene, Some(world)))
    }

    /// The view's profile: the page's own text (refused with the TOML loader's message), a
    /// built-in one, or a file inside the scene's folder.
    pub fn profile(&self, v: &View) -> Result<Profile, Refused> {
        if let Some(text) = &v.custom_profile {
            return Profile::parse(text, "custom.toml").map_err(|e| Refused(e.to_string()));
        }
        if proof_fixed::profile::BUILTIN
            .iter()
            .any(|(n, _)| *n == v.profile)
        {
            return Profile::load(&v.profile).map_err(|e| Refused(e.to_string()));
        }
        let path = self.inside(&v.profile)?;
        let text =
            std::fs::read_to_string(&path).map_err(|e| Refused(format!("{}: {e}", v.profile)))?;
        Profile::parse(&text, &v.profile).map_err(|e| Refused(e.to_string()))
    }

    /// `name` resolved in the scene's folder; refused where it leaves the folder.
    pub fn inside(&self, name: &str) -> Result<PathBuf, Refused> {
        let leaves = || Refused(format!("`{name}`: the path leaves the scene's folder"));
        let p = Path::new(name);
        if p.is_absolute()
            || p.components()
                .any(|c| matches!(c, std::path::Component::ParentDir))
        {
            return Err(leaves());
        }
        let full = self.dir.join(p);
        // A link inside the folder may still point out of it.
        let real = full
            .canonicalize()
            .map_err(|e| Refused(format!("`{name}`: {e}")))?;
        if !real.starts_with(&self.dir) {
            return Err(leaves());
        }
        Ok(real)
    }

    /// The view's frame, set up.
    pub fn frame(&self, v: &View) -> Result<(Scene, Frame), Refused> {
        let (scene, world) = self.scene_and_world(v)?;
        let profile = self.profile(v)?;
        let frame = Frame::with_world(&scene, &profile, v.shadows, world.as_deref())
            .map_err(|e| Refused(e.to_string()))?;
        Ok((scene, frame))
    }

    /// `POST /api/frame`: the view's image as the PNG `proof render` writes (sRGB 8-bit).
    pub fn png(&self, v: &View) -> Result<Vec<u8>, Refused> {
        let (scene, frame) = self.frame(v)?;
        let r = frame
            .render(Options::default(), &|| {})
            .map_err(|e| Refused(e.to_string()))?;
        encode(&r.image, scene.image.width, scene.image.height)
    }

    /// `POST /api/pixel`: pixel `x,y`'s trace (what `--pixel` prints, and its parts).
    pub fn pixel(&self, v: &View, x: u32, y: u32) -> Result<Value, Refused> {
        if x >= v.width || y >= v.height {
            return refuse(format!(
                "pixel {x},{y} lies outside the {}x{} image",
                v.width, v.height
            ));
        }
        let (_, frame) = self.frame(v)?;
        let t = frame.trace(x, y).map_err(|e| Refused(e.to_string()))?;
        Ok(trace_json(&t))
    }

    /// `POST /api/export`: the scene file of the view and the `proof render` command that
    /// renders it to the page's bytes.
    pub fn export(&self, v: &View) -> Result<Value, Refused> {
        let text = self.scene_text(v)?;
        let mut args = vec!["render".to_string(), "view.toml".into()];
        if !v.shadows {
            args.push("--no-shadows".into());
        }
        args.extend(["-o".into(), "view.png".into()]);
        Ok(json!({
            "toml": text,
            "args": args,
            "note": if v.custom_profile.is_some() {
                "save the custom profile as custom.toml beside view.toml, in the scene's folder"
            } else {
                "save view.toml in the scene's folder (its mesh paths are relative to it)"
            },
        }))
    }

    /// `POST /api/map`: a map of the view as a PNG and its legend.
    pub fn map(
        &self,
        v: &View,
        kind: &str,
        other: Option<&str>,
    ) -> Result<(Vec<u8>, Value), Refused> {
        let (w, h) = (v.width, v.height);
        let (values, unit, label): (Vec<f32>, &str, String) = match kind {
            "error" | "objects" | "saturations" => {
                // The golden model of the view's processor version (exact unless `simple`).
                let mut exact = v.clone();
                if exact.choice != "simple" {
                    exact.choice = "exact".into();
                }
                let (_, frame) = self.frame(&exact)?;
                let maps = frame.maps().map_err(|e| Refused(e.to_string()))?;
                match kind {
                    "error" => (
                        maps.error_lsb,
                        "LSB",
                        format!(
                            "|{} - f64 reference|, largest over the pixel surfaces and channels",
                            exact.choice
                        ),
                    ),
                    "objects" => (
                        maps.objects.iter().map(|&o| o as f32).collect(),
                        "objects",
                        "o: surfaces and shadow polygons in the pixel's list".into(),
                    ),
                    _ => (
                        maps.saturations.iter().map(|&o| o as f32).collect(),
                        "saturations",
                        "saturations counted by the golden processors".into(),
                    ),
                }
            }
            "difference" => {
                let b = other.unwrap_or("float");
                let mut vb = v.clone();
                vb.choice = b.into();
                let a = self.linear(v)?;
                let bb = self.linear(&vb)?;
                let d = a
                    .iter()
                    .zip(&bb)
                    .map(|(p, q)| {
                        (0..3).map(|c| (p[c] - q[c]).abs()).fold(0.0f32, f32::max) * 255.0
                    })
                    .collect();
                (
                    d,
                    "1/255",
                    format!("|{} - {b}|, largest channel, linear, in 1/255", v.choice),
                )
            }
            _ => {
                return refuse(format!(
                    "map `{kind}`: expected error, objects, saturations or difference"
                ))
            }
        };
        let max = values.iter().copied().fold(0.0f32, f32::max);
        let pixels: Vec<[u8; 3]> = values
            .iter()
            .map(|&x| ramp(if max > 0.0 { x / max } else { 0.0 }))
            .collect();
        let mut out = Vec::new();
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(pixels.as_flattened(), w, h, image::ExtendedColorType::Rgb8)
            .map_err(|e| Refused(format!("map PNG: {e}")))?;
        let stops: Vec<Value> = (0..=8).map(|i| json!(ramp(i as f32 / 8.0))).collect();
        let mean = values.iter().map(|&x| x as f64).sum::<f64>() / values.len().max(1) as f64;
        Ok((
            out,
            json!({"kind": kind, "label": label, "unit": unit, "min": 0, "max": max, "mean": mean, "stops": stops}),
        ))
    }

    /// The view's image in linear RGB.
    fn linear(&self, v: &View) -> Result<Vec<[f32; 3]>, Refused> {
        let (_, frame) = self.frame(v)?;
        Ok(frame
            .render(Options::default(), &|| {})
            .map_err(|e| Refused(e.to_string()))?
            .image)
    }

    /// `POST /api/cost`: Table 5 for the view's configuration (section 4) and the frame
    /// measured by the cycle-accurate timing model on one pipeline.
    pub fn cost(&self, v: &View) -> Result<Value, Refused> {
        // 1. The frame's stream.
        let (scene, frame) = self.frame(v)?;
        let r = frame
            .render(
                Options {
                    golden: false,
                    record: true,
                },
                &|| {},
            )
            .map_err(|e| Refused(e.to_string()))?;
        let stream = Stream {
            header: frame.header().clone(),
            commands: r.commands,
        };
        // 2. The timing model on it.
        let timing = &frame.profile().timing;
        let report =
            simulate(&stream, timing, &SimConfig::default()).map_err(|e| Refused(e.to_string()))?;
        let fr = report
            .frames
            .last()
            .ok_or_else(|| Refused("the stream has no frame".into()))?;
        let utilisation: Vec<f64> = (0..report.processors)
            .map(|i| {
                let s = fr.processor_total(i);
                let all = (s.busy + s.stalled + s.idle).max(1);
                s.busy as f64 / all as f64
            })
            .collect();
        // 3. Table 5 with the frame's M, R, P, S and o, the lights as the timing model
        // counted them in the stream.
        let (dir, pos, spot) = fr.lights;
        let pixels = scene.image.width as f64 * scene.image.height as f64;
        let objects = (r.stats.surfaces + r.stats.shadows) as f64 / pixels.max(1.0);
        let input = CostInput {
            pixels,
            fps: 30.0,
            directional: dir,
            positional: pos,
            spot,
            local_viewer: fr.local_viewer,
            objects,
            clock_mhz: timing.clock_mhz,
            version: frame.header().processor,
        };
        let t5 = table5(&input, timing).map_err(|e| Refused(e.to_string()))?;
        Ok(json!({
            "table5": {
                "M": pixels, "fps": 30, "R": dir, "P": pos, "S": spot, "o": objects,
                "clock_mhz": timing.clock_mhz,
                "version": frame.header().processor.name(),
                "cycle_ns": t5.cycle_ns,
                "pixel_formula": t5.pixel_formula(),
                "pixel_ns": t5.pixel_ns,
                "throughput_ns": t5.throughput_ns,
                "due_ns": t5.due_ns,
                "pipelines_exact": t5.pipelines_exact,
                "pipelines_min": t5.pipelines_min,
                "processors_per_pipeline": t5.processors_per_pipeline,
                "processors_min": t5.processors_min,
            },
            "measured": {
                "pipelines": 1,
                "processors": report.processors,
                "cycles": fr.cycles,
                "frame_ms": fr.cycles as f64 / timing.clock_mhz / 1000.0,
                "pixels": fr.pixels,
                "objects_mean": fr.objects_mean(),
                "pixel_time_mean": fr.pixel_time.mean(),
                "pixel_time_max": fr.pixel_time.max,
                "utilisation": utilisation,
            }
        }))
    }
}

/// The PNG `proof render` writes for an sRGB 8-bit scene.
pub fn encode(image: &[[f32; 3]], w: u32, h: u32) -> Result<Vec<u8>, Refused> {
    let mut out = Vec::new();
    proof_filter::encode_png(image, w, h, proof_filter::Encoding::Srgb8, &mut out)
        .map_err(|e| Refused(format!("PNG encoding: {e}")))?;
    Ok(out)
}

use image::ImageEncoder;

/// The maps' colour ramp (dark blue → teal → yellow), `t` in [0, 1].
pub fn ramp(t: f32) -> [u8; 3] {
    const STOPS: [[f32; 3]; 5] = [
        [13.0, 8.0, 135.0],
        [84.0, 2.0, 163.0],
        [33.0, 145.0, 140.0],
        [180.0, 222.0, 44.0],
        [253.0, 231.0, 37.0],
    ];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [0, 1, 2].map(|c| (a[c] + (b[c] - a[c]) * f).round() as u8)
}

fn filter_name(f: proof_scene::Filter) -> &'static str {
    match f {
        proof_scene::Filter::Box => "box",
        proof_scene::Filter::Tent => "tent",
        proof_scene::Filter::Mitchell => "mitchell",
    }
}

/// A view as the page keeps it.
pub fn view_json(v: &View) -> Value {
    json!({
        "eye": v.eye, "target": v.target, "up": v.up,
        "width": v.width, "height": v.height, "samples": v.samples,
        "choice": v.choice, "filter": v.filter, "perspective": v.perspective,
        "shadows": v.shadows, "highlight": v.highlight, "viewer": v.viewer, "profile": v.profile,
        "custom_profile": v.custom_profile, "lights": v.lights,
        "light_values": v.light_values,
    })
}

/// A pixel's trace as JSON: `text` is `--pixel`'s output, `objects` its parts.
pub fn trace_json(t: &PixelTrace) -> Value {
    let objects: Vec<Value> = t
        .objects
        .iter()
        .map(|o| match o {
            TracedObject::Surface {
                depth,
                mask,
                object,
                normal,
                point,
                kd,
                m,
                steps,
                cycles,
            } => json!({
                "kind": "surface", "depth": depth, "mask": format!("{mask:#018x}"),
                "coverage": mask.count_ones(), "object": object, "N": normal, "P": point,
                "kd": kd, "m": m, "cycles": cycles,
                "steps": steps.iter().map(|s| json!({
                    "processor": s.processor, "role": format!("{:?}", s.role), "slot": s.slot,
                    "loaded": s.loaded, "counter": s.counter,
                    "i_in": s.i_in.map(|i| i.0), "i_out": s.i_out.map(|i| i.0),
                })).collect::<Vec<_>>(),
            }),
            TracedObject::Shadow {
                depth,
                light,
                opens,
                cycles,
            } => json!({"kind": "shadow", "depth": depth, "light": light, "opens": opens, "cycles": cycles}),
        })
        .collect();
    let per = t.cycles_per_processor();
    json!({
        "x": t.x, "y": t.y, "text": t.to_string(), "samples": t.samples,
        "one": 1u64 << t.intensity_bits, "objects": objects,
        "cycles_per_processor": per,
        "cycles_pixel": per.iter().copied().max().unwrap_or(0),
    })
}

/// The shading choices by name (as the scene file and `--shading` spell them).
pub fn choice_names() -> [&'static str; 4] {
    [
        ShadingChoice::Exact.name(),
        ShadingChoice::Simple.name(),
        ShadingChoice::Float.name(),
        ShadingChoice::Gouraud.name(),
    ]
}
