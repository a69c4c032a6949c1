//! `sphrs run`: step a scene frame by frame and write its output, or continue a run from its
//! checkpoint (the loop is [`sphrs::runner`]).

use super::SceneOptions;
use sphrs::failure::Failure;
use sphrs::runner::{RunOptions, resume_run, run_scene};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// Scene file (.toml or .json); with --resume optional (the checkpoint holds its scene), and
    /// when given, the checkpoint must be of it.
    #[arg(required_unless_present = "resume")]
    scene: Option<PathBuf>,
    #[command(flatten)]
    options: SceneOptions,
    /// Output directory (default: the scene's output.directory, else out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Number of frames (default: duration × fps); with --resume, the frame to run to.
    #[arg(long)]
    frames: Option<u64>,
    /// No progress bar and no per-frame lines.
    #[arg(long)]
    quiet: bool,
    /// Also render each frame to DIR/preview/ (PNG), and at the end a contact sheet and, with
    /// ffmpeg, DIR/preview.mp4 (camera and colours from the scene's [camera]).
    #[arg(long)]
    preview: bool,
    /// Replace the output of an earlier run in the output directory (its frames, series, stats,
    /// previews and checkpoint; nothing else). Without it such a directory is refused, so runs
    /// never mix.
    #[arg(long)]
    overwrite: bool,
    /// Write DIR/checkpoint.sphrs every N frames and after the last (SIGINT/SIGTERM write one
    /// too), so that `--resume DIR` can continue the run.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    checkpoint_every: Option<u64>,
    /// Also reconstruct each frame's liquid surfaces into DIR/meshes/ (one closed mesh per phase;
    /// the --mesh-* options as for `sphrs mesh`).
    #[arg(long)]
    mesh: bool,
    #[command(flatten)]
    mesh_options: super::mesh::MeshOptions,
    /// Continue the run in DIR from its checkpoint, bit for bit as if it had not stopped (on the
    /// backend that wrote it); frames after the checkpoint are replaced.
    #[arg(long, value_name = "DIR")]
    resume: Option<PathBuf>,
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    let options = RunOptions {
        out: args.out,
        frames: args.frames,
        quiet: args.quiet,
        preview: args.preview,
        backend: args.options.backend,
        overwrite: args.overwrite,
        checkpoint_every: args.checkpoint_every,
        mesh: args.mesh.then(|| args.mesh_options.output()),
    };
    let scene = match &args.scene {
        Some(path) => Some(args.options.load(path).map_err(Failure::input)?),
        None if !args.options.overrides.is_empty() => {
            return Err(Failure::input(
                "--set needs the scene file it changes: a resumed run continues its checkpoint's scene as it was",
            ));
        }
        None => None,
    };
    match (args.resume, scene) {
        (Some(dir), scene) => resume_run(&dir, scene, &options),
        (None, Some(scene)) => run_scene(scene, &options),
        (None, None) => unreachable!("clap requires a scene without --resume"),
    }
    .map(|_| ())
}
