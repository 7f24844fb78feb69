//! The one door every motion file comes in by: the viewer, the library, each subcommand and
//! Python open a file through [`open`] (or [`from_bytes`]), and get back the same
//! [`Imported`] whatever the format: a skeleton and motion in kinema-bvh's model, the file's
//! own units and axes where it says them, and a rigged mesh where it brings one.
//!
//! The format is chosen by the file's first bytes (glTF's magic or JSON, FBX's binary magic
//! or text header, BVH's `HIERARCHY`), and only then by its extension, so a `.txt` BVH opens and a `.bvh` that is
//! not BVH is reported as the BVH parser sees it (with its line and column). A new format
//! is one file here, a variant of [`Format`] and its line in [`Format::sniff`]; anything
//! that is none of them gets one message listing what Kinema reads.

mod bvh_file;
mod fbx_motion;
mod gltf_motion;

use std::fmt;
use std::io::Read;
use std::path::Path;
use std::sync::atomic::AtomicU64;

use kinema_bvh::{Bvh, LoadError};

use crate::analysis::UpAxis;
use crate::gltf::GltfError;
use crate::retarget::RiggedCharacter;
pub use fbx_motion::FbxError;

/// Most frames an import makes: keys a microsecond apart over an hour would otherwise ask
/// for billions.
const MAX_FRAMES: usize = 1_000_000;

/// Most joint-frames an import makes (about 0.5 GB of poses and channel values).
const MAX_JOINT_FRAMES: usize = 10_000_000;

/// A format Kinema reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Bvh,
    Gltf,
    Fbx,
}

impl Format {
    /// Every format Kinema reads, in the order the unknown-format message lists them.
    pub const ALL: [Format; 3] = [Format::Bvh, Format::Gltf, Format::Fbx];

    pub fn name(self) -> &'static str {
        match self {
            Format::Bvh => "BVH",
            Format::Gltf => "glTF",
            Format::Fbx => "FBX",
        }
    }

    /// The extensions files of the format carry, lower case, without the dot.
    pub fn extensions(self) -> &'static [&'static str] {
        match self {
            Format::Bvh => &["bvh"],
            Format::Gltf => &["glb", "gltf"],
            Format::Fbx => &["fbx"],
        }
    }

    /// The format a path's extension (any case) names.
    pub fn of_extension(path: &Path) -> Option<Format> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        Format::ALL
            .into_iter()
            .find(|format| format.extensions().contains(&extension.as_str()))
    }

    /// The format a file's first bytes show: glTF's binary magic, or JSON (a glTF's text
    /// form); FBX's binary magic, or its text form's opening comment or header; `HIERARCHY`
    /// after any byte-order mark and whitespace, BVH. `None`: the bytes say nothing (the
    /// extension decides).
    pub fn sniff(head: &[u8]) -> Option<Format> {
        if head.starts_with(b"glTF") {
            return Some(Format::Gltf);
        }
        let text = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(head);
        let start = text.iter().position(|byte| !byte.is_ascii_whitespace())?;
        let text = &text[start..];
        if text.starts_with(b"{") {
            return Some(Format::Gltf);
        }
        if fbx_motion::sniffs(text) {
            return Some(Format::Fbx);
        }
        let keyword = b"HIERARCHY";
        (text.len() >= keyword.len() && text[..keyword.len()].eq_ignore_ascii_case(keyword))
            .then_some(Format::Bvh)
    }

    /// `BVH (.bvh), glTF (.glb, .gltf), FBX (.fbx)`: what Kinema reads, for messages.
    pub fn all_readable() -> String {
        let each = Format::ALL.into_iter().map(|format| {
            let extensions: Vec<String> = (format.extensions().iter())
                .map(|extension| format!(".{extension}"))
                .collect();
            format!("{} ({})", format.name(), extensions.join(", "))
        });
        each.collect::<Vec<_>>().join(", ")
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A file's takes as messages list them: `0 "Walk", 1 "Run"` (`none` for no take).
pub fn list_takes(takes: &[String]) -> String {
    if takes.is_empty() {
        return "none".to_owned();
    }
    let each: Vec<String> = (takes.iter().enumerate())
        .map(|(index, name)| format!("{index} {name:?}"))
        .collect();
    each.join(", ")
}

/// The units and axes a file says its motion is in. `None`: the file does not say (a BVH
/// never does; `analysis` guesses).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SourceSpace {
    pub metres_per_unit: Option<f32>,
    pub up: Option<UpAxis>,
}

/// What a file holds, whatever its format.
pub struct Imported {
    pub bvh: Bvh,
    pub format: Format,
    pub source: SourceSpace,
    /// The file's own rigged mesh (a glTF's skinned character), to retarget onto or show.
    pub character: Option<RiggedCharacter>,
    /// The names of the file's takes (an FBX file's animation stacks), in file order; none
    /// for a format that has one motion.
    pub takes: Vec<String>,
    /// Which of `takes` `bvh` holds (`None`: the file has none).
    pub take: Option<usize>,
    /// What the reader has to say about the file that is not an error (no animation, say).
    pub notes: Vec<String>,
}

impl Imported {
    /// A file of one motion, nothing more to say.
    fn motion(bvh: Bvh, format: Format, source: SourceSpace) -> Imported {
        Imported {
            bvh,
            format,
            source,
            character: None,
            takes: Vec::new(),
            take: None,
            notes: Vec::new(),
        }
    }
}

impl fmt::Debug for Imported {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Imported")
            .field("format", &self.format)
            .field("joints", &self.bvh.skeleton().joints().len())
            .field("frames", &self.bvh.motion().frame_count())
            .field("source", &self.source)
            .field("character", &self.character.is_some())
            .field("takes", &self.takes)
            .field("take", &self.take)
            .finish()
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// A BVH that does not parse (with its line and column) or cannot be read.
    #[error(transparent)]
    Bvh(#[from] LoadError),
    #[error(transparent)]
    Gltf(#[from] GltfError),
    #[error(transparent)]
    Fbx(#[from] FbxError),
    #[error("cannot read: {0}")]
    Io(#[from] std::io::Error),
    #[error(
        "not a motion file Kinema reads: it reads {}; this one starts with {found}",
        Format::all_readable()
    )]
    UnknownFormat { found: String },
}

/// How a file is read: on the calling thread only (a library's workers already keep every
/// core busy), with its bytes counted as they are read, for a progress bar, and which of
/// its takes (by name, else by index; `None`: the first).
#[derive(Clone, Copy, Debug, Default)]
pub struct Reading<'a> {
    pub on_this_thread: bool,
    pub progress: Option<&'a AtomicU64>,
    pub take: Option<&'a str>,
}

/// The bytes the format is told from.
const SNIFFED_BYTES: usize = 64;

/// The motion in the file at `path`, in whichever format it is.
pub fn open(path: &Path) -> Result<Imported, ImportError> {
    open_reading(path, Reading::default())
}

/// [`open`], read as `reading` says. The file is opened once: its first bytes tell the
/// format, and a BVH is read on from them.
pub fn open_reading(path: &Path, reading: Reading) -> Result<Imported, ImportError> {
    let mut file = std::fs::File::open(path).map_err(LoadError::Io)?;
    let mut head = Vec::with_capacity(SNIFFED_BYTES);
    (&mut file)
        .take(SNIFFED_BYTES as u64)
        .read_to_end(&mut head)
        .map_err(LoadError::Io)?;
    match Format::sniff(&head).or_else(|| Format::of_extension(path)) {
        Some(Format::Bvh) => bvh_file::read(head, file, reading),
        Some(Format::Gltf) => gltf_motion::open(path),
        Some(Format::Fbx) => fbx_motion::read(&head, file, &reading),
        None => Err(ImportError::UnknownFormat {
            found: shown_start(&head),
        }),
    }
}

/// The motion in `bytes`, told by content alone: glTF or FBX where its bytes say so, else
/// BVH text (which reports its own errors).
pub fn from_bytes(bytes: &[u8]) -> Result<Imported, ImportError> {
    from_bytes_reading(bytes, Reading::default())
}

/// [`from_bytes`], the take `reading` names.
pub fn from_bytes_reading(bytes: &[u8], reading: Reading) -> Result<Imported, ImportError> {
    match Format::sniff(&bytes[..bytes.len().min(SNIFFED_BYTES)]) {
        Some(Format::Gltf) => gltf_motion::from_bytes(bytes),
        Some(Format::Fbx) => fbx_motion::from_bytes(bytes, &reading),
        Some(Format::Bvh) | None => bvh_file::from_bytes(bytes),
    }
}

/// A file's first bytes as a message shows them: text quoted, anything else in hex.
fn shown_start(head: &[u8]) -> String {
    let start = &head[..head.len().min(16)];
    if start.is_empty() {
        return "nothing (it is empty)".to_owned();
    }
    match std::str::from_utf8(start) {
        Ok(text) if text.chars().all(|c| !c.is_control() || c.is_whitespace()) => {
            format!("{:?}", text.trim_end())
        }
        _ => {
            let hex: Vec<String> = start.iter().map(|byte| format!("{byte:02x}")).collect();
            format!("the bytes {}", hex.join(" "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_bytes_tell_the_format() {
        assert_eq!(Format::sniff(b"HIERARCHY\nROOT"), Some(Format::Bvh));
        assert_eq!(
            Format::sniff(b"\xEF\xBB\xBF\r\n  hierarchy"),
            Some(Format::Bvh)
        );
        assert_eq!(Format::sniff(b"glTF\x02\0\0\0"), Some(Format::Gltf));
        assert_eq!(Format::sniff(b" \n{\"asset\""), Some(Format::Gltf));
        assert_eq!(
            Format::sniff(b"Kaydara FBX Binary  \0\x1a\0"),
            Some(Format::Fbx)
        );
        assert_eq!(
            Format::sniff(b"; FBX 7.7.0 project file\n"),
            Some(Format::Fbx)
        );
        assert_eq!(Format::sniff(b"HIERARCH"), None);
        assert_eq!(Format::sniff(b"\x89PNG\r\n"), None);
        assert_eq!(Format::sniff(b""), None);
    }

    #[test]
    fn extensions_in_any_case() {
        assert_eq!(
            Format::of_extension(Path::new("a/walk.BVH")),
            Some(Format::Bvh)
        );
        assert_eq!(
            Format::of_extension(Path::new("hero.Glb")),
            Some(Format::Gltf)
        );
        assert_eq!(
            Format::of_extension(Path::new("take.FBX")),
            Some(Format::Fbx)
        );
        assert_eq!(Format::of_extension(Path::new("take.ma")), None);
        assert_eq!(Format::of_extension(Path::new("noextension")), None);
        assert_eq!(
            Format::all_readable(),
            "BVH (.bvh), glTF (.glb, .gltf), FBX (.fbx)"
        );
    }

    #[test]
    fn a_file_of_no_known_format_gets_the_one_message() {
        let dir = std::env::temp_dir().join(format!("kinema-import-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let png = dir.join("picture.png");
        std::fs::write(&png, b"\x89PNG\r\n\x1a\n\0\0").unwrap();
        let message = open(&png).unwrap_err().to_string();
        assert_eq!(
            message,
            "not a motion file Kinema reads: it reads BVH (.bvh), glTF (.glb, .gltf), FBX (.fbx); this one starts with the bytes 89 50 4e 47 0d 0a 1a 0a 00 00"
        );
        let text = dir.join("notes.txt");
        std::fs::write(&text, "take 3, good\n").unwrap();
        assert!(
            open(&text)
                .unwrap_err()
                .to_string()
                .ends_with("starts with \"take 3, good\"")
        );
        // A BVH by content opens whatever its name; a .bvh that is not one reports as BVH.
        let named_oddly = dir.join("walk.txt");
        std::fs::write(&named_oddly, "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 0\nFrame Time: 0.1\n").unwrap();
        assert_eq!(open(&named_oddly).unwrap().format, Format::Bvh);
        let not_bvh = dir.join("broken.bvh");
        std::fs::write(&not_bvh, b"\x89PNG").unwrap();
        assert!(matches!(
            open(&not_bvh),
            Err(ImportError::Bvh(LoadError::Parse(_)))
        ));
        std::fs::remove_dir_all(&dir).ok();
    }
}
