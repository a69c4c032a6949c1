//! [`BackendSelector`]: every [`BackendChoice`] built — the CPU from sph-core, the GPU from
//! this crate, `auto` the GPU when an adapter exists, else the CPU with a notice saying why.

use crate::backend::GpuBackend;
use crate::context::{AdapterSummary, GpuContext};
use sph_core::backend::{Backend, BackendChoice, BackendError};
use sph_core::model::{Model, ParticleState};
use sph_core::{Scene, Simulation, StartError};

/// `scene` built on the backend `choice` names, with the selector that says what `auto` chose
/// and which device a GPU run has.
pub fn start(scene: Scene, choice: BackendChoice) -> Result<(Simulation, BackendSelector), StartError> {
    let mut selector = BackendSelector::new(choice);
    let sim = Simulation::with_backend_from(scene, &mut |model, particles| selector.build(model, particles))?;
    Ok((sim, selector))
}

/// The run `checkpoint` holds, continued on the backend `choice` names (on the backend that
/// wrote it, bit for bit where that backend is deterministic: the CPU).
pub fn resume(
    checkpoint: sph_core::checkpoint::Checkpoint,
    choice: BackendChoice,
) -> Result<(Simulation, BackendSelector), StartError> {
    let mut selector = BackendSelector::new(choice);
    let sim = Simulation::resume_from(checkpoint, &mut |model, particles| selector.build(model, particles))?;
    Ok((sim, selector))
}

/// The device a GPU run opened: the adapter and the limits its passes are held to.
#[derive(Clone, Debug)]
pub struct DeviceSummary {
    /// Name, kind, API and driver.
    pub adapter: AdapterSummary,
    /// The limits requested (WebGPU's defaults).
    pub limits: wgpu::Limits,
}

impl DeviceSummary {
    fn of(ctx: &GpuContext) -> Self {
        Self { adapter: ctx.adapter.clone(), limits: ctx.limits.clone() }
    }

    /// The limits that bound a scene, as `name value` pairs for `info`.
    pub fn limit_lines(&self) -> Vec<(&'static str, u64)> {
        let l = &self.limits;
        vec![
            ("storage buffers per stage", l.max_storage_buffers_per_shader_stage as u64),
            ("storage binding bytes", l.max_storage_buffer_binding_size),
            ("buffer bytes", l.max_buffer_size),
            ("invocations per workgroup", l.max_compute_invocations_per_workgroup as u64),
            ("workgroups per dimension", l.max_compute_workgroups_per_dimension as u64),
            ("uniform binding bytes", l.max_uniform_buffer_binding_size),
        ]
    }
}

/// Builds the backend a choice names; after [`BackendSelector::build`], [`BackendSelector::notice`]
/// says what `auto` fell back to and why.
#[derive(Debug)]
pub struct BackendSelector {
    choice: BackendChoice,
    notice: Option<String>,
    device: Option<DeviceSummary>,
}

impl BackendSelector {
    pub fn new(choice: BackendChoice) -> Self {
        Self { choice, notice: None, device: None }
    }

    /// The backend for `model`, taking over `particles`.
    pub fn build(&mut self, model: &Model, particles: ParticleState) -> Result<Box<dyn Backend>, BackendError> {
        match self.choice {
            BackendChoice::Cpu => BackendChoice::Cpu.build(model, particles),
            BackendChoice::Gpu => {
                let ctx = GpuContext::new().map_err(unavailable)?;
                self.device = Some(DeviceSummary::of(&ctx));
                Ok(Box::new(GpuBackend::new(ctx, model, particles)?))
            }
            BackendChoice::Auto => match GpuContext::new() {
                Ok(ctx) => {
                    // A scene the GPU backend lacks a feature for runs on the CPU.
                    if let Err(e) = crate::support::check(model, &particles, &ctx) {
                        self.notice = Some(format!("auto: running on the CPU: {e}"));
                        return BackendChoice::Cpu.build(model, particles);
                    }
                    self.device = Some(DeviceSummary::of(&ctx));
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

    /// The device a GPU run has (None on the CPU).
    pub fn device(&self) -> Option<&DeviceSummary> {
        self.device.as_ref()
    }
}

fn unavailable(e: crate::context::GpuError) -> BackendError {
    BackendError::Unavailable { backend: "gpu", message: e.to_string() }
}
