//! `sphrs render DIR`: preview images of the frames an earlier `sphrs run` wrote.

use sph_core::Scene;
use sph_core::scene::{CameraSettings, ColourBy, SceneSource};
use sphrs::render::preview::{self, PreviewSummary};
use sphrs::render::{self, Preview, RenderError, Rendered};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// Output directory of `sphrs run` (its frames/frame_NNNNN.ply are rendered).
    dir: PathBuf,
    /// Scene for the camera, colours and particle size (default: DIR/scene.toml, else
    /// DIR/scene.json, which `sphrs run` writes; without one, an automatic camera).
    #[arg(long)]
    scene: Option<PathBuf>,
    #[command(flatten)]
    view: ViewArgs,
    /// Render every Nth frame.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
    /// No per-frame lines.
    #[arg(long)]
    quiet: bool,
    /// Draw the fluid as its reconstructed liquid surfaces (one per phase, bubble films
    /// translucent) instead of particle spheres; the --mesh-* options set the reconstruction.
    #[arg(long)]
    mesh: bool,
    #[command(flatten)]
    mesh_options: super::mesh::MeshOptions,
}

/// Command-line changes to the scene's `[camera]`.
#[derive(clap::Args, Debug)]
struct ViewArgs {
    /// Colour by phase, density, pressure, speed, surface or film.
    #[arg(long, value_name = "X", value_parser = parse_colour_by)]
    colour_by: Option<ColourBy>,
    /// Fixed attribute range, e.g. `--colour-range 990,1010` (default: the frame's range).
    #[arg(long, value_name = "LO,HI", value_parser = parse_range)]
    colour_range: Option<[f32; 2]>,
    /// Image width in pixels.
    #[arg(long, value_parser = clap::value_parser!(u32).range(16..=8192))]
    width: Option<u32>,
    /// Image height in pixels.
    #[arg(long, value_parser = clap::value_parser!(u32).range(16..=8192))]
    height: Option<u32>,
    /// Leave boundary (solid) particles out.
    #[arg(long)]
    hide_boundary: bool,
}

fn parse_colour_by(s: &str) -> Result<ColourBy, String> {
    s.parse()
}

fn parse_range(s: &str) -> Result<[f32; 2], String> {
    let bad = || format!("expected LO,HI with finite LO < HI (e.g. 990,1010), got `{s}`");
    let (lo, hi) = s.split_once(',').ok_or_else(bad)?;
    let lo: f32 = lo.trim().parse().map_err(|_| bad())?;
    let hi: f32 = hi.trim().parse().map_err(|_| bad())?;
    if lo.is_finite() && hi.is_finite() && lo < hi { Ok([lo, hi]) } else { Err(bad()) }
}

impl ViewArgs {
    fn apply(&self, camera: &mut CameraSettings) {
        if let Some(c) = self.colour_by {
            camera.colour_by = c;
        }
        if self.colour_range.is_some() {
            camera.colour_range = self.colour_range;
        }
        if let Some(w) = self.width {
            camera.width = w;
        }
        if let Some(h) = self.height {
            camera.height = h;
        }
        if self.hide_boundary {
            camera.show_boundary = false;
        }
    }
}

/// The scene `--scene` names, else the one the run left in `dir`, else none.
fn find_scene(explicit: Option<&Path>, dir: &Path) -> Result<Option<Scene>, String> {
    let path = match explicit {
        Some(p) => p.to_path_buf(),
        None => match ["scene.toml", "scene.json"].iter().map(|n| dir.join(n)).find(|p| p.is_file()) {
            Some(p) => p,
            None => return Ok(None),
        },
    };
    // Warnings concern the simulation, not the preview: a render does not repeat them.
    let (scene, _warnings) = SceneSource::from_file(&path).and_then(|s| s.load(&[])).map_err(|e| e.to_string())?;
    Ok(Some(scene))
}

/// One per-frame line.
fn frame_line(index: u64, time: f64, frame: &Rendered, ms: f64) -> String {
    format!(
        "preview {index:>5}  t = {time:.3} s  {} particles in view  {:.1} % covered  {ms:.0} ms",
        frame.particles_in_view,
        frame.coverage() * 100.0
    )
}

/// The closing lines: where the previews went and what became of the video.
pub(super) fn report(summary: &PreviewSummary, dir: &Path, quiet: bool) {
    sphrs::runner::report_preview(summary, dir, quiet)
}

pub fn render(args: RenderArgs) -> Result<(), String> {
    let frames = preview::list_frames(&args.dir).map_err(|e| e.to_string())?;
    let scene = find_scene(args.scene.as_deref(), &args.dir)?;
    let mut settings = scene.as_ref().and_then(|s| s.camera.clone()).unwrap_or_default();
    args.view.apply(&mut settings);
    let picked: Vec<&(u64, PathBuf)> = frames.iter().step_by(args.every as usize).collect();
    let first = preview::read_frame(&picked[0].1).map_err(|e| e.to_string())?;
    let (camera, mut style) = render::setup(scene.as_ref(), &settings, Some(&first)).map_err(|e| e.to_string())?;
    if args.mesh {
        let Some(scene) = &scene else {
            return Err(format!(
                "--mesh needs the run's scene (its spacing and phases): give --scene, or keep scene.json in {}",
                args.dir.display()
            ));
        };
        let settings = args.mesh_options.output().settings(scene.simulation.particle_spacing);
        style.surfaces = Some(render::SurfaceStyle::of_scene(scene, settings));
    }
    if scene.is_none() && !args.quiet {
        eprintln!(
            "no scene (give --scene, or keep the run's scene.json in {}): automatic camera on the particles, \
             particle size {:.4} m from their spacing",
            args.dir.display(),
            2.0 * style.radius
        );
    }
    let mut preview = Preview::create(&args.dir, camera, style, picked.len()).map_err(|e| e.to_string())?;
    let mut first = Some(first);
    let mut times = (f64::NAN, f64::NAN);
    for (k, (index, path)) in picked.iter().enumerate() {
        let snap = match first.take() {
            Some(s) => s,
            None => preview::read_frame(path).map_err(|e| e.to_string())?,
        };
        let start = Instant::now();
        let frame = preview
            .add(*index, &snap)
            .map_err(|e| RenderError::Frame { path: path.display().to_string(), error: Box::new(e) }.to_string())?;
        if k == 0 {
            times.0 = snap.time;
        }
        times.1 = snap.time;
        if !args.quiet {
            eprintln!("{}", frame_line(*index, snap.time, &frame, start.elapsed().as_secs_f64() * 1e3));
        }
    }
    // The scene's frame rate over the stride; without a scene, the frames' own spacing in time.
    let fps = match &scene {
        Some(s) => s.simulation.fps / args.every as f32,
        None if picked.len() > 1 => ((picked.len() - 1) as f64 / (times.1 - times.0)) as f32,
        None => 25.0,
    };
    let summary = preview.finish(fps).map_err(|e| e.to_string())?;
    report(&summary, &args.dir, args.quiet);
    Ok(())
}
