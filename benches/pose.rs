//! Pose evaluation: ns per pose on a real 31-joint CMU motion and a 100-joint skeleton, on
//! frames and between frames. `cargo bench --bench pose`.

use std::fmt::Write;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kinema::pose::{PoseEvaluator, Sampling, TranslationMode, Wrap};

/// A 100-joint tree: a 10-joint spine with six 15-joint limbs, all ZXY, moving smoothly.
fn hundred_joint_bvh() -> Vec<u8> {
    let mut text = String::from(
        "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
    );
    let mut joints = 1;
    let mut open = 1;
    for _ in 1..10 {
        writeln!(
            text,
            "JOINT J{joints}\n{{\nOFFSET 0 5 0\nCHANNELS 3 Zrotation Xrotation Yrotation"
        )
        .unwrap();
        joints += 1;
        open += 1;
    }
    for limb in 0..6 {
        for depth in 0..15 {
            writeln!(
                text,
                "JOINT J{joints}\n{{\nOFFSET {} 3 0\nCHANNELS 3 Zrotation Xrotation Yrotation",
                limb as f32 - 2.5
            )
            .unwrap();
            joints += 1;
            if depth == 14 {
                text.push_str("End Site\n{\nOFFSET 0 1 0\n}\n");
            }
        }
        text.push_str(&"}\n".repeat(15));
    }
    text.push_str(&"}\n".repeat(open));
    assert_eq!(joints, 100);
    let frames = 600;
    writeln!(text, "MOTION\nFrames: {frames}\nFrame Time: 0.0083333").unwrap();
    for frame in 0..frames {
        let t = frame as f32 / 120.0;
        write!(text, "{} 90 {}", t, t * 0.5).unwrap();
        for channel in 3..(6 + 99 * 3) {
            write!(
                text,
                " {:.4}",
                40.0 * (t * 1.3 + channel as f32 * 0.7).sin()
            )
            .unwrap();
        }
        text.push('\n');
    }
    text.into_bytes()
}

fn pose_benches(c: &mut Criterion) {
    const CMU_01_01: &str = "corpus/cmu_01_01_fairmotion.bvh";
    let mut motions = Vec::new();
    match kinema_testkit::file(CMU_01_01) {
        Some(path) => motions.push(("31 joints (CMU 01_01)", std::fs::read(path).unwrap())),
        None => println!("skipped the 31-joint pose bench: {CMU_01_01} is only in ../shared"),
    }
    motions.push(("100 joints", hundred_joint_bvh()));
    let mut group = c.benchmark_group("pose");
    for (label, bytes) in &motions {
        let bvh = kinema_bvh::parse(bytes).unwrap();
        let evaluator =
            PoseEvaluator::new(bvh.skeleton(), bvh.motion(), TranslationMode::Replace).unwrap();
        let mut pose = evaluator.new_pose();
        let frame_count = evaluator.frame_count();
        let frame_time = evaluator.frame_time();
        let mut frame = 0;
        group.bench_function(format!("{label}, on a frame"), |b| {
            b.iter(|| {
                frame = (frame + 7) % frame_count;
                evaluator.evaluate_frame(black_box(frame), &mut pose);
                black_box(&pose);
            })
        });
        let mut step = 0u64;
        group.bench_function(format!("{label}, between frames"), |b| {
            b.iter(|| {
                step += 1;
                // 7.37 frames apart: never on a frame, a new blend factor every time.
                let seconds = (step as f64 * 7.37 * frame_time) % evaluator.duration();
                evaluator.evaluate_time(
                    black_box(seconds),
                    Wrap::Loop,
                    Sampling::Interpolate,
                    &mut pose,
                );
                black_box(&pose);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, pose_benches);
criterion_main!(benches);
