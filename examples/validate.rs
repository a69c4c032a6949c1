//! The interaction-force validations (docs/validation.md, "Interaction forces"), printed as the
//! Markdown tables of docs/validation.md (the drivers are the sph-validate crate, shared with
//! the CI tests):
//!
//!   cargo run --release --example validate -- cube          # cube → sphere, k × model
//!   cargo run --release --example validate -- laplace       # Young–Laplace, two resolutions
//!   cargo run --release --example validate -- oscillation   # l = 2 frequency
//!   cargo run --release --example validate -- contact       # contact-angle sweep = the calibration
//!   cargo run --release --example validate -- contact --angles 40,50,55,60,80,100,120,140  # ask θ, get θ?
//!   cargo run --release --example validate -- surface       # surface detectors compared
//!   cargo run --release --example validate -- drip [--spacing 0.003] [--for 8]  # the dripping tap's drops against Tate's law
//!   cargo run --release --example validate -- egg [--spacing 0.0025]  # where the cracked egg's white and yolk come to rest
//!   cargo run --release --example validate -- sauce [--spacing 0.007]  # cherry sauce's film on its ball and its drips
//!   cargo run --release --example validate -- crown [--spacing 0.009] [--for 0.25]  # the water crown's wall and radius
//!   cargo run --release --example validate -- blowing [--scene FILE]  # bubbles blown from the nozzle: pinch-offs, sizes, the stream's neck
//!   cargo run --release --example validate -- foam          # popping bubbles' films and junctions against Plateau's laws
//!   cargo run --release --example validate -- wetting       # each wetting strip's angle, measured in scenes/wetting.toml
//!   cargo run --release --example validate -- starts        # asked angles on a smooth wall from a sheet, a hemisphere and a column, no agitation
//!   cargo run --release --example validate -- all
//!
//!   cargo run --release --example validate -- plot crates/sph-core/src/calibration/contact_angle.csv
//!
//! `drip`, `egg`, `sauce`, `crown`, `blowing`, `foam` and `wetting` take `--set KEY=VALUE` (repeated) as `sphrs run` does, to measure a changed scene.
//!
//! `--quick` runs the shorter, smaller versions that tests/surface_tension.rs checks;
//! `--backend NAME` steps every run on that backend (default `cpu`; `--help` lists them);
//! `--kernel poly6_spiky`, `--xsph 0.2` and `--solver "max_density_error = 0.001"` change every
//! run's kernel pair, XSPH and `[simulation.solver]`;
//! `--radii 8,12`, `--spacings 0.01`, `--jitter 0.2`, `--nu 1e-3` and `--model akinci2013` pick the
//! Young–Laplace drops (default
//! 8, 10, 12, 14, 16Δx at 0.01 and 0.005 m); `--seeds 4,3,3,2,2` how many starts per radius
//! (one count, or one per radius; default 2); `--k 1.4` the interaction ratio; `--melt 0.25 --kick 0.3` (the defaults) melt
//! them first with random kicks of 0.3Δx per frame over the first quarter of the run, a frame
//! being 1.26 capillary times √(ρΔx³/γ) at every Δx (`--melt 0` for unmelted drops);
//! `--ratios 0.25,0.5` the contact sweep's coefficients, `--angles 60,90` angles to ask for
//! instead; `--models akinci2013` the cube's
//! models; the oscillation takes `--cells 10 --amplitude 0.03 --nu 3e-4 --dt 0.002 --k 1.4
//! --model cosine --jitter 0 --melt-time 1 --kick 0.3 --settle 1 --stir 0 --duration 5
//! --seed 0 --seeds 1 --fit-until 3 --trace --structure --csv FILE` (these are its defaults but for
//! `--fit-until`, `--trace` and `--structure`, which prints the interior's g(r) at the kick; `--quick`: 6Δx for 4 s; see `sph_validate::oscillation`). The full
//! contact sweep (no `--angles`, `--csv` or `--quick`) rewrites the measured wetting calibration,
//! crates/sph-core/src/calibration/contact_angle.csv, and docs/contact_angle.png; `plot`
//! redraws the PNG from such a CSV.

use sph_core::BackendChoice;
use sph_core::calibration::contact_angle;
use sph_validate::args::{set_arguments, text_argument};
use sph_validate::{
    Options, blowing, contact, crown, cube, drip, egg, foam, laplace, oscillation, plot, sauce, surface_shapes, wetting,
};
use std::path::Path;

/// The full ratio sweep is the measured wetting calibration that sph-core ships.
const SWEEP_CSV: &str = "crates/sph-core/src/calibration/contact_angle.csv";
const SWEEP_PNG: &str = "docs/contact_angle.png";

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{}", usage());
        return;
    }
    let quick = args.iter().any(|a| a == "--quick");
    let backend = match text_argument("--backend").map(|name| name.parse::<BackendChoice>()) {
        None => BackendChoice::default(),
        Some(Ok(backend)) => backend,
        Some(Err(e)) => {
            eprintln!("--backend: {e}");
            std::process::exit(2);
        }
    };
    let options = Options { quick, backend };
    let what = args.first().filter(|a| !a.starts_with("--")).map(String::as_str).unwrap_or("all");
    let known = [
        "cube",
        "laplace",
        "oscillation",
        "contact",
        "starts",
        "surface",
        "drip",
        "egg",
        "sauce",
        "crown",
        "blowing",
        "foam",
        "wetting",
        "all",
        "plot",
    ];
    if what == "plot" {
        let csv = args.get(1).map(String::as_str).unwrap_or(SWEEP_CSV);
        if let Err(e) = plot_sweep(Path::new(csv)) {
            eprintln!("{e}");
            std::process::exit(1);
        }
        return;
    }
    if !known.contains(&what) {
        eprintln!(
            "unknown validation `{what}`; choose one of {known:?} (and optionally --quick, --backend NAME, --kernel K, --xsph E, --solver \"KEY = VALUE, …\"; --help for more)"
        );
        std::process::exit(2);
    }
    if what == "cube" || what == "all" {
        cube::cube_to_sphere(options);
    }
    if what == "laplace" || what == "all" {
        laplace::young_laplace(options);
    }
    if what == "oscillation" || what == "all" {
        oscillation::oscillation(options);
    }
    if what == "drip" || what == "all" {
        // `--quick`: the reduced run of tests/paper_scenes.rs.
        // `--spacing DX` runs the tap at another resolution.
        let spacing = text_argument("--spacing").map(|s| format!("simulation.particle_spacing={s}"));
        let (mut overrides, duration): (Vec<&str>, f64) =
            if quick { (vec!["simulation.particle_spacing=0.005"], 4.0) } else { (vec![], 8.0) };
        if let Some(s) = &spacing {
            overrides = vec![s.as_str()];
        }
        let duration = text_argument("--for").map_or(duration, |t| t.parse().expect("--for T (seconds)"));
        let sets = set_arguments();
        overrides.extend(sets.iter().map(String::as_str));
        println!("{}", drip::dripping_tap(options, &overrides, duration).table());
    }
    if what == "egg" || what == "all" {
        // The example's size (Δx = 2.5 mm, as the test runs it) unless `--spacing DX`.
        let spacing = text_argument("--spacing").unwrap_or_else(|| "0.0025".into());
        let mut sets = vec![format!("simulation.particle_spacing={spacing}")];
        sets.extend(set_arguments());
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let times: &[f64] = if quick { &[3.0] } else { &[1.0, 2.0, 3.0] };
        println!("{}", egg::cracked_egg(options, &sets, times).table());
    }
    if what == "sauce" || what == "all" {
        // The scene as written (Δx = 5.9 mm, the example's size) unless `--spacing DX`.
        let mut sets: Vec<String> =
            text_argument("--spacing").map(|s| format!("simulation.particle_spacing={s}")).into_iter().collect();
        sets.extend(set_arguments());
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        println!("{}", sauce::table(&sauce::cherry_sauce(options, &sets, &[1.0, 2.0, 3.0, 4.0, 5.0])));
    }
    if what == "wetting" || what == "all" {
        // The scene as written; each drop's angle over the last quarter of the run.
        let sets = set_arguments();
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        println!("{}", wetting::table(&wetting::strip_angles(options, &sets, 0.25)));
    }
    if what == "crown" || what == "all" {
        // The scene as written (Δx = 5.9 mm, the example's size) unless `--spacing DX`; 0.25 s
        // from the contact, or `--for T`.
        let mut sets: Vec<String> =
            text_argument("--spacing").map(|s| format!("simulation.particle_spacing={s}")).into_iter().collect();
        sets.extend(set_arguments());
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let span = text_argument("--for").map_or(0.25, |t| t.parse().expect("--for T (seconds)"));
        println!("{}", crown::water_crown(options, &sets, span).table());
    }
    if what == "blowing" || what == "all" {
        // The scene as written, or `--scene FILE`; the stream's shape every 5th frame.
        let sets = set_arguments();
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let scene = text_argument("--scene").unwrap_or_else(|| sph_validate::shipped_scene("blowing_bubbles"));
        println!("{}", blowing::blowing_bubbles(options, &scene, &sets).table(5));
    }
    if what == "foam" || what == "all" {
        // Before the pop at 2 s, just after it, and settled (the scene as written: 4 bubbles of
        // radius 0.06 m at Δx = 0.01 m; `--set` the bubbles' radii and centres for a larger
        // cluster).
        let sets = set_arguments();
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let scene = sph_validate::load_scene(&sph_validate::shipped_scene("popping_bubbles"), &sets);
        let (radius, dx) = (scene.bubbles[0].radius as f64, scene.simulation.particle_spacing as f64);
        let figures = foam::popping_bubbles(options, &sets, &[1.9, 2.5, 4.0]);
        println!("{}", foam::tables(&figures, radius, dx));
    }
    if what == "surface" || what == "all" {
        println!("{}", surface_shapes::detection_table(quick));
    }
    if what == "starts" {
        // Asked angles on a smooth wall from three starts, no agitation (issue 25's table).
        contact::asked_from_starts(options);
    }
    if what == "contact" || what == "all" {
        let (_, runs) = contact::contact_angles(options);
        // `--csv FILE`: the runs go to FILE instead, and the PNG is not redrawn (a partial
        // sweep must not replace the documented one).
        if let Some(path) = &text_argument("--csv") {
            std::fs::write(path, sweep_csv(&runs)).unwrap_or_else(|e| panic!("cannot write {path}: {e}"));
        } else if !quick && text_argument("--angles").is_none() {
            let header = format!(
                "# The measured wetting calibration (sph_core::calibration::contact_angle): every run of\n\
                 #   cargo run --release --example validate -- {}\n\
                 # (standard agitation below c_σβ/c_ββ = 0.85, strong from it: sph_validate::contact::Agitation)\n\
                 # conditions: kernel = cubic, interaction_model = cosine, interaction_ratio = 1.4, support_ratio = 2\n",
                std::env::args().skip(1).collect::<Vec<_>>().join(" ")
            );
            std::fs::write(SWEEP_CSV, header + &sweep_csv(&runs))
                .unwrap_or_else(|e| panic!("cannot write {SWEEP_CSV}: {e}"));
            plot_sweep(Path::new(SWEEP_CSV)).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}

/// The sweep's runs as CSV (ratio,start,cap_deg,sphere_deg).
fn sweep_csv(runs: &[contact::ContactRun]) -> String {
    let mut csv = String::from("ratio,start,cap_deg,sphere_deg\n");
    for r in runs {
        let start = if r.receding { "receding" } else { "advancing" };
        // The driver's ratios are f32: print them as such (0.15, not 0.15000000596…).
        csv += &format!("{},{start},{:.2},{:.2}\n", r.ratio as f32, r.cap_deg, r.sphere_deg);
    }
    csv
}

/// Per ratio of a sweep: the mean of its advancing and receding runs (each the mean of cap
/// and sphere fit), their difference, and each relation's prediction with the error.
fn print_sweep_summary(runs: &[contact::ContactRun]) {
    use sph_core::calibration::wetting::WettingRelation;
    let names = WettingRelation::ALL.map(|r| format!("{} θ | error", r.name()));
    println!("| c_σβ/c_ββ | advancing | receding | mean | hysteresis | {} |", names.join(" | "));
    println!("|---|---|---|---|---|{}", "---|---|".repeat(names.len()));
    for (ratio, [advancing, receding]) in contact_angle::angles_per_ratio(runs) {
        let (advancing, receding) = (advancing.unwrap_or(f64::NAN), receding.unwrap_or(f64::NAN));
        let mean = 0.5 * (advancing + receding);
        let cells: Vec<String> = WettingRelation::ALL
            .iter()
            .map(|&r| {
                let p = contact::predicted_angle(r, ratio);
                format!("{p:.1}° | {:+.1}°", mean - p)
            })
            .collect();
        println!(
            "| {} | {advancing:.1}° | {receding:.1}° | {mean:.1}° | {:.1}° | {} |",
            ratio as f32,
            (receding - advancing).abs(),
            cells.join(" | ")
        );
    }
}

/// Draws docs/contact_angle.png from a sweep CSV (ratio,start,cap_deg,sphere_deg) and prints
/// its table.
fn plot_sweep(csv: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(csv).map_err(|e| format!("cannot read {}: {e}", csv.display()))?;
    let runs = contact_angle::parse_sweep(&text).map_err(|e| format!("{}: {e}", csv.display()))?;
    plot::contact_angle_plot(&runs, Path::new(SWEEP_PNG))?;
    println!("wrote {SWEEP_PNG} from {} runs in {}\n", runs.len(), csv.display());
    print_sweep_summary(&runs);
    Ok(())
}

/// What `--help` prints: the validations, the options every run takes, and the backends.
fn usage() -> String {
    let backends: Vec<&str> = BackendChoice::ALL.iter().map(|b| b.name()).collect();
    let backend = format!(
        "  --backend NAME     the backend of every run: {} (default {})",
        backends.join(", "),
        BackendChoice::default()
    );
    [
        "usage: cargo run --release --example validate -- [cube|laplace|oscillation|contact|surface|all] [OPTIONS]",
        "       cargo run --release --example validate -- plot [SWEEP.csv]",
        "",
        "Prints the interaction-force validation tables of docs/validation.md (default: all).",
        "",
        "  --quick            the shorter, smaller runs that tests/surface_tension.rs checks",
        backend.as_str(),
        "  --kernel K         the kernel pair of every run (default cubic)",
        "  --xsph E           XSPH of every run",
        "  --solver \"K = V\"   extra [simulation.solver] keys of every run",
        "",
        "Each validation's own options (radii, seeds, ratios, angles, …) are listed at the top of",
        "examples/validate.rs and beside the sph-validate driver they tune.",
    ]
    .map(|line| format!("{line}\n"))
    .concat()
}
