//! The dripping tap against Tate's law (Fig. 8 of the paper; docs/validation.md, "Dripping
//! tap"): the mass of the drops that leave the nozzle, against the mass a pendant drop can hold
//! before it tears off,
//!
//!   m·g = γ·r / φ(r/V^⅓),   φ(x) = 0.14782 + 0.27896x − 0.16620x²   (0.3 ≤ x ≤ 1.2),
//!
//! Tate's law 2πrγ with the Harkins–Brown correction for the liquid left behind (the factor
//! 2π·φ ≈ 1/0.6; Lando & Oakley 1967's fit of Harkins & Brown 1919's table), at the surface
//! tension γ the scene's coefficient means (`sphrs info`) and the radius r of the wetted rim.
//!
//! A drop is a connected set of fluid particles (links under 2Δx) below the rim that does not
//! hold the pendant water; each is counted once, when it is first seen detached, and its mass is
//! its particle count times the particle mass. Pieces under a fifth of the largest are
//! satellites, reported apart. The rim radius is both the geometric one (the tube's outer
//! surface, half a spacing beyond its outer boundary layer, which wetting water reaches) and the
//! one the water actually hangs from: the widest the fluid reaches in the slab just under the
//! rim, plus half a spacing (a particle's own extent).

use crate::Options;
use crate::analysis::{Departures, component_labels};

/// φ(x) of the Harkins–Brown correction (Lando & Oakley's quadratic).
pub fn harkins_brown_phi(x: f64) -> f64 {
    0.14782 + 0.27896 * x - 0.16620 * x * x
}

/// The drop mass (kg) Tate's law with the Harkins–Brown correction predicts for a rim of
/// radius `r` (m), surface tension `gamma` (N/m), density `rho` and gravity `g`: the fixed point
/// of m = γr/(g·φ(r/(m/ρ)^⅓)).
pub fn tate_mass(r: f64, gamma: f64, rho: f64, g: f64) -> f64 {
    let mut m = 2.0 * std::f64::consts::PI * r * gamma / g * 0.6;
    for _ in 0..50 {
        let x = r / (m / rho).cbrt();
        m = gamma * r / (g * harkins_brown_phi(x));
    }
    m
}

/// One drop that left the nozzle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drop {
    /// When it was first seen detached (s).
    pub time: f64,
    /// Its particles then.
    pub particles: usize,
    /// Its mass (kg).
    pub mass: f64,
}

/// What the tap did.
#[derive(Clone, Debug)]
pub struct DripReport {
    /// Primary drops, in order.
    pub drops: Vec<Drop>,
    /// Pieces under a fifth of the median drop.
    pub satellites: Vec<Drop>,
    /// γ of the water (N/m), as `sphrs info` prints it.
    pub gamma: f64,
    /// The wetted rim's radius (m): the tube's outer surface, which the wetting water reaches.
    pub rim_radius: f64,
    /// Tate's law with the Harkins–Brown correction at that rim (kg).
    pub predicted_mass: f64,
    /// The radius the pendant water reaches just under the rim (m), the largest over the run.
    pub hanging_radius: f64,
    /// Tate's law with the Harkins–Brown correction at the hanging radius (kg).
    pub predicted_at_hanging: f64,
    /// The particle spacing (m).
    pub spacing: f64,
}

impl DripReport {
    /// Mean primary drop mass (kg); NaN without drops.
    pub fn mean_mass(&self) -> f64 {
        self.drops.iter().map(|d| d.mass).sum::<f64>() / self.drops.len() as f64
    }

    /// The largest relative difference of a primary drop's mass from the mean.
    pub fn spread(&self) -> f64 {
        let mean = self.mean_mass();
        self.drops.iter().map(|d| (d.mass / mean - 1.0).abs()).fold(0.0, f64::max)
    }

    /// The Markdown table of the drops.
    pub fn table(&self) -> String {
        let mut s = format!(
            "Δx = {} m, γ = {:.4} N/m; Tate + Harkins–Brown: {:.3} g at the tube's outer surface r = {:.4} m, \
             {:.3} g at the radius the water hangs from, {:.4} m\n\n| drop | t (s) | particles | mass (g) | / predicted (outer surface) | / predicted (hanging radius) |\n|---|---|---|---|---|---|\n",
            self.spacing as f32,
            self.gamma,
            self.predicted_mass * 1e3,
            self.rim_radius,
            self.predicted_at_hanging * 1e3,
            self.hanging_radius
        );
        for (k, d) in self.drops.iter().enumerate() {
            s += &format!(
                "| {} | {:.3} | {} | {:.3} | {:.3} | {:.3} |\n",
                k + 1,
                d.time,
                d.particles,
                d.mass * 1e3,
                d.mass / self.predicted_mass,
                d.mass / self.predicted_at_hanging
            );
        }
        s += &format!(
            "\nmean of {} drops: {:.3} g = {:.3} × predicted at the outer surface, {:.3} × at the hanging radius; \
             {} satellites of {:.3} g in all\n",
            self.drops.len(),
            self.mean_mass() * 1e3,
            self.mean_mass() / self.predicted_mass,
            self.mean_mass() / self.predicted_at_hanging,
            self.satellites.len(),
            self.satellites.iter().map(|d| d.mass).sum::<f64>() * 1e3
        );
        s
    }
}

/// Runs scenes/dripping_tap.toml with `overrides` for `duration` s (its supply too) and measures
/// each drop. At
/// another particle spacing the nozzle keeps the wall thickness it has as written (its layer
/// count rescaled to the nearest whole number), unless `overrides` set `solid[0].layers`: the
/// drop hangs from the tube's outer surface, which is a property of the tap, not of Δx.
pub fn dripping_tap(options: Options, overrides: &[&str], duration: f64) -> DripReport {
    let path = crate::shipped_scene("dripping_tap");
    let written = crate::load_scene(&path, &[]);
    let thickness = written.solids[0].layers as f64 * written.simulation.particle_spacing as f64;
    // The scene's duration is the supply's: it runs as long as the measurement.
    let until = format!("simulation.duration={duration}");
    let mut overrides: Vec<&str> = [&[until.as_str()], overrides].concat();
    let mut scene = crate::load_scene(&path, &overrides);
    let keep = format!("solid[0].layers={}", (thickness / scene.simulation.particle_spacing as f64).round().max(1.0));
    if !overrides.iter().any(|o| o.trim_start().starts_with("solid[0].layers")) {
        overrides.push(&keep);
        scene = crate::load_scene(&path, &overrides);
    }
    let tube = scene.solids.first().expect("the tap");
    let (radius, layers) = match &tube.shape {
        sph_core::geometry::shape::Shape::Cylinder { radius, base, .. } => {
            assert_eq!(base[1], 0.0, "the rim is at y = 0");
            (*radius as f64, tube.layers as f64)
        }
        other => panic!("the tap is a cylinder, not {other:?}"),
    };
    let dx = scene.simulation.particle_spacing as f64;
    let g = -scene.simulation.gravity[1] as f64;
    let mut sim = crate::start(scene, options.backend);
    let info = sim.info();
    let water = &info.phases[0];
    let gamma = water.surface_tension.expect("the water has a surface tension");
    let (mass, rho) = (water.mass as f64, water.rest_density as f64);
    // The boundary layers sit at r + (k + ½)Δx; the wetted surface is half a spacing beyond the
    // outermost.
    let rim_radius = radius + layers * dx;
    let mut departures = Departures::default();
    let mut hanging = 0.0f64;
    let mut pieces: Vec<Drop> = Vec::new();
    while sim.time() < duration - 1e-9 {
        sim.advance_frame().unwrap_or_else(|e| panic!("dripping tap: {e}"));
        let fluid = sim.fluid();
        let labels = component_labels(&fluid.position, 2.0 * dx);
        let mut top = vec![f32::NEG_INFINITY; fluid.len()];
        for (k, &l) in labels.iter().enumerate() {
            top[l as usize] = top[l as usize].max(fluid.position[k].y);
        }
        // The pendant water (its component reaches into the tube) just under the rim.
        for (x, &l) in fluid.position.iter().zip(&labels) {
            if top[l as usize] >= 0.0 && (-dx..0.0).contains(&(x.y as f64)) {
                hanging = hanging.max(((x.x * x.x + x.z * x.z) as f64).sqrt() + 0.5 * dx);
            }
        }
        // Detached: wholly below the rim (the pendant drop holds the water in the tube).
        for n in departures.new_pieces(&fluid.id, &labels, |l| (top[l as usize] as f64) < -dx) {
            pieces.push(Drop { time: sim.time(), particles: n, mass: n as f64 * mass });
        }
    }
    let largest = pieces.iter().map(|d| d.particles).max().unwrap_or(0);
    let (drops, satellites) = pieces.into_iter().partition(|d| d.particles * 5 >= largest);
    DripReport {
        drops,
        satellites,
        gamma,
        rim_radius,
        predicted_mass: tate_mass(rim_radius, gamma, rho, g),
        hanging_radius: hanging,
        predicted_at_hanging: tate_mass(hanging, gamma, rho, g),
        spacing: dx,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_harkins_brown_factor_is_about_three_fifths() {
        // 1/(2πφ) is Harkins and Brown's f: 0.600 at r/V^⅓ = 0.8, about 0.62 at 0.6.
        let f = |x: f64| 1.0 / (2.0 * std::f64::consts::PI * harkins_brown_phi(x));
        assert!((f(0.8) - 0.60).abs() < 0.005, "{}", f(0.8));
        assert!((f(0.6) - 0.623).abs() < 0.005, "{}", f(0.6));
        // A 1.5 mm water tip (γ = 0.072) sheds drops of about 28 mg.
        let m = tate_mass(1.5e-3, 0.072, 1000.0, 9.81);
        let x = 1.5e-3 / (m / 1000.0f64).cbrt();
        println!("r = 1.5 mm: m = {:.2} mg at r/V^⅓ = {x:.3}", m * 1e6);
        assert!((m - 2.0 * std::f64::consts::PI * 1.5e-3 * 0.072 / 9.81 * f(x)).abs() < 1e-12);
    }
}
