//! CPU cost of a frame of bodies against bones, side by side in one run: pose evaluation,
//! the per-figure instances (bones and joints) or skin matrices (a body), and the frame's
//! draw data, for 1 and 1,000 characters (copies of CMU 01_01, 31 joints).
//! `cargo bench --bench body`. Target: a body costs the CPU what bones cost.
//!
//! What the GPU adds for a body (its skinning, in the vertex shader) is not in these numbers;
//! `kinema render FILE --bench --bones body` times whole frames, GPU included.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kinema::camera::OrbitCamera;
use kinema::motion_file::MotionFile;
use kinema::pose::TranslationMode;
use kinema::stage::{
    BoneStyle, Character, Figures, FrameSettings, FrameTarget, Look, PosedFigures, Stage,
    StageOptions, UpChoice, draw_data,
};

fn stage() -> Stage {
    let path = kinema_testkit::file("corpus/cmu_01_01_fairmotion.bvh")
        .or_else(|| kinema_testkit::file("corpus/cmu_12_01_walk_crlf.bvh"))
        .expect("a CMU file is vendored");
    let bvh = kinema_bvh::load(&path).unwrap();
    let file = MotionFile::from_path(path, bvh);
    let character = Character::new(file, 0, UpChoice::Auto, TranslationMode::Auto).unwrap();
    Stage::new(vec![character])
}

fn body_against_bones(c: &mut Criterion) {
    let stage = stage();
    let mut camera = OrbitCamera::default();
    let mut group = c.benchmark_group("frame on the CPU: pose, figures, draw data");
    for copies in [1usize, 1000] {
        camera.fit(&stage.bounds(copies), 16.0 / 9.0);
        for (name, bones) in [
            ("bones", BoneStyle::Octahedron),
            ("capsules", BoneStyle::Capsule),
            ("body", BoneStyle::Body),
        ] {
            let options = StageOptions {
                copies,
                look: Look {
                    bones,
                    ..Look::default()
                },
                ..StageOptions::default()
            };
            let settings = FrameSettings {
                copies,
                look: options.look,
                ..FrameSettings::default()
            };
            let mut seconds = 0.0;
            let mut figures = Figures::default();
            group.bench_function(format!("{copies} × {name}"), |b| {
                b.iter(|| {
                    seconds += 1.0 / 60.0;
                    stage.build(seconds, &options, &mut figures);
                    let target = FrameTarget::whole(1280, 720);
                    let cpu = PosedFigures::Cpu;
                    let draw = draw_data(&stage, &figures, cpu, &camera, target, &settings);
                    black_box((draw.bones.len(), draw.joints.len(), draw.bodies.len()))
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, body_against_bones);
criterion_main!(benches);
