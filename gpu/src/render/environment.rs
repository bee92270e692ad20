//! The frame's cube map at bindings 1 and 2: six RGBA8 faces uploaded as a cube texture with
//! the mipmap levels it is given (or the shared 1×1 black cube), sampled clamp-to-edge,
//! bilinear or nearest as the frame asks, the levels blended linearly.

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
            Some(env) => {
                let levels: Vec<&[&[u8]; 6]> = std::iter::once(&env.faces).chain(&env.levels).collect();
                upload_cube(&self.device, &self.queue, env.size, &levels)
            }
            None => self.shared.black_cube.clone(),
        };
        let filter = match cube {
            Some(GpuCubeMap { linear: true, .. }) => wgpu::FilterMode::Linear,
            _ => wgpu::FilterMode::Nearest,
        };
        let mipmapped = cube.is_some_and(|c| !c.levels.is_empty());
        Environment {
            view,
            sampler: sampler(&self.device, filter, mipmapped),
        }
    }
}

/// Clamp-to-edge on all three axes, `filter` both ways; level 0 only, or with `mipmapped`
/// every level, two blended linearly.
fn sampler(device: &wgpu::Device, filter: wgpu::FilterMode, mipmapped: bool) -> wgpu::Sampler {
    let (mipmap_filter, lod_max_clamp) = if mipmapped {
        (wgpu::MipmapFilterMode::Linear, 32.0)
    } else {
        (wgpu::MipmapFilterMode::Nearest, 0.0)
    };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("prism env sampler"),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        address_mode_w: wgpu::AddressMode::ClampToEdge,
        mag_filter: filter,
        min_filter: filter,
        mipmap_filter,
        lod_min_clamp: 0.0,
        lod_max_clamp,
        ..Default::default()
    })
}

/// Uploads a cube texture of `size` texels a side from its levels (each six RGBA8 faces in GL
/// order, top row first; level `k` is `size >> k` a side) and returns its view. Vulkan/WebGPU
/// number cube layers +X −X +Y −Y +Z −Z like GL and put row 0 at `t = 0`, so the faces go in
/// as they are.
pub(crate) fn upload_cube(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    size: u32,
    levels: &[&[&[u8]; 6]],
) -> wgpu::TextureView {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("prism cube"),
        size: wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: 6,
        },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOR_FORMAT,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, faces) in levels.iter().enumerate() {
        let side = (size >> level).max(1);
        for (layer, face) in faces.iter().enumerate() {
            write_face(queue, &texture, (level as u32, layer as u32), side, face);
        }
    }
    texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("prism cube view"),
        dimension: Some(wgpu::TextureViewDimension::Cube),
        ..Default::default()
    })
}

/// Writes one `size × size` RGBA8 face into mip level `level`, array layer `layer` of
/// `texture`.
fn write_face(queue: &wgpu::Queue, texture: &wgpu::Texture, (level, layer): (u32, u32), size: u32, face: &[u8]) {
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: level,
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
