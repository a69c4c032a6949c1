//! Surfaces of known particle sets: a lattice ball and block are closed, their volume is the
//! particles' N·Δx³ to a few percent, two phases give two surfaces.

use sph_core::io::{KIND_BOUNDARY, KIND_FLUID, Snapshot};
use sph_mesh::{MeshSettings, reconstruct};

/// Lattice points of spacing `dx` inside `inside`, as a snapshot of phase `phase`.
fn lattice(dx: f32, n: i32, phase: u32, inside: impl Fn([f32; 3]) -> bool) -> Snapshot {
    let mut s = Snapshot::default();
    for i in -n..=n {
        for j in -n..=n {
            for k in -n..=n {
                let p = [i as f32 * dx, j as f32 * dx, k as f32 * dx];
                if inside(p) {
                    s.position.push(p);
                    s.phase.push(phase);
                    s.kind.push(KIND_FLUID);
                }
            }
        }
    }
    s
}

fn join(mut a: Snapshot, b: Snapshot) -> Snapshot {
    a.position.extend(b.position);
    a.phase.extend(b.phase);
    a.kind.extend(b.kind);
    a
}

#[test]
fn a_ball_of_particles_has_a_closed_surface_of_its_volume() {
    let dx = 0.01;
    for radius in [0.06f32, 0.1] {
        let ball = lattice(dx, 12, 0, |p| p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= radius * radius);
        let n = ball.len();
        let surfaces = reconstruct(&ball, &MeshSettings::new(dx)).unwrap();
        assert_eq!(surfaces.len(), 1);
        let mesh = &surfaces[0].mesh;
        let (volume, particles) = (mesh.volume(), n as f64 * (dx as f64).powi(3));
        let sphere_area = 4.0 * std::f64::consts::PI * (3.0 * particles / (4.0 * std::f64::consts::PI)).powf(2.0 / 3.0);
        println!(
            "ball of {n} particles (r = {radius}): {} triangles, {} open edges, volume {:.4e} m³ = {:.4} × N·Δx³, area {:.4} × the sphere's",
            mesh.triangles.len(),
            mesh.open_edges(),
            volume,
            volume / particles,
            mesh.area() / sphere_area
        );
        assert_eq!(mesh.open_edges(), 0, "closed");
        assert!((volume / particles - 1.0).abs() < 0.05, "volume {:.4} × N·Δx³", volume / particles);
    }
}

#[test]
fn each_phase_has_its_own_surface_and_boundary_particles_none() {
    let dx = 0.01;
    let white = lattice(dx, 12, 1, |p| p[1] < 0.0 && p[0].abs() < 0.1 && p[2].abs() < 0.1);
    let yolk = lattice(dx, 12, 3, |p| p[1] > 0.0 && p[0] * p[0] + p[1] * p[1] + p[2] * p[2] < 0.05 * 0.05);
    let mut wall = lattice(dx, 12, 0, |p| p[1] < -0.1);
    wall.kind.fill(KIND_BOUNDARY);
    let frame = join(join(white, yolk), wall);
    let surfaces = reconstruct(&frame, &MeshSettings::new(dx)).unwrap();
    let phases: Vec<u32> = surfaces.iter().map(|s| s.phase).collect();
    assert_eq!(phases, [1, 3], "one surface per fluid phase, none for the solid");
    for s in &surfaces {
        println!(
            "phase {}: {} particles, {} triangles, closed: {}",
            s.phase,
            s.particles,
            s.mesh.triangles.len(),
            s.mesh.open_edges() == 0
        );
        assert_eq!(s.mesh.open_edges(), 0);
    }
}

#[test]
fn bad_settings_are_refused() {
    let mut s = MeshSettings::new(0.01);
    s.iso_threshold = 1.5;
    let e = reconstruct(&Snapshot::default(), &s).unwrap_err();
    assert!(e.to_string().contains("iso threshold 1.5"), "{e}");
    assert!(reconstruct(&Snapshot::default(), &MeshSettings::new(0.01)).unwrap().is_empty());
}
