//! `sphrs run`: step a scene frame by frame and write its output (the loop is
//! [`sphrs::runner`]).

use super::SceneArgs;
use sphrs::failure::Failure;
use sphrs::runner::{RunOptions, run_scene};
use std::path::PathBuf;
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Output directory (default: the scene's output.directory, else out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Number of frames (default: duration × fps).
    #[arg(long)]
    frames: Option<u64>,
    /// No progress bar and no per-frame lines.
    #[arg(long)]
    quiet: bool,
    /// Also render each frame to DIR/preview/ (PNG), and at the end a contact sheet and, with
    /// ffmpeg, DIR/preview.mp4 (camera and colours from the scene's [camera]).
    #[arg(long)]
    preview: bool,
    /// Replace the output of an earlier run in the output directory (its frames, series, stats
    /// and previews; nothing else). Without it such a directory is refused, so runs never mix.
    #[arg(long)]
    overwrite: bool,
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    let scene = args.scene.load().map_err(Failure::input)?;
    let options = RunOptions {
        out: args.out,
        frames: args.frames,
        quiet: args.quiet,
        preview: args.preview,
        backend: args.scene.backend,
        overwrite: args.overwrite,
    };
    run_scene(scene, &options).map(|_| ())
}
