//! Smooth walls: solids that act on the fluid through their signed distance instead of a
//! layer of boundary particles (`simulation.boundary = "smooth"`, docs/solver.md).
//!
//! A particle wall is a lattice: its density, pressure and adhesion sums ripple with the
//! particle's position along the wall, and a contact line sits in those ripples. A smooth wall
//! contributes the continuum limit of the same sums ([`profile`]), which depends on the
//! distance to the surface alone ([`surface`]): no lattice, and every wall term acts along
//! the normal except friction, which the wall's viscosity sets. The fluid model (Algorithm 1
//! and the pairwise forces) is unchanged; each sum over boundary neighbours b becomes one
//! term per wall within reach:
//!
//! - density: Σ_b n0 V_b W_ib → n0·number(d*);
//! - pressure: Σ_b n0 V_b (p_i + p_b) ∇W_ib → n0 [(p_i + p̄_i)·gradient(d)·n + ρ0 H(d)·g], the
//!   hydrostatic extrapolation p_b = p̄_i + ρ0 g·(x_b − x_i) integrated over the wall;
//! - adhesion: Σ_b c m_i ρ0 V_b S(r*) (x_b − x_i)/r → −c m_i ρ0·adhesion(d*)·n;
//! - friction: Σ_b ν V_b (v_i·x_ib)/(r² + ε) ∇W_ib → ν F(d)·v_i.
//!
//! d is read at x(t) once per step; inside the pressure loop a predicted position x* reads
//! d* = d + n·(x* − x), so the loop evaluates no geometry. Algorithm 1's predicted distance
//! thus enters along the normal only: the lateral "negative friction" a predicted distance
//! gives on a particle lattice cannot arise. A keyframed solid's wall moves ([`motion`]): its
//! distance is read in its rest pose, and its velocity at the particle enters d* and friction.

pub mod edge;
pub mod motion;
pub mod profile;
pub mod surface;

use crate::geometry::sdf::LoadedMesh;
use crate::geometry::shape::{HalfSpace, SolidSurface};
use crate::kernels::Kernel;
use crate::kinematics::Motion;
use edge::EdgeProfile;
use glam::Vec3;
use motion::WallMotion;
use profile::{SlabProfile, WallTerms};
use rayon::prelude::*;
use surface::{Touch, WallGeometry};

/// `simulation.boundary`: how solids act on the fluid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryMethod {
    /// Layers of boundary particles with Akinci volumes ([`crate::geometry::boundary`]).
    #[default]
    Particles,
    /// Smooth walls for every solid ([`WallSolid`]).
    Smooth,
}

impl BoundaryMethod {
    /// The name scene files use.
    pub fn name(self) -> &'static str {
        match self {
            BoundaryMethod::Particles => "particles",
            BoundaryMethod::Smooth => "smooth",
        }
    }
}

/// Walls one particle may touch at once (a box's corner is three).
pub const MAX_TOUCHES: usize = 4;

/// One smooth solid as the scene gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct WallSolid {
    /// Its surface.
    pub geometry: WallGeometry,
    /// Its solid phase.
    pub phase: u16,
    /// The spacing Δx of the boundary particles it stands for (m).
    pub spacing: f32,
    /// Its thickness, the particles' `layers`·Δx (m).
    pub thickness: f32,
    /// The half-spaces it is cut to: across each plane the wall fades like a plane's rim.
    pub keep: Vec<HalfSpace>,
    /// The width over which it fades across a plane's rim or a cut: the reach of the run's
    /// kernels and force once the walls are built (0, a sharp cut, before).
    pub fade: f32,
    /// A keyframed solid's motion (None: static).
    pub motion: Option<WallMotion>,
}

impl WallSolid {
    /// The smooth wall of `solid` (`mesh`: the loaded mesh of a mesh shape), moved by `motion`
    /// if it is keyframed.
    pub fn of(
        solid: &SolidSurface<'_>,
        phase: u16,
        dx: f32,
        mesh: Option<&LoadedMesh>,
        motion: Option<Motion>,
    ) -> Option<Self> {
        Some(Self {
            geometry: WallGeometry::of(solid, mesh)?,
            phase,
            spacing: dx,
            thickness: solid.layers as f32 * dx,
            keep: solid.keep.to_vec(),
            fade: 0.0,
            motion: motion.map(WallMotion::new),
        })
    }

    /// Calls `touch` for each part of the wall within (−`behind`, `reach`) of `x`, faded across
    /// its cuts.
    #[inline]
    pub fn touches(&self, x: Vec3, behind: f32, reach: f32, mut touch: impl FnMut(Touch)) {
        self.touches_moving(x, behind, reach, |t, _| touch(t));
    }

    /// [`WallSolid::touches`] with the velocity of the wall's motion at `x`.
    #[inline]
    pub fn touches_moving(&self, x: Vec3, behind: f32, reach: f32, mut touch: impl FnMut(Touch, Vec3)) {
        // A moving wall is read in its rest pose, where its cuts are given too.
        let q = self.motion.as_ref().map_or(x, |m| m.to_rest(x));
        self.geometry.touches(q, behind, reach, self.fade, |mut t| {
            let foot = q - t.normal * t.distance;
            for h in &self.keep {
                t.coverage *= surface::rim((foot - Vec3::from(h.point)).dot(Vec3::from(h.normal)), self.fade);
            }
            if t.coverage > 0.0 {
                let velocity = match &self.motion {
                    Some(m) => {
                        t.normal = m.turn(t.normal);
                        m.velocity(q)
                    }
                    None => Vec3::ZERO,
                };
                touch(t, velocity)
            }
        });
    }

    /// Whether the wall guard needs this wall (the others have a
    /// [`crate::geometry::collide::Collider`]): curved, mesh, cut or moving walls.
    fn guarded_here(&self) -> bool {
        matches!(self.geometry, WallGeometry::Analytic { .. } | WallGeometry::Mesh { .. })
            || !self.keep.is_empty()
            || self.motion.is_some()
    }
}

/// A wall a particle touches: which one, and where.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// Index of the wall.
    pub wall: u16,
    /// Distance, normal and coverage at x(t).
    pub touch: Touch,
    /// The velocity of the wall's motion at the particle over the step (zero for a static wall).
    pub velocity: Vec3,
    /// How far the wall moves towards the particle over the step, n·v_w·Δt.
    pub advance: f32,
}

impl Contact {
    /// The signed distance at a predicted position `predicted` of a particle at `now`, from
    /// the wall where it is at the step's end.
    #[inline]
    pub fn distance_at(&self, now: Vec3, predicted: Vec3) -> f32 {
        self.touch.distance + self.touch.normal.dot(predicted - now) - self.advance
    }
}

/// The walls of a run with their profiles, and each fluid particle's contacts this step.
#[derive(Clone, Debug, Default)]
pub struct SmoothWalls {
    walls: Vec<WallSolid>,
    profiles: Vec<SlabProfile>,
    /// Per wall, its profile.
    profile_of: Vec<usize>,
    /// Per profile, the edge correction of box containers (None without any).
    edges: Vec<Option<EdgeProfile>>,
    reach: f32,
    behind: f32,
    /// Δt of the current step, for the moving walls' advance.
    dt: f32,
    counts: Vec<u8>,
    contacts: Vec<[Contact; MAX_TOUCHES]>,
}

impl SmoothWalls {
    /// `walls` with profiles for the run's kernels and adhesion shape, buffers for `capacity`
    /// fluid particles.
    pub fn new<D: Kernel, G: Kernel>(
        mut walls: Vec<WallSolid>,
        density: &D,
        gradient: &G,
        adhesion: Option<&crate::interaction::InteractionShape>,
        capacity: usize,
    ) -> Self {
        let mut profiles: Vec<SlabProfile> = Vec::new();
        let profile_of = walls
            .iter()
            .map(|w| match profiles.iter().position(|p| p.thickness() == w.thickness) {
                Some(k) => k,
                None => {
                    profiles.push(SlabProfile::new(w.thickness, density, gradient, adhesion));
                    profiles.len() - 1
                }
            })
            .collect();
        let reach = profiles.iter().map(SlabProfile::reach).fold(0.0, f32::max);
        for wall in &mut walls {
            wall.fade = reach;
        }
        let edges = (0..profiles.len())
            .map(|k| {
                let boxed = walls
                    .iter()
                    .zip(&profile_of)
                    .any(|(w, &p)| p == k && matches!(w.geometry, WallGeometry::BoxContainer { .. }));
                boxed.then(|| EdgeProfile::new(profiles[k].thickness(), profiles[k].thickness(), density, gradient))
            })
            .collect();
        let behind = profiles.iter().map(|p| p.thickness() + p.reach()).fold(0.0, f32::max);
        Self {
            walls,
            profiles,
            profile_of,
            edges,
            reach,
            behind,
            dt: 0.0,
            counts: Vec::with_capacity(capacity),
            contacts: Vec::with_capacity(capacity),
        }
    }

    /// [`SmoothWalls::new`] with the run's kernel pair: what every backend builds from the
    /// scene's smooth solids.
    pub fn for_kernels(
        walls: Vec<WallSolid>,
        kernels: crate::kernels::KernelPair,
        adhesion: Option<&crate::interaction::InteractionShape>,
        capacity: usize,
    ) -> Self {
        match kernels {
            crate::kernels::KernelPair::Poly6Spiky { density, gradient } => {
                Self::new(walls, &density, &gradient, adhesion, capacity)
            }
            crate::kernels::KernelPair::Cubic(k) => Self::new(walls, &k, &k, adhesion, capacity),
        }
    }

    /// The walls, in the order contacts name them.
    pub fn walls(&self) -> &[WallSolid] {
        &self.walls
    }

    /// The distinct slab profiles (one per wall thickness).
    pub fn profiles(&self) -> &[SlabProfile] {
        &self.profiles
    }

    /// The edge correction of profile `profile` (None: no box container uses it).
    pub fn edge(&self, profile: usize) -> Option<&EdgeProfile> {
        self.edges[profile].as_ref()
    }

    /// The window contacts are found in: (behind, reach) of the surface.
    pub fn window(&self) -> (f32, f32) {
        (self.behind, self.reach)
    }

    /// Whether wall `wall` needs the guard of [`SmoothWalls::resolve`].
    pub fn guards(&self, wall: usize) -> bool {
        self.walls[wall].guarded_here()
    }

    /// Poses the moving walls for the step from `t0` to `t1`.
    pub fn move_walls(&mut self, t0: f64, t1: f64) {
        self.dt = (t1 - t0) as f32;
        for motion in self.walls.iter_mut().filter_map(|w| w.motion.as_mut()) {
            motion.step(t0, t1);
        }
    }

    /// Finds each particle's contacts at `positions` (x(t)). Without walls nothing is kept
    /// (every particle then has no contact); with them every count is rewritten, and only the
    /// slots a count covers are read, so neither buffer is cleared.
    pub fn update(&mut self, positions: &[Vec3]) {
        if self.walls.is_empty() {
            return;
        }
        let n = positions.len();
        self.counts.resize(n, 0);
        self.contacts.resize(n, [Contact::default(); MAX_TOUCHES]);
        let (walls, reach, behind, dt) = (&self.walls, self.reach, self.behind, self.dt);
        self.counts.par_iter_mut().zip(self.contacts.par_iter_mut()).zip(positions).for_each(|((count, slots), &x)| {
            let mut k = 0usize;
            for (w, wall) in walls.iter().enumerate() {
                wall.touches_moving(x, behind, reach, |touch, velocity| {
                    if k < MAX_TOUCHES {
                        let advance = touch.normal.dot(velocity) * dt;
                        slots[k] = Contact { wall: w as u16, touch, velocity, advance };
                        k += 1;
                    }
                });
            }
            *count = k as u8;
        });
    }

    /// Particle `i`'s contacts this step.
    #[inline]
    fn contacts(&self, i: usize) -> &[Contact] {
        match self.counts.get(i) {
            Some(&k) => &self.contacts[i][..k as usize],
            None => &[],
        }
    }

    /// Whether particle `i` touches any wall.
    #[inline]
    pub fn touches(&self, i: usize) -> bool {
        self.counts.get(i).is_some_and(|&k| k > 0)
    }

    /// The terms of contact `c` at distance `d`, scaled by its coverage.
    #[inline]
    fn terms(&self, c: &Contact, d: f32) -> WallTerms {
        let t = self.profiles[self.profile_of[c.wall as usize]].at(d);
        if c.touch.coverage == 1.0 { t } else { t.scaled(c.touch.coverage) }
    }

    /// One term of contact `c` at distance `d`, scaled by its coverage.
    #[inline]
    fn term(&self, c: &Contact, d: f32, term: impl Fn(&WallTerms) -> f32) -> f32 {
        self.profiles[self.profile_of[c.wall as usize]].term_at(d, term) * c.touch.coverage
    }

    /// Calls `edge` for each pair of particle `i`'s contacts that are two faces of one box
    /// container (the only wall that touches a particle twice), with its edge profile.
    #[inline]
    fn for_each_edge(&self, i: usize, mut edge: impl FnMut(&EdgeProfile, &Contact, &Contact)) {
        let contacts = self.contacts(i);
        for (k, a) in contacts.iter().enumerate() {
            let Some(profile) = &self.edges[self.profile_of[a.wall as usize]] else { continue };
            for b in contacts[k + 1..].iter().filter(|b| b.wall == a.wall) {
                edge(profile, a, b);
            }
        }
    }

    /// The walls' share Σ ∫ W dy of particle `i`'s number density (times n0) at its
    /// predicted position `predicted`, `now` being x(t).
    #[inline]
    pub fn number(&self, i: usize, now: Vec3, predicted: Vec3) -> f32 {
        let mut number = 0.0;
        for c in self.contacts(i) {
            number += self.term(c, c.distance_at(now, predicted), |t| t.number);
        }
        self.for_each_edge(i, |edge, a, b| {
            number -= edge
                .at(a.distance_at(now, predicted), a.touch.normal, b.distance_at(now, predicted), b.touch.normal)
                .number;
        });
        number
    }

    /// The walls' pressure sum for particle `i` (times n0): Σ ∫ (p_i + p_b) ∇W dy with
    /// `pressure_sum` = p_i + p̄_i and p_b extrapolated by `rho0_g` = ρ0·g.
    #[inline]
    pub fn pressure_gradient(&self, i: usize, pressure_sum: f32, rho0_g: Vec3) -> Vec3 {
        let mut sum = Vec3::ZERO;
        for c in self.contacts(i) {
            let (t, n) = (self.terms(c, c.touch.distance), c.touch.normal);
            sum += n * (pressure_sum * t.gradient) + t.hydrostatic(n, rho0_g);
        }
        self.for_each_edge(i, |edge, a, b| {
            sum -= edge.at(a.touch.distance, a.touch.normal, b.touch.distance, b.touch.normal).gradient * pressure_sum;
        });
        sum
    }

    /// The walls' pairwise force on particle `i` at its predicted position: Σ −c·m·ρ0 ∫ S r̂
    /// dy with `factor(phase)` = c·m·ρ0 for the solid phase of each wall.
    #[inline]
    pub fn adhesion(&self, i: usize, now: Vec3, predicted: Vec3, factor: impl Fn(u16) -> f32) -> Vec3 {
        let mut force = Vec3::ZERO;
        for c in self.contacts(i) {
            let f = factor(self.walls[c.wall as usize].phase);
            if f != 0.0 {
                force -= c.touch.normal * (f * self.term(c, c.distance_at(now, predicted), |t| t.adhesion));
            }
        }
        force
    }

    /// The walls' friction sum for particle `i` moving at `v`: Σ ν Σ_b V_b (v_ib·x_ib)∇W/(r² + ε)
    /// with `nu(phase)` the wall's viscosity, v_ib relative to the wall.
    #[inline]
    pub fn friction(&self, i: usize, v: Vec3, nu: impl Fn(u16) -> f32) -> Vec3 {
        let mut sum = Vec3::ZERO;
        for c in self.contacts(i) {
            let nu = nu(self.walls[c.wall as usize].phase);
            if nu != 0.0 {
                sum += self.terms(c, c.touch.distance).friction(c.touch.normal, v - c.velocity) * nu;
            }
        }
        sum
    }

    /// The wall guard of the walls without a [`crate::geometry::collide::Collider`] (curved,
    /// mesh or cut ones): a particle whose centre is past the wall's first layer of
    /// boundary particles (deeper than Δx/2; nearer, it is where strong adhesion can hold it,
    /// as between particle layers) is put back at that depth on the nearer side of the wall,
    /// and loses its velocity into the wall (relative to a moving wall). Returns whether it
    /// was moved.
    #[inline]
    pub fn resolve(&self, x: &mut Vec3, v: &mut Vec3) -> bool {
        let mut crossed = false;
        for wall in self.walls.iter().filter(|w| w.guarded_here()) {
            let (t, first) = (wall.thickness, 0.5 * wall.spacing);
            let mut hit = None;
            wall.touches_moving(*x, t - first, -first, |touch, velocity| {
                if touch.coverage >= 0.5 {
                    hit = Some((touch, velocity))
                }
            });
            if let Some((Touch { distance, normal, .. }, wall_velocity)) = hit {
                // Back through the nearer face: the fluid side, or the far side of a thin wall.
                let (depth, out) =
                    if distance > -0.5 * t { (-first - distance, normal) } else { (t - first + distance, -normal) };
                let into = (*v - wall_velocity).dot(out);
                *x += out * depth;
                if into < 0.0 {
                    *v -= out * into;
                }
                crossed = true;
            }
        }
        crossed
    }

    /// Whether any wall needs the guard of [`SmoothWalls::resolve`].
    pub fn need_guard(&self) -> bool {
        self.walls.iter().any(WallSolid::guarded_here)
    }

    /// Bytes held by the contact buffers.
    pub fn memory_bytes(&self) -> usize {
        self.counts.capacity() + self.contacts.capacity() * std::mem::size_of::<[Contact; MAX_TOUCHES]>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::sdf::Sdf;

    #[test]
    fn the_guard_puts_a_particle_past_a_curved_walls_first_layer_back_on_the_fluid_side() {
        // An egg-shaped shell holding the fluid and a tube's side wall: a particle 0.8Δx
        // into the wall, moving further in, goes back to Δx/2 deep and stops moving in.
        let dx = 0.01;
        let shell = Sdf::Ellipsoid { centre: Vec3::ZERO, radii: Vec3::new(0.5, 0.7, 0.5) };
        let tube = Sdf::Cylinder { base: Vec3::ZERO, axis: Vec3::Y, height: 1.0, radius: 0.3, capped: false };
        for (sdf, x, out) in
            [(shell, Vec3::new(0.0, 0.708, 0.0), -Vec3::Y), (tube, Vec3::new(0.308, 0.5, 0.0), -Vec3::X)]
        {
            let wall = WallSolid {
                geometry: WallGeometry::Analytic { sdf, inside: true },
                phase: 1,
                spacing: dx,
                thickness: 2.0 * dx,
                keep: vec![],
                fade: 4.0 * dx,
                motion: None,
            };
            let walls = SmoothWalls { walls: vec![wall], ..Default::default() };
            let (mut x, mut v) = (x, -out);
            let start = x;
            assert!(walls.resolve(&mut x, &mut v));
            println!("{sdf:?}: {start} → {x}, velocity {v}");
            // The fluid is inside: the depth into the wall is the shape's own signed distance.
            let depth = sdf.distance(x);
            assert!((depth - 0.5 * dx).abs() < 1e-5, "left {depth} deep");
            assert!((x - start).dot(out) > 0.0 && v.length() < 1e-6, "moved {} with velocity {v}", x - start);
        }
    }
}
