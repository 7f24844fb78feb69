#![no_main]

// sound_decode: see crates/fuzzing/src (the check, shared with the corpus replay test).

libfuzzer_sys::fuzz_target!(|data: &[u8]| kinema_fuzzing::sound::check(data));
