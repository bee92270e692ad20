//! The OpenGL context: libEGL loaded at run time, the surfaceless platform
//! (`EGL_MESA_platform_surfaceless`: no window system, no native display), a desktop OpenGL
//! compatibility-profile context made current without a surface (`EGL_KHR_surfaceless_context`),
//! and glow's function table loaded through `eglGetProcAddress`.
//!
//! On a machine without a GPU the surfaceless platform is Mesa's llvmpipe; with one, the
//! driver of its render node. Every step that fails names itself in the error.

use std::ffi::c_void;

use khronos_egl as egl;

use crate::GlslError;

/// `EGL_PLATFORM_SURFACELESS_MESA` (the constant is not in khronos-egl).
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;

/// The EGL 1.5 entry points, from the libEGL found at run time.
type Egl = egl::DynamicInstance<egl::EGL1_5>;

/// An EGL display and a desktop GL context on it, with glow's function table.
pub(crate) struct Context {
    egl: Egl,
    display: egl::Display,
    context: egl::Context,
    /// The GL functions of `context`.
    pub(crate) gl: glow::Context,
}

impl Context {
    /// Loads libEGL, opens the surfaceless display and a GL compatibility context, and makes it
    /// current on this thread.
    pub(crate) fn new() -> Result<Self, GlslError> {
        // SAFETY: this loads the system's libEGL (glvnd or Mesa) and resolves its EGL 1.5 entry
        // points by name; a library that exports them with other signatures breaks the EGL ABI,
        // which is the contract `load_required` relies on.
        let egl = unsafe { Egl::load_required() }
            .map_err(|e| fail("loading libEGL.so.1 (packages libegl1, libegl-mesa0)", e))?;
        let client = egl
            .query_string(None, egl::EXTENSIONS)
            .map_err(|e| fail("eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS)", e))?;
        require(client, "EGL_MESA_platform_surfaceless", "the EGL client")?;
        // SAFETY: the surfaceless platform takes no native display; EGL_DEFAULT_DISPLAY (null)
        // is the value its extension specifies, and the attribute list is terminated.
        let display =
            unsafe { egl.get_platform_display(PLATFORM_SURFACELESS_MESA, egl::DEFAULT_DISPLAY, &[egl::ATTRIB_NONE]) }
                .map_err(|e| fail("eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)", e))?;
        egl.initialize(display)
            .map_err(|e| fail("eglInitialize on the surfaceless display", e))?;
        let extensions = egl
            .query_string(Some(display), egl::EXTENSIONS)
            .map_err(|e| fail("eglQueryString(EGL_EXTENSIONS)", e))?;
        require(extensions, "EGL_KHR_surfaceless_context", "the surfaceless display")?;
        let context = open_context(&egl, display)?;
        egl.make_current(display, None, None, Some(context))
            .map_err(|e| fail("eglMakeCurrent without a surface", e))?;
        // SAFETY: the context is current on this thread; eglGetProcAddress returns the entry
        // points of its driver, or null for one it lacks, which glow keeps as missing.
        let gl = unsafe {
            glow::Context::from_loader_function(|name| {
                egl.get_proc_address(name)
                    .map_or(std::ptr::null(), |f| f as *const c_void)
            })
        };
        Ok(Context {
            egl,
            display,
            context,
            gl,
        })
    }

    /// Makes this context current on the calling thread (another renderer's may have been).
    pub(crate) fn make_current(&self) -> Result<(), GlslError> {
        self.egl
            .make_current(self.display, None, None, Some(self.context))
            .map_err(|e| fail("eglMakeCurrent", e))
    }
}

impl Drop for Context {
    /// Releases and destroys the context. The display is left initialised: EGL hands every
    /// caller the same surfaceless display, and terminating it would end other renderers' too.
    fn drop(&mut self) {
        let _ = self.egl.make_current(self.display, None, None, None);
        let _ = self.egl.destroy_context(self.display, self.context);
    }
}

/// A desktop OpenGL compatibility-profile context (version 3.2 or later: the driver gives the
/// highest it has) on a config that renders OpenGL; no surface is ever made.
fn open_context(egl: &Egl, display: egl::Display) -> Result<egl::Context, GlslError> {
    egl.bind_api(egl::OPENGL_API)
        .map_err(|e| fail("eglBindAPI(EGL_OPENGL_API)", e))?;
    let config_attributes = [
        egl::SURFACE_TYPE,
        egl::PBUFFER_BIT,
        egl::RENDERABLE_TYPE,
        egl::OPENGL_BIT,
        egl::RED_SIZE,
        8,
        egl::GREEN_SIZE,
        8,
        egl::BLUE_SIZE,
        8,
        egl::ALPHA_SIZE,
        8,
        egl::NONE,
    ];
    let config = egl
        .choose_first_config(display, &config_attributes)
        .map_err(|e| fail("eglChooseConfig", e))?
        .ok_or_else(|| GlslError::Egl("eglChooseConfig: no RGBA8 config renders desktop OpenGL".into()))?;
    let context_attributes = [
        egl::CONTEXT_MAJOR_VERSION,
        3,
        egl::CONTEXT_MINOR_VERSION,
        2,
        egl::CONTEXT_OPENGL_PROFILE_MASK,
        egl::CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
        egl::NONE,
    ];
    egl.create_context(display, config, None, &context_attributes)
        .map_err(|e| fail("eglCreateContext (OpenGL 3.2+ compatibility profile)", e))
}

/// `what` failed with `e`.
fn fail(what: &str, e: impl std::fmt::Display) -> GlslError {
    GlslError::Egl(format!("{what}: {e}"))
}

/// `extension` must be in the space-separated `list` of `whose` extensions.
fn require(list: &std::ffi::CStr, extension: &str, whose: &str) -> Result<(), GlslError> {
    let list = list.to_string_lossy();
    if list.split_ascii_whitespace().any(|e| e == extension) {
        Ok(())
    } else {
        Err(GlslError::Egl(format!("{whose} lacks {extension}")))
    }
}
