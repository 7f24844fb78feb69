//! `kinema lint FILE... [--json]`: the glitch finder (`analysis::lint`) on the command line, one
//! line per finding `path: frame N (t s): joint: kind: detail`; exit 1 when any finding is
//! error-class (or a file does not parse).

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use serde::Serialize;

use crate::analysis::lint::{Finding, Thresholds, lint};
use crate::pose::Rig;

#[derive(Serialize)]
struct FindingJson<'a> {
    file: String,
    frame: usize,
    time: f64,
    joint: &'a str,
    kind: &'static str,
    detail: &'a str,
    error: bool,
}

pub fn run(files: &[PathBuf], json: bool) -> anyhow::Result<ExitCode> {
    let thresholds = Thresholds::default();
    let mut failed = false;
    let mut all = Vec::new();
    for path in files {
        let Some(bvh) = super::args::open_or_report(path) else {
            failed = true;
            continue;
        };
        let rig = match Rig::new(bvh.skeleton(), bvh.motion()) {
            Ok(rig) => rig,
            Err(error) => {
                eprintln!("{}: error: inconsistent skeleton: {error}", path.display());
                failed = true;
                continue;
            }
        };
        let findings = lint(&bvh, &rig, &thresholds);
        failed |= findings.iter().any(|finding| finding.kind.is_error());
        if json {
            all.extend(findings.into_iter().map(|finding| (path.clone(), finding)));
        } else {
            let mut out = std::io::stdout().lock();
            for finding in &findings {
                if let Err(error) = writeln!(out, "{}", line(path, finding)) {
                    // `kinema lint … | head` is not an error.
                    if error.kind() == std::io::ErrorKind::BrokenPipe {
                        return Ok(exit_code(failed));
                    }
                    return Err(error.into());
                }
            }
        }
    }
    if json {
        let list: Vec<FindingJson> = all
            .iter()
            .map(|(path, finding)| FindingJson {
                file: path.display().to_string(),
                frame: finding.frame,
                time: finding.time,
                joint: &finding.joint,
                kind: finding.kind.name(),
                detail: &finding.detail,
                error: finding.kind.is_error(),
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&list)?);
    }
    Ok(exit_code(failed))
}

fn exit_code(failed: bool) -> ExitCode {
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// `path: frame N (t s): joint: kind: detail`.
pub fn line(path: &std::path::Path, finding: &Finding) -> String {
    let joint = if finding.joint.is_empty() {
        "-"
    } else {
        &finding.joint
    };
    format!(
        "{}: frame {} ({:.3} s): {joint}: {}: {}",
        path.display(),
        finding.frame,
        finding.time,
        finding.kind.name(),
        finding.detail
    )
}
