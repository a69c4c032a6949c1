//! Circular nozzles that add fluid during a run (a tap, a sauce stream, a gas jet).
//!
//! A nozzle of radius r at centre c emits along the unit direction d at speed v. Its particles
//! leave in flat layers, a disc of the square lattice of spacing Δx in the plane normal to d:
//! a new layer is placed once the previous one has moved a spacing away, so the stream has the
//! rest spacing along d too and its flux is v·πr² (the disc's N particles per Δx of travel).
//! Between layers the next one waits behind the nozzle plane: a layer due part-way through a
//! step is placed at the distance it would have travelled since, so the spacing does not
//! depend on Δt.
//!
//! The particle capacity is fixed at load: every emitter's whole stream is counted then, the
//! particle arrays are reserved for it, and a stream that would exceed
//! `simulation.max_fluid_particles` stops when the capacity is reached (`sphrs info` says when).

use glam::Vec3;

/// The in-plane offsets (in units of the plane's basis) of one layer: the square lattice
/// points (i, j)·Δx with |(i, j)|·Δx ≤ r, centred on the axis. At least the centre point.
pub fn disc_offsets(radius: f32, dx: f32) -> Vec<[f32; 2]> {
    let n = (radius / dx).floor() as i32;
    let mut offsets = Vec::new();
    for j in -n..=n {
        for i in -n..=n {
            let (a, b) = (i as f32 * dx, j as f32 * dx);
            if a * a + b * b <= radius * radius * (1.0 + 1e-6) {
                offsets.push([a, b]);
            }
        }
    }
    offsets
}

/// A nozzle: a disc of `radius` at `centre` emitting along `direction` at `speed`, open from
/// `start` to `end` (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nozzle {
    /// Centre of the disc (m).
    pub centre: Vec3,
    /// Emission direction (normalised here).
    pub direction: Vec3,
    /// Disc radius (m).
    pub radius: f32,
    /// Emission speed (m/s).
    pub speed: f32,
    /// Opening time (s).
    pub start: f32,
    /// Closing time (s).
    pub end: f32,
}

impl Nozzle {
    /// The most layers it places at spacing `dx` (one at `start`, then one per Δx of travel;
    /// the nozzle closes at `end`, so a layer due exactly then is counted but not placed).
    pub fn layer_count(&self, dx: f32) -> u64 {
        ((self.speed * (self.end - self.start).max(0.0) / dx).floor() as u64) + 1
    }
}

/// An emitter of a running simulation.
#[derive(Clone, Debug)]
pub struct Emitter {
    /// Phase index of its particles.
    pub phase: u16,
    /// The body index its particles carry.
    pub body: u32,
    centre: Vec3,
    direction: Vec3,
    speed: f32,
    start: f64,
    end: f64,
    /// Layer points relative to the centre, in world space.
    layer: Vec<Vec3>,
    /// How far the last layer has travelled past the nozzle plane (m); None until the nozzle
    /// opens.
    pub(crate) travelled: Option<f64>,
    /// Particles emitted so far.
    pub emitted: u64,
    /// The film phase its particles carry (a film-forming emitter), else their own phase.
    pub film_phase: Option<u16>,
    /// True once the capacity stopped it.
    pub stopped_by_capacity: bool,
}

impl Emitter {
    /// The emitter of `nozzle` at spacing `dx`, for particles of `phase` and `body`.
    pub fn new(nozzle: &Nozzle, dx: f32, phase: u16, body: u32) -> Self {
        let direction = nozzle.direction.normalize();
        // Any two unit vectors normal to d and to each other span the nozzle plane.
        let (u, w) = direction.any_orthonormal_pair();
        let layer = disc_offsets(nozzle.radius, dx).into_iter().map(|[a, b]| a * u + b * w).collect();
        Self {
            phase,
            body,
            centre: nozzle.centre,
            direction,
            speed: nozzle.speed,
            start: nozzle.start as f64,
            end: nozzle.end as f64,
            layer,
            travelled: None,
            emitted: 0,
            film_phase: None,
            stopped_by_capacity: false,
        }
    }

    /// Particles per layer.
    pub fn layer_size(&self) -> usize {
        self.layer.len()
    }

    /// Calls `place(x, v)` for every particle due in the step [t, t + dt), with `room`
    /// particles left in the capacity; returns how many it placed.
    pub fn emit(&mut self, t: f64, dt: f32, dx: f32, room: usize, mut place: impl FnMut(Vec3, Vec3)) -> usize {
        if t + 1e-9 < self.start || t >= self.end - 1e-9 || self.stopped_by_capacity {
            return 0;
        }
        let velocity = self.direction * self.speed;
        // On opening, a virtual layer one spacing ahead makes the first real one due; if the
        // step starts after `start`, that layer left at `start` and has travelled since.
        let dx = dx as f64;
        let travelled = self.travelled.get_or_insert(dx + self.speed as f64 * (t - self.start).max(0.0));
        let mut placed = 0;
        // Accumulated in f64 and with a tolerance of 1e-4Δx, a layer due exactly at a step
        // start is placed in that step whatever the rounding (1e-4Δx early is harmless).
        while *travelled >= dx * (1.0 - 1e-4) {
            if placed + self.layer.len() > room {
                self.stopped_by_capacity = true;
                break;
            }
            // The layer left the plane (travelled − Δx) ago and moves on with the step below.
            let base = self.centre + self.direction * (*travelled - dx) as f32;
            for &p in &self.layer {
                place(base + p, velocity);
            }
            placed += self.layer.len();
            *travelled -= dx;
        }
        *travelled += self.speed as f64 * dt as f64;
        self.emitted += placed as u64;
        placed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_is_the_lattice_points_inside_the_nozzle() {
        assert_eq!(disc_offsets(0.4, 1.0).len(), 1);
        assert_eq!(disc_offsets(1.0, 1.0).len(), 5);
        assert_eq!(disc_offsets(1.5, 1.0).len(), 9);
        // The count approaches πr²/Δx² for a wide nozzle.
        let n = disc_offsets(20.0, 1.0).len() as f64;
        assert!((n / (std::f64::consts::PI * 400.0) - 1.0).abs() < 0.01, "{n}");
    }
}
