//! Why a command failed, and the exit code that says so: 0 success, 1 any other failure (a
//! device lost, a bug), 2 bad input (a scene, a flag, a backend that cannot run it), 3 a
//! simulation that diverged (its frames so far stay valid), 4 an output that could not be
//! written, 130 a run stopped by SIGINT/SIGTERM that wrote a checkpoint to resume from. Scripts and
//! schedulers tell a bad scene from a blow-up from a full disk from a stop by the code.

use sph_core::{SceneError, SimulationError, StartError};
use std::fmt;

/// A failed command's message and exit code.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    /// The process exit code.
    pub code: u8,
    /// What went wrong, for stderr.
    pub message: String,
}

impl Failure {
    /// Any other failure (1).
    pub const OTHER: u8 = 1;
    /// Bad input: scene, flags, backend (2).
    pub const BAD_INPUT: u8 = 2;
    /// The simulation diverged (3).
    pub const DIVERGED: u8 = 3;
    /// Output could not be written (4).
    pub const IO: u8 = 4;
    /// Stopped by SIGINT or SIGTERM after writing a checkpoint to resume from (130, the shell's
    /// code for Ctrl-C).
    pub const INTERRUPTED: u8 = 130;

    pub fn input(message: impl Into<String>) -> Self {
        Self { code: Self::BAD_INPUT, message: message.into() }
    }

    pub fn io(message: impl Into<String>) -> Self {
        Self { code: Self::IO, message: message.into() }
    }

    pub fn other(message: impl Into<String>) -> Self {
        Self { code: Self::OTHER, message: message.into() }
    }

    /// The same failure with `note` on a line of its own after the message.
    pub fn with_note(self, note: impl fmt::Display) -> Self {
        Self { message: format!("{}\n{note}", self.message), ..self }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<SceneError> for Failure {
    fn from(e: SceneError) -> Self {
        Self::input(e.to_string())
    }
}

impl From<StartError> for Failure {
    fn from(e: StartError) -> Self {
        Self::input(e.to_string())
    }
}

impl From<SimulationError> for Failure {
    fn from(e: SimulationError) -> Self {
        let code = match e {
            SimulationError::Unstable { .. } | SimulationError::Diverged { .. } => Self::DIVERGED,
            SimulationError::Io { .. } => Self::IO,
            SimulationError::InvalidState { .. } => Self::BAD_INPUT,
            SimulationError::Device { .. } => Self::OTHER,
        };
        Self { code, message: e.to_string() }
    }
}
