#![no_main]
//! Fuzz target `stream`: see proof_cli::fuzz::stream.
libfuzzer_sys::fuzz_target!(|data: &[u8]| proof_cli::fuzz::stream(data));
