//! Error types: what went wrong, where, and what would be valid.

use std::fmt;

/// One problem found in a scene: the key it concerns, the line (when the source has lines)
/// and a message that says what would be valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Key path such as `simulation.particle_spacing` or `phase[1].name` (empty for the root).
    pub key: String,
    /// 1-based line in the source text, when known.
    pub line: Option<usize>,
    /// What is wrong and what would be valid.
    pub message: String,
}

/// A scene that cannot be read or is not valid. Lists every problem found.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// File path, `--set ...`, or `<dict>` for in-memory scenes.
    pub origin: String,
    /// At least one problem.
    pub problems: Vec<Problem>,
}

impl SceneError {
    /// An error with one problem.
    pub fn single(
        origin: impl Into<String>,
        key: impl Into<String>,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> Self {
        Self { origin: origin.into(), problems: vec![Problem { key: key.into(), line, message: message.into() }] }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{}", self.origin)?;
            if let Some(line) = p.line {
                write!(f, ", line {line}")?;
            }
            write!(f, ": ")?;
            if !p.key.is_empty() {
                write!(f, "`{}`: ", p.key)?;
            }
            write!(f, "{}", p.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

/// A run that cannot go on: a non-finite value or a speed beyond the scene's bound.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// A particle field became NaN/∞ or exceeded the scene's speed bound.
    #[error("step {step} (t = {time:.5} s): particle id {particle_id} has {what} in `{field}`; likely cause: {cause}")]
    Unstable {
        /// Index of the step that produced the value (0-based).
        step: u64,
        /// Simulated time at the start of that step.
        time: f64,
        /// Stable id of the first offending particle.
        particle_id: u32,
        /// `position` or `velocity`.
        field: &'static str,
        /// e.g. "a non-finite value (NaN)" or "speed 812.3 m/s above the bound 200 m/s".
        what: String,
        /// A likely cause and what to change.
        cause: String,
    },
    /// The run is failing in a way the speed check does not see: a pressure solve far from
    /// converging step after step, or a wall guard holding most of the fluid in place.
    #[error("step {step} (t = {time:.5} s): the simulation diverged: {what}; likely cause: {cause}")]
    Diverged {
        /// Index of the step that tripped the watch (0-based).
        step: u64,
        /// Simulated time at the start of that step.
        time: f64,
        /// The figure, and the worst particle.
        what: String,
        /// The likely causes and what to change.
        cause: String,
    },
    /// State handed in from outside (Python, a tool) does not fit the simulation.
    #[error("invalid {field}: {message}")]
    InvalidState {
        /// `positions` or `velocities`.
        field: &'static str,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// The device a backend runs on failed (a GPU lost or out of memory).
    #[error("step {step}: the {backend} backend's device failed: {message}")]
    Device {
        /// Index of the step.
        step: u64,
        /// Which backend.
        backend: &'static str,
        /// The driver's reason.
        message: String,
    },
    /// An output file could not be written.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        message: String,
    },
}
