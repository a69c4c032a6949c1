//! Bubbles in air simulated as droplets (§4.2; docs/surface.md#bubbles).
//!
//! A bubble is a droplet of gas-phase particles. After each surface detection every surface
//! particle of the bubble gets the same film fraction
//!
//!   a = min(1, V_film / (N_surface · V_particle)),
//!
//! so the film volume Σ a·V_particle = V_film is conserved while the surface (and its particle
//! count) changes: a larger surface holds a thinner film. Interior particles are pure gas
//! (a = 0). The fraction enters the pairwise force through Eq. 11 ([`film`]).
//! Popping removes a bubble's particles (their ids are retired), so a cluster rearranges.

pub mod film;

use crate::particles::FluidParticles;

/// One bubble of a running simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Bubble {
    /// Name from the scene.
    pub name: String,
    /// The body index its particles carry.
    pub body: u32,
    /// Film phase α.
    pub film_phase: u16,
    /// Gas phase β.
    pub gas_phase: u16,
    /// V_film (m³).
    pub film_volume: f64,
    /// V of one particle, m/ρ0 of the gas (m³).
    pub particle_volume: f64,
    /// Surface particles at the last detection.
    pub surface_count: usize,
    /// The film fraction a of its surface particles at the last detection.
    pub film_fraction: f32,
    /// Whether the last detection found too few surface particles to hold the film (a was
    /// clamped at 1 and film volume was lost).
    pub overfull: bool,
    /// Popped: its particles have left the simulation.
    pub popped: bool,
    /// A constant film fraction for every surface particle instead of a conserved volume (a
    /// film-forming emitter's stream, whose film grows with it).
    pub fixed_fraction: Option<f32>,
}

impl Bubble {
    /// The film fraction V_film/(N·V) the bubble's surface particles need, unclamped (∞ for
    /// no surface particle).
    pub fn required_fraction(&self, surface_count: usize) -> f64 {
        if let Some(a) = self.fixed_fraction {
            return a as f64;
        }
        self.film_volume / (surface_count as f64 * self.particle_volume)
    }

    /// Film volume its particles hold now: a · N_surface · V (m³).
    pub fn held_volume(&self) -> f64 {
        self.film_fraction as f64 * self.surface_count as f64 * self.particle_volume
    }
}

/// Per-body buffers of [`update_films`], reused so that a step allocates nothing.
#[derive(Clone, Debug, Default)]
pub struct FilmScratch {
    counts: Vec<usize>,
    /// body → film fraction; NaN for bodies that are not live bubbles.
    fraction: Vec<f32>,
}

/// Sets the film fraction of every particle that belongs to a live bubble from the surface
/// flags of the last detection. Particles of other bodies are untouched.
pub fn update_films(bubbles: &mut [Bubble], fluid: &mut FluidParticles, scratch: &mut FilmScratch) {
    if bubbles.is_empty() {
        return;
    }
    let bodies = bubbles.iter().map(|b| b.body as usize + 1).max().unwrap_or(0);
    let FilmScratch { counts, fraction } = scratch;
    counts.clear();
    counts.resize(bodies, 0);
    for (&body, &s) in fluid.body.iter().zip(&fluid.surface) {
        if (body as usize) < bodies {
            counts[body as usize] += s as usize;
        }
    }
    fraction.clear();
    fraction.resize(bodies, f32::NAN);
    for b in bubbles.iter_mut().filter(|b| !b.popped) {
        let n = counts[b.body as usize];
        b.surface_count = n;
        let required = b.required_fraction(n);
        b.overfull = required > 1.0;
        b.film_fraction = required.min(1.0) as f32;
        fraction[b.body as usize] = b.film_fraction;
    }
    for i in 0..fluid.len() {
        let body = fluid.body[i] as usize;
        if let Some(&a) = fraction.get(body)
            && !a.is_nan()
        {
            fluid.film[i] = if fluid.surface[i] { a } else { 0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn bubble(body: u32, film_volume: f64) -> Bubble {
        Bubble {
            name: format!("b{body}"),
            body,
            film_phase: 0,
            gas_phase: 1,
            film_volume,
            particle_volume: 1e-6,
            surface_count: 0,
            film_fraction: 0.0,
            overfull: false,
            popped: false,
            fixed_fraction: None,
        }
    }

    fn particles(bodies: &[u32], surface: &[bool]) -> FluidParticles {
        let mut f = FluidParticles::default();
        for (k, (&b, &s)) in bodies.iter().zip(surface).enumerate() {
            f.push(Vec3::ZERO, Vec3::ZERO, k as u32, 1, 1.0, b);
            f.surface[k] = s;
        }
        f
    }

    #[test]
    fn the_film_volume_is_shared_by_the_surface_particles() {
        // Body 0 is a plain fluid; bodies 1 and 2 are bubbles.
        let mut f = particles(&[0, 1, 1, 1, 1, 2, 2], &[true, true, true, true, false, true, false]);
        let mut b = vec![bubble(1, 1.5e-6), bubble(2, 0.25e-6)];
        let mut scratch = FilmScratch::default();
        update_films(&mut b, &mut f, &mut scratch);
        assert_eq!(f.film, vec![0.0, 0.5, 0.5, 0.5, 0.0, 0.25, 0.0]);
        assert_eq!((b[0].surface_count, b[1].surface_count), (3, 1));
        for bubble in &b {
            assert!((bubble.held_volume() - bubble.film_volume).abs() < 1e-15);
        }
        // The surface grows: a thinner film over more particles, the same volume.
        f.surface[4] = true;
        update_films(&mut b, &mut f, &mut scratch);
        assert_eq!(f.film[1..5], [0.375; 4]);
        assert!((b[0].held_volume() - 1.5e-6).abs() < 1e-15);
    }

    #[test]
    fn a_surface_too_small_for_the_film_is_reported() {
        let mut f = particles(&[0, 0], &[true, false]);
        let mut b = vec![bubble(0, 3e-6)];
        update_films(&mut b, &mut f, &mut FilmScratch::default());
        assert!(b[0].overfull);
        assert_eq!(f.film, vec![1.0, 0.0]);
        assert!((b[0].required_fraction(1) - 3.0).abs() < 1e-12);
    }
}
