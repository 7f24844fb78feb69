//! The egui UI, drawn from and writing to a `Viewer`: the layout (`layout::show`) with the
//! toolbar, the timeline and its sound lane, the inspector's sections (glitches, compare),
//! the curves, the library's bar, the overlays menu and the windows (Export, Save as, the
//! joint map). It knows nothing of windows or GPUs, so tests drive it through egui_kittest.

mod column_curve;
mod compare_section;
mod curves;
mod export_dialog;
mod glitches;
mod joint_map;
mod layout;
mod library_bar;
mod overlays_menu;
mod save_as;
mod timeline;
mod toolbar;
mod waveform_lane;

pub use layout::show;
