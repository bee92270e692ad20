//! The device: one wgpu instance, adapter, device and queue, made once and reused per frame,
//! with the pipelines it has built so far.

use super::{ADAPTER_ENV, Backend, GpuError};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// The coverage pass's own WGSL: writes `object_id + 1` into the `R32Uint` target.
pub(super) const COVERAGE_WGSL: &str = include_str!("coverage.wgsl");

/// A headless wgpu renderer. Create it once; [`GpuRenderer::render`] draws any number of frames.
pub struct GpuRenderer {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub(super) adapter_info: String,
    pub(super) backend: Backend,
    pub(super) max_texture_size: u32,
    /// Group 0: uniforms, cube map, sampler (the shader contract).
    pub(super) scene_layout: wgpu::BindGroupLayout,
    /// Group 1: the coverage pass's object id (and matrix).
    pub(super) coverage_layout: wgpu::BindGroupLayout,
    pub(super) color_pipeline_layout: wgpu::PipelineLayout,
    pub(super) coverage_pipeline_layout: wgpu::PipelineLayout,
    pub(super) coverage_module: wgpu::ShaderModule,
    /// The 1×1 black cube bound when a frame has no environment.
    pub(super) black_cube: wgpu::TextureView,
    /// Shader modules by WGSL source; pipelines by source, entries and state.
    pub(super) modules: Mutex<HashMap<String, wgpu::ShaderModule>>,
    pub(super) pipelines: Mutex<HashMap<super::render::PipelineKey, wgpu::RenderPipeline>>,
    /// Errors that escaped every error scope (wgpu would otherwise panic on them).
    pub(super) uncaptured: Arc<Mutex<Vec<String>>>,
}

impl GpuRenderer {
    /// Opens the first adapter of `backend` (or the one named by `PRISM_GPU_ADAPTER`) and
    /// creates its device.
    pub fn new(backend: Backend) -> Result<Self, GpuError> {
        let backends = match backend {
            Backend::Vulkan => wgpu::Backends::VULKAN,
            Backend::Gl => wgpu::Backends::GL,
        };
        // No display handle: the GL backend then opens EGL's surfaceless platform.
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = backends;
        desc.flags = wgpu::InstanceFlags::from_build_config().with_env();
        let instance = wgpu::Instance::new(desc);

        let adapters = pollster::block_on(instance.enumerate_adapters(backends));
        let seen: Vec<String> = adapters.iter().map(|a| describe(&a.get_info())).collect();
        let wanted = std::env::var(ADAPTER_ENV).ok().filter(|s| !s.is_empty());
        let adapter = match &wanted {
            Some(name) => {
                let name = name.to_ascii_lowercase();
                adapters
                    .into_iter()
                    .find(|a| a.get_info().name.to_ascii_lowercase().contains(&name))
                    .ok_or_else(|| GpuError::NoAdapter {
                        backend,
                        detail: format!(
                            "{ADAPTER_ENV}={name:?} matches none of the adapters seen: [{}]",
                            seen.join("; ")
                        ),
                    })?
            }
            None => pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::default(),
                force_fallback_adapter: false,
                compatible_surface: None,
                apply_limit_buckets: false,
            }))
            .map_err(|e| GpuError::NoAdapter {
                backend,
                detail: format!("{e}; adapters seen: [{}]", seen.join("; ")),
            })?,
        };
        let info = adapter.get_info();
        let limits = adapter.limits();

        // Ask for no features and the adapter's own limits (lavapipe and llvmpipe both fall
        // short of some WebGPU defaults on GL, so the defaults could refuse a device).
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("prism-gpu"),
            required_features: wgpu::Features::empty(),
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device(format!("{e} (adapter {})", describe(&info))))?;

        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let sink = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(super::render::error_text(&e));
            }
        }));

        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let everywhere = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT;
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("prism scene group"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: everywhere,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: everywhere,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::Cube,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: everywhere,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let coverage_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("prism coverage group"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: everywhere,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let color_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("prism colour"),
            bind_group_layouts: &[Some(&scene_layout)],
            immediate_size: 0,
        });
        let coverage_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("prism coverage"),
            bind_group_layouts: &[Some(&scene_layout), Some(&coverage_layout)],
            immediate_size: 0,
        });
        let coverage_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("prism coverage.wgsl"),
            source: wgpu::ShaderSource::Wgsl(COVERAGE_WGSL.into()),
        });
        let black_cube = super::render::upload_cube(&device, &queue, 1, &[&[0, 0, 0, 255][..]; 6]);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Device(format!(
                "setting up the device failed: {}",
                super::render::error_text(&e)
            )));
        }

        Ok(GpuRenderer {
            adapter_info: describe(&info),
            backend,
            max_texture_size: limits.max_texture_dimension_2d,
            device,
            queue,
            scene_layout,
            coverage_layout,
            color_pipeline_layout,
            coverage_pipeline_layout,
            coverage_module,
            black_cube,
            modules: Mutex::new(HashMap::new()),
            pipelines: Mutex::new(HashMap::new()),
            uncaptured,
        })
    }

    /// The adapter in words: name, driver, driver version, backend, device type.
    pub fn adapter_info(&self) -> String {
        self.adapter_info.clone()
    }

    /// The backend this renderer runs on.
    pub fn backend(&self) -> Backend {
        self.backend
    }
}

/// `name | driver driver_info | backend (device type)`.
fn describe(info: &wgpu::AdapterInfo) -> String {
    let driver = format!("{} {}", info.driver.trim(), info.driver_info.trim());
    format!(
        "{} | {} | {:?} ({:?})",
        info.name,
        driver.trim(),
        info.backend,
        info.device_type
    )
}
