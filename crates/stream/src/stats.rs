//! Counters of a stream: how many of each command, and the objects per pixel that size the
//! pipeline (section 4, Table 5: `o`, the average number of objects per pixel, and `M`, the
//! pixels per frame).

use crate::command::{Command, Object, Stream};
use std::fmt;

/// Counts of a stream, built at once with [`StreamStats::of`] or command by command with
/// [`StreamStats::add`] while streaming. The per-pixel maxima and `pixels_covered` are kept up to
/// date at every object, so the counts are complete after any command.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct StreamStats {
    pub frames: u64,
    pub scanlines: u64,
    pub pixels: u64,
    pub surfaces: u64,
    /// Shadow polygons, `shadow_opens + shadow_closes`.
    pub shadows: u64,
    pub shadow_opens: u64,
    pub shadow_closes: u64,
    pub defines: u64,
    pub redefines: u64,
    pub deletes: u64,
    pub max_surfaces_per_pixel: u64,
    pub max_shadows_per_pixel: u64,
    pub max_objects_per_pixel: u64,
    /// Pixels with at least one surface.
    pub pixels_covered: u64,
    /// Objects of the current pixel so far; objects outside any pixel (which no reader lets
    /// through) count in the totals only.
    pixel_surfaces: u64,
    pixel_shadows: u64,
    in_pixel: bool,
}

/// `n / d`, 0 for no pixels.
fn mean(n: u64, d: u64) -> f64 {
    if d == 0 {
        0.0
    } else {
        n as f64 / d as f64
    }
}

impl StreamStats {
    pub fn new() -> StreamStats {
        StreamStats::default()
    }

    pub fn of(s: &Stream) -> StreamStats {
        let mut st = StreamStats::new();
        for c in &s.commands {
            st.add(c);
        }
        st
    }

    /// Count one more command.
    pub fn add(&mut self, c: &Command) {
        match c {
            Command::Define { .. } => self.defines += 1,
            Command::Redefine { .. } => self.redefines += 1,
            Command::Delete { .. } => self.deletes += 1,
            Command::NewFrame => {
                self.frames += 1;
                self.in_pixel = false;
            }
            Command::NewScanline => {
                self.scanlines += 1;
                self.in_pixel = false;
            }
            Command::NewPixel => {
                self.pixels += 1;
                self.in_pixel = true;
                self.pixel_surfaces = 0;
                self.pixel_shadows = 0;
            }
            Command::Object(o) => {
                match o {
                    Object::Surface(_) => self.surfaces += 1,
                    Object::Shadow(s) => {
                        self.shadows += 1;
                        if s.opens {
                            self.shadow_opens += 1;
                        } else {
                            self.shadow_closes += 1;
                        }
                    }
                }
                if self.in_pixel {
                    match o {
                        Object::Surface(_) => {
                            self.pixel_surfaces += 1;
                            // The pixel's first surface makes it covered.
                            if self.pixel_surfaces == 1 {
                                self.pixels_covered += 1;
                            }
                        }
                        Object::Shadow(_) => self.pixel_shadows += 1,
                    }
                    self.max_surfaces_per_pixel =
                        self.max_surfaces_per_pixel.max(self.pixel_surfaces);
                    self.max_shadows_per_pixel = self.max_shadows_per_pixel.max(self.pixel_shadows);
                    self.max_objects_per_pixel = self
                        .max_objects_per_pixel
                        .max(self.pixel_surfaces + self.pixel_shadows);
                }
            }
        }
    }

    /// Objects of every kind: surfaces and shadow polygons.
    pub fn objects(&self) -> u64 {
        self.surfaces + self.shadows
    }

    /// Surfaces per pixel, over all pixels including empty ones.
    pub fn mean_surfaces_per_pixel(&self) -> f64 {
        mean(self.surfaces, self.pixels)
    }

    /// Shadow polygons per pixel, over all pixels.
    pub fn mean_shadows_per_pixel(&self) -> f64 {
        mean(self.shadows, self.pixels)
    }

    /// Table 5's `o`: objects per pixel, over all pixels.
    pub fn mean_objects_per_pixel(&self) -> f64 {
        mean(self.objects(), self.pixels)
    }

    /// The counts as one JSON object (keys as the field names, means as numbers).
    pub fn to_json(&self) -> String {
        let ints = [
            ("frames", self.frames),
            ("scanlines", self.scanlines),
            ("pixels", self.pixels),
            ("pixels_covered", self.pixels_covered),
            ("surfaces", self.surfaces),
            ("shadows", self.shadows),
            ("shadow_opens", self.shadow_opens),
            ("shadow_closes", self.shadow_closes),
            ("objects", self.objects()),
            ("defines", self.defines),
            ("redefines", self.redefines),
            ("deletes", self.deletes),
            ("max_surfaces_per_pixel", self.max_surfaces_per_pixel),
            ("max_shadows_per_pixel", self.max_shadows_per_pixel),
            ("max_objects_per_pixel", self.max_objects_per_pixel),
        ];
        let floats = [
            ("mean_surfaces_per_pixel", self.mean_surfaces_per_pixel()),
            ("mean_shadows_per_pixel", self.mean_shadows_per_pixel()),
            ("mean_objects_per_pixel", self.mean_objects_per_pixel()),
        ];
        // Means are finite (0 for no pixels), and f64's Display is a valid JSON number.
        let fields: Vec<String> = ints
            .iter()
            .map(|(k, v)| format!("\"{k}\": {v}"))
            .chain(floats.iter().map(|(k, v)| format!("\"{k}\": {v}")))
            .collect();
        format!("{{{}}}", fields.join(", "))
    }
}

impl fmt::Display for StreamStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let row = |f: &mut fmt::Formatter<'_>, k: &str, v: u64| writeln!(f, "{k:<20} {v:>12}");
        row(f, "frames", self.frames)?;
        row(f, "scanlines", self.scanlines)?;
        row(f, "pixels", self.pixels)?;
        row(f, "pixels covered", self.pixels_covered)?;
        row(f, "surfaces", self.surfaces)?;
        row(f, "shadow polygons", self.shadows)?;
        row(f, "  opens", self.shadow_opens)?;
        row(f, "  closes", self.shadow_closes)?;
        row(f, "defines", self.defines)?;
        row(f, "redefines", self.redefines)?;
        row(f, "deletes", self.deletes)?;
        writeln!(f, "{:<20} {:>12} {:>8}", "per pixel", "mean", "max")?;
        let per = |f: &mut fmt::Formatter<'_>, k: &str, m: f64, x: u64| {
            writeln!(f, "{k:<20} {m:>12.3} {x:>8}")
        };
        per(
            f,
            "  surfaces",
            self.mean_surfaces_per_pixel(),
            self.max_surfaces_per_pixel,
        )?;
        per(
            f,
            "  shadow polygons",
            self.mean_shadows_per_pixel(),
            self.max_shadows_per_pixel,
        )?;
        per(
            f,
            "  objects (o)",
            self.mean_objects_per_pixel(),
            self.max_objects_per_pixel,
        )
    }
}
