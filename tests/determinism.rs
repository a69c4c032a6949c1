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
