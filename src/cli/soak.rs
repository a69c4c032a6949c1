//! `sphrs soak`: every shipped scene run past its end, checked after every frame for the
//! failures a short test or a look at the preview misses.
//!
//! Each scene of `scenes/` runs at a reduced size for `--duration-factor` (default 2) times its
//! `simulation.duration`, so that whatever builds up slowly — drift, energy creeping in, a
//! wall that leaks one particle a second — has time to show. The paper scenes run at the
//! reduced size of their example (`cargo run --example NAME`, [`sphrs::paper::PAPER_SCENES`]),
//! the others at a spacing that gives a few thousand particles ([`SOAK_SIZES`]). After every frame (and at frame 0) the soak
//! checks:
//!
//! 1. **finite state**: no fluid position or velocity is NaN or infinite;
//! 2. **containment**: no fluid particle is outside the region the scene confines fluid to
//!    ([`Container`]);
//! 3. **mass**: the fluid count is the initial count plus every emitter's emitted particles
//!    minus the ones popped with bubbles and removed outside `simulation.domain` — a particle
//!    lost or duplicated by a backend's append, remove or reorder shows here and nowhere else.
//!
//! A run that stops with a `SimulationError` (unstable, diverged) fails its scene and the soak
//! goes on with the next. The exit code is 3 when any scene failed (2 when the only failures
//! are scenes that do not load or start), so CI can run `sphrs soak` as is.

use super::{parse_backend, parse_override};
use serde::Serialize;
use sph_core::glam::Vec3;
use sph_core::scene::{Override, Scene, SceneSource, Shape, Warning};
use sph_core::simulation::Removed;
use sph_core::{BackendChoice, Model, Simulation};
use sphrs::failure::Failure;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct SoakArgs {
    /// Soak only this shipped scene, by name (repeatable; default: every scene in the scene
    /// directory, unless --scene is given).
    #[arg(long = "only", value_name = "NAME")]
    only: Vec<String>,
    /// Soak this scene file at its own size (repeatable), e.g. one of your own.
    #[arg(long = "scene", value_name = "PATH")]
    scenes: Vec<PathBuf>,
    /// The soak's duration over each scene's `simulation.duration`.
    #[arg(long, value_name = "F", default_value_t = 2.0)]
    duration_factor: f32,
    /// Override a value in every soaked scene, after the soak's own size (repeatable), e.g.
    /// `--set simulation.particle_spacing=0.2` for a quicker, coarser soak.
    #[arg(long = "set", value_name = "KEY.PATH=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// The backend that steps the particles: cpu, gpu or auto.
    #[arg(long, value_name = "NAME", default_value = "cpu", value_parser = parse_backend)]
    backend: BackendChoice,
    /// Where the shipped scenes are (default: the scenes/ of the source tree sphrs was built
    /// from).
    #[arg(long, value_name = "DIR")]
    scene_dir: Option<PathBuf>,
    /// One JSON object per scene on stdout instead of the lines and the table.
    #[arg(long)]
    json: bool,
}

/// The size each shipped scene that is not a paper scene is soaked at, as `--set` overrides:
/// a few thousand fluid particles and at most ~2–3 minutes of a 2× soak on two cores. The
/// paper scenes soak at their examples' reduced size ([`sphrs::paper::PAPER_SCENES`]).
const SOAK_SIZES: &[(&str, &[&str])] = &[
    ("cube_to_sphere", &["simulation.particle_spacing=0.0125"]), // 4.1k fluid (16³)
    ("dam_break", &["simulation.particle_spacing=0.1"]),         // 5.7k fluid, 17k boundary
    ("hydrostatic_tank", &["simulation.particle_spacing=0.03"]), // 3.3k fluid, 4.8k boundary
    ("surface_layers", &["simulation.particle_spacing=0.0125"]), // 5.9k fluid
    ("two_fluids", &["simulation.particle_spacing=0.0003"]),     // 2.7k fluid, 8k boundary
];

/// The soak size of a shipped scene, if it has one.
fn soak_size(name: &str) -> Option<&'static [&'static str]> {
    match sphrs::paper::paper_scene(name) {
        Some(scene) => Some(scene.reduced),
        None => SOAK_SIZES.iter().find(|(n, _)| *n == name).map(|(_, size)| *size),
    }
}

/// One scene to soak.
struct Case {
    name: String,
    path: PathBuf,
    /// The soak's size overrides (empty: the scene as written).
    size: Vec<String>,
}

impl Case {
    /// The overrides the soak applies: its size, then the `--set` ones.
    fn applied(&self, args: &SoakArgs) -> Vec<String> {
        self.size.iter().cloned().chain(args.overrides.iter().map(|o| o.raw.clone())).collect()
    }
}

/// The region a scene confines its fluid to; a fluid particle outside it has escaped.
///
/// The tightest region the scene defines is used:
/// 1. **closed containers** — static, uncut `inside = true` boxes and spheres (the tanks),
///    enlarged by one support radius h. A particle more than h beyond a wall's surface is past
///    the boundary layers that should hold it (the usual two, at 0.5Δx and 1.5Δx with
///    h = 2Δx): it went through the wall. Used only when every initial fluid particle and
///    every emitter nozzle is inside one of them; otherwise the scene also has fluid that
///    is meant to be elsewhere.
/// 2. **`simulation.domain`** — the engine removes (and counts) fluid leaving it, so none may
///    ever be found outside.
/// 3. **the neighbour grid** — the scene's bounds (fluids, emitters, solids over their motion)
///    padded by the search radius and the deepest boundary layers: the region the engine is
///    built for. A particle beyond it has left the scene (off a plate, out into the void);
///    a scene whose fluid is meant to leave should say so with a domain.
#[derive(Clone, Debug, PartialEq)]
enum Container {
    Closed { boxes: Vec<(Vec3, Vec3)>, spheres: Vec<(Vec3, f32)>, margin: f32 },
    Domain { lo: Vec3, hi: Vec3 },
    Grid { lo: Vec3, hi: Vec3 },
}

impl Container {
    /// The container of `scene` as `model` resolved it, with support radius `h`, for the
    /// fluid at its start.
    fn of(scene: &Scene, model: &Model, h: f32, initial: &[Vec3]) -> Self {
        let (mut boxes, mut spheres) = (Vec::new(), Vec::new());
        for solid in &scene.solids {
            // A moving or cut solid is not a closed vessel: its particles alone bound the fluid.
            if !solid.inside || !solid.keep.is_empty() || !solid.keyframes.is_empty() {
                continue;
            }
            match solid.shape {
                Shape::Box { min, max } => boxes.push((Vec3::from(min), Vec3::from(max))),
                Shape::Sphere { centre, radius } => spheres.push((Vec3::from(centre), radius)),
                _ => {}
            }
        }
        if !boxes.is_empty() || !spheres.is_empty() {
            let closed = Container::Closed { boxes, spheres, margin: h };
            let nozzles = scene.emitters.iter().map(|e| Vec3::from(e.centre));
            if initial.iter().copied().chain(nozzles).all(|x| closed.contains(x)) {
                return closed;
            }
        }
        match model.domain {
            Some((lo, hi)) => Container::Domain { lo, hi },
            None => Container::Grid { lo: model.grid.lo, hi: model.grid.hi },
        }
    }

    /// Whether `x` is inside (a non-finite `x` is not).
    fn contains(&self, x: Vec3) -> bool {
        let in_box = |lo: Vec3, hi: Vec3| x.cmpge(lo).all() && x.cmple(hi).all();
        match self {
            Container::Closed { boxes, spheres, margin } => {
                let m = Vec3::splat(*margin);
                boxes.iter().any(|&(lo, hi)| in_box(lo - m, hi + m))
                    || spheres.iter().any(|&(c, r)| x.distance(c) <= r + margin)
            }
            Container::Domain { lo, hi } | Container::Grid { lo, hi } => in_box(*lo, *hi),
        }
    }

    /// A short description for the reports.
    fn describe(&self) -> String {
        match self {
            Container::Closed { boxes, spheres, .. } => {
                let n = boxes.len() + spheres.len();
                if n == 1 { "closed vessel + h".into() } else { format!("{n} closed vessels + h") }
            }
            Container::Domain { .. } => "simulation.domain".into(),
            Container::Grid { .. } => "scene grid".into(),
        }
    }
}

/// What one frame's check found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct FrameCheck {
    /// Particles with a NaN or infinite position or velocity component.
    non_finite: usize,
    /// Particles with a finite position outside the container.
    outside: usize,
    /// The largest finite speed (m/s).
    max_speed: f32,
}

/// Checks the fluid's `position` and `velocity` against `container`.
fn check_frame(position: &[Vec3], velocity: &[Vec3], container: &Container) -> FrameCheck {
    let mut check = FrameCheck::default();
    for (&x, &v) in position.iter().zip(velocity) {
        if !x.is_finite() || !v.is_finite() {
            check.non_finite += 1;
            continue;
        }
        if !container.contains(x) {
            check.outside += 1;
        }
        check.max_speed = check.max_speed.max(v.length());
    }
    check
}

/// The fluid count that mass conservation predicts.
fn expected_fluid(initial: usize, emitted: u64, removed: Removed) -> i64 {
    initial as i64 + emitted as i64 - removed.popped as i64 - removed.left_domain as i64
}

/// One scene's soak.
#[derive(Clone, Debug, Default, Serialize)]
struct SoakRecord {
    scene: String,
    file: String,
    /// The size overrides the soak applied (then the `--set` ones).
    size: Vec<String>,
    backend: String,
    container: String,
    fluid_start: usize,
    fluid_end: usize,
    /// The most fluid particles of any frame (emitters fill a scene that starts empty).
    fluid_peak: usize,
    boundary: usize,
    /// Frames completed, of `frames_planned`.
    frames: u64,
    frames_planned: u64,
    steps: u64,
    simulated_s: f64,
    /// Wall-clock seconds of the stepping and the checks.
    wall_s: f64,
    max_speed: f32,
    /// Non-finite particles in the worst frame.
    non_finite: usize,
    /// Particles outside the container in the worst frame, and that frame.
    outside: usize,
    outside_frame: Option<u64>,
    emitted: u64,
    popped: u64,
    left_domain: u64,
    /// The fluid count mass conservation predicts at the end (`fluid_end` should equal it).
    expected_fluid: i64,
    /// Frames whose fluid count differed from the prediction.
    mass_error_frames: u64,
    ok: bool,
    /// Why not, one entry per failed check.
    failures: Vec<String>,
    /// The scene could not be loaded or started (a bad input rather than a failed soak).
    #[serde(skip)]
    did_not_start: bool,
}

impl SoakRecord {
    fn verdict(&self) -> String {
        if self.ok { "ok".into() } else { format!("FAIL: {}", self.failures.join("; ")) }
    }

    /// `start → end (peak N)`, the peak only where it differs.
    fn fluid_text(&self) -> String {
        let peak = if self.fluid_peak > self.fluid_start.max(self.fluid_end) {
            format!(" (peak {})", self.fluid_peak)
        } else {
            String::new()
        };
        format!("{} → {}{peak}", self.fluid_start, self.fluid_end)
    }

    /// `start + emitted − removed = expected / actual`.
    fn mass_text(&self) -> String {
        format!(
            "{} + {} − {} = {} / {}",
            self.fluid_start,
            self.emitted,
            self.popped + self.left_domain,
            self.expected_fluid,
            self.fluid_end
        )
    }
}

pub fn soak(args: SoakArgs) -> Result<(), Failure> {
    if !(args.duration_factor.is_finite() && args.duration_factor > 0.0) {
        return Err(Failure::input(format!(
            "--duration-factor {}: give a positive number (1 = each scene's own duration)",
            args.duration_factor
        )));
    }
    let cases = cases(&args)?;
    let mut records = Vec::with_capacity(cases.len());
    for (k, case) in cases.iter().enumerate() {
        eprintln!("soak {}/{}: {} ({})", k + 1, cases.len(), case.name, size_text(&case.applied(&args)));
        let record = soak_case(case, &args);
        if args.json {
            outln!("{}", serde_json::to_string(&record).expect("a soak record serializes"));
        } else {
            outln!("{}", summary_line(&record));
        }
        records.push(record);
    }
    if !args.json {
        outln!("");
        for line in table(&records) {
            outln!("{line}");
        }
    }
    let failed: Vec<&SoakRecord> = records.iter().filter(|r| !r.ok).collect();
    if failed.is_empty() {
        return Ok(());
    }
    let names: Vec<&str> = failed.iter().map(|r| r.scene.as_str()).collect();
    let message = format!("soak: {} of {} scenes failed: {}", failed.len(), records.len(), names.join(", "));
    let code = if failed.iter().all(|r| r.did_not_start) { Failure::BAD_INPUT } else { Failure::DIVERGED };
    Err(Failure { code, message })
}

fn size_text(size: &[String]) -> String {
    if size.is_empty() { "as written".into() } else { size.join(", ") }
}

/// The scenes the arguments ask for: the `--only` ones (or every one) of the scene
/// directory at their soak sizes, or the `--scene` files as written.
fn cases(args: &SoakArgs) -> Result<Vec<Case>, Failure> {
    let mut cases = Vec::new();
    // `--scene` alone soaks only the files given.
    let shipped_too = !args.only.is_empty() || args.scenes.is_empty();
    if shipped_too {
        let dir = args.scene_dir.clone().unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes"));
        let shipped = shipped_scenes(&dir)?;
        let selected: Vec<&(String, PathBuf)> = if args.only.is_empty() {
            shipped.iter().collect()
        } else {
            let mut selected = Vec::new();
            for name in &args.only {
                match shipped.iter().find(|(n, _)| n == name) {
                    Some(s) => selected.push(s),
                    None => {
                        let valid: Vec<&str> = shipped.iter().map(|(n, _)| n.as_str()).collect();
                        return Err(Failure::input(format!(
                            "--only {name}: no such scene in {}; the scenes are: {}",
                            dir.display(),
                            valid.join(", ")
                        )));
                    }
                }
            }
            selected
        };
        for (name, path) in selected {
            let size = match soak_size(name) {
                Some(size) => size.iter().map(|s| s.to_string()).collect(),
                None => {
                    eprintln!("warning: {name} has no soak size in src/cli/soak.rs: it is soaked as written");
                    Vec::new()
                }
            };
            cases.push(Case { name: name.clone(), path: path.clone(), size });
        }
    }
    for path in &args.scenes {
        let name = path.file_stem().map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned());
        cases.push(Case { name, path: path.clone(), size: Vec::new() });
    }
    Ok(cases)
}

/// The `.toml` scenes of `dir` by name, sorted.
fn shipped_scenes(dir: &Path) -> Result<Vec<(String, PathBuf)>, Failure> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        Failure::input(format!("cannot read the scene directory {}: {e} (give it with --scene-dir)", dir.display()))
    })?;
    let mut scenes: Vec<(String, PathBuf)> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| Some((p.file_stem()?.to_str()?.to_owned(), p)))
        .collect();
    scenes.sort();
    if scenes.is_empty() {
        return Err(Failure::input(format!("{} holds no .toml scenes (give them with --scene-dir)", dir.display())));
    }
    Ok(scenes)
}

/// Loads `case` with its size and the `--set` overrides, its duration stretched.
fn load(case: &Case, args: &SoakArgs) -> Result<Scene, String> {
    let mut overrides = case
        .size
        .iter()
        .map(|s| s.parse::<Override>().map_err(|e| format!("soak size `{s}`: {e}")))
        .collect::<Result<Vec<_>, _>>()?;
    overrides.extend(args.overrides.iter().cloned());
    let (mut scene, warnings) =
        SceneSource::from_file(&case.path).and_then(|s| s.load(&overrides)).map_err(|e| e.to_string())?;
    for Warning(w) in warnings {
        eprintln!("warning: {}: {w}", case.name);
    }
    // Stretching the loaded value (rather than an override) keeps a `--set
    // simulation.duration=…` meaning the duration before the factor; the engine validates the
    // scene again when it builds it.
    scene.simulation.duration *= args.duration_factor;
    Ok(scene)
}

/// Runs and checks one scene; every failure ends up in the record, none aborts the soak.
fn soak_case(case: &Case, args: &SoakArgs) -> SoakRecord {
    let mut record = SoakRecord {
        scene: case.name.clone(),
        file: case.path.display().to_string(),
        size: case.applied(args),
        ..SoakRecord::default()
    };
    let started = load(case, args).and_then(|scene| super::start(scene, args.backend));
    let mut sim = match started {
        Ok((sim, _)) => sim,
        Err(e) => {
            record.failures.push(format!("does not start: {e}"));
            record.did_not_start = true;
            return record;
        }
    };
    run_checked(&mut sim, &mut record);
    record.ok = record.failures.is_empty();
    record
}

/// Steps `sim` to its end, checking frame 0 and every frame after it.
fn run_checked(sim: &mut Simulation, record: &mut SoakRecord) {
    let info = sim.info();
    let initial = sim.fluid().len();
    let container = Container::of(sim.scene(), sim.model(), sim.support_radius(), &sim.fluid().position);
    (record.backend, record.container) = (info.backend.to_owned(), container.describe());
    (record.fluid_start, record.boundary) = (initial, info.n_boundary);
    record.frames_planned = sim.frame_count();
    eprintln!(
        "  {}: {} fluid + {} boundary particles, {} frames ({:.2} s), container: {}",
        record.scene,
        initial,
        info.n_boundary,
        record.frames_planned,
        sim.scene().simulation.duration,
        record.container
    );
    let (mut first_nan, mut first_mass_error) = (None, None);
    let start = Instant::now();
    let mut frame = 0;
    loop {
        let fluid = sim.fluid();
        let check = check_frame(&fluid.position, &fluid.velocity, &container);
        record.max_speed = record.max_speed.max(check.max_speed);
        if check.non_finite > record.non_finite {
            record.non_finite = check.non_finite;
        }
        if check.non_finite > 0 && first_nan.is_none() {
            first_nan = Some(frame);
        }
        if check.outside > record.outside {
            (record.outside, record.outside_frame) = (check.outside, Some(frame));
        }
        let emitted: u64 = sim.emitters().iter().map(|e| e.emitted).sum();
        let removed = sim.removed();
        let expected = expected_fluid(initial, emitted, removed);
        if fluid.len() as i64 != expected {
            record.mass_error_frames += 1;
            first_mass_error.get_or_insert((frame, expected, fluid.len()));
        }
        (record.fluid_end, record.expected_fluid) = (fluid.len(), expected);
        record.fluid_peak = record.fluid_peak.max(fluid.len());
        (record.emitted, record.popped, record.left_domain) = (emitted, removed.popped, removed.left_domain);
        (record.frames, record.steps, record.simulated_s) = (frame, sim.steps(), sim.time());
        // NaN spreads through every neighbour sum: the frames after it say nothing more.
        if first_nan.is_some() || frame >= record.frames_planned {
            break;
        }
        if let Err(e) = sim.advance_frame() {
            record.failures.push(format!("the run stopped in frame {}: {e}", frame + 1));
            break;
        }
        frame += 1;
        let tenth = (record.frames_planned / 10).max(1);
        if frame % tenth == 0 && frame < record.frames_planned {
            eprintln!(
                "  {}: frame {frame}/{} (t = {:.2} s, {} fluid, {:.0} s)",
                record.scene,
                record.frames_planned,
                sim.time(),
                sim.fluid().len(),
                start.elapsed().as_secs_f64()
            );
        }
    }
    record.wall_s = start.elapsed().as_secs_f64();
    if let Some(f) = first_nan {
        record.failures.push(format!("{} particles with NaN/inf position or velocity at frame {f}", record.non_finite));
    }
    if let Some(f) = record.outside_frame {
        record
            .failures
            .push(format!("{} particles outside the {} (worst at frame {f})", record.outside, record.container));
    }
    if let Some((f, expected, actual)) = first_mass_error {
        record.failures.push(format!(
            "fluid count {actual} ≠ {expected} expected at frame {f} (off in {} frames)",
            record.mass_error_frames
        ));
    }
}

fn summary_line(r: &SoakRecord) -> String {
    if r.did_not_start {
        return format!("{}: {}", r.scene, r.verdict());
    }
    format!(
        "{}: {} — {} fluid, {}/{} frames, {:.2} s simulated in {:.1} s, max speed {:.3} m/s, {} NaN, {} outside \
         ({}), mass (start + emitted − removed = expected / actual) {}",
        r.scene,
        r.verdict(),
        r.fluid_text(),
        r.frames,
        r.frames_planned,
        r.simulated_s,
        r.wall_s,
        r.max_speed,
        r.non_finite,
        r.outside,
        r.container,
        r.mass_text()
    )
}

/// The closing table, in Markdown (docs/validation.md quotes it).
fn table(records: &[SoakRecord]) -> Vec<String> {
    let mut lines = vec![
        "| scene | size | fluid (start → end) | frames | simulated s | wall s | max speed (m/s) | NaN | outside (container) \
         | mass: start + emitted − removed = expected / actual | verdict |"
            .to_owned(),
        "|---|---|---|---|---|---|---|---|---|---|---|".to_owned(),
    ];
    for r in records {
        lines.push(format!(
            "| {} | {} | {} | {}/{} | {:.2} | {:.1} | {:.3} | {} | {} ({}) | {} | {} |",
            r.scene,
            size_text(&r.size).replace("simulation.particle_spacing=", "Δx = "),
            r.fluid_text(),
            r.frames,
            r.frames_planned,
            r.simulated_s,
            r.wall_s,
            r.max_speed,
            r.non_finite,
            r.outside,
            r.container,
            r.mass_text(),
            r.verdict().replace('|', "/")
        ));
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tank() -> Container {
        Container::Closed { boxes: vec![(Vec3::ZERO, Vec3::ONE)], spheres: Vec::new(), margin: 0.1 }
    }

    #[test]
    fn a_closed_vessel_holds_its_walls_plus_h_and_nothing_beyond() {
        let c = tank();
        assert!(c.contains(Vec3::splat(0.5)));
        assert!(c.contains(Vec3::new(1.05, 0.5, 0.5)), "inside the wall's layers, within h");
        assert!(!c.contains(Vec3::new(1.15, 0.5, 0.5)), "through the wall");
        assert!(!c.contains(Vec3::new(0.5, -0.2, 0.5)), "through the floor");
        assert!(!c.contains(Vec3::NAN));
        let sphere = Container::Closed { boxes: Vec::new(), spheres: vec![(Vec3::ZERO, 1.0)], margin: 0.1 };
        assert!(sphere.contains(Vec3::new(0.0, 1.05, 0.0)) && !sphere.contains(Vec3::new(0.8, 0.8, 0.0)));
    }

    #[test]
    fn the_frame_check_counts_non_finite_outside_and_the_speed() {
        let x = [Vec3::splat(0.5), Vec3::new(2.0, 0.5, 0.5), Vec3::splat(f32::NAN), Vec3::splat(0.2)];
        let v = [Vec3::new(3.0, 4.0, 0.0), Vec3::ZERO, Vec3::ZERO, Vec3::new(f32::INFINITY, 0.0, 0.0)];
        let check = check_frame(&x, &v, &tank());
        // The NaN position is counted once, as non-finite, not also as outside.
        assert_eq!(check, FrameCheck { non_finite: 2, outside: 1, max_speed: 5.0 });
    }

    #[test]
    fn mass_balance_counts_emitted_in_and_removed_out() {
        assert_eq!(expected_fluid(100, 30, Removed { popped: 5, left_domain: 7 }), 118);
        assert_eq!(expected_fluid(0, 0, Removed::default()), 0);
    }

    fn scene(name: &str, extra: &[&str]) -> (Scene, Model, Vec<Vec3>) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(format!("{name}.toml"));
        let overrides: Vec<Override> = extra.iter().map(|s| s.parse().unwrap()).collect();
        let (scene, _) = SceneSource::from_file(&path).unwrap().load(&overrides).unwrap();
        let (model, initial) = Model::build(&scene).unwrap();
        let positions = initial.particles.fluid.position.clone();
        (scene, model, positions)
    }

    #[test]
    fn each_kind_of_scene_gets_its_container() {
        let (s, m, x) = scene("hydrostatic_tank", &["simulation.particle_spacing=0.1"]);
        let c = Container::of(&s, &m, 0.2, &x);
        assert_eq!(
            c,
            Container::Closed { boxes: vec![(Vec3::ZERO, Vec3::new(0.5, 0.6, 0.5))], spheres: vec![], margin: 0.2 }
        );
        let (s, m, x) = scene("dripping_tap", &[]);
        assert!(matches!(Container::of(&s, &m, 0.008, &x), Container::Domain { .. }), "the tap's tube is open");
        let (s, m, x) = scene("cube_to_sphere", &["simulation.particle_spacing=0.05"]);
        let c = Container::of(&s, &m, 0.1, &x);
        assert!(matches!(c, Container::Grid { .. }) && x.iter().all(|&p| c.contains(p)));
    }

    #[test]
    fn every_shipped_scene_has_a_soak_size() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
        let names: Vec<String> = shipped_scenes(&dir).unwrap().into_iter().map(|(n, _)| n).collect();
        let missing: Vec<&String> = names.iter().filter(|n| soak_size(n).is_none()).collect();
        assert!(missing.is_empty(), "scenes without a soak size: {missing:?}");
    }
}
