// The per-frame uniforms every scene shader reads, and the key light's shadow map; the
// renderer puts this file in front of skeleton.wgsl, grid.wgsl and lines.wgsl. Checked
// against src/render/gpu_data.rs (SceneUniforms) by tests/gpu/gpu_layout.rs.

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
    // The floor's tone (linear RGB, opacity) and its grid lines' colour (linear RGB).
    floor_tone: vec4<f32>,
    floor_line: vec4<f32>,
    // World to the key light's shadow-map clip space (orthographic, depth 0..1).
    light_clip_from_world: mat4x4<f32>,
    // x: 1 with the shadow map, 0 without; y: how dark a full shadow makes the floor;
    // zw: the PCF tap step in shadow-map uv.
    shadow: vec4<f32>,
    // x: normal offset of receivers (world units); y: depth bias (light clip units).
    shadow_bias: vec4<f32>,
};

@group(0) @binding(0) var<uniform> scene: Scene;

// Group 1 is bound in the colour pass only: the shadow pass renders into this texture.
@group(1) @binding(0) var shadow_map: texture_depth_2d;
@group(1) @binding(1) var shadow_sampler: sampler_comparison;

// How much of the key light reaches `world` (1 lit, 0 in shadow), `normal` being the
// surface's unit normal there. 1 when the frame has no shadow map, without sampling, so
// frames without shadows are exactly what they were before shadows existed.
//
// A 5x5 grid of comparison taps, each filtered bilinearly by the sampler, weighted by a tent:
// a soft edge about five taps wide with no visible steps. Receivers are pushed along their
// normal (and compared with a small bias) so that lit faces never shadow themselves (acne);
// the offset is a texel or two, too little to lift a shadow off its caster (peter-panning).
// False for a pipeline that never draws with a shadow map (`ShadowMaps::CompiledOut`): the
// sampling below is then compiled out, which a software adapter would otherwise translate
// at its first draw (about a tenth of a second of a first launch on lavapipe).
override SHADOW_MAP: bool = true;

fn key_light_visibility(world: vec3<f32>, normal: vec3<f32>) -> f32 {
    if !SHADOW_MAP {
        return 1.0;
    }
    if scene.shadow.x < 0.5 {
        return 1.0;
    }
    let offset = world + normal * scene.shadow_bias.x;
    let clip = scene.light_clip_from_world * vec4<f32>(offset, 1.0);
    let uv = vec2<f32>(clip.x * 0.5 + 0.5, 0.5 - clip.y * 0.5);
    // Outside the map nothing casts (the map covers every caster): lit. Beyond its far
    // plane a receiver is behind every caster, so it is compared as if on that plane.
    if any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) {
        return 1.0;
    }
    let depth = clamp(clip.z, 0.0, 1.0) - scene.shadow_bias.y;
    var lit = 0.0;
    var total = 0.0;
    for (var y = -2; y <= 2; y++) {
        for (var x = -2; x <= 2; x++) {
            let weight = f32(3 - abs(x)) * f32(3 - abs(y));
            let tap = uv + vec2<f32>(f32(x), f32(y)) * scene.shadow.zw;
            lit += weight * textureSampleCompareLevel(shadow_map, shadow_sampler, tap, depth);
            total += weight;
        }
    }
    return lit / total;
}

