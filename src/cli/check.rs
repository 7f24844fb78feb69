//! `kinema check FILE...`: compiler-style diagnostics, one summary line per valid file.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::motion_file::{open, warning_line};

pub fn run(files: &[PathBuf], strict: bool) -> ExitCode {
    let mut failed = false;
    for path in files {
        match open(path) {
            Ok(bvh) => {
                for warning in bvh.warnings() {
                    let line = warning_line(path, warning);
                    if strict {
                        println!("{}", line.replacen(": warning: ", ": error: ", 1));
                    } else {
                        println!("{line}");
                    }
                }
                if strict && !bvh.warnings().is_empty() {
                    failed = true;
                    continue;
                }
                let motion = bvh.motion();
                println!(
                    "{}: ok: {} joints, {} End Sites, {} channels, {} frames at {:.4} fps ({:.2} s)",
                    path.display(),
                    bvh.skeleton().joints().len(),
                    bvh.skeleton().end_sites().len(),
                    motion.channel_count(),
                    motion.frame_count(),
                    motion.frames_per_second(),
                    motion.duration_seconds()
                );
            }
            Err(error) => {
                println!("{error}");
                failed = true;
            }
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
