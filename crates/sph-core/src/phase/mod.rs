//! The phase table: every material of a scene with its derived per-particle constants; the
//! phase-pair [`coefficients`] of the interaction force and the [`wetting`] algebra that relates
//! them to contact angles, with the [`contact_calibration`] measured for it; the two-phase
//! [`film`] particles of bubbles mix the table by Eq. 11.

pub mod coefficients;
pub mod contact_calibration;
pub mod film;
pub mod wetting;

use crate::scene::{PhaseKind, Scene};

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
    /// Builds the table; `rest_number_density` is n0 = Σ_j W_ij of the prototype lattice.
    pub fn new(scene: &Scene, rest_number_density: f32) -> Self {
        let phases = scene
            .phases
            .iter()
            .map(|p| Phase {
                name: p.name.clone(),
                kind: p.kind,
                rest_density: p.rest_density,
                viscosity: p.viscosity,
                color: p.color,
                mass: p.rest_density / rest_number_density,
            })
            .collect();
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
