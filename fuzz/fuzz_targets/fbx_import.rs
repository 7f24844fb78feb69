#![no_main]

// fbx_import: see crates/fuzzing/src/import.rs (the check, shared with the corpus replay
// test), from a corpus of FBX files (ufbx reads them; its limits bound what a file can ask).
libfuzzer_sys::fuzz_target!(|data: &[u8]| kinema_fuzzing::import::check(data));
