//! What every frame shares, made once with the device: the bind group layouts of the shader
//! binding contract (group 0) and of the coverage pass (group 1), the two pipeline layouts,
//! the coverage shader, the per-sample readback's compute pipeline and the 1×1 black cube
//! bound when a frame has no environment.

use super::GpuError;
use super::render::{error_text, upload_cube};

/// The coverage pass's own WGSL: writes `object_id + 1` into the `R32Uint` target.
const COVERAGE_WGSL: &str = include_str!("coverage.wgsl");

/// Its fragment stage where the adapter has primitive indices: the object id and the triangle's
/// index into two `R32Uint` targets.
const COVERAGE_PRIMITIVE_WGSL: &str = include_str!("coverage_primitive.wgsl");

/// The per-sample readback of a multisampled `R32Uint` target into a storage buffer.
const SAMPLES_WGSL: &str = include_str!("samples.wgsl");

/// The layouts, shader and texture that do not depend on the frame.
pub(crate) struct Shared {
    /// Group 0: uniforms, cube map, sampler (the shader contract).
    pub(crate) scene_layout: wgpu::BindGroupLayout,
    /// Group 1: the coverage pass's object id (and matrix).
    pub(crate) coverage_layout: wgpu::BindGroupLayout,
    /// Group 0 alone: the colour pass.
    pub(crate) color_pipeline_layout: wgpu::PipelineLayout,
    /// Groups 0 and 1: the coverage pass.
    pub(crate) coverage_pipeline_layout: wgpu::PipelineLayout,
    /// `coverage.wgsl`: `vs_clip` and `fs_id`.
    pub(crate) coverage_module: wgpu::ShaderModule,
    /// `coverage_primitive.wgsl`'s `fs_id_primitive`, where the device has
    /// `Features::PRIMITIVE_INDEX`.
    pub(crate) primitive_module: Option<wgpu::ShaderModule>,
    /// The 1×1 black cube bound when a frame has no environment.
    pub(crate) black_cube: wgpu::TextureView,
    /// `samples.wgsl`'s `unpack` and its layout: a multisampled `R32Uint` texture (binding 0)
    /// into a storage buffer (binding 1), per sample; `None` where the device has no compute
    /// shaders (it then draws one sample a pixel only).
    pub(crate) unpack: Option<(wgpu::BindGroupLayout, wgpu::ComputePipeline)>,
}

impl Shared {
    /// Creates them all in one validation scope; a failure is a [`GpuError::Device`].
    pub(crate) fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Shared, GpuError> {
        let primitive_module = device.features().contains(wgpu::Features::PRIMITIVE_INDEX).then(|| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("prism coverage_primitive.wgsl"),
                source: wgpu::ShaderSource::Wgsl(COVERAGE_PRIMITIVE_WGSL.into()),
            })
        });
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let scene_layout = scene_layout(device);
        let coverage_layout = coverage_layout(device);
        let color_pipeline_layout = pipeline_layout(device, "prism colour", &[Some(&scene_layout)]);
        let coverage_pipeline_layout =
            pipeline_layout(device, "prism coverage", &[Some(&scene_layout), Some(&coverage_layout)]);
        let coverage_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("prism coverage.wgsl"),
            source: wgpu::ShaderSource::Wgsl(COVERAGE_WGSL.into()),
        });
        let black_cube = upload_cube(device, queue, 1, &[&[&[0, 0, 0, 255][..]; 6]]);

        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Device(format!(
                "setting up the device failed: {}",
                error_text(&e)
            )));
        }
        Ok(Shared {
            scene_layout,
            coverage_layout,
            color_pipeline_layout,
            coverage_pipeline_layout,
            coverage_module,
            primitive_module,
            black_cube,
            unpack: unpack_pipeline(device),
        })
    }
}

/// The per-sample readback's layout and compute pipeline, in an error scope of their own:
/// `None` where the device refuses them.
fn unpack_pipeline(device: &wgpu::Device) -> Option<(wgpu::BindGroupLayout, wgpu::ComputePipeline)> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("prism sample unpack group"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Uint,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: true,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: false },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            },
        ],
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("prism samples.wgsl"),
        source: wgpu::ShaderSource::Wgsl(SAMPLES_WGSL.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("prism sample unpack"),
        layout: Some(&pipeline_layout(device, "prism sample unpack", &[Some(&layout)])),
        module: &module,
        entry_point: Some("unpack"),
        compilation_options: Default::default(),
        cache: None,
    });
    pollster::block_on(scope.pop()).is_none().then_some((layout, pipeline))
}

/// Both stages see every binding.
const EVERYWHERE: wgpu::ShaderStages = wgpu::ShaderStages::VERTEX.union(wgpu::ShaderStages::FRAGMENT);

/// A uniform buffer at `binding`, of any size.
fn uniform_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: EVERYWHERE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// Group 0, the shader binding contract: uniforms, a filterable cube texture, its sampler.
fn scene_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("prism scene group"),
        entries: &[
            uniform_entry(0),
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: EVERYWHERE,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::Cube,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: EVERYWHERE,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    })
}

/// Group 1, the coverage pass: one uniform buffer (matrix and object id).
fn coverage_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("prism coverage group"),
        entries: &[uniform_entry(0)],
    })
}

/// A pipeline layout of `groups`, in order, with no immediates.
fn pipeline_layout(
    device: &wgpu::Device,
    label: &str,
    groups: &[Option<&wgpu::BindGroupLayout>],
) -> wgpu::PipelineLayout {
    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: groups,
        immediate_size: 0,
    })
}
