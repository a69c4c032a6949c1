//! # sph-validate
//!
//! The physics checks of docs/validation.md as a library, written against
//! [`sph_core::Simulation`] and the [`sph_core::Backend`] seam, so that every check runs on
//! any backend ([`Options::backend`]) and a new backend is validated by the same code that
//! validated the CPU one.
//!
//! - [`analysis`]: measurements on particle sets (roundness, clustering, break-up, sphere and
//!   cap fits, contact angles, oscillation and line fits), pure functions of positions;
//! - the interaction-force drivers, each of which runs its scenes, prints the Markdown table of
//!   docs/validation.md and returns the figures the tests assert: [`cube`] (cube → sphere,
//!   Fig. 2), [`laplace`] (Young–Laplace), [`oscillation`] (the l = 2 mode), [`contact`]
//!   (contact angles and the wetting sweep);
//! - the solver drivers: [`hydrostatic`] (the settled tank's pressure slope and support) and
//!   [`dam_break`] (the surge front against time);
//! - the scene checks: [`drip`] (the dripping tap's drop mass against Tate's law), [`egg`]
//!   (where the cracked egg's white and yolk come to rest), [`sauce`] (whether cherry sauce
//!   coats its ball and drips), [`blowing`] (bubbles blown from a nozzle, counted), [`crown`] (the water crown's wall against Yarin & Weiss), [`foam`]
//!   (a bubble cluster's films and junctions against Plateau's laws), [`wetting`] (each wetting
//!   strip's angle in the scene against the asked);
//! - [`surface_shapes`]: lattice shapes with a ground truth for the surface detectors (§4.3)
//!   and their comparison table;
//! - [`plot`]: the contact-angle figure, docs/contact_angle.png.
//!
//! examples/validate.rs prints the full tables; tests/surface_tension.rs and
//! tests/surface_detection.rs check the reduced ones. Besides [`Options`], a driver reads its
//! knobs from the command line of the process ([`args`]), where the example documents them.

pub mod analysis;
pub mod args;
pub mod blowing;
pub mod contact;
pub mod crown;
pub mod cube;
pub mod dam_break;
pub mod drip;
pub mod egg;
pub mod foam;
pub mod hydrostatic;
pub mod laplace;
pub mod oscillation;
pub mod plot;
pub mod sauce;
mod setup;
pub mod surface_shapes;
pub mod wetting;

pub use setup::{Options, load_scene, shipped_scene, start};
