"""Which OpenGL context is current on this thread, and putting it back after ours.

A renderer with a context of its own (the gpu renderer's standalone one, the fixed
renderer's) makes it current around each frame and must leave the caller's context current
after it: the viewer's window, another renderer's. This module reads the thread's current
context through the window-system API that holds it and restores it:

- EGL (`libEGL.so.1`): eglGetCurrent{Display,Surface,Context}, eglMakeCurrent;
- GLX (`libGL.so.1`): glXGetCurrent{Display,Drawable,ReadDrawable,Context},
  glXMakeContextCurrent.

Both are Linux (and BSD) libraries, loaded through ctypes on first use; where one does not
load (no EGL on this machine; Windows and macOS have neither) its helper is None and
nothing is kept for it: ours then stays current after the block (moderngl's own habit),
and each of our renderers makes its own context current before it draws anyway.

    with kept("glx"):          # the block makes a GLX context current
        ...
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import sys
from collections.abc import Iterator

_UNIX = not sys.platform.startswith(("win", "darwin", "cygwin"))


class _Egl:
    EGL_DRAW, EGL_READ = 0x3059, 0x305A

    def __init__(self) -> None:
        lib = ctypes.CDLL("libEGL.so.1")
        for name in ("eglGetCurrentDisplay", "eglGetCurrentContext"):
            getattr(lib, name).restype = ctypes.c_void_p
        lib.eglGetCurrentSurface.restype = ctypes.c_void_p
        lib.eglGetCurrentSurface.argtypes = [ctypes.c_int]
        lib.eglMakeCurrent.restype = ctypes.c_uint
        lib.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
        self.lib = lib

    def current(self) -> tuple:
        lib = self.lib
        return (lib.eglGetCurrentDisplay(), lib.eglGetCurrentSurface(self.EGL_DRAW),
                lib.eglGetCurrentSurface(self.EGL_READ), lib.eglGetCurrentContext())

    def context(self) -> int | None:
        return self.lib.eglGetCurrentContext()

    def make_current(self, previous: tuple) -> None:
        self.lib.eglMakeCurrent(*previous)


class _Glx:
    def __init__(self) -> None:
        lib = ctypes.CDLL("libGL.so.1")
        for name in ("glXGetCurrentDisplay", "glXGetCurrentContext"):
            getattr(lib, name).restype = ctypes.c_void_p
        for name in ("glXGetCurrentDrawable", "glXGetCurrentReadDrawable"):
            getattr(lib, name).restype = ctypes.c_ulong  # XIDs
        lib.glXMakeContextCurrent.restype = ctypes.c_int
        lib.glXMakeContextCurrent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_ulong,
                                              ctypes.c_void_p]
        self.lib = lib

    def current(self) -> tuple:
        lib = self.lib
        return (lib.glXGetCurrentDisplay(), lib.glXGetCurrentDrawable(),
                lib.glXGetCurrentReadDrawable(), lib.glXGetCurrentContext())

    def context(self) -> int | None:
        return self.lib.glXGetCurrentContext()

    def make_current(self, previous: tuple) -> None:
        self.lib.glXMakeContextCurrent(*previous)


@functools.cache
def helper(api: str) -> _Egl | _Glx | None:
    """The helper for "egl" or "glx", or None where its library does not load here."""
    if not _UNIX:
        return None
    try:
        return {"egl": _Egl, "glx": _Glx}[api]()
    except (OSError, AttributeError, KeyError):
        return None


@contextlib.contextmanager
def kept(api: str | None, ours: int | None = None) -> Iterator[None]:
    """The block makes a context of `api` ("egl", "glx") current; the one that was current
    before it on this thread, if it was another, is made current again after it. With none
    before, or no helper for `api`, ours stays current. `ours`: the block's own context
    (its native handle), never made current again by this (it may be destroyed by then)."""
    h = helper(api) if api else None
    previous = h.current() if h else None
    try:
        yield
    finally:
        if h and previous and previous[0] and previous[3] and previous[3] != ours \
                and previous[3] != h.context():
            h.make_current(previous)


def native(api: str | None) -> int | None:
    """The handle of the context current on this thread through `api`, or None."""
    h = helper(api) if api else None
    return h.context() if h else None
