//! The window: winit's event loop (`app`), its surface, the frame it draws from a `Viewer`
//! (`window_state`) and how a launch's first frame is timed (`startup`).

pub mod app;
mod startup;
pub mod surface;
mod window_state;
