//! `sphrs run`: step a scene frame by frame and write its output.

use super::SceneArgs;
use indicatif::{ProgressBar, ProgressStyle};
use sph_core::Simulation;
use sph_core::io::Snapshot;
use sph_core::io::output::FrameWriter;
use sphrs::render::{self, Preview};
use std::path::{Path, PathBuf};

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
    // The scene as run (overrides applied), so that `sphrs render DIR` needs no other file.
    let scene_copy = out.join("scene.json");
    let json = serde_json::to_string_pretty(sim.scene()).expect("a scene serializes");
    std::fs::write(&scene_copy, json + "\n").map_err(|e| format!("{}: {e}", scene_copy.display()))?;
    let mut preview = if args.preview { Some(start_preview(&sim, &out, frames)?) } else { None };
    let snap = sim.snapshot(output.include_boundary);
    writer.write_frame(0, &snap).map_err(|e| e.to_string())?;
    if let Some(p) = &mut preview {
        preview_frame(p, &sim, 0, snap, output.include_boundary)
            .map_err(|e| format!("{e}\n(frame 0 is in {})", out.display()))?;
    }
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
    if let Some(note) = &info.capacity_note {
        eprintln!("warning: {note}");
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
        let snap = sim.snapshot(output.include_boundary);
        writer.write_frame(stats.frame, &snap).map_err(|e| e.to_string())?;
        writer.write_stats(&stats).map_err(|e| e.to_string())?;
        if let Some(p) = &mut preview
            && let Err(e) = preview_frame(p, &sim, stats.frame, snap, output.include_boundary)
        {
            bar.abandon();
            return Err(format!("{e}\n(frames up to {} are in {})", stats.frame, out.display()));
        }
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
    if let Some(p) = preview {
        let summary = p.finish(sim.scene().simulation.fps).map_err(|e| e.to_string())?;
        super::render::report(&summary, &out, args.quiet);
    }
    Ok(())
}

/// The previews of this run, with the scene's `[camera]` (or the automatic one).
fn start_preview(sim: &Simulation, out: &Path, frames: u64) -> Result<Preview, String> {
    let settings = sim.scene().camera.clone().unwrap_or_default();
    let (camera, style) = render::setup(Some(sim.scene()), &settings, None).map_err(|e| e.to_string())?;
    Preview::create(out, camera, style, frames as usize + 1).map_err(|e| e.to_string())
}

/// Renders frame `index`. The preview shows boundary particles (unless the camera hides
/// them) even when the frames leave them out, so it takes its own snapshot then.
fn preview_frame(
    preview: &mut Preview,
    sim: &Simulation,
    index: u64,
    written: Snapshot,
    frames_have_boundary: bool,
) -> Result<(), String> {
    let snap = if preview.style().show_boundary && !frames_have_boundary { sim.snapshot(true) } else { written };
    preview.add(index, &snap).map_err(|e| format!("preview of frame {index}: {e}"))?;
    Ok(())
}
