//! The shading stage: a pipeline of `2(P+R)+1` shading processors, each computing
//! `I_out = I_in + k·I·(N·A)^x` (equation 5) in fixed point, bit for bit as the hardware would.
//!
//! This is the golden model: every other face (fast path, RTL, timing model) is checked
//! against it. It favours clarity over speed.

pub mod pipeline;
pub mod processor;

pub use pipeline::{Pipeline, PixelPosition, Saturations, ShadedObject, Step};
pub use processor::ShadingProcessor;
pub use proof_stream::{Processor, Role};
