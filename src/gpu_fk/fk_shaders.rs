//! GPU FK's two kernels, as its passes compile them: the structs both share (fk_shared.wgsl)
//! and each kernel's own file beside this module, after the constants each uses. `fk.wgsl`
//! reads the channel tables and the slerp series; `fk_draw.wgsl` draws figures by the figure
//! rules into the renderer's instance structs, written as words.

use std::mem::{offset_of, size_of};
use std::sync::LazyLock;

use super::fk_data::{
    CLOCK_LOOP, CLOCK_NEAREST, CLOCK_STILL, Clock, Cull, DrawFigure, Drawn, FLAG_ADD,
    FLAG_QUATERNION, FigureClock, FkCharacter, FkPage, FkPoint, FkSkeleton, WorldTransform,
};
use crate::figure_rules::{
    self as rules, FIGURE_BONES, FIGURE_CAPSULES, FIGURE_JOINTS, NONE, PointLook,
};
use crate::render::MeshInstance;
use crate::render::gpu_data::{FLOOR_CONTACT_SHADOW, FloorInstance, StructLayout};
use crate::wgsl::{Shader, Value, WgslFile, wgsl_file, words_of};

const FK_SHARED: WgslFile = wgsl_file!("fk_shared.wgsl");

/// The forward-kinematics kernel: world transforms from the channel tables.
pub static FK: LazyLock<Shader> = LazyLock::new(|| {
    use Value::{F32, U32};
    let own = wgsl_file!("fk.wgsl");
    let constants = vec![
        ("NONE", U32(NONE)),
        ("FLAG_ADD", U32(FLAG_ADD)),
        ("FLAG_QUATERNION", U32(FLAG_QUATERNION)),
        // The slerp series (pose::slerp), so the GPU interpolates as the CPU does.
        ("SERIES_TERMS", U32(crate::pose::SERIES_TERMS as u32)),
        (
            "SERIES_MIN_X_MINUS_1",
            F32(crate::pose::SERIES_MIN_X_MINUS_1),
        ),
    ];
    Shader::new(own, constants, vec![FK_SHARED])
});

/// The second kernel: bone and joint instances and contact shadows from the world
/// transforms.
pub static FK_DRAW: LazyLock<Shader> = LazyLock::new(|| {
    use Value::{F32, U32};
    let own = wgsl_file!("fk_draw.wgsl");
    let constants = vec![
        ("NONE", U32(NONE)),
        // How a figure is drawn (figure_rules).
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
        ("FIGURE_BONES", U32(FIGURE_BONES)),
        ("FIGURE_JOINTS", U32(FIGURE_JOINTS)),
        ("FIGURE_CAPSULES", U32(FIGURE_CAPSULES)),
        ("CLOCK_LOOP", U32(CLOCK_LOOP)),
        ("CLOCK_NEAREST", U32(CLOCK_NEAREST)),
        ("CLOCK_STILL", U32(CLOCK_STILL)),
        // The renderer's instances, as the words this kernel writes them in.
        ("FLOOR_CONTACT_SHADOW", F32(FLOOR_CONTACT_SHADOW)),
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
    ];
    Shader::new(own, constants, vec![FK_SHARED])
});

/// Both kernels.
pub fn shaders() -> [&'static Shader; 2] {
    [&FK, &FK_DRAW]
}

/// Every struct the kernels share with the CPU against its WGSL struct, for
/// tests/gpu/gpu_layout.rs.
pub fn layouts() -> Vec<StructLayout> {
    let (fk, fk_draw) = (FK.source.as_str(), FK_DRAW.source.as_str());
    vec![
        StructLayout::of::<FkSkeleton>(fk),
        StructLayout::of::<FkPoint>(fk),
        StructLayout::of::<FkCharacter>(fk),
        StructLayout::of::<WorldTransform>(fk),
        StructLayout::of::<FkPage>(fk),
        StructLayout::of::<FkCharacter>(fk_draw),
        StructLayout::of::<WorldTransform>(fk_draw),
        StructLayout::of::<DrawFigure>(fk_draw),
        StructLayout::of::<Cull>(fk_draw),
        StructLayout::of::<FigureClock>(fk_draw),
        StructLayout::of::<Clock>(fk_draw),
        StructLayout::of::<PointLook>(fk_draw),
        StructLayout::of::<Drawn>(fk_draw),
    ]
}
