#![no_main]
//! Fuzz target `render`: see proof_cli::fuzz::render.
libfuzzer_sys::fuzz_target!(|data: &[u8]| proof_cli::fuzz::render(data));
