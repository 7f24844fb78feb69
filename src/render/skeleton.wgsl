// Lit, instanced meshes: one draw for every bone of every skeleton, one for every joint, and
// the same two for translucent ghosts; and the key light's shadow pass (`vs_shadow`), which
// draws the opaque ones again into the shadow map. Compiled after render/scene.wgsl (the uniforms). The
// layout of VertexIn is checked against src/render/gpu_data.rs (Vertex, MeshInstance) by
// tests/gpu/gpu_layout.rs.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // The rows of a 3x4 world_from_mesh matrix: xyz the linear part, w the translation.
    @location(2) row_0: vec4<f32>,
    @location(3) row_1: vec4<f32>,
    @location(4) row_2: vec4<f32>,
    // Linear RGB in unorm8.
    @location(5) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_normal: vec3<f32>,
    @location(1) world_position: vec3<f32>,
    @location(2) color: vec4<f32>,
};

fn world_position(in: VertexIn) -> vec3<f32> {
    let p = vec4<f32>(in.position, 1.0);
    return vec3<f32>(dot(in.row_0, p), dot(in.row_1, p), dot(in.row_2, p));
}

@vertex
fn vs_mesh(in: VertexIn) -> VertexOut {
    let world = world_position(in);
    // The linear part is an orthogonal frame times a per-axis scale S, so the normal matrix
    // (the inverse transpose) is M * S^-2: no matrix inverse per vertex. Column i of M is
    // (row_0[i], row_1[i], row_2[i]).
    let scale_squared = in.row_0.xyz * in.row_0.xyz + in.row_1.xyz * in.row_1.xyz + in.row_2.xyz * in.row_2.xyz;
    let n = in.normal / max(scale_squared, vec3<f32>(1e-30));
    var out: VertexOut;
    out.clip = scene.clip_from_world * vec4<f32>(world, 1.0);
    out.world_normal = vec3<f32>(dot(in.row_0.xyz, n), dot(in.row_1.xyz, n), dot(in.row_2.xyz, n));
    out.world_position = world;
    out.color = in.color;
    return out;
}

@fragment
fn fs_mesh(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.world_normal);
    let l = scene.light_direction.xyz;
    let v = normalize(scene.eye.xyz - in.world_position);
    let h = normalize(l + v);
    // Hemisphere ambient: sky from above, bounce from the floor below.
    let ambient = mix(scene.ground_color.rgb, scene.sky_color.rgb, n.y * 0.5 + 0.5);
    let diffuse = max(dot(n, l), 0.0) * scene.key_color.rgb;
    let specular = pow(max(dot(n, h), 0.0), 40.0) * 0.18 * scene.key_color.rgb;
    // Shadow from the key light dims what it lights; the ambient stays.
    let visibility = key_light_visibility(in.world_position, n);
    let color = in.color.rgb * (ambient + diffuse * visibility) + specular * visibility;
    // Output is linear; the sRGB target encodes it. Alpha is 1 for the opaque skeletons and
    // the ghosts' opacity in the translucent pass, where colour is premultiplied by it (the
    // blend adds it over what is there), so a transparent background keeps true alpha.
    return vec4<f32>(color * in.color.a, in.color.a);
}

// Depth only, from the key light: no fragment stage.
@vertex
fn vs_shadow(in: VertexIn) -> @builtin(position) vec4<f32> {
    return scene.light_clip_from_world * vec4<f32>(world_position(in), 1.0);
}
