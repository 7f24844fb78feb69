// World-space line segments (trails of joints, guides): unlit, coloured per vertex, blended by
// their alpha so that a trail can fade. Compiled after render/scene.wgsl (the uniforms). The
// layout of LineIn is checked against src/render/gpu_data.rs (LineVertex) by tests/gpu/gpu_layout.rs.

struct LineIn {
    @location(0) position: vec3<f32>,
    // Linear RGB and opacity, unorm8.
    @location(1) color: vec4<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_line(in: LineIn) -> LineOut {
    var out: LineOut;
    out.clip = scene.clip_from_world * vec4<f32>(in.position, 1.0);
    out.color = in.color;
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    // Premultiplied, as every blended pass (see skeleton.wgsl).
    return vec4<f32>(in.color.rgb * in.color.a, in.color.a);
}
