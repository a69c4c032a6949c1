//! Code shared by integration tests and examples.

pub mod plot;
pub mod validation;
