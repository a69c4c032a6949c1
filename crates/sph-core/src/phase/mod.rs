//! The phase table: every material of a scene with its derived per-particle constants, and
//! the phase-pair [`coefficients`] of the interaction force (contact angles are converted by
//! [`crate::calibration::wetting`]; bubbles' two-phase particles mix the table by Eq. 11,
//! [`crate::bubbles::film`]).

pub mod coefficients;

use serde::{Deserialize, Serialize};

/// What a phase is.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PhaseKind {
    /// Moves and is solved for.
    Fluid,
    /// Sampled into static boundary particles.
    Solid,
}

/// One material.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    /// Name from the scene.
    pub name: String,
    /// Fluid or solid.
    pub kind: PhaseKind,
    /// ρ0 in kg/m³.
    pub rest_density: f32,
    /// Kinematic viscosity ν (m²/s); for solids, the wall friction.
    pub viscosity: f32,
    /// Preview colour.
    pub color: [f32; 3],
    /// Particle mass m = ρ0 / n0 with n0 the prototype lattice number density, so a lattice at
    /// rest reads ρ0 exactly (docs/design.md#the-phase-table). For solids, the pseudo-mass of a
    /// boundary particle of the fluid's rest volume (boundary particles use ρ0_fluid·ψ_b in the
    /// solver).
    pub mass: f32,
}

/// All phases of a scene, indexed as in the scene's `[[phase]]` list.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseTable {
    phases: Vec<Phase>,
}

impl PhaseTable {
    /// The table of `phases`, in scene order.
    pub fn new(phases: Vec<Phase>) -> Self {
        Self { phases }
    }

    /// Phase by index.
    pub fn get(&self, index: usize) -> &Phase {
        &self.phases[index]
    }

    /// Index of a phase by name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.phases.iter().position(|p| p.name == name)
    }

    /// All phases in scene order.
    pub fn iter(&self) -> impl Iterator<Item = &Phase> {
        self.phases.iter()
    }

    /// Number of phases.
    pub fn len(&self) -> usize {
        self.phases.len()
    }

    /// True when the scene defines no phase.
    pub fn is_empty(&self) -> bool {
        self.phases.is_empty()
    }
}
