//! Benchmarks of the fast paths (docs/bench.md): the paper's shading workload ([`workload`]), the peer
//! harness that runs the same work on Mesa's llvmpipe ([`peer`]), and what the two benchmarks
//! (`benches/shading.rs`, `benches/render.rs`) share: timing ([`measure`]), image comparison
//! ([`compare`]) and the mesh view ([`view`]). docs/bench.md tells how to run them.

pub mod compare;
pub mod fast;
pub mod measure;
pub mod peer;
pub mod view;
pub mod workload;

pub use compare::{compare, Difference};
pub use measure::{time_runs, RunTimes};
pub use peer::{Peer, PeerError};
pub use workload::{Workload, PAPER_SEED};
