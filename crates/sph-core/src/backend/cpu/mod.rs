//! The CPU backend: structure-of-arrays particles on rayon. Each step sorts the fluid by grid
//! cell, builds the neighbour lists (h and, with an interaction force, the enlarged R in the
//! same scan), evaluates the non-pressure [`forces`], runs the [`solver`] with the pairwise
//! force inside its loop, integrates (symplectic Euler), smooths by XSPH, applies the wall
//! guard and checks the result (docs/design.md, "The data flow of one step").

pub mod forces;
pub mod solver;

use super::stability::unstable_error;
use super::{Accelerations, Backend, Clock, NewParticle, Removal, StageTimes, StepStats, VectorField};
use crate::bubbles::{Bubble, FilmScratch, update_films};
use crate::error::SimulationError;
use crate::geometry::collide::Collider;
use crate::kernels::{Kernel, KernelPair};
use crate::kinematics::Motion;
use crate::model::{ClockParams, Model, ParticleState};
use crate::neighbours::NeighbourList;
use crate::neighbours::grid::{CellSort, UniformGrid};
use crate::particles::{BoundaryParticles, FluidParticles, PermuteScratch};
use crate::phase::PhaseTable;
use crate::surface::{Detector, SurfaceClassifier};
use crate::wall::SmoothWalls;
use forces::curvature::AkinciCurvature;
use forces::pairwise::PairwiseForce;
use forces::viscosity::Viscosity;
use forces::{FluidContext, NonPressureForce, PredictedForce, xsph};
use glam::Vec3;
use rayon::prelude::*;
use solver::pcisph::{Pcisph, PcisphSettings};
use solver::{PressureOutput, PressureSolver, SolveStats};
use std::time::Instant;

/// The neighbour lists of one step.
#[derive(Default)]
struct Neighbours {
    fluid: NeighbourList,
    boundary: NeighbourList,
    fluid_interaction: NeighbourList,
    boundary_interaction: NeighbourList,
}

/// The CPU backend of one run.
pub struct CpuBackend {
    phases: PhaseTable,
    h: f32,
    n0: f32,
    kernels: KernelPair,
    grid: UniformGrid,
    fluid: FluidParticles,
    boundary: BoundaryParticles,
    fluid_cells: CellSort,
    boundary_cells: CellSort,
    lists: Neighbours,
    interaction: Option<PairwiseForce>,
    solver: Box<dyn PressureSolver>,
    forces: Vec<Box<dyn NonPressureForce>>,
    colliders: Vec<Collider>,
    /// The solids that are smooth walls, with each fluid particle's contacts this step.
    walls: SmoothWalls,
    /// Whether the wall guard also holds the curved smooth walls.
    guard_walls: bool,
    /// Each solid's keyframed motion (None = static).
    motions: Vec<Option<Motion>>,
    /// Per solid: whether it moves in the current step.
    solid_moving: Vec<bool>,
    /// Which fluid particles stay, for removals (reserved at the capacity).
    keep_scratch: Vec<bool>,
    accel: Vec<Vec3>,
    permute_scratch: PermuteScratch,
    xsph_scratch: Vec<Vec3>,
    film_scratch: FilmScratch,
    detector: Detector,
    detect_each_step: bool,
    per_body: bool,
    gravity: Vec3,
    xsph: f32,
    domain: Option<(Vec3, Vec3)>,
    clock: ClockParams,
    /// Boundary ids start here (the fluid capacity).
    first_boundary_id: u32,
}

impl CpuBackend {
    /// The backend for `model`, taking over `particles`.
    pub fn new(model: &Model, particles: ParticleState) -> Self {
        let ParticleState { fluid, boundary, motions, colliders, walls } = particles;
        let res = &model.resolution;
        let kernels = res.kernels();
        let capacity = model.capacity;
        let g = &model.grid;
        let grid = UniformGrid::new(g.lo, g.hi, g.reach, g.cells_per_radius);
        let mut boundary = boundary;
        let mut boundary_cells = CellSort::default();
        let mut permute_scratch = PermuteScratch::default();
        permute_scratch.reserve(capacity);
        // Fresh samples and a checkpoint of this backend come sorted (the identity order);
        // another backend's checkpoint comes in id order.
        boundary_cells.sort(&grid, &boundary.position);
        boundary.permute(&boundary_cells.order, &mut permute_scratch);
        let settings = PcisphSettings {
            max_density_error: model.solver.max_density_error,
            min_iterations: model.solver.min_iterations,
            max_iterations: model.solver.max_iterations,
            delta_dt2: res.delta_dt2,
            gradient_scale: 1.0 / res.gradient_normalisation,
        };
        let solver: Box<dyn PressureSolver> = match kernels {
            KernelPair::Poly6Spiky { density, .. } => Box::new(Pcisph::new(settings, density, capacity)),
            KernelPair::Cubic(k) => Box::new(Pcisph::new(settings, k, capacity)),
        };
        let adhesion = model.interaction.as_ref().map(|p| &p.solid_shape);
        let walls = SmoothWalls::for_kernels(walls, kernels, adhesion, capacity);
        let mut forces: Vec<Box<dyn NonPressureForce>> = vec![Box::new(Viscosity)];
        let interaction = model.interaction.as_ref().and_then(|p| {
            if p.model.entry().curvature_term
                && let Some(curvature) = AkinciCurvature::new(&model.coefficients, &model.phases, p.radius(), capacity)
            {
                forces.push(Box::new(curvature));
            }
            let force = PairwiseForce::new(p, &model.coefficients, &model.phases)?;
            Some(if p.films { force.with_films() } else { force }.with_capacity(capacity))
        });
        Self {
            phases: model.phases.clone(),
            h: res.h,
            n0: res.n0,
            kernels,
            grid,
            fluid,
            boundary,
            fluid_cells: CellSort::default(),
            boundary_cells,
            lists: Neighbours::default(),
            interaction,
            solver,
            forces,
            colliders,
            guard_walls: model.wall_guard && walls.need_guard(),
            walls,
            solid_moving: vec![false; motions.len()],
            motions,
            keep_scratch: Vec::with_capacity(capacity),
            accel: Vec::with_capacity(capacity),
            permute_scratch,
            xsph_scratch: Vec::with_capacity(capacity),
            film_scratch: FilmScratch::default(),
            detector: model.surface.detector.clone(),
            detect_each_step: model.surface.detect_each_step,
            per_body: model.surface.per_body,
            gravity: model.gravity,
            xsph: model.xsph,
            domain: model.domain,
            clock: model.clock,
            first_boundary_id: capacity as u32,
        }
    }

    /// Surface detection on the fluid (per body when asked) and the films of the bubbles.
    /// Inside a step (`lists_current`) the cover-vector detector reads the interaction
    /// force's R-list when it reaches R2, instead of sorting the particles into a grid of its
    /// own.
    fn detect(&mut self, lists_current: bool, bubbles: &mut [Bubble]) {
        let from_list = lists_current && self.detector_reads_interaction_list();
        let fluid = &mut self.fluid;
        let bodies = self.per_body.then_some(fluid.body.as_slice());
        match &mut self.detector {
            Detector::CoverVector(d) if from_list => {
                d.classify_with_list(&fluid.position, &self.lists.fluid_interaction, bodies, &mut fluid.surface)
            }
            d => d.classify(&fluid.position, bodies, &mut fluid.surface),
        }
        update_films(bubbles, &mut self.fluid, &mut self.film_scratch);
    }

    /// Whether the detector, inside a step, reads the fluid R-list (the cover vector, when R
    /// reaches its R2): that list must then hold every pair from both sides.
    fn detector_reads_interaction_list(&self) -> bool {
        let list_radius = self.interaction.as_ref().map_or(0.0, |f| f.radius());
        matches!(&self.detector, Detector::CoverVector(d) if list_radius >= d.params().r2)
    }

    /// Keeps the fluid particles `keep` says (in array order), through the reserved scratch;
    /// returns how many were removed.
    fn retain_fluid(&mut self, keep: impl Fn(&FluidParticles, usize) -> bool) -> usize {
        let before = self.fluid.len();
        let mut flags = std::mem::take(&mut self.keep_scratch);
        flags.clear();
        flags.extend((0..before).map(|i| keep(&self.fluid, i)));
        self.fluid.retain(&flags);
        self.keep_scratch = flags;
        before - self.fluid.len()
    }

    fn build_neighbours<G: Kernel>(&mut self, gradient: &G) {
        let pos = &self.fluid.position;
        let boundary = &self.boundary.position;
        let (grid, h) = (&self.grid, self.h);
        // The force needs each fluid pair once; the detector may need all of them.
        let each_pair_once = !(self.detect_each_step && self.detector_reads_interaction_list());
        let lists = &mut self.lists;
        match &self.interaction {
            // One grid scan at R gives the R-lists and the h-lists.
            Some(force) => {
                let radii = (force.radius(), h);
                lists.fluid_interaction.build_with_narrower(
                    &mut lists.fluid,
                    pos,
                    pos,
                    &self.fluid_cells,
                    grid,
                    radii,
                    gradient,
                    (true, each_pair_once),
                );
                lists.boundary_interaction.build_with_narrower(
                    &mut lists.boundary,
                    pos,
                    boundary,
                    &self.boundary_cells,
                    grid,
                    radii,
                    gradient,
                    (false, false),
                );
            }
            None => {
                lists.fluid.build(pos, pos, &self.fluid_cells, grid, h, gradient, true);
                lists.boundary.build(pos, boundary, &self.boundary_cells, grid, h, gradient, false);
            }
        }
    }

    /// Non-pressure forces at x(t), then the pressure loop with the interaction force.
    fn solve_forces(&mut self, dt: f32, times: &mut StageTimes) -> SolveStats {
        let t = Instant::now();
        // The solver writes density and pressure while reading the rest of the state.
        let mut density = std::mem::take(&mut self.fluid.density);
        let mut pressure = std::mem::take(&mut self.fluid.pressure);
        self.accel.clear();
        self.accel.resize(self.fluid.len(), self.gravity);
        let ctx = FluidContext {
            fluid: &self.fluid,
            boundary: &self.boundary,
            fluid_neighbours: &self.lists.fluid,
            boundary_neighbours: &self.lists.boundary,
            fluid_interaction_neighbours: &self.lists.fluid_interaction,
            boundary_interaction_neighbours: &self.lists.boundary_interaction,
            walls: &self.walls,
            phases: &self.phases,
            h: self.h,
            rest_number_density: self.n0,
            gravity: self.gravity,
        };
        for force in &mut self.forces {
            force.add_acceleration(&ctx, &mut self.accel);
        }
        times.non_pressure_ms = ms_since(t);

        let t = Instant::now();
        let interaction = self.interaction.as_mut().map(|f| f as &mut dyn PredictedForce);
        let out = PressureOutput { density: &mut density, pressure: &mut pressure };
        let solve = self.solver.solve(&ctx, &self.accel, interaction, dt, out);
        self.fluid.density = density;
        self.fluid.pressure = pressure;
        times.pressure_ms = ms_since(t);
        solve
    }

    /// Symplectic Euler, then XSPH.
    fn integrate(&mut self, dt: f32) {
        let pressure_accel = self.solver.pressure_acceleration();
        let interaction_accel = self.solver.predicted_acceleration();
        let accel = &self.accel;
        self.fluid.velocity.par_iter_mut().zip(self.fluid.position.par_iter_mut()).enumerate().for_each(
            |(i, (v, x))| {
                *v += dt * (accel[i] + pressure_accel[i] + interaction_accel[i]);
                *x += dt * *v;
            },
        );
        if self.xsph > 0.0 {
            let (pos, vel) = (&self.fluid.position, &mut self.fluid.velocity);
            let (eps, n0, list, scratch) = (self.xsph, self.n0, &self.lists.fluid, &mut self.xsph_scratch);
            match self.kernels {
                KernelPair::Poly6Spiky { density, .. } => xsph::apply(eps, &density, n0, pos, vel, list, scratch),
                KernelPair::Cubic(k) => xsph::apply(eps, &k, n0, pos, vel, list, scratch),
            }
        }
    }

    /// The wall guard, after XSPH (so no smoothing gives a corrected particle velocity into a
    /// wall again) and after the stability check (so it cannot hide a blow-up); returns the
    /// particles it moved.
    fn wall_guard(&mut self) -> u32 {
        let (colliders, walls) = (&self.colliders, self.guard_walls.then_some(&self.walls));
        if colliders.is_empty() && walls.is_none() {
            return 0;
        }
        self.fluid
            .position
            .par_iter_mut()
            .zip(self.fluid.velocity.par_iter_mut())
            .map(|(x, v)| {
                let crossed = colliders.iter().fold(false, |crossed, c| c.resolve(x, v) | crossed);
                (walls.is_some_and(|w| w.resolve(x, v)) | crossed) as u32
            })
            .sum()
    }

    /// Largest speed after the step, or the error for the first (lowest-id) particle with a
    /// non-finite value or a speed above the bound.
    fn check_stability(&self, dt: f32, clock: Clock) -> Result<f32, SimulationError> {
        let fluid = &self.fluid;
        let bad_value = |i: usize| !fluid.position[i].is_finite() || !fluid.velocity[i].is_finite();
        let max_speed2 = fluid
            .velocity
            .par_iter()
            .enumerate()
            .map(|(i, v)| if bad_value(i) { f32::INFINITY } else { v.length_squared() })
            .reduce(|| 0.0, f32::max);
        let bound = self.clock.max_speed_bound(dt, self.h);
        if max_speed2 <= bound * bound {
            return Ok(max_speed2.sqrt());
        }
        let speed: Vec<f32> = fluid.velocity.iter().map(|v| v.length()).collect();
        Err(unstable_error(&fluid.position, &speed, &fluid.id, bound, dt, clock, (&self.phases, self.h, &self.clock))
            .expect("a particle exceeded the bound"))
    }
}

/// For each index of `ids` its rank in ascending id order.
fn id_ranks(ids: &[u32]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..ids.len()).collect();
    order.sort_unstable_by_key(|&k| ids[k]);
    let mut rank = vec![0; ids.len()];
    for (r, &k) in order.iter().enumerate() {
        rank[k] = r;
    }
    rank
}

/// `out` = `data` put in id order by `ranks` (from [`id_ranks`]).
fn by_rank<T: Copy + Default>(data: &[T], ranks: &[usize], out: &mut Vec<T>) {
    out.clear();
    out.resize(data.len(), T::default());
    for (k, &r) in ranks.iter().enumerate() {
        out[r] = data[k];
    }
}

impl Backend for CpuBackend {
    fn name(&self) -> &'static str {
        "cpu"
    }

    fn step(&mut self, dt: f32, clock: Clock, bubbles: &mut [Bubble]) -> Result<StepStats, SimulationError> {
        let mut times = StageTimes::default();
        let t = Instant::now();
        self.fluid_cells.sort(&self.grid, &self.fluid.position);
        self.fluid.permute(&self.fluid_cells.order, &mut self.permute_scratch);
        match self.kernels {
            KernelPair::Poly6Spiky { gradient, .. } => self.build_neighbours(&gradient),
            KernelPair::Cubic(k) => self.build_neighbours(&k),
        }
        self.walls.update(&self.fluid.position);
        times.neighbours_ms = ms_since(t);
        if self.detect_each_step {
            let t = Instant::now();
            self.detect(true, bubbles);
            times.surface_ms = ms_since(t);
        }
        let solve = self.solve_forces(dt, &mut times);
        let t = Instant::now();
        self.integrate(dt);
        let max_speed = self.check_stability(dt, clock)?;
        let wall_corrections = self.wall_guard();
        let left_domain = match self.domain {
            Some((lo, hi)) => self.remove_fluid(Removal::Outside(lo, hi)) as u32,
            None => 0,
        };
        times.integrate_ms = ms_since(t);
        Ok(StepStats {
            step: clock.step,
            dt,
            iterations: solve.iterations,
            max_density_error: solve.max_density_error,
            mean_density_error: solve.mean_density_error,
            max_speed,
            wall_corrections,
            left_domain,
            wall_force: solve.wall_force,
            times,
        })
    }

    fn append_fluid(&mut self, particles: &[NewParticle]) {
        for p in particles {
            let rest_density = self.phases.get(p.phase as usize).rest_density;
            self.fluid.push(p.position, p.velocity, p.id, p.phase, rest_density, p.body);
            *self.fluid.film_phase.last_mut().expect("just pushed") = p.film_phase;
        }
    }

    fn remove_fluid(&mut self, which: Removal) -> usize {
        match which {
            Removal::Body(body) => self.retain_fluid(|f, i| f.body[i] != body),
            Removal::Outside(lo, hi) => {
                let inside = |x: &Vec3| x.cmpge(lo).all() && x.cmple(hi).all();
                if self.fluid.position.par_iter().all(inside) {
                    return 0;
                }
                self.retain_fluid(|f, i| inside(&f.position[i]))
            }
        }
    }

    fn move_solids(&mut self, t0: f64, t1: f64) {
        self.walls.move_walls(t0, t1);
        if self.motions.iter().all(Option::is_none) {
            return;
        }
        let dt = (t1 - t0) as f32;
        for (moving, motion) in self.solid_moving.iter_mut().zip(&self.motions) {
            *moving = motion.as_ref().is_some_and(|m| !m.still_between(t0, t1));
        }
        let moving = &self.solid_moving;
        let b = &mut self.boundary;
        let motions = &self.motions;
        let moved: usize = b
            .position
            .par_iter_mut()
            .zip(b.velocity.par_iter_mut())
            .zip(b.rest_position.par_iter().zip(b.solid.par_iter()))
            .map(|((x, v), (rest, &solid))| {
                let Some(motion) = &motions[solid as usize] else { return 0 };
                let at_start = motion.place(*rest, t0);
                let moves = at_start != *x || moving[solid as usize];
                *x = at_start;
                *v = if moving[solid as usize] { (motion.place(*rest, t1) - at_start) / dt } else { Vec3::ZERO };
                moves as usize
            })
            .sum();
        if moved > 0 {
            self.boundary_cells.sort(&self.grid, &self.boundary.position);
            self.boundary.permute(&self.boundary_cells.order, &mut self.permute_scratch);
        }
    }

    fn detect_surface(&mut self, bubbles: &mut [Bubble]) {
        self.detect(false, bubbles);
    }

    fn fluid_len(&self) -> usize {
        self.fluid.len()
    }

    fn boundary_len(&self) -> usize {
        self.boundary.len()
    }

    fn read_fluid(&self, out: &mut FluidParticles) {
        let (f, ranks) = (&self.fluid, id_ranks(&self.fluid.id));
        by_rank(&f.position, &ranks, &mut out.position);
        by_rank(&f.velocity, &ranks, &mut out.velocity);
        by_rank(&f.id, &ranks, &mut out.id);
        by_rank(&f.phase, &ranks, &mut out.phase);
        by_rank(&f.density, &ranks, &mut out.density);
        by_rank(&f.pressure, &ranks, &mut out.pressure);
        by_rank(&f.body, &ranks, &mut out.body);
        by_rank(&f.surface, &ranks, &mut out.surface);
        by_rank(&f.film, &ranks, &mut out.film);
        by_rank(&f.film_phase, &ranks, &mut out.film_phase);
    }

    fn read_boundary(&self, out: &mut BoundaryParticles) {
        let b = &self.boundary;
        // Boundary ids are contiguous from the capacity.
        let ranks: Vec<usize> = b.id.iter().map(|&id| (id - self.first_boundary_id) as usize).collect();
        by_rank(&b.position, &ranks, &mut out.position);
        by_rank(&b.volume, &ranks, &mut out.volume);
        by_rank(&b.id, &ranks, &mut out.id);
        by_rank(&b.phase, &ranks, &mut out.phase);
        by_rank(&b.velocity, &ranks, &mut out.velocity);
        by_rank(&b.solid, &ranks, &mut out.solid);
        if b.rest_position.is_empty() {
            out.rest_position.clear();
        } else {
            by_rank(&b.rest_position, &ranks, &mut out.rest_position);
        }
    }

    /// Array order: the next step's cell sort keeps the order of particles within a cell, so
    /// the sums over neighbours, and with them every bit of the result, depend on it.
    fn read_state(&self, fluid: &mut FluidParticles, boundary: &mut BoundaryParticles) {
        fluid.clone_from(&self.fluid);
        boundary.clone_from(&self.boundary);
    }

    fn read_accelerations(&self, out: &mut Accelerations) {
        let ranks = id_ranks(&self.fluid.id);
        let (pressure, interaction) = (self.solver.pressure_acceleration(), self.solver.predicted_acceleration());
        // Before the first step the solver has no figures yet.
        let n = self.fluid.len();
        for (data, target) in [(pressure, &mut out.pressure), (interaction, &mut out.interaction)] {
            if data.len() == n {
                by_rank(data, &ranks, target);
            } else {
                target.clear();
                target.resize(n, Vec3::ZERO);
            }
        }
    }

    fn write_fluid(&mut self, field: VectorField, values: &[Vec3]) {
        let ranks = id_ranks(&self.fluid.id);
        let target = match field {
            VectorField::Position => &mut self.fluid.position,
            VectorField::Velocity => &mut self.fluid.velocity,
        };
        for (k, &r) in ranks.iter().enumerate() {
            target[k] = values[r];
        }
    }

    fn memory_bytes(&self) -> usize {
        let fluid = self.fluid.position.capacity() * (12 + 12 + 4 + 2 + 4 + 4);
        let boundary =
            self.boundary.position.capacity() * (12 + 4 + 4 + 2 + 12 + 2) + self.boundary.rest_position.capacity() * 12;
        let lists = &self.lists;
        fluid
            + boundary
            + lists.fluid.memory_bytes()
            + lists.boundary.memory_bytes()
            + lists.fluid_interaction.memory_bytes()
            + lists.boundary_interaction.memory_bytes()
            + (self.fluid_cells.cell_start.capacity() + self.boundary_cells.cell_start.capacity()) * 4
            + self.accel.capacity() * 12
            + self.walls.memory_bytes()
    }
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
