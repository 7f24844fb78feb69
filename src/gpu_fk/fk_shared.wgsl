// What the two GPU FK kernels (fk.wgsl, fk_draw.wgsl) share, put in front of each (WGSL has
// no includes; src/gpu_fk/fk_shaders.rs joins them). NONE ("no column" in a channel table,
// "no parent" for a root) and the other constants shared with Rust come before it, in the
// prelude src/gpu_fk/fk_shaders.rs writes from the Rust constants.

// Which frames to blend: `blend` 0 shows `frame`; towards 1, `next`.
struct FkCharacter {
    skeleton: u32,
    frame: u32,
    next: u32,
    blend: f32,
    // Where in `world_from_point` this character's points start.
    first_output: u32,
};

// An affine transform as three rows: rotation part in xyz, translation in w.
struct WorldTransform {
    row_0: vec4<f32>,
    row_1: vec4<f32>,
    row_2: vec4<f32>,
};

fn translation_of(transform: WorldTransform) -> vec3<f32> {
    return vec3(transform.row_0.w, transform.row_1.w, transform.row_2.w);
}
