//! What makes a command valid for a header and profile. Every reader checks each command with
//! [`check`], so no face ever sees an out-of-range raw value or a light its processor lacks.

use crate::command::{Command, Header, LightData, Object, ProcessorVersion, Stream};
use crate::error::{Location, StreamError};
use proof_fixed::profile::Formats;
use proof_fixed::{AttenuationCoefficient, Coefficient, Dot, LightIntensity, Vector};

/// Check one command; the error says what is wrong (the reader adds where).
pub fn check(c: &Command, h: &Header, f: &Formats) -> Result<(), String> {
    match c {
        Command::Define { slot, light } | Command::Redefine { slot, light } => {
            check_slot(*slot, h, true)?;
            check_light(*slot, light, h, f)
        }
        Command::Delete { slot } => check_slot(*slot, h, true),
        Command::NewFrame | Command::NewScanline | Command::NewPixel => Ok(()),
        Command::Object(Object::Surface(s)) => {
            vector("normal N", s.normal, f)?;
            vector("point P", s.point, f)?;
            for (name, k) in [
                ("ka", s.material.ka),
                ("kd", s.material.kd),
                ("ks", s.material.ks),
            ] {
                if let Some(c) = k.iter().find(|c| !c.in_range(f)) {
                    return Err(format!(
                        "{name} raw value {} exceeds 1.0 = {}",
                        c.0,
                        Coefficient::one(f).0
                    ));
                }
            }
            if (s.material.m as u64) >= 1u64 << f.exponent_bits {
                return Err(format!(
                    "highlight exponent m = {} does not fit {} bits",
                    s.material.m, f.exponent_bits
                ));
            }
            Ok(())
        }
        Command::Object(Object::Shadow(s)) => {
            if s.light == 0 {
                return Err("shadow polygon names slot 0, the ambient processor; shadows belong to lights 1..".into());
            }
            check_slot(s.light, h, false)
        }
    }
}

fn check_slot(slot: u16, h: &Header, ambient_ok: bool) -> Result<(), String> {
    if slot > h.light_pairs || (!ambient_ok && slot == 0) {
        return Err(format!(
            "light slot {slot} does not exist: the pipeline has slots 0 (ambient) and 1..={} (light pairs)",
            h.light_pairs
        ));
    }
    Ok(())
}

fn check_light(slot: u16, l: &LightData, h: &Header, f: &Formats) -> Result<(), String> {
    match (slot, l) {
        (0, LightData::Ambient { viewer: Some(_), .. })
            if h.processor == ProcessorVersion::Simple =>
        {
            return Err("a local viewer asked of the processor without normalization (its E = eye - P must be normalized per object)".into())
        }
        (0, LightData::Ambient { .. }) => {}
        (0, other) => return Err(format!("slot 0 is the ambient processor; a {} light cannot be loaded there", other.kind())),
        (_, LightData::Ambient { .. }) => {
            return Err(format!("slot {slot} is a light pair; the ambient light belongs in slot 0"))
        }
        (_, LightData::Positional { .. }) if h.processor == ProcessorVersion::Simple => {
            return Err(format!("{} light asked of the processor without normalization (Table 3: it has ambient and directional lights only)", l.kind()))
        }
        _ => {}
    }
    if let Some(i) = l.intensity().iter().find(|i| !i.in_range(f)) {
        return Err(format!(
            "light intensity raw value {} exceeds 1.0 = {}",
            i.0,
            LightIntensity::one(f).0
        ));
    }
    match *l {
        LightData::Ambient { viewer, .. } => match viewer {
            Some(v) => vector("viewer eye point", v, f),
            None => Ok(()),
        },
        LightData::Directional {
            direction,
            highlight,
            ..
        } => {
            vector("direction L", direction, f)?;
            vector("highlight H", highlight, f)
        }
        LightData::Positional {
            position,
            eye,
            spot,
            attenuation,
            ..
        } => {
            vector("position P_p", position, f)?;
            vector("eye E", eye, f)?;
            if let Some(s) = spot {
                vector("spot direction D", s.direction, f)?;
                if (s.exponent as u64) >= 1u64 << f.exponent_bits {
                    return Err(format!(
                        "spot exponent s = {} does not fit {} bits",
                        s.exponent, f.exponent_bits
                    ));
                }
                if !s.cutoff.in_range(f) {
                    return Err(format!(
                        "spot cutoff cos c raw value {} exceeds 1.0 = {}",
                        s.cutoff.0,
                        Dot::one(f).0
                    ));
                }
            }
            if let Some(k) = attenuation {
                if let Some(c) = k.iter().find(|c| !c.in_range(f)) {
                    return Err(format!(
                        "attenuation coefficient raw value {} does not fit the {}-bit attenuation format (at most {})",
                        c.0,
                        f.attenuation_int_bits + f.attenuation_frac_bits,
                        AttenuationCoefficient::max_raw(f)
                    ));
                }
            }
            Ok(())
        }
    }
}

fn vector(name: &str, v: Vector, f: &Formats) -> Result<(), String> {
    if v.in_range(f) {
        Ok(())
    } else {
        Err(format!(
            "{name} raw {:?} outside the {}-bit vector format",
            v.raw(),
            f.vector_int_bits + f.vector_frac_bits + 1
        ))
    }
}

/// The ordering rules of pixel mode and the slot occupancy of loading mode (section 3.2), as a
/// state machine every reader steps through with each command after [`check`].
///
/// Pixel mode nests: a *new scanline* belongs to a frame, a *new pixel* to a scanline of the
/// current frame, an object to a pixel of the current scanline. Loading commands may come
/// anywhere: a light takes effect from the next object on. A *define* needs an empty slot and
/// a *redefine* or *delete* a loaded one, so that a stream never silently replaces a light or
/// leans on a register's stale contents.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Order {
    in_frame: bool,
    in_scanline: bool,
    in_pixel: bool,
    /// Whether each slot `0..=light_pairs` holds a light.
    loaded: Vec<bool>,
}

impl Order {
    /// The state before the first command: no frame, every slot empty.
    pub fn new(h: &Header) -> Order {
        Order {
            in_frame: false,
            in_scanline: false,
            in_pixel: false,
            loaded: vec![false; h.light_pairs as usize + 1],
        }
    }

    /// Check `c` against the commands before it and, if it may come here, advance past it.
    /// On an error the state is unchanged.
    pub fn step(&mut self, c: &Command) -> Result<(), String> {
        match c {
            Command::Define { slot, .. } => {
                // An out-of-range slot is `check`'s error; here it simply holds nothing.
                let loaded = self.loaded.get_mut(*slot as usize);
                if loaded.as_deref() == Some(&true) {
                    return Err(format!(
                        "define of slot {slot}, which already holds a light: use redefine or delete it first"
                    ));
                }
                if let Some(l) = loaded {
                    *l = true;
                }
            }
            Command::Redefine { slot, .. } | Command::Delete { slot } => {
                let Some(l) = self.loaded.get_mut(*slot as usize).filter(|l| **l) else {
                    return Err(if matches!(c, Command::Delete { .. }) {
                        format!("delete of slot {slot}, which holds no light")
                    } else {
                        format!("redefine of slot {slot}, which holds no light: use define")
                    });
                };
                if matches!(c, Command::Delete { .. }) {
                    *l = false;
                }
            }
            Command::NewFrame => {
                self.in_frame = true;
                self.in_scanline = false;
                self.in_pixel = false;
            }
            Command::NewScanline => {
                if !self.in_frame {
                    return Err(
                        "scanline before any frame: a new scanline belongs to a frame".into(),
                    );
                }
                self.in_scanline = true;
                self.in_pixel = false;
            }
            Command::NewPixel => {
                if !self.in_scanline {
                    return Err("pixel before any scanline of the current frame: a new pixel belongs to a scanline".into());
                }
                self.in_pixel = true;
            }
            Command::Object(o) => {
                if !self.in_pixel {
                    let what = if matches!(o, Object::Surface(_)) {
                        "surface"
                    } else {
                        "shadow polygon"
                    };
                    return Err(format!(
                        "{what} before any pixel of the current scanline: an object belongs to a pixel"
                    ));
                }
            }
        }
        Ok(())
    }

    /// Whether `slot` currently holds a light.
    pub fn is_loaded(&self, slot: u16) -> bool {
        self.loaded.get(slot as usize).copied().unwrap_or(false)
    }
}

impl Stream {
    /// Check a stream made in memory as every reader checks a file ([`check_commands`]).
    pub fn check(&self, f: &Formats) -> Result<(), StreamError> {
        check_commands(&self.header, &self.commands, f)
    }

    /// [`Stream::check`] in debug builds ([`debug_check_commands`]).
    #[track_caller]
    pub fn debug_check(&self, f: &Formats) {
        debug_check_commands(&self.header, &self.commands, f)
    }
}

/// Check commands made in memory as every reader checks a file: each command's values by
/// [`check`], its place by [`Order`]. The error names the command's index.
pub fn check_commands(h: &Header, commands: &[Command], f: &Formats) -> Result<(), StreamError> {
    let mut order = Order::new(h);
    for (i, c) in commands.iter().enumerate() {
        check(c, h, f)
            .map_err(|m| format!("{}: {m}", c.name()))
            .and_then(|()| order.step(c))
            .map_err(|m| StreamError::new("<memory>", Location::Command(i), m))?;
    }
    Ok(())
}

/// [`check_commands`] in debug builds, where a producer hands its stream on (the object
/// stage's through the renderer, `random_stream`, `proof shade`'s, the benchmark workload): a
/// stream made in memory that breaks the contract is the producer's bug. Tests, which run in
/// release builds too, call [`Stream::check`] themselves.
#[track_caller]
pub fn debug_check_commands(h: &Header, commands: &[Command], f: &Formats) {
    if cfg!(debug_assertions) {
        if let Err(e) = check_commands(h, commands, f) {
            panic!("a stream made in memory breaks the stream contract: {e}");
        }
    }
}
