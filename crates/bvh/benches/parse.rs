//! Parse throughput on real motion, beside bvh_anim (the Rust peer) on the same bytes.
//!
//! `cargo bench -p kinema-bvh --bench parse`. Criterion reports throughput in MiB/s.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn parse_benches(c: &mut Criterion) {
    // The largest corpus file: CMU 14_14, 3.3 MB, 4653 frames of 31 joints.
    const LARGEST: &str = "corpus/cmu_14_14_animdraw.bvh";
    let Some(path) = kinema_testkit::file(LARGEST) else {
        println!("skipped the parse benches: {LARGEST} is only in ../shared, which is not here");
        return;
    };
    let largest = std::fs::read(&path).unwrap();
    let mut group = c.benchmark_group("parse cmu_14_14 (3.3 MB)");
    group.throughput(Throughput::Bytes(largest.len() as u64));
    group.bench_function("kinema-bvh, 1 thread", |b| {
        b.iter(|| kinema_bvh::parse_single_threaded(black_box(&largest)).unwrap())
    });
    group.bench_function("kinema-bvh, 2 threads", |b| {
        b.iter(|| kinema_bvh::parse(black_box(&largest)).unwrap())
    });
    group.bench_function("bvh_anim 0.4", |b| {
        b.iter(|| bvh_anim::from_bytes(black_box(&largest[..])).unwrap())
    });
    group.finish();

    let big = kinema_testkit::synthetic::repeat_motion_rows(&largest, 100_000_000);
    let mut group = c.benchmark_group("parse 100 MB of repeated CMU frames");
    group.throughput(Throughput::Bytes(big.len() as u64));
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    group.bench_function("kinema-bvh, 1 thread", |b| {
        b.iter(|| kinema_bvh::parse_single_threaded(black_box(&big)).unwrap())
    });
    group.bench_function("kinema-bvh, 2 threads", |b| {
        b.iter(|| kinema_bvh::parse(black_box(&big)).unwrap())
    });
    group.bench_function("bvh_anim 0.4", |b| {
        b.iter(|| bvh_anim::from_bytes(black_box(&big[..])).unwrap())
    });
    group.finish();
}

criterion_group!(benches, parse_benches);
criterion_main!(benches);
