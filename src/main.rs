use std::process::ExitCode;

use clap::Parser;

/// The default log filter: warnings, except winit's about the X server itself (no XSETTINGS
/// manager, a screen of 0 mm under Xvfb and VNC): they are the display's, nothing a user did
/// or can fix, and printed on every launch there.
const DEFAULT_LOG: &str = "warn,\
    winit::platform_impl::linux::x11::xdisplay=error,\
    winit::platform_impl::linux::x11::util::randr=error";

fn main() -> ExitCode {
    quiet_vulkan_device_select();
    exit_quietly_on_closed_pipe();
    // Warnings and errors (wgpu's own included) by default; `RUST_LOG` says otherwise, and
    // then shows everything it names.
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or(DEFAULT_LOG)).init();
    let cli = kinema::cli::Cli::parse();
    match kinema::cli::run(cli) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("kinema: error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

/// `kinema lint big.bvh | head`: when the reader goes away, end quietly as other command-line
/// tools do (Rust ignores SIGPIPE, so every `println!` would panic instead).
fn exit_quietly_on_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any other thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Mesa's Vulkan device-select layer probes for a Wayland session to pick a GPU, and without
/// one (a headless `kinema render` over ssh, CI, Xvfb) it prints "XDG_RUNTIME_DIR is invalid"
/// twice. Kinema chooses its adapter itself, so there the layer is switched off.
fn quiet_vulkan_device_select() {
    let no_session = std::env::var_os("XDG_RUNTIME_DIR").is_none();
    if no_session && std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: called first thing in main, before any other thread exists.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
}
