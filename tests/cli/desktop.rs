//! Desktop integration end to end, under Xvfb with a throw-away HOME and XDG directories:
//! after `install-desktop`, a .bvh is `application/x-bvh`, Kinema is its default, and
//! `xdg-open` starts Kinema showing the file; after `uninstall-desktop` none of Kinema's files
//! remain and the default is what it was. (Packages: xdg-utils, shared-mime-info,
//! desktop-file-utils, libfile-mimeinfo-perl, xdotool; scripts/test installs them.)

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Duration;

struct Home {
    root: PathBuf,
}

impl Home {
    fn new(name: &str) -> Home {
        let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(root.join("data/applications")).unwrap();
        std::fs::create_dir_all(root.join("config")).unwrap();
        Home { root }
    }

    fn data(&self) -> PathBuf {
        self.root.join("data")
    }

    fn command(&self, program: &str, display: &str) -> Command {
        let mut command = Command::new(program);
        command
            .env("HOME", &self.root)
            .env("XDG_DATA_HOME", self.data())
            .env("XDG_CONFIG_HOME", self.root.join("config"))
            .env("XDG_DATA_DIRS", "/usr/local/share:/usr/share")
            .env("DISPLAY", display)
            .env_remove("XDG_CURRENT_DESKTOP")
            .env_remove("DESKTOP_SESSION")
            .env_remove("WAYLAND_DISPLAY");
        command
    }

    fn run(&self, program: &str, args: &[&str], display: &str) -> Output {
        let output = self
            .command(program, display)
            .args(args)
            .output()
            .unwrap_or_else(|e| panic!("{program}: {e}"));
        assert!(
            output.status.success(),
            "{program} {args:?} failed:\n{}\n{}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
        output
    }

    fn stdout(&self, program: &str, args: &[&str], display: &str) -> String {
        String::from_utf8_lossy(&self.run(program, args, display).stdout)
            .trim()
            .to_owned()
    }

    /// Every file under the data and config folders, relative, sorted.
    fn files(&self) -> Vec<String> {
        let mut files = Vec::new();
        let mut stack = vec![self.root.clone()];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                } else {
                    files.push(path.strip_prefix(&self.root).unwrap().display().to_string());
                }
            }
        }
        files.sort();
        files
    }
}

fn kinema() -> &'static str {
    env!("CARGO_BIN_EXE_kinema")
}

#[test]
fn the_shipped_desktop_entry_validates() {
    let entry = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/linux/kinema.desktop");
    let output = Command::new("desktop-file-validate")
        .arg(&entry)
        .output()
        .expect("desktop-file-validate (package desktop-file-utils)");
    assert!(
        output.status.success() && output.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&output.stdout)
    );
}

#[test]
fn install_open_with_xdg_open_and_uninstall() {
    let xvfb = common::Xvfb::start();
    let display = xvfb.display.clone();
    let home = Home::new("desktop-home");
    // A default from before Kinema, to be restored.
    std::fs::write(
        home.data().join("applications/other-viewer.desktop"),
        "[Desktop Entry]\nType=Application\nName=Other Viewer\nExec=true %F\nMimeType=application/x-bvh;\n",
    )
    .unwrap();
    home.run(
        "xdg-mime",
        &["default", "other-viewer.desktop", "application/x-bvh"],
        &display,
    );
    let before = home.files();

    let installed = home.stdout(kinema(), &["install-desktop"], &display);
    assert!(
        installed.contains("default for application/x-bvh: kinema.desktop"),
        "{installed}"
    );
    // A second install changes nothing and keeps the remembered default.
    let again = home.stdout(kinema(), &["install-desktop"], &display);
    assert!(
        again.contains("up to date")
            && again.contains("restores the previous default, other-viewer.desktop"),
        "{again}"
    );
    let desktop_file = home.data().join("applications/kinema.desktop");
    let entry = std::fs::read_to_string(&desktop_file).unwrap();
    let executable = Path::new(kinema()).canonicalize().unwrap();
    assert!(
        entry.contains(&format!("Exec={} %F", executable.display())),
        "{entry}"
    );

    // Known by extension, and by its HIERARCHY magic without one.
    let corpus = common::require_file!("corpus/cmu_jumping_jacks_animdraw.bvh");
    let file = home.root.join("jumping jacks.bvh");
    std::fs::copy(&corpus, &file).unwrap();
    let bare = home.root.join("motion-without-extension");
    std::fs::copy(&corpus, &bare).unwrap();
    assert_eq!(
        home.stdout(
            "xdg-mime",
            &["query", "filetype", file.to_str().unwrap()],
            &display
        ),
        "application/x-bvh"
    );
    assert_eq!(
        home.stdout(
            "xdg-mime",
            &["query", "filetype", bare.to_str().unwrap()],
            &display
        ),
        "application/x-bvh"
    );
    assert_eq!(
        home.stdout(
            "xdg-mime",
            &["query", "default", "application/x-bvh"],
            &display
        ),
        "kinema.desktop"
    );

    // A double click, as the file manager does it.
    // xdg-open execs Kinema in its own process: it returns (or is reaped) when Kinema ends.
    let mut opener = home
        .command("xdg-open", &display)
        .env("NODEVICE_SELECT", "1")
        .arg(&file)
        .spawn()
        .unwrap();
    let window = common::find_window(
        &display,
        "^jumping jacks\\.bvh .+ Kinema$",
        Duration::from_secs(60),
    );
    let pid = String::from_utf8_lossy(
        &Command::new("xdotool")
            .args(["getwindowpid", &window])
            .env("DISPLAY", &display)
            .output()
            .unwrap()
            .stdout,
    )
    .trim()
    .to_owned();
    let _ = Command::new("kill").arg(&pid).status();
    let _ = opener.wait();

    let removed = home.stdout(kinema(), &["uninstall-desktop"], &display);
    assert!(
        removed.contains("default for application/x-bvh: other-viewer.desktop again"),
        "{removed}"
    );
    assert_eq!(
        home.stdout(
            "xdg-mime",
            &["query", "default", "application/x-bvh"],
            &display
        ),
        "other-viewer.desktop"
    );
    let after: Vec<String> = home
        .files()
        .into_iter()
        .filter(|f| !f.starts_with("jumping jacks") && !f.starts_with("motion-without"))
        .collect();
    let leftovers: Vec<&String> = after.iter().filter(|f| f.contains("kinema")).collect();
    assert!(leftovers.is_empty(), "Kinema's files remain: {leftovers:?}");
    // Only the caches that update-mime-database and update-desktop-database regenerate may be
    // new, and none of them may still name Kinema.
    let is_cache = |f: &str| f.starts_with("data/mime/") || f == "data/applications/mimeinfo.cache";
    let new_files: Vec<&String> = after
        .iter()
        .filter(|f| !before.contains(f) && !is_cache(f))
        .collect();
    assert!(new_files.is_empty(), "uninstall left {new_files:?}");
    for cache in after.iter().filter(|f| is_cache(f)) {
        let text =
            String::from_utf8_lossy(&std::fs::read(home.root.join(cache)).unwrap()).into_owned();
        assert!(!text.contains("kinema"), "{cache} still names Kinema");
    }
    let nothing = home.stdout(kinema(), &["uninstall-desktop"], &display);
    assert!(nothing.contains("nothing to remove"), "{nothing}");
    drop(xvfb);
}
