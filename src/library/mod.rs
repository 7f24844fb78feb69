//! A motion library: every BVH file under some folders, found (`scan`), loaded in parallel
//! (`load`) and laid out as a grid of tiles (`grid`), for the viewer's library view.

pub mod grid;
pub mod load;

// Finding the files needs no GPU: the core's, shared with Python's `load_dir`.
pub use kinema_core::scan;

pub use load::{LibraryLoader, Loaded};
pub use scan::{Found, ScanError, find_motion_files, is_motion_file};
