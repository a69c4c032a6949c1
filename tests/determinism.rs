//! Determinism: the same scene run twice gives bit-identical frames, whatever the thread count.

use sph_core::Simulation;
use sph_core::io::ply::encode_ply;
use sph_core::scene::Override;

fn run(threads: usize) -> Vec<Vec<u8>> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml");
        let overrides: Vec<Override> = ["simulation.particle_spacing=0.12", "simulation.duration=0.4"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        let mut sim = Simulation::from_file(path, &overrides).unwrap();
        let mut frames = vec![encode_ply(&sim.snapshot(true))];
        for _ in 0..sim.frame_count() {
            sim.advance_frame().unwrap();
            frames.push(encode_ply(&sim.snapshot(true)));
        }
        frames
    })
}

#[test]
fn same_scene_gives_bit_identical_frames() {
    let a = run(2);
    let b = run(2);
    let c = run(1);
    println!("{} frames of {} bytes compared", a.len(), a[0].len());
    assert_eq!(a.len(), b.len());
    // Something must move, or the comparison proves nothing.
    assert_ne!(a[0], a[a.len() - 1]);
    for (k, ((x, y), z)) in a.iter().zip(&b).zip(&c).enumerate() {
        assert!(x == y, "frame {k} differs between two runs");
        assert!(x == z, "frame {k} differs between 2 threads and 1 thread");
    }
}

/// Positions and velocities, bit for bit, after each of `frames` frames of a small cube
/// pulling itself together under the pairwise force, on `threads` threads.
fn interaction_run(threads: usize, every_step_detection: bool, frames: usize) -> Vec<Vec<u32>> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cube_to_sphere.toml");
        let overrides: Vec<Override> = [
            "fluid[0].shape.min=[-0.06,-0.06,-0.06]".to_string(),
            "fluid[0].shape.max=[0.06,0.06,0.06]".to_string(),
            format!("simulation.surface.every_step={every_step_detection}"),
        ]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
        let mut sim = Simulation::from_file(path, &overrides).unwrap();
        (0..frames)
            .map(|_| {
                sim.advance_frame().unwrap();
                let f = sim.fluid();
                f.position.iter().chain(&f.velocity).flat_map(|v| v.to_array()).map(f32::to_bits).collect()
            })
            .collect()
    })
}

/// The interaction force evaluates each pair once and adds it to both particles, slab by slab
/// in parallel (neighbours.rs): the sums must not depend on the thread count, and the list of
/// each pair once (the default) must give the same force as the full list the surface
/// detector reads when it runs every step.
#[test]
fn the_pair_force_gives_bit_identical_states_on_any_thread_count_and_either_list() {
    let reference = interaction_run(2, false, 3);
    assert_ne!(reference[0], reference[2], "the cube must move");
    for (threads, every_step) in [(1, false), (3, false), (2, true)] {
        let other = interaction_run(threads, every_step, 3);
        for (k, (a, b)) in reference.iter().zip(&other).enumerate() {
            assert!(a == b, "frame {} differs on {threads} threads (every-step detection {every_step})", k + 1);
        }
    }
}
