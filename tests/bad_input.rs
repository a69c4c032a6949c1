//! Bad scene input fails at load with an error that names the problem, the key and the line.

use sph_core::scene::{SceneSource, load::SourceFormat};

const GOOD: &str = r#"format = "sphrs-scene/1"

[simulation]
particle_spacing = 0.05
fps = 50
substeps = 20

[[phase]]
name = "water"
kind = "fluid"

[[phase]]
name = "wall"
kind = "solid"

[[fluid]]
phase = "water"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [0.5, 0.5, 0.5] }

[[solid]]
phase = "wall"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [1.0, 1.0, 1.0] }
inside = true
"#;

fn load_error(text: &str) -> String {
    let src = SceneSource::from_text("bad.toml", SourceFormat::Toml, text);
    match src.load(&[]) {
        Ok(_) => panic!("scene should have been rejected:\n{text}"),
        Err(e) => {
            let msg = e.to_string();
            println!("{msg}");
            msg
        }
    }
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("needle in text") + 1
}

#[test]
fn the_good_scene_loads() {
    let (scene, warnings) = SceneSource::from_text("good.toml", SourceFormat::Toml, GOOD).load(&[]).unwrap();
    assert_eq!(scene.phases.len(), 2);
    assert!(warnings.is_empty(), "{warnings:?}");
}

#[test]
fn unknown_key_names_the_key_and_its_line() {
    let text = GOOD.replace("fps = 50", "fps = 50\nsubstepz = 3");
    let msg = load_error(&text);
    assert!(msg.contains("substepz"), "{msg}");
    assert!(msg.contains(&format!("line {}", line_of(&text, "substepz"))), "{msg}");
    assert!(msg.contains("expected one of"), "{msg}");
}

#[test]
fn missing_phase_names_the_entry_and_the_defined_phases() {
    let text = GOOD.replace("phase = \"water\"", "phase = \"milk\"");
    let msg = load_error(&text);
    assert!(msg.contains("fluid[0].phase") && msg.contains("milk"), "{msg}");
    assert!(msg.contains(&format!("line {}", line_of(&text, "\"milk\""))), "{msg}");
    assert!(msg.contains("\"water\"") && msg.contains("\"wall\""), "{msg}");
}

#[test]
fn negative_spacing_says_what_would_be_valid() {
    let text = GOOD.replace("particle_spacing = 0.05", "particle_spacing = -0.05");
    let msg = load_error(&text);
    assert!(msg.contains("simulation.particle_spacing") && msg.contains("positive"), "{msg}");
    assert!(msg.contains(&format!("line {}", line_of(&text, "particle_spacing"))), "{msg}");
}

#[test]
fn malformed_value_names_the_type_expected() {
    let text = GOOD.replace("fps = 50", "fps = \"fifty\"");
    let msg = load_error(&text);
    assert!(msg.contains("simulation.fps") && msg.contains("expected f32"), "{msg}");
    assert!(msg.contains(&format!("line {}", line_of(&text, "fifty"))), "{msg}");

    let text = GOOD.replace("max = [0.5, 0.5, 0.5]", "max = [0.5, 0.5]");
    let msg = load_error(&text);
    assert!(msg.contains("fluid[0].shape") && msg.contains("length 3"), "{msg}");
}

#[test]
fn broken_toml_gives_the_line() {
    let text = GOOD.replace("fps = 50", "fps = = 50");
    let msg = load_error(&text);
    assert!(msg.contains("not valid TOML") && msg.contains(&format!("line {}", line_of(&text, "= ="))), "{msg}");
}

#[test]
fn wrong_format_and_unknown_shape_and_time_step_beyond_cfl() {
    let msg = load_error(&GOOD.replace("sphrs-scene/1", "sphrs-scene/9"));
    assert!(msg.contains("format") && msg.contains("sphrs-scene/1"), "{msg}");
    let msg = load_error(&GOOD.replace(
        "type = \"box\", min = [0.0, 0.0, 0.0], max = [0.5",
        "type = \"cone\", min = [0.0, 0.0, 0.0], max = [0.5",
    ));
    assert!(msg.contains("cone") && msg.contains("box"), "{msg}");
    let msg = load_error(&GOOD.replace("substeps = 20", "substeps = 1"));
    assert!(msg.contains("CFL") && msg.contains("substeps ≥"), "{msg}");
}

#[test]
fn overrides_apply_and_bad_overrides_are_named() {
    let src = SceneSource::from_text("good.toml", SourceFormat::Toml, GOOD);
    let set = |s: &str| s.parse::<sph_core::scene::Override>().unwrap();
    let (scene, _) = src
        .load(&[set("simulation.particle_spacing=0.04"), set("phase[0].viscosity=0.5"), set("simulation.kernel=cubic")])
        .unwrap();
    assert_eq!(scene.simulation.particle_spacing, 0.04);
    assert_eq!(scene.phases[0].viscosity, 0.5);
    assert_eq!(scene.simulation.kernel, sph_core::scene::KernelChoice::Cubic);
    let err = src.load(&[set("phase[5].viscosity=0.5")]).unwrap_err().to_string();
    println!("{err}");
    assert!(err.contains("--set phase[5].viscosity=0.5") && err.contains("2 entries"), "{err}");
    let err = src.load(&[set("simulation.particle_spacing=-1")]).unwrap_err().to_string();
    assert!(err.contains("particle_spacing") && err.contains("positive"), "{err}");
}

#[test]
fn json_scenes_use_the_same_schema() {
    let value: serde_json::Value = toml::from_str(GOOD).unwrap();
    let json = serde_json::to_string(&value).unwrap();
    let (scene, _) = SceneSource::from_text("good.json", SourceFormat::Json, json.clone()).load(&[]).unwrap();
    assert_eq!(scene.fluids.len(), 1);
    // Pretty-printed, so every key has a line of its own.
    let pretty = serde_json::to_string_pretty(&value).unwrap();
    let bad = pretty.replace("\"fps\"", "\"fpz\"");
    let err = SceneSource::from_text("bad.json", SourceFormat::Json, bad.clone()).load(&[]).unwrap_err().to_string();
    println!("{err}");
    assert!(err.contains("simulation.fpz") && err.contains(&format!("line {}", line_of(&bad, "fpz"))), "{err}");
    let bad = pretty.replace("\"particle_spacing\": 0.05", "\"particle_spacing\": -0.05");
    let err = SceneSource::from_text("bad.json", SourceFormat::Json, bad.clone()).load(&[]).unwrap_err().to_string();
    println!("{err}");
    assert!(err.contains(&format!("line {}", line_of(&bad, "particle_spacing"))), "{err}");
    let bad = pretty.replace("\"phase\": \"water\"", "\"phase\": \"milk\"");
    let err = SceneSource::from_text("bad.json", SourceFormat::Json, bad.clone()).load(&[]).unwrap_err().to_string();
    println!("{err}");
    assert!(err.contains("fluid[0].phase") && err.contains(&format!("line {}", line_of(&bad, "milk"))), "{err}");
}

/// GOOD with a water–water entry and `entry` appended.
fn with_interactions(entries: &str) -> String {
    format!("{GOOD}\n[[interaction]]\nphases = [\"water\", \"water\"]\nc = -100.0\n{entries}")
}

#[test]
fn bad_interaction_entries_are_named() {
    let cases: &[(&str, &str)] = &[
        ("[[interaction]]\nphases = [\"water\", \"milk\"]\nc = 1.0\n", "unknown phase \"milk\""),
        ("[[interaction]]\nphases = [\"water\"]\nc = 1.0\n", "exactly two phases"),
        ("[[interaction]]\nphases = [\"water\", \"wall\"]\nc = 1.0\ncontact_angle_deg = 30.0\n", "exactly one of"),
        ("[[interaction]]\nphases = [\"water\", \"wall\"]\n", "exactly one of"),
        ("[[interaction]]\nphases = [\"wall\", \"wall\"]\nc = 1.0\n", "both solids"),
        ("[[interaction]]\nphases = [\"water\", \"wall\"]\ncontact_angle_deg = 200.0\n", "within [0, 180]"),
        ("[[interaction]]\nphases = [\"water\", \"wall\"]\nsurface_tension = 0.07\n", "a fluid with itself"),
        (
            "[[interaction]]\nphases = [\"wall\", \"water\"]\nc = -5.0\n[[interaction]]\nphases = [\"water\", \"wall\"]\nc = -6.0\n",
            "already given by interaction[1]",
        ),
    ];
    for (entry, expected) in cases {
        let text = with_interactions(entry);
        let msg = load_error(&text);
        assert!(msg.contains(expected), "expected `{expected}` in: {msg}");
        assert!(msg.contains("interaction["), "{msg}");
        assert!(msg.contains("line "), "{msg}");
    }
    // The water–water entry itself, twice.
    let msg =
        load_error(&with_interactions("[[interaction]]\nphases = [\"water\", \"water\"]\nsurface_tension = 0.1\n"));
    assert!(msg.contains("already given by interaction[0]"), "{msg}");
    // A contact angle without the fluid's own cohesion.
    let text = format!("{GOOD}\n[[interaction]]\nphases = [\"water\", \"wall\"]\ncontact_angle_deg = 60.0\n");
    let msg = load_error(&text);
    assert!(msg.contains("relative to the fluid's own cohesion"), "{msg}");
    // Interaction settings.
    let msg = load_error(&GOOD.replace("substeps = 20", "substeps = 20\ninteraction_ratio = 0.5"));
    assert!(msg.contains("simulation.interaction_ratio") && msg.contains("[1, 3]"), "{msg}");
    let msg = load_error(&GOOD.replace("substeps = 20", "substeps = 20\ninteraction_model = \"lennard_jones\""));
    assert!(msg.contains("lennard_jones") && msg.contains("cosine"), "{msg}");
    let msg = load_error(&GOOD.replace("substeps = 20", "substeps = 20\ndpd = { a = 2.0 }"));
    assert!(msg.contains("simulation.dpd.a") && msg.contains("both"), "{msg}");
}

/// GOOD plus a film and a gas phase and `bubbles` (TOML entries).
fn with_bubbles(entries: &str) -> String {
    format!(
        "{GOOD}\n[[phase]]\nname = \"soap\"\nkind = \"fluid\"\n\n[[phase]]\nname = \"air\"\nkind = \"fluid\"\n\n{entries}"
    )
}

const BUBBLE: &str = "[[bubble]]\nname = \"b1\"\ncentre = [0.5, 0.5, 0.5]\nradius = 0.25\nfilm_phase = \"soap\"\ngas_phase = \"air\"\nfilm_thickness = 0.01\n";

#[test]
fn bad_bubble_entries_are_named() {
    let src = SceneSource::from_text("good.toml", SourceFormat::Toml, with_bubbles(BUBBLE));
    src.load(&[]).expect("the bubble scene is valid");
    let cases = [
        (BUBBLE.replace("radius = 0.25", "radius = 0.1"), "bubble[0].radius", "at least 3 particle spacings"),
        (
            BUBBLE.replace("film_phase = \"soap\"", "film_phase = \"soup\""),
            "bubble[0].film_phase",
            "unknown phase \"soup\"",
        ),
        (
            BUBBLE.replace("gas_phase = \"air\"", "gas_phase = \"wall\""),
            "bubble[0].gas_phase",
            "a Fluid phase is needed",
        ),
        (
            BUBBLE.replace("film_thickness = 0.01", "film_thickness = 0.01\nfilm_volume = 1e-4"),
            "bubble[0].film_volume",
            "exactly one of",
        ),
        (
            BUBBLE.replace("film_thickness = 0.01", "film_thickness = -0.01"),
            "bubble[0].film_thickness",
            "positive thickness",
        ),
        (format!("{BUBBLE}\n{BUBBLE}"), "bubble[1].name", "already bubble[0]"),
        (
            format!("{BUBBLE}\n[[pop]]\nbubble = \"b2\"\ntime = 0.5\n"),
            "pop[0].bubble",
            "bubble \"b2\" does not exist; the scene's bubbles are [\"b1\"]",
        ),
        (format!("{BUBBLE}\n[[pop]]\nbubble = \"b1\"\ntime = 99.0\n"), "pop[0].time", "within [0, duration"),
    ];
    for (entries, key, message) in cases {
        let text = with_bubbles(&entries);
        let msg = load_error(&text);
        assert!(msg.contains(key), "expected key {key} in: {msg}");
        assert!(msg.contains(message), "expected \"{message}\" in: {msg}");
    }
    let msg = load_error(&GOOD.replace("[simulation]", "[simulation.surface]\nr1 = 0.0\n\n[simulation]"));
    assert!(msg.contains("simulation.surface.r1") && msg.contains("0.95"), "{msg}");
}

#[test]
fn a_film_the_surface_cannot_hold_fails_at_load() {
    // A 5Δx bubble has a few hundred surface particles of Δx³ each; a 1 m³ film needs far more.
    let text = with_bubbles(&BUBBLE.replace("film_thickness = 0.01", "film_volume = 1.0"));
    let (scene, _) = SceneSource::from_text("film.toml", SourceFormat::Toml, &text).load(&[]).unwrap();
    let msg = match sph_core::Simulation::new(scene) {
        Ok(_) => panic!("a film of 1 m³ should not fit"),
        Err(e) => e.to_string(),
    };
    println!("{msg}");
    assert!(msg.contains("bubble[0].film_volume") && msg.contains("surface particles hold at most"), "{msg}");
}

/// GOOD with one more solid entry.
fn with_solid(entry: &str) -> String {
    format!("{GOOD}\n[[solid]]\nphase = \"wall\"\n{entry}\n")
}

#[test]
fn bad_mesh_files_are_named_with_the_entry() {
    let dir = std::env::temp_dir().join(format!("sphrs-bad-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Missing file: the entry, the path and the OS error.
    let missing = dir.join("missing.obj");
    let msg = load_error(&with_solid(&format!("shape = {{ type = \"mesh\", path = \"{}\" }}", missing.display())));
    assert!(msg.contains("solid[1].shape") && msg.contains("missing.obj") && msg.contains("No such file"), "{msg}");
    // An open mesh (a cube without its top) cannot be a container or a fluid volume.
    let open = dir.join("open.obj");
    let cube = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
                f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 4 8 7 3\nf 1 5 8 4\n";
    let without_top = cube.replace("f 4 8 7 3\n", "");
    std::fs::write(&open, without_top).unwrap();
    let entry = format!("shape = {{ type = \"mesh\", path = \"{}\" }}\ninside = true", open.display());
    let msg = load_error(&with_solid(&entry));
    assert!(msg.contains("solid[1].shape") && msg.contains("open"), "{msg}");
    let fluid = GOOD.replace(
        "shape = { type = \"box\", min = [0.0, 0.0, 0.0], max = [0.5, 0.5, 0.5] }",
        &format!("shape = {{ type = \"mesh\", path = \"{}\", scale = 0.5 }}", open.display()),
    );
    let msg = load_error(&fluid);
    assert!(msg.contains("fluid[0].shape") && msg.contains("open"), "{msg}");
    // A malformed file: its line.
    let broken = dir.join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 x\nf 1 2 3\n").unwrap();
    let msg = load_error(&with_solid(&format!("shape = {{ type = \"mesh\", path = \"{}\" }}", broken.display())));
    assert!(msg.contains("solid[1].shape") && msg.contains("line 2"), "{msg}");
    // The closed cube loads, relative to the scene file's directory.
    std::fs::write(dir.join("cube.obj"), cube).unwrap();
    let scene_file = dir.join("scene.toml");
    std::fs::write(&scene_file, with_solid("shape = { type = \"mesh\", path = \"cube.obj\", scale = 0.2 }")).unwrap();
    SceneSource::from_file(&scene_file).and_then(|s| s.load(&[])).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_keyframes_and_cuts_are_named() {
    let sphere = "shape = { type = \"sphere\", centre = [0.5, 0.8, 0.5], radius = 0.1 }";
    let msg = load_error(&with_solid(&format!("{sphere}\nkeyframes = [{{ time = 1.0 }}, {{ time = 0.5 }}]")));
    assert!(msg.contains("solid[1].keyframes[1].time") && msg.contains("increasing time order"), "{msg}");
    let msg = load_error(&with_solid(&format!(
        "{sphere}\nkeyframes = [{{ time = 0.0, angle_deg = 30.0, axis = [0.0, 0.0, 0.0] }}]"
    )));
    assert!(msg.contains("solid[1].keyframes[0].axis"), "{msg}");
    let msg =
        load_error(&with_solid(&format!("{sphere}\nkeep = [{{ point = [0.0, 0.0, 0.0], normal = [0.0, 0.0, 0.0] }}]")));
    assert!(msg.contains("solid[1].keep[0]"), "{msg}");
    let msg = load_error(&with_solid(
        "shape = { type = \"cylinder\", base = [0.5, 0.5, 0.5], axis = [0.0, 0.0, 0.0], radius = 0.1 }",
    ));
    assert!(msg.contains("solid[1].shape") && msg.contains("non-zero axis"), "{msg}");
    let msg =
        load_error(&with_solid("shape = { type = \"ellipsoid\", centre = [0.5, 0.5, 0.5], radii = [0.1, -0.1, 0.1] }"));
    assert!(msg.contains("solid[1].shape") && msg.contains("positive radii"), "{msg}");
    let msg = load_error(
        &GOOD.replace("substeps = 20", "substeps = 20\ndomain = { min = [0.0, 0.0, 0.0], max = [1.0, 0.0, 1.0] }"),
    );
    assert!(msg.contains("simulation.domain"), "{msg}");
}

#[test]
fn a_film_forming_emitter_needs_its_fraction_and_phase() {
    let emitter = "[[emitter]]\nphase = \"water\"\ncentre = [0.5, 0.8, 0.5]\ndirection = [0.0, -1.0, 0.0]\nradius = 0.1\nspeed = 0.5\n";
    let msg = load_error(&format!("{GOOD}\n{emitter}film_phase = \"water\"\n"));
    assert!(msg.contains("emitter[0].film_fraction"), "{msg}");
    let msg = load_error(&format!("{GOOD}\n{emitter}film_fraction = 0.5\n"));
    assert!(msg.contains("emitter[0].film_phase"), "{msg}");
    let msg = load_error(&format!("{GOOD}\n{emitter}film_phase = \"water\"\nfilm_fraction = 1.5\n"));
    assert!(msg.contains("emitter[0].film_fraction") && msg.contains("(0, 1]"), "{msg}");
    let msg = load_error(&format!("{GOOD}\n{emitter}film_phase = \"wall\"\nfilm_fraction = 0.5\n"));
    assert!(msg.contains("emitter[0].film_phase"), "{msg}");
}

#[test]
fn a_fixed_step_above_the_capillary_step_is_warned_with_the_stable_one() {
    // The wetting scene's water (γ = 0.0728 N/m at Δx = 0.07 mm) has a capillary step of
    // 27 µs; it runs at 5 µs. At 33 µs (still within the CFL bound) the build warns and says
    // what would be stable.
    let path = format!("{}/scenes/wetting.toml", env!("CARGO_MANIFEST_DIR"));
    let sim = sph_core::Simulation::from_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert!(sim.info().time_step_note.is_none(), "{:?}", sim.info().time_step_note);
    let coarse: Vec<sph_core::scene::Override> = vec!["simulation.substeps=30".parse().unwrap()];
    let sim = sph_core::Simulation::from_file(&path, &coarse).unwrap_or_else(|e| panic!("{e}"));
    let note = sim.info().time_step_note.expect("Δt = 33 µs is above the capillary step");
    println!("{note}");
    assert!(note.contains("capillary step") && note.contains("simulation.substeps ≥"), "{note}");
    // At 10 µs, 0.37 of the capillary step: stable, but past where its asked contact angles
    // hold; the note names them and the step that keeps them.
    let longer: Vec<sph_core::scene::Override> = vec!["simulation.substeps=100".parse().unwrap()];
    let sim = sph_core::Simulation::from_file(&path, &longer).unwrap_or_else(|e| panic!("{e}"));
    let note = sim.info().time_step_note.expect("Δt = 10 µs is past where asked angles hold");
    println!("{note}");
    assert!(note.contains("contact_angle_deg") && note.contains("simulation.substeps ≥ 183"), "{note}");
}

#[test]
fn an_adaptive_step_keeps_asked_contact_angles_within_a_fifth_of_the_capillary_step() {
    // The wetting scene asks for contact angles: made adaptive with few substeps, its steps
    // stay at 0.2 of the capillary step (half of it in a scene that asks for none).
    let path = format!("{}/scenes/wetting.toml", env!("CARGO_MANIFEST_DIR"));
    let sets: Vec<sph_core::scene::Override> =
        ["simulation.time_step=\"adaptive\"", "simulation.substeps=1"].iter().map(|s| s.parse().unwrap()).collect();
    let mut sim = sph_core::Simulation::from_file(&path, &sets).unwrap_or_else(|e| panic!("{e}"));
    let capillary = sim.model().clock.capillary_dt.expect("the water has surface tension");
    let dt = sim.step().unwrap_or_else(|e| panic!("{e}")).dt as f64;
    println!("adaptive Δt = {dt:.3e} s against the capillary step {capillary:.3e} s: {:.3}", dt / capillary);
    assert!(
        dt <= 0.2 * capillary * (1.0 + 1e-5) && dt > 0.15 * capillary,
        "Δt = {:.3} of the capillary step",
        dt / capillary
    );
    assert!(sim.info().time_step_note.is_none());
}

/// A coefficient that single precision cannot hold (found by tests/fuzz.rs): a fluid so dense
/// that its `surface_tension` resolves to a c that rounds to 0, and a contact angle relative to
/// that cohesion, is refused at the entry with the figure, not a panic in the model's build.
#[test]
fn a_coefficient_single_precision_cannot_hold_is_refused_at_its_entry() {
    let text = GOOD.replace("kind = \"fluid\"", "kind = \"fluid\"\nrest_density = 3.4e38")
        + "\n[[interaction]]\nphases = [\"water\", \"water\"]\nsurface_tension = 0.07\n\
           [[interaction]]\nphases = [\"water\", \"wall\"]\ncontact_angle_deg = 70.0\n";
    let scene = SceneSource::from_text("dense.toml", SourceFormat::Toml, &text).load(&[]).map(|(s, _)| s);
    let error = scene.and_then(|s| sph_core::Model::build(&s).map(|_| ())).expect_err("refused");
    let msg = error.to_string();
    println!("{msg}");
    assert!(msg.contains("interaction[0]") && msg.contains("single precision"), "{msg}");
}

/// A spacing past single precision's reach (found by tests/fuzz.rs: 3.4e38 made h infinite and
/// the lattice sum loop for ever) is refused with the range.
#[test]
fn a_spacing_beyond_single_precision_is_refused_not_looped_on() {
    for spacing in ["3.4e38", "1e-9", "2000.0"] {
        let msg = load_error(&GOOD.replace("particle_spacing = 0.05", &format!("particle_spacing = {spacing}")));
        assert!(msg.contains("particle_spacing") && msg.contains("within [1e-6, 1000]"), "{msg}");
    }
}
