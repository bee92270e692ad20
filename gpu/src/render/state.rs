//! GL's fixed-function state in wgpu's words: triangle assembly with counter-clockwise front
//! faces and `glCullFace`, the depth test (`LESS` or `LEQUAL`, and no writes when the test is off), and
//! `glBlendFunc` with `FUNC_ADD`.

use super::DEPTH_FORMAT;
use crate::{GpuBlend, GpuBlendFactor, GpuCull, GpuDepthFunc, GpuDraw};

/// Filled triangle lists, `glFrontFace(GL_CCW)`, culling as `cull`.
pub(super) fn primitive_state(cull: GpuCull) -> wgpu::PrimitiveState {
    wgpu::PrimitiveState {
        topology: wgpu::PrimitiveTopology::TriangleList,
        strip_index_format: None,
        front_face: wgpu::FrontFace::Ccw,
        cull_mode: match cull {
            GpuCull::None => None,
            GpuCull::Front => Some(wgpu::Face::Front),
            GpuCull::Back => Some(wgpu::Face::Back),
        },
        unclipped_depth: false,
        polygon_mode: wgpu::PolygonMode::Fill,
        conservative: false,
    }
}

/// The draw's depth test and depth mask on the `Depth32Float` target; no stencil, no bias.
pub(super) fn depth_state(draw: &GpuDraw) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        // GL 4.6 §17.3.4: with the depth test disabled there are no depth writes either.
        depth_write_enabled: Some(draw.depth_test && draw.depth_write),
        depth_compare: Some(if draw.depth_test {
            match draw.depth_func {
                GpuDepthFunc::Less => wgpu::CompareFunction::Less,
                GpuDepthFunc::LessEqual => wgpu::CompareFunction::LessEqual,
            }
        } else {
            wgpu::CompareFunction::Always
        }),
        stencil: wgpu::StencilState::default(),
        bias: wgpu::DepthBiasState::default(),
    }
}

/// `glBlendFunc(src, dst)` with `FUNC_ADD`, the same for colour and alpha.
pub(super) fn blend_state(b: GpuBlend) -> wgpu::BlendState {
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

/// A `glBlendFunc` factor as wgpu's.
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
