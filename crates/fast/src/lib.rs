//! Fast paths of the PROOF shading stage. The golden model (`proof-shading`) is the
//! specification; the exact path here produces the same integers, faster: objects in
//! structure-of-arrays batches, the datapath in 32-bit lanes (16 per AVX-512 register, tables
//! held in registers and read with permutes, not gathers), batches split over the cores.

pub mod encode;
pub mod exact;
pub mod float;
mod lanes;
pub mod pipeline;
pub mod simd;

pub use pipeline::FastPipeline;
pub use simd::{Level, Simd, SimdError};
