//! `sphrs bench`: wall-clock timing of the stepping alone (scene building and warm-up
//! excluded), in the figures the SPlisHSPlasH peer harness prints.

use super::SceneArgs;
use serde::Serialize;
use sphrs::failure::Failure;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Timed steps.
    #[arg(long, default_value_t = 100)]
    steps: u32,
    /// Untimed steps first.
    #[arg(long, default_value_t = 10)]
    warmup: u32,
    /// Worker threads (default: rayon's, i.e. the number of cores or RAYON_NUM_THREADS).
    #[arg(long)]
    threads: Option<usize>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct BenchReport {
    scene: String,
    backend: String,
    /// The GPU's name, kind and driver (GPU runs).
    adapter: Option<String>,
    n_fluid: usize,
    n_boundary: usize,
    steps: u32,
    dt: f32,
    ms_per_step: f64,
    ns_per_particle_step: f64,
    avg_iterations: f64,
    max_iterations: u32,
    max_density_error: f32,
    threads: usize,
    neighbours_ms: f64,
    surface_ms: f64,
    non_pressure_ms: f64,
    pressure_ms: f64,
    integrate_ms: f64,
    /// The whole step on a device backend, which does not time its stages.
    device_ms: f64,
    engine_bytes: usize,
    engine_bytes_per_fluid_particle: f64,
    m_particle_updates_per_s: f64,
    peak_rss_bytes: Option<u64>,
    peak_rss_bytes_per_particle: Option<f64>,
}

/// Peak resident set size of this process (Linux: VmHWM), in bytes.
fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// `--threads` above this many per core is refused: more only adds switching, and a huge count
/// exhausts the OS's threads minutes into a run.
const MAX_THREADS_PER_CORE: usize = 16;

pub fn bench(args: BenchArgs) -> Result<(), Failure> {
    if args.steps == 0 {
        return Err(Failure::input("--steps must be at least 1"));
    }
    if let Some(t) = args.threads {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let most = MAX_THREADS_PER_CORE * cores;
        if t == 0 || t > most {
            return Err(Failure::input(format!(
                "--threads {t}: give 1 to {most} ({MAX_THREADS_PER_CORE} per core on this machine's {cores} cores)"
            )));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build_global()
            .map_err(|e| Failure::other(format!("--threads {t}: {e}")))?;
    }
    let (mut sim, selector) = args.scene.simulation().map_err(Failure::input)?;
    for _ in 0..args.warmup {
        sim.step()?;
    }
    let (mut iterations, mut max_iterations, mut max_error) = (0u64, 0u32, 0.0f32);
    let mut stages = [0.0f64; 6];
    let start = Instant::now();
    for _ in 0..args.steps {
        let s = sim.step()?;
        iterations += s.iterations as u64;
        max_iterations = max_iterations.max(s.iterations);
        max_error = max_error.max(s.max_density_error);
        let t = s.times;
        let stage_times =
            [t.neighbours_ms, t.surface_ms, t.non_pressure_ms, t.pressure_ms, t.integrate_ms, t.device_ms];
        for (acc, v) in stages.iter_mut().zip(stage_times) {
            *acc += v;
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    let info = sim.info();
    let steps = args.steps as f64;
    let ms_per_step = elapsed * 1e3 / steps;
    let peak = peak_rss_bytes();
    let report = BenchReport {
        scene: info.name.clone(),
        backend: info.backend.to_owned(),
        adapter: selector.device().map(|d| d.adapter.to_string()),
        n_fluid: info.n_fluid,
        n_boundary: info.n_boundary,
        steps: args.steps,
        dt: sim.last_step().dt,
        ms_per_step,
        ns_per_particle_step: ms_per_step * 1e6 / info.n_fluid as f64,
        avg_iterations: iterations as f64 / steps,
        max_iterations,
        max_density_error: max_error,
        threads: rayon::current_num_threads(),
        neighbours_ms: stages[0] / steps,
        surface_ms: stages[1] / steps,
        non_pressure_ms: stages[2] / steps,
        pressure_ms: stages[3] / steps,
        integrate_ms: stages[4] / steps,
        device_ms: stages[5] / steps,
        engine_bytes: sim.memory_bytes(),
        engine_bytes_per_fluid_particle: sim.memory_bytes() as f64 / info.n_fluid.max(1) as f64,
        m_particle_updates_per_s: info.n_fluid as f64 * steps / elapsed / 1e6,
        peak_rss_bytes: peak,
        peak_rss_bytes_per_particle: peak.map(|p| p as f64 / (info.n_fluid + info.n_boundary) as f64),
    };
    if args.json {
        outln!("{}", serde_json::to_string(&report).expect("report serializes"));
    } else {
        outln!(
            "{}: {} fluid + {} boundary, {} backend, {} threads, Δt = {:.3e} s",
            report.scene,
            report.n_fluid,
            report.n_boundary,
            report.backend,
            report.threads,
            report.dt
        );
        if let Some(adapter) = &report.adapter {
            outln!("device: {adapter}");
        }
        outln!(
            "{:.2} ms/step, {:.0} ns per fluid particle-step, {:.2} iterations/step (max {}), max density error {:.3} %",
            report.ms_per_step,
            report.ns_per_particle_step,
            report.avg_iterations,
            report.max_iterations,
            report.max_density_error * 100.0
        );
        if report.adapter.is_some() {
            outln!(
                "{:.2} M particle updates/s; the device does not time stages: {:.2} ms/step on it (submission to readback)",
                report.m_particle_updates_per_s,
                report.device_ms
            );
        } else {
            outln!(
                "stages (ms/step): neighbours {:.2}, surface detection {:.2}, non-pressure {:.2}, pressure {:.2}, integrate {:.2}",
                report.neighbours_ms,
                report.surface_ms,
                report.non_pressure_ms,
                report.pressure_ms,
                report.integrate_ms
            );
        }
        outln!(
            "backend memory {:.1} MiB, {:.0} bytes per fluid particle",
            report.engine_bytes as f64 / 1048576.0,
            report.engine_bytes_per_fluid_particle
        );
        if let Some(p) = report.peak_rss_bytes_per_particle {
            outln!("peak memory {:.1} MiB, {:.0} bytes per particle", peak.unwrap_or(0) as f64 / 1048576.0, p);
        }
    }
    Ok(())
}
