//! # The lecture's figures, computed
//!
//! Each figure is drawn from the same code the shaders run: the angles, reflectances and vectors
//! come from [`prism_shaders::optics`] and the index table [`prism_shaders::materials`], so a
//! figure cannot disagree with a render. Drawing is tiny-skia (paths, strokes, anti-aliasing)
//! with a built-in bitmap font ([`font`]) for the labels, so the images are the same bytes on
//! every machine and need no font files.
//!
//! | figure | module | what it shows |
//! |---|---|---|
//! | `snell` | [`snell`] | incident, reflected and refracted rays at one interface, with their angles; TIR past the critical angle |
//! | `refraction-vector` | [`refraction_vector`] | the slide's construction of `T` from `N`, `L` and `K` |
//! | `fresnel` | [`fresnel`] | `Rs`, `Rp`, `R` against the angle of incidence, Schlick overlaid, its worst error marked |
//! | `critical` | [`critical`] | the critical angle of every material of the table into air |
//! | `cube-faces` | [`cube_faces`] | GL's cube-map face table (§8.13): major axis and the directions of `s` and `t` |
//! | `pipeline` | [`pipeline`] | the pipeline's stages, annotated with one frame's counts |
//!
//! [`key`] frames a false-colour image with its colour bar and swatches (the debug views of
//! `prism render --view`).
//!
//! A [`Figure`] is the image and the numbers it labels ([`Figure::numbers`]), so tests check the
//! labels against the optics module rather than reading pixels.

#![warn(missing_docs)]

pub mod canvas;
pub mod critical;
pub mod cube_faces;
pub mod font;
pub mod fresnel;
pub mod key;
pub mod pipeline;
pub mod plot;
pub mod refraction_vector;
pub mod snell;

use core::fmt;
use core::str::FromStr;

use prism_shaders::materials::{AIR, CROWN_GLASS, Material};

use canvas::Canvas;
pub use pipeline::PipelineCounts;

/// The figures, by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Diagram {
    /// Snell's law at one interface.
    Snell,
    /// The refraction vector's construction.
    RefractionVector,
    /// The Fresnel reflectances and Schlick's approximation.
    Fresnel,
    /// The critical angles of the table.
    Critical,
    /// The cube-map face table.
    CubeFaces,
    /// The pipeline's stages with one frame's counts.
    Pipeline,
}

impl Diagram {
    /// Every figure, in the order of the lecture.
    pub const ALL: [Diagram; 6] = [
        Diagram::Snell,
        Diagram::RefractionVector,
        Diagram::Fresnel,
        Diagram::Critical,
        Diagram::CubeFaces,
        Diagram::Pipeline,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Diagram::Snell => "snell",
            Diagram::RefractionVector => "refraction-vector",
            Diagram::Fresnel => "fresnel",
            Diagram::Critical => "critical",
            Diagram::CubeFaces => "cube-faces",
            Diagram::Pipeline => "pipeline",
        }
    }
}

impl fmt::Display for Diagram {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A figure name that is not one of [`Diagram::ALL`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownDiagram(pub String);

impl fmt::Display for UnknownDiagram {
    /// `unknown diagram "x" (known: snell, refraction-vector, ...)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let known: Vec<&str> = Diagram::ALL.iter().map(|d| d.name()).collect();
        write!(f, "unknown diagram {:?} (known: {})", self.0, known.join(", "))
    }
}

impl std::error::Error for UnknownDiagram {}

impl FromStr for Diagram {
    type Err = UnknownDiagram;

    /// The figure named `s`, ignoring case, `_` for `-`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let wanted = s.trim().to_ascii_lowercase().replace('_', "-");
        Diagram::ALL
            .into_iter()
            .find(|d| d.name() == wanted)
            .ok_or_else(|| UnknownDiagram(s.to_owned()))
    }
}

/// What a figure is drawn for. The defaults are the lecture's: air into crown glass at 40°.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The medium the light comes from (`snell`, `refraction-vector`, `fresnel`).
    pub from: Material,
    /// The medium the light enters (`snell`, `refraction-vector`).
    pub to: Material,
    /// The angle of incidence in degrees, 0 to 90 (`snell`, `refraction-vector`).
    pub angle_deg: f32,
    /// `fresnel`: one material's panel instead of one panel per material of the table.
    pub material: Option<Material>,
    /// `pipeline`: the counts to annotate the stages with.
    pub counts: PipelineCounts,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            from: AIR,
            to: CROWN_GLASS,
            angle_deg: 40.0,
            material: None,
            counts: PipelineCounts::default(),
        }
    }
}

/// A number a figure labels, by what it is.
#[derive(Clone, Debug, PartialEq)]
pub struct Number {
    /// What the number is (`"critical angle: water"`).
    pub name: String,
    /// Its value, in the unit the figure labels it in (degrees for angles).
    pub value: f64,
}

/// The numbers a figure labels, in drawing order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Numbers(pub Vec<Number>);

impl Numbers {
    /// Records a labelled number.
    pub fn record(&mut self, name: impl Into<String>, value: f64) {
        self.0.push(Number {
            name: name.into(),
            value,
        });
    }

    /// The labelled number called `name`, if the figure shows one.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.0.iter().find(|n| n.name == name).map(|n| n.value)
    }
}

/// A drawn figure: the image and the numbers its labels show.
pub struct Figure {
    /// The image.
    pub canvas: Canvas,
    /// The labelled numbers.
    pub numbers: Numbers,
}

impl Figure {
    /// A figure on `canvas` with no numbers yet.
    pub fn new(canvas: Canvas) -> Figure {
        Figure {
            canvas,
            numbers: Numbers::default(),
        }
    }

    /// The labelled number called `name`, if the figure shows one.
    pub fn number(&self, name: &str) -> Option<f64> {
        self.numbers.get(name)
    }
}

/// Draws the figure `diagram` for `options`.
pub fn draw(diagram: Diagram, options: &Options) -> Figure {
    match diagram {
        Diagram::Snell => snell::draw(options.from, options.to, options.angle_deg),
        Diagram::RefractionVector => refraction_vector::draw(options.from, options.to, options.angle_deg),
        Diagram::Fresnel => fresnel::draw(options.from, options.material),
        Diagram::Critical => critical::draw(),
        Diagram::CubeFaces => cube_faces::draw(),
        Diagram::Pipeline => pipeline::draw(&options.counts),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_known() {
        for d in Diagram::ALL {
            assert_eq!(d.name().parse::<Diagram>(), Ok(d));
        }
        assert_eq!("Cube_Faces".parse::<Diagram>(), Ok(Diagram::CubeFaces));
        let err = "prism".parse::<Diagram>().unwrap_err().to_string();
        assert!(err.starts_with("unknown diagram \"prism\""), "{err}");
        assert!(err.contains("refraction-vector") && err.contains("pipeline"), "{err}");
    }
}
