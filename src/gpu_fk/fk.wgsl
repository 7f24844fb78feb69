// Forward kinematics for many characters at once, each at its own time (rules: docs/fk.md;
// the CPU twin: src/pose). One invocation per character walks its skeleton's points in
// order: parents come before children, so a parent's world transform is already in the
// output, written by the same invocation. The structs are checked against
// src/gpu_fk/fk_data.rs by tests/gpu/gpu_layout.rs. It reads no scene uniforms; fk_shared.wgsl
// (NONE, FkCharacter, WorldTransform) is put in front of it.

// From the prelude (src/gpu_fk/fk_shaders.rs, written from the Rust constants):
// - `FkPoint.flags`: FLAG_ADD, the joint's position channels are added to OFFSET (else they
//   replace it); FLAG_QUATERNION, the rotation is a stored quaternion (x, y, z, w) from
//   rotation_columns[0] on, and the position columns hold the whole local translation (a
//   motion uploaded from the CPU evaluator's caches: src/gpu_fk/tables.rs, `add_evaluated`);
// - quaternions with a dot product above 1 + SERIES_MIN_X_MINUS_1 are blended with
//   SERIES_TERMS terms of Eberly's series (as on the CPU, crates/core/src/pose/slerp.rs);
//   further apart with the exact formula.

struct FkSkeleton {
    first_point: u32,
    joint_count: u32,
    point_count: u32,
    // Index in its page of `motion_values` of frame 0's first channel.
    motion_first: u32,
    channel_count: u32,
    frame_count: u32,
    // Which page of motion values holds its motion: a dispatch reads one page.
    page: u32,
};

// The page this dispatch's `motion_values` is; characters of other pages are left to theirs.
struct FkPage {
    number: vec4<u32>,
};

// A joint or an End Site (End Sites have no channels).
struct FkPoint {
    offset: vec3<f32>,
    // Index within the skeleton, or NONE.
    parent: u32,
    // Motion columns of the rotation channels in CHANNELS order; NONE past the last.
    rotation_columns: vec3<u32>,
    // The axis (0 = X, 1 = Y, 2 = Z) of rotation channel i in bits 8i..8i+7.
    rotation_axes: u32,
    // Motion column of the X, Y and Z position channels, or NONE.
    position_columns: vec3<u32>,
    flags: u32,
};

@group(0) @binding(0) var<storage, read> motion_values: array<f32>;
@group(0) @binding(1) var<storage, read> skeletons: array<FkSkeleton>;
@group(0) @binding(2) var<storage, read> points: array<FkPoint>;
@group(0) @binding(3) var<storage, read> characters: array<FkCharacter>;
@group(0) @binding(4) var<storage, read_write> world_from_point: array<WorldTransform>;
@group(0) @binding(5) var<uniform> fk_page: FkPage;

// sin and cos of an angle in degrees, to about 1 ulp on every GPU: WGSL (and Vulkan) allow
// sin and cos an absolute error of 2^-11, far above the 1e-5 of a figure's height that FK
// must hold. Whole quarter turns are taken off in degrees, where the subtraction is exact,
// and the rest (at most 45°) goes through Cephes' minimax polynomials for sinf and cosf.
fn sin_cos_degrees(degrees: f32) -> vec2<f32> {
    let turn = degrees - 360.0 * round(degrees / 360.0);
    let quarters = round(turn / 90.0);
    let x = radians(turn - quarters * 90.0);
    let z = x * x;
    let s = x + x * z * (-1.6666654611e-1 + z * (8.3321608736e-3 + z * -1.9515295891e-4));
    let c = 1.0 - 0.5 * z
        + z * z * (4.166664568298827e-2 + z * (-1.388731625493765e-3 + z * 2.443315711809948e-5));
    switch (i32(quarters) & 3) {
        case 0: { return vec2(s, c); }
        case 1: { return vec2(c, -s); }
        case 2: { return vec2(-s, -c); }
        default: { return vec2(-c, s); }
    }
}

// acos of x in [0, 1] to a few ulp, for the same reason (WGSL leaves acos's precision to
// atan2's, thousands of ulp): Cephes' asinf polynomial, on [0, 0.5] directly and above it
// through acos(x) = 2 asin(sqrt((1 - x) / 2)).
fn acos_unit(x: f32) -> f32 {
    let small = x <= 0.5;
    let s = select(sqrt(0.5 * (1.0 - x)), x, small);
    let z = s * s;
    let asin_s = s + s * z
        * (1.6666752422e-1 + z * (7.4953002686e-2 + z * (4.5470025998e-2
        + z * (2.4181311049e-2 + z * 4.2163199048e-2))));
    return select(2.0 * asin_s, 1.5707963267948966 - asin_s, small);
}

// Hamilton product `a · b` of quaternions stored (x, y, z, w), as glam's `Quat * Quat`.
fn quat_mul(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    return vec4(
        a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
        a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
        a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
    );
}

// The rotation matrix of a unit quaternion, by glam's `Mat3::from_quat` formula (the CPU
// does not renormalise a slerped quaternion either).
fn quat_to_mat3(q: vec4<f32>) -> mat3x3<f32> {
    let x2 = q.x + q.x;
    let y2 = q.y + q.y;
    let z2 = q.z + q.z;
    let xx = q.x * x2;
    let xy = q.x * y2;
    let xz = q.x * z2;
    let yy = q.y * y2;
    let yz = q.y * z2;
    let zz = q.z * z2;
    let wx = q.w * x2;
    let wy = q.w * y2;
    let wz = q.w * z2;
    return mat3x3(
        vec3(1.0 - (yy + zz), xy + wz, xz - wy),
        vec3(xy - wz, 1.0 - (xx + zz), yz + wx),
        vec3(xz + wy, yz - wx, 1.0 - (xx + yy)),
    );
}

fn motion_value(skeleton: FkSkeleton, frame: u32, column: u32) -> f32 {
    return motion_values[skeleton.motion_first + frame * skeleton.channel_count + column];
}

// The product of the joint's rotation channels in CHANNELS order, each intrinsic, in degrees
// (or the stored quaternion, with FLAG_QUATERNION).
fn local_rotation(skeleton: FkSkeleton, point: FkPoint, frame: u32) -> vec4<f32> {
    if (point.flags & FLAG_QUATERNION) != 0u {
        // As the CPU evaluates it: the quaternion it made at load, not renormalised.
        let column = point.rotation_columns[0];
        return vec4(
            motion_value(skeleton, frame, column),
            motion_value(skeleton, frame, column + 1u),
            motion_value(skeleton, frame, column + 2u),
            motion_value(skeleton, frame, column + 3u),
        );
    }
    var rotation = vec4(0.0, 0.0, 0.0, 1.0);
    for (var i = 0u; i < 3u; i++) {
        let column = point.rotation_columns[i];
        if column == NONE {
            break;
        }
        let axis = (point.rotation_axes >> (8u * i)) & 0xffu;
        let half_turn = sin_cos_degrees(0.5 * motion_value(skeleton, frame, column));
        var about_axis = vec4(0.0, 0.0, 0.0, half_turn.y);
        about_axis[axis] = half_turn.x;
        rotation = quat_mul(rotation, about_axis);
    }
    return normalize(rotation);
}

// OFFSET with the joint's position channels replacing or added to the axes they cover.
fn local_translation(skeleton: FkSkeleton, point: FkPoint, frame: u32) -> vec3<f32> {
    var translation = point.offset;
    let add = (point.flags & FLAG_ADD) != 0u;
    for (var axis = 0u; axis < 3u; axis++) {
        let column = point.position_columns[axis];
        if column != NONE {
            let value = motion_value(skeleton, frame, column);
            translation[axis] = select(value, point.offset[axis] + value, add);
        }
    }
    return translation;
}

// Eberly's series coefficients for `sin(tθ)/sin θ` in powers of `cos θ - 1`.
fn series_coefficients(t: f32) -> array<f32, SERIES_TERMS> {
    var coefficients: array<f32, SERIES_TERMS>;
    var a = t;
    let t2 = t * t;
    coefficients[0] = a;
    for (var i = 1u; i < SERIES_TERMS; i++) {
        let fi = f32(i);
        a *= (t2 - fi * fi) / (fi * (2.0 * fi + 1.0));
        coefficients[i] = a;
    }
    return coefficients;
}

fn horner(coefficients: array<f32, SERIES_TERMS>, y: f32) -> f32 {
    var sum = coefficients[SERIES_TERMS - 1u];
    for (var i = i32(SERIES_TERMS) - 2; i >= 0; i--) {
        sum = sum * y + coefficients[i];
    }
    return sum;
}

// Spherical interpolation along the shorter arc, as `SlerpWeights::slerp`.
fn slerp(
    start: vec4<f32>,
    end: vec4<f32>,
    t: f32,
    from_start: array<f32, SERIES_TERMS>,
    from_end: array<f32, SERIES_TERMS>,
) -> vec4<f32> {
    var b = end;
    var x = dot(start, b);
    if x < 0.0 {
        b = -b;
        x = -x;
    }
    let y = x - 1.0;
    if y < SERIES_MIN_X_MINUS_1 {
        let theta = acos_unit(min(x, 1.0));
        let sin_theta = sin_cos_degrees(degrees(theta)).x;
        let weight_start = sin_cos_degrees(degrees((1.0 - t) * theta)).x / sin_theta;
        let weight_end = sin_cos_degrees(degrees(t * theta)).x / sin_theta;
        return start * weight_start + b * weight_end;
    }
    return start * horner(from_start, y) + b * horner(from_end, y);
}

fn store(index: u32, rotation: mat3x3<f32>, translation: vec3<f32>) {
    world_from_point[index] = WorldTransform(
        vec4(rotation[0].x, rotation[1].x, rotation[2].x, translation.x),
        vec4(rotation[0].y, rotation[1].y, rotation[2].y, translation.y),
        vec4(rotation[0].z, rotation[1].z, rotation[2].z, translation.z),
    );
}

fn load_rotation(transform: WorldTransform) -> mat3x3<f32> {
    return transpose(mat3x3(transform.row_0.xyz, transform.row_1.xyz, transform.row_2.xyz));
}

@compute @workgroup_size(64)
fn evaluate(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&characters) {
        return;
    }
    let character = characters[id.x];
    let skeleton = skeletons[character.skeleton];
    if skeleton.page != fk_page.number.x {
        return;
    }
    let animated = skeleton.frame_count > 0u;
    // As the CPU: on a frame, or between a frame and itself, no blending at all.
    let blending = animated && character.blend != 0.0 && character.frame != character.next;
    let t = character.blend;
    let from_start = series_coefficients(1.0 - t);
    let from_end = series_coefficients(t);
    let first = character.first_output;

    for (var joint = 0u; joint < skeleton.joint_count; joint++) {
        let point = points[skeleton.first_point + joint];
        // A skeleton without frames is drawn in its rest pose.
        var rotation = vec4(0.0, 0.0, 0.0, 1.0);
        var translation = point.offset;
        if animated {
            rotation = local_rotation(skeleton, point, character.frame);
            translation = local_translation(skeleton, point, character.frame);
        }
        if blending {
            let rotation_next = local_rotation(skeleton, point, character.next);
            let translation_next = local_translation(skeleton, point, character.next);
            rotation = slerp(rotation, rotation_next, t, from_start, from_end);
            translation = translation * (1.0 - t) + translation_next * t;
        }
        var world_rotation = quat_to_mat3(rotation);
        var world_translation = translation;
        if point.parent != NONE {
            let parent = world_from_point[first + point.parent];
            let parent_rotation = load_rotation(parent);
            world_rotation = parent_rotation * world_rotation;
            world_translation = parent_rotation * translation + translation_of(parent);
        }
        store(first + joint, world_rotation, world_translation);
    }
    // End Sites: the parent's rotation, at the parent's transform of OFFSET.
    for (var site = skeleton.joint_count; site < skeleton.point_count; site++) {
        let point = points[skeleton.first_point + site];
        let parent = world_from_point[first + point.parent];
        let parent_rotation = load_rotation(parent);
        store(first + site, parent_rotation, parent_rotation * point.offset + translation_of(parent));
    }
}
