//! The byte side of a glTF file: one binary buffer whose views and accessors follow the
//! rules validators enforce (every view starts on a 4-byte boundary; POSITION and animation
//! inputs carry `min` and `max`), and the two containers: `.glb` (JSON and BIN chunks, each
//! padded to 4 bytes, JSON with spaces, BIN with zeros) and `.gltf` (JSON with the buffer
//! inline as a base64 data URI, so the file stands alone).

use base64::Engine;
use serde_json::{Value, json};

/// `bufferView.target` for vertex attributes and for indices.
pub const ARRAY_BUFFER: u32 = 34962;
pub const ELEMENT_ARRAY_BUFFER: u32 = 34963;

const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;

/// The binary buffer being built, with its views and accessors as JSON.
#[derive(Default)]
pub struct Binary {
    pub bytes: Vec<u8>,
    pub views: Vec<Value>,
    pub accessors: Vec<Value>,
}

impl Binary {
    fn push_view(&mut self, data: &[u8], target: Option<u32>) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        let mut view = json!({
            "buffer": 0,
            "byteOffset": self.bytes.len(),
            "byteLength": data.len(),
        });
        if let Some(target) = target {
            view["target"] = json!(target);
        }
        self.bytes.extend_from_slice(data);
        self.views.push(view);
        self.views.len() - 1
    }

    /// Floats, `width` per element (`kind`: "SCALAR", "VEC3", "VEC4", "MAT4"); `bounds` adds
    /// each component's `min` and `max`.
    pub fn floats(
        &mut self,
        values: &[f32],
        width: usize,
        kind: &str,
        target: Option<u32>,
        bounds: bool,
    ) -> usize {
        let view = self.push_view(bytemuck::cast_slice(values), target);
        let mut accessor = json!({
            "bufferView": view,
            "componentType": FLOAT,
            "count": values.len() / width,
            "type": kind,
        });
        if bounds {
            let mut low = vec![f32::INFINITY; width];
            let mut high = vec![f32::NEG_INFINITY; width];
            for element in values.chunks(width) {
                for (component, &value) in element.iter().enumerate() {
                    low[component] = low[component].min(value);
                    high[component] = high[component].max(value);
                }
            }
            accessor["min"] = json!(low);
            accessor["max"] = json!(high);
        }
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }

    /// Joint indices, four per vertex.
    pub fn joints(&mut self, joints: &[[u16; 4]]) -> usize {
        let bytes: Vec<u8> = joints
            .iter()
            .flatten()
            .flat_map(|j| j.to_le_bytes())
            .collect();
        let view = self.push_view(&bytes, Some(ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": UNSIGNED_SHORT,
            "count": joints.len(),
            "type": "VEC4",
        }));
        self.accessors.len() - 1
    }

    pub fn indices(&mut self, indices: &[u32]) -> usize {
        let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.push_view(&bytes, Some(ELEMENT_ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": UNSIGNED_INT,
            "count": indices.len(),
            "type": "SCALAR",
        }));
        self.accessors.len() - 1
    }
}

/// The document with its buffer, as a `.glb`.
pub fn glb(mut document: Value, binary: Vec<u8>) -> Vec<u8> {
    // glTF is little-endian, as is every platform we build for (the floats go out as they
    // lie in memory).
    const _: () = assert!(cfg!(target_endian = "little"));
    if !binary.is_empty() {
        document["buffers"] = json!([{ "byteLength": binary.len() }]);
    }
    let mut json = serde_json::to_vec(&document).expect("a JSON value always serializes");
    pad(&mut json, b' ');
    let mut bin = binary;
    pad(&mut bin, 0);
    let total = 12 + 8 + json.len() + if bin.is_empty() { 0 } else { 8 + bin.len() };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
    }
    out
}

/// The document with its buffer inline, as a `.gltf`.
pub fn gltf(mut document: Value, binary: Vec<u8>) -> Vec<u8> {
    if !binary.is_empty() {
        let encoded = base64::engine::general_purpose::STANDARD.encode(&binary);
        document["buffers"] = json!([{
            "byteLength": binary.len(),
            "uri": format!("data:application/octet-stream;base64,{encoded}"),
        }]);
    }
    let mut text = serde_json::to_vec_pretty(&document).expect("a JSON value always serializes");
    text.push(b'\n');
    text
}

fn pad(bytes: &mut Vec<u8>, with: u8) {
    while !bytes.len().is_multiple_of(4) {
        bytes.push(with);
    }
}
