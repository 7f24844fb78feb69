//! FBX through the command line: every file of ../shared/fbx in `info` (its takes, its units
//! and axes), `positions`, `check` and `lint`; each converts to BVH (which `check` passes and
//! which plays as the FBX does) and to glTF (which the Khronos validator passes); `--take`
//! picks a take in every command that reads one; a bad file is refused by path.

use std::path::Path;

use crate::common;

use common::kinema;

fn json(args: &[&str]) -> serde_json::Value {
    let output = common::kinema_ok(args);
    serde_json::from_slice(&output.stdout).unwrap()
}

fn frame_positions(path: &Path, frame: usize) -> Vec<f64> {
    let value = json(&[
        "positions",
        path.to_str().unwrap(),
        "--frame",
        &frame.to_string(),
        "--format",
        "json",
    ]);
    let points = value["frames"][0]["positions"].as_array().unwrap();
    let coordinates = points.iter().flat_map(|point| point.as_array().unwrap());
    coordinates.map(|c| c.as_f64().unwrap()).collect()
}

#[test]
fn every_fbx_file_reads_in_info_positions_and_lint_and_converts_to_bvh_and_gltf() {
    let Some(files) = kinema_testkit::fbx_files("fbx through the CLI") else {
        return;
    };
    let dir = common::out_dir("fbx_in", "convert");
    let mut glbs = Vec::new();
    for path in &files {
        let shown = path.to_str().unwrap();
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let info = json(&["info", shown, "--json"]);
        assert_eq!(info["format"], "FBX", "{stem}");
        assert!(info["file_unit_metres"].as_f64().unwrap() > 0.0, "{stem}");
        assert!(info["file_up_axis"].is_string(), "{stem}");
        assert_eq!(info["take"], info["takes"][0], "{stem}: the first take");
        let frames = info["frames"].as_u64().unwrap() as usize;
        assert!(frames >= 1, "{stem}");

        let bvh = dir.join(format!("{stem}.bvh"));
        common::kinema_ok(&["convert", shown, "-o", bvh.to_str().unwrap()]);
        common::kinema_ok(&["check", bvh.to_str().unwrap()]);
        // The BVH plays what the FBX plays, in the file's own units and axes.
        let middle = frames / 2;
        let (fbx_at, bvh_at) = (frame_positions(path, middle), frame_positions(&bvh, middle));
        assert_eq!(fbx_at.len(), bvh_at.len(), "{stem}");
        let height = info["height"].as_f64().unwrap().max(1e-9);
        let worst = (fbx_at.iter().zip(&bvh_at))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // The BVH file holds 6 significant digits.
        assert!(
            worst <= 1e-4 * height,
            "{stem}: {worst} off at frame {middle}"
        );

        let glb = dir.join(format!("{stem}.glb"));
        common::kinema_ok(&["convert", shown, "-o", glb.to_str().unwrap()]);
        glbs.push(glb);
        let lint = kinema(&["lint", shown]);
        assert!(
            matches!(lint.status.code(), Some(0 | 1)),
            "{stem}: lint ran: {}",
            String::from_utf8_lossy(&lint.stderr)
        );
    }
    common::validator::assert_valid(&glbs, &[]);
}

#[test]
fn take_picks_the_take_in_info_positions_and_convert() {
    let Some(shared) = kinema_testkit::shared_or_skip("fbx takes through the CLI") else {
        return;
    };
    let path = shared.join("fbx/quaternius_blender279_male_casual_skin_multianim_7400_binary.fbx");
    let shown = path.to_str().unwrap();
    let first = json(&["info", shown, "--json"]);
    let takes = first["takes"].as_array().unwrap().clone();
    assert_eq!(takes.len(), 11, "{takes:?}");
    let run = takes[5].as_str().unwrap();
    assert_eq!(run, "HumanArmature|Man_Run");
    let by_name = json(&["info", shown, "--json", "--take", run]);
    let by_index = json(&["info", shown, "--json", "--take", "5"]);
    assert_eq!(by_name["take"], run);
    assert_eq!(by_index["take"], run);
    assert_ne!(
        first["frames"], by_name["frames"],
        "the run is not the clapping"
    );

    let dir = common::out_dir("fbx_in", "takes");
    let out = dir.join("run.bvh");
    common::kinema_ok(&["convert", shown, "--take", run, "-o", out.to_str().unwrap()]);
    let converted = json(&["info", out.to_str().unwrap(), "--json"]);
    assert_eq!(converted["frames"], by_name["frames"]);

    let text = common::kinema_ok(&["info", shown]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("takes:       0 \"HumanArmature|Man_Clapping\", 1 "),
        "{text}"
    );
    assert!(
        text.contains("file space:  1 unit = 0.01 m, y up"),
        "{text}"
    );

    let missing = kinema(&["info", shown, "--take", "Man_Fly"]);
    assert!(!missing.status.success());
    let stderr = String::from_utf8_lossy(&missing.stderr);
    assert!(
        stderr.contains(
            ": error: no take \"Man_Fly\": the file's takes are 0 \"HumanArmature|Man_Clapping\""
        ),
        "{stderr}"
    );
}

#[test]
fn a_broken_fbx_is_refused_by_path_in_every_command() {
    let Some(shared) = kinema_testkit::shared_or_skip("a broken fbx") else {
        return;
    };
    let whole =
        std::fs::read(shared.join("fbx/ufbx_maya2019_sausage_wiggle_skin_take_6100_binary.fbx"))
            .unwrap();
    let dir = common::out_dir("fbx_in", "broken");
    let broken = dir.join("cut.fbx");
    std::fs::write(&broken, &whole[..whole.len() / 2]).unwrap();
    let shown = broken.to_str().unwrap();
    for args in [
        vec!["info", shown],
        vec!["check", shown],
        vec!["positions", shown],
        vec!["lint", shown],
        vec!["convert", shown, "-o", "unused.bvh"],
    ] {
        let output = kinema(&args);
        assert!(!output.status.success(), "{args:?}");
        // `check` reports on stdout, as a compiler does; the others on stderr.
        let said =
            String::from_utf8_lossy(&output.stderr) + String::from_utf8_lossy(&output.stdout);
        assert!(
            said.contains(&format!("{shown}: error: not a readable FBX file: ")),
            "{args:?}: {said}"
        );
    }
}
