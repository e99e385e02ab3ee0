//! Choosing the graphics adapter on purpose and opening a device.
//!
//! `WGPU_BACKEND` (vulkan, gl, ...) and `WGPU_ADAPTER_NAME` are honoured; the
//! adapter in use is logged; when none exists the error says how to get one.

use std::time::Duration;

use thiserror::Error;

/// How long a GPU wait may take before it is reported as hung (software
/// rasterizers are slow, but not this slow).
pub const GPU_WAIT_TIMEOUT: Duration = Duration::from_secs(60);

/// Why no GPU could be used.
#[derive(Debug, Error)]
pub enum GpuError {
    /// No adapter at all.
    #[error(
        "no graphics adapter found ({0}). beamlab needs Vulkan, OpenGL or Metal; on Debian/Ubuntu without a GPU \
         install a software rasterizer: `apt-get install -y mesa-vulkan-drivers libgl1-mesa-dri` \
         (or set WGPU_BACKEND=gl to use Mesa's llvmpipe)"
    )]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the graphics adapter refused to open a device: {0}")]
    Device(String),
    /// A GPU wait timed out or failed.
    #[error("waiting for the GPU failed: {0}")]
    Wait(String),
    /// A target larger than the adapter's texture limit.
    #[error(
        "an image of {width}x{height} pixels is too large: the adapter allows at most {max} pixels a side"
    )]
    TooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The adapter's limit.
        max: u32,
    },
}

/// An open device with the adapter it came from.
#[derive(Debug)]
pub struct Gpu {
    /// The instance (kept for surfaces).
    pub instance: wgpu::Instance,
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl Gpu {
    /// A device for offscreen work, without a window.
    pub fn headless() -> Result<Self, GpuError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        Self::with_instance(instance, None)
    }

    /// A device for `instance`, compatible with `surface` if given.
    pub fn with_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, GpuError> {
        let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(
            &instance, surface,
        ))
        .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        log::info!(
            "graphics adapter: {} ({:?}, {:?}, driver {} {})",
            info.name,
            info.backend,
            info.device_type,
            info.driver,
            info.driver_info
        );
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("beamlab device"),
            required_features: wgpu::Features::empty(),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// One line naming the adapter and backend, for logs and closing lines.
    pub fn adapter_summary(&self) -> String {
        let i = self.adapter.get_info();
        format!("{} ({:?})", i.name, i.backend)
    }

    /// Blocks until submitted work is done, with a timeout.
    pub fn wait(&self) -> Result<(), GpuError> {
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: Some(GPU_WAIT_TIMEOUT),
            })
            .map(|_| ())
            .map_err(|e| GpuError::Wait(e.to_string()))
    }

    /// The largest texture side the device accepts.
    pub fn max_texture_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}
