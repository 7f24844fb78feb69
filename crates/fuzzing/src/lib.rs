//! What Kinema promises of every input a user can hand it, as checks that fuzzing and the
//! tests share: any bytes give a value or an error, never a panic, a hang or unbounded
//! memory, and what reads must hold together. `fuzz/` runs each under libFuzzer (one target
//! a module); `tests/replay.rs` runs them over the saved corpora in `fuzz/corpus/` on every
//! `scripts/test`, so a crash found once stays fixed.

pub mod bvh;
pub mod import;
pub mod sound;
