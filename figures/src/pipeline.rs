//! `pipeline`: the stages of the GL pipeline as prism runs them, in order, each annotated with
//! what it did in one frame. The counts are plain data ([`PipelineCounts`], the fields of the
//! core's per-draw statistics summed over a frame), so this crate needs no renderer: the command
//! line renders the scene and passes them in.

use crate::Figure;
use crate::canvas::{Anchor, Canvas, Pen, Rgb};

/// One frame's counts, stage by stage (the core's `DrawStats`, summed over the frame's draws).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[allow(missing_docs)]
pub struct PipelineCounts {
    /// The scene's name, for the title.
    pub scene: String,
    /// The frame's size in pixels.
    pub size: (u32, u32),
    /// Draw calls in the frame (the sky box included).
    pub draws: u64,
    pub vertices_shaded: u64,
    pub triangles_in: u64,
    pub indices_ignored: u64,
    pub triangles_nonfinite: u64,
    pub triangles_outside: u64,
    pub triangles_clipped: u64,
    pub clip_pieces: u64,
    pub triangles_zero_area: u64,
    pub triangles_culled: u64,
    pub triangles_no_pixels: u64,
    pub triangles_rasterized: u64,
    pub fragments_covered: u64,
    pub fragments_depth_failed: u64,
    pub fragments_shaded: u64,
    pub fragments_discarded: u64,
    pub fragments_written: u64,
}

/// One stage: its name, where the GL spec describes it, and its counts as labelled lines.
struct Stage {
    name: &'static str,
    spec: &'static str,
    counts: Vec<(&'static str, u64)>,
}

/// The stages in pipeline order, with their counts.
fn stages(k: &PipelineCounts) -> [Stage; 8] {
    let stage = |name, spec, counts| Stage { name, spec, counts };
    [
        stage(
            "vertex shading",
            "the vertex closure · §11.1",
            vec![("vertices shaded", k.vertices_shaded)],
        ),
        stage(
            "primitive assembly",
            "indices → triangles · §10.1",
            vec![("triangles in", k.triangles_in), ("indices ignored", k.indices_ignored)],
        ),
        stage(
            "clipping",
            "near, far, w > 0, guard band · §13.7",
            vec![
                ("non-finite, dropped", k.triangles_nonfinite),
                ("outside, clipped away", k.triangles_outside),
                ("crossing a plane, cut", k.triangles_clipped),
                ("pieces made by clipping", k.clip_pieces),
            ],
        ),
        stage(
            "setup",
            "divide, viewport, snap, cull · §13.8, §14.6",
            vec![
                ("zero area", k.triangles_zero_area),
                ("culled", k.triangles_culled),
                ("no pixel centre", k.triangles_no_pixels),
            ],
        ),
        stage(
            "rasterization",
            "tiles, covered pixel centres · §14.6",
            vec![
                ("triangles rasterized", k.triangles_rasterized),
                ("fragments covered", k.fragments_covered),
            ],
        ),
        stage(
            "early depth test",
            "before shading when depth is not written · §17.3.4",
            vec![("fragments killed", k.fragments_depth_failed)],
        ),
        stage(
            "fragment shading",
            "the fragment closure · §15",
            vec![
                ("fragments shaded", k.fragments_shaded),
                ("discarded", k.fragments_discarded),
            ],
        ),
        stage(
            "blending, write",
            "blending, colour and depth writes · §17.3.6, §17.4",
            vec![("fragments written", k.fragments_written)],
        ),
    ]
}

/// `1234567` as `1,234,567`.
pub fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The figure for one frame's counts.
pub fn draw(counts: &PipelineCounts) -> Figure {
    let stages = stages(counts);
    let (box_h, gap) = (76.0, 26.0);
    let top = 80.0;
    let height = top + stages.len() as f32 * (box_h + gap) + 10.0;
    let mut fig = Figure::new(Canvas::new(900, height as u32));
    let (c, numbers) = (&mut fig.canvas, &mut fig.numbers);
    let (w, h) = counts.size;
    let title = format!(
        "The pipeline: one frame of {} ({w}x{h}, {} draws)",
        counts.scene, counts.draws
    );
    c.text((20.0, 16.0), &title, 2, Rgb::BLACK, Anchor::TOP_LEFT);
    let note = "per stage, what it did in this frame (the counts of prism info, summed over the draws)";
    c.text((20.0, 42.0), note, 1, Rgb::GREY, Anchor::TOP_LEFT);
    let (left, width) = (40.0, 360.0);
    for (i, s) in stages.iter().enumerate() {
        let y = top + i as f32 * (box_h + gap);
        c.fill_rect(left, y, width, box_h, Rgb(236, 244, 252));
        c.stroke_rect(left, y, width, box_h, Pen::solid(Rgb::BLUE, 2.0));
        c.text((left + 14.0, y + 24.0), s.name, 2, Rgb::BLACK, Anchor::LEFT);
        c.text((left + 14.0, y + 54.0), s.spec, 1, Rgb(90, 90, 90), Anchor::LEFT);
        if i + 1 < stages.len() {
            let x = left + width / 2.0;
            c.arrow((x, y + box_h), (x, y + box_h + gap), Pen::solid(Rgb::BLACK, 2.0));
        }
        c.line(
            (left + width, y + box_h / 2.0),
            (left + width + 30.0, y + box_h / 2.0),
            Pen::dashed(Rgb::GREY, 1.0, 3.0, 3.0),
        );
        let first = y + box_h / 2.0 - 10.0 * (s.counts.len() as f32 - 1.0);
        for (j, (label, n)) in s.counts.iter().enumerate() {
            let line = format!("{label}: {}", grouped(*n));
            let color = if j == 0 { Rgb::BLACK } else { Rgb(80, 80, 80) };
            c.text(
                (left + width + 40.0, first + 20.0 * j as f32),
                &line,
                2,
                color,
                Anchor::LEFT,
            );
            numbers.record(*label, *n as f64);
        }
    }
    fig
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_grouped_by_thousands() {
        assert_eq!(grouped(0), "0");
        assert_eq!(grouped(999), "999");
        assert_eq!(grouped(1000), "1,000");
        assert_eq!(grouped(1_234_567), "1,234,567");
    }
}
