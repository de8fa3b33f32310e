//! `proof explore`: the shading system in the browser (docs/explore.md). A loopback HTTP
//! server ([`server`]) answers the embedded page's requests through the JSON API ([`api`]),
//! which runs frames, pixel traces, maps and the cost model through the library crates.

pub mod api;
pub mod server;

pub use api::{Explorer, Refused, View};
pub use server::{Server, MAX_BODY};
