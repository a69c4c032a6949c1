//! `sphrs run`: step a scene frame by frame and write its output.

use super::SceneArgs;
use indicatif::{ProgressBar, ProgressStyle};
use sph_core::Simulation;
use sph_core::io::output::FrameWriter;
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
}

pub fn run(args: RunArgs) -> Result<(), String> {
    let scene = args.scene.load()?;
    let out = args
        .out
        .or_else(|| scene.output.directory.clone().map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("out").join(scene.name.as_deref().unwrap_or("scene")));
    let output = scene.output.clone();
    let mut sim = Simulation::new(scene).map_err(|e| e.to_string())?;
    let frames = args.frames.unwrap_or_else(|| sim.frame_count());
    if frames == 0 {
        return Err("--frames must be at least 1".into());
    }
    let info = sim.info();
    let mut writer = FrameWriter::create(&out, &output.formats).map_err(|e| e.to_string())?;
    writer.write_frame(0, &sim.snapshot(output.include_boundary)).map_err(|e| e.to_string())?;
    if !args.quiet {
        eprintln!(
            "{}: {} fluid + {} boundary particles, Δt = {:.3e} s, {} frames → {}",
            info.name,
            info.n_fluid,
            info.n_boundary,
            info.dt,
            frames,
            out.display()
        );
    }
    if info.removed_overlapping > 0 {
        eprintln!(
            "warning: {} fluid particles inside solids or within 0.5Δx of a boundary particle were removed",
            info.removed_overlapping
        );
    }
    let bar = if args.quiet { ProgressBar::hidden() } else { ProgressBar::new(frames) };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} frames  {elapsed_precise} (eta {eta})  {msg}")
            .expect("valid template"),
    );
    for _ in 0..frames {
        let stats = match sim.advance_frame() {
            Ok(s) => s,
            Err(e) => {
                bar.abandon();
                return Err(format!("{e}\n(frames up to {} are in {})", sim.frame(), out.display()));
            }
        };
        writer.write_frame(stats.frame, &sim.snapshot(output.include_boundary)).map_err(|e| e.to_string())?;
        writer.write_stats(&stats).map_err(|e| e.to_string())?;
        let line = format!(
            "frame {:>5}  t = {:.3} s  {} steps  {:.2} it/step  max ρ err {:.2} %  mean {:.3} %  {:.1} ms/step",
            stats.frame,
            stats.time,
            stats.steps,
            stats.avg_iterations,
            stats.max_density_error * 100.0,
            stats.mean_density_error * 100.0,
            stats.ms_per_step
        );
        bar.set_message(format!("{:.1} ms/step", stats.ms_per_step));
        if !args.quiet {
            // A hidden bar (stderr not a terminal, e.g. a CI log) drops println; print plainly.
            if bar.is_hidden() { eprintln!("{line}") } else { bar.println(line) }
        }
        bar.inc(1);
    }
    bar.finish();
    if !args.quiet {
        eprintln!("wrote {} frames to {}", frames, out.display());
    }
    Ok(())
}
