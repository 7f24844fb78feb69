//! Loading a library: a few worker threads take the files in turn (so 2,000 files are not
//! 2,000 threads), each parsing one and making its `Character` (its FK cache and bounds) where
//! it was read; results arrive in any order, as they finish, so tiles appear while the rest
//! load. Dropping the loader stops the workers after the file each is on.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};

use kinema_bvh::{Bvh, Motion};

use crate::analysis::guess_up_axis;
use crate::edit::hold_roots_in_place;
use crate::motion_file::{ChannelValues, MotionFile, open, open_on_this_thread};
use crate::pose::{Rig, TranslationMode};
use crate::stage::{Character, UpChoice};

/// One file's outcome: its character, or why there is none (`path:line:col: …`).
pub type Loaded = Result<Character, String>;

pub struct LibraryLoader {
    receiver: mpsc::Receiver<(usize, Loaded)>,
    stop: Arc<AtomicBool>,
    total: usize,
    done: usize,
}

/// Reads and prepares the file at `index` of the library, whole: a clip opened on its own
/// (its channel values for the curves, the glitch finder, the side panel).
pub fn load_one(path: &std::path::Path, index: usize) -> Loaded {
    let bvh = open(path).map_err(|e| e.to_string())?;
    let file = MotionFile::from_path(path.to_owned(), bvh);
    Character::new(file, index, UpChoice::Auto, TranslationMode::Auto)
        .map_err(|e| format!("{}: inconsistent skeleton: {e}", path.display()))
}

/// The same as a tile holds it: played on the spot (`edit::hold_roots_in_place`, so a walk
/// stays in its cell), and without the file's channel values once the evaluator has turned
/// them into what drawing needs (its rotations and translations), so a library holds each
/// motion once, not twice. Opening the tile reads the file whole again, travel and all.
pub fn load_tile(path: &std::path::Path, index: usize) -> Loaded {
    let inconsistent =
        |e: &dyn std::fmt::Display| format!("{}: inconsistent skeleton: {e}", path.display());
    // The warnings are spelled out first: holding the travel lets the parser's go.
    let MotionFile {
        path: file_path,
        name,
        bvh,
        warnings,
        values,
        retargeted_from,
    } = MotionFile::from_path(
        path.to_owned(),
        open_on_this_thread(path).map_err(|e| e.to_string())?,
    );
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).map_err(|e| inconsistent(&e))?;
    // Guessed once, before the travel is held (which does not change it).
    let up = guess_up_axis(&rig, bvh.motion(), TranslationMode::Auto);
    let file = MotionFile {
        path: file_path,
        name,
        bvh: hold_roots_in_place(bvh, up).map_err(|e| inconsistent(&e))?,
        warnings,
        values,
        retargeted_from,
    };
    let mut character =
        Character::for_tile(file, index, UpChoice::Fixed(up), TranslationMode::Auto)
            .map_err(|e| inconsistent(&e))?;
    let bvh = &character.file.bvh;
    let motion = bvh.motion();
    if let Ok(empty) = Motion::new(motion.frame_time(), 0, motion.channel_count(), Vec::new())
        && let Ok(light) = Bvh::new(bvh.skeleton().clone(), empty)
    {
        character.file.bvh = light;
        character.file.values = ChannelValues::LetGo;
    }
    Ok(character)
}

impl LibraryLoader {
    /// Starts loading `files` on `workers` threads; `wake` runs after each file.
    pub fn start(
        files: Vec<PathBuf>,
        workers: usize,
        wake: impl Fn() + Clone + Send + 'static,
    ) -> LibraryLoader {
        let total = files.len();
        let files = Arc::new(files);
        let next = Arc::new(AtomicUsize::new(0));
        let stop = Arc::new(AtomicBool::new(false));
        let (sender, receiver) = mpsc::channel();
        for _ in 0..workers.clamp(1, total.max(1)) {
            let (files, next, stop, sender, wake) = (
                Arc::clone(&files),
                Arc::clone(&next),
                Arc::clone(&stop),
                sender.clone(),
                wake.clone(),
            );
            std::thread::spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(path) = files.get(index) else { break };
                    // A viewer that closed meanwhile needs no more.
                    if sender.send((index, load_tile(path, index))).is_err() {
                        break;
                    }
                    wake();
                }
            });
        }
        LibraryLoader {
            receiver,
            stop,
            total,
            done: 0,
        }
    }

    /// The files finished since the last call, without waiting.
    pub fn poll(&mut self) -> Vec<(usize, Loaded)> {
        let arrived: Vec<_> = self.receiver.try_iter().collect();
        self.done += arrived.len();
        arrived
    }

    /// Files finished, of all.
    pub fn progress(&self) -> (usize, usize) {
        (self.done, self.total)
    }

    pub fn finished(&self) -> bool {
        self.done >= self.total
    }
}

impl Drop for LibraryLoader {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

/// Workers for this machine: one per core (parsing and FK caching are CPU-bound).
pub fn default_workers() -> usize {
    std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .max(1)
}
