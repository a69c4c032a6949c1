//! The host loop's divergence watch: the signs of a blow-up that a step's speed check does not
//! see, on every backend alike (they read only [`StepStats`]). A run whose pressure solve ends
//! far above its tolerance for several steps in a row, or whose wall guard has to put back a
//! large share of the particles step after step, is failing — its frames would be garbage — so it
//! stops with [`SimulationError::Diverged`] naming the step, the figure, the densest particle
//! and the likely causes, while the frames written so far stay valid.

use crate::backend::stability::likely_causes;
use crate::backend::{Clock, StepStats};
use crate::error::SimulationError;
use crate::model::Model;
use crate::particles::FluidParticles;

/// A pressure solve ending above this many times its tolerance is unconverged.
pub const UNCONVERGED_FACTOR: f32 = 10.0;
/// Unconverged steps in a row that stop a run.
pub const UNCONVERGED_STEPS: u32 = 5;
/// The share of the fluid the wall guard may correct in one step: a jet hitting the floor of
/// a small box has it correct 6 % in a step (tests/emitters.rs), a healthy run never a quarter
/// step after step.
pub const GUARD_FRACTION: f64 = 0.25;
/// Steps in a row above [`GUARD_FRACTION`] that stop a run.
pub const GUARD_STEPS: u32 = 3;
/// Corrections in one step always allowed (a few splash particles in a small scene).
pub const GUARD_MIN: u32 = 20;

/// What the watch saw in the steps so far.
#[derive(Clone, Copy, Debug, Default)]
pub struct DivergenceWatch {
    pub(crate) unconverged_run: u32,
    pub(crate) guarded_run: u32,
}

/// Which sign tripped the watch, with its figure.
#[derive(Clone, Debug, PartialEq)]
pub enum Divergence {
    /// The pressure solve ended at this density error for the given steps in a row, the last
    /// after `iterations` iterations.
    Unconverged { error: f32, tolerance: f32, steps: u32, iterations: u32 },
    /// The wall guard corrected this many of the fluid's particles in the last of `steps`
    /// steps in a row above the share allowed.
    WallGuard { corrected: u32, fluid: usize, steps: u32 },
}

impl DivergenceWatch {
    /// Looks at one step's figures; a divergence when either sign is there.
    pub fn check(&mut self, stats: &StepStats, fluid: usize, tolerance: f32) -> Option<Divergence> {
        if stats.max_density_error > UNCONVERGED_FACTOR * tolerance {
            self.unconverged_run += 1;
        } else {
            self.unconverged_run = 0;
        }
        if self.unconverged_run >= UNCONVERGED_STEPS {
            return Some(Divergence::Unconverged {
                error: stats.max_density_error,
                tolerance,
                steps: self.unconverged_run,
                iterations: stats.iterations,
            });
        }
        let allowed = (GUARD_FRACTION * fluid as f64).max(GUARD_MIN as f64);
        if stats.wall_corrections as f64 > allowed {
            self.guarded_run += 1;
        } else {
            self.guarded_run = 0;
        }
        (self.guarded_run >= GUARD_STEPS).then_some(Divergence::WallGuard {
            corrected: stats.wall_corrections,
            fluid,
            steps: self.guarded_run,
        })
    }
}

impl Divergence {
    /// The error for this divergence at `clock` in a step of `dt`, naming the densest particle
    /// of `fluid` (id order) and the causes `model` makes likely.
    pub fn error(&self, clock: Clock, dt: f32, fluid: &FluidParticles, model: &Model) -> SimulationError {
        let what = match self {
            Self::Unconverged { error, tolerance, steps, iterations } => format!(
                "a pressure solve that ended at a density error of {:.3} % (tolerance {:.3} %, {iterations} iterations, \
                 simulation.solver.max_iterations = {}) for {steps} steps in a row",
                error * 100.0,
                tolerance * 100.0,
                model.solver.max_iterations
            ),
            Self::WallGuard { corrected, fluid, steps } => format!(
                "a wall guard that had to put more than {:.0} % of the fluid back out of the solids for {steps} steps in a \
                 row ({corrected} of {fluid} particles in the last)",
                GUARD_FRACTION * 100.0
            ),
        };
        let densest = (0..fluid.len()).max_by(|&a, &b| {
            let ratio = |i: usize| fluid.density[i] / model.phases.get(fluid.phase[i] as usize).rest_density;
            ratio(a).total_cmp(&ratio(b))
        });
        let worst = densest.map_or(String::new(), |i| {
            let rho0 = model.phases.get(fluid.phase[i] as usize).rest_density;
            format!(
                "; the densest particle is id {} at {:.0} % of its rest density",
                fluid.id[i],
                100.0 * fluid.density[i] / rho0
            )
        });
        SimulationError::Diverged {
            step: clock.step,
            time: clock.time,
            what: what + &worst,
            cause: likely_causes(&model.phases, model.resolution.h, &model.clock, dt),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(error: f32, corrections: u32) -> StepStats {
        StepStats { max_density_error: error, wall_corrections: corrections, iterations: 50, ..StepStats::default() }
    }

    #[test]
    fn five_unconverged_steps_in_a_row_trip_it_and_a_converged_one_resets_it() {
        let mut watch = DivergenceWatch::default();
        for _ in 0..4 {
            assert_eq!(watch.check(&step(0.2, 0), 1000, 0.01), None);
        }
        assert_eq!(watch.check(&step(0.01, 0), 1000, 0.01), None, "a converged step resets the count");
        for _ in 0..4 {
            assert_eq!(watch.check(&step(0.2, 0), 1000, 0.01), None);
        }
        let tripped = watch.check(&step(0.2, 0), 1000, 0.01);
        assert_eq!(tripped, Some(Divergence::Unconverged { error: 0.2, tolerance: 0.01, steps: 5, iterations: 50 }));
        // Below 10× the tolerance is a slow solve, not a divergence.
        let mut watch = DivergenceWatch::default();
        assert!((0..100).all(|_| watch.check(&step(0.09, 0), 1000, 0.01).is_none()));
    }

    #[test]
    fn a_guard_holding_a_quarter_of_the_fluid_three_steps_in_a_row_trips_it() {
        let mut watch = DivergenceWatch::default();
        // A splash: many corrections in one or two steps, then few.
        assert_eq!(watch.check(&step(0.0, 400), 1000, 0.01), None);
        assert_eq!(watch.check(&step(0.0, 400), 1000, 0.01), None);
        assert_eq!(watch.check(&step(0.0, 250), 1000, 0.01), None);
        assert_eq!(watch.check(&step(0.0, 400), 1000, 0.01), None);
        assert_eq!(watch.check(&step(0.0, 400), 1000, 0.01), None);
        let tripped = watch.check(&step(0.0, 1000), 1000, 0.01);
        assert_eq!(tripped, Some(Divergence::WallGuard { corrected: 1000, fluid: 1000, steps: 3 }));
        // In a small scene a few corrections are always allowed.
        let mut watch = DivergenceWatch::default();
        assert!((0..10).all(|_| watch.check(&step(0.0, GUARD_MIN), 10, 0.01).is_none()));
    }
}
