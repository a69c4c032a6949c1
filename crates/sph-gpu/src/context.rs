//! The adapter, device and queue of a run, and what the adapter is. Devices are requested
//! with WebGPU's default limits, so a pass that fits here fits every adapter.

use std::fmt;

/// A device that cannot be had.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter at all (no driver).
    #[error(
        "no GPU adapter found ({0}); on Linux without a GPU, Mesa's lavapipe provides one: \
         apt-get install mesa-vulkan-drivers libvulkan1"
    )]
    NoAdapter(String),
    /// The adapter refused the device.
    #[error("the GPU adapter \"{adapter}\" refused a device: {message}")]
    NoDevice {
        /// The adapter's name.
        adapter: String,
        /// wgpu's reason.
        message: String,
    },
    /// A buffer could not be read back.
    #[error("reading a GPU buffer back failed: {0}")]
    Readback(String),
}

/// What the adapter is, for `info` and for reports beside measured times.
#[derive(Clone, Debug, PartialEq)]
pub struct AdapterSummary {
    /// The adapter's name (e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`, `NVIDIA H100`).
    pub name: String,
    /// Vulkan, Metal, DX12 or GL.
    pub backend: String,
    /// Discrete, integrated, virtual or CPU.
    pub device_type: String,
    /// Driver name and version.
    pub driver: String,
}

impl fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({} via {}, driver {})", self.name, self.device_type, self.backend, self.driver)
    }
}

/// A wgpu device and its queue.
#[derive(Clone, Debug)]
pub struct GpuContext {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The limits the device was created with (WebGPU's defaults).
    pub limits: wgpu::Limits,
    /// What the adapter is.
    pub adapter: AdapterSummary,
}

impl GpuContext {
    /// The best adapter there is (a real GPU before a software one) with WebGPU's default
    /// limits; `WGPU_BACKEND` and the other wgpu variables are honoured.
    pub fn new() -> Result<Self, GpuError> {
        pollster::block_on(Self::request())
    }

    async fn request() -> Result<Self, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: None,
                apply_limit_buckets: false,
            })
            .await
            .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let summary = AdapterSummary {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            device_type: format!("{:?}", info.device_type),
            driver: format!("{} {}", info.driver, info.driver_info).trim().to_owned(),
        };
        let limits = wgpu::Limits::defaults();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("sphrs"),
                required_features: wgpu::Features::empty(),
                required_limits: limits.clone(),
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::NoDevice { adapter: info.name.clone(), message: e.to_string() })?;
        Ok(Self { device, queue, limits, adapter: summary })
    }

    /// A compute pipeline of `source`'s `entry` with its own layout (one bind group, 0).
    pub fn pipeline(&self, label: &str, source: &str, entry: &str) -> wgpu::ComputePipeline {
        let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: None,
            module: &module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        })
    }

    /// The group-0 bindings that `entry` of `source` uses: what its automatic layout holds, so
    /// that a pass can offer every buffer it might bind and bind only these. None when naga
    /// rejects the source (wgpu then reports the error when the pipeline is made).
    pub fn used_bindings(source: &str, entry: &str) -> Option<Vec<u32>> {
        use wgpu::naga;
        let module = naga::front::wgsl::parse_str(source).ok()?;
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
            .validate(&module)
            .ok()?;
        let index = module.entry_points.iter().position(|e| e.name == entry)?;
        let uses = info.get_entry_point(index);
        Some(
            module
                .global_variables
                .iter()
                .filter(|(handle, _)| !uses[*handle].is_empty())
                .filter_map(|(_, var)| var.binding.as_ref().filter(|b| b.group == 0).map(|b| b.binding))
                .collect(),
        )
    }

    /// A bind group of `pipeline`'s group 0 with each (binding, buffer) of `buffers`: the
    /// bindings its entry point uses.
    pub fn bind(&self, pipeline: &wgpu::ComputePipeline, buffers: &[(u32, &wgpu::Buffer)]) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .map(|&(binding, b)| wgpu::BindGroupEntry { binding, resource: b.as_entire_binding() })
            .collect();
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        })
    }
}

/// Workgroups for `n` invocations of `size` each, spread over x and y so that no dimension
/// exceeds WebGPU's 65,535 (shaders flatten it as (x + y·groups_x)·size + local).
pub fn workgroups(n: u32, size: u32) -> (u32, u32) {
    let groups = n.div_ceil(size).max(1);
    let x = groups.min(MAX_GROUPS_PER_DIMENSION);
    (x, groups.div_ceil(x))
}

/// WebGPU's default limit of workgroups per dispatch dimension.
pub const MAX_GROUPS_PER_DIMENSION: u32 = 65_535;
