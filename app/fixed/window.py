"""A compatibility-profile context in a hidden pyglet window: the fixed renderer's way to
a context where EGL is refused (`context.py` tries EGL first). The window system is the
platform's own, through pyglet:

- Linux and the BSDs: GLX under an X display (a Wayland session's XWayland too);
  PyOpenGL is bound to "glx" (`binding.choose_platform`; PyOpenGL 4's one Linux platform
  asks GLX and EGL at run time anyway);
- Windows: WGL, PyOpenGL's win32 platform;
- macOS: CGL with the legacy profile (OpenGL 2.1: macOS has no compatibility profile
  beyond it), PyOpenGL's darwin platform.

The window is asked for with no OpenGL version (2.1 on macOS), which gives the driver's
legacy context: Mesa's "4.5 (Compatibility Profile)", macOS's 2.1. Its context shares with
no other, and pyglet's own shader program and projection block are never made in it
(`_HiddenWindow`). It is never shown, and it is made on the main thread only
(`contexts.window_problem`): in the viewer, whose pyglet loop holds the main thread, the
fixed view's frames go to a worker process that makes its own.
Drawing goes to a framebuffer object (`offscreen.py`), as on EGL.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator

from ..contexts import WINDOW_SYSTEM, window_problem
from ..gl_current import kept, native
from .binding import (
    UNIX,
    ContextError,
    PlatformError,
    choose_platform,
    platform_name,
    platform_reaches_window,
)

LABEL = f"hidden window ({WINDOW_SYSTEM})"
NATIVE_API = "glx" if UNIX else None  # what gl_current keeps around ours (None: nothing)

problem = window_problem()
if problem:  # refused before pyglet or OpenGL load: nothing in this process is bound yet
    raise ContextError(problem)
choose_platform()

import OpenGL.platform  # noqa: E402  (PYOPENGL_PLATFORM must be set first)
import pyglet  # noqa: E402
from OpenGL import GL  # noqa: E402

from .offscreen import Offscreen  # noqa: E402  (loads OpenGL.GL)

if pyglet.options["headless"]:  # pyglet's headless windows are EGL: refused before this
    raise ContextError("pyglet is headless (EGL) in this process")
if not platform_reaches_window(OpenGL.platform.PLATFORM):
    raise PlatformError(f"PyOpenGL's platform {platform_name(OpenGL.platform.PLATFORM)!r} "
                        "cannot reach a window's context")

import pyglet.window  # noqa: E402

# No version asked on Linux and Windows: the driver's legacy context, its compatibility
# profile. macOS gives a core profile unless 2.1 is asked for, and then its legacy one.
LEGACY = {"major_version": 2, "minor_version": 1} if sys.platform == "darwin" else {}


class _HiddenWindow(pyglet.window.Window):
    """pyglet's window without its default shader program and projection block: they are
    GLSL 1.50, which macOS's legacy 2.1 context cannot compile, and the fixed function uses
    neither. The handlers that would update them (a resize, a DPI change, should a pyglet
    loop dispatch this window's events) do nothing either."""

    def _create_projection(self) -> None:
        self._viewport = (0, 0, 1, 1)

    def _on_internal_resize(self, width: int, height: int) -> None:
        pass

    def _on_internal_scale(self, scale: float, dpi: int) -> None:
        pass


def _unbind() -> None:
    """No buffer, program or vertex array object bound: glVertexPointer would read our client
    arrays' addresses as offsets into a bound buffer, and draw nothing (pyglet's projection
    block, before _HiddenWindow, was one)."""
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, 0)
    GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, 0)
    GL.glUseProgram(0)
    if bool(GL.glBindVertexArray):  # GL 3.0; macOS's legacy 2.1 has APPLE's instead
        GL.glBindVertexArray(0)


class WindowContext(Offscreen):
    """One compatibility-profile context in a hidden 1x1 window, and an offscreen
    framebuffer sized on demand."""

    label = LABEL

    def __init__(self) -> None:
        self._depth_level = 0
        self._fbo = self._color = self._depth = None
        self.size = None
        before = pyglet.gl.current_context
        template = pyglet.gl.Config(red_size=8, green_size=8, blue_size=8, alpha_size=8,
                                    depth_size=0, double_buffer=False, **LEGACY)
        with kept(NATIVE_API):
            config = pyglet.display.get_display().get_default_screen().get_best_config(template)
            # sharing nothing: a legacy context cannot share with pyglet's core ones (macOS)
            context = config.create_context(None)
            self.window = _HiddenWindow(1, 1, visible=False, context=context,
                                        caption="argitasuna fixed")
            try:
                self.window.switch_to()
                _unbind()
                self._ours = native(NATIVE_API)
                if not OpenGL.platform.PLATFORM.GetCurrentContext():
                    name = platform_name(OpenGL.platform.PLATFORM)
                    raise PlatformError(f"PyOpenGL's platform {name!r} does not see the "
                                        "window's context")
                self._read_info()
            except BaseException:
                self.window.close()
                self.window = None
                raise
            finally:
                if before is not None:
                    before.set_current()

    @contextlib.contextmanager
    def current(self) -> Iterator[WindowContext]:
        """Make this context current for the block; put back the one that was current."""
        if self._depth_level:
            self._depth_level += 1
            try:
                yield self
            finally:
                self._depth_level -= 1
            return
        before = pyglet.gl.current_context
        with kept(NATIVE_API, self._ours):
            self.window.switch_to()
            _unbind()  # whatever was drawn in it meanwhile (nothing of ours binds them)
            self._depth_level = 1
            try:
                yield self
            finally:
                self._depth_level = 0
                if before is not None and before is not self.window.context:
                    before.set_current()  # pyglet's window current in pyglet's eyes too

    def close(self) -> None:
        if self.window is not None:
            with contextlib.suppress(Exception), self.current():
                self._delete_framebuffer()
            self.window.close()
            self.window = None
