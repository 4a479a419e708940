"""The outside oracle: a Scene drawn by Mesa's own OpenGL fixed-function pipeline.

    FixedRenderer().render(scene, size=(w, h)) -> Frame
    FixedRenderer().time_frame(scene, size, repeats) -> median seconds of draw + glFinish

The calls come from `glcode.build_calls`, the list the GL code panel prints: this module
executes it with PyOpenGL on a compatibility-profile context (`context.py`: EGL's, else a
hidden window's), drawing each mesh with vertex arrays and glDrawElements, and reads back
colour and depth.

Where the GL work runs (`isolate`):
- False: in this process. The context's `current()` makes it current around each render
  and puts the previous one back, so a moderngl (or pyglet) context in the same process
  keeps working.
- True: in a process of its own (`worker.py`) that keeps one context for its lifetime (a
  Scene and a Frame pickle: frozen dataclasses and numpy arrays). It is started on first
  use, reused for every frame, and ends with `close()`, with the renderer, or with us.
- None (default): in this process when it can be, else in the worker: when PyOpenGL
  cannot reach our context here (`binding.py`: PyOpenGL 3.1 bound to GLX while EGL is the
  way), our context cannot be made current (glvnd refuses EGL while a GLX context is current
  on the thread), or only a hidden window would do and this is not the main thread (the
  viewer's fixed view).

Where no context can be had at all, NoContextError (app/contexts.py) says so in one line,
and the renderer keeps saying it without trying again.

Importing this module loads no OpenGL; the viewer can import it freely.
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from ..contexts import NoContextError
from ..core.frame import Frame, rows_from_gl
from ..core.mesh import build_mesh
from ..core.model import Scene
from .binding import ContextError, PlatformError, in_process_possible
from .glcode import E, MeshRef, build_calls
from .worker import Worker, WorkerError

Size = tuple[int, int]


# Enums of extensions PyOpenGL keeps out of OpenGL.GL (GL_NV_fog_distance)
_EXTENSION_ENUMS = {
    "GL_FOG_DISTANCE_MODE_NV": 0x855A,
    "GL_EYE_RADIAL_NV": 0x855B,
    "GL_EYE_PLANE_ABSOLUTE_NV": 0x855C,
}


class _Local:
    """The GL work itself, in whichever process runs it."""

    def __init__(self) -> None:
        from .context import shared_context  # noqa: PLC0415  (chooses PyOpenGL's platform)

        self.ctx = shared_context()
        from OpenGL import GL  # noqa: PLC0415  (after the context chose the platform)

        self.GL = GL
        self.radial_fog = "GL_NV_fog_distance" in self.ctx.extensions
        self._arrays: dict[MeshRef, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    # -- executing the call list --

    def _enum(self, name: str) -> int:
        value = 0
        for part in name.split("|"):
            enum = getattr(self.GL, part, None)  # GL_ZERO is 0: test for None, not falsity
            value |= int(_EXTENSION_ENUMS[part] if enum is None else enum)
        return value

    def _arg(self, arg):
        if isinstance(arg, E):
            return self._enum(arg)
        if isinstance(arg, bool):
            return self.GL.GL_TRUE if arg else self.GL.GL_FALSE
        if isinstance(arg, tuple):
            return np.asarray(arg, dtype=np.float32)
        if isinstance(arg, np.ndarray):  # a 4x4 matrix; GL reads it column by column
            return np.ascontiguousarray(arg.T, dtype=np.float64).reshape(16)
        return arg

    def _mesh_arrays(self, ref: MeshRef):
        arrays = self._arrays.get(ref)
        if arrays is None:
            mesh = build_mesh(ref.name, ref.params, smooth=ref.smooth)
            arrays = (
                np.ascontiguousarray(mesh.positions, dtype=np.float32),
                np.ascontiguousarray(mesh.normals, dtype=np.float32),
                np.ascontiguousarray(mesh.triangles, dtype=np.uint32).reshape(-1),
            )
            if len(self._arrays) > 32:
                self._arrays.clear()
            self._arrays[ref] = arrays
        return arrays

    def _draw(self, ref: MeshRef) -> None:
        GL = self.GL
        positions, normals, indices = self._mesh_arrays(ref)
        GL.glEnableClientState(GL.GL_VERTEX_ARRAY)
        GL.glEnableClientState(GL.GL_NORMAL_ARRAY)
        GL.glVertexPointer(3, GL.GL_FLOAT, 0, positions)
        GL.glNormalPointer(GL.GL_FLOAT, 0, normals)
        GL.glDrawElements(GL.GL_TRIANGLES, len(indices), GL.GL_UNSIGNED_INT, indices)
        GL.glDisableClientState(GL.GL_NORMAL_ARRAY)
        GL.glDisableClientState(GL.GL_VERTEX_ARRAY)

    def _execute(self, calls) -> None:
        GL = self.GL
        for call in calls:
            if not call.run:
                continue
            if call.name == "glDrawElements":
                self._draw(call.args[-1])
                continue
            getattr(GL, call.name)(*(self._arg(a) for a in call.args))

    # -- one frame --

    def _draw_frame(self, calls) -> float:
        start = time.perf_counter()
        self._execute(calls)
        self.GL.glFinish()
        return time.perf_counter() - start

    def render(self, scene: Scene, size: Size) -> Frame:
        GL = self.GL
        w, h = size
        call_list = build_calls(scene, size, radial_fog=self.radial_fog)
        with self.ctx.current():
            self.ctx.framebuffer((w, h))
            seconds = self._draw_frame(call_list.calls)
            GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
            rgba = GL.glReadPixels(0, 0, w, h, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE)
            depth = GL.glReadPixels(0, 0, w, h, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT)
        rgba8 = rows_from_gl(rgba, w, h)
        depth = rows_from_gl(depth, w, h, 1, np.float32)
        info = dict(call_list.info)
        info.update(
            renderer="fixed",
            gl_version=self.ctx.version,
            gl_renderer=self.ctx.renderer,
            gl_context=self.ctx.describe(),
            pid=os.getpid(),
        )
        return Frame(rgba8=rgba8, depth=depth, seconds=seconds, info=info)

    def describe(self) -> str:
        return self.ctx.describe()

    def time_frame(self, scene: Scene, size: Size, repeats: int) -> float:
        call_list = build_calls(scene, size, radial_fog=self.radial_fog)
        with self.ctx.current():
            self.ctx.framebuffer(tuple(size))
            self._draw_frame(call_list.calls)  # warm-up: Mesa builds the shader for this state
            times = [self._draw_frame(call_list.calls) for _ in range(max(1, repeats))]
        return statistics.median(times)


class FixedRenderer:
    """Mesa's fixed-function pipeline on a Scene. See the module docstring for `isolate`."""

    def __init__(self, isolate: bool | None = None) -> None:
        self.isolate = isolate
        self._local: _Local | None = None
        self._worker: Worker | None = None
        self._refused: NoContextError | None = None  # no context anywhere: said once, kept

    @property
    def mode(self) -> str:
        """ "process" or "worker": where the GL work ran last (or will run)."""
        return "worker" if self._worker is not None or self.isolate else "process"

    @property
    def gl_context(self) -> str:
        """Which context draws, in words, and where (--verbose, the viewer's About); made
        now if it was not yet."""
        where = "a worker process" if self.mode == "worker" else "this process"
        return f"{self._run('describe')}, in {where}"

    def _run(self, method: str, *args):
        if self._refused is not None:
            raise self._refused
        if (
            self._worker is None
            and self.isolate is not True
            and (self.isolate is False or in_process_possible())
        ):
            try:
                if self._local is None:
                    self._local = _Local()
                return getattr(self._local, method)(*args)
            except (ContextError, PlatformError, NoContextError):
                if self.isolate is False:
                    raise
                self._local = None  # fall back to a process of its own
        if self._worker is None or not self._worker.alive:
            self._worker = Worker()
        try:
            return self._worker.call(method, *args)
        except WorkerError as error:
            if error.name != "NoContextError":
                raise
            # the worker, a process with nothing else in it, had no context either
            self._refused = NoContextError(error.detail, "fixed")
            raise self._refused from None

    def render(self, scene: Scene, size: Size = (64, 64)) -> Frame:
        w, h = (int(v) for v in size)
        if w < 1 or h < 1:
            raise ValueError(f"size must be positive, not {size}")
        frame = self._run("render", scene, (w, h))
        frame.info["fixed_mode"] = self.mode
        return frame

    def time_frame(self, scene: Scene, size: Size = (512, 512), repeats: int = 10) -> float:
        """Median wall time of one draw + glFinish, after a warm-up draw (readback excluded)."""
        return self._run("time_frame", scene, (int(size[0]), int(size[1])), int(repeats))

    def close(self) -> None:
        if self._worker is not None:
            self._worker.close()
            self._worker = None


def render(scene: Scene, size: Size = (64, 64)) -> Frame:
    """One-off render with a renderer made for the call (and closed after it)."""
    renderer = FixedRenderer()
    try:
        return renderer.render(scene, size)
    finally:
        renderer.close()


def time_frame(scene: Scene, size: Size = (512, 512), repeats: int = 10) -> float:
    """Median seconds of one draw + glFinish after a warm-up, for benchmarks."""
    renderer = FixedRenderer()
    try:
        return renderer.time_frame(scene, size, repeats)
    finally:
        renderer.close()


__all__ = ["FixedRenderer", "render", "time_frame"]
