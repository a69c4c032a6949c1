//! The figures a run reports: per step ([`StepStats`], with [`StageTimes`], what a backend's
//! step returns), per frame ([`FrameStats`]) and per body ([`BodyStats`]); `stats.jsonl` is
//! one [`FrameStats`] a line.

pub use crate::backend::stats::{StageTimes, StepStats};
use serde::Serialize;

/// Figures of one frame (the steps between two outputs).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FrameStats {
    /// Frame index (1 = the first frame after the initial state).
    pub frame: u64,
    /// Simulated time at the end of the frame (s).
    pub time: f64,
    /// Steps in this frame.
    pub steps: u32,
    /// Fluid plus boundary particles.
    pub particles: usize,
    /// Mean PCISPH iterations per step.
    pub avg_iterations: f64,
    /// Largest max density error of the frame's steps.
    pub max_density_error: f32,
    /// Mean of the steps' mean density errors.
    pub mean_density_error: f32,
    /// Wall-clock ms per step.
    pub ms_per_step: f64,
    /// Wall-guard interventions in this frame (particle-steps).
    pub wall_corrections: u64,
    /// Fluid particles removed in the frame because they left `simulation.domain`.
    pub left_domain: u64,
    /// Per body (each `[[fluid]]`, then each `[[bubble]]`): particles and surface particles
    /// at the end of the frame.
    pub bodies: Vec<BodyStats>,
}

/// Figures of one body (a `[[fluid]]` or `[[bubble]]` entry) at the end of a frame.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct BodyStats {
    /// `fluid[k]` (with its phase) or the bubble's name.
    pub name: String,
    /// Particles left in the body.
    pub particles: usize,
    /// Of which the surface detector flagged.
    pub surface: usize,
    /// For a bubble: the film fraction a of its surface particles.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub film_fraction: Option<f32>,
    /// For a bubble: the film volume its particles hold, a·N_surface·V (m³).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub film_volume: Option<f64>,
    /// For a bubble: popped.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub popped: bool,
}
