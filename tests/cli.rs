//! The `sphrs` binary end to end: run writes frames, the series and the stats log; info and
//! bench print what they promise; bad flags and scenes fail with a message, not a panic.

use std::path::PathBuf;
use std::process::Command;

fn sphrs(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sphrs")).args(args).output().expect("sphrs runs")
}

fn scene() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml").to_owned()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sphrs-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn run_writes_frames_series_and_stats() {
    let out = temp_dir("run");
    let o = sphrs(&[
        "run",
        &scene(),
        "--out",
        out.to_str().unwrap(),
        "--frames",
        "3",
        "--quiet",
        "--set",
        "simulation.particle_spacing=0.12",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for k in 0..=3 {
        for ext in ["ply", "vtp"] {
            let f = out.join(format!("frames/frame_{k:05}.{ext}"));
            assert!(f.is_file(), "{} missing", f.display());
        }
    }
    let ply = std::fs::read(out.join("frames/frame_00003.ply")).unwrap();
    let snap = sph_core::io::ply::read_ply(&ply).unwrap();
    assert!(snap.kind.contains(&0), "fluid particles in the frame");
    assert!((snap.time - 0.06).abs() < 1e-9, "frame 3 at 50 fps is t = 0.06 s, got {}", snap.time);
    let stats = std::fs::read_to_string(out.join("stats.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = stats.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3);
    for key in [
        "frame",
        "time",
        "steps",
        "particles",
        "avg_iterations",
        "max_density_error",
        "mean_density_error",
        "ms_per_step",
    ] {
        assert!(lines[2].get(key).is_some(), "stats.jsonl lacks {key}");
    }
    assert_eq!(lines[2]["steps"], 20);
    let pvd = std::fs::read_to_string(out.join("frames.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 4);
    println!("run: 4 frames, stats {}", lines[2]);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn info_and_bench_print_json() {
    let o = sphrs(&["info", &scene(), "--json"]);
    assert!(o.status.success());
    let info: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(info["n_fluid"], 48778);
    assert_eq!(info["prototype_neighbours"], 26);
    println!("info: {} fluid, δ·Δt²/Δx² = {}", info["n_fluid"], info["delta_dt2_over_dx2"]);
    let o = sphrs(&[
        "bench",
        &scene(),
        "--steps",
        "3",
        "--warmup",
        "1",
        "--json",
        "--set",
        "simulation.particle_spacing=0.12",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in
        ["n_fluid", "n_boundary", "steps", "dt", "ms_per_step", "ns_per_particle_step", "avg_iterations", "threads"]
    {
        assert!(b.get(key).is_some(), "bench JSON lacks {key}");
    }
    assert_eq!(b["steps"], 3);
    println!("bench: {b}");
}

#[test]
fn bad_flags_and_scenes_fail_cleanly() {
    let cases: &[(&[&str], &str)] = &[
        (&["run", "/nonexistent/scene.toml"], "cannot read"),
        (&["run", "scene.yaml"], "expected .toml or .json"),
        (&["info", &scene(), "--set", "simulation.particle_spacing"], "key.path=value"),
        (&["info", &scene(), "--set", "simulation.particle_spacing=abc"], "particle_spacing"),
        (&["run", &scene(), "--frames", "0"], "at least 1"),
        (&["bench", &scene(), "--steps", "0"], "at least 1"),
    ];
    for (args, expected) in cases {
        let o = sphrs(args);
        let err = String::from_utf8_lossy(&o.stderr);
        println!("sphrs {}: {}", args.join(" "), err.trim());
        assert!(!o.status.success());
        assert!(err.contains(expected), "expected `{expected}` in: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn wetting_and_info_print_the_interaction_table() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/two_fluids.toml");
    let o = sphrs(&["wetting", scene]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    println!("{text}");
    // Alone on the plate, each fluid's angle is the one its contact_angle_deg asked for (the
    // measured relation, marked *); inside the other fluid only the analytic ones are defined.
    assert!(text.contains("water on plate (nothing)") && text.contains("70.0° *"), "{text}");
    assert!(text.contains("oil on plate (water)") && text.contains("not measured (1)"), "{text}");
    let o = sphrs(&["info", scene]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("cosine model, k = 1.4") && text.contains("80 prototype neighbours within R"), "{text}");
    assert!(text.contains("γ of water") && text.contains("0.07280 N/m"), "{text}");
    assert!(text.contains("discrete ratio 1.0500 (γ simulated ÷ continuum estimate; cosine measured at k = 1.2–2.0)"));
    let o = sphrs(&["info", scene, "--set", "simulation.interaction_ratio=1.55"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("discrete ratio 1.0485"), "{text}");
    // Each phase's ν, and for a solid whether its wall slips (docs/scene-format.md).
    assert!(text.contains("wall friction ν = 1e-5 m²/s"), "{text}");
    let o = sphrs(&["info", scene, "--set", "phase[2].viscosity=0"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("wall friction ν = 0 (free slip)"), "{text}");
    let o = sphrs(&["wetting", scene, "--set", "simulation.wetting_relation=paper"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("`paper` (*) is the relation"), "{text}");
    // Outside the calibration's set-up the measured relation gives way to the vacuum one.
    let o = sphrs(&["wetting", scene, "--set", "simulation.kernel=poly6_spiky"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("`vacuum` (*) is the relation") && text.contains("70.0° *"), "{text}");
    assert!(text.contains("(2) the measured wetting calibration was made with kernel = \"cubic\""), "{text}");
}

#[test]
fn surface_peels_layers_into_ply_files() {
    let out = temp_dir("surface");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/surface_layers.toml");
    let o = sphrs(&["surface", scene, "--layers", "3", "--out", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    println!("{stdout}");
    let mut total = 0;
    for name in ["layer_00", "layer_01", "layer_02", "rest"] {
        let bytes = std::fs::read(out.join(format!("{name}.ply"))).unwrap();
        let snap = sph_core::io::ply::read_ply(&bytes).unwrap();
        assert!(!snap.is_empty(), "{name} is empty");
        total += snap.len();
    }
    // Every fluid particle lands in exactly one file; the outer layer is the largest.
    let first = stdout.lines().next().unwrap();
    assert!(first.contains(&format!("{total} fluid particles")), "{first}");
    let o = sphrs(&["surface", scene, "--time=-1"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--time must be a time ≥ 0"));
}

#[test]
fn backend_is_chosen_by_name_and_an_unknown_one_lists_the_available() {
    let coarse = ["--set", "simulation.particle_spacing=0.12"];
    let o = sphrs(&[&["info", &scene(), "--backend", "cpu"][..], &coarse].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("backend          cpu"));
    for command in ["run", "info", "bench"] {
        let o = sphrs(&[&[command, &scene(), "--backend", "vulkan"][..], &coarse].concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{command}: {err}");
        assert!(err.contains("unknown backend \"vulkan\"; available: cpu, gpu, auto"), "{command}: {err}");
    }
}

/// `--backend gpu`: info prints the device and its limits, bench's JSON names the adapter, a
/// scene with a feature the GPU backend lacks is refused naming it, and `auto` on that scene
/// runs on the CPU with a notice. Without an adapter (and without SPHRS_REQUIRE_GPU=1) the
/// error must say how to get one, and the rest is skipped.
#[test]
fn the_gpu_backend_from_the_command_line() {
    let coarse = ["--set", "simulation.particle_spacing=0.15"];
    let o = sphrs(&[&["info", &scene(), "--backend", "gpu"][..], &coarse].concat());
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    if !o.status.success() && std::env::var("SPHRS_REQUIRE_GPU").as_deref() != Ok("1") {
        assert!(err.contains("no GPU adapter found") && err.contains("mesa-vulkan-drivers"), "{err}");
        eprintln!("skipped: {err}");
        return;
    }
    assert!(o.status.success(), "{err}");
    for line in ["backend          gpu", "device           ", "storage buffers per stage", "bytes per fluid particle"] {
        assert!(out.contains(line), "info lacks {line:?}:\n{out}");
    }
    let o = sphrs(
        &[&["bench", &scene(), "--backend", "gpu", "--json", "--steps", "2", "--warmup", "1"][..], &coarse].concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).expect("bench prints JSON");
    assert_eq!(report["backend"], "gpu");
    assert!(report["adapter"].as_str().is_some_and(|a| !a.is_empty()), "{report}");
    assert!(
        report["ms_per_step"].as_f64().is_some_and(|t| t > 0.0)
            && report["engine_bytes_per_fluid_particle"].as_f64().is_some()
    );
    let tap = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dripping_tap.toml");
    let o = sphrs(&["info", tap, "--backend", "gpu"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("emitters") && err.contains("--backend cpu"), "{err}");
    let o = sphrs(&["info", tap, "--backend", "auto"]);
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "{err}");
    assert!(
        out.contains("backend          cpu") && err.contains("auto: running on the CPU") && err.contains("emitters"),
        "{err}"
    );
}

/// Exit codes say what happened: 2 bad input (a missing scene, `--threads` beyond reason, at
/// once), 3 a diverged run (ν = 1e7 m²/s in the tank: the error names the step, the particle and
/// the viscosity limit Δt ≤ 0.125·h²/ν, before the wall guard can hide it), 4 output that
/// cannot be written.
#[test]
fn exit_codes_say_what_happened() {
    let tank = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/hydrostatic_tank.toml");
    let o = sphrs(&["run", "scenes/no_such_scene.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let o = sphrs(&["bench", tank, "--threads", "100000"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--threads 100000: give 1 to"), "{err}");
    let out = temp_dir("diverged");
    let diverging = ["simulation.particle_spacing=0.05", "simulation.duration=0.1", "phase[0].viscosity=1e7"];
    let mut args = vec!["run", tank, "--quiet", "--out", out.to_str().unwrap()];
    for s in &diverging {
        args.extend(["--set", s]);
    }
    let o = sphrs(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("step 1 ") && err.contains("particle id") && err.contains("0.125·h²/ν"), "{err}");
    assert!(out.join("frames/frame_00000.ply").is_file(), "the frames before the blow-up stay");
    let o = sphrs(&["run", tank, "--quiet", "--out", "/dev/null/sphrs", "--set", "simulation.particle_spacing=0.1"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{err}");
    assert!(err.contains("/dev/null/sphrs"), "{err}");
}
