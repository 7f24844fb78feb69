//! FBX in the viewer: every file of ../shared/fbx opens as a BVH does (its first take
//! playing, its frames on the timeline); a file without animation says so; a broken one
//! shows its error by path and leaves the motion shown in place.

use crate::common;

use common::ui::{finish_loading, viewer};

#[test]
fn every_fbx_file_opens_in_the_viewer_with_its_first_take() {
    let Some(files) = kinema_testkit::fbx_files("fbx in the viewer") else {
        return;
    };
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    for path in files {
        viewer.open_paths(vec![path.clone()], || {});
        finish_loading(&mut viewer);
        assert_eq!(viewer.error(), None, "{}", path.display());
        let character = &viewer.stage().characters[0];
        let want = kinema_core::import::open(&path).unwrap().bvh;
        assert_eq!(
            character.name(),
            path.file_name().unwrap().to_string_lossy()
        );
        assert_eq!(
            character.evaluator.frame_count(),
            want.motion().frame_count()
        );
        assert_eq!(viewer.clock().frame_count(), want.motion().frame_count());
        viewer.update(std::time::Duration::from_millis(100));
        assert_eq!(
            viewer.figures().shown_positions(0).len(),
            want.skeleton().joints().len() + want.skeleton().end_sites().len()
        );
    }
}

#[test]
fn an_fbx_without_animation_opens_at_rest_and_the_notice_says_so() {
    let path = kinema_testkit::repo_dir().join("tests/data/fbx/rest_only.fbx");
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.open_paths(vec![path], || {});
    finish_loading(&mut viewer);
    assert_eq!(viewer.error(), None);
    assert_eq!(viewer.stage().characters[0].name(), "rest_only.fbx");
    assert_eq!(
        viewer.notice(),
        Some("rest_only.fbx: the file has no animation: its skeleton at rest, 0 frames")
    );
    viewer.update(std::time::Duration::from_millis(100));
    assert_eq!(
        viewer.figures().shown_positions(0).len(),
        3,
        "two joints, an End Site"
    );
}

#[test]
fn a_broken_fbx_shows_its_error_and_keeps_the_motion_shown() {
    let Some(shared) = kinema_testkit::shared_or_skip("a broken fbx in the viewer") else {
        return;
    };
    let whole =
        std::fs::read(shared.join("fbx/ufbx_max2020_transformed_skin_anim_7500_binary.fbx"))
            .unwrap();
    let dir = common::out_dir("viewer_fbx", "broken");
    let broken = dir.join("cut.fbx");
    std::fs::write(&broken, &whole[..whole.len() / 2]).unwrap();
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.open_paths(vec![broken.clone()], || {});
    finish_loading(&mut viewer);
    let error = viewer.error().unwrap_or_default();
    assert!(
        error.starts_with(&format!(
            "{}: error: not a readable FBX file: ",
            broken.display()
        )),
        "{error}"
    );
    assert_eq!(
        viewer.stage().characters[0].name(),
        "cmu_jumping_jacks_animdraw.bvh",
        "the motion shown stays"
    );
}
