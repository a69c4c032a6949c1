//! Running a scene to its end: frames, stats, previews and progress. The `sphrs run` command
//! and the paper-scene examples (`cargo run --release --example egg`) share this loop.

use crate::failure::Failure;
use crate::render::preview::PreviewSummary;
use crate::render::{self, Preview, preview};
use crate::surfaces::{MeshOutput, SurfaceWriter};
use indicatif::{ProgressBar, ProgressStyle};
use sph_core::Simulation;
use sph_core::checkpoint::{self, Checkpoint};
use sph_core::io::Snapshot;
use sph_core::io::output::{FrameWriter, RunDirectory};
use sph_core::io::write_atomically;
use sph_core::scene::{Override, Scene, SceneSource, Warning};
use std::path::{Path, PathBuf};

/// How a run writes and reports.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Output directory (default: the scene's output.directory, else out/<scene name>).
    pub out: Option<PathBuf>,
    /// Number of frames (default: duration × fps).
    pub frames: Option<u64>,
    /// No progress bar and no per-frame lines.
    pub quiet: bool,
    /// Render each frame to DIR/preview/, a contact sheet and (with ffmpeg) a video.
    pub preview: bool,
    /// The backend that steps the particles.
    pub backend: sph_core::BackendChoice,
    /// Replace the output of an earlier run in the directory (else such a directory is
    /// refused, so that two runs never mix their frames).
    pub overwrite: bool,
    /// Write a checkpoint every this many frames (and after the last), to resume from.
    pub checkpoint_every: Option<u64>,
    /// Also write each frame's liquid surfaces to DIR/meshes/.
    pub mesh: Option<MeshOutput>,
}

/// What a finished run produced.
#[derive(Debug)]
pub struct RunSummary {
    /// Where the frames are.
    pub out: PathBuf,
    /// Frames this run wrote after its first (frame 0, or the checkpoint's frame).
    pub frames: u64,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock seconds of the stepping alone, and per frame in ms.
    pub seconds: f64,
    /// The previews, when asked for.
    pub preview: Option<PreviewSummary>,
}

/// Loads a scene file with overrides, printing its validation warnings to stderr.
pub fn load_scene(path: &Path, overrides: &[Override]) -> Result<Scene, Failure> {
    let (scene, warnings) = SceneSource::from_file(path).and_then(|s| s.load(overrides))?;
    for Warning(w) in warnings {
        eprintln!("warning: {w}");
    }
    Ok(scene)
}

/// `scene` on the backend `choice` (`sph_gpu::start`), with `auto`'s notice on stderr.
pub fn start(scene: Scene, choice: sph_core::BackendChoice) -> Result<(Simulation, sph_gpu::BackendSelector), Failure> {
    let (sim, selector) = sph_gpu::start(scene, choice)?;
    if let Some(notice) = selector.notice() {
        eprintln!("{notice}");
    }
    Ok((sim, selector))
}

/// Runs a validated scene and writes its frames (PLY/VTK, stats.jsonl, scene.json, checkpoints
/// when asked and, when asked, previews).
pub fn run_scene(scene: Scene, options: &RunOptions) -> Result<RunSummary, Failure> {
    let out = options
        .out
        .clone()
        .or_else(|| scene.output.directory.clone().map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("out").join(scene.name.as_deref().unwrap_or("scene")));
    let output = scene.output.clone();
    let earlier = RunDirectory::scan(&out);
    if earlier.holds_a_run() {
        if !options.overwrite {
            return Err(Failure::input(format!(
                "{} holds another run's output ({} files, e.g. {}): pass --overwrite to replace it, --resume {} to \
                 continue it from its checkpoint, or choose another --out",
                out.display(),
                earlier.files.len(),
                earlier.files[0].display(),
                out.display()
            )));
        }
        earlier.clear()?;
    }
    let (sim, _) = start(scene, options.backend)?;
    let frames = options.frames.unwrap_or_else(|| sim.frame_count());
    if frames == 0 {
        return Err(Failure::input("--frames must be at least 1"));
    }
    let mut writer = FrameWriter::create(&out, &output.formats)?;
    // The scene as run (overrides applied), so that `sphrs render DIR` needs no other file.
    let scene_copy = out.join("scene.json");
    let json = serde_json::to_string_pretty(sim.scene()).expect("a scene serializes");
    write_atomically(&scene_copy, |p| std::fs::write(p, json + "\n"))
        .map_err(|e| Failure::io(format!("cannot write {}: {e}", scene_copy.display())))?;
    let mut preview = if options.preview {
        Some(start_preview(&sim, &out, frames, options.mesh.as_ref()).map_err(Failure::input)?)
    } else {
        None
    };
    let surfaces = options.mesh.map(|m| m.writer(&out, sim.scene())).transpose().map_err(Failure::input)?;
    let snap = sim.snapshot(output.include_boundary);
    writer.write_frame(0, &snap)?;
    if let Some(s) = &surfaces {
        s.write_frame(0, &snap).map_err(Failure::io)?;
    }
    if let Some(p) = &mut preview {
        preview_frame(p, &sim, 0, snap, output.include_boundary)
            .map_err(|e| Failure::io(format!("{e}\n(frame 0 is in {})", out.display())))?;
    }
    let info = sim.info();
    if !options.quiet {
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
    if let Some(note) = &info.time_step_note {
        eprintln!("warning: {note}");
    }
    if info.removed_overlapping > 0 {
        eprintln!(
            "warning: {} fluid particles inside solids or within 0.5Δx of a boundary particle were removed",
            info.removed_overlapping
        );
    }
    drive(
        sim,
        Output { dir: out, writer, preview, surfaces, include_boundary: output.include_boundary },
        frames,
        options,
    )
}

/// Continues the run in `dir` from its checkpoint (`sphrs run --resume DIR`) to `--frames` or
/// the scene's end. With `scene` (a scene file given with --resume) the checkpoint must be of
/// that scene. The frames, series and stats written after the checkpoint are replaced, so the
/// directory ends as an uninterrupted run would have left it.
pub fn resume_run(dir: &Path, scene: Option<Scene>, options: &RunOptions) -> Result<RunSummary, Failure> {
    let refused = |what: &str| Failure::input(format!("--resume continues {}: {what}", dir.display()));
    if options.out.is_some() {
        return Err(refused("it writes there, so --out cannot be given"));
    }
    if options.overwrite {
        return Err(refused("--overwrite would delete the run it continues"));
    }
    if options.preview {
        return Err(refused(&format!(
            "--preview cannot be resumed; render the whole run afterwards with `sphrs render {}`",
            dir.display()
        )));
    }
    let path = dir.join(checkpoint::FILE_NAME);
    if !path.exists() {
        let hint = if dir.is_dir() {
            "the run in it was not run with --checkpoint-every N; rerun it with --overwrite"
        } else {
            "no such directory"
        };
        return Err(Failure::input(format!("no checkpoint to resume: {} does not exist ({hint})", path.display())));
    }
    let checkpoint = Checkpoint::read(&path).map_err(|e| Failure::input(e.to_string()))?;
    if let Some(scene) = &scene
        && let Some(difference) = checkpoint.scene_difference(scene)
    {
        return Err(Failure::input(format!(
            "the checkpoint {} is of another scene than the one given: {difference}; resume without a scene file \
             to continue the checkpoint's own",
            path.display()
        )));
    }
    if checkpoint.written_by() != checkpoint::WRITTEN_BY {
        eprintln!(
            "warning: the checkpoint was written by sphrs {} and is resumed by {}: the run goes on, but not \
             necessarily bit for bit as the old version would have",
            checkpoint.written_by(),
            checkpoint::WRITTEN_BY
        );
    }
    let (frame, time, backend) = (checkpoint.frame(), checkpoint.time(), checkpoint.backend().to_owned());
    let formats = checkpoint.scene().output.formats.clone();
    let include_boundary = checkpoint.scene().output.include_boundary;
    let (sim, _) = sph_gpu::resume(checkpoint, options.backend)?;
    if sim.backend().name() != backend {
        eprintln!(
            "warning: the checkpoint was written by the {backend} backend and continues on the {}: the frames after \
             it differ from an uninterrupted run by rounding",
            sim.backend().name()
        );
    }
    let frames = options.frames.unwrap_or_else(|| sim.frame_count());
    if frames <= frame {
        let message = format!("the checkpoint is at frame {frame}, and the run has {frames} frames: nothing to do");
        if !options.quiet {
            eprintln!("{message}");
        }
        return Ok(RunSummary { out: dir.to_owned(), frames: 0, steps: sim.steps(), seconds: 0.0, preview: None });
    }
    let writer = FrameWriter::resume(dir, &formats, frame)?;
    let surfaces = options.mesh.map(|m| m.writer(dir, sim.scene())).transpose().map_err(Failure::input)?;
    if !options.quiet {
        eprintln!(
            "{}: resuming at frame {frame} (t = {time:.4} s, step {}) from {}, {} frames to go",
            sim.info().name,
            sim.steps(),
            path.display(),
            frames - frame
        );
    }
    drive(sim, Output { dir: dir.to_owned(), writer, preview: None, surfaces, include_boundary }, frames, options)
}

/// Where a run's frames go.
struct Output {
    dir: PathBuf,
    writer: FrameWriter,
    preview: Option<Preview>,
    surfaces: Option<SurfaceWriter>,
    include_boundary: bool,
}

impl Output {
    /// Writes the checkpoint of `sim` into the run directory.
    fn checkpoint(&self, sim: &Simulation) -> Result<PathBuf, Failure> {
        let path = self.dir.join(checkpoint::FILE_NAME);
        sim.save_checkpoint(&path)?;
        Ok(path)
    }
}

/// Steps `sim` from its frame to `frames`, writing each frame, a checkpoint every
/// `--checkpoint-every` frames (and at the start and the end), and stopping with a checkpoint after the
/// frame a SIGINT/SIGTERM arrives in.
fn drive(mut sim: Simulation, mut out: Output, frames: u64, options: &RunOptions) -> Result<RunSummary, Failure> {
    let first = sim.frame();
    let signals = crate::signals::install();
    if !signals && !options.quiet {
        eprintln!("warning: another signal handler is installed: Ctrl-C will stop the run without a checkpoint");
    }
    let bar = if options.quiet { ProgressBar::hidden() } else { ProgressBar::new(frames) };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} frames  {elapsed_precise} (eta {eta})  {msg}")
            .expect("valid template"),
    );
    bar.set_position(first);
    // A checkpoint of the initial state, so that a run stopped before its first interval
    // resumes too.
    if options.checkpoint_every.is_some() && first == 0 {
        out.checkpoint(&sim)?;
    }
    let mut stepping = 0.0;
    while sim.frame() < frames {
        let started = std::time::Instant::now();
        let stats = sim.advance_frame();
        stepping += started.elapsed().as_secs_f64();
        let stats = match stats {
            Ok(s) => s,
            Err(e) => {
                bar.abandon();
                return Err(Failure::from(e).with_note(format!(
                    "(frames up to {} are in {})",
                    sim.frame(),
                    out.dir.display()
                )));
            }
        };
        let snap = sim.snapshot(out.include_boundary);
        out.writer.write_frame(stats.frame, &snap)?;
        if let Some(s) = &out.surfaces {
            s.write_frame(stats.frame, &snap).map_err(Failure::io)?;
        }
        out.writer.write_stats(&stats)?;
        if let Some(p) = &mut out.preview
            && let Err(e) = preview_frame(p, &sim, stats.frame, snap, out.include_boundary)
        {
            bar.abandon();
            return Err(Failure::io(format!("{e}\n(frames up to {} are in {})", stats.frame, out.dir.display())));
        }
        let due = options.checkpoint_every.is_some_and(|every| stats.frame % every == 0 || stats.frame == frames);
        if due {
            out.checkpoint(&sim)?;
        }
        if crate::signals::stop_requested() {
            bar.abandon();
            let path = if due { out.dir.join(checkpoint::FILE_NAME) } else { out.checkpoint(&sim)? };
            return Err(Failure {
                code: Failure::INTERRUPTED,
                message: format!(
                    "interrupted after frame {} (t = {:.4} s); its checkpoint is {}: continue with `sphrs run --resume {}`",
                    stats.frame,
                    stats.time,
                    path.display(),
                    out.dir.display()
                ),
            });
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
        if !options.quiet {
            // A hidden bar (stderr not a terminal, e.g. a CI log) drops println; print plainly.
            if bar.is_hidden() { eprintln!("{line}") } else { bar.println(line) }
        }
        bar.inc(1);
    }
    bar.finish();
    let written = frames - first;
    if !options.quiet {
        // Frame 0 is the initial state, written before the first step.
        let range = if first == 0 {
            format!("{} frames (0–{frames})", frames + 1)
        } else {
            format!("frames {}–{frames}", first + 1)
        };
        eprintln!("wrote {range} to {}", out.dir.display());
    }
    let preview = match out.preview {
        Some(p) => {
            let summary = p.finish(sim.scene().simulation.fps).map_err(|e| Failure::io(e.to_string()))?;
            report_preview(&summary, &out.dir, options.quiet);
            Some(summary)
        }
        None => None,
    };
    Ok(RunSummary { out: out.dir, frames: written, steps: sim.steps(), seconds: stepping, preview })
}

/// The closing lines: where the previews went and what became of the video.
pub fn report_preview(summary: &PreviewSummary, dir: &Path, quiet: bool) {
    if !quiet {
        let sheet = summary.sheet.as_ref().map(|p| format!(", contact sheet {}", p.display())).unwrap_or_default();
        eprintln!("wrote {} preview frames to {}{sheet}", summary.frames, dir.join(preview::PREVIEW_DIR).display());
    }
    // One line, even when quiet: whether there is a video is part of the result.
    eprintln!("video: {}", summary.video);
}

/// The previews of this run, with the scene's `[camera]` (or the automatic one); with `mesh`,
/// the fluid drawn as its surfaces.
fn start_preview(sim: &Simulation, out: &Path, frames: u64, mesh: Option<&MeshOutput>) -> Result<Preview, String> {
    let scene = sim.scene();
    let settings = scene.camera.clone().unwrap_or_default();
    let (camera, mut style) = render::setup(Some(scene), &settings, None).map_err(|e| e.to_string())?;
    style.surfaces = mesh.map(|m| render::SurfaceStyle::of_scene(scene, m.settings(scene.simulation.particle_spacing)));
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

/// The command line of a paper-scene example: `cargo run --release --example NAME -- [--full]
/// [--set KEY=VALUE]... [--out DIR] [--frames N] [--no-preview] [--mesh] [--quiet]`.
///
/// The example runs `scenes/NAME.toml` with its reduced overrides from
/// [`crate::paper::PAPER_SCENES`] (a resolution that finishes in minutes on two cores) unless
/// `--full` is given (its overrides for Table 1's particle count), writes frames and previews
/// under out/NAME/ and prints the measured cost per frame.
pub fn example_main(name: &str) -> std::process::ExitCode {
    let scene = crate::paper::paper_scene(name);
    let (reduced, full) = scene.map_or((&[][..], &[][..]), |s| (s.reduced, s.full));
    match example(name, [reduced, full], std::env::args().skip(1).collect()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(e.code)
        }
    }
}

/// `sizes`: the reduced size's overrides and Table 1's.
fn example(name: &str, sizes: [&[&str]; 2], args: Vec<String>) -> Result<(), Failure> {
    let [reduced, table1] = sizes;
    let show = |overrides: &[&str]| if overrides.is_empty() { "as written".into() } else { overrides.join(", ") };
    let usage = format!(
        "usage: cargo run --release --example {name} -- [--full] [--set KEY=VALUE]... [--out DIR] [--frames N] \
         [--no-preview] [--mesh] [--quiet]\n  default: the reduced size ({}); --full: Table 1's particle count \
         ({}, scenes/{name}.toml); --mesh: liquid surfaces in DIR/meshes and in the previews",
        show(reduced),
        show(table1)
    );
    // An example owns its output directory: a rerun replaces its earlier frames.
    let (mut full, mut sets, mut options) =
        (false, Vec::new(), RunOptions { preview: true, overwrite: true, ..Default::default() });
    let mut it = args.into_iter();
    while let Some(arg) = it.next() {
        let mut value = |flag: &str| it.next().ok_or_else(|| Failure::input(format!("{flag} needs a value\n{usage}")));
        match arg.as_str() {
            "--full" => full = true,
            "--set" => sets.push(value("--set")?),
            "--out" => options.out = Some(PathBuf::from(value("--out")?)),
            "--frames" => {
                let v = value("--frames")?;
                options.frames =
                    Some(v.parse().map_err(|_| Failure::input(format!("--frames takes a whole number, got `{v}`")))?);
            }
            "--no-preview" => options.preview = false,
            "--mesh" => options.mesh = Some(MeshOutput::default()),
            "--quiet" => options.quiet = true,
            "-h" | "--help" => {
                println!("{usage}");
                return Ok(());
            }
            other => return Err(Failure::input(format!("unknown argument `{other}`\n{usage}"))),
        }
    }
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(format!("{name}.toml"));
    let size: &[&str] = if full { table1 } else { reduced };
    let overrides = size
        .iter()
        .map(|s| s.to_string())
        .chain(sets)
        .map(|s| s.parse::<Override>().map_err(|e| Failure::input(format!("--set: {e}"))))
        .collect::<Result<Vec<_>, _>>()?;
    let scene = load_scene(&path, &overrides)?;
    let fps = scene.simulation.fps as f64;
    options.out.get_or_insert_with(|| PathBuf::from("out").join(name));
    let summary = run_scene(scene, &options)?;
    let per_frame = summary.seconds * 1e3 / summary.frames as f64;
    eprintln!(
        "{name} ({}): {} frames, {:.1} steps/frame, {per_frame:.1} ms/frame ({:.2}× real time at {fps} fps) → {}",
        if full {
            "Table 1's size"
        } else if reduced.is_empty() {
            "the scene as written"
        } else {
            "reduced size"
        },
        summary.frames,
        summary.steps as f64 / summary.frames as f64,
        per_frame / (1e3 / fps),
        summary.out.display()
    );
    Ok(())
}
