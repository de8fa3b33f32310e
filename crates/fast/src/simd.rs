//! The SIMD level the lane kernels run at: detected once, forced lower by `PROOF_SIMD`.
//!
//! Rules this module keeps (the soundness of every lane type rests on them):
//!
//! 1. A [`Simd`] exists only for a level whose CPU features were detected on this machine
//!    ([`Simd::detected`], [`Simd::new`], [`Simd::available`]); its field is private.
//! 2. The lane types that issue a level's instructions (`crate::lanes`) are private to this
//!    crate, and are only made inside [`Simd::dispatch`]'s entry for that level, a function
//!    compiled with the level's target features and called only for a `Simd` of that level.
//! 3. Every level computes the same bits: the exact kernels the golden model's integers, the
//!    float kernels the same IEEE f32 operations in the same order (no FMA contraction, one
//!    polynomial power), so a level changes the speed and nothing else.

use std::fmt;
use std::sync::OnceLock;

/// A SIMD level, from the widest down.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Level {
    /// x86-64 AVX-512 F, BW, CD and VL: 16 lanes of 32 bits, tables in registers.
    Avx512,
    /// x86-64 AVX2 (with FMA, as every AVX2 CPU has it): 8 lanes of 32 bits.
    Avx2,
    /// aarch64 Advanced SIMD: 4 lanes of 32 bits.
    Neon,
    /// Plain Rust over 8-lane arrays, vectorized by the compiler for the build's baseline.
    Portable,
}

impl Level {
    /// Every level, widest first.
    pub const ALL: [Level; 4] = [Level::Avx512, Level::Avx2, Level::Neon, Level::Portable];

    /// The name `PROOF_SIMD` takes and the benchmarks print.
    pub fn name(self) -> &'static str {
        match self {
            Level::Avx512 => "avx512",
            Level::Avx2 => "avx2",
            Level::Neon => "neon",
            Level::Portable => "portable",
        }
    }

    /// Whether this CPU has the level's features.
    pub fn is_available(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Level::Avx512 => {
                is_x86_feature_detected!("avx512f")
                    && is_x86_feature_detected!("avx512bw")
                    && is_x86_feature_detected!("avx512cd")
                    && is_x86_feature_detected!("avx512vl")
            }
            #[cfg(target_arch = "x86_64")]
            Level::Avx2 => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            #[cfg(target_arch = "aarch64")]
            Level::Neon => std::arch::is_aarch64_feature_detected!("neon"),
            Level::Portable => true,
            #[allow(unreachable_patterns)]
            _ => false,
        }
    }
}

impl fmt::Display for Level {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a level cannot be had.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SimdError {
    /// `PROOF_SIMD` names no level.
    Unknown(String),
    /// The CPU lacks the level's features.
    Unavailable { level: Level, detected: Level },
}

impl fmt::Display for SimdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimdError::Unknown(s) => write!(
                f,
                "PROOF_SIMD={s:?} names no SIMD level (one of avx512, avx2, neon, portable)"
            ),
            SimdError::Unavailable { level, detected } => write!(
                f,
                "PROOF_SIMD={level}: this CPU lacks it (it has {}; the widest is {detected})",
                Simd::available()
                    .iter()
                    .map(|s| s.level().name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }
}

impl std::error::Error for SimdError {}

/// A SIMD level this CPU was found to have: the proof that its kernels may run (rule 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Simd(Level);

impl Simd {
    /// The widest level this CPU has (detected once).
    pub fn detected() -> Simd {
        static DETECTED: OnceLock<Simd> = OnceLock::new();
        *DETECTED.get_or_init(|| {
            let level = Level::ALL.into_iter().find(|l| l.is_available());
            Simd(level.unwrap_or(Level::Portable))
        })
    }

    /// `level`, if this CPU has it.
    pub fn new(level: Level) -> Result<Simd, SimdError> {
        if level.is_available() {
            Ok(Simd(level))
        } else {
            Err(SimdError::Unavailable {
                level,
                detected: Simd::detected().0,
            })
        }
    }

    /// Every level this CPU has, widest first (the tests run each).
    pub fn available() -> Vec<Simd> {
        Level::ALL
            .into_iter()
            .filter(|l| l.is_available())
            .map(Simd)
            .collect()
    }

    /// The level `PROOF_SIMD` asks for (unset or empty: the detected one), read once.
    pub fn from_env() -> Result<Simd, SimdError> {
        static FROM_ENV: OnceLock<Result<Simd, SimdError>> = OnceLock::new();
        FROM_ENV
            .get_or_init(|| match std::env::var("PROOF_SIMD") {
                Ok(s) if !s.trim().is_empty() => {
                    let name = s.trim().to_ascii_lowercase();
                    match Level::ALL.into_iter().find(|l| l.name() == name) {
                        Some(level) => Simd::new(level),
                        None => Err(SimdError::Unknown(s)),
                    }
                }
                _ => Ok(Simd::detected()),
            })
            .clone()
    }

    /// The level the kernels use unless told otherwise: [`Simd::from_env`]. Programs call
    /// `from_env` first to report a bad `PROOF_SIMD`; here it is a panic with that message.
    pub fn active() -> Simd {
        Simd::from_env().unwrap_or_else(|e| panic!("{e}"))
    }

    pub fn level(self) -> Level {
        self.0
    }

    /// Run `k` with the lane types of this level (rule 2).
    #[inline]
    pub(crate) fn dispatch<K: Kernel>(self, k: K) -> K::Output {
        use crate::lanes::Portable;
        match self.0 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: a `Simd` of this level exists only where its features were detected.
            Level::Avx512 => unsafe { entry_avx512(k) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            Level::Avx2 => unsafe { entry_avx2(k) },
            #[cfg(target_arch = "aarch64")]
            // SAFETY: as above.
            Level::Neon => unsafe { entry_neon(k) },
            _ => k.run::<Portable>(),
        }
    }
}

/// The integer and float lanes of one level.
pub(crate) trait Isa {
    type I: crate::lanes::Lanes;
    type F: crate::lanes::FloatLanes<I = Self::I>;
}

/// A kernel written once over the lanes of any level (`run` must be `#[inline(always)]`, so
/// that its body is compiled with the entry's target features).
pub(crate) trait Kernel {
    type Output;
    fn run<S: Isa>(self) -> Self::Output;
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512cd,avx512vl")]
unsafe fn entry_avx512<K: Kernel>(k: K) -> K::Output {
    k.run::<crate::lanes::Avx512>()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn entry_avx2<K: Kernel>(k: K) -> K::Output {
    k.run::<crate::lanes::Avx2>()
}

#[cfg(target_arch = "aarch64")]
#[target_feature(enable = "neon")]
unsafe fn entry_neon<K: Kernel>(k: K) -> K::Output {
    k.run::<crate::lanes::Neon>()
}
