#![no_main]

// bvh_round_trip: see crates/fuzzing/src (the check, shared with the corpus replay test).

libfuzzer_sys::fuzz_target!(|data: &[u8]| kinema_fuzzing::bvh::check_parse(data));
