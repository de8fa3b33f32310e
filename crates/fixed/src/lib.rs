//! Number formats, profiles and look-up tables of the PROOF shading processors.
//!
//! Paper section 3.1: "The intensities as well as the reflection and the highlight coefficient
//! are represented as integers whereas vectors are represented as 2's-complement fix-point
//! numbers." Every width comes from a [`Profile`]; every format is its own type
//! ([`format`]); every rounding and saturation is a named operation ([`round`]); the
//! exponentiation and `1/sqrt(x)` units are table based ([`table`], [`unit`]).

pub mod format;
pub mod input;
pub mod profile;
pub mod round;
pub mod table;
pub mod unit;

pub use format::{
    AttenuationCoefficient, Coefficient, Dot, Intensity, LightIntensity, VecComp, Vector,
};
pub use profile::{Profile, ProfileError};
pub use table::{Table, TableFunction};
pub use unit::{AttenuationUnit, ExponentUnit, Normalized, RsqrtUnit, Units};
