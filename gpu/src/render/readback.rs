//! Reading the targets back: each is copied into a mappable buffer (made once with the frame)
//! whose rows are padded to `COPY_BYTES_PER_ROW_ALIGNMENT` (256) bytes, the buffers are mapped,
//! and the rows are unpadded, top row first, before the buffers are unmapped for the next
//! frame. Every target is 4 bytes a pixel; coverage and triangle ids are native-endian `u32`s.

use super::passes::Targets;
use crate::GpuError;

/// What a frame reads back: its colour, and its coverage and triangle ids (empty where the frame
/// has none).
pub(super) struct ReadBack {
    pub(super) rgba8: Vec<u8>,
    pub(super) coverage: Vec<u32>,
    pub(super) primitives: Vec<u32>,
}

/// The readback buffers of a frame: colour, and coverage when the frame has it.
pub(super) struct Readback {
    color: wgpu::Buffer,
    coverage: Option<wgpu::Buffer>,
    primitives: Option<wgpu::Buffer>,
    /// Bytes of one image row.
    row_bytes: u32,
    /// Bytes of one buffer row, `row_bytes` rounded up to 256.
    padded: u32,
    height: u32,
}

impl Readback {
    /// The buffers for `targets`.
    pub(super) fn new(device: &wgpu::Device, targets: &Targets) -> Readback {
        let row_bytes = targets.width * 4; // both RGBA8 and R32Uint are 4 bytes a pixel
        let padded = row_bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = || {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("prism readback"),
                size: u64::from(padded) * u64::from(targets.height),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            })
        };
        Readback {
            color: buffer(),
            coverage: targets.coverage.as_ref().map(|_| buffer()),
            primitives: targets.primitives.as_ref().map(|_| buffer()),
            row_bytes,
            padded,
            height: targets.height,
        }
    }

    /// Records the copies of the targets into the buffers.
    pub(super) fn record(&self, encoder: &mut wgpu::CommandEncoder, targets: &Targets) {
        copy_out(
            encoder,
            &targets.color,
            &self.color,
            self.padded,
            targets.width,
            targets.height,
        );
        for (target, buffer) in [
            (&targets.coverage, &self.coverage),
            (&targets.primitives, &self.primitives),
        ] {
            if let (Some((texture, _)), Some(buffer)) = (target, buffer) {
                copy_out(encoder, texture, buffer, self.padded, targets.width, targets.height);
            }
        }
    }

    /// Waits for the GPU, maps the buffers and returns the RGBA8 bytes, the coverage ids and
    /// the triangle ids (each empty where the frame has none); the buffers are unmapped again.
    pub(super) fn read(&self, device: &wgpu::Device) -> Result<ReadBack, GpuError> {
        let buffers: Vec<&wgpu::Buffer> = std::iter::once(&self.color)
            .chain(&self.coverage)
            .chain(&self.primitives)
            .collect();
        map(device, &buffers)?;
        let rgba8 = self.unpad(&self.color)?;
        let words = |buf: &Option<wgpu::Buffer>| -> Result<Vec<u32>, GpuError> {
            Ok(match buf {
                Some(buf) => self
                    .unpad(buf)?
                    .chunks_exact(4)
                    .map(|b| u32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
                    .collect(),
                None => Vec::new(),
            })
        };
        Ok(ReadBack {
            rgba8,
            coverage: words(&self.coverage)?,
            primitives: words(&self.primitives)?,
        })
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

/// Records the copy of `texture` (`width × height`) into `buffer`, in `padded`-byte rows.
fn copy_out(
    encoder: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    buffer: &wgpu::Buffer,
    padded: u32,
    width: u32,
    height: u32,
) {
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer,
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
}

/// Maps `buffers` for reading and waits until the device has finished and each is mapped.
fn map(device: &wgpu::Device, buffers: &[&wgpu::Buffer]) -> Result<(), GpuError> {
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
