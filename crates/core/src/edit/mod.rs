//! Edits that make a new motion from a parsed one, each checked by FK before it is handed
//! back: the conversions behind `kinema convert` and `Motion.convert` in Python.

mod convert;

pub use convert::{ConvertError, ConvertOptions, Converted, Lengths, convert};
