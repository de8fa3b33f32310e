#![no_main]
//! Fuzz target `scene`: see proof_cli::fuzz::scene.
libfuzzer_sys::fuzz_target!(|data: &[u8]| proof_cli::fuzz::scene(data));
