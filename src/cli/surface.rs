//! `sphrs surface`: peels a scene's fluid layer by layer with the surface detector (the
//! paper's Fig. 6) and writes one PLY file per layer.

use super::SceneArgs;
use sph_core::io::{Snapshot, ply};
use sph_core::surface::NOT_PEELED;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct SurfaceArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Layers to peel.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=64))]
    layers: u32,
    /// Simulate this long first (s); 0 peels the initial particles.
    #[arg(long, default_value_t = 0.0)]
    time: f64,
    /// Output directory for layer_NN.ply and rest.ply (default out/<scene>/layers).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn surface(args: SurfaceArgs) -> Result<(), String> {
    if !(args.time.is_finite() && args.time >= 0.0) {
        return Err(format!("--time must be a time ≥ 0 in s, got {}", args.time));
    }
    let scene = args.scene.load()?;
    let name = scene.name.clone().unwrap_or_else(|| "scene".into());
    let detector = scene.simulation.surface.detector.name();
    let (mut sim, _) = super::start(scene, args.scene.backend())?;
    while sim.time() < args.time - 1e-9 {
        sim.advance_frame().map_err(|e| e.to_string())?;
    }
    let snap = sim.snapshot(false);
    let layers = sim.surface_layers(args.layers);
    let dir = args.out.unwrap_or_else(|| PathBuf::from("out").join(&name).join("layers"));
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    outln!("{name}: {} fluid particles at t = {:.3} s, detector {detector}", snap.len(), sim.time());
    let write = |label: &str, want: u32| -> Result<usize, String> {
        let keep: Vec<usize> = (0..snap.len()).filter(|&k| layers[k] == want).collect();
        let part = subset(&snap, &keep);
        let path = dir.join(format!("{label}.ply"));
        ply::write_ply(&path, &part).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        Ok(keep.len())
    };
    for l in 0..args.layers {
        let n = write(&format!("layer_{l:02}"), l)?;
        outln!("  layer {l:>2}: {n:>8} particles");
        if n == 0 {
            break;
        }
    }
    let rest = write("rest", NOT_PEELED)?;
    outln!("  below:    {rest:>8} particles");
    outln!("wrote {}", dir.display());
    Ok(())
}

/// The particles `keep` of `snap`, in that order.
fn subset(snap: &Snapshot, keep: &[usize]) -> Snapshot {
    Snapshot {
        time: snap.time,
        position: keep.iter().map(|&k| snap.position[k]).collect(),
        velocity: keep.iter().map(|&k| snap.velocity[k]).collect(),
        density: keep.iter().map(|&k| snap.density[k]).collect(),
        pressure: keep.iter().map(|&k| snap.pressure[k]).collect(),
        id: keep.iter().map(|&k| snap.id[k]).collect(),
        phase: keep.iter().map(|&k| snap.phase[k]).collect(),
        kind: keep.iter().map(|&k| snap.kind[k]).collect(),
        surface: keep.iter().map(|&k| snap.surface[k]).collect(),
        film: keep.iter().map(|&k| snap.film[k]).collect(),
    }
}
