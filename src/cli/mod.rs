//! Command-line interface: `sphrs run`, `sphrs info`, `sphrs wetting`, `sphrs surface`, `sphrs bench`,
//! `sphrs render`, `sphrs mesh`, `sphrs soak`.

/// `println!` for the commands' output: a closed pipe (`sphrs info … | head -1`) ends the
/// process quietly with success, any other write error (`> /dev/full`) ends it with exit code 4
/// and the error, instead of the panic `println!` gives.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::write_line(format_args!($($arg)*))
    };
}

mod bench;
mod info;
mod mesh;
mod render;
mod run;
mod soak;
mod surface;
mod wetting;

use clap::{Parser, Subcommand};
use sph_core::scene::{Override, SceneSource, Warning};
use sph_core::{BackendChoice, Scene, Simulation};
use sph_gpu::BackendSelector;
use sphrs::failure::Failure;
use std::path::PathBuf;

/// SPH fluids with versatile interface interactions (Yang et al., SCA 2016).
#[derive(Parser, Debug)]
#[command(name = "sphrs", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scene and write frames (PLY, VTK) and per-frame stats.
    Run(run::RunArgs),
    /// Print particle counts, scales and solver constants of a scene.
    Info(info::InfoArgs),
    /// Print the contact angle each wetting relation predicts for every fluid–solid pair.
    Wetting(wetting::WettingArgs),
    /// Peel a scene's fluid into surface layers (Fig. 6) and write one PLY file per layer.
    Surface(surface::SurfaceArgs),
    /// Time the stepping of a scene.
    Bench(bench::BenchArgs),
    /// Reconstruct the liquid surfaces of an earlier run's frames: one closed mesh per phase and frame.
    Mesh(mesh::MeshArgs),
    /// Render the frames of an earlier run to preview PNGs, a contact sheet and (with ffmpeg) an MP4.
    Render(render::RenderArgs),
    /// Run every shipped scene past its end (2× its duration, reduced size) and check each frame
    /// for NaN, fluid outside its container and lost or extra particles.
    Soak(soak::SoakArgs),
}

/// A scene file and `--set` overrides, shared by every subcommand.
#[derive(clap::Args, Debug)]
struct SceneArgs {
    /// Scene file (.toml or .json).
    scene: PathBuf,
    #[command(flatten)]
    options: SceneOptions,
}

/// The overrides and the backend of a scene.
#[derive(clap::Args, Debug)]
struct SceneOptions {
    /// Override a scene value, e.g. `--set simulation.particle_spacing=0.02` (repeatable).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// The backend that steps the particles: cpu, gpu (wgpu), or auto (the GPU when an
    /// adapter exists and has the scene's features, else the CPU with a notice).
    #[arg(long, value_name = "NAME", default_value = "cpu", value_parser = parse_backend)]
    backend: BackendChoice,
}

fn parse_backend(s: &str) -> Result<BackendChoice, String> {
    s.parse().map_err(|e: sph_core::BackendError| e.to_string())
}

fn parse_override(s: &str) -> Result<Override, String> {
    s.parse()
}

impl SceneOptions {
    /// Loads and validates the scene at `path` with the overrides, printing warnings to stderr.
    fn load(&self, path: &std::path::Path) -> Result<Scene, String> {
        let (scene, warnings) =
            SceneSource::from_file(path).and_then(|s| s.load(&self.overrides)).map_err(|e| e.to_string())?;
        for Warning(w) in warnings {
            eprintln!("warning: {w}");
        }
        Ok(scene)
    }
}

impl SceneArgs {
    /// Loads and validates the scene, printing warnings to stderr.
    fn load(&self) -> Result<Scene, String> {
        self.options.load(&self.scene)
    }

    /// The backend chosen.
    fn backend(&self) -> BackendChoice {
        self.options.backend
    }

    /// Loads the scene and builds it on the chosen backend.
    fn simulation(&self) -> Result<(Simulation, BackendSelector), String> {
        start(self.load()?, self.backend())
    }
}

/// One line of a command's output on stdout (see `outln!`).
pub(crate) fn write_line(line: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(line).and_then(|()| out.write_all(b"\n")) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(Failure::IO.into());
    }
}

/// `scene` on the backend `choice`, with `auto`'s notice on stderr.
pub(crate) fn start(scene: Scene, choice: BackendChoice) -> Result<(Simulation, BackendSelector), String> {
    sphrs::runner::start(scene, choice).map_err(|e| e.message)
}

/// Runs the chosen subcommand; the failure's code is the process's exit code
/// (`sphrs::failure`).
pub fn dispatch(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Run(a) => run::run(a),
        Command::Info(a) => info::info(a).map_err(Failure::input),
        Command::Wetting(a) => wetting::wetting(a).map_err(Failure::input),
        Command::Surface(a) => surface::surface(a).map_err(Failure::input),
        Command::Bench(a) => bench::bench(a),
        Command::Render(a) => render::render(a).map_err(Failure::other),
        Command::Mesh(a) => mesh::mesh(a),
        Command::Soak(a) => soak::soak(a),
    }
}
