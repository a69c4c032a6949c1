//! `sphrs info`: what a scene resolves to.

use super::SceneArgs;
use sph_core::scene::PhaseKind;

#[derive(clap::Args, Debug)]
pub struct InfoArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

pub fn info(args: InfoArgs) -> Result<(), String> {
    let (sim, selector) = args.scene.simulation()?;
    let i = sim.info();
    let memory = sim.memory_bytes();
    if args.json {
        let mut value = serde_json::to_value(&i).expect("info serializes");
        value["memory_bytes"] = memory.into();
        if let Some(d) = selector.device() {
            value["device"] = serde_json::json!({
                "adapter": d.adapter.name,
                "device_type": d.adapter.device_type,
                "api": d.adapter.backend,
                "driver": d.adapter.driver,
                "limits": d.limit_lines().into_iter().map(|(k, v)| (k.to_owned(), serde_json::Value::from(v))).collect::<serde_json::Map<_, _>>(),
            });
        }
        outln!("{}", serde_json::to_string_pretty(&value).expect("info serializes"));
        return Ok(());
    }
    outln!("scene            {}", i.name);
    outln!("backend          {}", i.backend);
    if let Some(d) = selector.device() {
        outln!("device           {}", d.adapter);
        let limits: Vec<String> = d.limit_lines().iter().map(|(k, v)| format!("{v} {k}")).collect();
        outln!("limits           {}", limits.join(", "));
    }
    outln!(
        "memory           {:.1} MiB held by the backend, {:.0} bytes per fluid particle",
        memory as f64 / 1048576.0,
        memory as f64 / i.n_fluid.max(1) as f64
    );
    match i.n_smooth_walls {
        0 => outln!("particles        {} fluid, {} boundary", i.n_fluid, i.n_boundary),
        walls => outln!(
            "particles        {} fluid, {} boundary; {walls} solids as smooth walls (simulation.boundary = \"smooth\")",
            i.n_fluid,
            i.n_boundary
        ),
    }
    for p in &i.phases {
        let viscosity = match (p.kind, p.viscosity) {
            (PhaseKind::Solid, 0.0) => "wall friction ν = 0 (free slip)".to_string(),
            (PhaseKind::Solid, nu) => format!("wall friction ν = {nu:e} m²/s"),
            (PhaseKind::Fluid, nu) => format!("ν = {nu:e} m²/s"),
        };
        outln!(
            "  phase {:<10} {:?}: {} particles, ρ0 = {} kg/m³, m = {:.6e} kg, {viscosity}",
            p.name,
            p.kind,
            p.particles,
            p.rest_density,
            p.mass
        );
    }
    if i.removed_overlapping > 0 {
        outln!(
            "  ({} fluid particles inside solids or within 0.5Δx of a boundary particle were removed)",
            i.removed_overlapping
        );
    }
    outln!("spacing Δx       {} m", i.particle_spacing);
    outln!("support h        {} m ({:?} kernels)", i.support_radius, i.kernel);
    outln!(
        "n0 = ΣW          {:.6e} 1/m³ (Δx³·n0 = {:.4})",
        i.rest_number_density,
        i.rest_number_density * i.particle_spacing.powi(3)
    );
    outln!("prototype        {} neighbours within h", i.prototype_neighbours);
    outln!("PCISPH δ         {:.6e} (δ·Δt²/Δx² = {:.4}), the same for every phase", i.delta, i.delta_dt2_over_dx2);
    outln!("time step        {:?}, Δt = {:.4e} s, {} steps/frame, {} frames", i.time_step, i.dt, i.substeps, i.frames);
    outln!("CFL bound        {:.4e} s (v ≈ {:.3} m/s)", i.cfl_dt, i.speed_estimate);
    outln!("speed bound      {:.3} m/s", i.max_speed);
    outln!("wall guard       {}", if i.wall_guard { "on" } else { "off" });
    match &i.interaction {
        None => outln!("interaction      none (no [[interaction]] coefficient involves a fluid)"),
        Some(f) => {
            outln!(
                "interaction      {} model, k = {}, R = {:.5} m, {} prototype neighbours within R",
                f.model,
                f.ratio,
                f.radius,
                f.prototype_neighbours
            );
            outln!(
                "  discrete ratio {:.4} (γ simulated ÷ continuum estimate; {} measured at k = {:.1}–{:.1})",
                f.discrete_ratio,
                f.model,
                f.measured_k_range[0],
                f.measured_k_range[1]
            );
            for c in &f.coefficients {
                outln!("  c {:<22} {:>13.5e} ({})", format!("{}–{}", c.phases[0], c.phases[1]), c.c, c.source);
            }
        }
    }
    for p in i.phases.iter().filter(|p| p.surface_tension.is_some()) {
        outln!(
            "  γ of {:<16} {:.5} N/m (what its c means, docs/interaction.md)",
            p.name,
            p.surface_tension.unwrap_or(0.0)
        );
    }
    outln!("capacity         {} fluid particles", i.capacity);
    if let Some(note) = &i.capacity_note {
        outln!("  warning: {note}");
    }
    if let Some(note) = &i.time_step_note {
        outln!("warning: {note}");
    }
    outln!("surface          {}", i.surface_detection);
    for b in sim.body_stats() {
        let film = match (b.film_fraction, b.film_volume) {
            (Some(a), Some(v)) => format!(", film fraction a = {a:.4}, film volume {v:.4e} m³"),
            _ => String::new(),
        };
        outln!("  body {:<20} {:>8} particles, {:>7} on the surface{film}", b.name, b.particles, b.surface);
    }
    Ok(())
}
