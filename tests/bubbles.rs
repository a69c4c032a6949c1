//! Bubbles in air as droplets (§4.2; docs/surface.md, docs/validation.md): the film volume is
//! conserved while the surface changes, the cluster of scenes/popping_bubbles.toml comes to
//! rest, rearranges after a pop and comes to rest again, and the two-phase forces (Eq. 11)
//! conserve momentum.

use sph_core::glam::{DVec3, Vec3};
use sph_core::scene::{Override, SceneSource};
use sph_core::{Scene, Simulation};

/// scenes/popping_bubbles.toml with bubbles of radius `r` (m), the tetrahedron scaled to keep
/// one spacing between neighbours, and the pop at `pop_time`.
fn cluster(r: f32, pop_time: f32, duration: f32) -> Scene {
    let overrides = [format!("simulation.duration={duration}").parse::<Override>().unwrap()];
    let (mut scene, _) = SceneSource::from_file("scenes/popping_bubbles.toml").unwrap().load(&overrides).unwrap();
    let dx = scene.simulation.particle_spacing;
    // Tetrahedron vertices (±s, ±s, ±s) with edge 2√2·s = 2r + Δx.
    let s = (2.0 * r + dx) / (2.0 * 2f32.sqrt());
    for b in &mut scene.bubbles {
        b.centre = b.centre.map(|c| c.signum() * s);
        b.radius = r;
    }
    scene.pops[0].time = pop_time;
    scene
}

fn mass(sim: &Simulation, k: usize) -> f64 {
    sim.phases().get(sim.fluid().phase[k] as usize).mass as f64
}

fn kinetic_energy(sim: &Simulation) -> f64 {
    (0..sim.fluid().len()).map(|k| 0.5 * mass(sim, k) * sim.fluid().velocity[k].as_dvec3().length_squared()).sum()
}

fn momentum(sim: &Simulation) -> DVec3 {
    (0..sim.fluid().len()).map(|k| sim.fluid().velocity[k].as_dvec3() * mass(sim, k)).sum()
}

/// Centroid of every live bubble's particles, by body.
fn centroids(sim: &Simulation) -> Vec<DVec3> {
    let f = sim.fluid();
    sim.bubbles()
        .iter()
        .filter(|b| !b.popped)
        .map(|b| {
            let (sum, n) = (0..f.len())
                .filter(|&k| f.body[k] == b.body)
                .fold((DVec3::ZERO, 0usize), |(s, n), k| (s + f.position[k].as_dvec3(), n + 1));
            sum / n as f64
        })
        .collect()
}

fn pair_distances(c: &[DVec3]) -> Vec<f64> {
    (0..c.len()).flat_map(|i| (i + 1..c.len()).map(move |j| (i, j))).map(|(i, j)| (c[i] - c[j]).length()).collect()
}

#[test]
fn film_volume_is_conserved_while_the_surface_changes() {
    let mut sim = Simulation::new(cluster(0.04, 2.5, 2.5)).unwrap();
    let n_bubbles = sim.bubbles().len();
    let first: Vec<usize> = sim.bubbles().iter().map(|b| b.surface_count).collect();
    let (mut worst, mut changes) = (0.0f64, 0usize);
    let mut last = first.clone();
    for _ in 0..1000 {
        sim.step().unwrap();
        for (k, b) in sim.bubbles().iter().enumerate() {
            assert!(!b.overfull, "bubble {} ran out of surface for its film", b.name);
            // Σ a·V over the bubble's particles, summed from the particles themselves.
            let f = sim.fluid();
            let held: f64 = (0..f.len()).filter(|&i| f.body[i] == b.body).map(|i| f.film[i] as f64).sum::<f64>()
                * b.particle_volume;
            worst = worst.max((held - b.film_volume).abs() / b.film_volume);
            changes += (b.surface_count != last[k]) as usize;
            last[k] = b.surface_count;
        }
    }
    println!(
        "{n_bubbles} bubbles, 1000 steps: surface counts {first:?} → {last:?}, {changes} changes; \
         worst film-volume error {worst:.2e} (relative)"
    );
    assert!(changes > 10, "the surface counts hardly changed ({changes}): the test would not test conservation");
    assert!(worst < 1e-6, "film volume drifted by {worst:.2e}");
}

#[test]
fn the_cluster_settles_and_settles_again_after_a_pop() {
    let (pop, end, window) = (3.0f64, 6.0f64, 0.5f64);
    let mut sim = Simulation::new(cluster(0.04, pop as f32, end as f32)).unwrap();
    let start = pair_distances(&centroids(&sim));
    let (mut peak, mut late_before, mut late_after) = (0.0f64, 0.0f64, 0.0f64);
    let (mut settling_before, mut before_pop, mut settling_after) = (Vec::new(), Vec::new(), Vec::new());
    let (mut momentum_drift, mut largest_scale) = (0.0f64, 0.0f64);
    let mut segment_momentum = momentum(&sim);
    let mut popped = false;
    let mut worst_imbalance = 0.0f64;
    while sim.time() < end - 1e-9 {
        let was = sim.bubbles().iter().filter(|b| b.popped).count();
        sim.step().unwrap();
        let t = sim.time();
        if sim.bubbles().iter().filter(|b| b.popped).count() != was {
            // The popped bubble took its momentum with it: measure drift from here on.
            popped = true;
            segment_momentum = momentum(&sim);
        }
        let scale: f64 =
            (0..sim.fluid().len()).map(|k| sim.fluid().velocity[k].as_dvec3().length() * mass(&sim, k)).sum();
        largest_scale = largest_scale.max(scale);
        // |ΣF|/Σ|F| of the two-phase pair forces (Eq. 11) in this step.
        let (mut sum, mut total) = (DVec3::ZERO, 0.0f64);
        for (k, a) in sim.interaction_acceleration().iter().enumerate() {
            let f = a.as_dvec3() * mass(&sim, k);
            sum += f;
            total += f.length();
        }
        worst_imbalance = worst_imbalance.max(sum.length() / total.max(f64::MIN_POSITIVE));
        momentum_drift = momentum_drift.max((momentum(&sim) - segment_momentum).length());
        let ke = kinetic_energy(&sim);
        peak = peak.max(ke);
        let at = |mark: f64| (t - mark).abs() < 1e-6;
        if at(pop - window) {
            settling_before = pair_distances(&centroids(&sim));
        }
        if at(end - window) {
            settling_after = pair_distances(&centroids(&sim));
        }
        if !popped {
            before_pop = pair_distances(&centroids(&sim));
            if t > pop - window {
                late_before = late_before.max(ke);
            }
        } else if t > end - window {
            late_after = late_after.max(ke);
        }
    }
    let after = pair_distances(&centroids(&sim));
    let fmt = |d: &[f64]| d.iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>().join(" ");
    let largest_change = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    println!("centroid distances (m): start {}", fmt(&start));
    println!("  {window} s before the pop {}", fmt(&settling_before));
    println!("  at the pop {}", fmt(&before_pop));
    println!("  {window} s before the end {}", fmt(&settling_after));
    println!("  end {}", fmt(&after));
    println!(
        "kinetic energy (J): peak {peak:.3e}; largest in the last {window} s before the pop {late_before:.3e} \
         ({:.2e} of the peak), before the end {late_after:.3e} ({:.2e})",
        late_before / peak,
        late_after / peak
    );
    println!(
        "momentum drift {:.2e} of the largest Σm|v|; worst |ΣF|/Σ|F| of the pair forces {worst_imbalance:.2e}",
        momentum_drift / largest_scale
    );
    assert!(popped, "the scheduled pop did not happen");
    assert_eq!(after.len(), 3, "three bubbles remain");
    // The cluster holds together: touching neighbours stay closer than two radii plus 2Δx.
    let touching = 2.0 * 0.04 + 2.0 * 0.01;
    assert!(before_pop.iter().all(|&d| d < touching), "the cluster came apart: {before_pop:?}");
    assert!(after.iter().all(|&d| d < touching), "the cluster came apart after the pop: {after:?}");
    // At rest before the pop and at the end: the kinetic energy is down to a few per cent of
    // its peak (the particle-scale jitter) and the arrangement no longer moves (0.1Δx).
    assert!(late_before < 0.05 * peak && late_after < 0.05 * peak, "not at rest");
    // Pairs (a b, a c, a d, b c, b d, c d): "d" pops, the survivors' pairs are 0, 1 and 3.
    let before_remaining = [before_pop[0], before_pop[1], before_pop[3]];
    assert!(largest_change(&settling_before, &before_pop) < 1e-3, "still moving before the pop");
    assert!(largest_change(&settling_after, &after) < 1e-3, "still moving at the end");
    // The survivors rearranged: their distances moved by more than that.
    let moved = largest_change(&before_remaining, &after);
    println!("the survivors' distances moved by up to {moved:.4} m after the pop");
    assert!(moved > 2e-3, "the cluster did not rearrange after the pop");
    assert!(momentum_drift < 1e-4 * largest_scale, "momentum drifted by {momentum_drift:.2e}");
    assert!(worst_imbalance < 1e-5, "pair forces do not cancel: {worst_imbalance:.2e}");
}

#[test]
fn bubbles_in_a_scene_can_be_popped_by_name() {
    let mut sim = Simulation::new(cluster(0.04, 2.0, 2.0)).unwrap();
    let n = sim.fluid().len();
    let removed = sim.pop_bubble("b").unwrap();
    assert_eq!(sim.fluid().len(), n - removed);
    assert!(removed > 200);
    let e = sim.pop_bubble("b").unwrap_err().to_string();
    assert!(e.contains("already popped"), "{e}");
    let e = sim.pop_bubble("zz").unwrap_err().to_string();
    assert!(e.contains("no bubble \"zz\"") && e.contains("\"a\""), "{e}");
    // Ids are retired: the snapshot lists the survivors in ascending id order, none of b's.
    sim.step().unwrap();
    let snap = sim.snapshot(false);
    assert_eq!(snap.len(), n - removed);
    assert!(snap.id.windows(2).all(|w| w[0] < w[1]));
    // Setting positions takes one value per live particle, in that order.
    let positions: Vec<Vec3> = snap.position.iter().map(|&p| Vec3::from(p)).collect();
    sim.set_positions(&positions).unwrap();
    assert!(sim.set_positions(&positions[1..]).is_err());
}
