//! The GL calls a frame needs, as safe operations: programs from GLSL source, uniforms by name,
//! the environment as a cube map, meshes as vertex arrays, the render targets, the two passes'
//! state, draws and read-back. Every GL object made through a [`Gl`] is deleted when it drops,
//! so a frame that fails half-way leaks nothing.
//!
//! All of the crate's GL `unsafe` is here, under one invariant: a [`Gl`] exists only while its
//! context is current on this thread ([`Context::current`]; neither is `Send`), and it passes GL
//! only names it made itself and slices whose lengths it checked against the sizes it gives.

use std::cell::RefCell;
use std::marker::PhantomData;

use glam::{Mat3, Mat4};
use glow::HasContext;

use crate::GlslError;
use crate::context::Context;
use prism::texture::{CubeMap, Face};

/// The GL functions of a current context, and the objects made through them.
pub(crate) struct Gl<'c> {
    gl: &'c glow::Context,
    made: RefCell<Vec<Made>>,
    /// Not `Send`: the context is current on this thread only.
    _thread: PhantomData<*const ()>,
}

/// A GL object to delete when the [`Gl`] drops.
enum Made {
    Program(glow::Program),
    Buffer(glow::Buffer),
    VertexArray(glow::VertexArray),
    Texture(glow::Texture),
    Renderbuffer(glow::Renderbuffer),
    Framebuffer(glow::Framebuffer),
}

/// A uniform's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Uniform {
    Mat4(Mat4),
    Mat3(Mat3),
    Float(f32),
    Int(i32),
    UInt(u32),
}

/// A mesh as a vertex array: `MCVertex` at attribute 0, `MCNormal` at 1, `u32` indices.
pub(crate) struct Mesh {
    vertex_array: glow::VertexArray,
    count: i32,
}

/// The framebuffer object: colour (RGBA8) at attachment 0, coverage (R32UI) at 1, depth 24.
pub(crate) struct Targets {
    framebuffer: glow::Framebuffer,
    width: i32,
    height: i32,
}

/// A draw's fixed-function state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct DrawState {
    /// `glCullFace` mode, or `None` for `glDisable(GL_CULL_FACE)`.
    pub cull: Option<u32>,
    /// `glFrontFace`.
    pub front_face: u32,
    /// `glDepthFunc` and `glDepthMask`, or `None` for `glDisable(GL_DEPTH_TEST)`.
    pub depth: Option<(u32, bool)>,
}

/// The attribute locations every program binds before linking.
pub(crate) const ATTRIBUTES: [(u32, &str); 2] = [(0, "MCVertex"), (1, "MCNormal")];

impl Context {
    /// This context made current, and its GL functions.
    pub(crate) fn current(&self) -> Result<Gl<'_>, GlslError> {
        self.make_current()?;
        Ok(Gl {
            gl: &self.gl,
            made: RefCell::new(Vec::new()),
            _thread: PhantomData,
        })
    }
}

impl Gl<'_> {
    /// `GL_RENDERER` and `GL_VERSION`.
    pub(crate) fn describe(&self) -> String {
        // SAFETY: the module invariant (the context is current); string queries take no pointers.
        let (renderer, version) = unsafe {
            (
                self.gl.get_parameter_string(glow::RENDERER),
                self.gl.get_parameter_string(glow::VERSION),
            )
        };
        format!("{renderer}, OpenGL {version}")
    }

    /// The largest framebuffer side the driver renders (`MAX_RENDERBUFFER_SIZE`, `MAX_VIEWPORT_DIMS`).
    pub(crate) fn max_size(&self) -> u32 {
        let mut viewport = [0; 2];
        // SAFETY: the module invariant; `viewport` holds the two values MAX_VIEWPORT_DIMS writes.
        let renderbuffer = unsafe {
            self.gl.get_parameter_i32_slice(glow::MAX_VIEWPORT_DIMS, &mut viewport);
            self.gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE)
        };
        renderbuffer.min(viewport[0]).min(viewport[1]).max(0) as u32
    }

    /// A program linked from `vertex` and `fragment`, with [`ATTRIBUTES`] bound and the
    /// fragment output `output` (if any) at colour number 0; `label` names it in errors.
    pub(crate) fn program(
        &self,
        label: &str,
        vertex: &str,
        fragment: &str,
        output: Option<&str>,
    ) -> Result<glow::Program, GlslError> {
        // SAFETY: the module invariant; the shaders and the program are names made here.
        unsafe {
            let program = self.gl.create_program().map_err(GlslError::Gl)?;
            self.made.borrow_mut().push(Made::Program(program));
            for (stage, source) in [(glow::VERTEX_SHADER, vertex), (glow::FRAGMENT_SHADER, fragment)] {
                let shader = self.gl.create_shader(stage).map_err(GlslError::Gl)?;
                self.gl.shader_source(shader, source);
                self.gl.compile_shader(shader);
                let log = self.gl.get_shader_info_log(shader);
                let compiled = self.gl.get_shader_compile_status(shader);
                if compiled {
                    self.gl.attach_shader(program, shader);
                }
                self.gl.delete_shader(shader);
                if !compiled {
                    let which = if stage == glow::VERTEX_SHADER {
                        "vertex"
                    } else {
                        "fragment"
                    };
                    return Err(GlslError::Shader(format!("{label} ({which}): {}", one_line(&log))));
                }
            }
            for (location, name) in ATTRIBUTES {
                self.gl.bind_attrib_location(program, location, name);
            }
            if let Some(name) = output {
                self.gl.bind_frag_data_location(program, 0, name);
            }
            self.gl.link_program(program);
            if !self.gl.get_program_link_status(program) {
                let log = self.gl.get_program_info_log(program);
                return Err(GlslError::Shader(format!("{label} (link): {}", one_line(&log))));
            }
            Ok(program)
        }
    }

    /// Sets `uniforms` on `program` by name. With `required`, a name the program does not have
    /// (misspelt, or optimised away as unused) is an error; otherwise it is skipped.
    pub(crate) fn set_uniforms(
        &self,
        program: glow::Program,
        uniforms: &[(&str, Uniform)],
        required: bool,
    ) -> Result<(), GlslError> {
        // SAFETY: the module invariant; `program` was made here, each matrix slice holds the
        // 16 or 9 floats its call reads.
        unsafe {
            self.gl.use_program(Some(program));
            for (name, value) in uniforms {
                let Some(at) = self.gl.get_uniform_location(program, name) else {
                    if required {
                        return Err(GlslError::Shader(format!("the program has no active uniform {name}")));
                    }
                    continue;
                };
                match value {
                    Uniform::Mat4(m) => self.gl.uniform_matrix_4_f32_slice(Some(&at), false, &m.to_cols_array()),
                    Uniform::Mat3(m) => self.gl.uniform_matrix_3_f32_slice(Some(&at), false, &m.to_cols_array()),
                    Uniform::Float(x) => self.gl.uniform_1_f32(Some(&at), *x),
                    Uniform::Int(x) => self.gl.uniform_1_i32(Some(&at), *x),
                    Uniform::UInt(x) => self.gl.uniform_1_u32(Some(&at), *x),
                }
            }
        }
        Ok(())
    }

    /// `env` as a cube map on texture unit 0, faces in GL order, each uploaded top row first
    /// (row 0 at `t = 0`); `LINEAR` or `NEAREST`, `CLAMP_TO_EDGE`, one level; and
    /// `TEXTURE_CUBE_MAP_SEAMLESS` enabled or disabled.
    pub(crate) fn cube_map(&self, env: &CubeMap, linear: bool, seamless: bool) -> Result<(), GlslError> {
        let size = env.size() as i32;
        let filter = if linear { glow::LINEAR } else { glow::NEAREST } as i32;
        // SAFETY: the module invariant; each face slice is `size² · 4` bytes (CubeMap's
        // layout), what an RGBA8 `size × size` upload with unpack alignment 1 reads.
        unsafe {
            let texture = self.gl.create_texture().map_err(GlslError::Gl)?;
            self.made.borrow_mut().push(Made::Texture(texture));
            self.gl.active_texture(glow::TEXTURE0);
            self.gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(texture));
            self.gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            for face in Face::ALL {
                let data = env.face_rgba8(face);
                if data.len() != (size * size * 4) as usize {
                    return Err(GlslError::Gl(format!("face {face:?} is not {size}² RGBA8 texels")));
                }
                self.gl.tex_image_2d(
                    glow::TEXTURE_CUBE_MAP_POSITIVE_X + face.index() as u32,
                    0,
                    glow::RGBA8 as i32,
                    size,
                    size,
                    0,
                    glow::RGBA,
                    glow::UNSIGNED_BYTE,
                    glow::PixelUnpackData::Slice(Some(data)),
                );
            }
            let target = glow::TEXTURE_CUBE_MAP;
            self.gl.tex_parameter_i32(target, glow::TEXTURE_MIN_FILTER, filter);
            self.gl.tex_parameter_i32(target, glow::TEXTURE_MAG_FILTER, filter);
            for wrap in [glow::TEXTURE_WRAP_S, glow::TEXTURE_WRAP_T, glow::TEXTURE_WRAP_R] {
                self.gl.tex_parameter_i32(target, wrap, glow::CLAMP_TO_EDGE as i32);
            }
            self.gl.tex_parameter_i32(target, glow::TEXTURE_BASE_LEVEL, 0);
            self.gl.tex_parameter_i32(target, glow::TEXTURE_MAX_LEVEL, 0);
            if seamless {
                self.gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
            } else {
                self.gl.disable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
            }
        }
        Ok(())
    }

    /// A vertex array of `positions` (attribute 0), `normals` (attribute 1, left disabled
    /// when empty) and `indices`.
    pub(crate) fn mesh(
        &self,
        positions: &[[f32; 3]],
        normals: &[[f32; 3]],
        indices: &[u32],
    ) -> Result<Mesh, GlslError> {
        let count = i32::try_from(indices.len()).map_err(|_| GlslError::Gl("too many indices".into()))?;
        // SAFETY: the module invariant; each buffer is uploaded from a whole slice, and the
        // attribute pointers read 3 floats per vertex at offset 0 of their own buffer.
        unsafe {
            let vertex_array = self.gl.create_vertex_array().map_err(GlslError::Gl)?;
            self.made.borrow_mut().push(Made::VertexArray(vertex_array));
            self.gl.bind_vertex_array(Some(vertex_array));
            for (location, data) in [(0, positions), (1, normals)] {
                if data.is_empty() {
                    continue;
                }
                let buffer = self.buffer(glow::ARRAY_BUFFER, data.as_flattened())?;
                self.gl.bind_buffer(glow::ARRAY_BUFFER, Some(buffer));
                self.gl
                    .vertex_attrib_pointer_f32(location, 3, glow::FLOAT, false, 12, 0);
                self.gl.enable_vertex_attrib_array(location);
            }
            let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_ne_bytes()).collect();
            self.buffer_bytes(glow::ELEMENT_ARRAY_BUFFER, &bytes)?;
            self.gl.bind_vertex_array(None);
            Ok(Mesh { vertex_array, count })
        }
    }

    /// A buffer bound to `target` holding `data`.
    fn buffer(&self, target: u32, data: &[f32]) -> Result<glow::Buffer, GlslError> {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_ne_bytes()).collect();
        self.buffer_bytes(target, &bytes)
    }

    /// A buffer bound to `target` holding `bytes`.
    fn buffer_bytes(&self, target: u32, bytes: &[u8]) -> Result<glow::Buffer, GlslError> {
        // SAFETY: the module invariant; the upload reads the whole of `bytes`.
        unsafe {
            let buffer = self.gl.create_buffer().map_err(GlslError::Gl)?;
            self.made.borrow_mut().push(Made::Buffer(buffer));
            self.gl.bind_buffer(target, Some(buffer));
            self.gl.buffer_data_u8_slice(target, bytes, glow::STATIC_DRAW);
            Ok(buffer)
        }
    }

    /// The framebuffer object of `width × height`, complete, bound, with the viewport on it.
    pub(crate) fn targets(&self, width: u32, height: u32) -> Result<Targets, GlslError> {
        let (w, h) = (width as i32, height as i32);
        // SAFETY: the module invariant; the renderbuffers and framebuffer are names made here.
        unsafe {
            let framebuffer = self.gl.create_framebuffer().map_err(GlslError::Gl)?;
            self.made.borrow_mut().push(Made::Framebuffer(framebuffer));
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, Some(framebuffer));
            for (attachment, format) in [
                (glow::COLOR_ATTACHMENT0, glow::RGBA8),
                (glow::COLOR_ATTACHMENT1, glow::R32UI),
                (glow::DEPTH_ATTACHMENT, glow::DEPTH_COMPONENT24),
            ] {
                let rb = self.gl.create_renderbuffer().map_err(GlslError::Gl)?;
                self.made.borrow_mut().push(Made::Renderbuffer(rb));
                self.gl.bind_renderbuffer(glow::RENDERBUFFER, Some(rb));
                self.gl.renderbuffer_storage(glow::RENDERBUFFER, format, w, h);
                self.gl
                    .framebuffer_renderbuffer(glow::FRAMEBUFFER, attachment, glow::RENDERBUFFER, Some(rb));
            }
            let status = self.gl.check_framebuffer_status(glow::FRAMEBUFFER);
            if status != glow::FRAMEBUFFER_COMPLETE {
                return Err(GlslError::Gl(format!(
                    "the {width}×{height} framebuffer (RGBA8, R32UI, DEPTH24) is incomplete: status {status:#x}"
                )));
            }
            self.gl.viewport(0, 0, w, h);
            self.gl.disable(glow::DITHER);
            self.gl.disable(glow::BLEND);
            Ok(Targets {
                framebuffer,
                width: w,
                height: h,
            })
        }
    }

    /// Starts the colour pass: draws go to the RGBA8 attachment, cleared to `clear`, depth to 1.
    pub(crate) fn begin_colour(&self, t: &Targets, clear: [f32; 4]) {
        // SAFETY: the module invariant; `t` was made by this Gl.
        unsafe {
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, Some(t.framebuffer));
            self.gl.draw_buffers(&[glow::COLOR_ATTACHMENT0]);
            self.gl.depth_mask(true);
            self.gl.clear_color(clear[0], clear[1], clear[2], clear[3]);
            self.gl.clear_depth_f32(1.0);
            self.gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
    }

    /// Starts the coverage pass: fragment output 0 goes to the R32UI attachment, cleared to 0
    /// (no object), depth cleared to 1 again.
    pub(crate) fn begin_coverage(&self, t: &Targets) {
        // SAFETY: the module invariant; the clear value is the 4 components glClearBufferuiv reads.
        unsafe {
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, Some(t.framebuffer));
            self.gl.draw_buffers(&[glow::COLOR_ATTACHMENT1]);
            self.gl.clear_buffer_u32_slice(glow::COLOR, 0, &[0; 4]);
            self.gl.depth_mask(true);
            self.gl.clear_depth_f32(1.0);
            self.gl.clear(glow::DEPTH_BUFFER_BIT);
        }
    }

    /// Draws `mesh` with `program` (its uniforms set) under `state`.
    pub(crate) fn draw(&self, program: glow::Program, mesh: &Mesh, state: &DrawState) {
        // SAFETY: the module invariant; the element buffer of `mesh` holds `count` u32 indices.
        unsafe {
            match state.cull {
                Some(mode) => {
                    self.gl.enable(glow::CULL_FACE);
                    self.gl.cull_face(mode);
                }
                None => self.gl.disable(glow::CULL_FACE),
            }
            self.gl.front_face(state.front_face);
            match state.depth {
                Some((func, write)) => {
                    self.gl.enable(glow::DEPTH_TEST);
                    self.gl.depth_func(func);
                    self.gl.depth_mask(write);
                }
                None => self.gl.disable(glow::DEPTH_TEST),
            }
            self.gl.use_program(Some(program));
            self.gl.bind_vertex_array(Some(mesh.vertex_array));
            self.gl
                .draw_elements(glow::TRIANGLES, mesh.count, glow::UNSIGNED_INT, 0);
            self.gl.bind_vertex_array(None);
        }
    }

    /// The RGBA8 attachment, top row first.
    pub(crate) fn read_colour(&self, t: &Targets) -> Vec<u8> {
        let data = self.read(t, glow::COLOR_ATTACHMENT0, glow::RGBA, glow::UNSIGNED_BYTE);
        flip_rows(&data, t.width as usize * 4)
    }

    /// The R32UI attachment, top row first.
    pub(crate) fn read_coverage(&self, t: &Targets) -> Vec<u32> {
        let data = self.read(t, glow::COLOR_ATTACHMENT1, glow::RED_INTEGER, glow::UNSIGNED_INT);
        flip_rows(&data, t.width as usize * 4)
            .chunks_exact(4)
            .map(|b| u32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect()
    }

    /// `attachment` read whole, 4 bytes a pixel (`format`, `ty`), bottom row first.
    fn read(&self, t: &Targets, attachment: u32, format: u32, ty: u32) -> Vec<u8> {
        let mut out = vec![0u8; t.width as usize * t.height as usize * 4];
        // SAFETY: the module invariant; `out` holds width·height pixels of 4 bytes, rows packed
        // at alignment 4 (a multiple of 4 bytes each), what glReadPixels writes for a format
        // and type of 4 bytes a pixel, which both callers pass.
        unsafe {
            self.gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(t.framebuffer));
            self.gl.read_buffer(attachment);
            self.gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
            self.gl.read_pixels(
                0,
                0,
                t.width,
                t.height,
                format,
                ty,
                glow::PixelPackData::Slice(Some(&mut out)),
            );
        }
        out
    }

    /// The first GL error since the last call, if any, as an error naming `what`.
    pub(crate) fn check(&self, what: &str) -> Result<(), GlslError> {
        // SAFETY: the module invariant; glGetError takes nothing.
        let error = unsafe { self.gl.get_error() };
        if error == glow::NO_ERROR {
            Ok(())
        } else {
            Err(GlslError::Gl(format!("{what}: GL error {error:#06x}")))
        }
    }
}

impl Drop for Gl<'_> {
    /// Deletes every object made through this `Gl` and unbinds the framebuffer.
    fn drop(&mut self) {
        // SAFETY: the module invariant (the context is still current: the Gl borrows it); each
        // name was made by this Gl and is deleted once.
        unsafe {
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            for made in self.made.get_mut().drain(..) {
                match made {
                    Made::Program(p) => self.gl.delete_program(p),
                    Made::Buffer(b) => self.gl.delete_buffer(b),
                    Made::VertexArray(v) => self.gl.delete_vertex_array(v),
                    Made::Texture(t) => self.gl.delete_texture(t),
                    Made::Renderbuffer(r) => self.gl.delete_renderbuffer(r),
                    Made::Framebuffer(f) => self.gl.delete_framebuffer(f),
                }
            }
        }
    }
}

/// `data` (rows of `row_bytes`, bottom row first, as GL reads them) top row first.
fn flip_rows(data: &[u8], row_bytes: usize) -> Vec<u8> {
    data.chunks_exact(row_bytes).rev().flatten().copied().collect()
}

/// A driver's info log on one line.
fn one_line(log: &str) -> String {
    log.split_whitespace().collect::<Vec<_>>().join(" ")
}
