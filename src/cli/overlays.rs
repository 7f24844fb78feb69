//! `kinema render`'s overlays: the onion skin (`--onion`, `--onion-step`) and trails
//! (`--trails`, `--trail-joints`), for images and videos alike. One flattened block of
//! `RenderArgs`, turned into the stage's `OnionSkin` and `Trails`.

use std::str::FromStr;

use anyhow::bail;

use crate::pose::Rig;
use crate::stage::{MAX_GHOSTS, OnionSkin, Spacing, Trails};

/// `N` ghosts each side, or `BEFORE,AFTER`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GhostCounts {
    pub before: usize,
    pub after: usize,
}

impl FromStr for GhostCounts {
    type Err = String;
    fn from_str(text: &str) -> Result<GhostCounts, String> {
        let count = |v: &str| {
            v.trim()
                .parse::<usize>()
                .ok()
                .filter(|&n| n <= MAX_GHOSTS)
                .ok_or_else(|| format!("`{}`: expected 0 to {MAX_GHOSTS} ghosts", v.trim()))
        };
        let (before, after) = match text.split_once(',') {
            Some((before, after)) => (count(before)?, count(after)?),
            None => {
                let n = count(text)?;
                (n, n)
            }
        };
        if before + after == 0 {
            return Err("no ghosts on either side".into());
        }
        Ok(GhostCounts { before, after })
    }
}

#[derive(clap::Args, Clone, Debug)]
pub struct OverlayArgs {
    /// Onion skin: N translucent ghosts before the moment shown (cool) and N after (warm),
    /// fading with distance in time; BEFORE,AFTER for different counts (`3,0`: the past only).
    #[arg(long, value_name = "N|BEFORE,AFTER", conflicts_with_all = ["strobe", "bench"])]
    pub onion: Option<GhostCounts>,
    /// The time between ghosts: a number of frames (`4`) or of seconds (`0.25s`).
    #[arg(
        long,
        value_name = "FRAMES|SECONDSs",
        default_value = "0.1s",
        requires = "onion"
    )]
    pub onion_step: Spacing,
    /// Trails: the paths of joints over SECONDS before (cool) and after (warm) the moment
    /// shown, fading towards both ends.
    #[arg(long, value_name = "SECONDS", conflicts_with_all = ["strobe", "bench"])]
    pub trails: Option<f64>,
    /// Whose trails: joint or End Site names (as `kinema positions` prints them), and `ends`
    /// for every end effector (End Sites and joints without children).
    #[arg(
        long,
        value_name = "NAME,...|ends",
        value_delimiter = ',',
        default_value = "ends",
        requires = "trails"
    )]
    pub trail_joints: Vec<String>,
}

impl OverlayArgs {
    pub fn onion(&self) -> Option<OnionSkin> {
        self.onion.map(|counts| OnionSkin {
            before: counts.before,
            after: counts.after,
            spacing: self.onion_step,
        })
    }

    /// The trails asked for, their joints looked up in `rig` (the first character's).
    pub fn trails(&self, rig: &Rig) -> anyhow::Result<Option<Trails>> {
        let Some(seconds) = self.trails else {
            return Ok(None);
        };
        if !(seconds.is_finite() && seconds > 0.0) {
            bail!("--trails takes a positive number of seconds");
        }
        let mut trails = Trails {
            seconds,
            points: Vec::new(),
            end_effectors: false,
        };
        for name in self.trail_joints.iter().map(|name| name.trim()) {
            if name == "ends" {
                trails.end_effectors = true;
                continue;
            }
            let names = rig.point_names();
            let exact = names.iter().position(|n| n == name);
            let point = exact.or_else(|| names.iter().position(|n| n.eq_ignore_ascii_case(name)));
            let Some(point) = point else {
                let some: Vec<&str> = names.iter().take(8).map(String::as_str).collect();
                bail!(
                    "--trail-joints: no joint or End Site named `{name}` (there are {}: {}, …; \
                     `kinema positions FILE` prints them all)",
                    names.len(),
                    some.join(", ")
                );
            };
            trails.points.push((0, point));
        }
        Ok(Some(trails))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ghost_counts_are_one_for_both_sides_or_a_pair() {
        assert_eq!(
            "3".parse::<GhostCounts>(),
            Ok(GhostCounts {
                before: 3,
                after: 3
            })
        );
        assert_eq!(
            "2, 0".parse::<GhostCounts>(),
            Ok(GhostCounts {
                before: 2,
                after: 0
            })
        );
        for bad in ["0", "0,0", "-1", "x", "1,2,3", "21"] {
            assert!(bad.parse::<GhostCounts>().is_err(), "{bad}");
        }
    }
}
