//! MP4 (H.264, AAC sound) and WebM (VP9, Opus sound) through an `ffmpeg` subprocess, fed
//! raw RGBA frames on its stdin and, for sound, a WAV of the exported range. Kinema links no
//! codec: ffmpeg is found on PATH, or at `KINEMA_FFMPEG`.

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

/// What ffmpeg is to write.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    pub codec: Codec,
    /// Keep the frames' alpha (VP9 only: yuva420p).
    pub alpha: bool,
    pub size: (u32, u32),
    pub fps: f64,
}

impl Output {
    /// Output options: codec, quality, pixel format, container. yuv420p is what every player
    /// decodes.
    fn arguments(&self) -> Vec<&'static str> {
        let mut arguments = match self.codec {
            Codec::H264 => vec![
                "-c:v",
                "libx264",
                "-preset",
                "medium",
                "-crf",
                "18",
                // The index first, so a browser plays the file before it has all of it.
                "-movflags",
                "+faststart",
                "-f",
                "mp4",
            ],
            Codec::Vp9 => vec![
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
                "-f",
                "webm",
            ],
        };
        let pixels = if self.alpha && self.codec == Codec::Vp9 {
            "yuva420p"
        } else {
            "yuv420p"
        };
        arguments.extend(["-pix_fmt", pixels]);
        arguments
    }

    /// The sound's codec: what each container's players all decode.
    fn audio_arguments(&self) -> [&'static str; 4] {
        match self.codec {
            Codec::H264 => ["-c:a", "aac", "-b:a", "192k"],
            Codec::Vp9 => ["-c:a", "libopus", "-b:a", "128k"],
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
    /// Starts `ffmpeg` writing `output`'s RGBA frames to `path` (overwriting it), with the
    /// sound in the WAV file `sound` when there is one (as long as the video: `Sound::cut`).
    pub fn start(
        ffmpeg: &Path,
        output: Output,
        path: &Path,
        sound: Option<&Path>,
    ) -> Result<FfmpegSink, ExportError> {
        let (width, height) = output.size;
        let mut command = Command::new(ffmpeg);
        command
            .args(["-hide_banner", "-nostats", "-loglevel", "error"])
            .args(["-f", "rawvideo", "-pix_fmt", "rgba"])
            .arg("-video_size")
            .arg(format!("{width}x{height}"))
            .arg("-framerate")
            .arg(frame_rate(output.fps))
            .args(["-i", "pipe:0"]);
        match sound {
            Some(sound) => {
                command
                    .arg("-i")
                    .arg(sound)
                    .args(["-map", "0:v:0", "-map", "1:a:0"])
                    .args(output.audio_arguments());
            }
            None => {
                command.arg("-an");
            }
        }
        command
            .args(output.arguments())
            .arg("-y")
            .arg(path)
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

/// `writer.write_all(bytes)`, where a reader that has gone (ffmpeg failed) is an `EPIPE`
/// error rather than SIGPIPE killing the process: `kinema` restores SIGPIPE's default
/// (`kinema lint | head` ends quietly), which would otherwise end an export without its
/// error or its cleanup. SIGPIPE goes to the writing thread, so it is blocked there for the
/// write, and one it raised is taken off the pending set before unblocking.
#[cfg(unix)]
fn write_without_sigpipe(writer: &mut impl Write, bytes: &[u8]) -> std::io::Result<()> {
    // SAFETY: sigset_t is plain data that sigemptyset initialises; pthread_sigmask, sigpending
    // and sigwait only read and write the sets passed, and change this thread's mask alone,
    // which is restored before returning.
    unsafe {
        let mut sigpipe: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut sigpipe);
        libc::sigaddset(&mut sigpipe, libc::SIGPIPE);
        let mut previous: libc::sigset_t = std::mem::zeroed();
        libc::pthread_sigmask(libc::SIG_BLOCK, &sigpipe, &mut previous);
        let result = writer.write_all(bytes);
        if result
            .as_ref()
            .is_err_and(|error| error.kind() == std::io::ErrorKind::BrokenPipe)
        {
            let mut pending: libc::sigset_t = std::mem::zeroed();
            libc::sigpending(&mut pending);
            if libc::sigismember(&pending, libc::SIGPIPE) == 1 {
                let mut taken = 0;
                // Returns at once: the signal is pending.
                libc::sigwait(&sigpipe, &mut taken);
            }
        }
        libc::pthread_sigmask(libc::SIG_SETMASK, &previous, std::ptr::null_mut());
        result
    }
}

#[cfg(not(unix))]
fn write_without_sigpipe(writer: &mut impl Write, bytes: &[u8]) -> std::io::Result<()> {
    writer.write_all(bytes)
}

impl FrameSink for FfmpegSink {
    fn frame(&mut self, image: &Image) -> Result<(), ExportError> {
        debug_assert_eq!(image.pixels.len(), self.frame_bytes);
        let Some(stdin) = self.stdin.as_mut() else {
            return Err(ExportError::EncoderStopped);
        };
        match write_without_sigpipe(stdin, &image.pixels) {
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
