"""Whether PyOpenGL, as loaded (or as it will load) in this process, can reach EGL.

PyOpenGL 3.1 binds one API for the process's lifetime, chosen by PYOPENGL_PLATFORM when
`OpenGL` is first imported: its platform object is an `EGLPlatform` or a `GLXPlatform`
(module `OpenGL.platform.egl` or `.glx`), and a GLX-bound one cannot drive our context.
PyOpenGL 4 has one `LinuxPlatform` (module `OpenGL.platform.linux`) for every Linux name
(linux, glx, egl, x11, wayland) that loads both APIs and asks each which one holds the
current context, so it reaches EGL whatever PYOPENGL_PLATFORM says.

`egl.FixedContext` and `window.WindowContext` confirm it by what the platform does: with
our context current, the platform's own GetCurrentContext must return it. This module only
decides, without loading OpenGL, whether trying in this process is worth it, and which
platform PyOpenGL is to load where nobody chose (`choose_platform`): "egl" where libEGL
loads, else the window system's ("glx" on Linux and the BSDs; Windows and macOS have one
platform each, win32 and darwin, which PyOpenGL picks itself).
"""

from __future__ import annotations

import ctypes
import functools
import os
import sys
from importlib import metadata

from ..contexts import window_problem

UNIX = not sys.platform.startswith(("win", "darwin", "cygwin"))  # X11 and perhaps EGL


class PlatformError(RuntimeError):
    """PyOpenGL is (or will be) bound to a platform that cannot reach our context."""


class ContextError(RuntimeError):
    """Our compatibility-profile context could not be made, or made current."""

# The platform modules that can serve an EGL context: 3.1's EGL-only one, 4's run-time one.
EGL_CAPABLE_PLATFORMS = ("egl", "linux")


def platform_name(platform) -> str:
    """ "egl", "glx", "linux", ...: the last part of the platform object's module."""
    return type(platform).__module__.rsplit(".", 1)[-1]


def platform_reaches_egl(platform) -> bool:
    return platform_name(platform) in EGL_CAPABLE_PLATFORMS


# The platform modules that can serve a window's context: GLX (3.1's glx, 4's linux), and
# the one platform of Windows and of macOS.
WINDOW_CAPABLE_PLATFORMS = ("glx", "linux", "win32", "darwin")


def platform_reaches_window(platform) -> bool:
    return platform_name(platform) in WINDOW_CAPABLE_PLATFORMS


@functools.cache
def egl_loads() -> bool:
    """Whether the dynamic loader takes libEGL here (Linux and the BSDs with an EGL driver;
    never on Windows or macOS, where PyOpenGL has no EGL platform)."""
    if not UNIX:
        return False
    try:
        ctypes.CDLL("libEGL.so.1")
    except OSError:
        return False
    return True


def choose_platform() -> str | None:
    """Set PYOPENGL_PLATFORM before OpenGL loads, where nobody chose: "egl" where libEGL
    loads, "glx" elsewhere on Linux and the BSDs. What it is (None: PyOpenGL's own pick)."""
    if "OpenGL" not in sys.modules and "PYOPENGL_PLATFORM" not in os.environ and UNIX:
        os.environ["PYOPENGL_PLATFORM"] = "egl" if egl_loads() else "glx"
    return os.environ.get("PYOPENGL_PLATFORM")


def pyopengl_major() -> int:
    try:
        return int(metadata.version("PyOpenGL").split(".", 1)[0])
    except (metadata.PackageNotFoundError, ValueError):
        return 0


def _egl_possible() -> bool:
    if not egl_loads():
        return False
    if "OpenGL" in sys.modules:
        import OpenGL.platform  # noqa: PLC0415  (already loaded: only looked at)

        return platform_reaches_egl(OpenGL.platform.PLATFORM)
    return os.environ.get("PYOPENGL_PLATFORM", "egl") == "egl" or pyopengl_major() >= 4


def _window_possible() -> bool:
    if window_problem() is not None:
        return False
    if "OpenGL" in sys.modules:
        import OpenGL.platform  # noqa: PLC0415  (already loaded: only looked at)

        return platform_reaches_window(OpenGL.platform.PLATFORM)
    return os.environ.get("PYOPENGL_PLATFORM", "glx") != "egl" or pyopengl_major() >= 4


def in_process_possible() -> bool:
    """Whether PyOpenGL can be (or already is) bound so that it reaches one of our contexts
    in this process: EGL's, or a hidden window's (on the main thread only)."""
    return _egl_possible() or _window_possible()
