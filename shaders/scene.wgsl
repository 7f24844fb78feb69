// The per-frame uniforms every scene shader reads; the renderer puts this file in front of
// skeleton.wgsl, grid.wgsl and lines.wgsl. Checked against src/render/gpu_data.rs
// (SceneUniforms) by tests/gpu_layout.rs.

struct Scene {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    // xyz: unit vector towards the key light; w unused.
    light_direction: vec4<f32>,
    key_color: vec4<f32>,
    sky_color: vec4<f32>,
    ground_color: vec4<f32>,
    // x: floor height, y: grid spacing, z: grid fade distance, w: unused.
    floor: vec4<f32>,
    // xz: where the grid is centred.
    grid_center: vec4<f32>,
};

@group(0) @binding(0) var<uniform> scene: Scene;

