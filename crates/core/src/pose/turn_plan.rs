//! A frame's joint rotations eight joints at a time: joints whose rotation channels turn
//! about the same axes in the same order (in most rigs every joint below the root) stand side
//! by side in lanes, so each turn is one vector step for eight joints rather than a step and
//! a choice of axis for each. The arithmetic of each lane is `turn::then_about_axis` and
//! `turn::renormalized`, in the same order, with no fused multiply-adds (Rust never contracts
//! float arithmetic), so every rotation is the one `Rig::local_rotation` gives, to the bit.

use glam::Quat;
use kinema_bvh::Axis;

use super::turn;

/// Joints a batch holds side by side.
pub(crate) const LANES: usize = 8;

/// Up to `LANES` joints with the same rotation axes, and where their turns are.
#[derive(Clone, Debug)]
struct Batch {
    axes: [Axis; 3],
    axis_count: u8,
    /// The joints in its lanes; lanes past `lanes` repeat the first (their turns are
    /// computed and dropped).
    joints: [u32; LANES],
    lanes: u8,
    /// Index of its first turn in the frame's turns: channel k's are `LANES` from
    /// `first_turn + k * LANES`, one a lane.
    first_turn: u32,
}

/// Which motion column each of a frame's turns reads, and the batches that multiply them.
#[derive(Clone, Debug, Default)]
pub(crate) struct TurnPlan {
    columns: Vec<u32>,
    batches: Vec<Batch>,
}

impl TurnPlan {
    /// The plan for joints whose rotation channels are `rotations` (axis and motion column,
    /// in CHANNELS order), in joint order.
    pub fn new<'a>(rotations: impl Iterator<Item = &'a [(Axis, u32)]>) -> TurnPlan {
        let rotations: Vec<&[(Axis, u32)]> = rotations.collect();
        // Groups of one axis order, in the order each first appears.
        let mut orders: Vec<(Vec<Axis>, Vec<u32>)> = Vec::new();
        for (joint, channels) in rotations.iter().enumerate() {
            let axes: Vec<Axis> = channels.iter().map(|&(axis, _)| axis).collect();
            match orders.iter_mut().find(|(order, _)| *order == axes) {
                Some((_, joints)) => joints.push(joint as u32),
                None => orders.push((axes, vec![joint as u32])),
            }
        }
        let mut plan = TurnPlan::default();
        for (axes, joints) in orders {
            for chunk in joints.chunks(LANES) {
                let mut lanes = [chunk[0]; LANES];
                lanes[..chunk.len()].copy_from_slice(chunk);
                let mut batch = Batch {
                    axes: [Axis::X; 3],
                    axis_count: axes.len() as u8,
                    joints: lanes,
                    lanes: chunk.len() as u8,
                    first_turn: plan.columns.len() as u32,
                };
                batch.axes[..axes.len()].copy_from_slice(&axes);
                for (channel, _) in axes.iter().enumerate() {
                    plan.columns.extend(
                        lanes
                            .iter()
                            .map(|&joint| rotations[joint as usize][channel].1),
                    );
                }
                plan.batches.push(batch);
            }
        }
        plan
    }

    /// The motion column of each turn, in the order `rotations_into` takes their sines and
    /// cosines.
    pub fn columns(&self) -> &[u32] {
        &self.columns
    }

    /// Writes each joint's rotation to `out[joint]` from the half-angle `sines` and
    /// `cosines` of `columns()`. (Compiled for AVX2 too, it measured the same: the scalar
    /// steps around the lanes set its pace.)
    pub fn rotations_into(&self, sines: &[f32], cosines: &[f32], out: &mut [Quat]) {
        for batch in &self.batches {
            let mut rotation = Lanes {
                x: [0.0; LANES],
                y: [0.0; LANES],
                z: [0.0; LANES],
                w: [1.0; LANES],
            };
            let axes = &batch.axes[..usize::from(batch.axis_count)];
            for (channel, &axis) in axes.iter().enumerate() {
                let at = batch.first_turn as usize + channel * LANES;
                let (Some(s), Some(c)) = (lanes_at(sines, at), lanes_at(cosines, at)) else {
                    continue;
                };
                rotation.turn(axis, s, c);
            }
            let joints = &batch.joints[..usize::from(batch.lanes)];
            for (lane, &joint) in joints.iter().enumerate() {
                if let Some(slot) = out.get_mut(joint as usize) {
                    *slot = turn::renormalized(rotation.lane(lane));
                }
            }
        }
    }
}

fn lanes_at(values: &[f32], at: usize) -> Option<&[f32; LANES]> {
    values.get(at..at + LANES)?.try_into().ok()
}

/// Eight rotations' terms, one array a term.
struct Lanes {
    x: [f32; LANES],
    y: [f32; LANES],
    z: [f32; LANES],
    w: [f32; LANES],
}

impl Lanes {
    fn lane(&self, lane: usize) -> [f32; 4] {
        [self.x[lane], self.y[lane], self.z[lane], self.w[lane]]
    }

    /// Each lane's rotation then turned about `axis` by its sine and cosine: the axis
    /// chosen once for all lanes, so that the loop is one vector step per term.
    #[inline(always)]
    fn turn(&mut self, axis: Axis, s: &[f32; LANES], c: &[f32; LANES]) {
        match axis {
            Axis::X => self.each(s, c, Axis::X),
            Axis::Y => self.each(s, c, Axis::Y),
            Axis::Z => self.each(s, c, Axis::Z),
        }
    }

    #[inline(always)]
    fn each(&mut self, s: &[f32; LANES], c: &[f32; LANES], axis: Axis) {
        for lane in 0..LANES {
            [self.x[lane], self.y[lane], self.z[lane], self.w[lane]] =
                turn::then_about_axis(self.lane(lane), axis, (s[lane], c[lane]));
        }
    }
}
