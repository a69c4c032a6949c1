//! `sphrs mesh DIR`: the liquid surfaces of an earlier run's frames, one closed triangle mesh
//! per fluid phase and frame in DIR/meshes/ (sphrs::surfaces, sph_mesh).

use indicatif::{ProgressBar, ProgressStyle};
use sph_core::scene::SceneSource;
use sph_mesh::MeshFormat;
use sphrs::failure::Failure;
use sphrs::render::preview::{list_frames, read_frame};
use sphrs::surfaces::{MESH_DIR, MeshOutput};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct MeshArgs {
    /// Output directory of `sphrs run` (its frames/frame_NNNNN.ply and scene.json are read).
    dir: PathBuf,
    #[command(flatten)]
    settings: MeshOptions,
    /// Mesh every Nth frame.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
    /// No progress bar and no per-frame lines.
    #[arg(long)]
    quiet: bool,
}

/// How surfaces are reconstructed and written (shared with `sphrs run --mesh`).
#[derive(clap::Args, Debug, Clone)]
pub struct MeshOptions {
    /// Mesh file format: ply (binary, with normals) or obj.
    #[arg(long = "mesh-format", value_name = "FORMAT", default_value = "ply", value_parser = parse_format)]
    pub format: MeshFormat,
    /// Kernel support in particle radii (r = 0.62 Δx, the radius of a sphere of volume Δx³).
    #[arg(long = "mesh-support", value_name = "RADII", default_value_t = 4.0)]
    pub support: f32,
    /// Marching-cubes cell edge in particle radii (smaller: finer and slower).
    #[arg(long = "mesh-cube-size", value_name = "RADII", default_value_t = 0.5)]
    pub cube_size: f32,
    /// Iso-surface as a fraction of the rest density.
    #[arg(long = "mesh-iso", value_name = "FRACTION", default_value_t = 0.6)]
    pub iso_threshold: f32,
}

impl MeshOptions {
    /// What these options ask for.
    pub fn output(&self) -> MeshOutput {
        MeshOutput {
            format: self.format,
            support: self.support,
            cube_size: self.cube_size,
            iso_threshold: self.iso_threshold,
        }
    }
}

fn parse_format(s: &str) -> Result<MeshFormat, String> {
    MeshFormat::parse(s).ok_or_else(|| format!("unknown mesh format `{s}`: give ply or obj"))
}

pub fn mesh(args: MeshArgs) -> Result<(), Failure> {
    let scene_path = args.dir.join("scene.json");
    if !scene_path.is_file() {
        return Err(Failure::input(format!(
            "{} is not the directory of a run: it has no scene.json (give the --out directory of an earlier `sphrs run`)",
            args.dir.display()
        )));
    }
    let (scene, _) = SceneSource::from_file(&scene_path).and_then(|s| s.load(&[]))?;
    let frames = list_frames(&args.dir).map_err(|e| Failure::input(e.to_string()))?;
    let frames: Vec<_> = frames.into_iter().filter(|(k, _)| k % args.every == 0).collect();
    // The command owns DIR/meshes: an earlier meshing's files go, so the folder holds one set.
    let folder = args.dir.join(MESH_DIR);
    if let Ok(entries) = std::fs::read_dir(&folder) {
        for e in entries.flatten().filter(|e| e.file_name().to_string_lossy().starts_with("frame_")) {
            std::fs::remove_file(e.path())
                .map_err(|err| Failure::io(format!("cannot remove {}: {err}", e.path().display())))?;
        }
    }
    let writer = args.settings.output().writer(&args.dir, &scene).map_err(Failure::input)?;
    let bar = if args.quiet { ProgressBar::hidden() } else { ProgressBar::new(frames.len() as u64) };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} frames meshed  {elapsed_precise} (eta {eta})  {msg}")
            .expect("valid template"),
    );
    let started = Instant::now();
    let (mut surfaces, mut triangles, mut last) = (0usize, 0usize, Vec::new());
    for (index, path) in &frames {
        let snap = read_frame(path).map_err(|e| Failure::input(e.to_string()))?;
        let (_, written) = writer.write_frame(*index, &snap).map_err(Failure::io)?;
        surfaces += written.len();
        triangles += written.iter().map(|w| w.triangles).sum::<usize>();
        bar.set_message(format!("{} triangles in frame {index}", written.iter().map(|w| w.triangles).sum::<usize>()));
        bar.inc(1);
        last = written;
    }
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    let dx3 = (scene.simulation.particle_spacing as f64).powi(3);
    outln!(
        "meshed {} frames: {surfaces} surfaces, {triangles} triangles, {:.0} ms per frame → {}",
        frames.len(),
        seconds * 1e3 / frames.len().max(1) as f64,
        folder.display()
    );
    for w in &last {
        outln!(
            "  last frame, {}: {} particles, {} triangles, volume {:.4e} m³ = {:.3} × N·Δx³",
            w.phase,
            w.particles,
            w.triangles,
            w.volume,
            w.volume / (w.particles as f64 * dx3)
        );
    }
    Ok(())
}
