#![no_main]
//! Fuzz target `ply`: see proof_cli::fuzz::ply.
libfuzzer_sys::fuzz_target!(|data: &[u8]| proof_cli::fuzz::ply(data));
