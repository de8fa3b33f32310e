//! The test bench's command words (docs/rtl.md "Command word"): one command per line, the
//! packed bits of the RTL's command bus ([`BusLayout`], generated into proof_profile.vh) in hex, most significant digit first.
//! *new frame*, *new scanline* and *new pixel* become flags on the next command (profile
//! `timing.marker = 0`: they cost no cycles); markers after the last command are dropped.

use proof_fixed::Profile;
use proof_stream::{Command, Highlight, LightData, Object};

/// Slot field width of the RTL build (rtl/tb: `SlotBits`), enough for 255 light pairs.
pub const SLOT_BITS: u32 = 8;
pub const TAG_BITS: u32 = 64;

pub mod op {
    pub const DEFINE: u64 = 1;
    pub const REDEFINE: u64 = 2;
    pub const DELETE: u64 = 3;
    pub const SURFACE: u64 = 4;
    pub const SHADOW: u64 = 5;
}

/// Light kinds of the `BLKind` field.
pub mod kind {
    pub const AMBIENT: u64 = 0;
    pub const DIRECTIONAL: u64 = 1;
    pub const POSITIONAL: u64 = 2;
}

/// Marker flags carried by a command: bit 0 new pixel, 1 new scanline, 2 new frame.
pub const FLAG_PIXEL: u64 = 1;
pub const FLAG_SCANLINE: u64 = 2;
pub const FLAG_FRAME: u64 = 4;

/// The command bus of the RTL for a profile: field widths and, in [`BusLayout::fields`], the one
/// table of its fields in order (LSB first). This is the bus layout's one home: `proof tables`
/// writes it into the generated `proof_profile.vh` (localparams `BOp` .. `BusBits`) that every
/// RTL module includes, and [`pack`] fills the fields in the same order (a test checks both).
#[derive(Debug, Clone, Copy)]
pub struct BusLayout {
    pub coef: u32,
    pub light: u32,
    pub vec: u32,
    pub exp: u32,
    pub intensity: u32,
    /// Past the paper: a value of the dot format, `[0, 1.0]` (`cos c`, the light factor `f`).
    pub dot: u32,
    /// Past the paper: an attenuation coefficient `k_c`, `k_l`, `k_q`.
    pub att: u32,
}

impl BusLayout {
    pub fn new(p: &Profile) -> BusLayout {
        let f = &p.formats;
        BusLayout {
            coef: f.coefficient_bits + 1,
            light: f.light_intensity_bits + 1,
            vec: 1 + f.vector_int_bits + f.vector_frac_bits,
            exp: f.exponent_bits,
            intensity: f.intensity_bits + 1,
            dot: f.dot_bits + 1,
            att: f.attenuation_int_bits + f.attenuation_frac_bits,
        }
    }
    /// The bus fields in order, LSB first: the Verilog name of each field's offset and its
    /// width. The decoder receives the fields up to `BTag` (`CmdBits`); the processors' bus adds
    /// `BInt` (`I_in` / `I_out`) and, past the paper (docs/rtl.md "Past the paper's light
    /// model"), what processors hand on with a surface: the local viewer's `E` from processor 0
    /// and a light pair's factor `f` from its diffuse to its specular processor.
    pub fn fields(&self) -> [(&'static str, u32); 20] {
        let f = self.primary();
        let more = self.load_fields().iter().filter(|l| l.3).map(|l| l.2).sum();
        let mut v = [("", 0); 20];
        // BLMore, before BInt: load fields that fit no free field (none in a shipped profile).
        v[..15].copy_from_slice(&f[..15]);
        v[15] = ("BLMore", more);
        v[16..].copy_from_slice(&f[15..]);
        v
    }

    /// [`BusLayout::fields`] but `BLMore`.
    fn primary(&self) -> [(&'static str, u32); 19] {
        [
            ("BOp", 3),                // Op* below
            ("BFlags", 3),             // new pixel, new scanline, new frame
            ("BSlot", SLOT_BITS),      // light slot (0: ambient)
            ("BLKind", 2),             // LKind* below
            ("BHalf", 1),              // positional: true half vector (docs/interpretations.md, 8)
            ("BOpens", 1),             // shadow polygon opens (+1) / closes (-1)
            ("BSpot", 1),              // positional: a spot cone (D, s, cos c)
            ("BAtten", 1),             // positional: distance attenuation (k_c, k_l, k_q)
            ("BViewer", 1),            // ambient: a local viewer (its eye point in BVecB)
            ("BLInt", 3 * self.light), // I_a / I_d / I_p, 3 channels
            ("BCoef", 9 * self.coef),  // k_a, k_d, k_s, 3 channels each
            ("BVecA", 3 * self.vec),   // surface N; light L or P_p
            ("BVecB", 3 * self.vec),   // surface P; light H or E; ambient the eye point
            ("BM", self.exp),          // highlight exponent m
            ("BTag", TAG_BITS),
            ("BInt", 3 * self.intensity), // I_in / I_out, 3 channels
            ("BEye", 3 * self.vec),       // surface: E = normalize(eye - P) (processor 0)
            ("BEyeOn", 1),                // surface: BEye holds E (a local viewer)
            ("BFactor", self.dot),        // surface: the light factor f (diffuse to specular)
        ]
    }
    /// Past the paper: what a load carries beyond Table 2, `(name, offset, width, in BLMore)`.
    /// A load has no material, `m` or tag, so these ride on those fields (`BCoef`, then `BM`
    /// and `BTag`, which lie side by side), each where it first fits in that order; one that
    /// fits in neither goes to `BLMore` before `BInt` (no shipped profile has one). This keeps
    /// the bus, registered in every processor, 68 bits wider than the paper's (403 bits, paper profile), not 190.
    pub fn load_fields(&self) -> Vec<(&'static str, u32, u32, bool)> {
        let at = |name: &str| {
            let mut o = 0;
            for (n, w) in self.primary() {
                if n == name {
                    return (o, w);
                }
                o += w;
            }
            unreachable!("{name}")
        };
        let (coef, coef_w) = at("BCoef");
        let (m, m_w) = at("BM");
        let (more, _) = at("BInt");
        // Free spans [from, to) and the cursor of BLMore.
        let mut spans = [(coef, coef + coef_w), (m, m + m_w + TAG_BITS)];
        let mut more_at = more;
        [
            ("BLDir", 3 * self.vec), // spot: D
            ("BLSpotExp", self.exp), // spot: s
            ("BLCutoff", self.dot),  // spot: cos c
            ("BLAtt", 3 * self.att), // attenuation: k_c, k_l, k_q
        ]
        .into_iter()
        .map(
            |(name, w)| match spans.iter_mut().find(|s| s.1 - s.0 >= w) {
                Some(s) => {
                    s.0 += w;
                    (name, s.0 - w, w, false)
                }
                None => {
                    more_at += w;
                    (name, more_at - w, w, true)
                }
            },
        )
        .collect()
    }

    /// The offset of field `name` (one of [`BusLayout::fields`] or [`BusLayout::load_fields`]).
    pub fn offset(&self, name: &str) -> u32 {
        if let Some(l) = self.load_fields().iter().find(|l| l.0 == name) {
            return l.1;
        }
        let mut at = 0;
        for (n, w) in self.fields() {
            if n == name {
                return at;
            }
            at += w;
        }
        panic!("no bus field {name}")
    }
    /// Bits of a command word (`CmdBits`): every field before `BInt`.
    pub fn cmd_bits(&self) -> u32 {
        self.offset("BInt")
    }
    /// Bits of the processors' bus (`BusBits`): the command word, `I_in` / `I_out` and the
    /// words processors hand on (`BEye`, `BEyeOn`, `BFactor`).
    pub fn bus_bits(&self) -> u32 {
        self.fields().iter().map(|f| f.1).sum()
    }
}

/// A little-endian bit vector being filled field by field.
struct Bits {
    words: Vec<u64>,
    at: u32,
}

impl Bits {
    fn new(n: u32) -> Bits {
        Bits {
            words: vec![0; n.div_ceil(64) as usize],
            at: 0,
        }
    }
    fn put(&mut self, v: u64, w: u32) {
        let v = if w == 64 { v } else { v & ((1u64 << w) - 1) };
        for b in 0..w {
            if (v >> b) & 1 == 1 {
                let i = self.at + b;
                self.words[(i / 64) as usize] |= 1 << (i % 64);
            }
        }
        self.at += w;
    }
    fn skip(&mut self, w: u32) {
        self.at += w;
    }
    /// `put` at bit `at`, the cursor left where it was.
    fn put_at(&mut self, at: u32, v: u64, w: u32) {
        let cursor = std::mem::replace(&mut self.at, at);
        self.put(v, w);
        self.at = cursor;
    }
    fn hex(&self, n: u32) -> String {
        let digits = n.div_ceil(4);
        (0..digits)
            .rev()
            .map(|d| {
                let i = d * 4;
                let nib = (self.words[(i / 64) as usize] >> (i % 64)) & 0xf;
                char::from_digit(nib as u32, 16).unwrap()
            })
            .collect()
    }
}

/// The command word of one non-marker command with the marker `flags` folded into it; `None`
/// for a marker.
pub fn pack(c: &Command, flags: u64, l: &BusLayout) -> Option<String> {
    let n = l.cmd_bits();
    let mut b = Bits::new(n);
    let vec3 = |b: &mut Bits, v: proof_fixed::Vector| {
        for c in v.raw() {
            b.put(c as i64 as u64, l.vec);
        }
    };
    let (opcode, slot) = match *c {
        Command::Define { slot, .. } => (op::DEFINE, slot),
        Command::Redefine { slot, .. } => (op::REDEFINE, slot),
        Command::Delete { slot } => (op::DELETE, slot),
        Command::Object(Object::Surface(_)) => (op::SURFACE, 0),
        Command::Object(Object::Shadow(s)) => (op::SHADOW, s.light),
        Command::NewFrame | Command::NewScanline | Command::NewPixel => return None,
    };
    assert!(
        (slot as u64) < (1 << SLOT_BITS),
        "slot {slot} exceeds the RTL's {SLOT_BITS}-bit slot field"
    );
    b.put(opcode, 3);
    b.put(flags, 3);
    b.put(slot as u64, SLOT_BITS);
    match *c {
        Command::Define { light, .. } | Command::Redefine { light, .. } => {
            let (kind, half) = match light {
                LightData::Ambient { .. } => (kind::AMBIENT, 0),
                LightData::Directional { .. } => (kind::DIRECTIONAL, 0),
                LightData::Positional { highlight, .. } => {
                    (kind::POSITIONAL, (highlight == Highlight::Half) as u64)
                }
            };
            let (spot, attenuation) = match light {
                LightData::Positional {
                    spot, attenuation, ..
                } => (spot, attenuation),
                _ => (None, None),
            };
            b.put(kind, 2);
            b.put(half, 1);
            b.skip(1);
            b.put(spot.is_some() as u64, 1);
            b.put(attenuation.is_some() as u64, 1);
            b.put(light.viewer().is_some() as u64, 1);
            for i in light.intensity() {
                b.put(i.0 as u64, l.light);
            }
            b.skip(9 * l.coef);
            match light {
                LightData::Ambient { viewer, .. } => {
                    b.skip(3 * l.vec);
                    match viewer {
                        Some(eye) => vec3(&mut b, eye),
                        None => b.skip(3 * l.vec),
                    }
                }
                LightData::Directional {
                    direction,
                    highlight,
                    ..
                } => {
                    vec3(&mut b, direction);
                    vec3(&mut b, highlight);
                }
                LightData::Positional { position, eye, .. } => {
                    vec3(&mut b, position);
                    vec3(&mut b, eye);
                }
            }
            // Past the paper: on the fields a load leaves free (BusLayout::load_fields).
            if let Some(sp) = spot {
                for (i, c) in sp.direction.raw().into_iter().enumerate() {
                    b.put_at(l.offset("BLDir") + i as u32 * l.vec, c as i64 as u64, l.vec);
                }
                b.put_at(l.offset("BLSpotExp"), sp.exponent as u64, l.exp);
                b.put_at(l.offset("BLCutoff"), sp.cutoff.0 as u64, l.dot);
            }
            if let Some(k) = attenuation {
                for (i, c) in k.into_iter().enumerate() {
                    b.put_at(l.offset("BLAtt") + i as u32 * l.att, c.0 as u64, l.att);
                }
            }
        }
        Command::Object(Object::Surface(s)) => {
            b.skip(7 + 3 * l.light);
            for k in s
                .material
                .ka
                .iter()
                .chain(&s.material.kd)
                .chain(&s.material.ks)
            {
                b.put(k.0 as u64, l.coef);
            }
            vec3(&mut b, s.normal);
            vec3(&mut b, s.point);
            b.put(s.material.m as u64, l.exp);
            b.put(s.tag, TAG_BITS);
        }
        Command::Object(Object::Shadow(s)) => {
            b.skip(3);
            b.put(s.opens as u64, 1);
            b.skip(3);
            b.skip(3 * l.light + 9 * l.coef + 6 * l.vec + l.exp);
            b.put(s.tag, TAG_BITS);
        }
        _ => {}
    }
    Some(b.hex(n))
}

/// The marker flag of a marker command (0 for any other command).
pub fn marker_flag(c: &Command) -> u64 {
    match c {
        Command::NewFrame => FLAG_FRAME,
        Command::NewScanline => FLAG_SCANLINE,
        Command::NewPixel => FLAG_PIXEL,
        _ => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proof_fixed::{Coefficient, Vector};
    use proof_stream::{MaterialData, ShadowPolygon, Surface};

    /// Bits [lo, lo + w) of a hex word, most significant digit first.
    fn field(hex: &str, lo: u32, w: u32) -> u64 {
        let bits: Vec<u8> = hex
            .chars()
            .rev()
            .flat_map(|c| {
                let n = c.to_digit(16).unwrap();
                (0..4).map(move |b| ((n >> b) & 1) as u8)
            })
            .collect();
        (0..w).fold(0, |v, b| v | ((bits[(lo + b) as usize] as u64) << b))
    }

    /// The Rust packing and the generated Verilog layout agree: every field `pack` writes lies
    /// at the offset of its name in [`BusLayout::fields`] (the offsets proof_profile.vh gives the
    /// RTL), and the word is `CmdBits` long.
    #[test]
    fn pack_puts_every_field_at_its_layout_offset() {
        let p = Profile::default_profile();
        let l = BusLayout::new(&p);
        let at = |n| l.offset(n);
        let material = MaterialData {
            ka: [Coefficient(1), Coefficient(2), Coefficient(3)],
            kd: [Coefficient(4), Coefficient(5), Coefficient(6)],
            ks: [Coefficient(7), Coefficient(8), Coefficient(9)],
            m: 0x155,
        };
        let s = Surface {
            normal: Vector::from_raw([11, -12, 13]),
            point: Vector::from_raw([-21, 22, -23]),
            material,
            tag: 0xDEAD_BEEF_0123_4567,
        };
        let w = pack(&Command::Object(Object::Surface(s)), FLAG_PIXEL, &l).unwrap();
        assert_eq!(w.len() as u32, l.cmd_bits().div_ceil(4));
        assert_eq!(field(&w, at("BOp"), 3), op::SURFACE);
        assert_eq!(field(&w, at("BFlags"), 3), FLAG_PIXEL);
        assert_eq!(field(&w, at("BCoef"), l.coef), 1);
        assert_eq!(field(&w, at("BCoef") + 6 * l.coef, l.coef), 7);
        assert_eq!(field(&w, at("BCoef") + 8 * l.coef, l.coef), 9);
        let m = (1u64 << l.vec) - 1;
        assert_eq!(field(&w, at("BVecA") + l.vec, l.vec), (-12i64 as u64) & m);
        assert_eq!(
            field(&w, at("BVecB") + 2 * l.vec, l.vec),
            (-23i64 as u64) & m
        );
        assert_eq!(field(&w, at("BM"), l.exp), 0x155);
        assert_eq!(field(&w, at("BTag"), TAG_BITS), 0xDEAD_BEEF_0123_4567);
        let sh = ShadowPolygon {
            light: 3,
            opens: true,
            tag: 0x42,
        };
        let w = pack(&Command::Object(Object::Shadow(sh)), 0, &l).unwrap();
        assert_eq!(field(&w, at("BOp"), 3), op::SHADOW);
        assert_eq!(field(&w, at("BSlot"), SLOT_BITS), 3);
        assert_eq!(field(&w, at("BOpens"), 1), 1);
        assert_eq!(field(&w, at("BTag"), TAG_BITS), 0x42);
        assert_eq!(
            l.bus_bits(),
            l.cmd_bits() + 3 * l.intensity + 3 * l.vec + 1 + l.dot
        );

        // Past the paper: a spot light with attenuation and an ambient light with a viewer.
        let spot = proof_stream::Spot {
            direction: Vector::from_raw([31, -32, 33]),
            exponent: 0x2a,
            cutoff: proof_fixed::Dot(0x1234),
        };
        let k = [0x401, 0x802, 0xc03].map(proof_fixed::AttenuationCoefficient);
        let light = LightData::Positional {
            intensity: [proof_fixed::LightIntensity(5); 3],
            position: Vector::from_raw([1, 2, 3]),
            eye: Vector::from_raw([4, 5, 6]),
            highlight: Highlight::Half,
            spot: Some(spot),
            attenuation: Some(k),
        };
        let w = pack(&Command::Define { slot: 2, light }, 0, &l).unwrap();
        assert_eq!(field(&w, at("BLKind"), 2), kind::POSITIONAL);
        assert_eq!(field(&w, at("BSpot"), 1), 1);
        assert_eq!(field(&w, at("BAtten"), 1), 1);
        assert_eq!(field(&w, at("BViewer"), 1), 0);
        assert_eq!(field(&w, at("BVecB") + 2 * l.vec, l.vec), 6);
        assert_eq!(field(&w, at("BLDir") + l.vec, l.vec), (-32i64 as u64) & m);
        assert_eq!(field(&w, at("BLSpotExp"), l.exp), 0x2a);
        assert_eq!(field(&w, at("BLCutoff"), l.dot), 0x1234);
        assert_eq!(field(&w, at("BLAtt") + 2 * l.att, l.att), 0xc03);
        let ambient = LightData::Ambient {
            intensity: [proof_fixed::LightIntensity(7); 3],
            viewer: Some(Vector::from_raw([-41, 42, -43])),
        };
        let w = pack(
            &Command::Define {
                slot: 0,
                light: ambient,
            },
            0,
            &l,
        )
        .unwrap();
        assert_eq!(field(&w, at("BViewer"), 1), 1);
        assert_eq!(field(&w, at("BVecB") + l.vec, l.vec), 42);
        // Every shipped profile's load fields ride on free fields: none in BLMore, none over
        // what a load uses (BLInt, BVecA, BVecB), none over another.
        for name in ["paper", "wide", "narrow"] {
            let l = BusLayout::new(&Profile::load(name).unwrap());
            let used = [
                (l.offset("BLInt"), l.offset("BCoef")),
                (l.offset("BVecA"), l.offset("BM")),
            ];
            let spans: Vec<(u32, u32)> = l
                .load_fields()
                .iter()
                .map(|f| {
                    assert!(!f.3, "{name}: {} in BLMore", f.0);
                    (f.1, f.1 + f.2)
                })
                .collect();
            for (i, a) in spans.iter().enumerate() {
                for b in spans[i + 1..].iter().chain(&used) {
                    assert!(a.1 <= b.0 || b.1 <= a.0, "{name}: {a:?} overlaps {b:?}");
                }
                assert!(a.1 <= l.cmd_bits(), "{name}");
            }
            assert_eq!(l.offset("BLMore"), l.offset("BInt"));
        }
    }
}
