//! Reading the targets back: each is copied into a mappable buffer whose rows are padded to
//! `COPY_BYTES_PER_ROW_ALIGNMENT` (256) bytes, both buffers are mapped, and the rows are
//! unpadded, top row first. Both formats are 4 bytes a pixel; coverage words are native-endian
//! `u32`s.

use super::passes::Targets;
use crate::GpuError;

/// The two readback buffers of a submitted frame.
pub(super) struct Readback {
    color: wgpu::Buffer,
    coverage: wgpu::Buffer,
    /// Bytes of one image row.
    row_bytes: u32,
    /// Bytes of one buffer row, `row_bytes` rounded up to 256.
    padded: u32,
    height: u32,
}

impl Readback {
    /// Records the copies of the colour and coverage targets into new buffers.
    pub(super) fn record(device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder, targets: &Targets) -> Readback {
        let row_bytes = targets.width * 4; // both RGBA8 and R32Uint are 4 bytes a pixel
        let padded = row_bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let copy = |texture, encoder: &mut _| copy_out(device, encoder, texture, padded, targets.width, targets.height);
        Readback {
            color: copy(&targets.color, encoder),
            coverage: copy(&targets.coverage, encoder),
            row_bytes,
            padded,
            height: targets.height,
        }
    }

    /// Waits for the GPU, maps both buffers and returns the RGBA8 bytes and the coverage ids.
    pub(super) fn read(self, device: &wgpu::Device) -> Result<(Vec<u8>, Vec<u32>), GpuError> {
        map(device, [&self.color, &self.coverage])?;
        let rgba8 = self.unpad(&self.color)?;
        let coverage = self
            .unpad(&self.coverage)?
            .chunks_exact(4)
            .map(|b| u32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        Ok((rgba8, coverage))
    }

    /// The mapped `buf` without its row padding; unmaps it.
    fn unpad(&self, buf: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
        let view = buf
            .get_mapped_range(..)
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let mut out = Vec::with_capacity((self.row_bytes * self.height) as usize);
        for row in view.chunks_exact(self.padded as usize) {
            out.extend_from_slice(&row[..self.row_bytes as usize]);
        }
        drop(view);
        buf.unmap();
        Ok(out)
    }
}

/// Records the copy of `texture` (`width × height`) into a new buffer with `padded`-byte rows.
fn copy_out(
    device: &wgpu::Device,
    encoder: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    padded: u32,
    width: u32,
    height: u32,
) -> wgpu::Buffer {
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("prism readback"),
        size: u64::from(padded) * u64::from(height),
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
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    buffer
}

/// Maps `buffers` for reading and waits until the device has finished and each is mapped.
fn map(device: &wgpu::Device, buffers: [&wgpu::Buffer; 2]) -> Result<(), GpuError> {
    let (tx, rx) = std::sync::mpsc::channel();
    for buf in buffers {
        let tx = tx.clone();
        buf.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
    }
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    for _ in buffers {
        rx.recv()
            .map_err(|e| GpuError::Readback(e.to_string()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
    }
    Ok(())
}
