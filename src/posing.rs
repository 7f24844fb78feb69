//! Where a frame's figures are posed: the one decision, made by `decide` for the window
//! (`Viewer::posing`), headless frames (`Headless::posing`: `kinema render`, exports, the
//! contact sheet) and, through those, every command. One policy everywhere: FK on the GPU
//! when it was asked for, unless the GPU cannot run it or it failed; then the CPU poses and
//! the reason is shown (the window's toolbar, a warning on the command line).
//!
//! Both ways draw the same frame: GPU FK draws the selection, compare's per-joint colours,
//! capsules and bodies, and the CPU builds the ghosts and trails around either
//! (`Stage::build_overlays`), so nothing shown is a reason to choose.

use std::fmt;

/// The decision and, when the CPU poses although the GPU was asked for, why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Posing {
    Cpu,
    Gpu,
    /// FK on the GPU was asked for; the CPU poses because of this (the adapter runs no
    /// compute shaders, or GPU FK failed to start or while it ran).
    CpuInstead(String),
}

impl Posing {
    pub fn on_gpu(&self) -> bool {
        *self == Posing::Gpu
    }

    /// Why the CPU poses although the GPU was asked for.
    pub fn fallback(&self) -> Option<&str> {
        match self {
            Posing::CpuInstead(reason) => Some(reason),
            _ => None,
        }
    }
}

impl fmt::Display for Posing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Posing::Cpu => f.write_str("FK on the CPU"),
            Posing::Gpu => f.write_str("FK on the GPU"),
            Posing::CpuInstead(reason) => {
                write!(f, "FK on the GPU {reason}; the CPU poses instead")
            }
        }
    }
}

/// Where to pose: `asked_for_gpu` (`--fk gpu`, View ▸ FK on the GPU), `gpu_failure` (why GPU
/// FK cannot run here or stopped, worded to follow "FK on the GPU": "cannot run: …"), and
/// whether there is anything to pose (`has_figures`; an empty stage is the CPU's, at no cost).
pub fn decide(asked_for_gpu: bool, gpu_failure: Option<&str>, has_figures: bool) -> Posing {
    match (asked_for_gpu && has_figures, gpu_failure) {
        (false, _) => Posing::Cpu,
        (true, Some(failure)) => Posing::CpuInstead(failure.to_owned()),
        (true, None) => Posing::Gpu,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gpu_poses_when_asked_unless_it_failed() {
        assert_eq!(decide(false, None, true), Posing::Cpu);
        assert_eq!(
            decide(false, Some("cannot run: no compute"), true),
            Posing::Cpu
        );
        assert_eq!(decide(true, None, true), Posing::Gpu);
        assert_eq!(decide(true, None, false), Posing::Cpu);
        let instead = decide(true, Some("cannot run: no compute shaders"), true);
        assert_eq!(instead.fallback(), Some("cannot run: no compute shaders"));
        assert_eq!(
            instead.to_string(),
            "FK on the GPU cannot run: no compute shaders; the CPU poses instead"
        );
    }
}
