"""The gpu renderer's own context, where no window lends one (the command line, the tests,
the reports), made by what the machine has, in this order:

1. "egl": moderngl's standalone EGL context (`backend="egl"`): headless, no display
   needed; Linux with Mesa or a driver that ships libEGL.
2. "standalone": moderngl's default standalone backend for the platform: GLX on Linux and
   the BSDs (it needs an X display), WGL on Windows, CGL on macOS.
3. "window": a hidden pyglet window with an OpenGL 3.3 core context, which moderngl
   detects: where a window can be opened but the standalone backends fail.

    sc = standalone_context()      # or NoContextError: one sentence, for exit 2
    with sc.current(): ...         # ours current for the block, the caller's put back
    sc.describe()                  # "GLX: 4.5 (Core Profile) Mesa ..., llvmpipe ...; EGL
                                   #  refused: libEGL.so.1 not loaded" (--verbose, About)
    sc.release()

moderngl records the first context a process makes as its default, and a later plain
`moderngl.create_context()` (the viewer's, detecting pyglet's context) then takes another
path that fails under EGL; so ours is never left as the default, nor left current in place
of the caller's (`app/gl_current.py`).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import moderngl

from ..contexts import (
    WINDOW_SYSTEM,
    Attempt,
    Chosen,
    display_problem,
    first_working,
    window_problem,
)
from ..gl_current import kept, native

NEED = "an OpenGL 3.3 context"
STANDALONE_LABEL = WINDOW_SYSTEM  # moderngl's default standalone backend is the platform's
# The window system's API where gl_current can keep the caller's context (None: nothing kept)
NATIVE_API = "glx" if WINDOW_SYSTEM == "GLX" else None


@contextlib.contextmanager
def _not_the_default() -> Iterator[None]:
    store = getattr(moderngl, "_store", None)
    previous = getattr(store, "default_context", None)
    try:
        yield
    finally:
        if store is not None and hasattr(store, "default_context"):
            store.default_context = previous


def _egl():
    with kept("egl"), _not_the_default():
        ctx = moderngl.create_context(standalone=True, backend="egl")
        return ctx, "egl", None, native("egl")


def _standalone():
    problem = display_problem()
    if problem:
        raise RuntimeError(problem)
    with kept(NATIVE_API), _not_the_default():
        ctx = moderngl.create_context(standalone=True)
        return ctx, NATIVE_API, None, native(NATIVE_API)


def _window():
    problem = window_problem()
    if problem:
        raise RuntimeError(problem)
    import pyglet  # noqa: PLC0415  (window choice: only where the standalone ways failed)

    if pyglet.options["headless"]:  # pyglet's headless windows are EGL, refused above
        raise RuntimeError("pyglet is headless (EGL) in this process")
    import pyglet.window  # noqa: PLC0415

    before = pyglet.gl.current_context
    config = pyglet.gl.Config(red_size=8, green_size=8, blue_size=8, alpha_size=8,
                              depth_size=0, double_buffer=False, major_version=3,
                              minor_version=3, forward_compatible=True)
    with kept(NATIVE_API), _not_the_default():
        window = pyglet.window.Window(1, 1, visible=False, config=config,
                                      caption="argitasuna gpu")
        try:
            window.switch_to()
            store = getattr(moderngl, "_store", None)
            if store is not None:
                store.default_context = None  # so that create_context detects this one
            ctx = moderngl.create_context()
            ours = native(NATIVE_API)
        except BaseException:
            window.close()
            raise
        finally:
            if before is not None:
                before.set_current()  # pyglet's own notion of the current context too
    return ctx, NATIVE_API, window, ours


def attempts() -> list[Attempt]:
    return [Attempt("egl", "EGL", _egl),
            Attempt("standalone", STANDALONE_LABEL, _standalone),
            Attempt("window", f"hidden window ({STANDALONE_LABEL})", _window)]


class StandaloneContext:
    """A context of the gpu renderer's own, and how it was had."""

    def __init__(self, ctx: moderngl.Context, chosen: Chosen, api: str | None, window=None,
                 ours: int | None = None):
        self.ctx = ctx
        self.chosen = chosen
        self.kind = chosen.kind  # "egl", "standalone" or "window"
        self.api = api  # what gl_current keeps around it
        self._window = window  # the hidden pyglet window whose context this is
        self._ours = ours  # its native handle: never "put back" by gl_current.kept

    def describe(self) -> str:
        info = self.ctx.info
        return (f"{self.chosen.label}: {info.get('GL_VERSION', '?')}, "
                f"{info.get('GL_RENDERER', '?')}{self.chosen.after()}")

    @contextlib.contextmanager
    def current(self) -> Iterator[None]:
        """Ours current for the block, and the one current before put back after it."""
        with kept(self.api, self._ours):
            if self._window is None:
                self.ctx.__enter__()  # make current (its __exit__ would unbind every context)
                yield
                return
            import pyglet.gl  # noqa: PLC0415  (loaded already: this context is a window's)

            before, window = pyglet.gl.current_context, self._window
            window.switch_to()
            try:
                yield
            finally:
                if before is not None and before is not window.context:
                    before.set_current()  # pyglet's window, current again in pyglet's eyes too

    def release(self) -> None:
        """The context (and its window) destroyed while current, the caller's current again
        after it (releasing a GLX context unbinds the thread's)."""
        with self.current():
            self.ctx.release()
            if self._window is not None:
                self._window.close()
        self._window = None


def standalone_context() -> StandaloneContext:
    """The first of EGL, the platform's standalone backend and a hidden window that works;
    NoContextError (app/contexts.py) when none does."""
    chosen, (ctx, api, window, ours) = first_working("gpu", NEED, attempts())
    return StandaloneContext(ctx, chosen, api, window, ours)
