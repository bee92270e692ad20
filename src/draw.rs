//! The draw call as one value: what `glDrawElements(GL_TRIANGLES, …)` draws with the program
//! in use (GL 4.6 §7.3 programs, §10.4 drawing commands).
//!
//! A [`Draw`] holds the vertex attributes, the indices and a [`Program`]: the vertex stage,
//! which maps one vertex's attributes to `gl_Position` and its varyings, and the fragment
//! stage, which maps the interpolated varyings to a colour (or a discard, or a colour and a
//! depth). A pair of closures is a program, so most draws are written in place:
//!
//! ```
//! use glam::Vec4;
//! use prism::{ColorFormat, Draw, Framebuffer, Pipeline, State};
//!
//! let corners = [Vec4::new(-1.0, -1.0, 0.0, 1.0), Vec4::new(3.0, -1.0, 0.0, 1.0), Vec4::new(-1.0, 3.0, 0.0, 1.0)];
//! let mut fb = Framebuffer::new(4, 4, ColorFormat::Rgba8Unorm).unwrap();
//! let draw = Draw::new(&corners, &[0, 1, 2], |p: &Vec4| (*p, ()), |_, _: &()| Vec4::ONE);
//! Pipeline::new().draw(&mut fb, &State::default(), &draw).unwrap();
//! ```

use prism_shaders::lanes::{WIDE, Wide, from_fn4, from_fn8, join4};
use std::marker::PhantomData;

use glam::Vec4;

use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::interpolate::{MAX_COMPONENTS, Varyings};

/// A program: a vertex stage and a fragment stage over vertex attributes of type `A`.
pub trait Program<A>: Sync {
    /// What the vertex stage passes to the fragment stage, interpolated across the triangle.
    type Varyings: Varyings;
    /// What the fragment stage returns: a colour, a discard, or a colour and a depth.
    type Output: FragmentOutput;

    /// The vertex stage: `gl_Position` (clip coordinates) and the varyings of one vertex.
    fn vertex(&self, attributes: &A) -> (Vec4, Self::Varyings);

    /// The vertex stage of eight vertices at once. It must return exactly what eight calls of
    /// [`vertex`](Self::vertex) return, which is what the default does; a program overrides
    /// it with a lane-wide form (the slide shaders' `vertex8`).
    #[inline(always)]
    fn vertex8(&self, attributes: &[A; WIDE]) -> [(Vec4, Self::Varyings); WIDE] {
        from_fn8(|l| self.vertex(&attributes[l]))
    }

    /// The fragment stage: the fragment's output from its window position and varyings.
    fn fragment(&self, fragment: &FragmentIn, varyings: &Self::Varyings) -> Self::Output;

    /// Whether [`fragment4`](Self::fragment4) is a lane-wide form (four fragments a SIMD
    /// operation), so that the fast path gathers fragments into groups of four for it.
    const LANES: bool = false;

    /// Whether the fragment stage reads its built-in inputs ([`FragmentIn`]). A program that
    /// does not (its fragment stages ignore them) may say `false`: the lane path then does not
    /// keep them per waiting fragment, and hands its lane forms placeholder built-ins.
    const BUILT_INS: bool = true;

    /// The fragment stage of four fragments at once. It must return exactly what four calls of
    /// [`fragment`](Self::fragment) return, which is what the default does.
    #[inline(always)]
    fn fragment4(&self, fragments: &[FragmentIn; 4], varyings: [&Self::Varyings; 4]) -> [Self::Output; 4] {
        from_fn4(|l| self.fragment(&fragments[l], varyings[l]))
    }

    /// The fragment stage of eight fragments at once, their varyings component-major:
    /// `varyings[c][l]` is component `c` (in [`Varyings::write_components`] order) of fragment
    /// `l`, for `c` below [`Varyings::COMPONENTS`]. The lane path calls it for a lane-wide
    /// program ([`LANES`](Self::LANES)). It must return exactly what eight calls of
    /// [`fragment`](Self::fragment) return; the default builds each fragment's varyings and
    /// calls [`fragment4`](Self::fragment4) twice.
    #[inline(always)]
    fn fragment8(&self, fragments: &[FragmentIn; WIDE], varyings: &[Wide]) -> [Self::Output; WIDE] {
        by_fours(varyings, |first, v| {
            self.fragment4(&from_fn4(|l| fragments[first + l]), v)
        })
    }

    /// Whether the fragment stage takes derivatives across a 2×2 quad (`dFdx`, `dFdy`, the
    /// level of detail of a mipmapped lookup: GL 4.6 §8.14.1, §15.2.2). Then every path shades
    /// whole quads through [`fragment4`](Self::fragment4), its lanes always one quad in
    /// [`QUAD_ORDER`], helper lanes included: see [`Draw::with_quads`].
    const QUADS: bool = false;

    /// Whether, for a quad program, [`fragment8`](Self::fragment8) is a lane-wide form that
    /// shades two quads at once, lanes 0–3 and 4–7, each in [`QUAD_ORDER`] with its own
    /// derivatives (a mipmapped sampler's eight-lane lookups are two quads' lookups). Then the
    /// fast path shades a tile's quads two at a time. It must return exactly what
    /// [`fragment4`](Self::fragment4) returns on each quad, which the default `fragment8` does.
    const QUAD_PAIRS: bool = false;
}

/// Eight fragments' component-major varyings shaded by a stage four lanes wide: `four` is
/// called on lanes 0 to 3, then 4 to 7, with its group's first lane and varyings (the default
/// [`Program::fragment8`]).
#[inline(always)]
pub fn by_fours<V: Varyings, O>(varyings: &[Wide], mut four: impl FnMut(usize, [&V; 4]) -> [O; 4]) -> [O; WIDE] {
    let v: [V; WIDE] = from_fn8(|l| lane_of(varyings, l));
    let first = four(0, [&v[0], &v[1], &v[2], &v[3]]);
    join4(first, four(4, [&v[4], &v[5], &v[6], &v[7]]))
}

/// Lane `l`'s value of component-major varyings (`varyings[c][l]` is its component `c`).
#[inline(always)]
pub fn lane_of<V: Varyings>(varyings: &[Wide], l: usize) -> V {
    let mut c = [0.0; MAX_COMPONENTS];
    for (c, v) in c.iter_mut().zip(varyings).take(V::COMPONENTS) {
        *c = v[l];
    }
    V::from_components(&c)
}

/// Writes `v` as lane `l` of component-major varyings (`varyings[c][l]` becomes its component
/// `c`): the inverse of [`lane_of`].
#[inline(always)]
pub fn set_lane<V: Varyings>(varyings: &mut [Wide], l: usize, v: &V) {
    let mut c = [0.0; MAX_COMPONENTS];
    v.write_components(&mut c[..V::COMPONENTS]);
    for (lanes, c) in varyings.iter_mut().zip(c).take(V::COMPONENTS) {
        lanes[l] = c;
    }
}

/// The lanes of a quad program's [`Program::fragment4`]: the pixel offsets `(dx, dy)` from the
/// quad's lower-left pixel (window coordinates, `y` up), so that `dFdx = lane 1 − lane 0` and
/// `dFdy = lane 2 − lane 0` (the quad's coarse derivatives).
pub const QUAD_ORDER: [(i32, i32); 4] = [(0, 0), (1, 0), (0, 1), (1, 1)];

/// The program of [`Draw::with_quads`]: a vertex closure and a quad's fragment closure.
#[derive(Clone, Copy, Debug)]
pub struct Quads<VS, FS4>(pub VS, pub FS4);

/// A vertex closure and a quad's fragment closure are a program shaded by quads.
impl<A, V, O, VS, FS4> Program<A> for Quads<VS, FS4>
where
    V: Varyings,
    O: FragmentOutput,
    VS: Fn(&A) -> (Vec4, V) + Sync,
    FS4: Fn(&[FragmentIn; 4], [&V; 4]) -> [O; 4] + Sync,
{
    type Varyings = V;
    type Output = O;
    const LANES: bool = true;
    const QUADS: bool = true;

    #[inline(always)]
    fn vertex(&self, attributes: &A) -> (Vec4, V) {
        (self.0)(attributes)
    }

    /// One fragment alone: a quad of four copies of it, whose derivatives are zero (no
    /// pipeline path calls this for a quad program).
    #[inline(always)]
    fn fragment(&self, fragment: &FragmentIn, varyings: &V) -> O {
        let [first, ..] = (self.1)(&[*fragment; 4], [varyings; 4]);
        first
    }

    #[inline(always)]
    fn fragment4(&self, fragments: &[FragmentIn; 4], varyings: [&V; 4]) -> [O; 4] {
        (self.1)(fragments, varyings)
    }
}

/// A vertex closure and a fragment closure are a program.
impl<A, V, O, VS, FS> Program<A> for (VS, FS)
where
    V: Varyings,
    O: FragmentOutput,
    VS: Fn(&A) -> (Vec4, V) + Sync,
    FS: Fn(&FragmentIn, &V) -> O + Sync,
{
    type Varyings = V;
    type Output = O;

    #[inline(always)]
    fn vertex(&self, attributes: &A) -> (Vec4, V) {
        (self.0)(attributes)
    }

    #[inline(always)]
    fn fragment(&self, fragment: &FragmentIn, varyings: &V) -> O {
        (self.1)(fragment, varyings)
    }
}

/// A vertex closure, a fragment closure and its four-lane form are a program whose fragments
/// the fast path shades four at a time (see [`Draw::with_lanes`]).
impl<A, V, O, VS, FS, FS4> Program<A> for (VS, FS, FS4)
where
    V: Varyings,
    O: FragmentOutput,
    VS: Fn(&A) -> (Vec4, V) + Sync,
    FS: Fn(&FragmentIn, &V) -> O + Sync,
    FS4: Fn(&[FragmentIn; 4], [&V; 4]) -> [O; 4] + Sync,
{
    type Varyings = V;
    type Output = O;
    const LANES: bool = true;

    #[inline(always)]
    fn vertex(&self, attributes: &A) -> (Vec4, V) {
        (self.0)(attributes)
    }

    #[inline(always)]
    fn fragment(&self, fragment: &FragmentIn, varyings: &V) -> O {
        (self.1)(fragment, varyings)
    }

    #[inline(always)]
    fn fragment4(&self, fragments: &[FragmentIn; 4], varyings: [&V; 4]) -> [O; 4] {
        (self.2)(fragments, varyings)
    }
}

/// A draw's program seen as its fragment stage, for the per-pixel paths.
pub(crate) struct FragmentsOf<'p, A, P>(pub &'p P, PhantomData<fn(&A)>);

impl<'p, A, P: Program<A>> FragmentsOf<'p, A, P> {
    /// The fragment stage of `program`.
    pub fn new(program: &'p P) -> Self {
        FragmentsOf(program, PhantomData)
    }
}

impl<A, P: Program<A>> FragmentStage<P::Varyings> for FragmentsOf<'_, A, P> {
    type Output = P::Output;
    const LANES: bool = P::LANES;
    const QUADS: bool = P::QUADS;
    const QUAD_PAIRS: bool = P::QUAD_PAIRS;
    const BUILT_INS: bool = P::BUILT_INS;

    #[inline(always)]
    fn shade(&self, fragment: &FragmentIn, varyings: &P::Varyings) -> P::Output {
        self.0.fragment(fragment, varyings)
    }

    #[inline(always)]
    fn shade4(&self, fragments: &[FragmentIn; 4], varyings: [&P::Varyings; 4]) -> [P::Output; 4] {
        self.0.fragment4(fragments, varyings)
    }

    #[inline(always)]
    fn shade8(&self, fragments: &[FragmentIn; WIDE], varyings: &[Wide]) -> [P::Output; WIDE] {
        self.0.fragment8(fragments, varyings)
    }
}

/// One indexed triangle-list draw: attributes, indices, and the program that shades them.
#[derive(Clone, Copy, Debug)]
pub struct Draw<'a, A, P> {
    /// The vertex attributes, one element per vertex.
    pub vertices: &'a [A],
    /// Three indices a triangle; a trailing one or two are ignored, as in GL.
    pub indices: &'a [u32],
    /// The vertex and fragment stages.
    pub program: P,
}

impl<'a, A, VS, FS> Draw<'a, A, (VS, FS)> {
    /// A draw whose program is a vertex closure and a fragment closure.
    pub fn new<V, O>(vertices: &'a [A], indices: &'a [u32], vertex: VS, fragment: FS) -> Self
    where
        V: Varyings,
        O: FragmentOutput,
        VS: Fn(&A) -> (Vec4, V) + Sync,
        FS: Fn(&FragmentIn, &V) -> O + Sync,
    {
        Draw {
            vertices,
            indices,
            program: (vertex, fragment),
        }
    }
}

/// A program of two trait objects: the vertex stage and the fragment stage ([`Draw::dynamic`]).
pub type DynProgram<'a, A, V, O> = (
    &'a (dyn Fn(&A) -> (Vec4, V) + Sync),
    &'a (dyn Fn(&FragmentIn, &V) -> O + Sync),
);

impl<'a, A, V: Varyings, O: FragmentOutput> Draw<'a, A, DynProgram<'a, A, V, O>> {
    /// [`Draw::new`] with the two closures behind references to trait objects. The pipeline is
    /// generic over its program, so every closure type compiles the stages once more; through
    /// this, draws whose speed does not matter (debug views, traces) compile them once per
    /// attribute, varyings and output type instead, for one indirect call a vertex and a
    /// fragment. The arithmetic, and so the image, is the same.
    pub fn dynamic(
        vertices: &'a [A],
        indices: &'a [u32],
        vertex: &'a (dyn Fn(&A) -> (Vec4, V) + Sync),
        fragment: &'a (dyn Fn(&FragmentIn, &V) -> O + Sync),
    ) -> Self {
        Draw::new(vertices, indices, vertex, fragment)
    }
}

impl<'a, A, VS, FS, FS4> Draw<'a, A, (VS, FS, FS4)> {
    /// A draw whose program is a vertex closure, a fragment closure, and the fragment closure's
    /// four-lane form, which must give the same results as four calls of `fragment`.
    pub fn with_lanes<V, O>(vertices: &'a [A], indices: &'a [u32], vertex: VS, fragment: FS, lanes: FS4) -> Self
    where
        V: Varyings,
        O: FragmentOutput,
        VS: Fn(&A) -> (Vec4, V) + Sync,
        FS: Fn(&FragmentIn, &V) -> O + Sync,
        FS4: Fn(&[FragmentIn; 4], [&V; 4]) -> [O; 4] + Sync,
    {
        Draw {
            vertices,
            indices,
            program: (vertex, fragment, lanes),
        }
    }
}

impl<'a, A, VS, FS4> Draw<'a, A, Quads<VS, FS4>> {
    /// A draw whose fragment stage takes derivatives: `quad` shades one 2×2 quad of pixels, its
    /// lanes in [`QUAD_ORDER`], so that a lookup can take its level of detail from the
    /// differences between lanes, as a GPU does. The pipeline hands it every quad that has at
    /// least one fragment to shade; its other lanes are **helpers** (pixels not covered, or
    /// failing an early depth test), interpolated at their own centres like the rest and
    /// shaded, their results dropped. Multisampled, a quad is still four pixels, each shaded
    /// once for its covered samples.
    pub fn with_quads<V, O>(vertices: &'a [A], indices: &'a [u32], vertex: VS, quad: FS4) -> Self
    where
        V: Varyings,
        O: FragmentOutput,
        VS: Fn(&A) -> (Vec4, V) + Sync,
        FS4: Fn(&[FragmentIn; 4], [&V; 4]) -> [O; 4] + Sync,
    {
        Draw {
            vertices,
            indices,
            program: Quads(vertex, quad),
        }
    }
}

impl<'a, A, P: Program<A>> Draw<'a, A, P> {
    /// A draw with a program of any type.
    pub fn with_program(vertices: &'a [A], indices: &'a [u32], program: P) -> Self {
        Draw {
            vertices,
            indices,
            program,
        }
    }
}
