// A skinned body (src/render/body_draw.rs): each vertex blends up to four joints' skin matrices
// (linear blend skinning), each display_from_file · world_from_joint · joint_from_bind: the
// same world matrices the bones are drawn from, whether the CPU posed them (a list uploaded
// with the frame) or GPU FK did (its output buffer, bound as it is). It is then lit exactly
// as the bones are: this file is compiled after render/scene.wgsl and render/skeleton.wgsl,
// whose VertexOut and fs_mesh it uses. The layouts of BodyVertexIn and SkinMatrix are
// checked against src/render/gpu_data.rs (BodyVertex, BodyInstance, SkinMatrix) by
// tests/gpu/gpu_layout.rs.

struct BodyVertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // Joint indices into the body's skeleton, and their weights (summing to 1).
    @location(2) joints: vec4<u32>,
    @location(3) weights: vec4<f32>,
    // Linear RGB in unorm8: a rigged character's own colours; white for the mannequin.
    @location(6) vertex_color: vec4<f32>,
    // Per body (the instance): linear RGB in unorm8; where its joints' world matrices and
    // its mesh's bind matrices start; where it stands (display_from_file, rows).
    @location(4) color: vec4<f32>,
    @location(5) first_world: u32,
    @location(7) first_bind: u32,
    @location(8) display_0: vec4<f32>,
    @location(9) display_1: vec4<f32>,
    @location(10) display_2: vec4<f32>,
};

// Rows of a 3x4 matrix: xyz the linear part, w the translation (GPU FK's WorldTransform is
// laid out the same).
struct SkinMatrix {
    row_0: vec4<f32>,
    row_1: vec4<f32>,
    row_2: vec4<f32>,
};

@group(2) @binding(0) var<storage, read> worlds: array<SkinMatrix>;
@group(2) @binding(1) var<storage, read> binds: array<SkinMatrix>;

// a · b for affine 3x4 matrices (a 4x4 whose last row is 0 0 0 1).
fn compose(a: SkinMatrix, b: SkinMatrix) -> SkinMatrix {
    let w = vec4<f32>(0.0, 0.0, 0.0, 1.0);
    return SkinMatrix(
        a.row_0.x * b.row_0 + a.row_0.y * b.row_1 + a.row_0.z * b.row_2 + a.row_0.w * w,
        a.row_1.x * b.row_0 + a.row_1.y * b.row_1 + a.row_1.z * b.row_2 + a.row_1.w * w,
        a.row_2.x * b.row_0 + a.row_2.y * b.row_1 + a.row_2.z * b.row_2 + a.row_2.w * w,
    );
}

fn blended_skin(in: BodyVertexIn) -> SkinMatrix {
    var blend = SkinMatrix(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    for (var k = 0u; k < 4u; k++) {
        let weight = in.weights[k];
        if weight > 0.0 {
            let joint = in.joints[k];
            let skin = compose(worlds[in.first_world + joint], binds[in.first_bind + joint]);
            blend.row_0 += weight * skin.row_0;
            blend.row_1 += weight * skin.row_1;
            blend.row_2 += weight * skin.row_2;
        }
    }
    return compose(SkinMatrix(in.display_0, in.display_1, in.display_2), blend);
}

fn skinned_position(skin: SkinMatrix, position: vec3<f32>) -> vec3<f32> {
    let p = vec4<f32>(position, 1.0);
    return vec3<f32>(dot(skin.row_0, p), dot(skin.row_1, p), dot(skin.row_2, p));
}

@vertex
fn vs_body(in: BodyVertexIn) -> VertexOut {
    let skin = blended_skin(in);
    let world = skinned_position(skin, in.position);
    var out: VertexOut;
    out.clip = scene.clip_from_world * vec4<f32>(world, 1.0);
    // Skin matrices are rotations times one uniform scale, and a blend of them is near one:
    // the linear part carries the normal, which fs_mesh normalizes.
    out.world_normal = vec3<f32>(dot(skin.row_0.xyz, in.normal), dot(skin.row_1.xyz, in.normal), dot(skin.row_2.xyz, in.normal));
    out.world_position = world;
    out.color = in.color * in.vertex_color;
    return out;
}

// Depth only, from the key light.
@vertex
fn vs_body_shadow(in: BodyVertexIn) -> @builtin(position) vec4<f32> {
    return scene.light_clip_from_world * vec4<f32>(skinned_position(blended_skin(in), in.position), 1.0);
}
