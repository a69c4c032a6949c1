//! PCISPH (Solenthaler & Pajarola 2009) as in Algorithm 1 of the paper (docs/solver.md), in the
//! number-density form of Solenthaler & Pajarola 2008 so that phases of different rest
//! density meet without spurious pressure:
//!
//! - density:  ρ*_i = m_i (Σ_j W(x*_i − x*_j) + Σ_b n0 V_b W(x*_i − x_b)), self included;
//! - pressure: p_i += δ·max(ρ*_i − ρ0_i, 0) (clamped at the free surface), p_i = 0 at start;
//! - force:    m_i a^p_i = −Σ_j (p_i + p_j)/n0² ∇W_ij − Σ_b n0 V_b (p_i + p_b)/n0² ∇W_ib.
//!
//! With equal masses the force is the usual −m² Σ (p_i/ρ0² + p_j/ρ0²) ∇W_ij. A boundary
//! neighbour carries the fluid pressure around i extrapolated hydrostatically to its
//! position, p_b = max(p̄_i + ρ0_i g·(x_b − x_i), 0), with p̄_i the Shepard average
//! Σ_j p_j W_ij / Σ_j W_ij over i and its fluid neighbours (Adami et al. 2012, static wall).
//! Two simpler choices fail a still tank: plain mirroring (p_b = p_i) gives a wall no
//! vertical pressure gradient, so the fluid beside a vertical wall lacks support, sinks along
//! it and drives a circulation (rms speed 0.08 m/s in a 0.4 m deep tank, ∝ g); and
//! extrapolating p_i itself leaves a slightly under-dense wall particle (p_i = 0) pushed into
//! the wall by its neighbours' pressure with nothing pushing back, which fires it off the
//! wall again (single-particle spikes of 0.2–0.4 m/s).
//!
//! The pressure gradient is divided by the lattice normalisation C of
//! [`crate::kernels::lattice_gradient_normalisation`], so that on the prototype lattice it
//! reads the slope of a linear pressure field exactly (uncorrected, Spiky at h = 2Δx makes a
//! still tank's pressure grow 5.6 % faster than ρ0·g·d). The scale is the same for every
//! pair, so forces stay antisymmetric.
//!
//! δ = C·n0² / (2 Δt² Σ_j |∇W_ij|²) is the same for every phase: the prototype is the same
//! lattice and m/ρ0 = 1/n0; the factor C undoes the gradient scale in the prediction. The
//! loop runs at least `min_iterations` and stops when the largest
//! compression is below `max_density_error` or at `max_iterations`. The pressure gradient
//! uses the kernel gradients at x(t) stored in the neighbour lists; densities use the
//! predicted positions. A predicted force (the pairwise interaction, Algorithm 1 line 21) is
//! evaluated at the same predicted positions as the density of each iteration and enters the
//! next prediction and the final integration; it starts at 0 like the pressure force.

use super::{PressureOutput, PressureSolver, SolveStats};
use crate::backend::cpu::forces::{FluidContext, PredictedForce};
use crate::kernels::Kernel;
use glam::{DVec3, Vec3};
use rayon::prelude::*;

/// Particles per chunk of the mean-error sum: fixed chunks keep the f64 sum deterministic.
const SUM_CHUNK: usize = 4096;

/// PCISPH settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PcisphSettings {
    /// Stop when max (ρ* − ρ0)/ρ0 ≤ this.
    pub max_density_error: f32,
    /// Iterations always done.
    pub min_iterations: u32,
    /// Iterations never exceeded.
    pub max_iterations: u32,
    /// δ·Δt² from the prototype, including the factor C (δ itself depends on the step's Δt).
    pub delta_dt2: f32,
    /// 1/C: the pressure-gradient normalisation.
    pub gradient_scale: f32,
}

/// The PCISPH pressure solver with its reusable buffers.
pub struct Pcisph<K: Kernel> {
    settings: PcisphSettings,
    density_kernel: K,
    predicted: Vec<Vec3>,
    pressure_accel: Vec<Vec3>,
    predicted_accel: Vec<Vec3>,
    wall_force: Vec<Vec3>,
    error: Vec<f32>,
    chunk_sums: Vec<f64>,
    wall_chunks: Vec<DVec3>,
}

impl<K: Kernel> Pcisph<K> {
    /// A solver using `density_kernel` for the predicted density, with buffers for
    /// `capacity` fluid particles so that stepping allocates nothing.
    pub fn new(settings: PcisphSettings, density_kernel: K, capacity: usize) -> Self {
        let chunks = capacity.div_ceil(SUM_CHUNK);
        Self {
            settings,
            density_kernel,
            predicted: Vec::with_capacity(capacity),
            pressure_accel: Vec::with_capacity(capacity),
            predicted_accel: Vec::with_capacity(capacity),
            wall_force: Vec::with_capacity(capacity),
            error: Vec::with_capacity(capacity),
            chunk_sums: Vec::with_capacity(chunks),
            wall_chunks: Vec::with_capacity(chunks),
        }
    }

    /// Bytes held by the solver's buffers.
    pub fn memory_bytes(&self) -> usize {
        (self.predicted.capacity()
            + self.pressure_accel.capacity()
            + self.predicted_accel.capacity()
            + self.wall_force.capacity())
            * 12
            + self.error.capacity() * 4
    }
}

impl<K: Kernel> PressureSolver for Pcisph<K> {
    fn solve(
        &mut self,
        ctx: &FluidContext<'_>,
        nonpressure: &[Vec3],
        mut predicted_force: Option<&mut dyn PredictedForce>,
        dt: f32,
        out: PressureOutput<'_>,
    ) -> SolveStats {
        let fluid = ctx.fluid;
        let n = fluid.len();
        let s = self.settings;
        let delta = s.delta_dt2 / (dt * dt);
        let n0 = ctx.rest_number_density;
        let force_scale = s.gradient_scale / (n0 * n0);
        let kernel = self.density_kernel;
        let w0 = kernel.value(0.0);
        let h2 = kernel.support() * kernel.support();
        let phases = ctx.phases;

        self.pressure_accel.clear();
        self.pressure_accel.resize(n, Vec3::ZERO);
        self.predicted_accel.clear();
        self.predicted_accel.resize(n, Vec3::ZERO);
        self.wall_force.clear();
        self.wall_force.resize(n, Vec3::ZERO);
        self.error.clear();
        self.error.resize(n, 0.0);
        out.pressure.fill(0.0);
        self.predicted.clear();
        self.predicted.par_extend(
            (0..n).into_par_iter().map(|i| fluid.position[i] + dt * (fluid.velocity[i] + dt * nonpressure[i])),
        );

        let mut stats = SolveStats::default();
        for iteration in 1..=s.max_iterations {
            // Predicted density and pressure update.
            let predicted = &self.predicted;
            out.density
                .par_iter_mut()
                .zip(out.pressure.par_iter_mut())
                .zip(self.error.par_iter_mut())
                .enumerate()
                .for_each(|(i, ((rho, p), err))| {
                    let xi = predicted[i];
                    let mut number = w0;
                    for &j in ctx.fluid_neighbours.neighbours(i) {
                        let d2 = (xi - predicted[j as usize]).length_squared();
                        if d2 < h2 {
                            number += kernel.value(d2.sqrt());
                        }
                    }
                    for &b in ctx.boundary_neighbours.neighbours(i) {
                        let d2 = (xi - ctx.boundary.position[b as usize]).length_squared();
                        if d2 < h2 {
                            number += n0 * ctx.boundary.volume[b as usize] * kernel.value(d2.sqrt());
                        }
                    }
                    number += n0 * ctx.walls.number(i, fluid.position[i], xi);
                    let phase = phases.get(fluid.phase[i] as usize);
                    *rho = phase.mass * number;
                    let compression = (*rho - phase.rest_density).max(0.0);
                    *p += delta * compression;
                    *err = compression / phase.rest_density;
                });
            let max_error = self.error.par_iter().copied().reduce(|| 0.0, f32::max);
            self.chunk_sums.clear();
            self.chunk_sums
                .par_extend(self.error.par_chunks(SUM_CHUNK).map(|c| c.iter().map(|&e| e as f64).sum::<f64>()));
            let mean_error = if n > 0 { self.chunk_sums.iter().sum::<f64>() / n as f64 } else { 0.0 };

            if let Some(force) = predicted_force.as_deref_mut() {
                force.acceleration(ctx, &self.predicted, &mut self.predicted_accel);
            }

            // Pressure acceleration and the next prediction.
            let pressure = &*out.pressure;
            let predicted_accel = &self.predicted_accel;
            self.pressure_accel
                .par_iter_mut()
                .zip(self.predicted.par_iter_mut())
                .zip(self.wall_force.par_iter_mut())
                .enumerate()
                .for_each(|(i, ((a, x_pred), wall_force))| {
                    let pi = pressure[i];
                    let xi = fluid.position[i];
                    let near_wall = !ctx.boundary_neighbours.is_empty_for(i) || ctx.walls.touches(i);
                    let mut force = Vec3::ZERO;
                    // Shepard average of the fluid pressure around i, for the wall pressure.
                    let (mut weighted_p, mut weight) = (pi * w0, w0);
                    let (neighbours, gradients) = ctx.fluid_neighbours.pairs(i);
                    for (&j, &gradient) in neighbours.iter().zip(gradients) {
                        let j = j as usize;
                        let pj = pressure[j];
                        force -= gradient * (pi + pj);
                        if near_wall {
                            let w = kernel.value((xi - fluid.position[j]).length());
                            weighted_p += pj * w;
                            weight += w;
                        }
                    }
                    let mut wall = Vec3::ZERO;
                    if near_wall {
                        let mean_p = weighted_p / weight;
                        let rho0_g = phases.get(fluid.phase[i] as usize).rest_density * ctx.gravity;
                        let (walls, gradients) = ctx.boundary_neighbours.pairs(i);
                        for (&b, &gradient) in walls.iter().zip(gradients) {
                            let b = b as usize;
                            let pb = (mean_p + rho0_g.dot(ctx.boundary.position[b] - xi)).max(0.0);
                            wall -= gradient * ((pi + pb) * n0 * ctx.boundary.volume[b]);
                        }
                        wall -= ctx.walls.pressure_gradient(i, pi + mean_p, rho0_g) * n0;
                    }
                    *wall_force = wall * force_scale;
                    *a = (force + wall) * (force_scale / phases.get(fluid.phase[i] as usize).mass);
                    *x_pred =
                        fluid.position[i] + dt * (fluid.velocity[i] + dt * (nonpressure[i] + *a + predicted_accel[i]));
                });

            stats = SolveStats {
                iterations: iteration,
                max_density_error: max_error,
                mean_density_error: mean_error as f32,
                wall_force: [0.0; 3],
            };
            if iteration >= s.min_iterations && max_error <= s.max_density_error {
                break;
            }
        }
        // Fixed chunks keep the f64 sum deterministic.
        self.wall_chunks.clear();
        self.wall_chunks
            .par_extend(self.wall_force.par_chunks(SUM_CHUNK).map(|c| c.iter().map(|f| f.as_dvec3()).sum::<DVec3>()));
        stats.wall_force = self.wall_chunks.iter().sum::<DVec3>().into();
        stats
    }

    fn pressure_acceleration(&self) -> &[Vec3] {
        &self.pressure_accel
    }

    fn predicted_acceleration(&self) -> &[Vec3] {
        &self.predicted_accel
    }
}
