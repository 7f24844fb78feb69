//! Ghosts: figures drawn translucent, in the renderer's ghost pass, for the strobe's earlier
//! moments, the onion skin and the motion a fix replaced. All build their figures through the
//! same `build_figures` as the opaque poses and fade (and tint) them here.

use std::ops::{Range, RangeInclusive};

use glam::Vec3;

use super::{Character, Figures, Moment, Stage, StageOptions, ThreadOutput, build_figures};
use crate::render::{ContactShadow, MeshInstance};

/// How a set of ghosts is drawn: how opaque, tinted how (a linear RGB colour and how far
/// towards it), and whether they keep their contact shadows.
#[derive(Clone, Copy, Debug)]
pub(super) struct GhostLook {
    pub opacity: f32,
    pub tint: Option<(Vec3, f32)>,
    pub shadows: bool,
}

impl GhostLook {
    /// An instance colour (linear RGB, unorm8) tinted and given `alpha`.
    fn color(&self, color: [u8; 4], alpha: u8) -> [u8; 4] {
        let [r, g, b, _] = color;
        let Some((tint, mix)) = self.tint else {
            return [r, g, b, alpha];
        };
        let own = Vec3::new(f32::from(r), f32::from(g), f32::from(b));
        let tinted = own.lerp(tint.clamp(Vec3::ZERO, Vec3::ONE) * 255.0, mix);
        [
            tinted.x.round() as u8,
            tinted.y.round() as u8,
            tinted.z.round() as u8,
            alpha,
        ]
    }
}

/// The motion before a fix, as a character standing where the fixed one stands, and the
/// frames the fix changed: the ghost shows there (and a few frames around).
pub struct BeforeFix {
    /// The character it shows the motion before the fix of.
    pub index: usize,
    pub character: Character,
    pub frames: Vec<RangeInclusive<usize>>,
}

/// Frames either side of a fix's where its ghost still shows, to see it come and go.
const BEFORE_FIX_MARGIN: usize = 3;

impl Stage {
    /// The motion before the last fix, over the frames it changed: half opaque, tinted red.
    pub(super) fn append_before_fix(
        &self,
        out: &mut Figures,
        seconds: f64,
        options: &StageOptions,
    ) {
        let Some(before) = &self.before_fix else {
            return;
        };
        let evaluator = &before.character.evaluator;
        let frame = (seconds / evaluator.frame_time()).round().max(0.0) as usize;
        let near = before.frames.iter().any(|frames| {
            frame + BEFORE_FIX_MARGIN >= *frames.start()
                && frame <= frames.end() + BEFORE_FIX_MARGIN
        });
        if !near {
            return;
        }
        let floor = self.floor_height();
        let scratch = &mut out.ghost_scratch;
        let moment = Moment {
            seconds,
            shift: Vec3::ZERO,
        };
        let single = StageOptions {
            copies: 1,
            selected: None,
            ..options.clone()
        };
        build_figures(
            std::slice::from_ref(&before.character),
            0..1,
            1,
            moment,
            floor,
            &single,
            scratch,
        );
        let look = GhostLook {
            opacity: 0.45,
            tint: Some((Vec3::new(1.0, 0.25, 0.2), 0.6)),
            shadows: false,
        };
        fade_into(&mut out.ghosts, scratch, look);
    }

    /// Builds `figures` at `moment` and adds them to the ghosts, drawn as `look` says.
    pub(super) fn append_ghosts(
        &self,
        out: &mut Figures,
        figures: Range<usize>,
        moment: Moment,
        options: &StageOptions,
        look: GhostLook,
    ) {
        let floor = self.floor_height();
        let scratch = &mut out.ghost_scratch;
        build_figures(
            &self.characters,
            figures,
            options.copies.max(1),
            moment,
            floor,
            options,
            scratch,
        );
        fade_into(&mut out.ghosts, scratch, look);
    }
}

/// Adds the figures `build_figures` left in `scratch` to `ghosts`, faded and tinted as
/// `look` says.
fn fade_into(ghosts: &mut ThreadOutput, scratch: &ThreadOutput, look: GhostLook) {
    let alpha = (look.opacity.clamp(0.0, 1.0) * 255.0).round() as u8;
    let faded = |instance: &MeshInstance| MeshInstance {
        color: look.color(instance.color, alpha),
        ..*instance
    };
    ghosts.bones.extend(scratch.bones.iter().map(faded));
    ghosts.joints.extend(scratch.joints.iter().map(faded));
    if look.shadows {
        ghosts
            .shadows
            .extend(scratch.shadows.iter().map(|shadow| ContactShadow {
                strength: shadow.strength * look.opacity,
                ..*shadow
            }));
    }
}
