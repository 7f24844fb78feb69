//! The scene's shaders, as the renderer compiles them: each is the scene's uniforms
//! (scene.wgsl) and its own file beside this module, the body's after the skeleton's, whose
//! vertex output and lighting it shares. Only the grid shares constants with Rust: the floor
//! instance kinds.

use std::sync::LazyLock;

use super::gpu_data::{
    BodyInstance, BodyVertex, FLOOR_CONTACT_SHADOW, FLOOR_GRID, FLOOR_SHADOW_ONLY, FloorInstance,
    LineVertex, MeshInstance, SceneUniforms, SkinMatrix, StructLayout, Vertex,
};
use crate::wgsl::{Shader, Value, WgslFile, wgsl_file};

const SCENE: WgslFile = wgsl_file!("scene.wgsl");
const SKELETON_FILE: WgslFile = wgsl_file!("skeleton.wgsl");

/// Bones, joints and ghosts, lit and shadowed.
pub static SKELETON: LazyLock<Shader> =
    LazyLock::new(|| Shader::new(SKELETON_FILE, Vec::new(), vec![SCENE]));
/// Skinned bodies: after the skeleton shader, whose vertex output and lighting they share.
pub static BODY: LazyLock<Shader> = LazyLock::new(|| {
    let own = wgsl_file!("body.wgsl");
    Shader::new(own, Vec::new(), vec![SCENE, SKELETON_FILE])
});
/// The floor grid and the contact shadows, told apart by their instance's kind.
pub static GRID: LazyLock<Shader> = LazyLock::new(|| {
    let own = wgsl_file!("grid.wgsl");
    let kinds = vec![
        ("FLOOR_GRID", Value::F32(FLOOR_GRID)),
        ("FLOOR_CONTACT_SHADOW", Value::F32(FLOOR_CONTACT_SHADOW)),
        ("FLOOR_SHADOW_ONLY", Value::F32(FLOOR_SHADOW_ONLY)),
    ];
    Shader::new(own, kinds, vec![SCENE])
});
/// World-space line segments: trails and guides.
pub static LINES: LazyLock<Shader> = LazyLock::new(|| {
    let own = wgsl_file!("lines.wgsl");
    Shader::new(own, Vec::new(), vec![SCENE])
});

/// Every scene shader.
pub fn shaders() -> [&'static Shader; 4] {
    [&SKELETON, &BODY, &GRID, &LINES]
}

/// Every struct the scene's shaders share with the CPU, against the WGSL struct of each
/// compiled shader that declares it, as the layout test reads them.
pub fn layouts() -> Vec<StructLayout> {
    // scene.wgsl is in front of each scene shader, skeleton.wgsl in front of the body's too:
    // each compiled shader is checked on its own.
    let mut layouts: Vec<StructLayout> = shaders()
        .into_iter()
        .map(|shader| StructLayout::of::<SceneUniforms>(&shader.source))
        .collect();
    for shader in [&SKELETON, &BODY] {
        let source = &shader.source;
        layouts.push(StructLayout::vertex::<Vertex>(source, &Vertex::ATTRIBUTES));
        layouts.push(StructLayout::vertex::<MeshInstance>(
            source,
            &MeshInstance::ATTRIBUTES,
        ));
    }
    layouts.extend([
        StructLayout::vertex::<FloorInstance>(&GRID.source, &FloorInstance::ATTRIBUTES),
        StructLayout::vertex::<LineVertex>(&LINES.source, &LineVertex::ATTRIBUTES),
        StructLayout::vertex::<BodyVertex>(&BODY.source, &BodyVertex::ATTRIBUTES),
        StructLayout::vertex::<BodyInstance>(&BODY.source, &BodyInstance::ATTRIBUTES),
        StructLayout::of::<SkinMatrix>(&BODY.source),
    ]);
    layouts
}
