//! The command stream of section 3.2: the one contract between the object stage (its only
//! producer) and every face that consumes it (golden model, fast path, timing model, RTL test
//! bench). See `docs/stream.md` for the file format.

pub mod binary;
pub mod command;
pub mod error;
pub mod processor;
pub mod random;
pub mod read;
pub mod stats;
pub mod text;
pub mod validate;
pub mod world;

pub use command::*;
pub use error::{Location, StreamError};
pub use processor::{Processor, Role, ShadowCounter, ShadowCounters, UNBOUNDED_COUNTER_BITS};
pub use read::{read_any, read_file};
pub use world::{EncodeError, Encoder, WorldLight, WorldSpot, WorldSurface};
