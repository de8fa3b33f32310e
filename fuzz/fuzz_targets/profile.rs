#![no_main]
//! Fuzz target `profile`: see proof_cli::fuzz::profile.
libfuzzer_sys::fuzz_target!(|data: &[u8]| proof_cli::fuzz::profile(data));
