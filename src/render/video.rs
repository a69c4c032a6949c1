//! The preview video: `ffmpeg` turns `preview/frame_NNNNN.png` into `preview.mp4` when it is
//! on PATH. A missing or failing ffmpeg is reported, never an error: the PNGs and the
//! contact sheet are the renderer's output, the video a convenience.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The video's file name, in the run directory.
pub const VIDEO_FILE: &str = "preview.mp4";

/// What became of the video.
#[derive(Clone, Debug, PartialEq)]
pub enum VideoOutcome {
    /// ffmpeg wrote it here.
    Written(PathBuf),
    /// No `ffmpeg` on PATH.
    FfmpegMissing,
    /// ffmpeg ran and failed (the end of its error output).
    Failed(String),
    /// No frames to encode.
    NoFrames,
}

impl std::fmt::Display for VideoOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VideoOutcome::Written(p) => write!(f, "wrote {}", p.display()),
            VideoOutcome::FfmpegMissing => {
                write!(
                    f,
                    "ffmpeg is not installed (not on PATH): no {VIDEO_FILE}; the PNGs and the contact sheet are written"
                )
            }
            VideoOutcome::Failed(e) => write!(f, "ffmpeg failed, no {VIDEO_FILE}: {e}"),
            VideoOutcome::NoFrames => write!(f, "no frames, no {VIDEO_FILE}"),
        }
    }
}

/// ffmpeg's arguments (run in the run directory) for the preview PNGs of `frames` (their
/// indices, ascending) at `fps` frames per second:
///
/// `-y -nostdin -loglevel error -framerate FPS -start_number FIRST -i preview/frame_%05d.png
/// -pix_fmt yuv420p -vf scale=trunc(iw/2)*2:trunc(ih/2)*2 preview.mp4`
///
/// The image sequence reader stops at the first missing number, so frames that are not
/// consecutive (`--every N`) are read by `-pattern_type glob -i preview/frame_*.png` instead.
/// yuv420p and even sides (the scale filter) are what H.264 players expect.
pub fn ffmpeg_args(fps: f32, frames: &[u64]) -> Vec<String> {
    let mut args: Vec<String> = ["-y", "-nostdin", "-loglevel", "error", "-framerate"].map(String::from).to_vec();
    args.push(format!("{fps}"));
    let consecutive = frames.windows(2).all(|w| w[1] == w[0] + 1);
    if consecutive {
        args.extend(["-start_number".into(), frames.first().copied().unwrap_or(0).to_string()]);
        args.extend(["-i".into(), "preview/frame_%05d.png".into()]);
    } else {
        args.extend(["-pattern_type", "glob", "-i", "preview/frame_*.png"].map(String::from));
    }
    args.extend(["-pix_fmt", "yuv420p", "-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2", VIDEO_FILE].map(String::from));
    args
}

/// The ffmpeg command for `run_dir`, with `program` as ffmpeg (tests pass a name that does
/// not exist).
pub fn ffmpeg_command(program: &OsStr, run_dir: &Path, fps: f32, frames: &[u64]) -> Command {
    let mut cmd = Command::new(program);
    cmd.args(ffmpeg_args(fps, frames))
        .current_dir(run_dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    cmd
}

/// Encodes the preview of `run_dir` with the `ffmpeg` on PATH.
pub fn encode_mp4(run_dir: &Path, fps: f32, frames: &[u64]) -> VideoOutcome {
    encode_mp4_with(OsStr::new("ffmpeg"), run_dir, fps, frames)
}

/// [`encode_mp4`] with another program standing in for ffmpeg.
pub fn encode_mp4_with(program: &OsStr, run_dir: &Path, fps: f32, frames: &[u64]) -> VideoOutcome {
    if frames.is_empty() {
        return VideoOutcome::NoFrames;
    }
    match ffmpeg_command(program, run_dir, fps, frames).output() {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => VideoOutcome::FfmpegMissing,
        Err(e) => VideoOutcome::Failed(format!("cannot start ffmpeg: {e}")),
        Ok(out) if out.status.success() => VideoOutcome::Written(run_dir.join(VIDEO_FILE)),
        Ok(out) => {
            let err = String::from_utf8_lossy(&out.stderr);
            let tail: Vec<&str> = err.lines().rev().take(3).collect();
            let tail: Vec<&str> = tail.into_iter().rev().collect();
            VideoOutcome::Failed(format!("{} ({})", tail.join(" / "), out.status))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn consecutive_frames_use_the_numbered_sequence() {
        let args = ffmpeg_args(50.0, &[0, 1, 2, 3]);
        let line = args.join(" ");
        assert_eq!(
            line,
            "-y -nostdin -loglevel error -framerate 50 -start_number 0 -i preview/frame_%05d.png \
             -pix_fmt yuv420p -vf scale=trunc(iw/2)*2:trunc(ih/2)*2 preview.mp4"
        );
        let cmd = ffmpeg_command(OsStr::new("ffmpeg"), Path::new("/tmp/run"), 50.0, &[0, 1, 2, 3]);
        assert_eq!(cmd.get_program(), "ffmpeg");
        assert_eq!(cmd.get_current_dir(), Some(Path::new("/tmp/run")));
        assert_eq!(cmd.get_args().count(), args.len());
        println!("ffmpeg {line}");
    }

    #[test]
    fn gaps_use_a_glob_and_a_lower_rate() {
        let line = ffmpeg_args(12.5, &[0, 4, 8]).join(" ");
        assert!(line.contains("-framerate 12.5 -pattern_type glob -i preview/frame_*.png"), "{line}");
        let line = ffmpeg_args(25.0, &[7]).join(" ");
        assert!(line.contains("-start_number 7 -i preview/frame_%05d.png"), "{line}");
    }

    #[test]
    fn a_missing_ffmpeg_is_reported_not_raised() {
        let dir = std::env::temp_dir();
        let got = encode_mp4_with(OsStr::new("sphrs-test-no-such-ffmpeg"), &dir, 50.0, &[0, 1]);
        assert_eq!(got, VideoOutcome::FfmpegMissing);
        assert!(got.to_string().contains("ffmpeg is not installed"), "{got}");
        assert_eq!(encode_mp4_with(OsStr::new("ffmpeg"), &dir, 50.0, &[]), VideoOutcome::NoFrames);
    }
}
