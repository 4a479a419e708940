"""The fixed renderer's compatibility-profile context, by what the machine has, in order:

1. "egl": EGL's surfaceless platform (`egl.py`): headless, Linux with Mesa; tried only
   where libEGL loads (PyOpenGL's EGL module fails without it);
2. "window": a hidden pyglet window (`window.py`): GLX under an X display, WGL on Windows,
   the legacy 2.1 profile on macOS; on the main thread only.

    ctx = shared_context()   # the process's one, made on first use; or NoContextError
    ctx.describe()           # "EGL: 4.5 (Compatibility Profile) Mesa ..., llvmpipe ..."

Either has `current()`, `framebuffer(size)`, `version`, `renderer`, `extensions` and
`close()`. PyOpenGL's platform is chosen before either loads OpenGL
(`binding.choose_platform`).
"""

from __future__ import annotations

from ..contexts import WINDOW_SYSTEM, Attempt, first_working
from .binding import ContextError, choose_platform, egl_loads

NEED = "an OpenGL compatibility-profile context (glLight, glMaterial)"


def _egl():
    if not egl_loads():
        raise ContextError("libEGL.so.1 not loaded")
    choose_platform()
    from . import egl  # noqa: PLC0415  (loads PyOpenGL's EGL: only where libEGL loads)

    return egl.FixedContext()


def _window():
    from . import window  # noqa: PLC0415  (loads pyglet's window system: only if EGL failed)

    return window.WindowContext()


def attempts() -> list[Attempt]:
    return [Attempt("egl", "EGL", _egl),
            Attempt("window", f"hidden window ({WINDOW_SYSTEM})", _window)]


_shared = None


def shared_context():
    """The process's one fixed-function context, made on first use."""
    global _shared
    if _shared is None:
        chosen, ctx = first_working("fixed", NEED, attempts())
        ctx.chosen = chosen
        _shared = ctx
    return _shared
