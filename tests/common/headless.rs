//! Headless frames of one file on lavapipe, for the image tests (render.rs, gpu_fk_images.rs).

use std::path::{Path, PathBuf};

use kinema::headless::Headless;
use kinema::motion_file::MotionFile;
use kinema::pose::TranslationMode;
use kinema::render::AdapterPreference;
use kinema::stage::{Character, Stage, StageOptions, UpChoice};

pub fn stage(path: &Path) -> Stage {
    let bvh = kinema_bvh::load(path).unwrap();
    let file = MotionFile::from_path(path.to_owned(), bvh);
    let character = Character::new(file, 0, UpChoice::Auto, TranslationMode::Auto).unwrap();
    Stage::new(vec![character])
}

/// Single-sample, software adapter: the same pixels on every machine with this Mesa.
pub fn headless(file: &Path, options: StageOptions, width: u32, height: u32) -> Headless {
    let headless = Headless::new(
        AdapterPreference::Software,
        stage(file),
        options,
        width,
        height,
        1,
    )
    .expect("a Vulkan adapter: the test command installs mesa-vulkan-drivers (lavapipe)");
    eprintln!("adapter: {}", headless.gpu.describe());
    headless
}

/// A file the vendored set (or the shipped sample) always has.
pub fn always(name: &str) -> PathBuf {
    super::file(&format!("corpus/{name}")).unwrap_or_else(|| panic!("{name} is vendored"))
}
