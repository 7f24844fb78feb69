//! The WGSL the GPU runs, exactly as it is compiled. WGSL has no includes, so each file in
//! shaders/ gets what it shares put in front of it: the scene's uniforms (scene.wgsl) before
//! the scene's shaders, the FK kernels' structs (fk_shared.wgsl) before the FK kernels, and
//! before everything a prelude of the constants WGSL shares with Rust, written here from the
//! Rust constants themselves. No .wgsl file declares one of those: a rule changed in Rust
//! changes the GPU's too (tests/shader_validation.rs reads each back from the compiled text).

use std::fmt::Write;
use std::mem::{offset_of, size_of};
use std::sync::LazyLock;

use crate::gpu_fk::gpu_data as fk;
use crate::render::gpu_data::{
    FLOOR_CONTACT_SHADOW, FLOOR_GRID, FLOOR_SHADOW_ONLY, FloorInstance, MeshInstance,
};
use crate::stage::rules;

/// A constant's value, typed as WGSL will declare it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    U32(u32),
    F32(f32),
}

/// The words of a `u32` or `f32` array that hold one `T`, and where its field at `offset`
/// starts: GPU FK writes instances into such arrays (a storage buffer the renderer then reads
/// as a vertex buffer of `T`s).
fn words_of<T>(offset: usize) -> Value {
    const WORD: usize = size_of::<u32>();
    assert!(size_of::<T>().is_multiple_of(WORD) && offset.is_multiple_of(WORD));
    Value::U32((offset / WORD) as u32)
}

/// Every constant the shaders share with Rust, by WGSL name.
pub fn shared_constants() -> Vec<(&'static str, Value)> {
    use Value::{F32, U32};
    vec![
        // How a figure is drawn (stage::rules).
        ("SHORTEST_BONE_IN_RADII", F32(rules::SHORTEST_BONE_IN_RADII)),
        ("PARALLEL_ROLL_SQUARED", F32(rules::PARALLEL_ROLL_SQUARED)),
        ("CAPSULE_RADIUS", F32(rules::CAPSULE_RADIUS)),
        (
            "SHADOW_RADIUS_OF_SPREAD",
            F32(rules::SHADOW_RADIUS_OF_SPREAD),
        ),
        (
            "SHADOW_RADIUS_OF_HEIGHT",
            F32(rules::SHADOW_RADIUS_OF_HEIGHT),
        ),
        ("SHADOW_STRENGTH", F32(rules::SHADOW_STRENGTH)),
        ("SHADOW_LIFT_FADE", F32(rules::SHADOW_LIFT_FADE)),
        ("SHADOW_LIFT_OF_HEIGHT", F32(rules::SHADOW_LIFT_OF_HEIGHT)),
        // Floor instance kinds (render::gpu_data).
        ("FLOOR_GRID", F32(FLOOR_GRID)),
        ("FLOOR_CONTACT_SHADOW", F32(FLOOR_CONTACT_SHADOW)),
        ("FLOOR_SHADOW_ONLY", F32(FLOOR_SHADOW_ONLY)),
        // `MeshInstance` and `FloorInstance` as the words GPU FK writes them in.
        (
            "INSTANCE_WORDS",
            words_of::<MeshInstance>(size_of::<MeshInstance>()),
        ),
        (
            "INSTANCE_ROWS_WORD",
            words_of::<MeshInstance>(offset_of!(MeshInstance, rows)),
        ),
        (
            "INSTANCE_COLOR_WORD",
            words_of::<MeshInstance>(offset_of!(MeshInstance, color)),
        ),
        (
            "SHADOW_WORDS",
            words_of::<FloorInstance>(size_of::<FloorInstance>()),
        ),
        (
            "SHADOW_CENTER_SIZE_KIND_WORD",
            words_of::<FloorInstance>(offset_of!(FloorInstance, center_size_kind)),
        ),
        (
            "SHADOW_STRENGTH_WORD",
            words_of::<FloorInstance>(offset_of!(FloorInstance, strength)),
        ),
        // GPU FK's tables and clocks (gpu_fk::gpu_data).
        ("NONE", U32(fk::NONE)),
        ("FLAG_ADD", U32(fk::FLAG_ADD)),
        ("FLAG_QUATERNION", U32(fk::FLAG_QUATERNION)),
        ("FIGURE_BONES", U32(fk::FIGURE_BONES)),
        ("FIGURE_JOINTS", U32(fk::FIGURE_JOINTS)),
        ("FIGURE_CAPSULES", U32(fk::FIGURE_CAPSULES)),
        ("CLOCK_LOOP", U32(fk::CLOCK_LOOP)),
        ("CLOCK_NEAREST", U32(fk::CLOCK_NEAREST)),
        ("CLOCK_STILL", U32(fk::CLOCK_STILL)),
        // The slerp series (pose::slerp).
        ("SERIES_TERMS", U32(crate::pose::SERIES_TERMS as u32)),
        (
            "SERIES_MIN_X_MINUS_1",
            F32(crate::pose::SERIES_MIN_X_MINUS_1),
        ),
    ]
}

/// The WGSL declarations of `constants`, one a line.
pub fn prelude_of(constants: &[(&str, Value)]) -> String {
    let mut prelude = String::from("// Written from the Rust constants by src/shaders.rs.\n");
    for (name, value) in constants {
        // `{:?}` writes the shortest text that reads back as the same f32 (`0.05`, `1e-8`),
        // with a point or an exponent, so WGSL parses it as a float.
        let _ = match value {
            Value::U32(value) => writeln!(prelude, "const {name}: u32 = {value}u;"),
            Value::F32(value) => writeln!(prelude, "const {name}: f32 = {value:?};"),
        };
    }
    prelude
}

fn assemble(files: &[&str]) -> String {
    let mut source = prelude_of(&shared_constants());
    source.extend(files.iter().copied());
    source
}

const SCENE_FILE: &str = include_str!("../shaders/scene.wgsl");
const SKELETON_FILE: &str = include_str!("../shaders/skeleton.wgsl");
const FK_SHARED_FILE: &str = include_str!("../shaders/fk_shared.wgsl");

/// Bones, joints and ghosts, lit and shadowed.
pub static SKELETON: LazyLock<String> = LazyLock::new(|| assemble(&[SCENE_FILE, SKELETON_FILE]));
/// Skinned bodies: after the skeleton shader, whose vertex output and lighting they share.
pub static BODY: LazyLock<String> = LazyLock::new(|| {
    assemble(&[
        SCENE_FILE,
        SKELETON_FILE,
        include_str!("../shaders/body.wgsl"),
    ])
});
pub static GRID: LazyLock<String> =
    LazyLock::new(|| assemble(&[SCENE_FILE, include_str!("../shaders/grid.wgsl")]));
pub static LINES: LazyLock<String> =
    LazyLock::new(|| assemble(&[SCENE_FILE, include_str!("../shaders/lines.wgsl")]));
/// The forward-kinematics compute shader (`crate::gpu_fk`): no scene uniforms.
pub static FK: LazyLock<String> =
    LazyLock::new(|| assemble(&[FK_SHARED_FILE, include_str!("../shaders/fk.wgsl")]));
/// The second kernel of GPU FK: bone and joint instances and contact shadows from its world
/// transforms.
pub static FK_DRAW: LazyLock<String> =
    LazyLock::new(|| assemble(&[FK_SHARED_FILE, include_str!("../shaders/fk_draw.wgsl")]));

/// Every shader the GPU compiles: its file name and the exact source.
pub fn all() -> [(&'static str, &'static str); 6] {
    [
        ("skeleton.wgsl", SKELETON.as_str()),
        ("body.wgsl", BODY.as_str()),
        ("grid.wgsl", GRID.as_str()),
        ("lines.wgsl", LINES.as_str()),
        ("fk.wgsl", FK.as_str()),
        ("fk_draw.wgsl", FK_DRAW.as_str()),
    ]
}
