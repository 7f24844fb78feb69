//! Every file a command opens comes in through `kinema_core::import`, told by content: a
//! glTF the command line wrote opens in `info`, `positions` and `convert` with the joints and
//! positions of the BVH it came from; a BVH with another extension opens; a file of no format
//! Kinema reads gets the one message that lists what it reads.

use crate::common;

use common::kinema;

const WALK: &str = "corpus/cmu_12_01_walk_crlf.bvh";

fn json(output: &std::process::Output) -> serde_json::Value {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).unwrap()
}

#[test]
fn a_gltf_and_a_bvh_by_any_name_open_in_every_command() {
    let dir = common::out_dir("import_seam", "formats");
    let walk = common::require_file!(WALK);
    let glb = dir.join("walk.glb");
    common::kinema_ok(&[
        "convert",
        walk.to_str().unwrap(),
        "-o",
        glb.to_str().unwrap(),
    ]);
    // The glTF under a name that says nothing, and the BVH under a text file's.
    let unnamed = dir.join("walk.take");
    std::fs::copy(&glb, &unnamed).unwrap();
    let as_text = dir.join("walk.txt");
    std::fs::copy(&walk, &as_text).unwrap();

    let info = |path: &std::path::Path| json(&kinema(&["info", path.to_str().unwrap(), "--json"]));
    let bvh = info(&walk);
    for path in [&glb, &unnamed, &as_text] {
        let other = info(path);
        for key in ["joints", "frames"] {
            assert_eq!(other[key], bvh[key], "{}: {key}", path.display());
        }
    }
    let positions = |path: &std::path::Path| {
        let out = kinema(&[
            "positions",
            path.to_str().unwrap(),
            "--frame",
            "40",
            "--format",
            "json",
        ]);
        json(&out)
    };
    let (want, have) = (positions(&walk), positions(&unnamed));
    assert_eq!(
        want["joints"], have["joints"],
        "the same points, named alike"
    );
    let flat = |value: &serde_json::Value| -> Vec<f64> {
        let points = value["frames"][0]["positions"].as_array().unwrap();
        let coordinates = points.iter().flat_map(|point| point.as_array().unwrap());
        coordinates.map(|c| c.as_f64().unwrap()).collect()
    };
    let (want, have) = (flat(&want), flat(&have));
    assert_eq!(want.len(), have.len());
    assert!(want.len() > 60, "{} coordinates", want.len());
    let worst = want
        .iter()
        .zip(&have)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-2,
        "the glTF's positions are {worst} off the BVH's (in its units)"
    );
    // And back to BVH from the unnamed glTF.
    let back = dir.join("back.bvh");
    common::kinema_ok(&[
        "convert",
        unnamed.to_str().unwrap(),
        "-o",
        back.to_str().unwrap(),
    ]);
    assert_eq!(info(&back)["frames"], bvh["frames"]);
}

#[test]
fn a_file_of_no_known_format_gets_one_message_in_every_command() {
    let dir = common::out_dir("import_seam", "unknown");
    let notes = dir.join("notes.dat");
    std::fs::write(&notes, "take 3, good\n").unwrap();
    let path = notes.to_str().unwrap();
    let out = dir.join("out.bvh");
    let expected = format!(
        "{path}: error: not a motion file Kinema reads: it reads BVH (.bvh), glTF (.glb, .gltf), FBX (.fbx); this one starts with \"take 3, good\""
    );
    for args in [
        vec!["info", path],
        vec!["positions", path],
        vec!["convert", path, "-o", out.to_str().unwrap()],
        vec!["lint", path],
    ] {
        let output = kinema(&args);
        assert!(!output.status.success(), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(&expected), "{args:?}: {stderr}");
    }
    let check = kinema(&["check", path]);
    assert_eq!(String::from_utf8_lossy(&check.stdout).trim(), expected);
}
