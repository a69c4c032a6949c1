//! Nothing lost, nothing hidden (docs/reliability.md): each case a careless or hostile user
//! found, as a regression test — a scene name used as a path, a rerun into another run's
//! directory, frames that a failed write leaves truncated, a run that writes no frames.

use sph_core::io::write_atomically;
use sph_core::scene::{SceneSource, load::SourceFormat};
use std::path::{Path, PathBuf};
use std::process::Command;

fn sphrs(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sphrs")).args(args).output().expect("sphrs runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sphrs-reliability-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const TANK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/hydrostatic_tank.toml");

fn tank_with(line: &str) -> String {
    let text = std::fs::read_to_string(TANK).unwrap();
    text.replacen("name = \"hydrostatic_tank\"", line, 1)
}

fn load_error(text: &str) -> String {
    match SceneSource::from_text("scene.toml", SourceFormat::Toml, text).load(&[]) {
        Ok(_) => panic!("the scene should have been refused"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_scene_name_is_a_file_name_never_a_path() {
    for name in ["/some/abs/path", "../../x", "a/b", "..", "", "tab\there"] {
        let e = load_error(&tank_with(&format!("name = {name:?}")));
        println!("name = {name:?}: {e}");
        assert!(e.contains("name") && e.contains("not a plain name") && e.contains("--out"), "{e}");
    }
    // A plain name with spaces and dots is fine.
    let text = tank_with("name = \"tank v2.1 (coarse)\"");
    assert!(SceneSource::from_text("scene.toml", SourceFormat::Toml, text).load(&[]).is_ok());
}

#[test]
fn an_empty_formats_list_is_refused() {
    let text = std::fs::read_to_string(TANK).unwrap().replace("formats = [\"ply\", \"vtk\"]", "formats = []");
    let e = load_error(&text);
    assert!(e.contains("output.formats") && e.contains("no frames"), "{e}");
}

/// A second run into a directory that holds a first run's frames is refused (exit 2) and
/// touches nothing; with --overwrite the old frames are gone, so a 4-frame run after an
/// 11-frame one leaves 4 frames, not 11 of two runs; a user's own file there stays.
#[test]
fn a_rerun_never_mixes_with_an_earlier_run() {
    let out = temp_dir("rerun");
    let run = |frames: &str, spacing: &str, extra: &[&str]| {
        let set = format!("simulation.particle_spacing={spacing}");
        let mut args = vec!["run", TANK, "--quiet", "--out", out.to_str().unwrap(), "--frames", frames, "--set", &set];
        args.extend(extra);
        sphrs(&args)
    };
    let frames = |dir: &Path| std::fs::read_dir(dir.join("frames")).unwrap().count();
    assert!(run("10", "0.1", &[]).status.success());
    assert_eq!(frames(&out), 2 * 11, "11 frames in PLY and VTK");
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run("3", "0.08", &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("holds another run's output") && err.contains("--overwrite"), "{err}");
    assert_eq!(frames(&out), 22, "a refused run changes nothing");
    let o = run("3", "0.08", &["--overwrite"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(frames(&out), 2 * 4, "only the new run's frames");
    assert_eq!(std::fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    let stats = std::fs::read_to_string(out.join("stats.jsonl")).unwrap();
    assert_eq!(stats.lines().count(), 3, "the stats log is the new run's");
    let _ = std::fs::remove_dir_all(&out);
}

/// A write that fails halfway (a full disk, a kill) leaves the earlier file whole under its
/// name and no temporary behind; a successful one replaces it.
#[test]
fn a_failed_write_never_leaves_a_truncated_file() {
    let dir = temp_dir("atomic");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("frame_00001.ply");
    std::fs::write(&path, "the whole earlier frame").unwrap();
    let failed = write_atomically(&path, |p| {
        std::fs::write(p, "half a fr")?;
        Err(std::io::Error::other("no space left on device"))
    });
    assert!(failed.is_err());
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "the whole earlier frame");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "no temporary file left");
    write_atomically(&path, |p| std::fs::write(p, "the new frame")).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "the new frame");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

/// NaN and ∞ are refused wherever a number goes, optional or not, each at its key and line
/// (converted to JSON they would have been "unset": `coefficient_spacing = nan` skipped the
/// rescaling, γ 35× the intended value), and in `--set` values; so is a gravity so large that
/// the CFL bound stops being a number.
#[test]
fn no_value_may_be_nan_or_infinite() {
    let text = std::fs::read_to_string(TANK)
        .unwrap()
        .replace("particle_spacing = 0.025", "particle_spacing = nan\ncoefficient_spacing = nan\nmax_speed = inf");
    let e = load_error(&text);
    println!("{e}");
    for key in ["simulation.particle_spacing", "simulation.coefficient_spacing", "simulation.max_speed"] {
        assert!(e.contains(&format!("`{key}`: must be a finite number")), "{key}: {e}");
    }
    assert!(!e.contains("null"), "{e}");
    let o = sphrs(&["info", TANK, "--set", "simulation.gravity=[0,nan,0]"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("must be a finite number, got NaN"), "{err}");
    let o = sphrs(&["info", TANK, "--set", "simulation.gravity=[0,-3e19,0]"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("simulation.gravity") && err.contains("beyond"), "{err}");
}

/// Output that cannot be written never panics: a closed pipe ends quietly with success, a full
/// device with exit code 4 and the error.
#[test]
fn output_errors_are_errors_not_panics() {
    use std::process::Stdio;
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
    let o = Command::new(env!("CARGO_BIN_EXE_sphrs")).args(["info", TANK]).stdout(full).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{err}");
    assert!(err.contains("cannot write to standard output") && !err.contains("panicked"), "{err}");
    let mut child = Command::new(env!("CARGO_BIN_EXE_sphrs"))
        .args(["info", TANK])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
    // A run's frames into a full device: exit code 4 naming the file.
    let o = sphrs(&["run", TANK, "--quiet", "--out", "/dev/full/run", "--set", "simulation.particle_spacing=0.1"]);
    assert_eq!(o.status.code(), Some(4), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Files are read only when they are regular files under a size limit: a scene or mesh path at
/// `/dev/zero` or a FIFO is refused at once (it was read until the kernel killed the process,
/// or hung), naming the file and what would be valid.
#[test]
fn only_regular_files_of_bounded_size_are_read() {
    let dir = temp_dir("files");
    std::fs::create_dir_all(&dir).unwrap();
    let zero = dir.join("zero.toml");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let fifo = dir.join("fifo.toml");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for path in [&zero, &fifo, &dir.join("nothing.toml")] {
        let start = std::time::Instant::now();
        let o = sphrs(&["info", path.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        println!("{}: {err}", path.display());
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(path.to_str().unwrap()), "{err}");
        assert!(start.elapsed().as_secs() < 5, "it took {:?}", start.elapsed());
    }
    let cherry = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cherry_sauce.toml");
    let o = sphrs(&["info", cherry, "--set", "solid[0].shape.path=\"/dev/zero\""]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("/dev/zero") && err.contains("not a regular file"), "{err}");
    let big = dir.join("big.toml");
    let file = std::fs::File::create(&big).unwrap();
    file.set_len(sph_core::io::MAX_SCENE_BYTES + 1).unwrap();
    let err = String::from_utf8_lossy(&sphrs(&["info", big.to_str().unwrap()]).stderr).into_owned();
    assert!(err.contains("above the limit of"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The memory a run needs is checked against the machine's before any particle is made (a
/// scene under the particle limit aborted on allocation partway): the message gives both.
#[test]
fn a_run_that_cannot_fit_in_memory_is_refused_at_load() {
    use sph_core::scene::validate::budget::{available_memory, memory_shortfall};
    let text = std::fs::read_to_string(TANK).unwrap();
    let (scene, _) = SceneSource::from_text("tank.toml", SourceFormat::Toml, text).load(&[]).unwrap();
    let message = memory_shortfall(&scene, 1 << 20).expect("the tank needs more than 1 MiB");
    println!("{message}");
    assert!(message.contains("GiB") && message.contains("particles × 1024 bytes"), "{message}");
    assert_eq!(memory_shortfall(&scene, 1 << 40), None);
    if let Some(available) = available_memory() {
        // A dam break whose particles need about twice the memory available (its estimate is
        // ∝ Δx⁻³), refused by the memory check, or by the particle limit on a huge machine.
        let o = sphrs(&[
            "info",
            concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml"),
            "--set",
            &format!("simulation.particle_spacing={}", 0.0055 * (available as f64 / 20e9).cbrt()),
            "--set",
            "simulation.substeps=200",
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("available") || err.contains("above the limit"), "{err}");
    }
}

const EVERYTHING: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/everything.toml");

/// Every frame file of `a` is in `b` with the same bytes, and `b` has no others; the series
/// index too.
fn assert_same_frames(a: &Path, b: &Path) -> usize {
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d.join("frames"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let (ours, theirs) = (names(a), names(b));
    assert_eq!(ours, theirs, "the same frame files");
    for name in &ours {
        let (x, y) =
            (std::fs::read(a.join("frames").join(name)).unwrap(), std::fs::read(b.join("frames").join(name)).unwrap());
        assert!(x == y, "{name} differs");
    }
    assert_eq!(std::fs::read(a.join("frames.pvd")).unwrap(), std::fs::read(b.join("frames.pvd")).unwrap());
    ours.len()
}

/// Runs tests/data/everything.toml into `out` with a checkpoint every 2 frames, waits for
/// frame `frame` to appear, and sends `signal`; returns its output.
fn run_and_signal(out: &Path, frame: u32, signal: libc::c_int) -> std::process::Output {
    let child = Command::new(env!("CARGO_BIN_EXE_sphrs"))
        .args(["run", EVERYTHING, "--quiet", "--checkpoint-every", "2", "--out"])
        .arg(out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let marker = out.join(format!("frames/frame_{frame:05}.ply"));
    let started = std::time::Instant::now();
    while !marker.exists() {
        assert!(started.elapsed().as_secs() < 300, "frame {frame} never appeared");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // SAFETY: kill(2) with the pid of a child this test owns and has not waited for yet.
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, signal) }, 0, "the signal was sent");
    child.wait_with_output().unwrap()
}

/// A run killed with SIGKILL at a random frame and resumed with `--resume` ends with every
/// frame, and the series, byte for byte those of an uninterrupted run (from a checkpoint of an
/// even frame, or of the initial state when the kill came before the one of frame 2).
#[test]
fn a_run_killed_at_any_frame_resumes_bit_for_bit() {
    let reference = temp_dir("uninterrupted");
    let done = sphrs(&["run", EVERYTHING, "--quiet", "--out", reference.to_str().unwrap()]);
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));
    let seed = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().subsec_nanos();
    for frame in [1 + seed % 8, 1 + (seed / 8) % 8] {
        let out = temp_dir(&format!("killed-{frame}"));
        let killed = run_and_signal(&out, frame, libc::SIGKILL);
        assert!(!killed.status.success(), "the run was killed");
        let resumed = sphrs(&["run", "--resume", out.to_str().unwrap(), "--quiet"]);
        let log = String::from_utf8_lossy(&resumed.stderr);
        assert!(resumed.status.success(), "resume after a kill at frame {frame}: {log}");
        let n = assert_same_frames(&reference, &out);
        println!("killed once frame {frame} was written, resumed: {n} frame files identical to the uninterrupted run");
        std::fs::remove_dir_all(&out).unwrap();
    }
    std::fs::remove_dir_all(&reference).unwrap();
}

/// SIGTERM (and SIGINT alike) finishes the frame, writes a checkpoint, exits 130 with the
/// command that resumes; the resumed run ends as the uninterrupted one.
#[test]
fn a_terminated_run_writes_a_checkpoint_and_says_how_to_resume() {
    let reference = temp_dir("uninterrupted-term");
    let done = sphrs(&["run", EVERYTHING, "--quiet", "--out", reference.to_str().unwrap()]);
    assert!(done.status.success());
    for (name, signal) in [("TERM", libc::SIGTERM), ("INT", libc::SIGINT)] {
        let out = temp_dir(&format!("signal-{name}"));
        let stopped = run_and_signal(&out, 3, signal);
        let log = String::from_utf8_lossy(&stopped.stderr);
        println!("SIG{name}: {log}");
        assert_eq!(stopped.status.code(), Some(130), "{log}");
        assert!(log.contains("checkpoint") && log.contains(&format!("sphrs run --resume {}", out.display())), "{log}");
        let resumed = sphrs(&["run", "--resume", out.to_str().unwrap(), "--quiet"]);
        assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
        assert_same_frames(&reference, &out);
        std::fs::remove_dir_all(&out).unwrap();
    }
    std::fs::remove_dir_all(&reference).unwrap();
}

/// What `--resume` refuses, each with the reason: no checkpoint, another scene, --set without
/// the scene it changes, --out, --overwrite, --preview; and a fresh run into a directory with
/// a checkpoint points at --resume.
#[test]
fn resume_refuses_what_it_cannot_continue() {
    let out = temp_dir("resume-refusals");
    let dir = out.to_str().unwrap();
    let first = sphrs(&["run", EVERYTHING, "--quiet", "--frames", "2", "--checkpoint-every", "1", "--out", dir]);
    assert!(first.status.success());
    let refused = |args: &[&str], expect: &[&str]| {
        let o = sphrs(args);
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        println!("{}: {e}", args.join(" "));
        assert_eq!(o.status.code(), Some(2), "{e}");
        for x in expect {
            assert!(e.contains(x), "{x:?} not in {e}");
        }
    };
    refused(&["run", "--resume", "/nonexistent/run"], &["no checkpoint to resume", "checkpoint.sphrs"]);
    refused(
        &["run", EVERYTHING, "--resume", dir, "--set", "simulation.xsph=0.2"],
        &["another scene", "`simulation.xsph` is 0.1 in the checkpoint's scene and 0.2"],
    );
    refused(&["run", "--resume", dir, "--set", "simulation.xsph=0.2"], &["--set needs the scene file"]);
    refused(&["run", "--resume", dir, "--out", "/tmp/x"], &["--out cannot be given"]);
    refused(&["run", "--resume", dir, "--overwrite"], &["--overwrite"]);
    refused(&["run", "--resume", dir, "--preview"], &["sphrs render"]);
    refused(&["run", EVERYTHING, "--out", dir], &["--overwrite", "--resume"]);
    // The same scene file given with --resume is accepted, and a run at its end has nothing to do.
    let same = sphrs(&["run", EVERYTHING, "--resume", dir, "--frames", "3", "--checkpoint-every", "1", "--quiet"]);
    assert!(same.status.success(), "{}", String::from_utf8_lossy(&same.stderr));
    let done = sphrs(&["run", "--resume", dir, "--frames", "3"]);
    assert!(done.status.success() && String::from_utf8_lossy(&done.stderr).contains("nothing to do"));
    std::fs::remove_dir_all(&out).unwrap();
}
