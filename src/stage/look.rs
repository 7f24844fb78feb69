//! How figures look, the same in the window and in images: the theme (dark for the screen,
//! light for papers), the bone style, the key light's shadows and the background. `Look`
//! goes into `StageOptions`; the stage builds its instances with it and `draw_data` turns the
//! rest (background, floor colours, shadow map) into draw data.

use glam::{Vec3, Vec4};

use crate::render::Floor;

/// Colours of background, floor and figures.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Theme {
    /// Light figures on a dark blue-grey: the viewer's look.
    #[default]
    Dark,
    /// Dark figures on white with a light grey grid: figures for papers.
    Light,
}

/// What bones are drawn as.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BoneStyle {
    /// A tapered octahedron, widest near its start: shows which way a bone points.
    #[default]
    Octahedron,
    /// A cylinder with round ends: a smooth, even figure.
    Capsule,
    /// A smooth mannequin made from the skeleton (torso, head, hands and feet where the names
    /// say which is which), skinned to its joints on the GPU.
    Body,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Look {
    pub theme: Theme,
    pub bones: BoneStyle,
    /// Soft shadows from the key light (a shadow map) on the floor and the figures.
    pub shadows: bool,
    /// A transparent background (images with alpha) instead of the theme's.
    pub transparent: bool,
}

impl Default for Look {
    fn default() -> Look {
        Look {
            theme: Theme::Dark,
            bones: BoneStyle::Octahedron,
            shadows: true,
            transparent: false,
        }
    }
}

/// The dark theme's background, linear RGB (a dark blue-grey).
pub const BACKGROUND: Vec3 = Vec3::new(0.018, 0.02, 0.026);

impl Theme {
    /// The background, linear RGB.
    pub fn background(self) -> Vec3 {
        match self {
            Theme::Dark => BACKGROUND,
            Theme::Light => Vec3::ONE,
        }
    }

    /// Text over the image (labels), sRGB.
    pub fn text_color(self) -> [u8; 4] {
        match self {
            Theme::Dark => [215, 218, 224, 255],
            Theme::Light => [60, 62, 68, 255],
        }
    }
}

impl Look {
    /// The clear colour: linear RGB and opacity.
    pub fn background(&self) -> Vec4 {
        self.theme
            .background()
            .extend(if self.transparent { 0.0 } else { 1.0 })
    }

    /// The floor's tone (linear RGB, opacity) and line colour. On a transparent background
    /// the tone goes: only the lines and the shadows are drawn, to lay over anything.
    pub fn floor_colors(&self) -> (Vec4, Vec3) {
        let (tone, line) = match self.theme {
            Theme::Dark => (Floor::DARK_TONE, Floor::DARK_LINE),
            Theme::Light => (
                Vec4::new(0.86, 0.87, 0.89, 0.5),
                Vec3::new(0.42, 0.43, 0.46),
            ),
        };
        let tone_opacity = if self.transparent { 0.0 } else { tone.w };
        (tone.truncate().extend(tone_opacity), line)
    }
}
