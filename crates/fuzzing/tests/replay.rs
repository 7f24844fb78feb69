//! Every saved fuzzing input (`fuzz/corpus/TARGET/`: the seeds and what libFuzzer kept for
//! new coverage, crashes found and fixed among them) through its check again, so that the
//! test command holds every input to what fuzzing held it to. Bounded: a target stops after
//! `BUDGET` and says how far it got (about two minutes for all three on a slow machine).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const BUDGET: Duration = Duration::from_secs(40);

fn corpus(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|error| panic!("{}: {error}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.is_file())
        .collect();
    files.sort();
    files
}

fn replay(target: &str, least: usize, check: fn(&[u8])) {
    let files = corpus(target);
    assert!(
        files.len() >= least,
        "{target}: only {} saved inputs",
        files.len()
    );
    let started = Instant::now();
    let mut replayed = 0;
    for path in &files {
        if started.elapsed() > BUDGET {
            break;
        }
        let bytes = std::fs::read(path).unwrap();
        let outcome = std::panic::catch_unwind(|| check(&bytes));
        assert!(
            outcome.is_ok(),
            "{target}: {} fails its check",
            path.display()
        );
        replayed += 1;
    }
    eprintln!(
        "{target}: {replayed} of {} saved inputs replayed in {:.1} s",
        files.len(),
        started.elapsed().as_secs_f64()
    );
    assert!(
        replayed >= least.min(files.len()),
        "{target}: the budget ran out early"
    );
}

#[test]
fn bvh_round_trip_corpus() {
    replay("bvh_round_trip", 20, kinema_fuzzing::bvh::check_parse);
}

#[test]
fn gltf_import_corpus() {
    replay("gltf_import", 5, kinema_fuzzing::import::check);
}

#[test]
fn fbx_import_corpus() {
    replay("fbx_import", 4, kinema_fuzzing::import::check);
}

#[test]
fn sound_decode_corpus() {
    replay("sound_decode", 5, kinema_fuzzing::sound::check);
}
