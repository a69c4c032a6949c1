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
//! gives on a particle lattice cannot arise.

pub mod profile;
pub mod surface;

use crate::geometry::shape::SolidSurface;
use crate::kernels::Kernel;
use glam::Vec3;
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
    /// Smooth walls where the solid allows (static, uncut, not a mesh); boundary particles
    /// for the others.
    Smooth,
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
    /// Its thickness: the boundary particles' `layers`·Δx it replaces (m).
    pub thickness: f32,
}

impl WallSolid {
    /// The smooth wall of `solid` (None where the solid keeps boundary particles: moving,
    /// cut, or a mesh).
    pub fn of(solid: &SolidSurface<'_>, phase: u16, dx: f32) -> Option<Self> {
        Some(Self { geometry: WallGeometry::of(solid)?, phase, thickness: solid.layers as f32 * dx })
    }
}

/// A wall a particle touches: which one, and where.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// Index of the wall.
    pub wall: u16,
    /// Distance, normal and coverage at x(t).
    pub touch: Touch,
}

impl Contact {
    /// The signed distance at a predicted position `predicted` of a particle at `now`.
    #[inline]
    pub fn distance_at(&self, now: Vec3, predicted: Vec3) -> f32 {
        self.touch.distance + self.touch.normal.dot(predicted - now)
    }
}

/// The walls of a run with their profiles, and each fluid particle's contacts this step.
#[derive(Clone, Debug, Default)]
pub struct SmoothWalls {
    walls: Vec<WallSolid>,
    profiles: Vec<SlabProfile>,
    /// Per wall, its profile.
    profile_of: Vec<usize>,
    reach: f32,
    behind: f32,
    counts: Vec<u8>,
    contacts: Vec<[Contact; MAX_TOUCHES]>,
}

impl SmoothWalls {
    /// `walls` with profiles for the run's kernels and adhesion shape, buffers for `capacity`
    /// fluid particles.
    pub fn new<D: Kernel, G: Kernel>(
        walls: Vec<WallSolid>,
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
        let behind = profiles.iter().map(|p| p.thickness() + p.reach()).fold(0.0, f32::max);
        Self {
            walls,
            profiles,
            profile_of,
            reach,
            behind,
            counts: Vec::with_capacity(capacity),
            contacts: Vec::with_capacity(capacity),
        }
    }

    /// Whether there are any.
    pub fn is_empty(&self) -> bool {
        self.walls.is_empty()
    }

    /// The walls.
    pub fn walls(&self) -> &[WallSolid] {
        &self.walls
    }

    /// Finds each particle's contacts at `positions` (x(t)).
    pub fn update(&mut self, positions: &[Vec3]) {
        let n = positions.len();
        self.counts.clear();
        self.counts.resize(n, 0);
        self.contacts.clear();
        self.contacts.resize(n, [Contact::default(); MAX_TOUCHES]);
        if self.walls.is_empty() {
            return;
        }
        let (walls, reach, behind) = (&self.walls, self.reach, self.behind);
        self.counts.par_iter_mut().zip(self.contacts.par_iter_mut()).zip(positions).for_each(|((count, slots), &x)| {
            let mut k = 0usize;
            for (w, wall) in walls.iter().enumerate() {
                wall.geometry.touches(x, behind, reach, |touch| {
                    if k < MAX_TOUCHES {
                        slots[k] = Contact { wall: w as u16, touch };
                        k += 1;
                    }
                });
            }
            *count = k as u8;
        });
    }

    /// Particle `i`'s contacts this step.
    #[inline]
    pub fn contacts(&self, i: usize) -> &[Contact] {
        match self.counts.get(i) {
            Some(&k) => &self.contacts[i][..k as usize],
            None => &[],
        }
    }

    /// The terms of contact `c` at distance `d`, scaled by its coverage.
    #[inline]
    pub fn terms(&self, c: &Contact, d: f32) -> WallTerms {
        let t = self.profiles[self.profile_of[c.wall as usize]].at(d);
        if c.touch.coverage == 1.0 { t } else { t.scaled(c.touch.coverage) }
    }

    /// The solid phase of contact `c`.
    #[inline]
    pub fn phase(&self, c: &Contact) -> u16 {
        self.walls[c.wall as usize].phase
    }

    /// The wall guard of the curved walls (ellipsoids and cylinders, which have no
    /// [`crate::geometry::collide::Collider`]): a particle whose centre is inside such a wall
    /// is put on the nearer of its two faces and loses its velocity into the wall. Returns
    /// whether it was inside.
    #[inline]
    pub fn resolve(&self, x: &mut Vec3, v: &mut Vec3) -> bool {
        let mut crossed = false;
        for wall in &self.walls {
            if !matches!(wall.geometry, WallGeometry::Analytic { .. }) {
                continue;
            }
            let t = wall.thickness;
            let mut hit = None;
            wall.geometry.touches(*x, t, 0.0, |touch| hit = Some(touch));
            if let Some(Touch { distance, normal, .. }) = hit {
                // Out through the nearer face: the fluid side, or the far side of a thin wall.
                let (depth, out) = if distance > -0.5 * t { (-distance, normal) } else { (t + distance, -normal) };
                *x += out * depth;
                let into = v.dot(out);
                if into < 0.0 {
                    *v -= out * into;
                }
                crossed = true;
            }
        }
        crossed
    }

    /// Bytes held by the contact buffers.
    pub fn memory_bytes(&self) -> usize {
        self.counts.capacity() + self.contacts.capacity() * std::mem::size_of::<[Contact; MAX_TOUCHES]>()
    }
}
