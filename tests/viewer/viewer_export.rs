//! The viewer's Export… of a library's grid: its tiles playing, in their cells (a tile's
//! file holds no channel values, so the export poses from the tile's own data). An MP4 with
//! sound from the Export window is in tests/viewer/sound.rs.

use crate::common;

use kinema::viewer::panels::export_settings::ExportSettings;

#[test]
fn the_library_grid_exports_its_tiles_playing_where_they_stand() {
    let harness = common::ui::library_harness("export_grid", 12);
    let viewer = harness.state();
    let shown = &viewer.stage().characters;
    assert!(shown.len() >= 6, "{} tiles shown", shown.len());
    assert!(
        shown
            .iter()
            .all(|c| c.file.values == kinema::motion_file::ChannelValues::LetGo),
        "tiles hold no values"
    );
    let stage = viewer.export_stage().unwrap();
    assert_eq!(stage.characters.len(), shown.len());
    for (copy, tile) in stage.characters.iter().zip(shown) {
        assert_eq!(
            copy.evaluator.frame_count(),
            tile.evaluator.frame_count(),
            "{}",
            tile.name()
        );
        assert_eq!(
            copy.placement,
            tile.placement,
            "{} stays in its cell",
            tile.name()
        );
        assert_ne!(copy.id, tile.id, "its own GPU uploads");
    }
    assert!(
        stage.duration() > 1.0,
        "the clips play: {} s",
        stage.duration()
    );
}

/// The Export window poses the figures where the window does: on the GPU when its figures
/// come from GPU FK, on the CPU when they do not (or cannot: compare's two views).
#[test]
fn the_export_poses_where_the_window_poses() {
    let mut viewer = common::ui::viewer("cmu_12_01_walk_crlf.bvh");
    let settings = ExportSettings::default();
    viewer.toggles_mut().fk_on_gpu = false;
    assert!(
        !viewer.export_job(&settings).unwrap().fk_on_gpu,
        "FK on the CPU"
    );
    viewer.toggles_mut().fk_on_gpu = true;
    assert!(viewer.posing().on_gpu());
    assert!(
        viewer.export_job(&settings).unwrap().fk_on_gpu,
        "FK on the GPU"
    );
}
