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

use glam::Vec4;

use crate::fragment::{FragmentIn, FragmentOutput};
use crate::interpolate::Varyings;

/// A program: a vertex stage and a fragment stage over vertex attributes of type `A`.
pub trait Program<A>: Sync {
    /// What the vertex stage passes to the fragment stage, interpolated across the triangle.
    type Varyings: Varyings;
    /// What the fragment stage returns: a colour, a discard, or a colour and a depth.
    type Output: FragmentOutput;

    /// The vertex stage: `gl_Position` (clip coordinates) and the varyings of one vertex.
    fn vertex(&self, attributes: &A) -> (Vec4, Self::Varyings);

    /// The fragment stage: the fragment's output from its window position and varyings.
    fn fragment(&self, fragment: &FragmentIn, varyings: &Self::Varyings) -> Self::Output;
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
