//! glTF 2.0 out (`kinema convert -o OUT.glb|.gltf`): the skeleton and its motion in metres
//! and Y up, with the mannequin skinned to it, checked before it is handed back by reading
//! the written bytes with the `gltf` crate and evaluating the file's own nodes and samplers
//! against kinema's FK. Read back in by `import::gltf_motion`: a skinned, animated glTF as a
//! BVH motion.

mod check;
pub(crate) mod container;
mod export;
pub(crate) mod keys;
mod scene;

use std::ops::Range;

use kinema_bvh::Bvh;

pub(crate) use export::conversion;
pub use export::{Conversion, SourceLengths, UNKNOWN_UNITS_HEIGHT_M};
pub use scene::{Property, Scene, SceneNode, Track, placed};

use crate::analysis::UpAxis;
use crate::edit::{self, ConvertError, ConvertOptions};
use crate::pose::{Rig, RigError, TranslationMode};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GltfFormat {
    /// `.glb`: JSON and the binary buffer in one file.
    #[default]
    Binary,
    /// `.gltf`: JSON, the buffer inline as base64.
    Embedded,
}

impl GltfFormat {
    /// From an output's extension (`glb` or `gltf`, any case).
    pub fn from_extension(extension: &str) -> Option<GltfFormat> {
        match extension.to_ascii_lowercase().as_str() {
            "glb" => Some(GltfFormat::Binary),
            "gltf" => Some(GltfFormat::Embedded),
            _ => None,
        }
    }
}

/// What an export does; the default writes the whole motion as a `.glb` with the mannequin.
#[derive(Clone, Debug)]
pub struct GltfOptions {
    /// Source frames kept, 0-based, end excluded.
    pub trim: Option<Range<usize>>,
    /// Resample to this many frames per second.
    pub fps: Option<f64>,
    /// Joint renames, `(from, to)`, applied in order.
    pub renames: Vec<(String, String)>,
    /// How the input's position channels are read.
    pub translation: TranslationMode,
    /// The input's units (guessed when not given).
    pub lengths: SourceLengths,
    /// The input's up axis (guessed when not given).
    pub up: Option<UpAxis>,
    /// The mannequin, skinned to the joints.
    pub mesh: bool,
    pub format: GltfFormat,
}

impl Default for GltfOptions {
    fn default() -> GltfOptions {
        GltfOptions {
            trim: None,
            fps: None,
            renames: Vec::new(),
            translation: TranslationMode::Auto,
            lengths: SourceLengths::Guess,
            up: None,
            mesh: true,
            format: GltfFormat::Binary,
        }
    }
}

/// A checked export: the file's bytes and what it holds.
#[derive(Debug)]
pub struct GltfExport {
    pub bytes: Vec<u8>,
    pub conversion: Conversion,
    pub frame_count: usize,
    pub frame_time: f64,
    /// The mannequin's vertices (0 without the mesh).
    pub vertex_count: usize,
}

#[derive(Debug, thiserror::Error)]
pub enum GltfError {
    #[error("{0}")]
    Options(String),
    #[error(transparent)]
    Edit(#[from] ConvertError),
    #[error("inconsistent skeleton: {0}")]
    Rig(#[from] RigError),
    #[error("`{point}`: its {what} is not a number (`kinema lint` finds these)")]
    NotFinite { point: String, what: String },
    #[error("not a glTF file kinema can read: {0}")]
    Read(String),
    #[error("{0}")]
    Invalid(String),
    #[error(transparent)]
    Motion(#[from] crate::world_motion::WorldMotionError),
    #[error(
        "the glTF file does not match: `{point}` at frame {frame} is {error} m off (tolerance {tolerance} m); this is a bug"
    )]
    Mismatch {
        point: String,
        frame: usize,
        error: f32,
        tolerance: f32,
    },
}

/// What the gltf crate's readers give: the document, its buffers and its images.
pub type Imported = (
    ::gltf::Document,
    Vec<::gltf::buffer::Data>,
    Vec<::gltf::image::Data>,
);

/// A glTF read from bytes (`.glb`, or `.gltf` with its buffers inline) by the gltf crate.
pub fn read_bytes(bytes: &[u8]) -> Result<Imported, GltfError> {
    guarded(
        || ::gltf::import_slice(bytes).map_err(|error| GltfError::Read(error.to_string())),
        GltfError::Read,
    )
}

/// A glTF read from a file by the gltf crate (its buffers may be files beside it).
pub fn read_file(path: &std::path::Path) -> Result<Imported, GltfError> {
    guarded(
        || ::gltf::import(path).map_err(|error| GltfError::Read(error.to_string())),
        GltfError::Read,
    )
}

/// `read`, which goes through the gltf crate, with a panic inside it reported as the file's
/// error (`failed` with why): the crate indexes some arrays before it checks the index (a
/// broken file's mesh accessors, in its own validation) and trusts an accessor's type where
/// it reads one (only a debug build asserts it), and a broken file must never take the
/// viewer down.
pub(crate) fn guarded<T, E>(
    read: impl FnOnce() -> Result<T, E>,
    failed: impl FnOnce(String) -> E,
) -> Result<T, E> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(read)).unwrap_or_else(|_| {
        Err(failed(
            "the glTF reader failed on it (its references or types do not hold together)"
                .to_owned(),
        ))
    })
}

/// `bvh` as a glTF document named `name` (the scene, skin and animation), checked.
pub fn export(bvh: &Bvh, options: &GltfOptions, name: &str) -> Result<GltfExport, GltfError> {
    // Trimming, resampling and renaming are the BVH conversion's (and checked there).
    let edited;
    let source = if options.trim.is_some() || options.fps.is_some() || !options.renames.is_empty() {
        let convert = ConvertOptions {
            trim: options.trim.clone(),
            fps: options.fps,
            renames: options.renames.clone(),
            ..ConvertOptions::default()
        };
        edited = edit::convert(bvh, &convert)?.bvh;
        &edited
    } else {
        bvh
    };
    let rig = Rig::new(source.skeleton(), source.motion())?;
    let motion = source.motion();
    let mode = options.translation;
    let conversion = export::conversion(&rig, motion, mode, options.lengths, options.up)?;
    let take = export::Take::new(&rig, motion, mode, &conversion);
    let body = options.mesh.then(|| take.body());
    let (document, binary) = take.document(body.as_ref(), name)?;
    let bytes = match options.format {
        GltfFormat::Binary => container::glb(document, binary),
        GltfFormat::Embedded => container::gltf(document, binary),
    };
    check::check(&bytes, &rig, motion, mode, &take)?;
    Ok(GltfExport {
        bytes,
        conversion,
        frame_count: motion.frame_count(),
        frame_time: motion.frame_time(),
        vertex_count: body.map_or(0, |body| body.vertex_count()),
    })
}
