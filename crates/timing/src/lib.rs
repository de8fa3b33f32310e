//! The timing model of the shading stage (paper section 4): Table 4's cycle counts as data of
//! the profile ([`cycles`]), Table 5's cost model as functions ([`cost`]), and a cycle-accurate
//! simulation of one pipeline of `2(P+R)+1` processors ([`pipeline`]) and of `p` parallel
//! pipelines fed with a real command stream ([`frame`]). `docs/timing.md` describes the model
//! and every choice it makes; `docs/interpretations.md` (section "Timing") lists them.

pub mod cost;
pub mod cycles;
pub mod device;
pub mod frame;
pub mod pipeline;
pub mod pipelined;
pub mod search;

pub use cost::{table5, CostInput, CostModel};
pub use cycles::{load_words, Cycles, SlotKind};
pub use frame::{simulate, Deal, FrameReport, PipelineReport, Report, SimConfig};
pub use pipeline::{Feed, ProcessorStats, TimedPipeline};
pub use pipelined::Pipelined;
pub use search::fewest_pipelines;

/// Why a timing computation cannot be done: said in the paper's terms, never a panic.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimingError {
    #[error("{0}")]
    Input(String),
    #[error("command {index} ({name}): {message}")]
    Command {
        index: usize,
        name: &'static str,
        message: String,
    },
}
