//! `critical`: the critical angle of each material of the table against air, as a bar chart;
//! light inside the material meeting air beyond this angle is totally reflected. Each angle is
//! [`optics::critical_angle`]`(n, n_air)`; a material not denser than air has none. Beside each
//! bar, a quarter circle shows the angle against the normal: the cone of light that escapes.

use prism_shaders::materials::{AIR, MATERIALS};
use prism_shaders::optics;

use crate::Figure;
use crate::canvas::{Anchor, Canvas, Pen, Rgb};
use crate::plot::{Axes, Ticks};

/// The figure.
pub fn draw() -> Figure {
    let mut fig = Figure::new(Canvas::new(900, 560));
    let (c, numbers) = (&mut fig.canvas, &mut fig.numbers);
    let title = format!("Critical angles into air (n = {}): θc = asin(n_air / n)", AIR.index);
    c.text((20.0, 16.0), &title, 2, Rgb::BLACK, Anchor::TOP_LEFT);
    let rows = MATERIALS.len() as f32;
    let axes = Axes {
        area: (200.0, 70.0, 740.0, 70.0 + 64.0 * rows),
        x: (0.0, 90.0),
        y: (0.0, f64::from(rows)),
    };
    let ticks = Ticks {
        values: &[0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0],
        decimals: 0,
        suffix: "°",
    };
    axes.draw(
        c,
        &ticks,
        &Ticks {
            values: &[],
            decimals: 0,
            suffix: "",
        },
        "critical angle θc",
        "",
    );
    for (k, m) in MATERIALS.into_iter().enumerate() {
        // Top row first: row k is centred at y = rows - k - 0.5.
        let y = f64::from(rows) - k as f64 - 0.5;
        let (_, cy) = axes.point(0.0, y);
        let name = format!("{} (n = {})", m.name, m.index);
        c.text((axes.area.0 - 10.0, cy), &name, 1, Rgb::BLACK, Anchor::RIGHT);
        match optics::critical_angle(m.index, AIR.index) {
            Some(theta) => {
                let deg = f64::from(theta.to_degrees());
                let (right, _) = axes.point(deg, y);
                c.fill_rect(axes.area.0, cy - 16.0, right - axes.area.0, 32.0, Rgb::BLUE);
                c.text((right + 8.0, cy), &format!("{deg:.2}°"), 2, Rgb::BLACK, Anchor::LEFT);
                escape_cone(c, (820.0, cy - 22.0), 40.0, theta);
                numbers.record(format!("critical angle: {}", m.name), deg);
            }
            None => {
                let text = "none: not denser than air";
                c.text((axes.area.0 + 8.0, cy), text, 1, Rgb::GREY, Anchor::LEFT);
            }
        }
    }
    let note = "beside each bar: the normal, and the cone of directions inside the material that escape into air";
    c.text((20.0, 545.0), note, 1, Rgb::GREY, Anchor(0.0, 1.0));
    fig
}

/// A small sketch at `at`: the surface, the material below it with its normal, and the arc of
/// the escape cone (the directions within the critical angle of the normal), of radius `r`.
fn escape_cone(c: &mut Canvas, at: (f32, f32), r: f32, theta: f32) {
    let down = 1.5 * core::f32::consts::PI;
    c.fill_rect(at.0 - r, at.1, 2.0 * r, r, Rgb::PALE_BLUE);
    c.line((at.0 - r, at.1), (at.0 + r, at.1), Pen::solid(Rgb::BLACK, 1.0));
    c.line(at, (at.0, at.1 + r), Pen::dashed(Rgb::GREY, 1.0, 3.0, 3.0));
    c.arc(at, r * 0.8, down - theta, down + theta, Pen::solid(Rgb::RED, 2.0));
    for a in [down - theta, down + theta] {
        c.line(at, (at.0 + r * a.cos(), at.1 - r * a.sin()), Pen::solid(Rgb::RED, 1.0));
    }
}
