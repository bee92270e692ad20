//! One frame: upload, colour pass, coverage pass, readback.

use super::device::GpuRenderer;
use super::{
    CoverageSource, GpuBlend, GpuBlendFactor, GpuCubeMap, GpuCull, GpuDraw, GpuError, GpuFrame, GpuImage, GpuMesh,
};
use wgpu::util::DeviceExt;

const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const COVERAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Which pass a pipeline belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Pass {
    Color,
    Coverage(CoverageSource),
}

/// Everything a pipeline is built from; pipelines are cached under it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(super) struct PipelineKey {
    wgsl: String,
    vs_entry: String,
    fs_entry: String,
    cull: GpuCull,
    depth_test: bool,
    depth_write: bool,
    blend: Option<GpuBlend>,
    pass: Pass,
}

/// The error scopes around a piece of work: wgpu reports validation, memory and internal
/// errors into these instead of panicking.
struct Scopes(Vec<wgpu::ErrorScopeGuard>);

impl Scopes {
    fn push(device: &wgpu::Device) -> Scopes {
        Scopes(vec![
            device.push_error_scope(wgpu::ErrorFilter::Internal),
            device.push_error_scope(wgpu::ErrorFilter::OutOfMemory),
            device.push_error_scope(wgpu::ErrorFilter::Validation),
        ])
    }

    /// Pops all three (innermost first) and returns the first error, if any.
    fn pop(mut self) -> Option<String> {
        let mut first = None;
        while let Some(scope) = self.0.pop() {
            if let Some(e) = pollster::block_on(scope.pop()) {
                first.get_or_insert_with(|| error_text(&e));
            }
        }
        first
    }
}

/// A wgpu error with its whole `source()` chain (its `Display` alone says only
/// "Validation Error").
pub(super) fn error_text(e: &wgpu::Error) -> String {
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        let s_text = s.to_string();
        if !text.contains(&s_text) {
            text.push_str(": ");
            text.push_str(&s_text);
        }
        source = s.source();
    }
    text
}

impl Drop for Scopes {
    /// An early return drops the guards: pop them innermost first too, as wgpu requires.
    fn drop(&mut self) {
        while let Some(scope) = self.0.pop() {
            drop(scope);
        }
    }
}

impl GpuRenderer {
    /// Renders `frame` with coverage from each draw's own vertex stage.
    pub fn render(&self, frame: &GpuFrame) -> Result<GpuImage, GpuError> {
        self.render_with(frame, CoverageSource::DrawShader)
    }

    /// Renders `frame`, taking the coverage pass's positions from `coverage`.
    pub fn render_with(&self, frame: &GpuFrame, coverage: CoverageSource) -> Result<GpuImage, GpuError> {
        validate(frame, self.max_texture_size)?;
        // Pipelines first, each in its own scope, so a bad shader names its draw.
        let mut pipelines = Vec::with_capacity(frame.draws.len());
        for (i, draw) in frame.draws.iter().enumerate() {
            let color = self.pipeline(i, draw, Pass::Color)?;
            let cover = self.pipeline(i, draw, Pass::Coverage(coverage))?;
            pipelines.push((color, cover));
        }
        self.take_uncaptured()?;

        let scopes = Scopes::push(&self.device);
        let result = self.record_and_read(frame, &pipelines);
        let scoped = scopes.pop();
        self.take_uncaptured()?;
        if let Some(e) = scoped {
            return Err(GpuError::Validation(e));
        }
        result
    }

    /// Fails with anything wgpu reported outside an error scope since the last call.
    fn take_uncaptured(&self) -> Result<(), GpuError> {
        let mut v = self
            .uncaptured
            .lock()
            .map_err(|_| GpuError::Validation("error log poisoned".into()))?;
        if v.is_empty() {
            Ok(())
        } else {
            let all = v.join("; ");
            v.clear();
            Err(GpuError::Validation(all))
        }
    }

    /// The cached (or newly built) pipeline for draw `index` in `pass`.
    fn pipeline(&self, index: usize, draw: &GpuDraw, pass: Pass) -> Result<wgpu::RenderPipeline, GpuError> {
        let key = PipelineKey {
            wgsl: draw.wgsl.to_owned(),
            vs_entry: draw.vs_entry.to_owned(),
            fs_entry: draw.fs_entry.to_owned(),
            cull: draw.cull,
            depth_test: draw.depth_test,
            depth_write: draw.depth_write,
            blend: draw.blend,
            pass,
        };
        let poisoned = |_| GpuError::Validation("pipeline cache poisoned".into());
        if let Some(p) = self.pipelines.lock().map_err(poisoned)?.get(&key) {
            return Ok(p.clone());
        }
        let shader_error = |message| GpuError::Shader { draw: index, message };

        let module = self.module(draw.wgsl).map_err(|e| match e {
            GpuError::Validation(m) => shader_error(m),
            other => other,
        })?;
        let scopes = Scopes::push(&self.device);
        let vertex_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: 12,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3],
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: 12,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![1 => Float32x3],
            }),
        ];
        let (vs_module, vs_entry, buffers): (_, _, &[_]) = match pass {
            Pass::Coverage(CoverageSource::ClipFromObject) => (&self.coverage_module, "vs_clip", &vertex_buffers[..1]),
            _ => (&module, draw.vs_entry, &vertex_buffers[..]),
        };
        let (fs_module, fs_entry, format, blend, layout) = match pass {
            Pass::Color => (
                &module,
                draw.fs_entry,
                COLOR_FORMAT,
                draw.blend.map(blend_state),
                &self.color_pipeline_layout,
            ),
            Pass::Coverage(_) => (
                &self.coverage_module,
                "fs_id",
                COVERAGE_FORMAT,
                None,
                &self.coverage_pipeline_layout,
            ),
        };
        let pipeline = self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("prism draw"),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: vs_module,
                entry_point: Some(vs_entry),
                compilation_options: Default::default(),
                buffers,
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                strip_index_format: None,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: match draw.cull {
                    GpuCull::None => None,
                    GpuCull::Front => Some(wgpu::Face::Front),
                    GpuCull::Back => Some(wgpu::Face::Back),
                },
                unclipped_depth: false,
                polygon_mode: wgpu::PolygonMode::Fill,
                conservative: false,
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                // GL 4.6 §17.3.4: with the depth test disabled there are no depth writes either.
                depth_write_enabled: Some(draw.depth_test && draw.depth_write),
                depth_compare: Some(if draw.depth_test {
                    wgpu::CompareFunction::Less
                } else {
                    wgpu::CompareFunction::Always
                }),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: fs_module,
                entry_point: Some(fs_entry),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        if let Some(e) = scopes.pop() {
            return Err(shader_error(e));
        }
        self.pipelines.lock().map_err(poisoned)?.insert(key, pipeline.clone());
        Ok(pipeline)
    }

    /// The cached (or newly compiled) module of `wgsl`. Errors land in the caller's scope.
    fn module(&self, wgsl: &str) -> Result<wgpu::ShaderModule, GpuError> {
        let mut modules = self
            .modules
            .lock()
            .map_err(|_| GpuError::Validation("module cache poisoned".into()))?;
        if let Some(m) = modules.get(wgsl) {
            return Ok(m.clone());
        }
        let scopes = Scopes::push(&self.device);
        let m = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("prism draw wgsl"),
            source: wgpu::ShaderSource::Wgsl(wgsl.into()),
        });
        if let Some(e) = scopes.pop() {
            return Err(GpuError::Validation(e));
        }
        modules.insert(wgsl.to_owned(), m.clone());
        Ok(m)
    }

    /// Uploads, records both passes, submits and reads both images back.
    fn record_and_read(
        &self,
        frame: &GpuFrame,
        pipelines: &[(wgpu::RenderPipeline, wgpu::RenderPipeline)],
    ) -> Result<GpuImage, GpuError> {
        let device = &self.device;
        let (w, h) = (frame.width, frame.height);

        // The environment (or black) cube and its sampler: clamp-to-edge, no mipmaps.
        let env_view = match &frame.environment {
            Some(env) => upload_cube(device, &self.queue, env.size, &env.faces),
            None => self.black_cube.clone(),
        };
        let filter = match frame.environment {
            Some(GpuCubeMap { linear: true, .. }) => wgpu::FilterMode::Linear,
            _ => wgpu::FilterMode::Nearest,
        };
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("prism env sampler"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            address_mode_w: wgpu::AddressMode::ClampToEdge,
            mag_filter: filter,
            min_filter: filter,
            mipmap_filter: wgpu::MipmapFilterMode::Nearest,
            lod_min_clamp: 0.0,
            lod_max_clamp: 0.0,
            ..Default::default()
        });

        // Per draw: vertex and index buffers, the shader's uniforms, the coverage uniforms.
        let draws: Vec<Option<DrawResources>> = frame
            .draws
            .iter()
            .map(|d| self.draw_resources(d, &env_view, &sampler))
            .collect();

        let target = |label, format| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            })
        };
        let color = target("prism colour", COLOR_FORMAT);
        let cover = target("prism coverage", COVERAGE_FORMAT);
        let depth = target("prism depth", DEPTH_FORMAT);
        let depth_view = depth.create_view(&Default::default());

        let mut encoder = device.create_command_encoder(&Default::default());
        let [r, g, b, a] = frame.clear.map(f64::from);
        let passes = [
            (&color, wgpu::Color { r, g, b, a }),
            (&cover, wgpu::Color::TRANSPARENT), // R32Uint clears to 0: no draw
        ];
        for (pass_index, (texture, clear)) in passes.into_iter().enumerate() {
            let view = texture.create_view(&Default::default());
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(if pass_index == 0 {
                    "prism colour pass"
                } else {
                    "prism coverage pass"
                }),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            for (res, (color_pipeline, cover_pipeline)) in draws.iter().zip(pipelines) {
                let Some(res) = res else { continue };
                pass.set_pipeline(if pass_index == 0 {
                    color_pipeline
                } else {
                    cover_pipeline
                });
                pass.set_bind_group(0, &res.scene, &[]);
                if pass_index == 1 {
                    pass.set_bind_group(1, &res.coverage, &[]);
                }
                pass.set_vertex_buffer(0, res.positions.slice(..));
                pass.set_vertex_buffer(1, res.normals.slice(..));
                pass.set_index_buffer(res.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..res.index_count, 0, 0..1);
            }
        }

        // Readback: rows padded to COPY_BYTES_PER_ROW_ALIGNMENT (256) bytes.
        let row_bytes = w * 4; // both RGBA8 and R32Uint are 4 bytes a pixel
        let padded = row_bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = |texture: &wgpu::Texture, encoder: &mut wgpu::CommandEncoder| {
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("prism readback"),
                size: u64::from(padded) * u64::from(h),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            encoder.copy_texture_to_buffer(
                texture.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &buffer,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(padded),
                        rows_per_image: Some(h),
                    },
                },
                wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
            );
            buffer
        };
        let color_buf = readback(&color, &mut encoder);
        let cover_buf = readback(&cover, &mut encoder);
        self.queue.submit([encoder.finish()]);

        let (tx, rx) = std::sync::mpsc::channel();
        for buf in [&color_buf, &cover_buf] {
            let tx = tx.clone();
            buf.map_async(wgpu::MapMode::Read, .., move |r| {
                let _ = tx.send(r);
            });
        }
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        for _ in 0..2 {
            rx.recv()
                .map_err(|e| GpuError::Readback(e.to_string()))?
                .map_err(|e| GpuError::Readback(e.to_string()))?;
        }

        let unpad = |buf: &wgpu::Buffer| -> Result<Vec<u8>, GpuError> {
            let view = buf
                .get_mapped_range(..)
                .map_err(|e| GpuError::Readback(e.to_string()))?;
            let mut out = Vec::with_capacity((row_bytes * h) as usize);
            for row in view.chunks_exact(padded as usize) {
                out.extend_from_slice(&row[..row_bytes as usize]);
            }
            drop(view);
            buf.unmap();
            Ok(out)
        };
        let rgba8 = unpad(&color_buf)?;
        let coverage = unpad(&cover_buf)?
            .chunks_exact(4)
            .map(|b| u32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        Ok(GpuImage {
            width: w,
            height: h,
            rgba8,
            coverage,
            adapter: self.adapter_info.clone(),
        })
    }

    /// The buffers and bind groups of one draw; `None` for a draw with no triangles.
    fn draw_resources(
        &self,
        draw: &GpuDraw,
        env_view: &wgpu::TextureView,
        sampler: &wgpu::Sampler,
    ) -> Option<DrawResources> {
        let mesh: &GpuMesh = draw.mesh;
        if mesh.indices.is_empty() {
            return None;
        }
        let device = &self.device;
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let normals: Vec<[f32; 3]> = if mesh.normals.is_empty() {
            vec![[0.0; 3]; mesh.positions.len()]
        } else {
            mesh.normals.clone()
        };
        // Uniform buffers are 16-byte granular; pad the shader crate's bytes with zeros.
        let mut uniforms = draw.uniforms.to_vec();
        uniforms.resize(draw.uniforms.len().div_ceil(4).max(1) * 4, 0.0);
        let mut coverage = draw.clip_from_object.to_cols_array().to_vec();
        coverage.extend([f32::from_bits(draw.object_id.wrapping_add(1)), 0.0, 0.0, 0.0]);

        let uniform_buf = init(
            "prism uniforms",
            bytemuck::cast_slice(&uniforms),
            wgpu::BufferUsages::UNIFORM,
        );
        let coverage_buf = init(
            "prism coverage uniforms",
            bytemuck::cast_slice(&coverage),
            wgpu::BufferUsages::UNIFORM,
        );
        let scene = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("prism scene group"),
            layout: &self.scene_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniform_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(env_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
            ],
        });
        let coverage = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("prism coverage group"),
            layout: &self.coverage_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: coverage_buf.as_entire_binding(),
            }],
        });
        Some(DrawResources {
            positions: init(
                "prism positions",
                bytemuck::cast_slice(&mesh.positions),
                wgpu::BufferUsages::VERTEX,
            ),
            normals: init(
                "prism normals",
                bytemuck::cast_slice(&normals),
                wgpu::BufferUsages::VERTEX,
            ),
            indices: init(
                "prism indices",
                bytemuck::cast_slice(&mesh.indices),
                wgpu::BufferUsages::INDEX,
            ),
            index_count: mesh.indices.len() as u32,
            scene,
            coverage,
        })
    }
}

/// One draw's GPU resources.
struct DrawResources {
    positions: wgpu::Buffer,
    normals: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    scene: wgpu::BindGroup,
    coverage: wgpu::BindGroup,
}

/// Uploads six RGBA8 faces (GL order, top row first) as a cube texture and returns its view.
/// Vulkan/WebGPU number cube layers +X −X +Y −Y +Z −Z like GL and put row 0 at `t = 0`, so
/// the faces go in as they are.
pub(super) fn upload_cube(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    size: u32,
    faces: &[&[u8]; 6],
) -> wgpu::TextureView {
    let extent = wgpu::Extent3d {
        width: size,
        height: size,
        depth_or_array_layers: 6,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("prism cube"),
        size: extent,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOR_FORMAT,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (layer, face) in faces.iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: 0,
                    y: 0,
                    z: layer as u32,
                },
                aspect: wgpu::TextureAspect::All,
            },
            face,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(size * 4),
                rows_per_image: Some(size),
            },
            wgpu::Extent3d {
                width: size,
                height: size,
                depth_or_array_layers: 1,
            },
        );
    }
    texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("prism cube view"),
        dimension: Some(wgpu::TextureViewDimension::Cube),
        ..Default::default()
    })
}

/// `glBlendFunc(src, dst)` with `FUNC_ADD`, the same for colour and alpha.
fn blend_state(b: GpuBlend) -> wgpu::BlendState {
    let component = wgpu::BlendComponent {
        src_factor: blend_factor(b.src),
        dst_factor: blend_factor(b.dst),
        operation: wgpu::BlendOperation::Add,
    };
    wgpu::BlendState {
        color: component,
        alpha: component,
    }
}

fn blend_factor(f: GpuBlendFactor) -> wgpu::BlendFactor {
    use wgpu::BlendFactor as B;
    match f {
        GpuBlendFactor::Zero => B::Zero,
        GpuBlendFactor::One => B::One,
        GpuBlendFactor::SrcColor => B::Src,
        GpuBlendFactor::OneMinusSrcColor => B::OneMinusSrc,
        GpuBlendFactor::SrcAlpha => B::SrcAlpha,
        GpuBlendFactor::OneMinusSrcAlpha => B::OneMinusSrcAlpha,
        GpuBlendFactor::DstColor => B::Dst,
        GpuBlendFactor::OneMinusDstColor => B::OneMinusDst,
        GpuBlendFactor::DstAlpha => B::DstAlpha,
        GpuBlendFactor::OneMinusDstAlpha => B::OneMinusDstAlpha,
    }
}

/// Checks what wgpu would otherwise reject (or read out of bounds) with a vaguer message.
fn validate(frame: &GpuFrame, max_size: u32) -> Result<(), GpuError> {
    let bad = |m: String| Err(GpuError::InvalidFrame(m));
    if frame.width == 0 || frame.height == 0 || frame.width > max_size || frame.height > max_size {
        return bad(format!(
            "size {}×{} is outside 1..={max_size} (the adapter's max_texture_dimension_2d)",
            frame.width, frame.height
        ));
    }
    if let Some(env) = &frame.environment {
        let want = env.size as usize * env.size as usize * 4;
        if env.size == 0 || env.size > max_size {
            return bad(format!("cube map size {} is outside 1..={max_size}", env.size));
        }
        for (i, face) in env.faces.iter().enumerate() {
            if face.len() != want {
                return bad(format!(
                    "cube face {i} has {} bytes, expected {want} ({size}×{size} RGBA8)",
                    face.len(),
                    size = env.size
                ));
            }
        }
    }
    for (i, d) in frame.draws.iter().enumerate() {
        let m = d.mesh;
        if !m.normals.is_empty() && m.normals.len() != m.positions.len() {
            return bad(format!(
                "draw {i}: {} normals for {} positions",
                m.normals.len(),
                m.positions.len()
            ));
        }
        if d.object_id == u32::MAX {
            return bad(format!(
                "draw {i}: object_id u32::MAX would write coverage 0 (background)"
            ));
        }
        if m.indices.len() % 3 != 0 {
            return bad(format!("draw {i}: {} indices is not a triangle list", m.indices.len()));
        }
        if let Some(&max) = m.indices.iter().max()
            && max as usize >= m.positions.len()
        {
            return bad(format!(
                "draw {i}: index {max} is past the {} positions",
                m.positions.len()
            ));
        }
    }
    Ok(())
}
