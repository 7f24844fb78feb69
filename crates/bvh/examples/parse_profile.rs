//! Parses one file over and over, on one thread (or two with a third argument `2`): a target
//! for a profiler, where criterion's own work would blur the picture.
//!
//! `cargo build --profile bench -p kinema-bvh --example parse_profile`, then
//! `valgrind --tool=callgrind --branch-sim=yes target/release/examples/parse_profile FILE 20`
//! (instruction and mispredicted-branch counts per function), or run it alone for the best
//! time of the repeats.

use std::time::{Duration, Instant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: parse_profile FILE [REPEATS] [THREADS]")?;
    let repeats: u32 = args.next().map_or(Ok(50), |text| text.parse())?;
    let parse = match args.next().as_deref() {
        None | Some("1") => kinema_bvh::parse_single_threaded,
        Some("2") => kinema_bvh::parse,
        Some(other) => return Err(format!("THREADS is 1 or 2, not {other}").into()),
    };
    let bytes = std::fs::read(&path)?;
    let mut best = Duration::MAX;
    let mut values = 0;
    for _ in 0..repeats {
        let started = Instant::now();
        let bvh = parse(std::hint::black_box(&bytes))?;
        best = best.min(started.elapsed());
        values = bvh.motion().values().len();
    }
    let seconds = best.as_secs_f64();
    println!(
        "{path}: {} bytes, {values} values, best of {repeats}: {:.3} ms, {:.0} MB/s",
        bytes.len(),
        seconds * 1e3,
        bytes.len() as f64 / seconds / 1e6
    );
    Ok(())
}
