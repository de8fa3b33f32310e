//! The commands of `proof` as a library: `src/main.rs` parses the command line and calls
//! them; the fuzz targets (`fuzz/`) and their regression tests call [`fuzz`].

pub mod accuracy;
pub mod cost;
pub mod explore;
pub mod fuzz;
pub mod output;
pub mod plot;
pub mod render;
pub mod rtl;
pub mod shade;
pub mod simulate;
pub mod stream_cmd;
pub mod tables;
