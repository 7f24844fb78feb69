#![no_main]

// gltf_import: see crates/fuzzing/src/import.rs (the check, shared with the corpus replay test).
//
// libfuzzer-sys aborts on any panic before it unwinds; a quiet hook is put in its place so
// that a panic inside the gltf crate reaches the guard that turns it into the file's error
// (`kinema_core::gltf::read_bytes`), which is what is under test (and quiet, since printing
// each caught panic's backtrace would cost most of the time). Any other panic still unwinds
// to libfuzzer-sys, which aborts: a crash, its input saved in fuzz/artifacts/.
libfuzzer_sys::fuzz_target!(
    init: std::panic::set_hook(Box::new(|_| {})),
    |data: &[u8]| kinema_fuzzing::import::check(data)
);
