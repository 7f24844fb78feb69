//! For benches that measure a process's own peak memory: the measuring runs in a fresh child
//! (this same program, told by an environment variable), so its peak RSS is its own and not
//! that of the bench that prepared the inputs.

use std::ffi::OsStr;
use std::process::Command;

/// Runs this program again with `variable=value` and returns the numbers it printed on
/// stdout, whitespace-separated. Panics with its stderr if it fails.
pub fn numbers_from_child(variable: &str, value: impl AsRef<OsStr>) -> Vec<f64> {
    let output = Command::new(std::env::current_exe().unwrap())
        .env(variable, value)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let measured = String::from_utf8(output.stdout).unwrap();
    measured
        .split_whitespace()
        .map(|n| {
            n.parse()
                .unwrap_or_else(|_| panic!("unexpected output: {measured}"))
        })
        .collect()
}

/// Whose peak resident memory `peak_rss_kb` reads.
#[derive(Clone, Copy, Debug)]
pub enum Whose {
    /// This process.
    Mine,
    /// The children it waited for (the same number `/usr/bin/time -v` prints).
    Children,
}

/// Peak resident set size in KB (`ru_maxrss`).
pub fn peak_rss_kb(whose: Whose) -> i64 {
    usage(whose).ru_maxrss
}

/// CPU seconds spent so far, user and system together: steadier than wall time on a
/// machine others share.
pub fn cpu_seconds(whose: Whose) -> f64 {
    let usage = usage(whose);
    let seconds = |time: libc::timeval| time.tv_sec as f64 + time.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

fn usage(whose: Whose) -> libc::rusage {
    let who = match whose {
        Whose::Mine => libc::RUSAGE_SELF,
        Whose::Children => libc::RUSAGE_CHILDREN,
    };
    // SAFETY: getrusage only writes the struct it is given.
    unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        libc::getrusage(who, &mut usage);
        usage
    }
}
