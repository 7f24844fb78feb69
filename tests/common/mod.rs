//! Helpers shared by the application's integration tests. Where the BVH files are is
//! `kinema_testkit`'s job; this adds what only these tests need (an X server).
#![allow(dead_code)]

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

#[allow(unused_imports)]
pub use kinema_testkit::{file, file_name, require_file, set_name, valid_files};

/// An X server of our own, killed when dropped.
pub struct Xvfb {
    process: Child,
    pub display: String,
}

impl Xvfb {
    /// Starts Xvfb on the first free display from :91 up.
    pub fn start() -> Xvfb {
        for number in 91..120 {
            if std::path::Path::new(&format!("/tmp/.X11-unix/X{number}")).exists() {
                continue;
            }
            let display = format!(":{number}");
            let process = Command::new("Xvfb")
                .args([&display, "-screen", "0", "1280x800x24", "-nolisten", "tcp"])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .expect("Xvfb (package xvfb; scripts/test installs it)");
            // From here the guard owns the process: it is killed and waited for on any exit.
            let xvfb = Xvfb { process, display };
            let deadline = Instant::now() + Duration::from_secs(10);
            while Instant::now() < deadline {
                if std::path::Path::new(&format!("/tmp/.X11-unix/X{number}")).exists() {
                    return xvfb;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
        }
        panic!("could not start Xvfb");
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.process.kill();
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
