//! How a traced fragment reads as text: one line a stage, as `prism trace` prints it.

use std::fmt;

use super::{Lookup, TracedFragment, TracedSamples};

impl fmt::Display for TracedSamples {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |v: &[u32]| match v {
            [] => "none".to_string(),
            _ => v.iter().map(u32::to_string).collect::<Vec<_>>().join(" "),
        };
        write!(
            f,
            "      samples      of {}: covered {}, depth passed {}, written {}",
            self.count,
            list(&self.covered),
            list(&self.depth_passed),
            list(&self.written)
        )
    }
}

/// Four numbers as `(a, b, c, d)` with `p` decimals.
fn tuple(v: &[f32], p: usize) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.p$}")).collect();
    format!("({})", parts.join(", "))
}

impl fmt::Display for Lookup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let ch = self
            .channel
            .map_or("rgba", |c| ["r", "g", "b", "a"].get(c).copied().unwrap_or("?"));
        let value = match self.channel {
            Some(_) => format!("{:.4}", self.value[0]),
            None => tuple(&self.value, 4),
        };
        let dir = tuple(&self.direction, 4);
        if let Some(m) = &self.mip {
            writeln!(
                f,
                "      lod          λ {:.4} → levels {} and {}, weight {:.4} on the second",
                m.lambda, m.levels[0], m.levels[1], m.weight
            )?;
        }
        let Some(h) = &self.texel else {
            return write!(
                f,
                "      texture      .{ch} dir {dir} → no face (zero or non-finite) = {value}"
            );
        };
        writeln!(
            f,
            "      texture      .{ch} dir {dir} → face {} s,t {} = {value}",
            h.face,
            tuple(&h.st, 5)
        )?;
        let texels: Vec<String> = h
            .texels
            .iter()
            .map(|t| t.map_or("past edge".to_string(), |t| tuple(&t, 3)))
            .collect();
        write!(
            f,
            "                   i0,j0 ({}, {}) α,β {} nearest ({}, {}) texels {}",
            h.i0_j0[0],
            h.i0_j0[1],
            tuple(&h.weights, 4),
            h.nearest[0],
            h.nearest[1],
            texels.join(" ")
        )
    }
}

impl fmt::Display for TracedFragment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "    draw '{}', triangle {} ({} facing)",
            self.draw,
            self.primitive,
            if self.front_facing { "front" } else { "back" }
        )?;
        writeln!(
            f,
            "      raster       barycentrics window {} perspective {}",
            tuple(&self.window_barycentrics, 4),
            tuple(&self.perspective_barycentrics, 4)
        )?;
        for (i, v) in self.vertex_varyings.iter().enumerate() {
            let label = if i == 0 { "vertices" } else { "" };
            writeln!(f, "      {label:<12} v{i} {v}")?;
        }
        writeln!(f, "      varyings     {}", self.varyings)?;
        writeln!(
            f,
            "      depth        {:.7} vs stored {:.7}: {}",
            self.depth, self.stored_depth, self.depth_test
        )?;
        if let Some(s) = &self.samples {
            writeln!(f, "{s}")?;
        }
        for l in &self.lookups {
            writeln!(f, "{l}")?;
        }
        match (self.shader_output, self.shader_output_unorm8) {
            (Some(c), Some(u)) => writeln!(f, "      fragment     {} → unorm8 {u:?}", tuple(&c, 5))?,
            _ => writeln!(f, "      fragment     not run or discarded")?,
        }
        match self.written_unorm8 {
            Some(c) => write!(f, "      framebuffer  stored {c:?}"),
            None => write!(f, "      framebuffer  not written"),
        }
    }
}
