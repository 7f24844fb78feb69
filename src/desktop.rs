//! Desktop integration on Linux (freedesktop.org): `kinema install-desktop` registers the
//! `application/x-bvh` type, a desktop entry and icons for the current user and makes Kinema
//! the default for .bvh; `kinema uninstall-desktop` removes exactly what was installed and
//! restores the previous default. Both are idempotent and say what they did.
//!
//! How it works: every file written is listed in `$XDG_DATA_HOME/kinema/desktop-install`,
//! with the default application for `application/x-bvh` from before the first install; the
//! uninstaller reads that list, so it never touches anything it did not create.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, bail};

pub const MIME_TYPE: &str = "application/x-bvh";
pub const DESKTOP_ID: &str = "kinema.desktop";
pub const MIME_XML: &str = include_str!("../assets/linux/kinema-bvh.xml");
pub const DESKTOP_ENTRY: &str = include_str!("../assets/linux/kinema.desktop");
const ICON_SVG: &[u8] = include_bytes!("../assets/icons/kinema.svg");
const ICON_PNGS: [(u32, &[u8]); 6] = [
    (16, include_bytes!("../assets/icons/kinema-16.png")),
    (32, include_bytes!("../assets/icons/kinema-32.png")),
    (48, include_bytes!("../assets/icons/kinema-48.png")),
    (64, include_bytes!("../assets/icons/kinema-64.png")),
    (128, include_bytes!("../assets/icons/kinema-128.png")),
    (256, include_bytes!("../assets/icons/kinema-256.png")),
];

/// `$XDG_DATA_HOME`, or `~/.local/share`.
pub fn data_home() -> anyhow::Result<PathBuf> {
    xdg_dir("XDG_DATA_HOME", ".local/share")
}

/// `$XDG_CONFIG_HOME`, or `~/.config`.
pub fn config_home() -> anyhow::Result<PathBuf> {
    xdg_dir("XDG_CONFIG_HOME", ".config")
}

fn xdg_dir(variable: &str, fallback: &str) -> anyhow::Result<PathBuf> {
    // The spec says relative values are invalid and must be ignored.
    if let Some(dir) = std::env::var_os(variable)
        .map(PathBuf::from)
        .filter(|d| d.is_absolute())
    {
        return Ok(dir);
    }
    let home = std::env::var_os("HOME")
        .with_context(|| format!("neither $HOME nor an absolute ${variable} is set"))?;
    Ok(PathBuf::from(home).join(fallback))
}

/// What an install wrote, and the default it replaced.
struct Manifest {
    files: Vec<PathBuf>,
    previous_default: Option<String>,
}

impl Manifest {
    fn path(data_home: &Path) -> PathBuf {
        data_home.join("kinema/desktop-install")
    }

    fn load(data_home: &Path) -> Option<Manifest> {
        let text = std::fs::read_to_string(Self::path(data_home)).ok()?;
        let mut manifest = Manifest {
            files: Vec::new(),
            previous_default: None,
        };
        for line in text.lines() {
            if let Some(file) = line.strip_prefix("file ") {
                manifest.files.push(PathBuf::from(file));
            } else if let Some(id) = line.strip_prefix("previous-default ") {
                manifest.previous_default = Some(id.to_owned()).filter(|id| !id.is_empty());
            }
        }
        Some(manifest)
    }

    fn save(&self, data_home: &Path) -> anyhow::Result<()> {
        let path = Self::path(data_home);
        std::fs::create_dir_all(path.parent().unwrap_or(data_home))?;
        let mut text = String::from(
            "# Written by `kinema install-desktop`; read by `kinema uninstall-desktop`.\n",
        );
        text.push_str(&format!(
            "previous-default {}\n",
            self.previous_default.as_deref().unwrap_or("")
        ));
        for file in &self.files {
            text.push_str(&format!("file {}\n", file.display()));
        }
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))
    }
}

/// The desktop entry with `Exec` pointing at `executable`. The path is quoted (as the spec
/// asks) only when it holds a reserved character: some launchers, xdg-open's generic mode
/// among them, cannot run a quoted program.
pub fn desktop_entry_for(executable: &Path) -> String {
    let path = executable.display().to_string();
    let reserved = |c: char| c.is_whitespace() || "\"'\\><~|&;$*?#()`".contains(c);
    let program = if path.contains(reserved) {
        let mut quoted = String::from("\"");
        for c in path.chars() {
            if matches!(c, '"' | '`' | '$' | '\\') {
                quoted.push('\\');
            }
            quoted.push(c);
        }
        quoted.push('"');
        quoted
    } else {
        path
    };
    DESKTOP_ENTRY.replace("Exec=kinema %F", &format!("Exec={program} %F"))
}

pub fn install() -> anyhow::Result<()> {
    let data_home = data_home()?;
    let executable = std::env::current_exe()
        .and_then(|path| path.canonicalize())
        .context("cannot tell where the kinema binary is")?;
    let mut files: Vec<(PathBuf, Vec<u8>)> = vec![
        (
            data_home.join("mime/packages/kinema-bvh.xml"),
            MIME_XML.as_bytes().to_vec(),
        ),
        (
            data_home.join("applications").join(DESKTOP_ID),
            desktop_entry_for(&executable).into_bytes(),
        ),
        (
            data_home.join("icons/hicolor/scalable/apps/kinema.svg"),
            ICON_SVG.to_vec(),
        ),
    ];
    for (size, png) in ICON_PNGS {
        files.push((
            data_home.join(format!("icons/hicolor/{size}x{size}/apps/kinema.png")),
            png.to_vec(),
        ));
    }
    let earlier = Manifest::load(&data_home);
    for (path, contents) in &files {
        let parent = path.parent().context("an install path has no parent")?;
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
        let unchanged = std::fs::read(path).is_ok_and(|existing| existing == *contents);
        if !unchanged {
            std::fs::write(path, contents)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        println!(
            "{} {}",
            if unchanged {
                "up to date"
            } else {
                "installed "
            },
            path.display()
        );
    }
    refresh_databases(&data_home);

    // The default to restore on uninstall: the one before the first install, kept across
    // repeated installs (by then the current default is Kinema itself).
    let previous_default = match earlier {
        Some(manifest) => manifest.previous_default,
        None => query_default().filter(|id| id != DESKTOP_ID),
    };
    let manifest = Manifest {
        files: files.into_iter().map(|(path, _)| path).collect(),
        previous_default,
    };
    manifest.save(&data_home)?;
    if run_tool("xdg-mime", &["default", DESKTOP_ID, MIME_TYPE]) {
        println!("default for {MIME_TYPE}: {DESKTOP_ID}");
    } else {
        println!(
            "xdg-mime (package xdg-utils) is not available: choose Kinema for .bvh files in your file manager"
        );
    }
    if let Some(previous) = &manifest.previous_default {
        println!("(uninstall-desktop restores the previous default, {previous})");
    }
    Ok(())
}

pub fn uninstall() -> anyhow::Result<()> {
    let data_home = data_home()?;
    let Some(manifest) = Manifest::load(&data_home) else {
        println!("Kinema's desktop files are not installed for this user: nothing to remove");
        return Ok(());
    };
    for path in &manifest.files {
        match std::fs::remove_file(path) {
            Ok(()) => println!("removed {}", path.display()),
            Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
                println!("already gone {}", path.display())
            }
            Err(error) => bail!("cannot remove {}: {error}", path.display()),
        }
    }
    refresh_databases(&data_home);
    match &manifest.previous_default {
        Some(previous) if run_tool("xdg-mime", &["default", previous, MIME_TYPE]) => {
            println!("default for {MIME_TYPE}: {previous} again")
        }
        _ => {
            let list = config_home()?.join("mimeapps.list");
            if remove_default_entry(&list)? {
                println!(
                    "default for {MIME_TYPE}: none again (edited {})",
                    list.display()
                );
            }
        }
    }
    let manifest_path = Manifest::path(&data_home);
    std::fs::remove_file(&manifest_path)
        .with_context(|| format!("cannot remove {}", manifest_path.display()))?;
    // The kinema/ folder was ours; leave it if something else is in it.
    let _ = std::fs::remove_dir(manifest_path.parent().unwrap_or(&data_home));
    println!("removed {}", manifest_path.display());
    Ok(())
}

/// Drops Kinema from the `application/x-bvh` defaults in a mimeapps.list. Returns whether
/// the file changed.
fn remove_default_entry(list: &Path) -> anyhow::Result<bool> {
    let Ok(text) = std::fs::read_to_string(list) else {
        return Ok(false);
    };
    let mut changed = false;
    let mut kept = Vec::new();
    for line in text.lines() {
        if let Some(value) = line.strip_prefix(&format!("{MIME_TYPE}=")) {
            let others: Vec<&str> = value
                .split(';')
                .filter(|id| !id.is_empty() && *id != DESKTOP_ID)
                .collect();
            if others.len() != value.split(';').filter(|id| !id.is_empty()).count() {
                changed = true;
                if !others.is_empty() {
                    kept.push(format!("{MIME_TYPE}={};", others.join(";")));
                }
                continue;
            }
        }
        kept.push(line.to_owned());
    }
    if changed {
        let mut file = std::fs::File::create(list)
            .with_context(|| format!("cannot write {}", list.display()))?;
        for line in kept {
            writeln!(file, "{line}")?;
        }
    }
    Ok(changed)
}

fn refresh_databases(data_home: &Path) {
    for (tool, dir) in [
        ("update-mime-database", "mime"),
        ("update-desktop-database", "applications"),
    ] {
        let dir = data_home.join(dir);
        if dir.is_dir() && run_tool(tool, &[dir.to_str().unwrap_or_default()]) {
            println!("ran {tool} {}", dir.display());
        }
    }
}

/// The current default application for BVH, if any.
fn query_default() -> Option<String> {
    let output = Command::new("xdg-mime")
        .args(["query", "default", MIME_TYPE])
        .output()
        .ok()?;
    let id = String::from_utf8_lossy(&output.stdout).trim().to_owned();
    (output.status.success() && !id.is_empty()).then_some(id)
}

/// Runs a helper if it is installed; whether it ran and succeeded.
fn run_tool(tool: &str, args: &[&str]) -> bool {
    Command::new(tool)
        .args(args)
        .stdout(std::process::Stdio::null())
        .status()
        .is_ok_and(|status| status.success())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exec_is_quoted_and_escaped_only_when_needed() {
        let entry = desktop_entry_for(Path::new("/opt/my apps/k$ne\"ma"));
        assert!(
            entry.contains("Exec=\"/opt/my apps/k\\$ne\\\"ma\" %F\n"),
            "{entry}"
        );
        assert!(entry.contains("MimeType=application/x-bvh;"));
        let plain = desktop_entry_for(Path::new("/usr/local/bin/kinema"));
        assert!(plain.contains("Exec=/usr/local/bin/kinema %F\n"), "{plain}");
    }

    #[test]
    fn removing_the_default_keeps_other_types_and_handlers() {
        let dir = std::env::temp_dir().join(format!("kinema-mimeapps-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let list = dir.join("mimeapps.list");
        std::fs::write(&list, "[Default Applications]\napplication/x-bvh=kinema.desktop;other.desktop;\ntext/plain=gedit.desktop;\n").unwrap();
        assert!(remove_default_entry(&list).unwrap());
        let text = std::fs::read_to_string(&list).unwrap();
        assert_eq!(
            text,
            "[Default Applications]\napplication/x-bvh=other.desktop;\ntext/plain=gedit.desktop;\n"
        );
        assert!(
            !remove_default_entry(&list).unwrap(),
            "a second removal changes nothing"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}
