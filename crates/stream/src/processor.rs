//! The pipeline's shape as the stream addresses it (section 3.2), written once for every face
//! (golden model, timing model, fast path, renderer, RTL co-simulation):
//!
//! 1. Processor 0 computes the ambient term (slot 0); processors `2l−1` and `2l` the diffuse and
//!    specular term of the light in slot `l` ([`Processor::of`], [`Processor::of_slot`]).
//! 2. A light's shadow counter (section 3.3) starts at 0 in every pixel, counts +1 for a
//!    shadow polygon that opens and −1 for one that closes, and lights the surfaces that arrive
//!    while it is 0. A counter of `b` bits is signed: where a step would leave `[−2^(b−1),
//!    2^(b−1) − 1]` it keeps its value and the step is reported as a saturation
//!    ([`ShadowCounter::count`]).

use std::ops::Range;

/// Which term of Table 2 a processor computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// Processor 0: `k_a·I_a`, `x = 0` (and the normalization of `N`, if the version has it).
    Ambient,
    /// Processor `2l−1`: `k_d·I·(N·L)`, `x = 1`.
    Diffuse,
    /// Processor `2l`: `k_s·I·(N·H)^m`, `x = m`.
    Specular,
}

impl Role {
    pub fn name(self) -> &'static str {
        match self {
            Role::Ambient => "ambient",
            Role::Diffuse => "diffuse",
            Role::Specular => "specular",
        }
    }
}

/// Processor `index` of a pipeline: its role and the light slot it belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Processor {
    pub index: usize,
    pub role: Role,
    /// The light slot (0 for the ambient processor).
    pub slot: u16,
}

impl Processor {
    /// Rule 1: the role and slot of processor `index`.
    pub fn of(index: usize) -> Processor {
        let (role, slot) = match index {
            0 => (Role::Ambient, 0),
            i if i % 2 == 1 => (Role::Diffuse, i.div_ceil(2) as u16),
            i => (Role::Specular, (i / 2) as u16),
        };
        Processor { index, role, slot }
    }

    /// Rule 1 inverted: the processors `slot` loads (`0..1` for slot 0, `2l−1..2l+1` for `l`).
    pub fn of_slot(slot: u16) -> Range<usize> {
        match slot as usize {
            0 => 0..1,
            l => 2 * l - 1..2 * l + 1,
        }
    }

    /// A short label for tables and plots: `amb`, `d1`, `s1`, ...
    pub fn label(self) -> String {
        match self.role {
            Role::Ambient => "amb".into(),
            Role::Diffuse => format!("d{}", self.slot),
            Role::Specular => format!("s{}", self.slot),
        }
    }
}

/// One shadow counter of `bits` bits (rule 2).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct ShadowCounter(i32);

impl ShadowCounter {
    /// The counter's value.
    pub fn value(self) -> i32 {
        self.0
    }

    /// Whether the light reaches a surface arriving now (the counter is 0).
    #[inline]
    pub fn lit(self) -> bool {
        self.0 == 0
    }

    /// A *new pixel*: back to 0.
    #[inline]
    pub fn reset(&mut self) {
        self.0 = 0;
    }

    /// One shadow polygon passing: +1 if it opens, −1 if it closes; `false` where that would
    /// leave the `bits`-bit range (the counter saturates: it keeps its value).
    #[inline]
    pub fn count(&mut self, opens: bool, bits: u32) -> bool {
        // In i64, so that any width up to 32 bits has its bounds.
        let max = (1i64 << (bits - 1)) - 1;
        let next = self.0 as i64 + if opens { 1 } else { -1 };
        let fits = next <= max && next >= -max - 1;
        if fits {
            self.0 = next as i32;
        }
        fits
    }
}

/// The shadow counters of a pipeline's light slots, one per slot (slot 0, the ambient
/// processor's, never counts), as the fast path and the renderer keep them: a light pair's two
/// processors see the same polygons, so one counter stands for both. Each counts as a
/// [`ShadowCounter`]; the values lie side by side for the float lanes' lit masks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShadowCounters {
    values: Vec<i32>,
    bits: u32,
}

/// The width the renderer's float and Gouraud paths count with: wider than any pixel's list of
/// shadow polygons can reach, so that it never saturates.
pub const UNBOUNDED_COUNTER_BITS: u32 = 32;

impl ShadowCounters {
    /// The counters of slots `0..=pairs`, each `bits` wide, all 0.
    pub fn new(pairs: usize, bits: u32) -> ShadowCounters {
        ShadowCounters {
            values: vec![0; pairs + 1],
            bits,
        }
    }

    /// A *new pixel*: every counter back to 0.
    #[inline]
    pub fn reset(&mut self) {
        self.values.iter_mut().for_each(|v| *v = 0);
    }

    /// A shadow polygon of slot `light` passes; `false` where its counter saturates. A polygon
    /// of slot 0 or of a slot the pipeline lacks is no processor's (the golden processors
    /// ignore it too; readers refuse it).
    #[inline]
    pub fn count(&mut self, light: u16, opens: bool) -> bool {
        match self.values.get_mut(light as usize) {
            Some(v) if light > 0 => {
                let mut c = ShadowCounter(*v);
                let fits = c.count(opens, self.bits);
                *v = c.0;
                fits
            }
            _ => true,
        }
    }

    /// The counter of slot `l`.
    #[inline]
    pub fn get(&self, l: usize) -> ShadowCounter {
        ShadowCounter(self.values[l])
    }

    /// Slots `0..=pairs`.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The lit mask of a surface arriving now: bit `l − 1` set where slot `l`'s counter is 0
    /// (slots 1 to 64).
    #[inline]
    pub fn lit_mask(&self) -> u64 {
        self.values[1..]
            .iter()
            .enumerate()
            .fold(0u64, |m, (i, &c)| m | ((c == 0) as u64) << i)
    }

    /// Every slot's value, slot 0 first.
    #[inline]
    pub fn values(&self) -> &[i32] {
        &self.values
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn processors_and_slots_invert_each_other() {
        let roles: Vec<(Role, u16)> = (0..5)
            .map(|i| (Processor::of(i).role, Processor::of(i).slot))
            .collect();
        assert_eq!(
            roles,
            [
                (Role::Ambient, 0),
                (Role::Diffuse, 1),
                (Role::Specular, 1),
                (Role::Diffuse, 2),
                (Role::Specular, 2)
            ]
        );
        for slot in 0..300u16 {
            for i in Processor::of_slot(slot) {
                assert_eq!(Processor::of(i).slot, slot);
            }
        }
        assert_eq!(Processor::of(4).label(), "s2");
    }

    #[test]
    fn a_counter_saturates_at_its_bounds() {
        // 3 bits: -4..=3.
        let mut c = ShadowCounter::default();
        assert!((0..3).all(|_| c.count(true, 3)));
        assert!(!c.count(true, 3));
        assert_eq!(c.value(), 3);
        assert!((0..7).all(|_| c.count(false, 3)));
        assert!(!c.count(false, 3));
        assert_eq!(c.value(), -4);
        let mut wide = ShadowCounter::default();
        assert!(wide.count(true, UNBOUNDED_COUNTER_BITS));
    }

    #[test]
    fn the_lit_mask_names_the_pairs_at_zero() {
        let mut c = ShadowCounters::new(3, 4);
        c.count(2, true);
        assert_eq!(c.lit_mask(), 0b101);
        assert!(c.count(0, true), "slot 0 never counts");
        assert_eq!(c.get(0).value(), 0);
        c.reset();
        assert_eq!(c.lit_mask(), 0b111);
    }
}
