//! The sweep's plot: frame time (log scale) against PSNR, drawn with tiny-skia
//! ([`prism_figures`]).

use prism_figures::canvas::{Anchor, Canvas, Pen, Rgb};
use prism_figures::plot::{Axes, Ticks, legend};

use super::{PeerPoint, Point};

/// The x labels of a log axis, drawn over the log values' own: `10^d` as a number.
fn decade_labels(c: &mut Canvas, axes: &Axes, decades: &[f64]) {
    for &d in decades {
        let (px, py) = axes.point(d, axes.y.0);
        c.fill_rect(px - 20.0, py + 4.0, 40.0, 12.0, Rgb(255, 255, 255));
        c.text(
            (px, py + 6.0),
            &format!("{}", 10f64.powf(d)),
            1,
            Rgb::BLACK,
            Anchor::TOP,
        );
    }
}

/// Time (log scale) against PSNR, a dot a point (per vertex orange, per fragment blue, pale on
/// one thread where the sweep also timed more, larger with more supersampling, ringed where
/// multisampled, with a black centre where mipmapped), the Pareto front dashed, the peer's
/// point a red square.
pub fn plot(points: &[Point], peer: Option<&PeerPoint>, title: &str) -> Canvas {
    let mut c = Canvas::new(800, 500);
    let finite: Vec<&Point> = points.iter().filter(|p| p.psnr.is_finite() && p.ms > 0.0).collect();
    let lo_hi =
        |v: &mut dyn Iterator<Item = f64>| v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let peer_xy = peer
        .filter(|q| q.psnr.is_finite() && q.ms > 0.0)
        .map(|q| (q.ms.log10(), q.psnr));
    let (t0, t1) = lo_hi(&mut finite.iter().map(|p| p.ms.log10()).chain(peer_xy.map(|q| q.0)));
    let (p0, p1) = lo_hi(&mut finite.iter().map(|p| p.psnr).chain(peer_xy.map(|q| q.1)));
    let x = (t0.floor(), t1.ceil().max(t0.floor() + 1.0));
    let y = (
        (p0 / 5.0).floor() * 5.0,
        ((p1 / 5.0).ceil() * 5.0).max((p0 / 5.0).floor() * 5.0 + 5.0),
    );
    let axes = Axes {
        area: (70.0, 50.0, 600.0, 440.0),
        x,
        y,
    };
    let decades: Vec<f64> = (x.0 as i32..=x.1 as i32).map(f64::from).collect();
    let levels: Vec<f64> = (0..)
        .map(|k| y.0 + 5.0 * f64::from(k))
        .take_while(|v| *v <= y.1)
        .collect();
    let no_labels = Ticks {
        values: &decades,
        decimals: 0,
        suffix: "",
    };
    let db = Ticks {
        values: &levels,
        decimals: 0,
        suffix: "",
    };
    axes.draw(
        &mut c,
        &no_labels,
        &db,
        "frame time, ms (log scale)",
        "PSNR against the truth, dB",
    );
    decade_labels(&mut c, &axes, &decades);
    draw_points(&mut c, &axes, &finite, peer_xy.zip(peer));
    key(&mut c, title);
    c
}

/// The Pareto front, a dot a point and the peer's square.
fn draw_points(c: &mut Canvas, axes: &Axes, finite: &[&Point], peer: Option<((f64, f64), &PeerPoint)>) {
    let mut front: Vec<&&Point> = finite.iter().filter(|p| p.pareto).collect();
    front.sort_by(|a, b| a.ms.total_cmp(&b.ms));
    axes.curve(
        c,
        front.iter().map(|p| (p.ms.log10(), p.psnr)),
        Pen::dashed(Rgb::BLACK, 1.5, 6.0, 4.0),
    );
    let more_threads = finite.iter().any(|p| p.threads > 1);
    for p in finite {
        let colour = match (p.per_fragment, more_threads && p.threads == 1) {
            (true, false) => Rgb::BLUE,
            (false, false) => Rgb::ORANGE,
            (true, true) => Rgb(160, 190, 240),
            (false, true) => Rgb(250, 205, 150),
        };
        let at = axes.point(p.ms.log10(), p.psnr);
        if p.samples > 1 {
            c.dot(at, 3.0 + p.samples as f32 / 2.0, Rgb::BLACK);
            c.dot(at, 2.0 + p.samples as f32 / 2.0, Rgb(255, 255, 255));
        }
        c.dot(at, 2.0 + p.supersampling as f32, colour);
        if p.mipmaps {
            c.dot(at, 1.5, Rgb::BLACK);
        }
    }
    if let Some(((x, y), q)) = peer {
        let (px, py) = axes.point(x, y);
        c.fill_rect(px - 5.0, py - 5.0, 10.0, 10.0, Rgb::RED);
        c.text((px + 8.0, py), q.backend, 1, Rgb::RED, Anchor::LEFT);
    }
}

/// The title, the legend and the notes on what the dots' shapes mean.
fn key(c: &mut Canvas, title: &str) {
    c.text((70.0, 14.0), title, 2, Rgb::BLACK, Anchor::TOP_LEFT);
    let entries = [
        ("per vertex", Pen::solid(Rgb::ORANGE, 5.0)),
        ("per fragment", Pen::solid(Rgb::BLUE, 5.0)),
        ("Pareto front", Pen::dashed(Rgb::BLACK, 1.5, 6.0, 4.0)),
        ("wgpu peer (square)", Pen::solid(Rgb::RED, 5.0)),
    ];
    legend(c, (615.0, 50.0), 1, &entries);
    let notes = [
        (130.0, "dot size: supersampling"),
        (144.0, "1, 2 or 4 per side"),
        (164.0, "ringed: MSAA 4 or 8"),
        (178.0, "black centre: mipmapped"),
        (198.0, "pale: one thread"),
    ];
    for (y, note) in notes {
        c.text((615.0, y), note, 1, Rgb::BLACK, Anchor::TOP_LEFT);
    }
}
