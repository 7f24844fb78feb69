//! An animation's keys as glTF wants them, for the export and for `convert --onto`: frame f at
//! f × frame time (strictly increasing in f32, or refused), LINEAR channels over one input
//! accessor, and rotations kept in one hemisphere from key to key (so that every player's
//! LINEAR turns the short way, not only those that check).

use glam::Quat;
use serde_json::{Value, json};

use super::GltfError;
use super::container::Binary;

/// The channels and samplers of one animation, all on one time accessor.
pub(crate) struct Keys {
    input: usize,
    channels: Vec<Value>,
    samplers: Vec<Value>,
}

impl Keys {
    /// Keys at `frame_count` frames of `frame_time` seconds.
    pub fn new(
        binary: &mut Binary,
        frame_count: usize,
        frame_time: f64,
    ) -> Result<Keys, GltfError> {
        let times: Vec<f32> = (0..frame_count)
            .map(|f| (f as f64 * frame_time) as f32)
            .collect();
        if let Some(frame) = times.windows(2).position(|pair| pair[1] <= pair[0]) {
            return Err(GltfError::Options(format!(
                "frame time {frame_time} s: frames {frame} and {} fall on the same glTF time (a 32-bit float)",
                frame + 1
            )));
        }
        Ok(Keys {
            input: binary.floats(&times, 1, "SCALAR", None, true),
            channels: Vec::new(),
            samplers: Vec::new(),
        })
    }

    /// A LINEAR channel of `node`'s `path` ("rotation": 4 values a key; "translation": 3).
    pub fn add(&mut self, binary: &mut Binary, node: usize, path: &str, values: &[f32]) {
        let (width, kind) = if path == "rotation" {
            (4, "VEC4")
        } else {
            (3, "VEC3")
        };
        let output = binary.floats(values, width, kind, None, false);
        self.channels.push(
            json!({ "sampler": self.samplers.len(), "target": { "node": node, "path": path } }),
        );
        self.samplers
            .push(json!({ "input": self.input, "output": output, "interpolation": "LINEAR" }));
    }

    /// The animation, named `name`.
    pub fn animation(self, name: &str) -> Value {
        json!({ "name": name, "channels": self.channels, "samplers": self.samplers })
    }
}

/// `rotations` with each key in the hemisphere of the one before.
pub(crate) fn continuous(rotations: impl IntoIterator<Item = Quat>) -> Vec<Quat> {
    let mut previous = Quat::IDENTITY;
    rotations
        .into_iter()
        .map(|rotation| {
            let rotation = if rotation.dot(previous) < 0.0 {
                -rotation
            } else {
                rotation
            };
            previous = rotation;
            rotation
        })
        .collect()
}
