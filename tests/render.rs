//! The preview renderer: a fixed small scene renders to the same image every time and at
//! any thread count (hash), covers the pixels its geometry predicts, a camera that sees
//! nothing and bad `[camera]` keys fail naming `camera`, and `sphrs render` / `sphrs run
//! --preview` write the PNGs and the contact sheet of a short dam break.

use sph_core::glam::Vec3;
use sph_core::io::{KIND_BOUNDARY, KIND_FLUID, Snapshot};
use sph_core::scene::{CameraSettings, ColourBy, SceneSource, load::SourceFormat};
use sphrs::render::{self, Camera, Colouring, RenderError, Rendered, Style};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Sphere radius of the fixed scene (m): Δx = 0.4 m.
const R: f32 = 0.2;
/// Eye distance from the particles' plane (m).
const EYE_Z: f32 = 5.0;
/// Grid step of the fixed scene (m): 0.1 m of gap between neighbouring spheres.
const STEP: f32 = 0.5;

fn push(s: &mut Snapshot, p: [f32; 3], v: [f32; 3], phase: u32, kind: u8) {
    let id = s.len() as u32;
    s.position.push(p);
    s.velocity.push(v);
    s.density.push(1000.0 + id as f32);
    s.pressure.push(10.0 * id as f32);
    s.id.push(id);
    s.phase.push(phase);
    s.kind.push(kind);
    s.surface.push((id % 2) as u8);
    s.film.push(0.0);
}

/// Nine fluid particles by hand on a 3×3 grid in the z = 0 plane, two phases alternating.
fn nine() -> Snapshot {
    let mut s = Snapshot { time: 0.25, ..Default::default() };
    for k in 0..9 {
        let (x, y) = ((k % 3) as f32 - 1.0, (k / 3) as f32 - 1.0);
        push(&mut s, [x * STEP, y * STEP, 0.0], [x, y, 0.0], (k % 2) as u32, KIND_FLUID);
    }
    s
}

fn head_on(width: u32, height: u32) -> Camera {
    Camera::look_at(Vec3::new(0.0, 0.0, EYE_Z), Vec3::ZERO, Vec3::Y, 40.0, width, height).unwrap()
}

fn style(by: ColourBy) -> Style {
    let colouring =
        Colouring { by, range: None, phase_colours: vec![[0.8, 0.1, 0.1], [0.1, 0.3, 0.9], [0.5, 0.5, 0.5]] };
    Style { colouring, show_boundary: true, radius: R, surfaces: None }
}

fn with_threads<T: Send>(n: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("a thread pool").install(f)
}

/// The on-screen area (pixels²) of a sphere of radius `r` whose centre is `dist` from the eye
/// at `theta` off the optical axis, for a focal length of `f` pixels: the projection is an
/// ellipse with semi-axes f·sinα·cosα/(cos²θ − sin²α) and f·sinα/√(cos²θ − sin²α),
/// sin α = r/dist (on the axis both are f·tan α).
fn projected_area(f: f64, r: f64, dist: f64, theta: f64) -> f64 {
    let s = r / dist;
    let c = (1.0 - s * s).sqrt();
    let k = theta.cos().powi(2) - s * s;
    std::f64::consts::PI * f * f * s * s * c / k.powf(1.5)
}

/// The FNV-1a hash of the fixed scene at 640×480 coloured by phase, on x86_64 Linux. A change
/// of the renderer's output changes it; update it together with docs/rendering.md when the
/// change is meant.
const FIXED_SCENE_HASH: u64 = 0xa0f9_227b_944d_a87e;

#[test]
fn fixed_scene_renders_the_same_image_every_time_and_at_any_thread_count() {
    let snap = nine();
    let cam = head_on(640, 480);
    let st = style(ColourBy::Phase);
    let first = render::render(&snap, &cam, &st).unwrap();
    let again = render::render(&snap, &cam, &st).unwrap();
    let one = with_threads(1, || render::render(&snap, &cam, &st).unwrap());
    let two = with_threads(2, || render::render(&snap, &cam, &st).unwrap());
    println!(
        "fixed scene: hash {:016x} (again {:016x}, 1 thread {:016x}, 2 threads {:016x})",
        first.hash(),
        again.hash(),
        one.hash(),
        two.hash()
    );
    assert_eq!(first.image.as_raw(), again.image.as_raw());
    assert_eq!(first.hash(), one.hash());
    assert_eq!(first.hash(), two.hash());
    if cfg!(all(target_arch = "x86_64", target_os = "linux")) {
        assert_eq!(first.hash(), FIXED_SCENE_HASH, "the fixed scene's image changed: {:016x}", first.hash());
    }
    // The middle sphere (phase 0, red) and its right neighbour (phase 1, blue) keep their hues.
    let mid = first.image.get_pixel(320, 240).0;
    assert!(mid[0] > 2 * mid[1] && mid[0] > mid[2], "phase 0 is red: {mid:?}");
    let step_px = (cam.focal() * STEP / EYE_Z) as u32;
    let right = first.image.get_pixel(320 + step_px, 240).0;
    assert!(right[2] > right[0] && right[2] > right[1], "phase 1 is blue: {right:?}");
    // Lit from the top left: the upper-left half of a sphere is brighter than the lower right.
    let r_px = (cam.focal() * R / EYE_Z) as u32;
    let (ul, lr) = (
        first.image.get_pixel(320 - r_px / 2, 240 - r_px / 2).0,
        first.image.get_pixel(320 + r_px / 2, 240 + r_px / 2).0,
    );
    assert!(ul[0] > lr[0], "upper left {ul:?} brighter than lower right {lr:?}");
}

#[test]
fn a_dense_lattice_is_identical_at_1_2_and_4_threads() {
    // Overlapping spheres along every line of sight: the depth tests and their tie-breaking
    // decide most pixels, and tiles share particles.
    let mut snap = Snapshot::default();
    let n = 20;
    for k in 0..n * n * n {
        let (x, y, z) = (k % n, (k / n) % n, k / (n * n));
        let p = [x as f32 * 0.1, y as f32 * 0.1, z as f32 * 0.1];
        push(&mut snap, p, [0.0, -(y as f32), 0.0], (x % 2) as u32, if z == 0 { KIND_BOUNDARY } else { KIND_FLUID });
    }
    for by in [ColourBy::Phase, ColourBy::Speed] {
        let settings = CameraSettings { colour_by: by, width: 320, height: 240, ..Default::default() };
        let (cam, mut st) = render::setup(None, &settings, Some(&snap)).unwrap();
        st.colouring.phase_colours = style(by).colouring.phase_colours;
        let hashes: Vec<u64> = [1, 2, 4]
            .into_iter()
            .map(|t| with_threads(t, || render::render(&snap, &cam, &st).unwrap().hash()))
            .collect();
        println!("{n}³ lattice coloured by {}: hashes {hashes:x?}", by.name());
        assert!(hashes.iter().all(|h| *h == hashes[0]), "{hashes:x?}");
    }
}

#[test]
fn coverage_matches_the_projected_sphere_areas() {
    let snap = nine();
    let cam = head_on(640, 480);
    let frame: Rendered = render::render(&snap, &cam, &style(ColourBy::Phase)).unwrap();
    let f = cam.focal() as f64;
    let expected: f64 = snap
        .position
        .iter()
        .map(|p| {
            let c = Vec3::new(p[0], p[1], p[2] - EYE_Z).as_dvec3();
            projected_area(f, R as f64, c.length(), (c.z.abs() / c.length()).acos())
        })
        .sum();
    let on_axis = 9.0 * std::f64::consts::PI * (f * R as f64 / EYE_Z as f64).powi(2);
    let bg = render::colour::BACKGROUND_SRGB;
    let not_background = frame.image.pixels().filter(|p| p.0[..3] != bg).count();
    let ratio = frame.covered_pixels as f64 / expected;
    println!(
        "coverage: {} px of {} ({:.3} %), expected {expected:.0} px from the ellipses ({on_axis:.0} px as 9·π·(f·R/z)²), \
         ratio {ratio:.4}",
        frame.covered_pixels,
        640 * 480,
        100.0 * frame.coverage()
    );
    assert_eq!(not_background, frame.covered_pixels, "every covered pixel differs from the background");
    // A disc of 26 px radius is counted to well under 1 % by pixel centres.
    assert!((ratio - 1.0).abs() < 0.01, "covered {} px, expected {expected:.0}", frame.covered_pixels);
    assert_eq!(frame.particles_in_view, 9);
}

#[test]
fn boundary_particles_are_drawn_or_hidden() {
    let mut snap = nine();
    // A wall of boundary particles behind the grid, in the third phase (grey).
    for k in 0..49 {
        let (x, y) = ((k % 7) as f32 - 3.0, (k / 7) as f32 - 3.0);
        push(&mut snap, [x * 0.4, y * 0.4, -1.0], [0.0; 3], 2, KIND_BOUNDARY);
    }
    let cam = head_on(320, 240);
    let shown = render::render(&snap, &cam, &style(ColourBy::Density)).unwrap();
    let hidden = render::render(&snap, &cam, &Style { show_boundary: false, ..style(ColourBy::Density) }).unwrap();
    println!("wall behind: {} px covered shown, {} hidden", shown.covered_pixels, hidden.covered_pixels);
    assert!(shown.covered_pixels > 2 * hidden.covered_pixels);
    assert_eq!(hidden.particles_in_view, 9);
    // Coloured by density, the fluid runs through viridis; the wall stays grey.
    let p = shown.image.get_pixel(2, 2).0;
    assert!(p[0] == p[1] && p[1] == p[2] || p[..3] == render::colour::BACKGROUND_SRGB, "{p:?}");
}

#[test]
fn a_camera_pointing_away_sees_nothing() {
    let snap = nine();
    let away = CameraSettings {
        position: Some([0.0, 0.0, EYE_Z]),
        look_at: Some([0.0, 0.0, 2.0 * EYE_Z]),
        ..Default::default()
    };
    let (cam, st) = render::setup(None, &away, Some(&snap)).unwrap();
    let err = render::render(&snap, &cam, &st).unwrap_err();
    println!("{err}");
    assert!(matches!(err, RenderError::SeesNothing { particles: 9, .. }), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("`camera`") && msg.contains("sees nothing"), "{msg}");
}

#[test]
fn render_100k_particles_at_640x480() {
    let n = 47; // 103 823 particles
    let mut snap = Snapshot::default();
    for k in 0..n * n * n {
        let (x, y, z) = (k % n, (k / n) % n, k / (n * n));
        push(&mut snap, [x as f32 * 0.02, y as f32 * 0.02, z as f32 * 0.02], [x as f32 * 0.01, 0.0, 0.0], 0, 0);
    }
    let (cam, st) = render::setup(None, &CameraSettings::default(), Some(&snap)).unwrap();
    let _warm = render::render(&snap, &cam, &st).unwrap();
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        let frame = render::render(&snap, &cam, &st).unwrap();
        best = best.min(start.elapsed().as_secs_f64());
        assert!(frame.coverage() > 0.1);
    }
    println!(
        "render: {} particles at 640×480 in {:.1} ms (best of 3, {} rayon threads)",
        snap.len(),
        best * 1e3,
        rayon::current_num_threads()
    );
    // The goal is well under a second; the bound leaves room for a loaded CI machine.
    assert!(best < 2.0, "{best} s");
}

const SCENE: &str = r#"format = "sphrs-scene/1"

[simulation]
particle_spacing = 0.1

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
shape = { type = "box", min = [-0.1, -0.1, -0.1], max = [0.6, 0.6, 0.6] }
inside = true
"#;

fn load(camera: &str) -> Result<sph_core::Scene, String> {
    let text = format!("{SCENE}\n[camera]\n{camera}\n");
    SceneSource::from_text("camera.toml", SourceFormat::Toml, text).load(&[]).map(|(s, _)| s).map_err(|e| e.to_string())
}

#[test]
fn bad_camera_keys_fail_at_load_naming_the_key() {
    let cases = [
        ("positon = [1.0, 1.0, 1.0]", "camera.positon", "unknown field"),
        ("position = [0.25, 0.25, 0.25]", "camera.position", "must differ from the centre"),
        ("position = [1.0, 1.0, 1.0]\nlook_at = [1.0, 1.0, 1.0]", "camera.position", "must differ from look_at"),
        ("position = [0.25, 3.0, 0.25]\nlook_at = [0.25, 0.0, 0.25]", "camera.up", "parallel to the view"),
        ("up = [0.0, 0.0, 0.0]", "camera.up", "non-zero"),
        ("position = [1.0, 1.0, 1e39]", "camera.position", "finite"),
        ("fov_deg = 0.5", "camera.fov_deg", "(1°, 170°)"),
        ("fov_deg = 175.0", "camera.fov_deg", "(1°, 170°)"),
        ("width = 8", "camera.width", "16..=8192"),
        ("height = 10000", "camera.height", "16..=8192"),
        ("colour_by = \"velocity\"", "camera.colour_by", "phase"),
        ("colour_range = [1.0, 0.0]", "camera.colour_range", "low < high"),
    ];
    for (camera, key, message) in cases {
        let err = load(camera).expect_err(camera);
        println!("{camera:?}: {err}");
        assert!(err.contains(&format!("`{key}`")), "expected `{key}` in: {err}");
        assert!(err.contains(message), "expected `{message}` in: {err}");
    }
    // A good one loads, and a scene written out as JSON (what `sphrs run` keeps) reads back equal.
    let good =
        load("position = [2.0, 1.5, 2.0]\nlook_at = [0.25, 0.2, 0.25]\ncolour_by = \"speed\"\nwidth = 320").unwrap();
    let cam = good.camera.clone().unwrap();
    assert_eq!(
        (cam.width, cam.height, cam.fov_deg, cam.colour_by, cam.show_boundary),
        (320, 480, 40.0, ColourBy::Speed, true)
    );
    let json = serde_json::to_string_pretty(&good).unwrap();
    let back = SceneSource::from_text("scene.json", SourceFormat::Json, json).load(&[]).unwrap().0;
    assert_eq!(back, good);
}

// --- the command line ---

fn sphrs(args: &[&str]) -> std::process::Output {
    // An empty PATH entry: no ffmpeg, whatever this machine has installed.
    let no_tools = std::env::temp_dir().join(format!("sphrs-render-nopath-{}", std::process::id()));
    std::fs::create_dir_all(&no_tools).unwrap();
    Command::new(env!("CARGO_BIN_EXE_sphrs")).args(args).env("PATH", &no_tools).output().expect("sphrs runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sphrs-render-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn dam_break() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml").to_owned()
}

fn run_dam_break(out: &Path, extra: &[&str]) {
    let scene = dam_break();
    let mut args = vec![
        "run",
        scene.as_str(),
        "--out",
        out.to_str().unwrap(),
        "--frames",
        "2",
        "--quiet",
        "--overwrite",
        "--set",
        "simulation.particle_spacing=0.12",
    ];
    args.extend_from_slice(extra);
    let o = sphrs(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn png_size(path: &Path) -> (u32, u32) {
    image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgba8().dimensions()
}

#[test]
fn sphrs_render_writes_pngs_and_a_contact_sheet() {
    let out = temp_dir("cli");
    run_dam_break(&out, &[]);
    assert!(out.join("scene.json").is_file(), "run keeps the scene as JSON");
    let o = sphrs(&["render", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    println!("{err}");
    assert!(o.status.success(), "{err}");
    for k in 0..=2 {
        assert_eq!(png_size(&out.join(format!("preview/frame_{k:05}.png"))), (640, 480));
    }
    // Three 320×240 thumbnails in two columns and two rows, 4 px gaps.
    assert_eq!(png_size(&out.join("preview/contact_sheet.png")), (2 * 320 + 3 * 4, 2 * 240 + 3 * 4));
    assert!(err.contains("ffmpeg is not installed"), "says so when ffmpeg is missing: {err}");
    assert_eq!(err.lines().filter(|l| l.contains("ffmpeg")).count(), 1, "in one line");
    assert!(!out.join("preview.mp4").exists());
    // Rendering again gives the same bytes.
    let before = std::fs::read(out.join("preview/frame_00002.png")).unwrap();
    let o = sphrs(&["render", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success());
    assert_eq!(std::fs::read(out.join("preview/frame_00002.png")).unwrap(), before, "deterministic PNG");

    // Every other frame, smaller, by speed: the stale frame_00001.png goes.
    let o = sphrs(&[
        "render",
        out.to_str().unwrap(),
        "--every",
        "2",
        "--width",
        "320",
        "--height",
        "240",
        "--colour-by",
        "speed",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(png_size(&out.join("preview/frame_00000.png")), (320, 240));
    assert!(out.join("preview/frame_00002.png").is_file());
    assert!(!out.join("preview/frame_00001.png").exists(), "an old render's frame is removed");

    // Without the kept scene: automatic camera and spacing from the particles.
    std::fs::remove_file(out.join("scene.json")).unwrap();
    let o = sphrs(&["render", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("no scene"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn sphrs_run_preview_renders_while_running() {
    let out = temp_dir("run-preview");
    run_dam_break(&out, &["--preview", "--set", "camera.colour_by=pressure", "--set", "camera.width=200"]);
    for k in 0..=2 {
        assert_eq!(png_size(&out.join(format!("preview/frame_{k:05}.png"))), (200, 480));
    }
    assert!(out.join("preview/contact_sheet.png").is_file());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn sphrs_render_bad_input_fails_with_a_message() {
    let out = temp_dir("bad");
    let missing = out.join("nothing-here");
    let o = sphrs(&["render", missing.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("no such directory"), "{err}");

    std::fs::create_dir_all(out.join("frames")).unwrap();
    let o = sphrs(&["render", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("no frame_NNNNN.ply"), "{err}");

    std::fs::write(out.join("frames/frame_00000.ply"), b"ply\nformat ascii 1.0\nend_header\n").unwrap();
    let o = sphrs(&["render", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("frame_00000.ply") && err.contains("not a readable PLY"), "{err}");

    run_dam_break(&out, &[]);
    let away = out.join("away.toml");
    let text = std::fs::read_to_string(dam_break()).unwrap();
    std::fs::write(&away, format!("{text}\n[camera]\nposition = [3.0, 1.0, 10.0]\nlook_at = [3.0, 1.0, 20.0]\n"))
        .unwrap();
    let o = sphrs(&["render", out.to_str().unwrap(), "--scene", away.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("`camera`") && err.contains("sees nothing"), "{err}");
    assert!(err.contains("frame_00000.ply"), "names the frame: {err}");

    for (args, expected) in [
        (vec!["--colour-by", "velocity"], "unknown colouring"),
        (vec!["--width", "8"], "16..=8192"),
        (vec!["--colour-range", "5,1"], "LO < HI"),
        (vec!["--every", "0"], "every"),
    ] {
        let mut all = vec!["render", out.to_str().unwrap()];
        all.extend(args);
        let o = sphrs(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        println!("sphrs {}: {}", all.join(" "), err.trim());
        assert!(!o.status.success() && err.contains(expected) && !err.contains("panicked"), "{err}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// A lattice ball of fluid (Δx = 0.1 m, radius 0.6 m) drawn as its surface: the disc it covers
/// is the projected sphere of the particles' volume within a few percent, the image is the
/// same at 1 and 2 threads, and drawn as a film the ball lets the wall behind it through.
#[test]
fn a_ball_drawn_as_its_surface_covers_its_disc_and_a_film_shows_what_is_behind() {
    let dx = 0.1f32;
    let mut s = Snapshot::default();
    for k in 0..13 * 13 * 13 {
        let p = [(k % 13) as f32 - 6.0, ((k / 13) % 13) as f32 - 6.0, (k / 169) as f32 - 6.0].map(|c| c * dx);
        if p.iter().map(|c| c * c).sum::<f32>() <= 0.36 {
            push(&mut s, p, [0.0; 3], 0, KIND_FLUID);
        }
    }
    let n = s.len();
    let camera = head_on(320, 320);
    let settings = sph_mesh::MeshSettings::new(dx);
    let surfaces = render::SurfaceStyle { settings, film_phases: vec![] };
    let opaque = Style { surfaces: Some(surfaces.clone()), ..style(ColourBy::Phase) };
    let (one, two) = (
        with_threads(1, || render::render(&s, &camera, &opaque).unwrap()),
        with_threads(2, || render::render(&s, &camera, &opaque).unwrap()),
    );
    assert_eq!(one.hash(), two.hash(), "the same image at 1 and 2 threads");
    // The sphere of the particles' volume N·Δx³, projected.
    let radius = (3.0 * n as f64 * (dx as f64).powi(3) / (4.0 * std::f64::consts::PI)).cbrt();
    let expected = projected_area(camera.focal() as f64, radius, EYE_Z as f64, 0.0);
    let ratio = one.covered_pixels as f64 / expected;
    println!(
        "ball of {n} particles as a surface: {} pixels covered, {ratio:.3} × the projected sphere",
        one.covered_pixels
    );
    assert!((ratio - 1.0).abs() < 0.06, "{ratio}");
    // A wall of boundary spheres behind the ball: hidden by the opaque surface, seen through the film.
    for k in 0..400 {
        let p = [((k % 20) as f32 - 9.5) * 0.2, ((k / 20) as f32 - 9.5) * 0.2, -1.5];
        push(&mut s, p, [0.0; 3], 2, KIND_BOUNDARY);
    }
    let centre = |style: &Style| render::render(&s, &camera, style).unwrap().image.get_pixel(160, 160).0;
    let film =
        Style { surfaces: Some(render::SurfaceStyle { film_phases: vec![0], ..surfaces }), ..style(ColourBy::Phase) };
    let (solid, seen_through) = (centre(&opaque), centre(&film));
    println!("centre pixel: opaque surface {solid:?}, film over the grey wall {seen_through:?}");
    assert!(solid[0] > 2 * solid[2], "the red surface hides the wall");
    assert!(seen_through[2] > solid[2] && seen_through[1] > solid[1], "the grey wall shows through the film");
}
