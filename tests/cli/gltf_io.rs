//! glTF out and back in: every corpus and wild file exports, passes the Khronos
//! glTF-Validator (the npm package, run with Node) and reads back to the positions it came
//! from, in the BVH's own units and axes; the options and the bad requests of
//! `convert -o OUT.glb|.gltf`; and the errors of reading what is not a skinned animation.

use crate::common;

use std::path::PathBuf;

use common::kinema;
use common::validator::assert_valid;
use glam::Vec3;
use kinema_core::gltf::{self, GltfOptions, Scene};
use kinema_core::pose::{PoseEvaluator, TranslationMode};

fn out_dir(name: &str) -> PathBuf {
    common::out_dir("gltf", name)
}

/// Every point's position at every frame (the rest pose for a 0-frame file).
fn positions(bvh: &kinema_bvh::Bvh) -> Vec<Vec<Vec3>> {
    let evaluator =
        PoseEvaluator::new(bvh.skeleton(), bvh.motion(), TranslationMode::Auto).unwrap();
    let mut pose = evaluator.new_pose();
    (0..evaluator.frame_count())
        .map(|frame| {
            evaluator.evaluate_frame(frame, &mut pose);
            pose.positions().collect()
        })
        .collect()
}

#[test]
fn every_file_exports_passes_the_validator_and_reads_back_where_it_was() {
    let dir = out_dir("every_file");
    let mut written = Vec::new();
    for path in common::valid_files() {
        let name = common::file_name(&path);
        let bvh = kinema_bvh::load(&path).unwrap();
        let exported = gltf::export(&bvh, &GltfOptions::default(), &name)
            .unwrap_or_else(|error| panic!("{name}: {error}"));
        assert!(exported.vertex_count > 0, "{name}: a mannequin");
        let out = dir.join(format!("{name}.glb"));
        std::fs::write(&out, &exported.bytes).unwrap();
        written.push(out);

        if bvh.motion().frame_count() == 0 {
            continue;
        }
        // Back in the BVH's own units and axes, at every frame.
        let back = kinema_core::import::from_bytes(&exported.bytes)
            .unwrap_or_else(|error| panic!("{name} back: {error}"))
            .bvh;
        let (want, have) = (positions(&bvh), positions(&back));
        assert_eq!(want.len(), have.len(), "{name}: frame count");
        let size = want
            .iter()
            .flatten()
            .fold(0.0f32, |m, p| m.max(p.abs().max_element()));
        let names = back.skeleton().joints().len();
        for (frame, (want, have)) in want.iter().zip(&have).enumerate() {
            // The joints come back in the same order; End Sites too.
            for (point, (a, b)) in want.iter().zip(have).enumerate().take(names) {
                assert!(
                    a.distance(*b) <= 1e-4 * size.max(1.0),
                    "{name}: point {point} at frame {frame}: {a} read back as {b}"
                );
            }
        }
    }
    assert_valid(&written, &[]);
}

#[test]
fn figures_come_out_in_metres_standing_up_y() {
    // Z-up in inches, Z-up in millimetres, Y-up in centimetres, CMU's unknown units.
    for file in [
        "corpus/bvh_anim_test_simple.bvh",
        "corpus/pybvh_bvh_example.bvh",
        "wild/kinect2_spinebase_test.bvh",
        "corpus/mixamo_freebvh_bvhpython.bvh",
        "corpus/cmu_12_01_walk_crlf.bvh",
    ] {
        let Some(path) = common::file(file) else {
            eprintln!("{file}: not in this set, skipped");
            continue;
        };
        let bvh = kinema_bvh::load(&path).unwrap();
        let exported = gltf::export(&bvh, &GltfOptions::default(), file).unwrap();
        let (document, buffers, _) = ::gltf::import_slice(&exported.bytes).unwrap();
        let scene = Scene::new(&document, &buffers).unwrap();
        let mut world = Vec::new();
        let points = bvh.skeleton().joints().len() + bvh.skeleton().end_sites().len();
        let frame = bvh.motion().frame_count() / 2;
        scene.world_at(
            (frame as f64 * bvh.motion().frame_time()) as f32,
            &mut world,
        );
        let (low, high) =
            world[..points]
                .iter()
                .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(low, high), w| {
                    (
                        low.min(w.translation.into()),
                        high.max(w.translation.into()),
                    )
                });
        let size = high - low;
        assert!(
            (1.0..2.2).contains(&size.y),
            "{file}: {size} m: a person stands 1 to 2.2 m tall in Y"
        );
        assert!(
            size.y > size.x && size.y > size.z,
            "{file}: {size}: upright"
        );
    }
}

#[test]
fn the_text_form_without_mesh_and_a_rest_pose_validate_too() {
    let dir = out_dir("forms");
    let walk = common::require_file!("corpus/cmu_12_01_walk_crlf.bvh");
    let text = dir.join("walk.gltf");
    let output = kinema(&[
        "convert",
        walk.to_str().unwrap(),
        "-o",
        text.to_str().unwrap(),
        "--no-mesh",
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&text).unwrap()).unwrap();
    assert!(
        json.get("meshes").is_none(),
        "--no-mesh leaves the mesh out"
    );
    assert!(
        json["buffers"][0]["uri"]
            .as_str()
            .unwrap()
            .starts_with("data:application/octet-stream;base64,")
    );
    assert_eq!(json["nodes"][0]["name"], "Hips");
    assert!(
        (json["nodes"].as_array().unwrap().iter()).any(|node| node["name"] == "Head_End"),
        "End Sites named as `kinema positions` names them"
    );

    // A file of 0 frames: its rest pose, no animation.
    let truncated = common::require_file!("corpus/bvhio_bar_truncated.bvh");
    let rest = dir.join("rest.glb");
    let output = kinema(&[
        "convert",
        truncated.to_str().unwrap(),
        "-o",
        rest.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (document, _, _) = ::gltf::import(&rest).unwrap();
    assert_eq!(document.animations().count(), 0);
    assert_eq!(document.meshes().count(), 1);
    // Without the mesh, the skin is there for importers to find the skeleton by.
    assert_valid(&[text], &["UNUSED_OBJECT\" at \"/skins/0\""]);
    assert_valid(std::slice::from_ref(&rest), &[]);
    // Reading it back says why it cannot.
    let output = kinema(&[
        "convert",
        rest.to_str().unwrap(),
        "-o",
        dir.join("back.bvh").to_str().unwrap(),
    ]);
    assert!(!output.status.success());
    assert!(
        String::from_utf8_lossy(&output.stderr).contains("has no animation"),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn trim_and_fps_choose_the_keys() {
    let dir = out_dir("trim_fps");
    let walk = common::require_file!("corpus/cmu_12_01_walk_crlf.bvh");
    let out = dir.join("walk.glb");
    let output = kinema(&[
        "convert",
        walk.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--trim",
        "120..240",
        "--fps",
        "30",
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (document, _, _) = ::gltf::import(&out).unwrap();
    let animation = document.animations().next().unwrap();
    let input = animation.samplers().next().unwrap().input();
    // 120 frames at 120 fps is 119/120 s long: at 30 fps, keys at 0, 1/30, … 29/30.
    assert_eq!(input.count(), 30);
    let max = input.max().unwrap()[0].as_f64().unwrap();
    assert!((max - 29.0 / 30.0).abs() < 1e-6, "last key at {max} s");
    assert_valid(&[out], &[]);
}

#[test]
fn bvh_to_gltf_to_bvh_keeps_the_units_and_axes_of_the_bvh() {
    let dir = out_dir("round_trip");
    // Z up, in inches.
    let file = common::require_file!("corpus/pybvh_bvh_example.bvh");
    let (glb, back) = (dir.join("example.glb"), dir.join("example.bvh"));
    for (input, output) in [(&file, &glb), (&glb, &back)] {
        let result = kinema(&[
            "convert",
            input.to_str().unwrap(),
            "-o",
            output.to_str().unwrap(),
        ]);
        assert!(
            result.status.success(),
            "{}",
            String::from_utf8_lossy(&result.stderr)
        );
    }
    let (original, returned) = (
        kinema_bvh::load(&file).unwrap(),
        kinema_bvh::load(&back).unwrap(),
    );
    let (want, have) = (positions(&original), positions(&returned));
    assert_eq!(want.len(), have.len());
    for (frame, (want, have)) in want.iter().zip(&have).enumerate() {
        for (a, b) in want.iter().zip(have) {
            assert!(a.distance(*b) < 1e-3, "frame {frame}: {a} came back as {b}");
        }
    }
}

#[test]
fn outputs_and_options_it_cannot_honour_are_refused_and_nothing_is_written() {
    let dir = out_dir("refused");
    let walk = common::require_file!("corpus/cmu_12_01_walk_crlf.bvh");
    let walk = walk.to_str().unwrap();
    let cases: [(&str, &[&str], &str); 4] = [
        ("walk.fbx", &[], "it writes .bvh, .glb, .gltf"),
        ("walk.glb", &["--units", "cm"], "glTF is always in metres"),
        ("walk.glb", &["--up", "z"], "glTF is always Y up"),
        ("walk.bvh", &["--no-mesh"], "a .bvh has no mesh"),
    ];
    for (name, extra, expected) in cases {
        let out = dir.join(name);
        let mut args = vec!["convert", walk, "-o", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let output = kinema(&args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{name} {extra:?} was accepted");
        assert!(stderr.contains(expected), "{name} {extra:?}: {stderr}");
        assert!(!out.exists(), "{name}: nothing written");
    }

    // A rotation that is not a number: named, and nothing written.
    let bvh = kinema_bvh::load(common::require_file!("corpus/cmu_12_01_walk_crlf.bvh")).unwrap();
    let column = common::column(&bvh, "LeftArm", "Xrotation");
    let broken = common::with_values(&bvh, |values, channels| {
        values[5 * channels + column] = f32::NAN
    });
    let error = gltf::export(&broken, &GltfOptions::default(), "broken")
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("`LeftArm`") && error.contains("frame 5"),
        "{error}"
    );
}

#[test]
fn what_is_not_a_skinned_animation_gets_a_clear_message() {
    let dir = out_dir("not_motion");
    let no_skin = dir.join("no_skin.gltf");
    std::fs::write(
        &no_skin,
        r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"name":"Box"}]}"#,
    )
    .unwrap();
    let garbage = dir.join("garbage.glb");
    std::fs::write(&garbage, b"glTF\x02\0\0\0 this is not a glb").unwrap();
    let mut cases = vec![
        (no_skin, "has no skin"),
        (garbage, "not a glTF file kinema can read"),
    ];
    if let Some(shared) = kinema_testkit::shared_dir() {
        // A rigged character without an animation.
        cases.push((
            shared.join("characters/kaykit_mannequin.glb"),
            "has no animation",
        ));
    }
    for (file, expected) in cases {
        let output = kinema(&["info", file.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{}", file.display());
        assert!(
            stderr.contains(expected) && stderr.contains(file.to_str().unwrap()),
            "{}: {stderr}",
            file.display()
        );
    }
}

#[test]
fn a_character_clip_reads_as_a_motion() {
    // CesiumMan: COLLADA-style numbered joints under a turned, scaled armature, a walk clip.
    let Some(shared) = kinema_testkit::shared_or_skip("a_character_clip_reads_as_a_motion") else {
        return;
    };
    let path = shared.join("characters/cesium_man.glb");
    let bvh = kinema_core::import::open(&path).unwrap().bvh;
    assert_eq!(bvh.skeleton().joints().len(), 19);
    assert!(bvh.motion().frame_count() > 10);
    // The file's own world positions, evaluated independently, match the BVH's FK.
    let (document, buffers, _) = ::gltf::import(&path).unwrap();
    let scene = Scene::new(&document, &buffers).unwrap();
    let skin: Vec<usize> = document
        .skins()
        .next()
        .unwrap()
        .joints()
        .map(|j| j.index())
        .collect();
    let mut world = Vec::new();
    let fk = positions(&bvh);
    // Frame 0 is the first key.
    let start = f64::from(scene.key_times()[0]);
    for (frame, points) in fk.iter().enumerate().step_by(7) {
        let seconds = start + frame as f64 * bvh.motion().frame_time();
        scene.world_at(seconds as f32, &mut world);
        for (joint, name) in bvh.skeleton().joints().iter().map(|j| j.name()).enumerate() {
            let node = *skin
                .iter()
                .find(|&&node| document.nodes().nth(node).unwrap().name() == Some(name))
                .unwrap();
            let want = Vec3::from(world[node].translation);
            assert!(
                points[joint].distance(want) < 1e-4,
                "{name} at frame {frame}"
            );
        }
    }
    // Upright: feet below the head.
    let rest = &fk[0];
    let height = rest.iter().map(|p| p.y).fold(f32::MIN, f32::max)
        - rest.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    assert!((0.5..2.5).contains(&height), "{height} m tall along Y");
}
