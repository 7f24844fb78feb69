//! The per-frame arrays, computed without Python: FK for chosen frames on every core, and
//! the local rotations in the layouts `local_rotations` offers.

use glam::{Affine3A, Mat3, Quat};
use kinema_bvh::{Axis, Motion};
use kinema_core::pose::{Pose, Rig, TranslationMode, euler};

/// Below this many frames a second thread costs more than it saves.
const FRAMES_PER_THREAD: usize = 64;

/// `frames.len() × per_frame` values, `fill(state, frame, out)` writing each frame's share,
/// split over the cores in contiguous runs of frames (each thread with its own `state`).
pub fn per_frame_in_parallel<S, T>(
    frames: &[usize],
    per_frame: usize,
    state: impl Fn() -> S + Sync,
    fill: impl Fn(&mut S, usize, &mut [T]) + Sync,
) -> Vec<T>
where
    T: Copy + Default + Send,
{
    let mut out = vec![T::default(); frames.len() * per_frame];
    if per_frame == 0 || frames.is_empty() {
        return out;
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = cores.min(frames.len().div_ceil(FRAMES_PER_THREAD)).max(1);
    let frames_per_thread = frames.len().div_ceil(threads);
    std::thread::scope(|scope| {
        for (frames, out) in frames
            .chunks(frames_per_thread)
            .zip(out.chunks_mut(frames_per_thread * per_frame))
        {
            let (state, fill) = (&state, &fill);
            scope.spawn(move || {
                let mut state = state();
                for (&frame, out) in frames.iter().zip(out.chunks_mut(per_frame)) {
                    fill(&mut state, frame, out);
                }
            });
        }
    });
    out
}

/// One frame's channel values (empty for the rest pose of a motion without frames).
pub fn frame_values(motion: &Motion, frame: usize) -> &[f32] {
    motion.frame(frame).unwrap_or(&[])
}

/// World positions of every point at `frames`: `[frame][point][xyz]`.
pub fn positions(rig: &Rig, motion: &Motion, mode: TranslationMode, frames: &[usize]) -> Vec<f32> {
    per_frame_in_parallel(
        frames,
        rig.point_count() * 3,
        || rig.new_pose(),
        |pose: &mut Pose, frame, out| {
            rig.evaluate_values(frame_values(motion, frame), mode, pose);
            for (point, xyz) in pose.positions().zip(out.chunks_exact_mut(3)) {
                xyz.copy_from_slice(&point.to_array());
            }
        },
    )
}

/// `world_from_joint` of every joint at `frames` as row-major 4×4 matrices (column vectors:
/// the translation is the last column).
pub fn world_matrices(
    rig: &Rig,
    motion: &Motion,
    mode: TranslationMode,
    frames: &[usize],
) -> Vec<f32> {
    let joints = rig.joint_count();
    per_frame_in_parallel(
        frames,
        joints * 16,
        || rig.new_pose(),
        |pose: &mut Pose, frame, out| {
            rig.evaluate_values(frame_values(motion, frame), mode, pose);
            for (transform, matrix) in pose.world_from_point[..joints]
                .iter()
                .zip(out.chunks_exact_mut(16))
            {
                matrix.copy_from_slice(&row_major(transform));
            }
        },
    )
}

fn row_major(transform: &Affine3A) -> [f32; 16] {
    let columns = [
        transform.matrix3.x_axis,
        transform.matrix3.y_axis,
        transform.matrix3.z_axis,
        transform.translation,
    ];
    let mut matrix = [0.0; 16];
    for (column, vector) in columns.iter().enumerate() {
        for (row, value) in vector.to_array().into_iter().enumerate() {
            matrix[row * 4 + column] = value;
        }
    }
    matrix[15] = 1.0;
    matrix
}

/// How `local_rotations` lays each joint's rotation out.
#[derive(Clone, Copy, Debug)]
pub enum RotationLayout {
    /// w, x, y, z (LAFAN1's `Anim` order).
    Quaternion,
    /// 3×3, row-major.
    Matrix,
    /// The first two columns of the matrix, column after column (Zhou et al.'s 6D).
    SixD,
    /// Intrinsic angles in degrees about these axes, in this order, continuous in time.
    Euler([Axis; 3]),
}

impl RotationLayout {
    pub fn width(self) -> usize {
        match self {
            RotationLayout::Quaternion => 4,
            RotationLayout::Matrix => 9,
            RotationLayout::SixD => 6,
            RotationLayout::Euler(_) => 3,
        }
    }
}

/// Every joint's local rotation at every frame, `[frame][joint][width]`.
pub fn local_rotations(rig: &Rig, motion: &Motion, layout: RotationLayout) -> Vec<f32> {
    let frames: Vec<usize> = (0..motion.frame_count()).collect();
    let joints = rig.joint_count();
    let width = layout.width();
    if let RotationLayout::Euler(axes) = layout {
        // Each frame's angles are chosen nearest the previous frame's: one pass in time.
        let mut out = Vec::with_capacity(frames.len() * joints * 3);
        let mut previous = vec![[0.0f64; 3]; joints];
        for &frame in &frames {
            let values = frame_values(motion, frame);
            for (joint, near) in previous.iter_mut().enumerate() {
                let rotation = rig.local_rotation(joint, values).as_dquat();
                let angles = euler::angles_for(rotation, &axes, near);
                *near = [angles[0], angles[1], angles[2]];
                out.extend(angles.iter().map(|&angle| angle as f32));
            }
        }
        return out;
    }
    per_frame_in_parallel(
        &frames,
        joints * width,
        || (),
        |(), frame, out| {
            let values = frame_values(motion, frame);
            for (joint, slot) in out.chunks_exact_mut(width).enumerate() {
                let rotation = rig.local_rotation(joint, values);
                write_rotation(rotation, layout, slot);
            }
        },
    )
}

fn write_rotation(rotation: Quat, layout: RotationLayout, slot: &mut [f32]) {
    let matrix = Mat3::from_quat(rotation);
    match layout {
        RotationLayout::Quaternion => {
            slot.copy_from_slice(&[rotation.w, rotation.x, rotation.y, rotation.z]);
        }
        RotationLayout::Matrix => slot.copy_from_slice(&matrix.transpose().to_cols_array()),
        RotationLayout::SixD => {
            slot[..3].copy_from_slice(&matrix.x_axis.to_array());
            slot[3..].copy_from_slice(&matrix.y_axis.to_array());
        }
        RotationLayout::Euler(_) => unreachable!("Euler angles are written in time order"),
    }
}

/// Every joint's local translation at every frame, `[frame][joint][xyz]`.
pub fn local_translations(rig: &Rig, motion: &Motion, mode: TranslationMode) -> Vec<f32> {
    let frames: Vec<usize> = (0..motion.frame_count()).collect();
    per_frame_in_parallel(
        &frames,
        rig.joint_count() * 3,
        || (),
        |(), frame, out| {
            let values = frame_values(motion, frame);
            for (joint, xyz) in out.chunks_exact_mut(3).enumerate() {
                let translation = rig.local_translation(joint, values, mode);
                xyz.copy_from_slice(&translation.to_array());
            }
        },
    )
}
