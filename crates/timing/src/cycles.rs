//! Table 4 as data: how many cycles each command of the stream occupies each processor of the
//! pipeline, from the profile's `[timing]` keys and the lights loaded at that moment.
//!
//! Processor 0 computes the ambient term (and, in the version including normalization,
//! normalizes `N`); processors `2l-1` and `2l` compute the diffuse and specular term of the light
//! in slot `l` (section 3.2). What a light processor costs depends on the kind of light its slot
//! holds, so a *define*, *redefine* or *delete* changes the cycles of every later surface.
//! The choices the paper leaves open are listed in `docs/timing.md`:
//! - a surface costs processor 0 `ambient` / `ambient_normalize` whether or not slot 0 holds a
//!   light, and a light processor whose slot is empty `pass` cycles (it passes `I_in` on);
//! - a shadow polygon costs `shadow` cycles in every processor (Table 4: "all");
//! - a *define* / *redefine* costs each processor it loads `load_word` cycles per data word it
//!   takes (Table 2: ambient `I_a` = 3 words; diffuse `I, L` or `I, P_p` = 6; specular `I, H` = 6
//!   or `I, P_p, E` = 9), a *delete* one word, and every other processor `pass` cycles;
//! - past the paper (docs/shading.md): a positional light with a spot cone or attenuation costs
//!   its pair `spot_diffuse` / `spot_specular`; with a local viewer (its eye point loaded with
//!   the ambient light) processor 0 costs `ambient_viewer` and a directional specular processor
//!   `directional_specular_viewer`; the ambient light loads 3 words more (the eye point), a
//!   diffuse processor 5 more for a cone (`D`, `s`, `cos c`) and 3 more for attenuation;
//! - *new frame*, *new scanline*, *new pixel* cost `marker` cycles (0 in every profile);
//! - handing any command into a light's diffuse processor takes `handover` cycles (Table 5's
//!   extra cycle per light).

use crate::TimingError;
use proof_fixed::profile::Timing;
use proof_stream::{Command, Header, LightData, Object, Processor, ProcessorVersion, Role};

/// What a light slot holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlotKind {
    Empty,
    Ambient,
    Directional,
    Positional,
    /// Past the paper: a positional light with a spot cone or attenuation (a light factor).
    Spot,
}

impl SlotKind {
    fn of(light: &LightData) -> SlotKind {
        match light {
            LightData::Ambient { .. } => SlotKind::Ambient,
            LightData::Directional { .. } => SlotKind::Directional,
            LightData::Positional { .. } if light.has_factor() => SlotKind::Spot,
            LightData::Positional { .. } => SlotKind::Positional,
        }
    }
}

/// The data words a *define* or *redefine* of `light` loads into a processor of `role`
/// (Table 2, and past the paper the cone, the attenuation and the eye point).
pub fn load_words(role: Role, light: &LightData) -> u32 {
    match (role, light) {
        (Role::Ambient, l) => 3 + if l.viewer().is_some() { 3 } else { 0 },
        (
            Role::Diffuse,
            LightData::Positional {
                spot, attenuation, ..
            },
        ) => 6 + if spot.is_some() { 5 } else { 0 } + if attenuation.is_some() { 3 } else { 0 },
        (Role::Diffuse, _) => 6,
        (Role::Specular, LightData::Positional { .. }) => 9,
        (Role::Specular, _) => 6,
    }
}

/// The cycles of every command in every processor of one pipeline, tracking the loaded lights.
#[derive(Debug, Clone)]
pub struct Cycles {
    version: ProcessorVersion,
    timing: Timing,
    slots: Vec<SlotKind>,
    /// Past the paper: processor 0 holds a local viewer's eye point.
    viewer: bool,
    /// Cycles of a surface object in each processor, for the lights loaded now.
    surface: Vec<u32>,
    shadow: Vec<u32>,
    marker: Vec<u32>,
    /// The cycles of the last loading command.
    load: Vec<u32>,
    /// Cycles of the hand-over into each processor (from processor `i-1`, or the stream's
    /// source for `i = 0`).
    handover: Vec<u32>,
}

impl Cycles {
    /// The cycle table of a pipeline of `2·light_pairs + 1` processors of the header's version,
    /// every slot empty.
    pub fn new(header: &Header, timing: &Timing) -> Cycles {
        let n = header.processors();
        let handover = (0..n)
            .map(|i| {
                if Processor::of(i).role == Role::Diffuse {
                    timing.handover
                } else {
                    0
                }
            })
            .collect();
        let mut c = Cycles {
            version: header.processor,
            timing: timing.clone(),
            slots: vec![SlotKind::Empty; header.light_pairs as usize + 1],
            viewer: false,
            surface: vec![0; n],
            shadow: vec![timing.shadow; n],
            marker: vec![timing.marker; n],
            load: vec![0; n],
            handover,
        };
        c.update_surface();
        c
    }

    /// Processors of the pipeline, `2(P+R)+1`.
    pub fn processors(&self) -> usize {
        self.surface.len()
    }

    /// The processor version of Table 3.
    pub fn version(&self) -> ProcessorVersion {
        self.version
    }

    /// Cycles of handing a command into each processor.
    pub fn handover(&self) -> &[u32] {
        &self.handover
    }

    /// Cycles of a surface object in each processor, for the lights loaded now.
    pub fn surface(&self) -> &[u32] {
        &self.surface
    }

    /// What each slot holds now.
    pub fn slots(&self) -> &[SlotKind] {
        &self.slots
    }

    /// `(R, P, S)`: the directional, positional and (past the paper) spot lights loaded now,
    /// a positional light with a cone or attenuation counted as a spot light.
    pub fn lights(&self) -> (u32, u32, u32) {
        let count = |k| self.slots.iter().filter(|s| **s == k).count() as u32;
        (
            count(SlotKind::Directional),
            count(SlotKind::Positional),
            count(SlotKind::Spot),
        )
    }

    /// Whether processor 0 holds a local viewer's eye point now.
    pub fn local_viewer(&self) -> bool {
        self.viewer
    }

    /// The pipeline's beat: the most cycles any processor needs per surface including the
    /// hand-over into it. In a pipeline without buffers a stream of surfaces leaves the last
    /// processor at one per beat (Table 5's `7` or `13`).
    pub fn beat(&self) -> u32 {
        self.surface
            .iter()
            .zip(&self.handover)
            .map(|(c, h)| c + h)
            .max()
            .unwrap_or(0)
    }

    /// The latency of one surface through an empty pipeline: the sum of its cycles and
    /// hand-overs over all processors (Table 5's `Δt_tp / o`).
    pub fn latency(&self) -> u64 {
        self.surface
            .iter()
            .zip(&self.handover)
            .map(|(c, h)| (c + h) as u64)
            .sum()
    }

    /// The cycles of command `c` in each processor, applying its effect on the loaded lights
    /// first; `None` when it costs no processor anything (it travels as a flag).
    pub fn command(&mut self, c: &Command) -> Result<Option<&[u32]>, String> {
        match *c {
            Command::Object(Object::Surface(_)) => Ok(Some(&self.surface)),
            Command::Object(Object::Shadow(s)) => {
                // A shadow polygon names a light pair (section 3.3).
                if s.light == 0 || s.light as usize >= self.slots.len() {
                    return Err(format!(
                        "shadow polygon of light slot {}: the pipeline has light slots 1..={}",
                        s.light,
                        self.slots.len() - 1
                    ));
                }
                Ok(Some(&self.shadow))
            }
            Command::NewFrame | Command::NewScanline | Command::NewPixel => {
                Ok(if self.timing.marker == 0 {
                    None
                } else {
                    Some(&self.marker)
                })
            }
            Command::Define { slot, light } | Command::Redefine { slot, light } => {
                self.check_slot(slot)?;
                let kind = SlotKind::of(&light);
                match (slot, kind) {
                    (0, SlotKind::Ambient) if light.viewer().is_some() && self.version == ProcessorVersion::Simple => {
                        return Err("a local viewer asked of the processor without normalization".into())
                    }
                    (0, SlotKind::Ambient) => {}
                    (0, _) => return Err(format!("slot 0 is the ambient processor; a {} light cannot be loaded there", light.kind())),
                    (_, SlotKind::Ambient) => return Err(format!("slot {slot} is a light pair; the ambient light belongs in slot 0")),
                    (_, SlotKind::Positional | SlotKind::Spot) if self.version == ProcessorVersion::Simple => {
                        return Err("positional light asked of the processor without normalization (Table 3)".into())
                    }
                    _ => {}
                }
                self.slots[slot as usize] = kind;
                if slot == 0 {
                    self.viewer = light.viewer().is_some();
                }
                self.update_surface();
                self.fill_load(slot, |role| load_words(role, &light));
                Ok(Some(&self.load))
            }
            Command::Delete { slot } => {
                self.check_slot(slot)?;
                self.slots[slot as usize] = SlotKind::Empty;
                if slot == 0 {
                    self.viewer = false;
                }
                self.update_surface();
                self.fill_load(slot, |_| 1);
                Ok(Some(&self.load))
            }
        }
    }

    fn check_slot(&self, slot: u16) -> Result<(), String> {
        if slot as usize >= self.slots.len() {
            return Err(format!(
                "light slot {slot} does not exist: the pipeline has slots 0 (ambient) and 1..={}",
                self.slots.len() - 1
            ));
        }
        Ok(())
    }

    /// Cycles of a load of `slot`: `load_word` per word in the processors it loads, `pass`
    /// elsewhere.
    fn fill_load(&mut self, slot: u16, words: impl Fn(Role) -> u32) {
        for (i, c) in self.load.iter_mut().enumerate() {
            let p = Processor::of(i);
            *c = if p.slot == slot {
                words(p.role) * self.timing.load_word
            } else {
                self.timing.pass
            };
        }
    }

    /// Table 4: the cycles of a surface in each processor for the lights loaded now.
    fn update_surface(&mut self) {
        let t = &self.timing;
        for (i, c) in self.surface.iter_mut().enumerate() {
            let p = Processor::of(i);
            *c = match p.role {
                Role::Ambient => match self.version {
                    ProcessorVersion::Simple => t.ambient,
                    ProcessorVersion::Normalizing if self.viewer => t.ambient_viewer,
                    ProcessorVersion::Normalizing => t.ambient_normalize,
                },
                Role::Diffuse => match self.slots[p.slot as usize] {
                    SlotKind::Directional => t.directional_diffuse,
                    SlotKind::Positional => t.positional_diffuse,
                    SlotKind::Spot => t.spot_diffuse,
                    _ => t.pass,
                },
                Role::Specular => match self.slots[p.slot as usize] {
                    SlotKind::Directional if self.viewer => t.directional_specular_viewer,
                    SlotKind::Directional => t.directional_specular,
                    SlotKind::Positional => t.positional_specular,
                    SlotKind::Spot => t.spot_specular,
                    _ => t.pass,
                },
            };
        }
    }
}

/// The error of a command that cannot be timed, with its index in the stream.
pub(crate) fn command_error(index: usize, c: &Command, message: String) -> TimingError {
    TimingError::Command {
        index,
        name: c.name(),
        message,
    }
}
