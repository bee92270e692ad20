//! Reading the targets back: each is copied into a mappable buffer (made once with the frame)
//! whose rows are padded to `COPY_BYTES_PER_ROW_ALIGNMENT` (256) bytes, the buffers are mapped,
//! and the rows are unpadded, top row first, before the buffers are unmapped for the next
//! frame. Every target is 4 bytes a pixel; coverage and triangle ids are native-endian `u32`s.
//!
//! A multisampled frame's colour is its resolve target. Its coverage and triangle ids stay
//! multisampled, which a copy cannot read: a compute pass (`samples.wgsl`) writes them sample
//! by sample into a storage buffer, which is copied into the mappable one.

use super::passes::Targets;
use crate::GpuError;
use crate::device::GpuRenderer;

/// What a frame reads back: its colour, and its coverage and triangle ids (empty where the frame
/// has none; multisampled, sample 0's, with every sample's coverage in `sample_coverage`).
pub(super) struct ReadBack {
    pub(super) rgba8: Vec<u8>,
    pub(super) coverage: Vec<u32>,
    pub(super) primitives: Vec<u32>,
    pub(super) sample_coverage: Vec<u32>,
}

/// Where a multisampled id target goes on its way out: the compute pass's bind group (the
/// texture and the storage buffer) and the storage buffer.
struct Unpacked {
    group: wgpu::BindGroup,
    storage: wgpu::Buffer,
}

/// The readback buffers of a frame: colour, and coverage when the frame has it.
pub(super) struct Readback {
    color: wgpu::Buffer,
    coverage: Option<wgpu::Buffer>,
    primitives: Option<wgpu::Buffer>,
    /// Multisampled: how the coverage and the triangle ids are unpacked, and the pipeline.
    unpacked: Vec<Unpacked>,
    unpack: Option<wgpu::ComputePipeline>,
    samples: u32,
    width: u32,
    /// Bytes of one image row.
    row_bytes: u32,
    /// Bytes of one buffer row, `row_bytes` rounded up to 256.
    padded: u32,
    height: u32,
}

impl Readback {
    /// The buffers for `targets` (and, multisampled, the per-sample pass's, from `r`'s
    /// pipeline, which [`super::validate`] has checked is there).
    pub(super) fn new(r: &GpuRenderer, targets: &Targets) -> Readback {
        let device = &r.device;
        let row_bytes = targets.width * 4; // both RGBA8 and R32Uint are 4 bytes a pixel
        let padded = row_bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = |size: u64, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("prism readback"),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        let map_read = wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ;
        let image = u64::from(padded) * u64::from(targets.height);
        let samples = u64::from(targets.width) * u64::from(targets.height) * u64::from(targets.samples) * 4;
        // Multisampled ids are read in whole samples, unpadded.
        let ids = if targets.samples > 1 { samples } else { image };
        let ids_targets = [&targets.coverage, &targets.primitives];
        let (unpacked, unpack) = match (&r.shared.unpack, targets.samples) {
            (Some((layout, pipeline)), 2..) => {
                let unpacked = ids_targets
                    .iter()
                    .filter_map(|t| t.as_ref())
                    .map(|(_, view)| {
                        let storage = buffer(samples, wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
                        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                            label: Some("prism sample unpack"),
                            layout,
                            entries: &[
                                wgpu::BindGroupEntry {
                                    binding: 0,
                                    resource: wgpu::BindingResource::TextureView(view),
                                },
                                wgpu::BindGroupEntry {
                                    binding: 1,
                                    resource: storage.as_entire_binding(),
                                },
                            ],
                        });
                        Unpacked { group, storage }
                    })
                    .collect();
                (unpacked, Some(pipeline.clone()))
            }
            _ => (Vec::new(), None),
        };
        Readback {
            color: buffer(image, map_read),
            coverage: targets.coverage.as_ref().map(|_| buffer(ids, map_read)),
            primitives: targets.primitives.as_ref().map(|_| buffer(ids, map_read)),
            unpacked,
            unpack,
            samples: targets.samples,
            width: targets.width,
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
        if let Some(pipeline) = &self.unpack {
            self.record_unpack(encoder, pipeline);
            return;
        }
        for (target, buffer) in [
            (&targets.coverage, &self.coverage),
            (&targets.primitives, &self.primitives),
        ] {
            if let (Some((texture, _)), Some(buffer)) = (target, buffer) {
                copy_out(encoder, texture, buffer, self.padded, targets.width, targets.height);
            }
        }
    }

    /// Records the per-sample pass over the multisampled id targets, and the copies of its
    /// storage buffers into the mappable ones.
    fn record_unpack(&self, encoder: &mut wgpu::CommandEncoder, pipeline: &wgpu::ComputePipeline) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("prism sample unpack"),
            timestamp_writes: None,
        });
        pass.set_pipeline(pipeline);
        for u in &self.unpacked {
            pass.set_bind_group(0, &u.group, &[]);
            pass.dispatch_workgroups(self.width.div_ceil(8), self.height.div_ceil(8), 1);
        }
        drop(pass);
        let buffers = self.coverage.iter().chain(&self.primitives);
        for (u, buffer) in self.unpacked.iter().zip(buffers) {
            encoder.copy_buffer_to_buffer(&u.storage, 0, buffer, 0, u.storage.size());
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
            let Some(buf) = buf else { return Ok(Vec::new()) };
            let bytes = if self.samples > 1 {
                self.whole(buf)?
            } else {
                self.unpad(buf)?
            };
            Ok(bytes
                .chunks_exact(4)
                .map(|b| u32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
                .collect())
        };
        let (coverage, primitives) = (words(&self.coverage)?, words(&self.primitives)?);
        if self.samples == 1 {
            return Ok(ReadBack {
                rgba8,
                coverage,
                primitives,
                sample_coverage: Vec::new(),
            });
        }
        let first = |v: &[u32]| v.iter().step_by(self.samples as usize).copied().collect();
        Ok(ReadBack {
            rgba8,
            coverage: first(&coverage),
            primitives: first(&primitives),
            sample_coverage: coverage,
        })
    }

    /// The mapped `buf`'s bytes, all of them; unmaps it.
    fn whole(&self, buf: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
        let view = buf
            .get_mapped_range(..)
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let out = view.to_vec();
        drop(view);
        buf.unmap();
        Ok(out)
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
pub(super) fn map(device: &wgpu::Device, buffers: &[&wgpu::Buffer]) -> Result<(), GpuError> {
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
