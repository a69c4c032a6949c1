//! `sphrs soak` (docs/validation.md, "Soak"): a clean scene passes with its figures, and each
//! check can fail — a run that diverges, fluid that leaks through a wall — without stopping
//! the scenes after it.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sphrs(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sphrs")).args(args).output().expect("sphrs runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sphrs-soak-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const TANK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/hydrostatic_tank.toml");

/// scenes/hydrostatic_tank.toml at Δx = 5 cm (800 fluid particles) with `replacements`
/// applied, written to `dir/name.toml`.
fn tank_variant(dir: &Path, name: &str, replacements: &[(&str, &str)]) -> String {
    let mut text =
        std::fs::read_to_string(TANK).unwrap().replace("particle_spacing = 0.025", "particle_spacing = 0.05");
    for (from, to) in replacements {
        assert!(text.contains(from), "the tank scene has `{from}`");
        text = text.replacen(from, to, 1);
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

fn records(o: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON record a line"))
        .collect()
}

/// The dam break for a quarter of its duration: every check passes, the line and the table
/// carry the figures, and the JSON record balances.
#[test]
fn a_clean_scene_passes_with_its_figures() {
    let o = sphrs(&["soak", "--only", "dam_break", "--duration-factor", "0.25"]);
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "{out}\n{err}");
    assert!(out.lines().next().unwrap().starts_with("dam_break: ok — "), "{out}");
    assert!(out.contains("| scene | size | fluid (start → end) | frames |"), "{out}");
    let row = out.lines().find(|l| l.starts_with("| dam_break |")).expect("a table row");
    assert!(row.contains("| Δx = 0.1 |") && row.contains("25/25") && row.ends_with("| ok |"), "{row}");
    assert!(err.contains("soak 1/1: dam_break") && err.contains("container: closed vessel + h"), "{err}");

    let o = sphrs(&["soak", "--only", "dam_break", "--duration-factor", "0.25", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = &records(&o)[0];
    assert_eq!(r["ok"], true, "{r}");
    // 2 s at 50 fps, a quarter of it.
    assert_eq!((r["frames"].as_u64(), r["frames_planned"].as_u64()), (Some(25), Some(25)), "{r}");
    assert_eq!((r["non_finite"].as_u64(), r["outside"].as_u64()), (Some(0), Some(0)), "{r}");
    assert_eq!(r["fluid_end"].as_i64(), r["expected_fluid"].as_i64(), "{r}");
    assert_eq!(r["fluid_start"], r["fluid_end"], "a closed tank keeps its fluid: {r}");
    let speed = r["max_speed"].as_f64().unwrap();
    assert!(speed > 1.0 && speed < 20.0, "the column collapses at a few m/s: {r}");
}

/// Three tanks in one soak: one whose viscosity blows the run up (ν = 1e7 m²/s, the
/// divergence error of tests/cli.rs), one at 300 g with a one-layer wall and no wall guard,
/// whose water squirts through the floor within the first frame (a deterministic leak: a third
/// of its particles end up beyond the wall), and a plain one after them, which still runs and
/// passes. Exit code 3.
#[test]
fn a_diverging_and_a_leaking_scene_fail_and_the_soak_goes_on() {
    let dir = temp_dir("failing");
    let diverging = tank_variant(
        &dir,
        "diverging",
        &[("viscosity = 0.01", "viscosity = 1e7"), ("duration = 3.0", "duration = 0.1")],
    );
    let leaking = tank_variant(
        &dir,
        "leaking",
        &[
            ("gravity = [0.0, -9.81, 0.0]", "gravity = [0.0, -3000.0, 0.0]"),
            // Adaptive steps and no speed bound keep the run going while the water goes through.
            ("xsph = 0.3", "xsph = 0.3\nwall_guard = false\ntime_step = \"adaptive\"\nmax_speed = 1e5"),
            ("layers = 2", "layers = 1"),
            ("duration = 3.0", "duration = 0.02"),
        ],
    );
    let plain = tank_variant(&dir, "plain", &[("duration = 3.0", "duration = 0.2")]);
    let o = sphrs(&[
        "soak",
        "--json",
        "--duration-factor",
        "1",
        "--scene",
        &diverging,
        "--scene",
        &leaking,
        "--scene",
        &plain,
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("soak: 2 of 3 scenes failed: diverging, leaking"), "{err}");
    let r = records(&o);
    assert_eq!(r.len(), 3, "{r:?}");
    let failures = |r: &Value| {
        r["failures"].as_array().unwrap().iter().map(|f| f.as_str().unwrap().to_owned()).collect::<Vec<_>>()
    };

    assert_eq!((r[0]["scene"].as_str(), r[0]["ok"].as_bool()), (Some("diverging"), Some(false)));
    let f = failures(&r[0]);
    assert!(
        f.len() == 1 && f[0].starts_with("the run stopped in frame 1: step ") && f[0].contains("0.125·h²/ν"),
        "{f:?}"
    );
    assert_eq!(r[0]["frames"], 0, "{}", r[0]);

    assert_eq!((r[1]["scene"].as_str(), r[1]["ok"].as_bool()), (Some("leaking"), Some(false)));
    let outside = r[1]["outside"].as_u64().unwrap();
    assert!(outside > 50, "{}", r[1]);
    let f = failures(&r[1]);
    assert!(f.iter().any(|f| f.contains("particles outside the closed vessel + h")), "{f:?}");
    assert!(!f.iter().any(|f| f.contains("NaN") || f.contains("fluid count")), "only the leak: {f:?}");

    assert_eq!((r[2]["scene"].as_str(), r[2]["ok"].as_bool()), (Some("plain"), Some(true)), "{}", r[2]);
    assert_eq!(r[2]["frames"], 10);

    // The text form says the same in its lines and table.
    let o = sphrs(&["soak", "--duration-factor", "1", "--scene", &leaking]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(3), "{out}");
    assert!(out.starts_with("leaking: FAIL: ") && out.contains("| leaking |") && out.contains("| FAIL: "), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bad input is refused with exit code 2 before anything runs: an unknown --only name (the
/// valid names listed), a duration factor that is not positive, a scene that does not load.
#[test]
fn bad_input_is_refused() {
    let o = sphrs(&["soak", "--only", "dam_brake"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--only dam_brake: no such scene") && err.contains("dam_break, dripping_tap"), "{err}");
    for factor in ["0", "-1", "NaN"] {
        let o = sphrs(&["soak", "--only", "dam_break", &format!("--duration-factor={factor}")]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{factor}: {err}");
        assert!(err.contains("--duration-factor"), "{err}");
    }
    let o = sphrs(&["soak", "--scene", "no/such/scene.toml"]);
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(out.contains("scene: FAIL: does not start: ") && out.contains("no/such/scene.toml"), "{out}");
}
