//! FBX motion as BVH (Maya, MotionBuilder, 3ds Max, Blender; binary and ASCII, FBX 6.1 to
//! 7.7), read by ufbx. The skeleton is the file's bones: its limb nodes and the nodes its
//! skins bind to, each joint's parent its nearest ancestor among them (`joint_tree`); nodes
//! between joints (an armature, a scale helper) stay in the joints' world transforms.
//!
//! ufbx evaluates every node's local transform at a time (pre- and post-rotations, pivots,
//! rotation orders; non-standard scale inheritance is made standard at load, with helper
//! nodes where it must), and a world transform is its parent's times its own: sampled at the
//! file's frame rate over the take's span. The BVH keeps the file's own units and axes (the
//! scene's unit scale and up axis say what they are), as the glTF import keeps its. The
//! result is checked like every output (`world_motion::check`).
//!
//! ufbx reads within limits set from the file's size (memory and allocation counts), so a
//! hostile file is refused instead of obeyed.

use glam::{DAffine3, DMat3, DVec3};

use super::{Format, ImportError, Imported, MAX_FRAMES, MAX_JOINT_FRAMES, Reading, SourceSpace};
use crate::analysis::UpAxis;
use crate::joint_tree::{Hierarchy, NodeTree};
use crate::world_motion::{Placed, WorldMotionError, check};

/// The frame rate of a file that says none (or says zero).
const DEFAULT_FPS: f64 = 30.0;

#[derive(Debug, thiserror::Error)]
pub enum FbxError {
    /// What ufbx says of a file it cannot read (truncated, corrupt, over the limits).
    #[error("not a readable FBX file: {0}")]
    Read(String),
    #[error(
        "the file has no skeleton: no limb nodes and no skin bound to nodes (kinema reads a motion from an FBX file's bones)"
    )]
    NoSkeleton,
    #[error("no take {wanted:?}: the file's takes are {}", super::list_takes(.takes))]
    NoSuchTake { wanted: String, takes: Vec<String> },
    #[error(
        "take {take:?} runs {seconds} s at {fps} frames a second: {frames} frames of {joints} joints, more than kinema reads ({MAX_FRAMES} frames, {MAX_JOINT_FRAMES} joint-frames)"
    )]
    TooLong {
        take: String,
        seconds: f64,
        fps: f64,
        frames: f64,
        joints: usize,
    },
    #[error("node `{node}` at {seconds} s has a transform that is not a number (a zero scale?)")]
    NotANumber { node: String, seconds: f64 },
    #[error(transparent)]
    Motion(#[from] WorldMotionError),
}

/// Whether the bytes start as an FBX file does: the binary form's magic, or the text form's
/// opening comment or header.
pub(super) fn sniffs(text: &[u8]) -> bool {
    text.starts_with(b"Kaydara FBX Binary")
        || text.starts_with(b"; FBX")
        || text.starts_with(b"FBXHeaderExtension")
}

/// The motion of the take `reading` names (by name or index; `None`: the first) in FBX bytes.
pub(super) fn from_bytes(bytes: &[u8], reading: &Reading) -> Result<Imported, ImportError> {
    let scene = ufbx::load_memory(bytes, load_options(bytes.len())).map_err(read_error)?;
    Ok(imported(&scene, reading.take, threads(reading))?)
}

/// How many threads sample a take: one where the caller keeps the cores busy already (a
/// library's workers), else one a core.
fn threads(reading: &Reading) -> usize {
    if reading.on_this_thread {
        1
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    }
}

/// [`from_bytes`] from a file whose first bytes, `head`, were read already: ufbx reads the
/// rest as it parses, so the whole file is never held beside its scene.
pub(super) fn read(
    head: &[u8],
    file: std::fs::File,
    reading: &Reading,
) -> Result<Imported, ImportError> {
    let size = file.metadata()?.len();
    let options = load_options(usize::try_from(size).unwrap_or(usize::MAX));
    let scene =
        ufbx::load_stream_prefix(ufbx::Stream::File(file), head, options).map_err(read_error)?;
    Ok(imported(&scene, reading.take, threads(reading))?)
}

/// What ufbx may allocate reading `file_bytes`: enough for any real file (its scene takes a
/// few times the file), and no more, so that a small hostile file cannot ask for gigabytes.
fn limits(file_bytes: usize) -> ufbx::AllocatorOpts {
    ufbx::AllocatorOpts {
        memory_limit: (64 << 20) + file_bytes.saturating_mul(32),
        allocation_limit: 1_000_000 + file_bytes,
        ..Default::default()
    }
}

fn load_options(file_bytes: usize) -> ufbx::LoadOpts<'static> {
    ufbx::LoadOpts {
        temp_allocator: limits(file_bytes),
        result_allocator: limits(file_bytes),
        load_external_files: false,
        evaluate_skinning: false,
        evaluate_caches: false,
        ignore_embedded: true,
        // Scale inheritance other than the standard one (Maya's segment scale compensation,
        // 3ds Max's) made standard, so that a world transform is its parent's times its own.
        inherit_mode_handling: ufbx::InheritModeHandling::Compensate,
        ..Default::default()
    }
}

/// ufbx's error, with what it adds about where.
fn read_error(error: ufbx::Error) -> FbxError {
    let info = error.info();
    FbxError::Read(if info.is_empty() {
        error.description.to_string()
    } else {
        format!("{}: {info}", error.description)
    })
}

/// The scene's node tree as `joint_tree` reads it, by ufbx's node index.
struct Nodes<'a> {
    scene: &'a ufbx::Scene,
}

impl NodeTree for Nodes<'_> {
    fn node_count(&self) -> usize {
        self.scene.nodes.len()
    }

    fn parent(&self, node: usize) -> Option<usize> {
        (self.scene.nodes[node].parent.as_ref()).map(|parent| parent.element.typed_id as usize)
    }

    fn name(&self, node: usize) -> &str {
        &self.scene.nodes[node].element.name
    }
}

/// The file's bones: its limb nodes and the nodes its skins' clusters bind to.
fn joint_nodes(scene: &ufbx::Scene) -> Vec<usize> {
    let mut joints: Vec<usize> = (scene.nodes.iter())
        .filter(|node| node.attrib_type == ufbx::ElementType::Bone && !node.is_root)
        .map(|node| node.element.typed_id as usize)
        .collect();
    for cluster in &scene.skin_clusters {
        if let Some(bone) = cluster.bone_node.as_ref() {
            joints.push(bone.element.typed_id as usize);
        }
    }
    joints.sort_unstable();
    joints.dedup();
    joints
}

/// Which of `names` is chosen: by its name, else by its index; `None`: the first.
fn chosen_take(names: &[String], take: Option<&str>) -> Result<Option<usize>, FbxError> {
    let Some(wanted) = take else {
        return Ok((!names.is_empty()).then_some(0));
    };
    let by_name = names.iter().position(|name| name == wanted);
    let by_index = || wanted.parse::<usize>().ok().filter(|&i| i < names.len());
    match by_name.or_else(by_index) {
        Some(index) => Ok(Some(index)),
        None => Err(FbxError::NoSuchTake {
            wanted: wanted.to_owned(),
            takes: names.to_vec(),
        }),
    }
}

/// The names of the file's takes (its animation stacks; FBX 6.1's takes), in file order.
fn take_names(scene: &ufbx::Scene) -> Vec<String> {
    (scene.anim_stacks.iter())
        .map(|stack| stack.element.name.to_string())
        .collect()
}

fn imported(
    root: &ufbx::SceneRoot,
    take: Option<&str>,
    threads: usize,
) -> Result<Imported, FbxError> {
    let scene: &ufbx::Scene = root;
    let joints = joint_nodes(scene);
    if joints.is_empty() {
        return Err(FbxError::NoSkeleton);
    }
    let tree = Nodes { scene };
    let hierarchy = Hierarchy::new(&tree, &joints);
    let takes = take_names(scene);
    let chosen = chosen_take(&takes, take)?;
    let rest_nodes: Vec<Placed> = (scene.nodes.iter())
        .map(|node| placed(&affine(&node.node_to_world)))
        .collect();
    let rest: Vec<Placed> = hierarchy.nodes.iter().map(|&n| rest_nodes[n]).collect();
    let fps = Some(scene.settings.frames_per_second)
        .filter(|fps| fps.is_finite() && *fps > 0.0)
        .unwrap_or(DEFAULT_FPS);
    let frames = match chosen {
        Some(index) => sample(root, index, &hierarchy, fps, threads)?,
        None => Vec::new(),
    };
    let skeleton = hierarchy.skeleton(&tree, &rest_nodes);
    let bvh = skeleton.to_bvh(&rest, &frames, 1.0 / fps)?;
    check(&bvh, &frames)?;
    let mut notes = Vec::new();
    if chosen.is_none() {
        notes.push("the file has no animation: its skeleton at rest, 0 frames".to_owned());
    }
    let source = SourceSpace {
        metres_per_unit: Some(scene.settings.unit_meters as f32)
            .filter(|m| m.is_finite() && *m > 0.0),
        up: up_axis(scene.settings.axes.up),
    };
    Ok(Imported {
        takes,
        take: chosen,
        notes,
        ..Imported::motion(bvh, Format::Fbx, source)
    })
}

/// Every joint's world placement at each frame of take `take`, at `fps` over its span; the
/// frames shared out among `threads` threads (ufbx's scene is read-only once loaded).
fn sample(
    root: &ufbx::SceneRoot,
    take: usize,
    hierarchy: &Hierarchy,
    fps: f64,
    threads: usize,
) -> Result<Vec<Vec<Placed>>, FbxError> {
    let scene: &ufbx::Scene = root;
    let stack = &scene.anim_stacks[take];
    let seconds = stack.time_end - stack.time_begin;
    let count = (seconds * fps + 1e-6).floor() + 1.0;
    let joints = hierarchy.nodes.len();
    let most = MAX_FRAMES.min(MAX_JOINT_FRAMES / joints.max(1));
    if !(count.is_finite() && count >= 1.0 && count <= most as f64) {
        return Err(FbxError::TooLong {
            take: stack.element.name.to_string(),
            seconds,
            fps,
            frames: count,
            joints,
        });
    }
    let order = nodes_above(scene, &hierarchy.nodes);
    let count = count as usize;
    // A thread for at least 256 frames: fewer are not worth starting one.
    let threads = threads.clamp(1, count.div_ceil(256).max(1));
    let per_thread = count.div_ceil(threads);
    let sample_range = |frames: std::ops::Range<usize>| {
        let scene: &ufbx::Scene = root;
        let stack = &scene.anim_stacks[take];
        let mut world = vec![DAffine3::IDENTITY; scene.nodes.len()];
        let mut poses = Vec::with_capacity(frames.len());
        for frame in frames {
            let time = stack.time_begin + frame as f64 / fps;
            poses.push(pose_at(
                scene,
                &stack.anim,
                &order,
                hierarchy,
                time,
                &mut world,
            )?);
        }
        Ok::<_, FbxError>(poses)
    };
    if threads == 1 {
        return sample_range(0..count);
    }
    let chunks: Vec<Result<Vec<Vec<Placed>>, FbxError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let range = t * per_thread..((t + 1) * per_thread).min(count);
                scope.spawn(move || sample_range(range))
            })
            .collect();
        (handles.into_iter())
            .map(|handle| handle.join().expect("sampling does not panic"))
            .collect()
    });
    let mut frames = Vec::with_capacity(count);
    for chunk in chunks {
        frames.extend(chunk?);
    }
    Ok(frames)
}

/// `joints` and every node above them, parents first: the nodes a joint's world transform is
/// made of.
fn nodes_above(scene: &ufbx::Scene, joints: &[usize]) -> Vec<usize> {
    let mut needed = vec![false; scene.nodes.len()];
    for &joint in joints {
        let mut node = Some(&scene.nodes[joint]);
        while let Some(at) = node
            && !std::mem::replace(&mut needed[at.element.typed_id as usize], true)
        {
            node = at.parent.as_deref();
        }
    }
    let mut order: Vec<usize> = (0..scene.nodes.len()).filter(|&n| needed[n]).collect();
    order.sort_by_key(|&n| scene.nodes[n].node_depth);
    order
}

/// The joints' world placements at `time`: each node of `order` (parents first) its parent's
/// world transform times its local one, as ufbx evaluates it; `world` is scratch.
fn pose_at(
    scene: &ufbx::Scene,
    anim: &ufbx::Anim,
    order: &[usize],
    hierarchy: &Hierarchy,
    time: f64,
    world: &mut [DAffine3],
) -> Result<Vec<Placed>, FbxError> {
    for &index in order {
        let node = &scene.nodes[index];
        let local = ufbx::evaluate_transform(anim, node, time);
        let parent = (node.parent.as_ref())
            .map_or(DAffine3::IDENTITY, |p| world[p.element.typed_id as usize]);
        world[index] = parent * transform(&local);
    }
    let pose: Vec<Placed> = hierarchy.nodes.iter().map(|&n| placed(&world[n])).collect();
    if let Some(joint) = pose
        .iter()
        .position(|(p, q)| !p.is_finite() || !q.is_finite())
    {
        return Err(FbxError::NotANumber {
            node: scene.nodes[hierarchy.nodes[joint]].element.name.to_string(),
            seconds: time,
        });
    }
    Ok(pose)
}

fn transform(local: &ufbx::Transform) -> DAffine3 {
    let t = local.translation;
    let r = local.rotation;
    let s = local.scale;
    DAffine3::from_scale_rotation_translation(
        DVec3::new(s.x, s.y, s.z),
        glam::DQuat::from_xyzw(r.x, r.y, r.z, r.w),
        DVec3::new(t.x, t.y, t.z),
    )
}

fn affine(m: &ufbx::Matrix) -> DAffine3 {
    DAffine3 {
        matrix3: DMat3::from_cols(
            DVec3::new(m.m00, m.m10, m.m20),
            DVec3::new(m.m01, m.m11, m.m21),
            DVec3::new(m.m02, m.m12, m.m22),
        ),
        translation: DVec3::new(m.m03, m.m13, m.m23),
    }
}

/// Where a transform puts its origin and how it turns, without its scale (a BVH's joints are
/// rigid), in f32.
fn placed(world: &DAffine3) -> Placed {
    let (_, rotation, translation) = world.to_scale_rotation_translation();
    (translation.as_vec3(), rotation.normalize().as_quat())
}

fn up_axis(axis: ufbx::CoordinateAxis) -> Option<UpAxis> {
    match axis {
        ufbx::CoordinateAxis::PositiveX => Some(UpAxis::X),
        ufbx::CoordinateAxis::NegativeX => Some(UpAxis::NegX),
        ufbx::CoordinateAxis::PositiveY => Some(UpAxis::Y),
        ufbx::CoordinateAxis::NegativeY => Some(UpAxis::NegY),
        ufbx::CoordinateAxis::PositiveZ => Some(UpAxis::Z),
        ufbx::CoordinateAxis::NegativeZ => Some(UpAxis::NegZ),
        ufbx::CoordinateAxis::Unknown => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::{Rig, TranslationMode};

    /// For every file of ../shared/fbx, FBX → BVH → kinema's FK equals ufbx's own evaluation
    /// of the whole scene (`evaluate_scene`: every node's world transform, as ufbx composes
    /// it) at each sampled time, within 1e-4 of the figure's height.
    #[test]
    fn the_bvh_plays_what_ufbx_evaluates_at_every_sampled_time() {
        let Some(files) = kinema_testkit::fbx_files("fbx against ufbx") else {
            return;
        };
        for path in files {
            let bytes = std::fs::read(&path).unwrap();
            let scene = ufbx::load_memory(&bytes, load_options(bytes.len())).unwrap();
            let imported = imported(&scene, None, 2).unwrap();
            let bvh = &imported.bvh;
            let Some(take) = imported.take else { continue };
            let stack = &scene.anim_stacks[take];
            let hierarchy = Hierarchy::new(&Nodes { scene: &scene }, &joint_nodes(&scene));
            let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
            let mut pose = rig.new_pose();
            let fps = 1.0 / bvh.motion().frame_time();
            let frames = bvh.motion().frame_count();
            let mut height = 0.0f32;
            let mut worst = (0.0f32, 0usize, 0usize);
            // Every frame of a short take; a long one at 200 times spread over it.
            let step = (frames / 200).max(1);
            for frame in (0..frames).step_by(step) {
                let time = stack.time_begin + frame as f64 / fps;
                let evaluated =
                    ufbx::evaluate_scene(&scene, &stack.anim, time, Default::default()).unwrap();
                rig.evaluate_values(
                    bvh.motion().frame(frame).unwrap(),
                    TranslationMode::Auto,
                    &mut pose,
                );
                let want: Vec<glam::Vec3> = (hierarchy.nodes.iter())
                    .map(|&node| placed(&affine(&evaluated.nodes[node].node_to_world)).0)
                    .collect();
                if frame == 0 {
                    let min = want
                        .iter()
                        .copied()
                        .fold(glam::Vec3::INFINITY, glam::Vec3::min);
                    let max =
                        (want.iter().copied()).fold(glam::Vec3::NEG_INFINITY, glam::Vec3::max);
                    height = (max - min).max_element();
                }
                for (joint, want) in want.iter().enumerate() {
                    let miss = pose.position(joint).distance(*want);
                    if miss > worst.0 {
                        worst = (miss, frame, joint);
                    }
                }
            }
            let relative = worst.0 / height.max(f32::MIN_POSITIVE);
            println!(
                "{}: {frames} frames, worst {relative:.2e} of the height (joint {}, frame {})",
                path.file_name().unwrap().to_string_lossy(),
                worst.2,
                worst.1
            );
            assert!(
                relative <= 1e-4,
                "{}: joint {} at frame {} is {relative:.2e} of the height off ufbx's evaluation",
                path.display(),
                worst.2,
                worst.1
            );
        }
    }

    #[test]
    fn limits_grow_with_the_file_and_stay_bounded_for_a_small_one() {
        let small = limits(100);
        assert!(small.memory_limit < 100 << 20);
        let large = limits(10 << 20);
        assert!(large.memory_limit >= 320 << 20);
    }
}
