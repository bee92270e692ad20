//! The device: one wgpu instance, adapter, device and queue, made once and reused per frame,
//! with the objects every frame shares ([`Shared`]) and the pipelines built so far.
//!
//! [`GpuRenderer::new`] reads in the order it works: the instance of the backend, the adapter
//! (the one `PRISM_GPU_ADAPTER` names, or wgpu's default), the device with the adapter's own
//! limits, a sink for errors that escape every error scope, and the shared layouts.

use prism::state::BlendArithmetic;
use prism::texture::FilterModel;

use super::compare::driver_arithmetic;
use super::shared::Shared;
use super::{ADAPTER_ENV, Backend, GpuError};
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// The serial the next renderer takes.
static NEXT_SERIAL: AtomicU64 = AtomicU64::new(0);

/// A headless wgpu renderer. Create it once; [`GpuRenderer::render`] draws any number of frames,
/// [`GpuRenderer::render_prepared`] any number of images of one prepared frame.
pub struct GpuRenderer {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub(super) adapter_info: String,
    pub(super) backend: Backend,
    pub(super) max_texture_size: u32,
    /// The largest storage buffer a binding may hold (the per-sample coverage's).
    pub(super) max_storage_binding: u64,
    /// The sample counts above 1 it multisamples every target at ([`sample_counts`]).
    pub(super) sample_counts: Vec<u32>,
    /// The texture arithmetic of the adapter's sampler (see [`GpuRenderer::filter_model`]).
    pub(super) filter_model: FilterModel,
    /// Whether the adapter filters cube maps seamlessly (see [`GpuRenderer::seamless_cube_maps`]).
    pub(super) seamless: bool,
    /// How it blends into RGBA8 (see [`GpuRenderer::blend_arithmetic`]).
    pub(super) blend_arithmetic: BlendArithmetic,
    /// Unique in the process: a prepared frame names the renderer that made it (wgpu's handles
    /// of two instances can compare equal).
    pub(super) serial: u64,
    /// Bind group and pipeline layouts, the coverage shader, the black cube.
    pub(super) shared: Shared,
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
        let instance = instance(backends);
        let adapter = choose_adapter(&instance, backends, backend)?;
        let info = adapter.get_info();
        let limits = adapter.limits();
        let (device, queue) = open_device(&adapter, &limits, &info)?;
        let seamless = filters_seamlessly(backend, &info);
        let names = format!("{} {}", info.name, info.driver);
        let (filter_model, blend_arithmetic) = driver_arithmetic(&names, seamless);
        let uncaptured = collect_uncaptured(&device);
        let shared = Shared::new(&device, &queue)?;
        // Multisampled coverage is read back by a compute pass. On wgpu's GL backend a
        // multisampled frame read back blank (llvmpipe, Mesa 22.3.6: every colour and coverage
        // value 0), so it draws one sample a pixel.
        let sample_counts = match (&shared.unpack, backend) {
            (Some(_), Backend::Vulkan) => sample_counts(&adapter),
            _ => Vec::new(),
        };
        Ok(GpuRenderer {
            adapter_info: describe(&info),
            backend,
            max_texture_size: limits.max_texture_dimension_2d,
            max_storage_binding: limits.max_storage_buffer_binding_size,
            sample_counts,
            filter_model,
            seamless,
            blend_arithmetic,
            serial: NEXT_SERIAL.fetch_add(1, Ordering::Relaxed),
            device,
            queue,
            shared,
            modules: Mutex::new(HashMap::new()),
            pipelines: Mutex::new(HashMap::new()),
            uncaptured,
        })
    }

    /// The adapter in words: name, driver, driver version, backend, device type.
    pub fn adapter_info(&self) -> String {
        self.adapter_info.clone()
    }

    /// The texture arithmetic prism models this adapter's sampler with: for llvmpipe and
    /// lavapipe, Mesa's float path when cube maps are seamless and its 8.8 fixed-point path when
    /// they are not (gallivm takes one or the other); 8-bit fixed-point weights for any other
    /// adapter (the common hardware rule, not measured here).
    pub fn filter_model(&self) -> FilterModel {
        self.filter_model
    }

    /// How this adapter blends into an RGBA8 target: in 8-bit integers for llvmpipe and
    /// lavapipe (measured: on `transparency.toml` the float blend leaves 15 % of the pixels a
    /// step off, the integer one 2.7 %), in f32 for any other (not measured here).
    pub fn blend_arithmetic(&self) -> BlendArithmetic {
        self.blend_arithmetic
    }

    /// Whether this adapter's cube maps are filtered seamlessly: always on Vulkan; on GL only in
    /// an OpenGL ES context (where the spec requires it), since wgpu's GL backend (wgpu-hal
    /// 30.0.2) never enables `TEXTURE_CUBE_MAP_SEAMLESS`, which a desktop context leaves off.
    pub fn seamless_cube_maps(&self) -> bool {
        self.seamless
    }

    /// The sample counts above 1 this adapter multisamples every target at (colour, depth and
    /// the coverage ids): of 4 and 8, those its format features report.
    pub fn sample_counts(&self) -> &[u32] {
        &self.sample_counts
    }

    /// The backend this renderer runs on.
    pub fn backend(&self) -> Backend {
        self.backend
    }
}

/// A wgpu instance of `backends` only, with no display handle: the GL backend then opens
/// EGL's surfaceless platform. Debug and validation flags follow the build and `WGPU_*`.
fn instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
    desc.flags = wgpu::InstanceFlags::from_build_config().with_env();
    wgpu::Instance::new(desc)
}

/// The adapter whose name contains `PRISM_GPU_ADAPTER` (any case), or else wgpu's default
/// one; the error lists every adapter seen.
fn choose_adapter(
    instance: &wgpu::Instance,
    backends: wgpu::Backends,
    backend: Backend,
) -> Result<wgpu::Adapter, GpuError> {
    let adapters = pollster::block_on(instance.enumerate_adapters(backends));
    let seen: Vec<String> = adapters.iter().map(|a| describe(&a.get_info())).collect();
    let wanted = std::env::var(ADAPTER_ENV).ok().filter(|s| !s.is_empty());
    match wanted {
        Some(name) => adapter_named(adapters, &name.to_ascii_lowercase(), &seen, backend),
        None => default_adapter(instance, &seen, backend),
    }
}

/// The first of `adapters` whose lower-cased name contains `name` (already lower case).
fn adapter_named(
    adapters: Vec<wgpu::Adapter>,
    name: &str,
    seen: &[String],
    backend: Backend,
) -> Result<wgpu::Adapter, GpuError> {
    adapters
        .into_iter()
        .find(|a| a.get_info().name.to_ascii_lowercase().contains(name))
        .ok_or_else(|| GpuError::NoAdapter {
            backend,
            detail: format!(
                "{ADAPTER_ENV}={name:?} matches none of the adapters seen: [{}]",
                seen.join("; ")
            ),
        })
}

/// The adapter wgpu chooses by itself: default power preference, no fallback, no surface.
fn default_adapter(instance: &wgpu::Instance, seen: &[String], backend: Backend) -> Result<wgpu::Adapter, GpuError> {
    pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::default(),
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    }))
    .map_err(|e| GpuError::NoAdapter {
        backend,
        detail: format!("{e}; adapters seen: [{}]", seen.join("; ")),
    })
}

/// The device and its queue, asking for no features and the adapter's own `limits` (lavapipe
/// and llvmpipe both fall short of some WebGPU defaults on GL, so the defaults could refuse a
/// device).
fn open_device(
    adapter: &wgpu::Adapter,
    limits: &wgpu::Limits,
    info: &wgpu::AdapterInfo,
) -> Result<(wgpu::Device, wgpu::Queue), GpuError> {
    pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("prism-gpu"),
        // Primitive indices, where the adapter has them, for the coverage pass's triangle ids.
        // The adapter's own format capabilities, where it reports them: 8 samples, and
        // multisampled `R32Uint` coverage, are beyond WebGPU's guarantees.
        required_features: adapter.features()
            & (wgpu::Features::PRIMITIVE_INDEX | wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES),
        required_limits: limits.clone(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))
    .map_err(|e| GpuError::Device(format!("{e} (adapter {})", describe(info))))
}

/// The sample counts above 1 (of 4 and 8) at which the adapter multisamples all three target
/// formats: colour, depth and the `R32Uint` coverage ids.
fn sample_counts(adapter: &wgpu::Adapter) -> Vec<u32> {
    use super::render::{COLOR_FORMAT, COVERAGE_FORMAT, DEPTH_FORMAT};
    let adapter_specific = adapter
        .features()
        .contains(wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES);
    [4, 8]
        .into_iter()
        .filter(|&n| {
            [COLOR_FORMAT, DEPTH_FORMAT, COVERAGE_FORMAT].iter().all(|&f| {
                let flags = adapter.get_texture_format_features(f).flags;
                // Without the feature wgpu holds the device to WebGPU's table (4 samples for
                // colour and depth, none for R32Uint).
                adapter_specific && flags.sample_count_supported(n)
            })
        })
        .collect()
}

/// Collects the errors no error scope caught, in words, instead of letting wgpu panic on them.
fn collect_uncaptured(device: &wgpu::Device) -> Arc<Mutex<Vec<String>>> {
    let uncaptured = Arc::new(Mutex::new(Vec::new()));
    let sink = uncaptured.clone();
    device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
        if let Ok(mut v) = sink.lock() {
            v.push(super::render::error_text(&e));
        }
    }));
    uncaptured
}

/// [`GpuRenderer::seamless_cube_maps`] for `backend` and the adapter `info` describes (on GL,
/// `driver_info` is the context's version string: `4.5 (Core Profile) Mesa …` or `OpenGL ES …`).
fn filters_seamlessly(backend: Backend, info: &wgpu::AdapterInfo) -> bool {
    match backend {
        Backend::Vulkan => true,
        Backend::Gl => info.driver_info.trim_start().starts_with("OpenGL ES"),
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
