//! What the viewer remembers between launches: window size, view toggles, the look, speed,
//! loop and the recent files, as pretty JSON in the XDG config directory.
//!
//! How it works: `Settings` is plain data with `#[serde(default)]`, so a file written by an
//! older or newer Kinema (fields missing or extra) still loads. Values that could upset the
//! viewer (a speed out of range, a zero window size) are corrected after reading rather than
//! rejected. A file that cannot be parsed at all is moved aside to `settings.json.broken`
//! and the viewer starts with defaults and a notice: settings are a convenience, and losing
//! them must never stop the viewer from starting, nor silently destroy what the user had.
//! Saving writes a temporary file beside the target and renames it over, so a crash mid-write
//! leaves either the old file or the new one, never a truncated one.

use std::ffi::OsString;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub mod overlay_settings;
pub mod toggles;

use crate::playback::{MAX_SPEED, MIN_SPEED};
pub use toggles::ViewToggles;

/// How many recent files the Recent menu keeps.
pub const MAX_RECENT: usize = 10;

/// The file name inside the config directory.
use crate::config::SETTINGS_FILE_NAME as FILE_NAME;

/// Everything the viewer persists. Fields are public plain data; the viewer copies them in
/// at start and out before saving.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(default)]
pub struct Settings {
    /// The window's inner size in logical pixels, so it survives a change of display scale;
    /// `None` lets the window system choose.
    pub window_size: Option<[u32; 2]>,
    /// What the view shows (View, Look and Overlays menus, FK on the GPU, the translation
    /// mode), under its own names at the top level of the file.
    #[serde(flatten)]
    pub view: ViewToggles,
    /// Playback speed; clamped to `MIN_SPEED..=MAX_SPEED` when read.
    pub speed: f64,
    pub looping: bool,
    /// The curves panel (G), and which of its plots are shown.
    pub curves: bool,
    pub curve_world: bool,
    pub curve_speed: bool,
    /// Most recent first, absolute, at most [`MAX_RECENT`].
    pub recent: Vec<PathBuf>,
    /// Sound muted (M).
    pub muted: bool,
    /// The sound offset set for a motion file, in milliseconds, most recent first, at most
    /// `sound::MAX_OFFSETS`.
    pub sound_offsets: Vec<(PathBuf, f64)>,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            window_size: None,
            view: ViewToggles::default(),
            speed: 1.0,
            looping: true,
            curves: true,
            curve_world: true,
            curve_speed: false,
            recent: Vec::new(),
            muted: false,
            sound_offsets: Vec::new(),
        }
    }
}

/// What [`load`] found: the settings to use, and a message for the user when the file was
/// there but unusable.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    pub settings: Settings,
    pub notice: Option<String>,
}

impl Settings {
    /// Puts `path` at the front of the recent list. The path is made absolute first, so the
    /// entry still opens when the viewer is next started from another directory, and so the
    /// same file opened by two spellings is one entry.
    pub fn add_recent(&mut self, path: &Path) {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        self.recent.retain(|entry| *entry != path);
        self.recent.insert(0, path);
        self.recent.truncate(MAX_RECENT);
    }

    /// The recent files that still exist, for the Recent menu. Missing ones stay in the list
    /// (a disconnected drive may come back) but are not offered.
    pub fn recent_existing(&self) -> impl Iterator<Item = &Path> {
        self.recent
            .iter()
            .map(PathBuf::as_path)
            .filter(|path| path.is_file())
    }

    /// Writes the settings as pretty JSON, creating the directory if needed. The data goes to
    /// a temporary file beside `path` that is then renamed over it: a rename within one
    /// directory is atomic, so a crash never leaves a half-written settings file.
    pub fn save(&self, path: &Path) -> io::Result<()> {
        let dir = path.parent().filter(|dir| !dir.as_os_str().is_empty());
        if let Some(dir) = dir {
            fs::create_dir_all(dir)?;
        }
        // serde_json writes NaN as `null`, which would not read back as an f64 and would make
        // the next start discard the whole file; store only values that read back.
        let json =
            serde_json::to_string_pretty(&self.clone().sanitized()).map_err(io::Error::other)?;

        let mut tmp_name = path
            .file_name()
            .map(OsString::from)
            .unwrap_or_else(|| FILE_NAME.into());
        tmp_name.push(format!(".tmp{}", std::process::id()));
        let tmp = path.with_file_name(tmp_name);
        let written = (|| {
            let mut file = fs::File::create(&tmp)?;
            file.write_all(json.as_bytes())?;
            file.write_all(b"\n")?;
            file.sync_all()?;
            fs::rename(&tmp, path)
        })();
        if written.is_err() {
            // Best effort: the temporary file is of no use to anyone.
            let _ = fs::remove_file(&tmp);
        }
        written
    }

    /// Corrects values that parsed but that the viewer cannot use.
    fn sanitized(mut self) -> Settings {
        self.speed = if self.speed.is_finite() {
            self.speed.clamp(MIN_SPEED, MAX_SPEED)
        } else {
            Settings::default().speed
        };
        if self.window_size.is_some_and(|[w, h]| w == 0 || h == 0) {
            self.window_size = None;
        }
        self.recent.truncate(MAX_RECENT);
        self.sound_offsets
            .retain(|(_, ms)| ms.abs() <= crate::sound::MAX_OFFSET_MS);
        self.sound_offsets
            .truncate(crate::viewer::playback::sound::MAX_OFFSETS);
        self.view.overlays = self.view.overlays.sanitized();
        self
    }
}

/// Reads the settings at `path`. Never fails: a missing file gives defaults quietly; an
/// unreadable or unparsable one gives defaults and a notice, and an unparsable one is renamed
/// to `<name>.broken` first, so the next save does not overwrite what the user had.
pub fn load(path: &Path) -> Loaded {
    let bytes = match fs::read(path) {
        Ok(bytes) => bytes,
        Err(error) if error.kind() == io::ErrorKind::NotFound => {
            return Loaded {
                settings: Settings::default(),
                notice: None,
            };
        }
        // Not a problem with the contents (permissions, a directory): leave the file alone,
        // it may be fine once the user fixes the cause.
        Err(error) => {
            return Loaded {
                settings: Settings::default(),
                notice: Some(format!(
                    "Settings in {} could not be read ({error}); using defaults.",
                    path.display()
                )),
            };
        }
    };
    // `from_slice` checks UTF-8 itself, so a binary file is just another broken one.
    match serde_json::from_slice::<Settings>(&bytes) {
        Ok(mut settings) => {
            if let Ok(before) = serde_json::from_slice::<toggles::LookBefore>(&bytes) {
                before.apply(&mut settings.view);
            }
            Loaded {
                settings: settings.sanitized(),
                notice: None,
            }
        }
        Err(error) => broken(path, &error.to_string()),
    }
}

/// Moves an unparsable settings file aside and says so.
fn broken(path: &Path, reason: &str) -> Loaded {
    let mut kept_name = path
        .file_name()
        .map(OsString::from)
        .unwrap_or_else(|| FILE_NAME.into());
    kept_name.push(".broken");
    let kept = path.with_file_name(&kept_name);
    let fate = match fs::rename(path, &kept) {
        Ok(()) => format!("The old file was kept as {}.", kept_name.to_string_lossy()),
        Err(error) => format!("It could not be moved aside ({error}) and will be overwritten."),
    };
    Loaded {
        settings: Settings::default(),
        notice: Some(format!(
            "Settings in {} could not be read ({reason}); using defaults. {fate}",
            path.display()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::TranslationMode;
    use crate::stage::{BoneStyle, Theme};
    use crate::viewer::settings::overlay_settings::Overlays;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A fresh directory under the system temp dir, removed on drop.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new() -> TempDir {
            static COUNTER: AtomicUsize = AtomicUsize::new(0);
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let dir = std::env::temp_dir()
                .join(format!("kinema-settings-test-{}-{n}", std::process::id()));
            let _ = fs::remove_dir_all(&dir);
            fs::create_dir_all(&dir).unwrap();
            TempDir(dir)
        }

        fn file(&self) -> PathBuf {
            self.0.join("kinema").join(FILE_NAME)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn defaults_match_the_viewer() {
        let s = Settings::default();
        assert_eq!(s.window_size, None);
        let v = s.view;
        assert!(v.bones && v.joints && v.grid && s.looping);
        assert!(!v.names && v.follow_override.is_none() && !v.stats);
        assert!(v.shadows && !v.fk_on_gpu);
        assert_eq!(
            (v.bone_style, v.theme),
            (BoneStyle::Octahedron, Theme::Dark)
        );
        assert_eq!(v.translation, TranslationMode::Auto);
        assert_eq!(s.speed, 1.0);
        assert!(s.curves && s.curve_world && !s.curve_speed);
        assert!(s.recent.is_empty());
    }

    #[test]
    fn every_field_round_trips() {
        let dir = TempDir::new();
        let path = dir.file(); // parent does not exist yet: save creates it
        let settings = Settings {
            window_size: Some([1280, 720]),
            view: ViewToggles {
                bones: false,
                joints: false,
                names: true,
                grid: false,
                follow_override: Some(true),
                stats: true,
                shadows: false,
                bone_style: BoneStyle::Capsule,
                theme: Theme::Light,
                fk_on_gpu: true,
                overlays: Overlays {
                    onion: true,
                    onion_before: 2,
                    onion_in_frames: true,
                    trails: true,
                    trail_seconds: 2.5,
                    trail_ends: true,
                    ..Overlays::default()
                },
                translation: TranslationMode::Add,
                ..ViewToggles::default()
            },
            speed: 2.5,
            looping: false,
            curves: false,
            curve_world: false,
            curve_speed: true,
            recent: vec![PathBuf::from("/a/b.bvh"), PathBuf::from("/c d/é.bvh")],
            muted: true,
            sound_offsets: vec![(PathBuf::from("/a/b.bvh"), -120.0)],
        };
        settings.save(&path).unwrap();
        let loaded = load(&path);
        assert_eq!(loaded.notice, None);
        assert_eq!(loaded.settings, settings);
        // Pretty JSON, and no temporary file left behind.
        assert!(
            fs::read_to_string(&path)
                .unwrap()
                .contains("\n  \"bones\": false")
        );
        let names: Vec<_> = fs::read_dir(path.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, [OsString::from(FILE_NAME)]);
    }

    #[test]
    fn save_replaces_an_existing_file() {
        let dir = TempDir::new();
        let path = dir.file();
        Settings {
            speed: 3.0,
            ..Settings::default()
        }
        .save(&path)
        .unwrap();
        Settings {
            speed: 0.5,
            ..Settings::default()
        }
        .save(&path)
        .unwrap();
        assert_eq!(load(&path).settings.speed, 0.5);
    }

    #[test]
    fn missing_file_gives_defaults_quietly() {
        let dir = TempDir::new();
        let loaded = load(&dir.file());
        assert_eq!(
            loaded,
            Loaded {
                settings: Settings::default(),
                notice: None
            }
        );
    }

    #[test]
    fn garbage_is_kept_aside_with_a_notice() {
        let dir = TempDir::new();
        let path = dir.0.join(FILE_NAME);
        fs::write(&path, "{ not json").unwrap();
        let loaded = load(&path);
        assert_eq!(loaded.settings, Settings::default());
        let notice = loaded.notice.unwrap();
        assert!(
            notice.starts_with(&format!(
                "Settings in {} could not be read (",
                path.display()
            )),
            "{notice}"
        );
        assert!(notice.contains("line 1 column"), "{notice}");
        assert!(
            notice.ends_with("using defaults. The old file was kept as settings.json.broken."),
            "{notice}"
        );
        assert!(!path.exists());
        assert_eq!(
            fs::read_to_string(dir.0.join("settings.json.broken")).unwrap(),
            "{ not json"
        );
        // The next start is quiet again, and saving works.
        assert_eq!(load(&path).notice, None);
        Settings::default().save(&path).unwrap();
        assert_eq!(load(&path).notice, None);
    }

    #[test]
    fn wrong_shape_and_non_utf8_count_as_broken() {
        for contents in [
            &b"[1, 2, 3]"[..],
            b"{\"bones\": \"yes\"}",
            b"",
            b"\xff\xfe{}",
        ] {
            let dir = TempDir::new();
            let path = dir.0.join(FILE_NAME);
            fs::write(&path, contents).unwrap();
            let loaded = load(&path);
            assert_eq!(loaded.settings, Settings::default());
            assert!(loaded.notice.is_some());
            assert_eq!(
                fs::read(dir.0.join("settings.json.broken")).unwrap(),
                contents
            );
        }
    }

    #[test]
    fn unreadable_file_is_left_alone() {
        let dir = TempDir::new();
        let path = dir.0.join(FILE_NAME);
        fs::create_dir(&path).unwrap(); // exists, but cannot be read as a file
        let loaded = load(&path);
        assert_eq!(loaded.settings, Settings::default());
        assert!(loaded.notice.unwrap().ends_with("; using defaults."));
        assert!(path.is_dir());
        assert!(!dir.0.join("settings.json.broken").exists());
    }

    #[test]
    fn unknown_and_missing_fields_load() {
        let dir = TempDir::new();
        let path = dir.0.join(FILE_NAME);
        fs::write(
            &path,
            r#"{ "names": true, "from_the_future": [1, 2], "speed": 2.0 }"#,
        )
        .unwrap();
        let loaded = load(&path);
        assert_eq!(loaded.notice, None);
        assert_eq!(
            loaded.settings,
            Settings {
                view: ViewToggles {
                    names: true,
                    ..ViewToggles::default()
                },
                speed: 2.0,
                ..Settings::default()
            }
        );
    }

    #[test]
    fn recent_dedupes_orders_and_truncates() {
        let mut s = Settings::default();
        for i in 0..12 {
            s.add_recent(Path::new(&format!("/m/{i}.bvh")));
        }
        s.add_recent(Path::new("/m/5.bvh"));
        assert_eq!(s.recent.len(), MAX_RECENT);
        assert_eq!(s.recent[0], Path::new("/m/5.bvh"));
        assert_eq!(s.recent[1], Path::new("/m/11.bvh"));
        assert_eq!(
            s.recent
                .iter()
                .filter(|p| *p == Path::new("/m/5.bvh"))
                .count(),
            1
        );
        // 0 and 1 fell off the end; 5 moved instead of being repeated, so 2 is still there.
        assert_eq!(s.recent.last().unwrap(), Path::new("/m/2.bvh"));
    }

    #[test]
    fn recent_paths_are_made_absolute() {
        let mut s = Settings::default();
        s.add_recent(Path::new("walk.bvh"));
        s.add_recent(&std::env::current_dir().unwrap().join("walk.bvh"));
        assert_eq!(
            s.recent,
            [std::env::current_dir().unwrap().join("walk.bvh")]
        );
    }

    #[test]
    fn recent_existing_skips_missing_files() {
        let dir = TempDir::new();
        let there = dir.0.join("there.bvh");
        fs::write(&there, "HIERARCHY").unwrap();
        let mut s = Settings::default();
        s.add_recent(&dir.0.join("gone.bvh"));
        s.add_recent(&there);
        s.add_recent(&dir.0); // a directory is not a file to open
        assert_eq!(s.recent_existing().collect::<Vec<_>>(), [there.as_path()]);
        assert_eq!(s.recent.len(), 3);
    }

    #[test]
    fn translation_round_trips_and_unknown_is_auto() {
        for mode in TranslationMode::ALL {
            let mut s = Settings::default();
            s.view.translation = mode;
            let json = serde_json::to_string(&s).unwrap();
            assert!(
                json.contains(&format!("\"translation\":\"{}\"", mode.name())),
                "{json}"
            );
            let read: Settings = serde_json::from_str(&json).unwrap();
            assert_eq!(read.view.translation, mode);
        }
        let read: Settings = serde_json::from_str(r#"{"translation": "sideways"}"#).unwrap();
        assert_eq!(read.view.translation, TranslationMode::Auto);
    }

    #[test]
    fn out_of_range_values_are_corrected_when_read() {
        let dir = TempDir::new();
        let path = dir.0.join(FILE_NAME);
        for (speed, expected) in [
            ("100.0", MAX_SPEED),
            ("0", MIN_SPEED),
            ("-3", MIN_SPEED),
            ("1.5", 1.5),
        ] {
            fs::write(
                &path,
                format!(r#"{{ "speed": {speed}, "window_size": [0, 600] }}"#),
            )
            .unwrap();
            let loaded = load(&path);
            assert_eq!(loaded.notice, None);
            assert_eq!(loaded.settings.speed, expected);
            assert_eq!(loaded.settings.window_size, None);
        }
    }

    #[test]
    fn nan_speed_saves_as_something_that_reads_back() {
        let dir = TempDir::new();
        let path = dir.file();
        Settings {
            speed: f64::NAN,
            ..Settings::default()
        }
        .save(&path)
        .unwrap();
        let loaded = load(&path);
        assert_eq!(loaded.notice, None);
        assert_eq!(loaded.settings.speed, 1.0);
    }

    #[test]
    fn follow_root_from_before_the_automatic_follow_is_automatic() {
        // Files written before the override existed carry a plain `follow_root`, false
        // for everyone who never touched it: that must not switch the automatic follow off.
        let dir = TempDir::new();
        let path = dir.file();
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(&path, r#"{"grid": false, "follow_root": false}"#).unwrap();
        let loaded = load(&path);
        assert_eq!(loaded.notice, None);
        assert!(!loaded.settings.view.grid);
        assert_eq!(loaded.settings.view.follow_override, None);
    }

    #[test]
    fn the_look_of_files_before_bone_style_and_theme_carries_over() {
        let dir = TempDir::new();
        let path = dir.file();
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        for (json, look) in [
            (r#"{"capsules": true}"#, (BoneStyle::Capsule, Theme::Dark)),
            (
                r#"{"capsules": true, "body": true, "light_theme": true}"#,
                (BoneStyle::Body, Theme::Light),
            ),
            (
                r#"{"capsules": false}"#,
                (BoneStyle::Octahedron, Theme::Dark),
            ),
            (
                r#"{"bone_style": "capsule", "theme": "light"}"#,
                (BoneStyle::Capsule, Theme::Light),
            ),
            (
                r#"{"bone_style": "voxels", "theme": "sepia"}"#,
                (BoneStyle::Octahedron, Theme::Dark),
            ),
        ] {
            fs::write(&path, json).unwrap();
            let loaded = load(&path);
            assert_eq!(loaded.notice, None, "{json}");
            let view = loaded.settings.view;
            assert_eq!((view.bone_style, view.theme), look, "{json}");
        }
        let saved = serde_json::to_string(&Settings::default()).unwrap();
        assert!(saved.contains(r#""bone_style":"octahedron""#), "{saved}");
        assert!(!saved.contains("capsules"), "{saved}");
    }
}
