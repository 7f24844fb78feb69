//! Edits that make a new motion from a parsed one, each checked by FK before it is handed
//! back: the conversions behind `kinema convert` and `Motion.convert` in Python, and the
//! library tiles' motion played on the spot.

mod convert;
mod fix;
mod in_place;
mod miss;

pub use convert::{ConvertError, ConvertOptions, Converted, Lengths, convert};
pub use fix::{Change, FixError, FixOptions, Fixed, fix, fix_findings, fixable};
pub use in_place::hold_roots_in_place;
pub(crate) use miss::WorstMiss;
