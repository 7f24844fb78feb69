//! How a shader is put together: WGSL has no includes, so each compiled shader is the
//! constants it shares with Rust (written here from the Rust constants themselves), then the
//! WGSL files it shares with its siblings, then its own file. The modules that own shaders
//! (`render::scene_shaders`, `gpu_fk::fk_shaders`) each say which constants and files theirs
//! take; no .wgsl file declares a constant Rust writes, so a rule changed in Rust changes
//! the GPU's too (tests/gpu/shader_validation.rs reads each back from the compiled text).

use std::fmt::Write;
use std::mem::size_of;

/// A constant's value, typed as WGSL will declare it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    U32(u32),
    F32(f32),
}

/// The words of a `u32` or `f32` array that hold one `T`, and where its field at `offset`
/// starts: GPU FK writes instances into such arrays (a storage buffer the renderer then reads
/// as a vertex buffer of `T`s).
pub fn words_of<T>(offset: usize) -> Value {
    const WORD: usize = size_of::<u32>();
    assert!(size_of::<T>().is_multiple_of(WORD) && offset.is_multiple_of(WORD));
    Value::U32((offset / WORD) as u32)
}

/// The WGSL declarations of `constants`, one a line.
pub fn prelude_of(constants: &[(&str, Value)]) -> String {
    let mut prelude = String::from("// Written from the Rust constants by src/wgsl.rs.\n");
    for (name, value) in constants {
        // `{:?}` writes the shortest text that reads back as the same f32 (`0.05`, `1e-8`),
        // with a point or an exponent, so WGSL parses it as a float.
        let _ = match value {
            Value::U32(value) => writeln!(prelude, "const {name}: u32 = {value}u;"),
            Value::F32(value) => writeln!(prelude, "const {name}: f32 = {value:?};"),
        };
    }
    prelude
}

/// A WGSL file as the binary carries it: its name (beside its owner's module) and its text.
/// `wgsl_file!("name.wgsl")` makes one, the name written once.
#[derive(Clone, Copy, Debug)]
pub struct WgslFile {
    pub name: &'static str,
    pub text: &'static str,
}

/// The `WgslFile` of a file beside the module that names it.
macro_rules! wgsl_file {
    ($name:literal) => {
        $crate::wgsl::WgslFile {
            name: $name,
            text: include_str!($name),
        }
    };
}
pub(crate) use wgsl_file;

/// One shader exactly as the GPU compiles it, with the parts it was made of.
#[derive(Debug)]
pub struct Shader {
    /// The shader's own file.
    pub own: WgslFile,
    /// The constants written in front of it: only those its text uses.
    pub constants: Vec<(&'static str, Value)>,
    /// The shared files between the constants and its own file, in order.
    pub shared: Vec<WgslFile>,
    /// The compiled text: `prelude_of(constants)`, the shared files, the own file.
    pub source: String,
}

impl Shader {
    pub fn new(
        own: WgslFile,
        constants: Vec<(&'static str, Value)>,
        shared: Vec<WgslFile>,
    ) -> Shader {
        let mut source = prelude_of(&constants);
        source.extend(shared.iter().map(|file| file.text));
        source.push_str(own.text);
        Shader {
            own,
            constants,
            shared,
            source,
        }
    }
}
