//! Helpers shared by the application's integration tests. Where the BVH files are is
//! `kinema_testkit`'s job; this adds what only these tests need (an X server).
#![allow(dead_code)]

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

#[allow(unused_imports)]
pub use kinema_testkit::{file, file_name, require_file, set_name, valid_files};

pub mod golden;
pub mod headless;
pub mod ui;
pub mod validator;

/// `kinema ARGS…`, run to the end: the binary these tests were built with.
pub fn kinema(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_kinema"))
        .args(args)
        .output()
        .unwrap()
}

/// A rigged character: the vendored copy (`tests/data/characters`, the CC0 KayKit) or the
/// full set's (`../shared/characters`); `None` when neither has it.
pub fn character_file(name: &str) -> Option<std::path::PathBuf> {
    let vendored = kinema_testkit::vendored_dir().join("characters").join(name);
    if vendored.is_file() {
        return Some(vendored);
    }
    kinema_testkit::shared_dir()
        .map(|shared| shared.join("characters").join(name))
        .filter(|path| path.is_file())
}

/// An empty folder for a test's files, `target/tmp/GROUP/NAME`.
pub fn out_dir(group: &str, name: &str) -> std::path::PathBuf {
    kinema_testkit::fresh_dir(
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(group)
            .join(name),
    )
}

/// An X server of our own, killed when dropped.
pub struct Xvfb {
    process: Child,
    pub display: String,
}

impl Xvfb {
    /// Starts Xvfb on a display it picks itself (`-displayfd`): it knows which displays are
    /// really in use, where looking for sockets is fooled by ones a killed server left behind.
    pub fn start() -> Xvfb {
        use std::io::BufRead as _;
        let mut process = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1280x800x24",
                "-nolisten",
                "tcp",
                // A test that closes its last window and opens another: without this the
                // server resets as the last client goes, and refuses the next one meanwhile.
                "-noreset",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb (package xvfb; scripts/test installs it)");
        let stdout = process.stdout.take().expect("piped above");
        // From here the guard owns the process: it is stopped and waited for on any exit.
        let mut xvfb = Xvfb {
            process,
            display: String::new(),
        };
        let (sender, receiver) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut line = String::new();
            let _ = std::io::BufReader::new(stdout).read_line(&mut line);
            let _ = sender.send(line);
        });
        let line = receiver
            .recv_timeout(Duration::from_secs(20))
            .expect("Xvfb said which display it took within 20 s");
        let number: u32 = line
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("Xvfb -displayfd wrote {line:?}"));
        xvfb.display = format!(":{number}");
        xvfb
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        // SIGTERM lets Xvfb remove its socket and lock file; a kill would leave them behind.
        // SAFETY: kill(2) on our own child's pid.
        unsafe {
            libc::kill(self.process.id() as libc::pid_t, libc::SIGTERM);
        }
        let _ = self.process.wait();
    }
}

/// The id of the window titled `title`, waiting for it to appear.
pub fn find_window(display: &str, title: &str, timeout: Duration) -> String {
    let deadline = Instant::now() + timeout;
    loop {
        let output = Command::new("xdotool")
            .args(["search", "--name", title])
            .env("DISPLAY", display)
            .output()
            .expect("xdotool (package xdotool)");
        if let Some(id) = String::from_utf8_lossy(&output.stdout).lines().next() {
            return id.trim().to_owned();
        }
        if Instant::now() >= deadline {
            let all = Command::new("xdotool")
                .args(["search", "--name", "."])
                .env("DISPLAY", display)
                .output()
                .unwrap();
            panic!(
                "no window titled {title:?} appeared within {timeout:?}; xdotool said {:?} / {:?}; windows: {}",
                String::from_utf8_lossy(&output.stdout),
                String::from_utf8_lossy(&output.stderr),
                String::from_utf8_lossy(&all.stdout)
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The column of `joint`'s channel `kind` (e.g. "Zrotation").
pub fn column(bvh: &kinema_bvh::Bvh, joint: &str, kind: &str) -> usize {
    let joint = bvh
        .skeleton()
        .joints()
        .iter()
        .find(|j| j.name() == joint)
        .unwrap();
    joint
        .channels()
        .iter()
        .find(|c| c.kind().name() == kind)
        .unwrap()
        .motion_index()
}

/// A copy of `bvh` whose motion values `edit(values, channel count)` changed.
pub fn with_values(bvh: &kinema_bvh::Bvh, edit: impl FnOnce(&mut [f32], usize)) -> kinema_bvh::Bvh {
    let motion = bvh.motion();
    let mut values = motion.values().to_vec();
    edit(&mut values, motion.channel_count());
    kinema_bvh::Bvh::new(
        bvh.skeleton().clone(),
        kinema_bvh::Motion::new(
            motion.frame_time(),
            motion.frame_count(),
            motion.channel_count(),
            values,
        )
        .unwrap(),
    )
    .unwrap()
}

/// `kinema ARGS`, which must succeed (else its stderr is the failure).
pub fn kinema_ok(args: &[&str]) -> std::process::Output {
    let output = kinema(args);
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// Runs kinema with `args` (a `render` writing `out`) and reads the PNG it wrote.
pub fn render_png(args: &[&str], out: &std::path::Path) -> kinema::render::offscreen::Image {
    let output = kinema(args);
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    golden::load_png(out).unwrap()
}

/// The vendored files (all of them, valid and broken), in nested folders.
pub fn vendored_library(name: &str) -> std::path::PathBuf {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let vendored = kinema_testkit::vendored_dir();
    // The .bvh files by name, dealt into three folders in turn: the same folders whatever
    // else tests/data holds and whatever order the file system lists it in.
    let mut files: Vec<std::path::PathBuf> = [vendored.clone(), vendored.join("malformed")]
        .iter()
        .flat_map(|folder| std::fs::read_dir(folder).unwrap())
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "bvh"))
        .collect();
    files.sort_by_key(|path| path.file_name().map(|name| name.to_owned()));
    for (i, source) in files.iter().enumerate() {
        let folder = dir.join(format!("part{}", i % 3));
        std::fs::create_dir_all(&folder).unwrap();
        std::fs::copy(source, folder.join(source.file_name().unwrap())).unwrap();
    }
    dir
}
