//! A draw's vertex stage on the adapter, alone: its WGSL vertex function run on every vertex as
//! a compute shader, the outputs read back as floats (`prism compare --vertices`).
//!
//! The draw's module is compiled with its vertex entry point turned into an ordinary function
//! (the `@vertex` attribute taken away), and a compute entry appended that reads each vertex's
//! `VertexIn` from a storage buffer, calls it, and writes every member of the output struct, in
//! the struct's order, to another. A driver compiles one WGSL function the same way in either
//! stage as far as its arithmetic goes (the same NIR passes, the same code generator), which
//! is what makes this the vertex stage's outputs; it is a measurement, not a proof, and
//! `gl_Position` agreeing with the rasterized coverage is its check.

use wgpu::util::DeviceExt;

use super::readback::map;
use crate::device::GpuRenderer;
use crate::{GpuDraw, GpuError};

/// The vertex outputs of one draw on the adapter: the output struct's members flattened
/// (`position.x`, `position.y`, …) and, per vertex, their values.
#[derive(Clone, Debug, PartialEq)]
pub struct AdapterVertices {
    /// Each output component's name, `member` or `member.x` … `member.w`.
    pub names: Vec<String>,
    /// Per vertex, the components in `names`' order.
    pub values: Vec<Vec<f32>>,
}

/// The members `(name, components)` of WGSL struct `name` in `wgsl`, for `f32` and `vecN<f32>`
/// members; `None` if the struct is not there or has a member of another type.
fn struct_members(wgsl: &str, name: &str) -> Option<Vec<(String, usize)>> {
    let start = wgsl.find(&format!("struct {name} {{"))?;
    let body = &wgsl[start..];
    let body = &body[body.find('{')? + 1..body.find('}')?];
    let mut members = Vec::new();
    for line in body.lines() {
        let line = line.split("//").next().unwrap_or("").trim().trim_end_matches(',');
        if line.is_empty() {
            continue;
        }
        // Attributes first (`@location(0)`, `@builtin(position)`, `@interpolate(..)`), then `name: type`.
        let decl = line.rsplit(')').next().unwrap_or(line).trim();
        let (member, ty) = decl.split_once(':')?;
        let n = match ty.trim() {
            "f32" => 1,
            "vec2<f32>" => 2,
            "vec3<f32>" => 3,
            "vec4<f32>" => 4,
            _ => return None,
        };
        members.push((member.trim().to_owned(), n));
    }
    Some(members)
}

/// The output struct of vertex entry `entry` when it is `fn entry(v: VertexIn) -> Out`.
fn entry_output<'a>(wgsl: &'a str, entry: &str) -> Option<&'a str> {
    let at = wgsl.find(&format!("fn {entry}(v: VertexIn) -> "))?;
    let rest = &wgsl[at..];
    let out = rest[rest.find("-> ")? + 3..].split_whitespace().next()?;
    Some(out.trim_end_matches('{'))
}

/// The draw's module with its vertex entry an ordinary function and the capture's compute
/// entry `capture_vertices` appended; and the flattened output names.
fn capture_module(draw: &GpuDraw<'_>) -> Option<(String, Vec<String>)> {
    let out = entry_output(draw.wgsl, draw.vs_entry)?;
    let members = struct_members(draw.wgsl, out)?;
    let signature = format!("fn {}(v: VertexIn)", draw.vs_entry);
    let at = draw.wgsl.find(&signature)?;
    let attribute = draw.wgsl[..at].rfind("@vertex")?;
    let mut wgsl = format!(
        "{}{}",
        &draw.wgsl[..attribute],
        &draw.wgsl[attribute + "@vertex".len()..]
    );
    let stride: usize = members.iter().map(|(_, n)| n).sum();
    let mut names = Vec::new();
    let mut writes = String::new();
    for (member, n) in &members {
        for c in 0..*n {
            let (name, value) = if *n == 1 {
                (member.clone(), format!("o.{member}"))
            } else {
                let axis = ["x", "y", "z", "w"][c];
                (format!("{member}.{axis}"), format!("o.{member}.{axis}"))
            };
            writes.push_str(&format!(
                "    capture_out[{stride}u * k + {}u] = {value};\n",
                names.len()
            ));
            names.push(name);
        }
    }
    wgsl.push_str(&format!(
        "
@group(1) @binding(0) var<storage, read> capture_in: array<f32>;
@group(1) @binding(1) var<storage, read_write> capture_out: array<f32>;

@compute @workgroup_size(64)
fn capture_vertices(@builtin(global_invocation_id) id: vec3<u32>) {{
    let k = id.x;
    if (k >= arrayLength(&capture_in) / 6u) {{
        return;
    }}
    var v: VertexIn;
    v.position = vec3<f32>(capture_in[6u * k], capture_in[6u * k + 1u], capture_in[6u * k + 2u]);
    v.normal = vec3<f32>(capture_in[6u * k + 3u], capture_in[6u * k + 4u], capture_in[6u * k + 5u]);
    let o = {}(v);
{writes}}}
",
        draw.vs_entry
    ));
    Some((wgsl, names))
}

impl GpuRenderer {
    /// The vertex outputs of `draw` on this adapter (the module docs), or `None` for a
    /// draw whose vertex entry does not take a `VertexIn` and return a struct of float members.
    pub fn vertex_outputs(&self, draw: &GpuDraw<'_>) -> Result<Option<AdapterVertices>, GpuError> {
        let Some((wgsl, names)) = capture_module(draw) else {
            return Ok(None);
        };
        let n = draw.mesh.positions.len();
        if n == 0 {
            return Ok(Some(AdapterVertices {
                names,
                values: Vec::new(),
            }));
        }
        let device = &self.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("prism vertex capture"),
            source: wgpu::ShaderSource::Wgsl(wgsl.into()),
        });
        let entry = |binding: u32, ty: wgpu::BufferBindingType| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layouts = [
            vec![entry(0, wgpu::BufferBindingType::Uniform)],
            vec![
                entry(0, wgpu::BufferBindingType::Storage { read_only: true }),
                entry(1, wgpu::BufferBindingType::Storage { read_only: false }),
            ],
        ]
        .map(|entries| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("prism capture group"),
                entries: &entries,
            })
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("prism vertex capture"),
            bind_group_layouts: &[Some(&layouts[0]), Some(&layouts[1])],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("prism vertex capture"),
            layout: Some(&layout),
            module: &module,
            entry_point: Some("capture_vertices"),
            compilation_options: Default::default(),
            cache: None,
        });
        let mut input = Vec::with_capacity(6 * n);
        for (k, p) in draw.mesh.positions.iter().enumerate() {
            input.extend_from_slice(p);
            input.extend_from_slice(&draw.mesh.normals.get(k).copied().unwrap_or([0.0; 3]));
        }
        let mut uniforms = draw.uniforms.to_vec();
        uniforms.resize(uniforms.len().div_ceil(4).max(1) * 4, 0.0);
        let init = |label: &str, contents: &[f32], usage: wgpu::BufferUsages| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(contents),
                usage,
            })
        };
        let uniform = init("prism capture uniforms", &uniforms, wgpu::BufferUsages::UNIFORM);
        let vertices = init("prism capture vertices", &input, wgpu::BufferUsages::STORAGE);
        let size = (4 * names.len() * n) as u64;
        let out = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("prism capture outputs"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let read = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("prism capture readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = |index: usize, resources: &[&wgpu::Buffer]| {
            let entries: Vec<_> = resources
                .iter()
                .enumerate()
                .map(|(b, buf)| wgpu::BindGroupEntry {
                    binding: b as u32,
                    resource: buf.as_entire_binding(),
                })
                .collect();
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("prism capture group"),
                layout: &layouts[index],
                entries: &entries,
            })
        };
        let (uniform_group, io_group) = (group(0, &[&uniform]), group(1, &[&vertices, &out]));
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::InvalidFrame(format!(
                "the vertex capture of {}: {e}",
                draw.vs_entry
            )));
        }
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("prism vertex capture"),
        });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("prism vertex capture"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &uniform_group, &[]);
            pass.set_bind_group(1, &io_group, &[]);
            pass.dispatch_workgroups((n as u32).div_ceil(64), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&out, 0, &read, 0, size);
        self.queue.submit([encoder.finish()]);
        map(device, &[&read])?;
        let view = read
            .get_mapped_range(..)
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let floats: Vec<f32> = view
            .chunks_exact(4)
            .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        drop(view);
        read.unmap();
        let values = floats.chunks_exact(names.len()).map(<[f32]>::to_vec).collect();
        Ok(Some(AdapterVertices { names, values }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn members_and_entries_are_read_from_the_source() {
        let wgsl = prism_shaders::fresnel::WGSL;
        assert_eq!(entry_output(wgsl, "vs_main"), Some("FresnelVaryings"));
        let members = struct_members(wgsl, "FresnelVaryings").unwrap();
        let expected = [("position", 4), ("reflect_dir", 3), ("refract_dir", 3), ("ratio", 1)];
        assert_eq!(members, expected.map(|(m, n)| (m.to_owned(), n)));
        assert_eq!(struct_members(wgsl, "NoSuchStruct"), None);
    }
}
