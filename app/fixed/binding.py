"""Whether PyOpenGL, as loaded (or as it will load) in this process, can reach EGL.

PyOpenGL 3.1 binds one API for the process's lifetime, chosen by PYOPENGL_PLATFORM when
`OpenGL` is first imported: its platform object is an `EGLPlatform` or a `GLXPlatform`
(module `OpenGL.platform.egl` or `.glx`), and a GLX-bound one cannot drive our context.
PyOpenGL 4 has one `LinuxPlatform` (module `OpenGL.platform.linux`) for every Linux name
(linux, glx, egl, x11, wayland) that loads both APIs and asks each which one holds the
current context, so it reaches EGL whatever PYOPENGL_PLATFORM says.

`egl.FixedContext` confirms it by what the platform does: with our context current, the
platform's own GetCurrentContext must return it. This module only decides, without loading
OpenGL, whether trying in this process is worth it.
"""

from __future__ import annotations

import os
import sys
from importlib import metadata

# The platform modules that can serve an EGL context: 3.1's EGL-only one, 4's run-time one.
EGL_CAPABLE_PLATFORMS = ("egl", "linux")


def platform_name(platform) -> str:
    """ "egl", "glx", "linux", ...: the last part of the platform object's module."""
    return type(platform).__module__.rsplit(".", 1)[-1]


def platform_reaches_egl(platform) -> bool:
    return platform_name(platform) in EGL_CAPABLE_PLATFORMS


def pyopengl_major() -> int:
    try:
        return int(metadata.version("PyOpenGL").split(".", 1)[0])
    except (metadata.PackageNotFoundError, ValueError):
        return 0


def in_process_possible() -> bool:
    """Whether PyOpenGL can be (or already is) bound so that it reaches EGL in this process."""
    if "OpenGL" in sys.modules:
        import OpenGL.platform  # noqa: PLC0415  (already loaded: only looked at)

        return platform_reaches_egl(OpenGL.platform.PLATFORM)
    return os.environ.get("PYOPENGL_PLATFORM", "egl") == "egl" or pyopengl_major() >= 4
