"""A headless OpenGL compatibility-profile context on Mesa, through PyOpenGL and EGL: the
fixed renderer's first way to a context (`context.py`; the next is `window.py`). Imported
only where libEGL loads (`binding.egl_loads`): PyOpenGL's EGL module fails without it.

The fixed renderer needs the legacy API (glLight, glMaterial, glFog, ...), which only a
compatibility-profile context has. moderngl gives core profiles, so this module makes its own:

    eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY)
    eglBindAPI(EGL_OPENGL_API); a 1x1 pbuffer; a context with no profile attributes
    -> "4.5 (Compatibility Profile) Mesa"

and draws into a framebuffer object (RGBA8 colour, 24-bit depth) of any size
(`offscreen.py`).

PyOpenGL picks its platform once, when `OpenGL` is first imported, from PYOPENGL_PLATFORM.
Importing this module sets it to "egl" if it is unset, and refuses (PlatformError) when
PyOpenGL is already loaded, or about to be, for a platform that cannot reach EGL
(PyOpenGL 3.1 bound to GLX under a window, say; `binding.py` tells them apart, and PyOpenGL
4's run-time platform reaches both): then the fixed renderer must run in a process of its
own (`app.fixed.renderer` does that).

Other GL contexts in the same process (moderngl's, pyglet's) are left alone:
`FixedContext.current()` makes this context current and puts back the EGL context that was
current before.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
from collections.abc import Iterator

from .binding import (
    ContextError,
    PlatformError,
    platform_name,
    platform_reaches_egl,
    pyopengl_major,
)

EGL_PLATFORM_SURFACELESS_MESA = 0x31DD


def _check_platform() -> None:
    wanted = os.environ.get("PYOPENGL_PLATFORM")
    if "OpenGL" in sys.modules:
        import OpenGL.platform  # noqa: PLC0415  (already loaded; only looked at)

        if not platform_reaches_egl(OpenGL.platform.PLATFORM):
            name = platform_name(OpenGL.platform.PLATFORM)
            raise PlatformError(
                f"PyOpenGL was imported with platform {name!r} (PYOPENGL_PLATFORM={wanted!r}); "
                "the fixed renderer needs one that reaches EGL. Import app.fixed.egl before "
                "anything imports OpenGL, or render with FixedRenderer(isolate=True) (a process "
                "of its own)."
            )
        return
    if wanted is None:
        os.environ["PYOPENGL_PLATFORM"] = "egl"
    elif wanted != "egl" and pyopengl_major() < 4:
        raise PlatformError(
            f"PYOPENGL_PLATFORM={wanted!r}; the fixed renderer needs 'egl'. Unset it, or render "
            "with FixedRenderer(isolate=True) (a process of its own)."
        )


_check_platform()

import OpenGL.platform  # noqa: E402  (PYOPENGL_PLATFORM must be set first)
from OpenGL import EGL  # noqa: E402
from OpenGL.EGL.EXT.platform_base import eglGetPlatformDisplayEXT  # noqa: E402

from .offscreen import Offscreen  # noqa: E402  (loads OpenGL.GL: after the platform, too)


def _egl_error(what: str) -> ContextError:
    return ContextError(f"{what} failed (EGL error 0x{EGL.eglGetError():04x})")


def _attribs(*pairs: int):
    values = [*pairs, EGL.EGL_NONE]
    return (EGL.EGLint * len(values))(*values)


class FixedContext(Offscreen):
    """One compatibility-profile context and an offscreen framebuffer sized on demand."""

    label = "EGL"

    def __init__(self) -> None:
        self.context = self.surface = None
        self._fbo = None
        self._depth_level = 0
        try:
            self._create()
        except BaseException as error:
            self.close()  # a context refused after it was made (not compatibility, not seen)
            if isinstance(error, EGL.EGLError):
                raise ContextError(f"no EGL compatibility-profile context: {error}") from error
            raise

    def _create(self) -> None:
        self.display = eglGetPlatformDisplayEXT(
            EGL_PLATFORM_SURFACELESS_MESA, EGL.EGL_DEFAULT_DISPLAY, None
        )
        if not self.display:
            raise _egl_error("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)")
        major, minor = EGL.EGLint(), EGL.EGLint()
        if not EGL.eglInitialize(self.display, ctypes.pointer(major), ctypes.pointer(minor)):
            raise _egl_error("eglInitialize")
        config = EGL.EGLConfig()
        count = EGL.EGLint()
        wanted = _attribs(
            EGL.EGL_SURFACE_TYPE, EGL.EGL_PBUFFER_BIT,
            EGL.EGL_RED_SIZE, 8, EGL.EGL_GREEN_SIZE, 8, EGL.EGL_BLUE_SIZE, 8,
            EGL.EGL_ALPHA_SIZE, 8, EGL.EGL_DEPTH_SIZE, 24,
            EGL.EGL_RENDERABLE_TYPE, EGL.EGL_OPENGL_BIT,
        )  # fmt: skip
        ok = EGL.eglChooseConfig(
            self.display, wanted, ctypes.pointer(config), 1, ctypes.pointer(count)
        )
        if not ok or count.value < 1:
            raise _egl_error("eglChooseConfig")
        if not EGL.eglBindAPI(EGL.EGL_OPENGL_API):
            raise _egl_error("eglBindAPI(EGL_OPENGL_API)")
        # The pbuffer only gives the context something to be current on; drawing goes
        # to the framebuffer object, whose size is free.
        self.surface = EGL.eglCreatePbufferSurface(
            self.display, config, _attribs(EGL.EGL_WIDTH, 1, EGL.EGL_HEIGHT, 1)
        )
        if not self.surface:
            raise _egl_error("eglCreatePbufferSurface")
        # No profile attributes: Mesa then gives its highest compatibility profile.
        self.context = EGL.eglCreateContext(self.display, config, EGL.EGL_NO_CONTEXT, None)
        if not self.context:
            raise _egl_error("eglCreateContext")
        self.size: tuple[int, int] | None = None
        self._fbo = self._color = self._depth = None
        self._depth_level = 0
        with self.current():
            self._check_platform_sees_it()
            self._read_info()

    def _check_platform_sees_it(self) -> None:
        """PyOpenGL routes GL calls by the context its platform reports as current: it must
        report ours (PyOpenGL 3.1's GLX platform asks only GLX, and would report none)."""
        seen = OpenGL.platform.PLATFORM.GetCurrentContext()
        ours = ctypes.cast(self.context, ctypes.c_void_p).value
        if (ctypes.cast(seen, ctypes.c_void_p).value if seen else None) != ours:
            name = platform_name(OpenGL.platform.PLATFORM)
            raise PlatformError(f"PyOpenGL's platform {name!r} does not see the EGL context")

    @contextlib.contextmanager
    def current(self) -> Iterator[FixedContext]:
        """Make this context current for the block; put back the one that was current."""
        previous = (
            EGL.eglGetCurrentDisplay(),
            EGL.eglGetCurrentSurface(EGL.EGL_DRAW),
            EGL.eglGetCurrentSurface(EGL.EGL_READ),
            EGL.eglGetCurrentContext(),
        )
        api = EGL.eglQueryAPI()
        EGL.eglBindAPI(EGL.EGL_OPENGL_API)
        try:
            ok = EGL.eglMakeCurrent(self.display, self.surface, self.surface, self.context)
        except EGL.EGLError as error:  # PyOpenGL raises where EGL returns EGL_FALSE
            ok, reason = False, error
        else:
            reason = None
        if not ok:
            EGL.eglBindAPI(api)
            raise ContextError(f"eglMakeCurrent failed: {reason or hex(EGL.eglGetError())}")
        self._depth_level += 1
        try:
            yield self
        finally:
            self._depth_level -= 1
            if self._depth_level == 0:
                self._restore(previous)
                EGL.eglBindAPI(api)

    def _restore(self, previous) -> None:
        dpy, draw, read, ctx = previous
        if ctx and dpy:
            try:
                if EGL.eglMakeCurrent(dpy, draw, read, ctx):
                    return
            except EGL.EGLError:
                pass  # e.g. a context its owner destroyed while it was current
        EGL.eglMakeCurrent(self.display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, EGL.EGL_NO_CONTEXT)

    def close(self) -> None:
        """Destroy the context and its surface. The display is not terminated: other
        contexts in this process (moderngl's) may share it."""
        if self.context:
            with contextlib.suppress(Exception), self.current():
                self._delete_framebuffer()
            EGL.eglDestroyContext(self.display, self.context)
            EGL.eglDestroySurface(self.display, self.surface)
            self.context = self.surface = None


__all__ = [
    "ContextError",
    "EGL_PLATFORM_SURFACELESS_MESA",
    "FixedContext",
    "PlatformError",
]
