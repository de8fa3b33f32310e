#![no_main]
//! Fuzz target `obj`: see proof_cli::fuzz::obj.
libfuzzer_sys::fuzz_target!(|data: &[u8]| proof_cli::fuzz::obj(data));
