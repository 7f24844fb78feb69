//! The settings, taken in at start and written back before saving.

use crate::viewer::settings::{Settings, ViewToggles};

impl crate::viewer::Viewer {
    /// Takes the remembered view toggles, speed, loop and recent files.
    pub fn apply_settings(&mut self, settings: &Settings) {
        let session = self.toggles;
        self.toggles = ViewToggles {
            overlays: settings.view.overlays.sanitized(),
            match_sizes: session.match_sizes,
            up: session.up,
            ..settings.view
        };
        self.set_translation_mode(settings.view.translation);
        self.playback.clock.set_speed(settings.speed);
        self.playback.clock.looping = settings.looping;
        self.panels.curves.open = settings.curves;
        self.panels.curves.show_world = settings.curve_world;
        self.panels.curves.show_speed = settings.curve_speed;
        self.documents.recent = settings.recent_existing().map(Into::into).collect();
        self.playback.sound.muted = settings.muted;
        self.playback
            .sound
            .offsets
            .clone_from(&settings.sound_offsets);
    }

    /// Writes what `apply_settings` reads back into `settings` (the recent list is kept
    /// there as files are opened).
    pub fn store_settings(&self, settings: &mut Settings) {
        settings.view = self.toggles;
        settings.speed = self.playback.clock.speed();
        settings.looping = self.playback.clock.looping;
        settings.curves = self.panels.curves.open;
        settings.curve_world = self.panels.curves.show_world;
        settings.curve_speed = self.panels.curves.show_speed;
        settings.muted = self.playback.sound.muted;
        settings
            .sound_offsets
            .clone_from(&self.playback.sound.offsets);
    }
}
