// The floor: a grid that fades with distance, and a soft contact shadow under each
// character, in one instanced draw of quads (instance 0 is the grid, the rest shadows). With
// a shadow map the floor receives the key light's shadows too: the grid darkens under them,
// and when the grid is hidden instance 0 is a bare "shadow catcher" (kind 2) that draws
// nothing but the shadows. Output is premultiplied by alpha (the blend adds it).
// Compiled after render/scene.wgsl (the uniforms). The layout of FloorIn is checked against
// src/render/gpu_data.rs (FloorInstance) by tests/gpu/gpu_layout.rs.

struct FloorIn {
    // xz: centre; z: half size (grid) or radius (shadow); w: 0 grid, 1 shadow, 2 catcher.
    @location(0) center_size_kind: vec4<f32>,
    // Shadow strength; unused by the grid.
    @location(1) strength: f32,
};

struct FloorOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_xz: vec2<f32>,
    @location(1) @interpolate(flat) kind: f32,
    @location(2) @interpolate(flat) center: vec2<f32>,
    @location(3) @interpolate(flat) size: f32,
    @location(4) @interpolate(flat) strength: f32,
};

// Whether a floor instance's kind (a float; FLOOR_GRID, FLOOR_CONTACT_SHADOW or
// FLOOR_SHADOW_ONLY, from the prelude src/render/scene_shaders.rs writes) is `kind`.
fn is_kind(value: f32, kind: f32) -> bool {
    return abs(value - kind) < 0.5;
}

@vertex
fn vs_floor(@builtin(vertex_index) vertex: u32, in: FloorIn) -> FloorOut {
    // Two triangles: corners (-1,-1) (1,-1) (1,1) and (-1,-1) (1,1) (-1,1).
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let center = in.center_size_kind.xy;
    let size = in.center_size_kind.z;
    let xz = center + corners[vertex] * size;
    // Contact shadows sit a hair above the grid so that the two never fight.
    let lift = select(0.0, scene.floor.y * 1e-3, is_kind(in.center_size_kind.w, FLOOR_CONTACT_SHADOW));
    var out: FloorOut;
    out.clip = scene.clip_from_world * vec4<f32>(xz.x, scene.floor.x + lift, xz.y, 1.0);
    out.world_xz = xz;
    out.kind = in.center_size_kind.w;
    out.center = center;
    out.size = size;
    out.strength = in.strength;
    return out;
}

@fragment
fn fs_floor(in: FloorOut) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow.
    let spacing = scene.floor.y;
    let minor = in.world_xz / spacing;
    let major = minor / 10.0;
    let minor_width = fwidth(minor);
    let major_width = fwidth(major);

    if is_kind(in.kind, FLOOR_CONTACT_SHADOW) {
        let r = length(in.world_xz - in.center) / in.size;
        let falloff = 1.0 - smoothstep(0.0, 1.0, r);
        return vec4<f32>(0.0, 0.0, 0.0, in.strength * falloff * falloff);
    }
    // The key light's shadow as a layer of black over the floor.
    let floor_point = vec3<f32>(in.world_xz.x, scene.floor.x, in.world_xz.y);
    let shade = (1.0 - key_light_visibility(floor_point, vec3<f32>(0.0, 1.0, 0.0))) * scene.shadow.y;
    if is_kind(in.kind, FLOOR_SHADOW_ONLY) {
        return vec4<f32>(0.0, 0.0, 0.0, shade);
    }

    let minor_distance = abs(fract(minor - 0.5) - 0.5) / max(minor_width, vec2<f32>(1e-6));
    let major_distance = abs(fract(major - 0.5) - 0.5) / max(major_width, vec2<f32>(1e-6));
    let minor_line = 1.0 - min(min(minor_distance.x, minor_distance.y), 1.0);
    let major_line = 1.0 - min(min(major_distance.x, major_distance.y), 1.0);
    let fade_distance = scene.floor.z;
    let fade = 1.0 - smoothstep(0.45 * fade_distance, fade_distance, distance(in.world_xz, scene.grid_center.xz));
    // A faint floor tone under the lines, so that the floor reads as a surface.
    let line = max(minor_line * 0.35, major_line * 0.7);
    let color = mix(scene.floor_tone.rgb, scene.floor_line.rgb, line);
    let tone_alpha = scene.floor_tone.a;
    let alpha = (tone_alpha + (1.0 - tone_alpha) * line) * fade;
    // The shadow over the grid: (color, alpha) under (black, shade).
    return vec4<f32>(color * alpha * (1.0 - shade), shade + alpha * (1.0 - shade));
}
