//! `cube-faces`: GL's cube-map face selection (GL 4.6 §8.13, table 8.19). A direction `r` picks
//! the face of its major axis `ma` (the component of largest magnitude); the other two
//! components, signed by the table, give `s = (sc/|ma| + 1)/2` and `t = (tc/|ma| + 1)/2`.
//!
//! Drawn as the unfolded cube seen from inside (the horizontal cross: `+Y` above, `-X +Z +X -Z`,
//! `-Y` below), each face an image with `s` growing to the right and `t` downwards (row 0 on
//! top), labelled with the world direction each grows along, and the table beneath.

use glam::Vec3;

use crate::Figure;
use crate::canvas::{Anchor, Canvas, Pen, Rgb};

/// One row of table 8.19.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceRow {
    /// The face's name, `+X` … `-Z`.
    pub name: &'static str,
    /// The major axis direction.
    pub major: Vec3,
    /// The direction in which `s` grows (`sc` and its sign).
    pub s_dir: Vec3,
    /// The direction in which `t` grows (`tc` and its sign).
    pub t_dir: Vec3,
    /// `sc` as the table writes it.
    pub sc: &'static str,
    /// `tc` as the table writes it.
    pub tc: &'static str,
    /// Where the face sits in the cross: column and row.
    pub cell: (u32, u32),
}

/// Table 8.19, in layer order (`+X, -X, +Y, -Y, +Z, -Z`).
pub const FACES: [FaceRow; 6] = [
    face("+X", Vec3::X, Vec3::NEG_Z, Vec3::NEG_Y, "-rz", "-ry", (2, 1)),
    face("-X", Vec3::NEG_X, Vec3::Z, Vec3::NEG_Y, "+rz", "-ry", (0, 1)),
    face("+Y", Vec3::Y, Vec3::X, Vec3::Z, "+rx", "+rz", (1, 0)),
    face("-Y", Vec3::NEG_Y, Vec3::X, Vec3::NEG_Z, "+rx", "-rz", (1, 2)),
    face("+Z", Vec3::Z, Vec3::X, Vec3::NEG_Y, "+rx", "-ry", (1, 1)),
    face("-Z", Vec3::NEG_Z, Vec3::NEG_X, Vec3::NEG_Y, "-rx", "-ry", (3, 1)),
];

#[allow(clippy::too_many_arguments)]
const fn face(
    name: &'static str,
    major: Vec3,
    s_dir: Vec3,
    t_dir: Vec3,
    sc: &'static str,
    tc: &'static str,
    cell: (u32, u32),
) -> FaceRow {
    FaceRow {
        name,
        major,
        s_dir,
        t_dir,
        sc,
        tc,
        cell,
    }
}

impl FaceRow {
    /// The direction that meets this face at `(s, t)`: `major + (2s - 1)·s_dir + (2t - 1)·t_dir`.
    pub fn direction(&self, s: f32, t: f32) -> Vec3 {
        self.major + (2.0 * s - 1.0) * self.s_dir + (2.0 * t - 1.0) * self.t_dir
    }
}

/// A unit axis as text: `+x`, `-z`.
fn axis_name(v: Vec3) -> &'static str {
    const NAMES: [(Vec3, &str); 6] = [
        (Vec3::X, "+x"),
        (Vec3::NEG_X, "-x"),
        (Vec3::Y, "+y"),
        (Vec3::NEG_Y, "-y"),
        (Vec3::Z, "+z"),
        (Vec3::NEG_Z, "-z"),
    ];
    NAMES.iter().find(|(a, _)| *a == v).map_or("?", |(_, n)| n)
}

/// The side of one face in pixels.
const CELL: f32 = 150.0;
/// The cross's top left corner.
const CROSS: (f32, f32) = (40.0, 70.0);

/// One face of the cross: its square, name, major axis, and the `s` and `t` arrows.
fn draw_face(c: &mut Canvas, f: &FaceRow) {
    let (x, y) = (CROSS.0 + CELL * f.cell.0 as f32, CROSS.1 + CELL * f.cell.1 as f32);
    let fill = if f.name.starts_with('+') {
        Rgb(236, 244, 252)
    } else {
        Rgb(252, 240, 230)
    };
    c.fill_rect(x, y, CELL, CELL, fill);
    c.stroke_rect(x, y, CELL, CELL, Pen::solid(Rgb::BLACK, 1.5));
    c.text(
        (x + CELL / 2.0, y + CELL / 2.0 - 6.0),
        f.name,
        4,
        Rgb::BLACK,
        Anchor::CENTER,
    );
    let major = format!("major {}", axis_name(f.major));
    c.text(
        (x + CELL / 2.0, y + CELL / 2.0 + 24.0),
        &major,
        1,
        Rgb::GREY,
        Anchor::CENTER,
    );
    let pen_s = Pen::solid(Rgb::RED, 2.0);
    let pen_t = Pen::solid(Rgb::GREEN, 2.0);
    c.arrow((x + 10.0, y + 12.0), (x + CELL - 14.0, y + 12.0), pen_s);
    c.text(
        (x + CELL - 16.0, y + 20.0),
        &format!("s {}", axis_name(f.s_dir)),
        1,
        Rgb::RED,
        Anchor(1.0, 0.0),
    );
    c.arrow((x + 10.0, y + 12.0), (x + 10.0, y + CELL - 14.0), pen_t);
    c.text(
        (x + 16.0, y + CELL - 16.0),
        &format!("t {}", axis_name(f.t_dir)),
        1,
        Rgb::GREEN,
        Anchor(0.0, 1.0),
    );
    c.dot((x + 10.0, y + 12.0), 3.0, Rgb::BLACK);
}

/// The figure.
pub fn draw() -> Figure {
    let mut fig = Figure::new(Canvas::new(700, 760));
    let c = &mut fig.canvas;
    c.text(
        (20.0, 16.0),
        "Cube-map faces (GL 4.6 §8.13, table 8.19)",
        2,
        Rgb::BLACK,
        Anchor::TOP_LEFT,
    );
    let cross_note = "the unfolded cube seen from inside; dot: s = t = 0, the first texel of the face image";
    c.text((20.0, 42.0), cross_note, 1, Rgb::GREY, Anchor::TOP_LEFT);
    for f in &FACES {
        draw_face(c, f);
    }
    let table_top = CROSS.1 + 3.0 * CELL + 30.0;
    let header = "face  layer  major  sc   tc   s grows  t grows";
    c.text((40.0, table_top), header, 2, Rgb::BLACK, Anchor::TOP_LEFT);
    c.line(
        (40.0, table_top + 20.0),
        (660.0, table_top + 20.0),
        Pen::solid(Rgb::BLACK, 1.0),
    );
    for (layer, f) in FACES.iter().enumerate() {
        // The major axis as the table writes it: `+rx`.
        let (sign, axis) = axis_name(f.major).split_at(1);
        let row = format!(
            "{:<4}  {:<5}  {:<5}  {:<3}  {:<3}  {:<7}  {}",
            f.name,
            layer,
            format!("{sign}r{axis}"),
            f.sc,
            f.tc,
            axis_name(f.s_dir),
            axis_name(f.t_dir)
        );
        c.text(
            (40.0, table_top + 30.0 + 22.0 * layer as f32),
            &row,
            2,
            Rgb::BLACK,
            Anchor::TOP_LEFT,
        );
    }
    let formula = "s = (sc/|ma| + 1)/2,  t = (tc/|ma| + 1)/2";
    c.text(
        (40.0, table_top + 30.0 + 22.0 * 6.0 + 8.0),
        formula,
        2,
        Rgb::BLACK,
        Anchor::TOP_LEFT,
    );
    fig
}
