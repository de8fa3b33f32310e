#![no_main]
//! Fuzz target `shade`: see proof_cli::fuzz::shade.
libfuzzer_sys::fuzz_target!(|data: &[u8]| proof_cli::fuzz::shade(data));
