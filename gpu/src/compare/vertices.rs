//! The vertex stage on both sides, bit for bit (`prism compare --vertices`): each draw's vertex
//! outputs from the CPU's vertex closures and from the adapter's compiled WGSL twin
//! ([`GpuRenderer::vertex_outputs`]), component by component. Where a pixel is
//! ill-conditioned ([`PixelExplanation::conditioning`](super::PixelExplanation)), this says
//! whether the two vertex stages differ at all, where, and by how many ulps.

use std::fmt;

use prism_scene::render::{PreparedScene, vertex_outputs};
use serde::Serialize;

use super::CompareSceneError;
use super::gpu_scene::{frame, gpu_objects};
use crate::{AdapterVertices, GpuRenderer};

/// One output component of one draw, over its vertices.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComponentDiff {
    /// The WGSL output's name (`position.x`, `reflect_dir.z`, `ratio`, …).
    pub name: String,
    /// Apart by design, not counted in [`DrawVertices::vertices_apart`]: `position.z`, GL's
    /// `−w..w` on the CPU against wgpu's `0..w`.
    pub by_design: bool,
    /// Vertices whose value differs in any bit.
    pub differing: usize,
    /// The largest difference in units in the last place (0 where all agree).
    pub max_ulps: u64,
}

/// One draw's vertex outputs compared.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DrawVertices {
    /// The draw's name.
    pub draw: String,
    /// Its vertices.
    pub vertices: usize,
    /// Vertices with some output component apart.
    pub vertices_apart: usize,
    /// Every component, in the output struct's order; empty with a `note`.
    pub components: Vec<ComponentDiff>,
    /// Why the draw was not compared, if it was not.
    pub note: Option<String>,
}

/// `x`'s bits as an integer ordered like the floats (−0 just below +0).
fn ordered(x: f32) -> i64 {
    let b = i64::from(x.to_bits() as i32);
    if b < 0 { i64::from(i32::MIN) - b - 1 } else { b }
}

/// How many ulps apart `a` and `b` are (two NaNs of any payload are 0 apart).
pub fn ulps_apart(a: f32, b: f32) -> u64 {
    if a.is_nan() && b.is_nan() {
        return 0;
    }
    ordered(a).abs_diff(ordered(b))
}

/// Every draw of `p` on `gpu`, in draw order: its name and its vertex outputs, `None` for a
/// draw whose vertex stage is not captured ([`GpuRenderer::vertex_outputs`]).
pub(super) fn capture_draws(
    p: &PreparedScene,
    gpu: &GpuRenderer,
) -> Result<Vec<(String, Option<AdapterVertices>)>, CompareSceneError> {
    let objects = gpu_objects(p).map_err(CompareSceneError::Unsupported)?;
    let frame = frame(p, &objects);
    let captured = frame.draws.iter().zip(&objects).map(|(draw, object)| {
        let outputs = gpu.vertex_outputs(draw).map_err(CompareSceneError::Gpu)?;
        Ok((object.name.clone(), outputs))
    });
    captured.collect()
}

/// Every draw of `p`, the CPU's vertex stage (in `p.vertex_arithmetic`) against `gpu`'s. The
/// clip-space `z` differs by design (GL's `−w..w` against wgpu's `0..w`).
pub fn compare_vertices(p: &PreparedScene, gpu: &GpuRenderer) -> Result<Vec<DrawVertices>, String> {
    let cpu = vertex_outputs(p).map_err(|e| e.to_string())?;
    let captured = capture_draws(p, gpu).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for ((name, cpu), (_, captured)) in cpu.iter().zip(captured) {
        let mut d = DrawVertices {
            draw: name.clone(),
            vertices: cpu.len(),
            vertices_apart: 0,
            components: Vec::new(),
            note: None,
        };
        match captured {
            None => d.note = Some("its vertex entry takes no VertexIn: not captured".into()),
            Some(g) if g.values.len() != cpu.len() || cpu.iter().any(|v| v.len() != g.names.len()) => {
                d.note = Some(format!(
                    "the outputs differ in shape: the CPU's {} components a vertex, the peer's {} ({})",
                    cpu.first().map_or(0, Vec::len),
                    g.names.len(),
                    g.names.join(", ")
                ));
            }
            Some(g) => {
                d.components = g
                    .names
                    .iter()
                    .map(|name| ComponentDiff {
                        name: name.clone(),
                        by_design: name == "position.z",
                        differing: 0,
                        max_ulps: 0,
                    })
                    .collect();
                for (a, b) in cpu.iter().zip(&g.values) {
                    let mut apart = false;
                    for ((c, &x), &y) in d.components.iter_mut().zip(a).zip(b) {
                        if x.to_bits() != y.to_bits() {
                            apart |= !c.by_design;
                            c.differing += 1;
                            c.max_ulps = c.max_ulps.max(ulps_apart(x, y));
                        }
                    }
                    d.vertices_apart += usize::from(apart);
                }
            }
        }
        out.push(d);
    }
    Ok(out)
}

impl fmt::Display for DrawVertices {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "  {}: {} vertices", self.draw, self.vertices)?;
        if let Some(note) = &self.note {
            return writeln!(f, ", {note}");
        }
        write!(f, ", {} with an output apart", self.vertices_apart)?;
        let apart: Vec<String> = self
            .components
            .iter()
            .filter(|c| c.differing > 0 && !c.by_design)
            .map(|c| format!("{} {} (max {} ulps)", c.name, c.differing, c.max_ulps))
            .collect();
        let z = match self.components.iter().any(|c| c.by_design && c.differing > 0) {
            true => " (position.z apart by design: GL's depth range on the CPU, wgpu's on the peer)",
            false => "",
        };
        if apart.is_empty() {
            writeln!(f, ": every output bit for bit{z}")
        } else {
            writeln!(f, ": {}{z}", apart.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ulps_count_the_floats_between() {
        assert_eq!(ulps_apart(1.0, 1.0), 0);
        assert_eq!(ulps_apart(1.0, f32::from_bits(1.0f32.to_bits() + 3)), 3);
        assert_eq!(ulps_apart(0.0, -0.0), 1);
        assert_eq!(ulps_apart(f32::from_bits(1), -f32::from_bits(1)), 3);
        assert_eq!(ulps_apart(f32::NAN, f32::NAN), 0);
        assert_eq!(ulps_apart(-1.0, 1.0), 2 * u64::from(1.0f32.to_bits()) + 1);
    }
}
