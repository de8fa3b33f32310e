//! Named number-format profiles: every width and table size of the datapath, as data.
//!
//! A profile is a TOML file in `profiles/`; all profiles have the same keys (unknown or missing
//! keys are errors). The built-in ones are compiled into the binary so that a recorded stream,
//! which names its profile in its header, can be replayed anywhere.

use serde::Deserialize;
use std::path::Path;

/// The profiles shipped in `profiles/`, by name. `paper` is the default.
pub const BUILTIN: &[(&str, &str)] = &[
    ("paper", include_str!("../../../profiles/paper.toml")),
    ("wide", include_str!("../../../profiles/wide.toml")),
    ("narrow", include_str!("../../../profiles/narrow.toml")),
];

/// The default profile: the project's best reading of the paper's hardware.
pub const DEFAULT: &str = "paper";

#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    #[error("unknown profile `{0}` (built-in profiles: paper, wide, narrow; or give a path to a .toml file)")]
    Unknown(String),
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    #[error("{path}: {key} = {value} is invalid: {reason}")]
    Invalid {
        path: String,
        key: &'static str,
        value: i64,
        reason: String,
    },
}

/// Widths of the number formats (section 3.1). All "unit" quantities (coefficients, light
/// intensities, the intensity bus, the clamped dot product) are unsigned integers whose full
/// scale 1.0 is `2^bits` exactly, stored in `bits + 1` bits so that 1.0 is representable.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Formats {
    /// `k_a`, `k_d`, `k_s`: fraction bits of a reflection coefficient.
    pub coefficient_bits: u32,
    /// `I_a`, `I_d`, `I_p`: fraction bits of a light intensity.
    pub light_intensity_bits: u32,
    /// `I_in`, `I_out`: fraction bits of the intensity bus between processors.
    pub intensity_bits: u32,
    /// Integer bits (besides the sign) of a vector component.
    pub vector_int_bits: u32,
    /// Fraction bits of a vector component (`N`, `L`, `H`, `P`, `P_p`, `E`).
    pub vector_frac_bits: u32,
    /// Fraction bits of the clamped dot product `N·A` in `[0, 1]`.
    pub dot_bits: u32,
    /// Bits of the integer highlight exponent `m`.
    pub exponent_bits: u32,
    /// Bits of the signed, saturating shadow-polygon counter (section 3.3).
    pub shadow_counter_bits: u32,
    /// Integer bits of a distance-attenuation coefficient `k_c`, `k_l`, `k_q` and of the
    /// denominator `q` (past the paper: docs/shading.md).
    pub attenuation_int_bits: u32,
    /// Fraction bits of an attenuation coefficient and of `q`.
    pub attenuation_frac_bits: u32,
}

/// Sizes of the look-up tables of the exponentiation and `1/sqrt(x)` units.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tables {
    /// Fraction bits of every table entry and of the mantissa that indexes a table.
    pub frac_bits: u32,
    /// `log2(1+f)` table: `2^log_index_bits` segments.
    pub log_index_bits: u32,
    /// `2^-g` table: `2^exp_index_bits` segments.
    pub exp_index_bits: u32,
    /// `1/sqrt(x)` table: `2^rsqrt_index_bits` segments per exponent parity.
    pub rsqrt_index_bits: u32,
    /// Linear interpolation between entries (base + slope), or the segment's mid value alone.
    pub interpolation: bool,
}

/// The most cycles any one `[timing]` cost may have (`Profile::validate`): the RTL counts a
/// command's cycles, at most `handover + 14 * load_word` (a spot light with attenuation loads
/// 14 words into its diffuse processor), in 8 bits: 17 + 14 * 17 = 255.
pub const MAX_CYCLES: u32 = 17;

/// Table 4's cycle counts and the assumed clock (section 4), as data for the timing model.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// Clock frequency of a shading processor in MHz (the paper assumes 20).
    pub clock_mhz: f64,
    pub ambient: u32,
    pub ambient_normalize: u32,
    pub directional_diffuse: u32,
    pub directional_specular: u32,
    pub positional_diffuse: u32,
    pub positional_specular: u32,
    /// Past the paper (docs/shading.md): the positional diffuse processor of a light with a
    /// spot cone or distance attenuation, which computes the light factor `f` and hands it on.
    pub spot_diffuse: u32,
    /// The positional specular processor of such a light (it scales its term by `f`).
    pub spot_specular: u32,
    /// Processor 0 with a local viewer: `N` and `E = eye - P` normalized.
    pub ambient_viewer: u32,
    /// A directional specular processor with a local viewer: `H = normalize(L + E)` per object.
    pub directional_specular_viewer: u32,
    pub shadow: u32,
    /// Cycles of handing an object into a light's processor pair: the reading of Table 5's one
    /// cycle per light more than Table 4 (`14R`, `26P`; docs/timing.md). 1 in every profile.
    pub handover: u32,
    /// Loading mode (section 3.2; no figure in the paper): cycles per data word a *define* or
    /// *redefine* loads into a processor (a *delete* clears one word).
    pub load_word: u32,
    /// Cycles of a command a processor only passes on: a load for another slot, a surface at
    /// a light processor whose slot is empty.
    pub pass: u32,
    /// Cycles of *new frame*, *new scanline*, *new pixel* in every processor. 0: they travel as
    /// flags with the next object (Table 5's time per pixel, `13·o·Δt`, has none).
    pub marker: u32,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    pub name: String,
    pub description: String,
    pub formats: Formats,
    pub tables: Tables,
    pub timing: Timing,
}

impl Profile {
    /// A built-in profile by name, or a profile file when `name` is a path (contains `/` or
    /// ends in `.toml`).
    pub fn load(name: &str) -> Result<Profile, ProfileError> {
        if name.contains('/') || name.ends_with(".toml") {
            let text =
                crate::input::read_regular_text(Path::new(name), crate::input::MAX_TEXT_BYTES)
                    .map_err(|source| ProfileError::Io {
                        path: name.to_string(),
                        source,
                    })?;
            return Profile::parse(&text, name);
        }
        let (_, text) = BUILTIN
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| ProfileError::Unknown(name.to_string()))?;
        Profile::parse(text, &format!("profiles/{name}.toml"))
    }

    /// The default profile (`paper`).
    pub fn default_profile() -> Profile {
        Profile::load(DEFAULT).expect("the built-in default profile is valid")
    }

    /// Parse and validate a profile; `path` names it in errors.
    pub fn parse(text: &str, path: &str) -> Result<Profile, ProfileError> {
        let p: Profile = toml::from_str(text).map_err(|e| ProfileError::Parse {
            path: path.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        p.validate(path)?;
        Ok(p)
    }

    /// Ranges that keep every intermediate of the golden model inside 64 bits and every formula
    /// of `unit` well defined (positive shifts where a right shift is written).
    fn validate(&self, path: &str) -> Result<(), ProfileError> {
        let f = &self.formats;
        let t = &self.tables;
        let bad = |key: &'static str, value: u32, reason: &str| ProfileError::Invalid {
            path: path.to_string(),
            key,
            value: value as i64,
            reason: reason.to_string(),
        };
        let range = |key: &'static str, v: u32, lo: u32, hi: u32| {
            if v < lo || v > hi {
                Err(bad(key, v, &format!("must be in {lo}..={hi}")))
            } else {
                Ok(())
            }
        };
        range("formats.coefficient_bits", f.coefficient_bits, 1, 15)?;
        range(
            "formats.light_intensity_bits",
            f.light_intensity_bits,
            1,
            15,
        )?;
        range("formats.intensity_bits", f.intensity_bits, 1, 16)?;
        range("formats.vector_int_bits", f.vector_int_bits, 2, 4)?;
        range("formats.vector_frac_bits", f.vector_frac_bits, 4, 24)?;
        if f.vector_int_bits + f.vector_frac_bits > 27 {
            return Err(bad("formats.vector_frac_bits", f.vector_frac_bits, "vector_int_bits + vector_frac_bits must be at most 27 (a component is stored in 32 bits)"));
        }
        range("formats.dot_bits", f.dot_bits, 4, 24)?;
        if f.dot_bits >= 2 * f.vector_frac_bits {
            return Err(bad(
                "formats.dot_bits",
                f.dot_bits,
                "must be below 2 * vector_frac_bits (the dot product is rounded down to it)",
            ));
        }
        if f.coefficient_bits + f.light_intensity_bits + f.dot_bits <= f.intensity_bits {
            return Err(bad("formats.intensity_bits", f.intensity_bits, "must be below coefficient_bits + light_intensity_bits + dot_bits (each term is rounded down to it)"));
        }
        range("formats.exponent_bits", f.exponent_bits, 1, 16)?;
        range("formats.shadow_counter_bits", f.shadow_counter_bits, 2, 16)?;
        range(
            "formats.attenuation_int_bits",
            f.attenuation_int_bits,
            1,
            16,
        )?;
        range(
            "formats.attenuation_frac_bits",
            f.attenuation_frac_bits,
            1,
            16,
        )?;
        if f.attenuation_int_bits + f.attenuation_frac_bits > 24 {
            return Err(bad("formats.attenuation_frac_bits", f.attenuation_frac_bits, "attenuation_int_bits + attenuation_frac_bits must be at most 24 (each product with a distance stays inside 64 bits)"));
        }
        range("tables.frac_bits", t.frac_bits, 8, 24)?;
        for (key, v) in [
            ("tables.log_index_bits", t.log_index_bits),
            ("tables.exp_index_bits", t.exp_index_bits),
            ("tables.rsqrt_index_bits", t.rsqrt_index_bits),
        ] {
            range(key, v, 0, 12.min(t.frac_bits))?;
        }
        // [timing]: every cost in 1..=MAX_CYCLES (the hand-over and the markers may be 0), so
        // that the RTL's 8-bit cycle counter holds the largest cost, a hand-over plus a 14-word
        // load: 17 + 14 * 17 = 255 < 256 (rtl/proof_processor.sv g_cost_check).
        let c = &self.timing;
        for (key, v, lo) in [
            ("timing.ambient", c.ambient, 1),
            ("timing.ambient_normalize", c.ambient_normalize, 1),
            ("timing.directional_diffuse", c.directional_diffuse, 1),
            ("timing.directional_specular", c.directional_specular, 1),
            ("timing.positional_diffuse", c.positional_diffuse, 1),
            ("timing.positional_specular", c.positional_specular, 1),
            ("timing.spot_diffuse", c.spot_diffuse, 1),
            ("timing.spot_specular", c.spot_specular, 1),
            ("timing.ambient_viewer", c.ambient_viewer, 1),
            (
                "timing.directional_specular_viewer",
                c.directional_specular_viewer,
                1,
            ),
            ("timing.shadow", c.shadow, 1),
            ("timing.handover", c.handover, 0),
            ("timing.load_word", c.load_word, 1),
            ("timing.pass", c.pass, 1),
            ("timing.marker", c.marker, 0),
        ] {
            range(key, v, lo, MAX_CYCLES)?;
        }
        if !(self.timing.clock_mhz > 0.0 && self.timing.clock_mhz.is_finite()) {
            return Err(ProfileError::Invalid {
                path: path.to_string(),
                key: "timing.clock_mhz",
                value: self.timing.clock_mhz as i64,
                reason: "must be a positive number".into(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_profile_loads() {
        for (name, _) in BUILTIN {
            let p = Profile::load(name).unwrap();
            assert_eq!(&p.name, name, "a profile's name matches its file");
        }
    }

    #[test]
    fn paper_profile_has_table_4_cycles() {
        let t = Profile::default_profile().timing;
        assert_eq!(
            (
                t.ambient,
                t.ambient_normalize,
                t.directional_diffuse,
                t.directional_specular
            ),
            (4, 6, 6, 7)
        );
        assert_eq!(
            (t.positional_diffuse, t.positional_specular, t.shadow),
            (12, 13, 2)
        );
        assert_eq!((t.handover, t.load_word, t.pass, t.marker), (1, 1, 1, 0));
        assert_eq!(t.clock_mhz, 20.0);
    }

    #[test]
    fn unknown_key_is_refused_with_its_name() {
        let text = BUILTIN[0].1.replace("[tables]", "[tables]\nbogus = 1");
        let e = Profile::parse(&text, "x.toml").unwrap_err().to_string();
        assert!(e.contains("x.toml") && e.contains("bogus"), "{e}");
    }

    #[test]
    fn out_of_range_width_is_refused() {
        let text = BUILTIN[0].1.replace("dot_bits = 15", "dot_bits = 40");
        let e = Profile::parse(&text, "x.toml").unwrap_err().to_string();
        assert!(e.contains("formats.dot_bits = 40"), "{e}");
    }

    #[test]
    fn timing_beyond_the_rtl_counter_is_refused() {
        // 26 cycles: a hand-over plus a 9-word load could pass the RTL's 8-bit counter.
        let text = BUILTIN[0].1.replace("load_word = 1", "load_word = 30");
        let e = Profile::parse(&text, "x.toml").unwrap_err().to_string();
        assert!(e.contains("timing.load_word = 30"), "{e}");
        let text = BUILTIN[0].1.replace("shadow = 2", "shadow = 0");
        let e = Profile::parse(&text, "x.toml").unwrap_err().to_string();
        assert!(e.contains("timing.shadow = 0"), "{e}");
    }

    #[test]
    fn unknown_name_is_refused() {
        assert!(matches!(
            Profile::load("nope"),
            Err(ProfileError::Unknown(_))
        ));
    }
}
