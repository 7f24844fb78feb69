//! Where Kinema keeps what it remembers between runs: the viewer's settings file and, beside
//! it, the joint maps saved for characters. A leaf of the app, so that the viewer, the
//! characters and the CLI ask one rule and none reaches into another's module for it.

use std::ffi::OsString;
use std::path::PathBuf;

/// The settings file's name inside the config folder.
pub const SETTINGS_FILE_NAME: &str = "settings.json";

/// Where the settings live: `$KINEMA_CONFIG` (a full file path) if set, else
/// `$XDG_CONFIG_HOME/kinema/settings.json`, else `$HOME/.config/kinema/settings.json`;
/// `None` when none of these is usable (then the viewer simply does not persist).
pub fn settings_path() -> Option<PathBuf> {
    path_from(
        std::env::var_os("KINEMA_CONFIG"),
        std::env::var_os("XDG_CONFIG_HOME"),
        std::env::var_os("HOME"),
    )
}

/// Where the joint maps a user fixed for characters are kept: `characters/` beside the
/// settings file; `None` when there is no config folder (then maps are not kept).
pub fn character_maps_dir() -> Option<PathBuf> {
    Some(settings_path()?.parent()?.join("characters"))
}

/// [`settings_path`]'s rule on given values, so it can be tested without touching the
/// process-wide environment. Empty values count as unset. A relative `XDG_CONFIG_HOME` is
/// ignored, as the XDG Base Directory spec requires; a relative `HOME` likewise, since the
/// settings would then depend on the directory the viewer was started from.
fn path_from(
    kinema_config: Option<OsString>,
    xdg: Option<OsString>,
    home: Option<OsString>,
) -> Option<PathBuf> {
    let set = |value: Option<OsString>| value.filter(|value| !value.is_empty()).map(PathBuf::from);
    if let Some(path) = set(kinema_config) {
        return Some(path);
    }
    if let Some(xdg) = set(xdg).filter(|xdg| xdg.is_absolute()) {
        return Some(xdg.join("kinema").join(SETTINGS_FILE_NAME));
    }
    let home = set(home).filter(|home| home.is_absolute())?;
    Some(home.join(".config").join("kinema").join(SETTINGS_FILE_NAME))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_rules() {
        let os = |s: &str| Some(OsString::from(s));
        let expected = |s: &str| Some(PathBuf::from(s));
        // KINEMA_CONFIG wins, taken as the full file path.
        assert_eq!(
            path_from(os("/tmp/k.json"), os("/xdg"), os("/home/u")),
            expected("/tmp/k.json")
        );
        // Then an absolute XDG_CONFIG_HOME.
        assert_eq!(
            path_from(None, os("/xdg"), os("/home/u")),
            expected("/xdg/kinema/settings.json")
        );
        assert_eq!(
            path_from(os(""), os("/xdg"), None),
            expected("/xdg/kinema/settings.json")
        );
        // A relative or empty XDG_CONFIG_HOME is ignored.
        assert_eq!(
            path_from(None, os("rel"), os("/home/u")),
            expected("/home/u/.config/kinema/settings.json")
        );
        assert_eq!(
            path_from(None, os(""), os("/home/u")),
            expected("/home/u/.config/kinema/settings.json")
        );
        assert_eq!(
            path_from(None, None, os("/home/u")),
            expected("/home/u/.config/kinema/settings.json")
        );
        // Nothing usable: no persistence.
        assert_eq!(path_from(None, None, None), None);
        assert_eq!(path_from(None, os("rel"), os("")), None);
        assert_eq!(path_from(None, None, os("relative-home")), None);
    }
}
