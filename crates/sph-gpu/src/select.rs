//! [`BackendSelector`]: every [`BackendChoice`] built — the CPU from sph-core, the GPU from
//! this crate, `auto` the GPU when an adapter exists, else the CPU with a notice saying why.

use crate::backend::GpuBackend;
use crate::context::GpuContext;
use sph_core::backend::{Backend, BackendChoice, BackendError};
use sph_core::model::{Model, ParticleState};

/// Builds the backend a choice names; after [`BackendSelector::build`], [`BackendSelector::notice`]
/// says what `auto` fell back to and why.
#[derive(Debug)]
pub struct BackendSelector {
    choice: BackendChoice,
    notice: Option<String>,
    adapter: Option<String>,
}

impl BackendSelector {
    pub fn new(choice: BackendChoice) -> Self {
        Self { choice, notice: None, adapter: None }
    }

    /// The backend for `model`, taking over `particles`.
    pub fn build(&mut self, model: &Model, particles: ParticleState) -> Result<Box<dyn Backend>, BackendError> {
        match self.choice {
            BackendChoice::Cpu => BackendChoice::Cpu.build(model, particles),
            BackendChoice::Gpu => {
                let ctx = GpuContext::new().map_err(unavailable)?;
                self.adapter = Some(ctx.adapter.to_string());
                Ok(Box::new(GpuBackend::new(ctx, model, particles)?))
            }
            BackendChoice::Auto => match GpuContext::new() {
                Ok(ctx) => {
                    self.adapter = Some(ctx.adapter.to_string());
                    // A scene the GPU backend lacks a feature for runs on the CPU.
                    if let Err(e) = crate::support::check(model, &particles, &ctx) {
                        self.notice = Some(format!("auto: running on the CPU: {e}"));
                        return BackendChoice::Cpu.build(model, particles);
                    }
                    Ok(Box::new(GpuBackend::new(ctx, model, particles)?))
                }
                Err(e) => {
                    self.notice = Some(format!("auto: running on the CPU: {e}"));
                    BackendChoice::Cpu.build(model, particles)
                }
            },
        }
    }

    /// What `auto` chose instead of the GPU, and why (one line).
    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }

    /// The adapter a GPU choice opened (name, kind, driver).
    pub fn adapter(&self) -> Option<&str> {
        self.adapter.as_deref()
    }
}

fn unavailable(e: crate::context::GpuError) -> BackendError {
    BackendError::Unavailable { backend: "gpu", message: e.to_string() }
}
