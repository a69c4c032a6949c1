//! A fuzz harness that stays (docs/reliability.md): the scene loader (mutated shipped scenes,
//! random bytes), the `--set` parser (random key paths and values), the OBJ and PLY readers
//! (mutated files). No input may panic or take long, and every rejected scene is a
//! `SceneError` whose problems each have a location (a key or a line). CI runs
//! `SPHRS_FUZZ_CASES` cases per target (default 2,000); set it higher for a longer run, and
//! `SPHRS_FUZZ_SEED` to replay one. A case that hangs ends the run, naming it (a watchdog).

use sph_core::Model;
use sph_core::geometry::mesh::TriMesh;
use sph_core::io::ply::read_ply;
use sph_core::rng::next_u64;
use sph_core::scene::validate::budget::estimate_particles;
use sph_core::scene::{Override, SceneSource, load::SourceFormat};
use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Mutex, Once};
use std::thread::ThreadId;
use std::time::{Duration, Instant};

fn cases() -> usize {
    std::env::var("SPHRS_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(2000)
}

fn seed() -> u64 {
    std::env::var("SPHRS_FUZZ_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(0x5eed_f00d)
}

/// The slowest one case may be: far above a loader's microseconds, far below a hang.
const SLOWEST: Duration = Duration::from_secs(2);

/// The case each test thread is running and since when, for [`watched`]'s watchdog.
static RUNNING: Mutex<Option<HashMap<ThreadId, (Instant, String)>>> = Mutex::new(None);

/// Runs `f` on the case `what` under a watchdog: a case that hangs never returns to the time
/// check after it, so a thread watching every case ends the process, naming the case, once one
/// has run 10 × [`SLOWEST`].
fn watched<T>(what: &str, input: &str, f: impl FnOnce() -> T) -> T {
    static WATCHDOG: Once = Once::new();
    WATCHDOG.call_once(|| {
        std::thread::spawn(|| {
            loop {
                std::thread::sleep(Duration::from_millis(200));
                let running = RUNNING.lock().unwrap_or_else(|e| e.into_inner());
                for (start, case) in running.iter().flat_map(|m| m.values()) {
                    if start.elapsed() > 10 * SLOWEST {
                        // Straight to the process's stderr: the test harness captures eprintln!.
                        let line = format!("fuzz: hung for {:?} on {case}\n", start.elapsed());
                        let _ = std::io::Write::write_all(&mut std::io::stderr(), line.as_bytes());
                        std::process::exit(101);
                    }
                }
            }
        });
    });
    let me = std::thread::current().id();
    let record = |entry: Option<(Instant, String)>| {
        let mut running = RUNNING.lock().unwrap_or_else(|e| e.into_inner());
        let map = running.get_or_insert_with(HashMap::new);
        match entry {
            Some(e) => map.insert(me, e),
            None => map.remove(&me),
        };
    };
    record(Some((Instant::now(), format!("{what}:\n{input}"))));
    let out = f();
    record(None);
    out
}

struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        (next_u64(&mut self.0) % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Values that break parsers and validators: extremes, signs, wrong types, odd strings.
const NASTY: &[&str] = &[
    "0",
    "-1",
    "1e30",
    "-1e30",
    "1e-30",
    "3.4e38",
    "1e400",
    "nan",
    "inf",
    "-inf",
    "18446744073709551616",
    "-9223372036854775809",
    "4294967296",
    "\"\"",
    "\"x\"",
    "\"../../etc\"",
    "[]",
    "[1, 2]",
    "[[1]]",
    "{}",
    "true",
    "\"\\u0000\"",
    "0.0000001",
    "65536",
    "1e6",
];

fn shipped_scenes() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes");
    let mut scenes: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "toml"))
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read_to_string(e.path()).unwrap()))
        .collect();
    scenes.sort();
    scenes
}

/// One mutation of a scene's text.
fn mutate(text: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    if lines.is_empty() {
        lines.push(format!("x = {}", rng.pick(NASTY)));
    }
    let at = rng.below(lines.len());
    match rng.below(7) {
        // A value replaced by a nasty one.
        0 | 1 => {
            if let Some((key, _)) = lines[at].split_once('=') {
                lines[at] = format!("{key}= {}", rng.pick(NASTY));
            }
        }
        2 => {
            lines.remove(at);
        }
        3 => {
            let copy = lines[at].clone();
            lines.insert(rng.below(lines.len()), copy);
        }
        // Random bytes spliced into a line.
        4 => {
            let junk: String = (0..1 + rng.below(8)).map(|_| char::from(rng.below(128) as u8)).collect();
            let cut = lines[at].char_indices().map(|(i, _)| i).nth(rng.below(lines[at].len() + 1)).unwrap_or(0);
            lines[at].insert_str(cut, &junk);
        }
        // A number inside an array or inline table changed.
        5 => {
            let line = lines[at].clone();
            let digits: Vec<usize> = line.char_indices().filter(|(_, c)| c.is_ascii_digit()).map(|(i, _)| i).collect();
            if !digits.is_empty() {
                let i = *rng.pick(&digits);
                lines[at] = format!("{}{}{}", &line[..i], rng.pick(NASTY), &line[i + 1..]);
            }
        }
        // Truncated.
        _ => lines.truncate(at),
    }
    lines.join("\n")
}

/// Scenes the loader accepts are also built into a model with their particles, when they are
/// small enough to build in a moment.
const BUILD_BELOW: f64 = 20_000.0;

/// Loads `text` (and builds it, when small); panics (the test's failure) on a panic, a slow case
/// or a location-less error.
fn check_scene(text: &str, what: &str) -> bool {
    let start = Instant::now();
    let result = watched(what, text, || {
        catch_unwind(AssertUnwindSafe(|| SceneSource::from_text("fuzz.toml", SourceFormat::Toml, text).load(&[])))
    });
    let elapsed = start.elapsed();
    let Ok(result) = result else { panic!("{what}: the loader panicked on:\n{text}") };
    assert!(elapsed < SLOWEST, "{what}: {elapsed:?} to load:\n{text}");
    match result {
        Ok((scene, _)) => {
            if estimate_particles(&scene) < BUILD_BELOW {
                let start = Instant::now();
                let built = watched(what, text, || catch_unwind(AssertUnwindSafe(|| Model::build(&scene).map(|_| ()))));
                let Ok(built) = built else { panic!("{what}: building the accepted scene panicked:\n{text}") };
                assert!(start.elapsed() < SLOWEST, "{what}: {:?} to build:\n{text}", start.elapsed());
                if let Err(e) = built {
                    assert!(e.problems.iter().all(|p| !p.key.is_empty() || p.line.is_some()), "{what}: {e:?}");
                }
            }
            true
        }
        Err(e) => {
            for p in &e.problems {
                assert!(!p.key.is_empty() || p.line.is_some(), "{what}: a problem without a location: {p:?}\n{text}");
                assert!(!p.message.is_empty(), "{what}: an empty message\n{text}");
            }
            false
        }
    }
}

#[test]
fn the_scene_loader_survives_mutated_scenes_and_random_bytes() {
    let scenes = shipped_scenes();
    let mut rng = Rng(seed());
    let (mut accepted, mut rejected) = (0, 0);
    for case in 0..cases() {
        let (name, text) = rng.pick(&scenes).clone();
        let mut mutated = mutate(&text, &mut rng);
        for _ in 0..rng.below(3) {
            mutated = mutate(&mutated, &mut rng);
        }
        if check_scene(&mutated, &format!("case {case} ({name})")) { accepted += 1 } else { rejected += 1 }
    }
    for case in 0..cases() / 4 {
        let bytes: Vec<u8> = (0..rng.below(400)).map(|_| rng.below(256) as u8).collect();
        check_scene(&String::from_utf8_lossy(&bytes), &format!("random bytes {case}"));
    }
    println!("{} mutated scenes: {accepted} accepted, {rejected} rejected with located errors; no panic", cases());
    assert!(rejected > cases() / 4, "the mutations should mostly break scenes");
}

#[test]
fn the_set_parser_survives_random_key_paths_and_values() {
    let tank = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/hydrostatic_tank.toml")).unwrap();
    let keys = [
        "simulation",
        "particle_spacing",
        "phase",
        "fluid",
        "solid",
        "shape",
        "min",
        "max",
        "gravity",
        "output",
        "formats",
        "interaction",
        "c",
        "name",
        "x",
        "",
        "[0]",
        "[99999999999]",
        "[-1]",
        "..",
        "a b",
    ];
    let mut rng = Rng(seed() ^ 1);
    let mut parsed = 0;
    for case in 0..cases() {
        let path: Vec<String> = (0..1 + rng.below(4))
            .map(|_| {
                let k = rng.pick(&keys).to_string();
                if rng.below(3) == 0 { format!("{k}[{}]", rng.below(4)) } else { k }
            })
            .collect();
        let raw = format!("{}={}", path.join("."), rng.pick(NASTY));
        let outcome = catch_unwind(|| raw.parse::<Override>());
        let Ok(parsed_override) = outcome else { panic!("case {case}: --set {raw} panicked") };
        if let Ok(o) = parsed_override {
            parsed += 1;
            let start = Instant::now();
            let loaded = watched(&format!("case {case}"), &raw, || {
                catch_unwind(AssertUnwindSafe(|| {
                    SceneSource::from_text("tank.toml", SourceFormat::Toml, tank.clone()).load(std::slice::from_ref(&o))
                }))
            });
            assert!(loaded.is_ok(), "case {case}: loading with --set {raw} panicked");
            assert!(start.elapsed() < SLOWEST, "case {case}: --set {raw} took {:?}", start.elapsed());
        }
    }
    println!("{} random --set values, {parsed} parsed and applied; no panic", cases());
}

#[test]
fn the_obj_and_ply_readers_survive_mutated_files() {
    let obj = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/meshes/ball.obj")).unwrap();
    let mut rng = Rng(seed() ^ 2);
    for case in 0..cases() {
        let text = mutate(&obj, &mut rng);
        let outcome =
            watched(&format!("OBJ case {case}"), &text, || catch_unwind(|| TriMesh::from_obj_str(&text, "fuzz.obj")));
        assert!(outcome.is_ok(), "case {case}: the OBJ reader panicked");
    }
    // A frame as sphrs writes it, then flipped, cut and lied-about copies.
    let dir = std::env::temp_dir().join(format!("sphrs-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("frame.ply");
    let snap = sph_core::io::Snapshot {
        time: 0.5,
        position: vec![[0.0, 1.0, 2.0], [3.0, 4.0, 5.0]],
        velocity: vec![[0.0; 3]; 2],
        density: vec![1000.0; 2],
        pressure: vec![0.0; 2],
        id: vec![0, 1],
        phase: vec![0; 2],
        kind: vec![0; 2],
        surface: vec![0; 2],
        film: vec![0.0; 2],
    };
    sph_core::io::ply::write_ply(&path, &snap).unwrap();
    let good = std::fs::read(&path).unwrap();
    assert!(read_ply(&good).is_ok());
    for case in 0..cases() {
        let mut bytes = good.clone();
        match rng.below(4) {
            0 => bytes.truncate(rng.below(bytes.len())),
            1 => {
                for _ in 0..1 + rng.below(8) {
                    let i = rng.below(bytes.len());
                    bytes[i] = rng.below(256) as u8;
                }
            }
            // The vertex count lied about, hugely.
            2 => {
                let text = String::from_utf8_lossy(&bytes).replacen(
                    "element vertex 2",
                    &format!("element vertex {}", rng.pick(NASTY)),
                    1,
                );
                bytes = text.into_bytes();
            }
            _ => bytes.extend((0..rng.below(64)).map(|_| rng.below(256) as u8)),
        }
        let start = Instant::now();
        let outcome = watched(&format!("PLY case {case}"), "(binary)", || catch_unwind(|| read_ply(&bytes)));
        assert!(outcome.is_ok(), "case {case}: the PLY reader panicked");
        assert!(start.elapsed() < SLOWEST, "case {case}: the PLY reader took {:?}", start.elapsed());
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!("{} mutated OBJ and {} mutated PLY files; no panic", cases(), cases());
}
