//! MP4 (H.264) and WebM (VP9) through an `ffmpeg` subprocess, fed raw RGBA frames on its
//! stdin. Kinema links no codec: ffmpeg is found on PATH, or at `KINEMA_FFMPEG`.

use std::collections::VecDeque;
use std::ffi::OsString;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::thread::JoinHandle;

use super::{ExportError, FrameSink};
use crate::render::offscreen::Image;

/// The environment variable naming the ffmpeg to run instead of the one on PATH.
pub const FFMPEG_VARIABLE: &str = "KINEMA_FFMPEG";

/// How many of ffmpeg's last stderr lines an error shows.
const STDERR_LINES: usize = 12;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Codec {
    /// H.264 in MP4.
    H264,
    /// VP9 in WebM.
    Vp9,
}

impl Codec {
    /// Output options: codec, quality, container. yuv420p is what every player decodes.
    fn arguments(self) -> &'static [&'static str] {
        match self {
            Codec::H264 => &[
                "-c:v",
                "libx264",
                "-preset",
                "medium",
                "-crf",
                "18",
                "-pix_fmt",
                "yuv420p",
                // The index first, so a browser plays the file before it has all of it.
                "-movflags",
                "+faststart",
                "-f",
                "mp4",
            ],
            Codec::Vp9 => &[
                "-c:v",
                "libvpx-vp9",
                "-b:v",
                "0",
                "-crf",
                "32",
                "-deadline",
                "good",
                "-cpu-used",
                "4",
                "-row-mt",
                "1",
                "-pix_fmt",
                "yuv420p",
                "-f",
                "webm",
            ],
        }
    }
}

/// The ffmpeg to run: `KINEMA_FFMPEG` when set, else the first `ffmpeg` on PATH.
pub fn find() -> Result<PathBuf, ExportError> {
    if let Some(path) = std::env::var_os(FFMPEG_VARIABLE) {
        let path = PathBuf::from(path);
        return if path.is_file() {
            Ok(path)
        } else {
            Err(ExportError::FfmpegMissing {
                looked: format!("{FFMPEG_VARIABLE}={} is not a file", path.display()),
            })
        };
    }
    let name = if cfg!(windows) {
        "ffmpeg.exe"
    } else {
        "ffmpeg"
    };
    std::env::var_os("PATH")
        .as_deref()
        .map(std::env::split_paths)
        .into_iter()
        .flatten()
        .map(|dir| dir.join(name))
        .find(|candidate| candidate.is_file())
        .ok_or_else(|| ExportError::FfmpegMissing {
            looked: "no `ffmpeg` on PATH".into(),
        })
}

/// A running ffmpeg encoding one video; killed if dropped before `finish`.
pub struct FfmpegSink {
    child: Child,
    stdin: Option<ChildStdin>,
    /// Collects ffmpeg's last stderr lines, for the error when it fails.
    stderr: Option<JoinHandle<VecDeque<String>>>,
    frame_bytes: usize,
    finished: bool,
}

impl FfmpegSink {
    /// Starts `ffmpeg` writing `output` (overwriting it) from `width`×`height` RGBA frames at
    /// `fps`.
    pub fn start(
        ffmpeg: &Path,
        codec: Codec,
        width: u32,
        height: u32,
        fps: f64,
        output: &Path,
    ) -> Result<FfmpegSink, ExportError> {
        let mut command = Command::new(ffmpeg);
        command
            .args(["-hide_banner", "-nostats", "-loglevel", "error"])
            .args(["-f", "rawvideo", "-pix_fmt", "rgba"])
            .arg("-video_size")
            .arg(format!("{width}x{height}"))
            .arg("-framerate")
            .arg(frame_rate(fps))
            .args(["-i", "pipe:0", "-an"])
            .args(codec.arguments())
            .arg("-y")
            .arg(output)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        // Its own process group, so Ctrl+C reaches Kinema alone: the export then stops
        // ffmpeg itself and removes the half-written file.
        #[cfg(unix)]
        std::os::unix::process::CommandExt::process_group(&mut command, 0);
        let mut child = command.spawn().map_err(|error| ExportError::FfmpegStart {
            path: ffmpeg.to_owned(),
            error,
        })?;
        let stdin = child.stdin.take();
        let stderr = child.stderr.take().map(|stderr| {
            std::thread::spawn(move || {
                let mut last = VecDeque::with_capacity(STDERR_LINES);
                for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                    if last.len() == STDERR_LINES {
                        last.pop_front();
                    }
                    last.push_back(line);
                }
                last
            })
        });
        Ok(FfmpegSink {
            child,
            stdin,
            stderr,
            frame_bytes: width as usize * height as usize * 4,
            finished: false,
        })
    }

    /// Waits for ffmpeg to exit; its error, with its last stderr lines, if it failed.
    fn wait(&mut self) -> Result<(), ExportError> {
        // Closing stdin is ffmpeg's end of input.
        self.stdin = None;
        let status = self
            .child
            .wait()
            .map_err(|error| ExportError::FfmpegStart {
                path: PathBuf::from("ffmpeg"),
                error,
            })?;
        self.finished = true;
        let stderr: Vec<String> = self
            .stderr
            .take()
            .and_then(|reader| reader.join().ok())
            .map(Vec::from)
            .unwrap_or_default();
        if status.success() {
            Ok(())
        } else {
            Err(ExportError::Ffmpeg {
                status: status.to_string(),
                stderr: stderr.join("\n"),
            })
        }
    }
}

/// A frame rate as ffmpeg reads it: whole numbers exactly, others to a microhertz.
fn frame_rate(fps: f64) -> OsString {
    if (fps - fps.round()).abs() < 1e-9 {
        format!("{}", fps.round() as u64).into()
    } else {
        format!("{fps:.6}").into()
    }
}

impl FrameSink for FfmpegSink {
    fn frame(&mut self, image: &Image) -> Result<(), ExportError> {
        debug_assert_eq!(image.pixels.len(), self.frame_bytes);
        let Some(stdin) = self.stdin.as_mut() else {
            return Err(ExportError::EncoderStopped);
        };
        match stdin.write_all(&image.pixels) {
            Ok(()) => Ok(()),
            // ffmpeg stopped reading: it failed, and its exit status and stderr say why.
            Err(error) => match self.wait() {
                Err(ffmpeg) => Err(ffmpeg),
                Ok(()) => Err(ExportError::Ffmpeg {
                    status: "exited before the last frame".into(),
                    stderr: error.to_string(),
                }),
            },
        }
    }

    fn finish(mut self: Box<Self>) -> Result<(), ExportError> {
        if let Some(mut stdin) = self.stdin.take()
            && let Err(error) = stdin.flush()
        {
            log::warn!("flushing ffmpeg's input: {error}");
        }
        self.wait()
    }
}

impl Drop for FfmpegSink {
    fn drop(&mut self) {
        if !self.finished {
            // Cancelled or failed elsewhere: stop ffmpeg rather than let it finish a file
            // that is about to be removed.
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_rates_are_exact_when_whole() {
        assert_eq!(frame_rate(30.0), "30");
        assert_eq!(frame_rate(60.0), "60");
        assert_eq!(frame_rate(29.97), "29.970000");
    }
}
