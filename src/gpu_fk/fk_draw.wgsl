// Two kernels around the FK pass (gpu_fk/fk.wgsl). `place` turns each figure's clock into the
// frames FK blends, as `FramePosition::at_time` and `sampled` do on the CPU (in f32: the CPU
// sends each character's time in frames, already wrapped, so the numbers stay small), so
// the CPU writes one clock per character, not a row per figure. `instances` writes
// bone and joint instances and contact shadows from the FK pass's world transforms,
// where the renderer draws them from (buffers with STORAGE | VERTEX usage): the GPU twin of
// `append_instances` (src/stage/skeleton.rs) and `contact_shadow` (src/stage/mod.rs). One
// invocation per figure. A figure out of view (`cull`) writes no instances; the others' joints
// (a sphere per joint) and bones (none for a root or a bone too short to draw) are packed
// from slot 0 in the order they are written, counted in `drawn`, which indirect draws read. The structs are checked against src/gpu_fk/fk_data.rs by tests/gpu/gpu_layout.rs.
// fk_shared.wgsl (NONE, FkCharacter, WorldTransform) is put in front of it, as in front of
// fk.wgsl.
// `MeshInstance` and `FloorInstance` (src/render/gpu_data.rs) are written as words: how many
// (INSTANCE_WORDS, SHADOW_WORDS) and where each field starts (INSTANCE_ROWS_WORD, ...) come
// from the prelude src/gpu_fk/fk_shaders.rs writes from the Rust structs, as do the drawing rules
// (SHORTEST_BONE_IN_RADII, SHADOW_RADIUS_OF_SPREAD, ...: src/stage/rules.rs).

// One figure as drawn: where it stands (display_from_file with its placement, as rows) and
// where its slots are.
struct DrawFigure {
    row_0: vec4<f32>,
    row_1: vec4<f32>,
    row_2: vec4<f32>,
    // Its skeleton's first row in `point_looks`.
    first_look: u32,
    joint_count: u32,
    point_count: u32,
    // How far outside the view its box may be and the figure still shows (its joints' and
    // bones' thickness, and the shadow it casts), in display units.
    cull_margin: f32,
    floor: f32,
    figure_height: f32,
    // Contact shadows are fainter beside the shadow map.
    shadow_scale: f32,
    // What it draws: FIGURE_BONES, FIGURE_JOINTS (neither for a figure drawn as a body),
    // FIGURE_CAPSULES (bones as capsules: a cylinder and a sphere at each end).
    flags: u32,
};

// How one point of a skeleton is drawn.
struct PointLook {
    parent: u32,
    // The bone that ends at this point.
    bone_radius: f32,
    joint_radius: f32,
    // Linear RGB and alpha, unorm8, packed little-endian as `MeshInstance::color`.
    bone_color: u32,
    joint_color: u32,
};

// Per figure: its row of `characters` but the frames, which `place` fills in.
struct FigureClock {
    skeleton: u32,
    first_output: u32,
    // Its character's row in `clocks`.
    clock: u32,
    frame_count: u32,
    // How far (in frames) this copy of the character runs ahead of it.
    copy_frames: f32,
};

// `Clock.flags` (from the prelude): CLOCK_LOOP, the clip loops (else it holds its ends);
// CLOCK_NEAREST, frames snap to the nearest; CLOCK_STILL, the time is not a number, so the
// figure shows frame 0.
// Per character: where it is in its clip, in frames (wrapped to it when it loops).
struct Clock {
    frames: f32,
    flags: u32,
};

// How many bones and joints were written, in the first slots of `bones` and `joints`: the
// instance counts of the indirect draws (zeroed by `place`).
struct Drawn {
    bones: atomic<u32>,
    joints: atomic<u32>,
};
@group(0) @binding(10) var<storage, read_write> drawn: Drawn;

@group(0) @binding(7) var<storage, read> figure_clocks: array<FigureClock>;
@group(0) @binding(8) var<storage, read> clocks: array<Clock>;
@group(0) @binding(9) var<storage, read_write> placed: array<FkCharacter>;

@compute @workgroup_size(64)
fn place(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&figure_clocks) {
        return;
    }
    if id.x == 0u {
        // Counted from zero by `instances`, the dispatch after this one.
        atomicStore(&drawn.bones, 0u);
        atomicStore(&drawn.joints, 0u);
    }
    let figure = figure_clocks[id.x];
    let clock = clocks[figure.clock];
    var frame = 0u;
    var next = 0u;
    var blend = 0.0;
    if figure.frame_count > 1u && (clock.flags & CLOCK_STILL) == 0u {
        let last = figure.frame_count - 1u;
        let last_frame = f32(last);
        var frames = clock.frames + figure.copy_frames;
        if (clock.flags & CLOCK_LOOP) != 0u {
            frames -= last_frame * floor(frames / last_frame);
        } else {
            frames = clamp(frames, 0.0, last_frame);
        }
        frame = min(u32(max(floor(frames), 0.0)), last);
        blend = frames - f32(frame);
        next = min(frame + 1u, last);
        if (clock.flags & CLOCK_NEAREST) != 0u {
            if blend >= 0.5 {
                frame = next;
            }
            next = frame;
            blend = 0.0;
        }
    }
    placed[id.x] = FkCharacter(figure.skeleton, frame, next, blend, figure.first_output);
}

@group(0) @binding(0) var<storage, read> world_from_point: array<WorldTransform>;
@group(0) @binding(1) var<storage, read> characters: array<FkCharacter>;
@group(0) @binding(2) var<storage, read> figures: array<DrawFigure>;
@group(0) @binding(3) var<storage, read> point_looks: array<PointLook>;
@group(0) @binding(4) var<storage, read_write> bones: array<u32>;
@group(0) @binding(5) var<storage, read_write> joints: array<u32>;
@group(0) @binding(6) var<storage, read_write> shadows: array<f32>;

// The view the frame is drawn with: a figure whose box (grown by its `cull_margin`) lies
// wholly outside it writes no instances, so it costs nothing to draw.
struct Cull {
    clip_from_world: mat4x4<f32>,
    // 0: draw every figure.
    enabled: u32,
};
@group(0) @binding(11) var<uniform> cull: Cull;

// Whether the box from `low` to `high` may show: not every corner beyond one clip plane.
fn in_view(low: vec3<f32>, high: vec3<f32>) -> bool {
    if cull.enabled == 0u {
        return true;
    }
    // Per plane (x ≥ -w, x ≤ w, y ≥ -w, y ≤ w, z ≥ 0, z ≤ w): how many corners are outside.
    var outside = array<u32, 6>(0u, 0u, 0u, 0u, 0u, 0u);
    for (var corner = 0u; corner < 8u; corner++) {
        let p = vec3(
            select(low.x, high.x, (corner & 1u) != 0u),
            select(low.y, high.y, (corner & 2u) != 0u),
            select(low.z, high.z, (corner & 4u) != 0u),
        );
        let c = cull.clip_from_world * vec4(p, 1.0);
        outside[0] += u32(c.x < -c.w);
        outside[1] += u32(c.x > c.w);
        outside[2] += u32(c.y < -c.w);
        outside[3] += u32(c.y > c.w);
        outside[4] += u32(c.z < 0.0);
        outside[5] += u32(c.z > c.w);
    }
    for (var plane = 0u; plane < 6u; plane++) {
        if outside[plane] == 8u {
            return false;
        }
    }
    return true;
}

fn figure_point(figure: DrawFigure, p: vec3<f32>) -> vec3<f32> {
    let h = vec4(p, 1.0);
    return vec3(dot(figure.row_0, h), dot(figure.row_1, h), dot(figure.row_2, h));
}

fn figure_vector(figure: DrawFigure, v: vec3<f32>) -> vec3<f32> {
    return vec3(dot(figure.row_0.xyz, v), dot(figure.row_1.xyz, v), dot(figure.row_2.xyz, v));
}

// The instance with linear columns x, y, z and translation t, as `MeshInstance::from_columns`.
fn write_instance(
    is_bone: bool,
    slot: u32,
    x: vec3<f32>,
    y: vec3<f32>,
    z: vec3<f32>,
    t: vec3<f32>,
    color: u32,
) {
    var words: array<u32, INSTANCE_WORDS>;
    for (var row = 0u; row < 3u; row++) {
        let first_of_row = INSTANCE_ROWS_WORD + row * 4u;
        words[first_of_row] = bitcast<u32>(x[row]);
        words[first_of_row + 1u] = bitcast<u32>(y[row]);
        words[first_of_row + 2u] = bitcast<u32>(z[row]);
        words[first_of_row + 3u] = bitcast<u32>(t[row]);
    }
    words[INSTANCE_COLOR_WORD] = color;
    let first = slot * INSTANCE_WORDS;
    for (var i = 0u; i < INSTANCE_WORDS; i++) {
        if is_bone {
            bones[first + i] = words[i];
        } else {
            joints[first + i] = words[i];
        }
    }
}

// A unit vector perpendicular to unit `v`, as glam's `any_orthonormal_vector` (Pixar's
// orthonormal basis).
fn any_orthonormal(v: vec3<f32>) -> vec3<f32> {
    let sign = select(-1.0, 1.0, v.z >= 0.0);
    let a = -1.0 / (sign + v.z);
    let b = v.x * v.y * a;
    return vec3(b, sign + v.y * v.y * a, -v.y);
}

@compute @workgroup_size(64)
fn instances(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&figures) {
        return;
    }
    let figure = figures[id.x];
    let first_output = characters[id.x].first_output;

    // Its box, centre and spread: for culling and its contact shadow.
    var sum = vec3(0.0);
    var low = vec3(3.4e38);
    var high = vec3(-3.4e38);
    for (var point = 0u; point < figure.point_count; point++) {
        let position = figure_point(figure, translation_of(world_from_point[first_output + point]));
        sum += position;
        low = min(low, position);
        high = max(high, position);
    }

    // The contact shadow: a disc under the figure, darker when it is near the floor; none
    // (a disc of no size) for a figure out of view.
    let visible = in_view(low - vec3(figure.cull_margin), high + vec3(figure.cull_margin));
    let center = sum / f32(max(figure.point_count, 1u));
    let spread = max(high.x - low.x, high.z - low.z);
    let lift = clamp(
        (low.y - figure.floor) / (SHADOW_LIFT_OF_HEIGHT * figure.figure_height),
        0.0,
        1.0,
    );
    let radius = max(
        spread * SHADOW_RADIUS_OF_SPREAD,
        figure.figure_height * SHADOW_RADIUS_OF_HEIGHT,
    );
    let strength = SHADOW_STRENGTH * (1.0 - SHADOW_LIFT_FADE * lift) * figure.shadow_scale;
    let first = id.x * SHADOW_WORDS + SHADOW_CENTER_SIZE_KIND_WORD;
    shadows[first] = center.x;
    shadows[first + 1u] = center.z;
    shadows[first + 2u] = select(0.0, radius, visible);
    shadows[first + 3u] = FLOOR_CONTACT_SHADOW;
    shadows[id.x * SHADOW_WORDS + SHADOW_STRENGTH_WORD] = select(0.0, strength, visible);
    if !visible {
        return;
    }

    // Joints: a sphere of the joint's radius at its display position, in slots taken at once.
    let draws_joints = (figure.flags & FIGURE_JOINTS) != 0u;
    let joint_slots = select(0u, figure.joint_count, draws_joints);
    let first_joint = atomicAdd(&drawn.joints, joint_slots);
    for (var point = 0u; point < joint_slots; point++) {
        let position = figure_point(figure, translation_of(world_from_point[first_output + point]));
        let look = point_looks[figure.first_look + point];
        let r = look.joint_radius;
        write_instance(
            false,
            first_joint + point,
            vec3(r, 0.0, 0.0),
            vec3(0.0, r, 0.0),
            vec3(0.0, 0.0, r),
            position,
            look.joint_color,
        );
    }

    // Bones: the unit bone from the parent to the point, rolled by the parent's x axis.
    let capsules = (figure.flags & FIGURE_CAPSULES) != 0u;
    let bone_points = select(0u, figure.point_count, (figure.flags & FIGURE_BONES) != 0u);
    for (var point = 0u; point < bone_points; point++) {
        let look = point_looks[figure.first_look + point];
        if look.parent == NONE {
            continue;
        }
        let parent = world_from_point[first_output + look.parent];
        let start = figure_point(figure, translation_of(parent));
        let end = figure_point(figure, translation_of(world_from_point[first_output + point]));
        let along = end - start;
        let length = length(along);
        var radius = look.bone_radius;
        if length <= radius * SHORTEST_BONE_IN_RADII {
            continue;
        }
        let axis = along / length;
        let parent_x = figure_vector(figure, vec3(parent.row_0.x, parent.row_1.x, parent.row_2.x));
        var side = parent_x - axis * dot(parent_x, axis);
        if dot(side, side) < PARALLEL_ROLL_SQUARED {
            side = any_orthonormal(axis);
        }
        side = normalize(side);
        let other = cross(side, axis);
        if capsules {
            // A capsule: thinner than the octahedron, with a sphere at each end (in the joint
            // list, as `append_instances` puts them).
            radius *= CAPSULE_RADIUS;
            let cap = atomicAdd(&drawn.joints, 2u);
            let x = vec3(radius, 0.0, 0.0);
            let y = vec3(0.0, radius, 0.0);
            let z = vec3(0.0, 0.0, radius);
            write_instance(false, cap, x, y, z, start, look.bone_color);
            write_instance(false, cap + 1u, x, y, z, end, look.bone_color);
        }
        let slot = atomicAdd(&drawn.bones, 1u);
        write_instance(true, slot, side * radius, along, other * radius, start, look.bone_color);
    }
}
