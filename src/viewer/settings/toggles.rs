//! What the view shows besides the motion: every toggle, declared, defaulted and saved once
//! (`Settings` holds one, flattened into its JSON; what is per session is not saved). The
//! choices among several are saved by name (`by_name`), so a value this version does not
//! know (from a newer one) reads as the default instead of breaking the whole file.

use serde::{Deserialize, Serialize};

use super::overlay_settings::Overlays;
use crate::pose::TranslationMode;
use crate::stage::{BoneStyle, Theme, UpChoice};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewToggles {
    pub bones: bool,
    pub joints: bool,
    pub names: bool,
    pub grid: bool,
    /// The Follow root toggle once the user set it, remembered; `None`: automatic, on when
    /// the motion travels further than the figure is tall (`Stage::travels`). (A file from
    /// before it has a plain `follow_root`, passed over: automatic.)
    #[serde(rename = "follow_root_override")]
    pub follow_override: Option<bool>,
    #[serde(with = "by_name")]
    pub translation: TranslationMode,
    pub stats: bool,
    /// The figure's look (the Look menu): shadows, what bones are drawn as, the theme.
    pub shadows: bool,
    #[serde(with = "by_name")]
    pub bone_style: BoneStyle,
    #[serde(with = "by_name")]
    pub theme: Theme,
    /// Onion skin and trails (the Overlays menu).
    pub overlays: Overlays,
    /// Files of different units at one size: each in metres where its units are guessed.
    /// Per session.
    #[serde(skip)]
    pub match_sizes: bool,
    /// Pose the figures and build their instances in the GPU's compute pass (`--fk gpu`,
    /// View ▸ FK on the GPU) unless the GPU cannot (`Viewer::posing`).
    pub fk_on_gpu: bool,
    /// Which file axis is up for files opened (`--up`); the side panel sets it per file.
    /// Per session.
    #[serde(skip)]
    pub up: UpChoice,
}

impl Default for ViewToggles {
    fn default() -> ViewToggles {
        ViewToggles {
            bones: true,
            joints: true,
            names: false,
            grid: true,
            follow_override: None,
            translation: TranslationMode::Auto,
            stats: false,
            shadows: true,
            bone_style: BoneStyle::Octahedron,
            theme: Theme::Dark,
            overlays: Overlays::default(),
            match_sizes: false,
            fk_on_gpu: false,
            up: UpChoice::Auto,
        }
    }
}

/// The look as files before `bone_style` and `theme` saved it: three switches (body over
/// capsules). Read, never written; `apply` carries it over when the new names are absent.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(default)]
pub struct LookBefore {
    capsules: Option<bool>,
    body: Option<bool>,
    light_theme: Option<bool>,
}

impl LookBefore {
    /// `toggles` with the old switches' look where the file had them (and so no new names:
    /// a file has one or the other).
    pub fn apply(self, toggles: &mut ViewToggles) {
        if self.body == Some(true) {
            toggles.bone_style = BoneStyle::Body;
        } else if self.capsules == Some(true) {
            toggles.bone_style = BoneStyle::Capsule;
        }
        if self.light_theme == Some(true) {
            toggles.theme = Theme::Light;
        }
    }
}

/// A choice saved as its name.
pub trait Named: Copy + Default + PartialEq + 'static {
    const ALL: &'static [Self];
    fn name(self) -> &'static str;
}

impl Named for TranslationMode {
    const ALL: &'static [Self] = &TranslationMode::ALL;
    fn name(self) -> &'static str {
        TranslationMode::name(self)
    }
}

impl Named for BoneStyle {
    const ALL: &'static [Self] = &[BoneStyle::Octahedron, BoneStyle::Capsule, BoneStyle::Body];
    fn name(self) -> &'static str {
        match self {
            BoneStyle::Octahedron => "octahedron",
            BoneStyle::Capsule => "capsule",
            BoneStyle::Body => "body",
        }
    }
}

impl Named for Theme {
    const ALL: &'static [Self] = &[Theme::Dark, Theme::Light];
    fn name(self) -> &'static str {
        match self {
            Theme::Dark => "dark",
            Theme::Light => "light",
        }
    }
}

/// `#[serde(with = "by_name")]` for a `Named` choice; a name this version does not know
/// reads as the default.
pub mod by_name {
    use serde::{Deserialize, Deserializer, Serializer};

    use super::Named;

    pub fn serialize<T: Named, S: Serializer>(choice: &T, out: S) -> Result<S::Ok, S::Error> {
        out.serialize_str(choice.name())
    }

    pub fn deserialize<'de, T: Named, D: Deserializer<'de>>(input: D) -> Result<T, D::Error> {
        let name = String::deserialize(input)?;
        Ok(T::ALL
            .iter()
            .copied()
            .find(|choice| choice.name() == name)
            .unwrap_or_default())
    }
}
