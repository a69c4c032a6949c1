//! Checkpoints: a run checkpointed at a frame and resumed from the file computes, bit for bit,
//! the frames the uninterrupted run computes (every kind of run state in one scene:
//! tests/data/everything.toml), and a file that is not a checkpoint of this format, is damaged,
//! or is of another scene is refused with a message that says which. The kill-and-resume test
//! of the command line is in tests/reliability.rs.

use sph_core::checkpoint::{Checkpoint, CheckpointError, FORMAT_VERSION, MAGIC};
use sph_core::io::ply::encode_ply;
use sph_core::scene::Override;
use sph_core::{BackendChoice, Simulation, StartError};

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/everything.toml");

fn scene(overrides: &[&str]) -> Simulation {
    let overrides: Vec<Override> = overrides.iter().map(|s| s.parse().unwrap()).collect();
    Simulation::from_file(SCENE, &overrides).unwrap()
}

fn frame(sim: &Simulation) -> Vec<u8> {
    encode_ply(&sim.snapshot(true))
}

/// The frames after `from` up to `to`.
fn frames(sim: &mut Simulation, to: u64) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    while sim.frame() < to {
        sim.advance_frame().unwrap();
        out.push(frame(sim));
    }
    out
}

#[test]
fn a_resumed_run_is_bit_identical_to_an_uninterrupted_one() {
    let mut reference = scene(&[]);
    let total = reference.frame_count();
    let uninterrupted = frames(&mut reference, total);
    // Checkpoints before the emitter opens, with the first bubble still there, right after its
    // pop, while the paddle moves and the stream runs, and after the stream has closed.
    for at in [1, 3, 4, 6, 8] {
        let mut sim = scene(&[]);
        frames(&mut sim, at);
        let bytes = sim.checkpoint().encode();
        let checkpoint = Checkpoint::decode(&bytes, "test").unwrap();
        assert_eq!((checkpoint.frame(), checkpoint.steps()), (at, sim.steps()));
        let mut resumed = Simulation::resume(checkpoint, BackendChoice::Cpu).unwrap();
        assert_eq!(frame(&resumed), uninterrupted[at as usize - 1], "the state at the checkpoint, frame {at}");
        let after = frames(&mut resumed, total);
        for (k, (a, b)) in after.iter().zip(&uninterrupted[at as usize..]).enumerate() {
            assert!(a == b, "resumed at frame {at}: frame {} differs", at as usize + k + 1);
        }
        let (e, b) = (resumed.emitters()[0].emitted, resumed.bubbles().iter().filter(|b| b.popped).count());
        println!(
            "resumed at frame {at}: {} frames bit-identical ({e} particles emitted, {b} bubbles popped)",
            after.len()
        );
        assert_eq!(resumed.steps(), reference.steps());
    }
    // The scene does what it is for: the stream ran, both bubbles popped, the paddle moved.
    assert!(reference.emitters()[0].emitted > 0);
    assert!(reference.bubbles().iter().all(|b| b.popped));
}

#[test]
fn the_checkpoint_file_round_trips_and_reads_back() {
    let mut sim = scene(&[]);
    frames(&mut sim, 2);
    let dir = std::env::temp_dir().join(format!("sphrs-checkpoint-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.sphrs");
    sim.save_checkpoint(&path).unwrap();
    let read = Checkpoint::read(&path).unwrap();
    assert_eq!(read.encode(), sim.checkpoint().encode());
    assert_eq!(read.scene_difference(sim.scene()), None);
    assert_eq!((read.backend(), read.fluid_len()), ("cpu", sim.fluid().len()));
    let size = std::fs::metadata(&path).unwrap().len();
    println!("{} fluid + {} boundary particles: {size} bytes", sim.fluid().len(), sim.boundary().len());
    std::fs::remove_dir_all(&dir).unwrap();
}

fn refused(bytes: &[u8]) -> CheckpointError {
    Checkpoint::decode(bytes, "c.sphrs").unwrap_err()
}

#[test]
fn other_files_formats_and_damage_are_refused_with_the_reason() {
    let mut sim = scene(&[]);
    frames(&mut sim, 1);
    let good = sim.checkpoint().encode();

    let e = refused(b"ply\nformat binary_little_endian 1.0\n");
    assert!(matches!(e, CheckpointError::NotACheckpoint { .. }), "{e}");
    println!("{e}");

    let mut older = good.clone();
    older[MAGIC.len()..MAGIC.len() + 4].copy_from_slice(&(FORMAT_VERSION - 1).to_le_bytes());
    let e = refused(&older);
    assert!(matches!(e, CheckpointError::Format { found, .. } if found == FORMAT_VERSION - 1), "{e}");
    assert!(e.to_string().contains("rerun the scene from its start"), "{e}");
    println!("{e}");

    // One flipped bit anywhere, and the file cut anywhere, are damage.
    for at in [good.len() / 3, good.len() / 2, good.len() - 20] {
        let mut flipped = good.clone();
        flipped[at] ^= 0x10;
        let e = refused(&flipped);
        assert!(matches!(e, CheckpointError::Damaged { .. }), "byte {at}: {e}");
    }
    for len in [MAGIC.len() + 2, MAGIC.len() + 30, good.len() / 2, good.len() - 1] {
        let e = refused(&good[..len]);
        assert!(matches!(e, CheckpointError::Damaged { .. } | CheckpointError::Format { .. }), "cut at {len}: {e}");
    }
    println!("{}", refused(&good[..good.len() / 2]));
}

#[test]
fn a_checkpoint_is_refused_for_another_scene_and_names_the_difference() {
    let mut sim = scene(&[]);
    frames(&mut sim, 1);
    let checkpoint = sim.checkpoint();
    let other = scene(&["phase[2].viscosity=0.002"]);
    let difference = checkpoint.scene_difference(other.scene()).expect("the scenes differ");
    println!("{difference}");
    assert!(difference.contains("`phase[2].viscosity` is 0.001 in the checkpoint's scene and 0.002"), "{difference}");
    assert_eq!(checkpoint.scene_difference(scene(&[]).scene()), None);
}

#[test]
fn a_checkpoint_whose_mesh_has_changed_does_not_resume() {
    // A solid sampled from an OBJ file: the checkpoint holds its boundary particles; when the
    // file changes, the scene builds other ones, and the run cannot go on from the checkpoint.
    let dir = std::env::temp_dir().join(format!("sphrs-checkpoint-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = dir.join("block.obj");
    let write_block = |size: f32| {
        let s = size;
        let v = format!(
            "v 0 0 0\nv {s} 0 0\nv {s} {s} 0\nv 0 {s} 0\nv 0 0 {s}\nv {s} 0 {s}\nv {s} {s} {s}\nv 0 {s} {s}\n\
             f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n"
        );
        std::fs::write(&mesh, v).unwrap();
    };
    write_block(0.08);
    let text = std::fs::read_to_string(SCENE).unwrap().replace(
        "shape = { type = \"box\", min = [-0.13, 0.02, -0.12], max = [-0.07, 0.12, 0.12] }",
        &format!(
            "shape = {{ type = \"mesh\", path = {:?}, translation = [-0.13, 0.02, -0.04] }}",
            mesh.display().to_string()
        ),
    );
    let (spec, _) =
        sph_core::scene::SceneSource::from_text("mesh.toml", sph_core::scene::load::SourceFormat::Toml, text)
            .load(&[])
            .unwrap();
    let mut sim = Simulation::new(spec).unwrap();
    frames(&mut sim, 1);
    let checkpoint = sim.checkpoint();
    write_block(0.1);
    let e = Simulation::resume(checkpoint, BackendChoice::Cpu).map(|_| ()).unwrap_err();
    println!("{e}");
    assert!(matches!(e, StartError::Checkpoint(CheckpointError::Mismatch { .. })), "{e}");
    assert!(e.to_string().contains("boundary particles") && e.to_string().contains("mesh file"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
