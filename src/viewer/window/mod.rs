//! The window: winit's event loop (`app`), its surface, the frame it draws from a `Viewer`
//! (`window_state`), FK on its GPU (`gpu_posing`), screenshots, and how a launch's first
//! frame is timed (`startup`).

pub mod app;
pub mod gpu_posing;
pub mod screenshot;
mod startup;
pub mod surface;
mod window_state;
