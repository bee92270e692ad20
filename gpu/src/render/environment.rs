//! The frame's cube map at bindings 1 and 2: six RGBA8 faces uploaded as a cube texture (or the
//! shared 1×1 black cube), sampled clamp-to-edge with no mipmaps, bilinear or nearest as the
//! frame asks.

use super::COLOR_FORMAT;
use crate::GpuCubeMap;
use crate::device::GpuRenderer;

/// The cube map and sampler every draw of a frame binds.
pub(super) struct Environment {
    /// The cube view (binding 1).
    pub(super) view: wgpu::TextureView,
    /// Its sampler (binding 2).
    pub(super) sampler: wgpu::Sampler,
}

impl GpuRenderer {
    /// Uploads `cube` (or takes the black cube) and makes its sampler.
    pub(super) fn environment(&self, cube: Option<&GpuCubeMap>) -> Environment {
        let view = match cube {
            Some(env) => upload_cube(&self.device, &self.queue, env.size, &env.faces),
            None => self.shared.black_cube.clone(),
        };
        let filter = match cube {
            Some(GpuCubeMap { linear: true, .. }) => wgpu::FilterMode::Linear,
            _ => wgpu::FilterMode::Nearest,
        };
        Environment {
            view,
            sampler: sampler(&self.device, filter),
        }
    }
}

/// Clamp-to-edge on all three axes, `filter` both ways, level 0 only.
fn sampler(device: &wgpu::Device, filter: wgpu::FilterMode) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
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
    })
}

/// Uploads six RGBA8 faces (GL order, top row first) as a cube texture and returns its view.
/// Vulkan/WebGPU number cube layers +X −X +Y −Y +Z −Z like GL and put row 0 at `t = 0`, so
/// the faces go in as they are.
pub(crate) fn upload_cube(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    size: u32,
    faces: &[&[u8]; 6],
) -> wgpu::TextureView {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("prism cube"),
        size: wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: 6,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOR_FORMAT,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (layer, face) in faces.iter().enumerate() {
        write_face(queue, &texture, layer as u32, size, face);
    }
    texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("prism cube view"),
        dimension: Some(wgpu::TextureViewDimension::Cube),
        ..Default::default()
    })
}

/// Writes one `size × size` RGBA8 face into array layer `layer` of `texture`.
fn write_face(queue: &wgpu::Queue, texture: &wgpu::Texture, layer: u32, size: u32, face: &[u8]) {
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d { x: 0, y: 0, z: layer },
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
