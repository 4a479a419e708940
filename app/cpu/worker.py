"""The cpu reference in a process of its own, for the viewer's coarse frames while the
camera orbits: on a thread of the viewer's process, a render of 4 ms took 11 to 57 ms while
the UI thread drew its panels (both hold the GIL for most of their work), and the coarse
image missed its 50 ms. In a process it competes for a core only.

    renderer = ProcessCpuRenderer()     # starts `python -m app.cpu.worker`
    renderer.render(scene, size)        # -> Frame, as CpuRenderer.render (pickled back)
    renderer.close()

The process, its protocol and its lifetime: `app/process_worker.py`. A Scene pickles small
(meshes are named, not carried); the child keeps its own geometry pass and mesh cache.
"""

from __future__ import annotations

from ..core.frame import Frame
from ..core.model import Scene
from ..process_worker import Worker, WorkerError, serve
from .pipeline import CpuRenderer


class ProcessCpuRenderer:
    """CpuRenderer's render() and close(), run by a child process. One that died (killed,
    out of memory) is replaced, and the render it was given is tried again in the new one."""

    def __init__(self) -> None:
        self._worker: Worker | None = None
        self._start()

    def _start(self) -> Worker:
        if self._worker is None or not self._worker.alive:
            self._worker = Worker("app.cpu.worker", "the cpu worker")
            self._worker.call("start")  # numpy and the pipeline imported before a render
        return self._worker

    @property
    def pid(self) -> int | None:
        return None if self._worker is None else self._worker.pid

    def render(self, scene: Scene, size: tuple[int, int] = (512, 512)) -> Frame:
        args = (scene, (int(size[0]), int(size[1])))
        try:
            return self._start().call("render", *args)
        except WorkerError:
            if self._worker is not None and self._worker.alive:
                raise  # the renderer raised: its error, named
            return self._start().call("render", *args)  # it died: once more, in a new one

    def close(self) -> None:
        if self._worker is not None:
            self._worker.close()
            self._worker = None


def _make():
    return CpuRenderer()


if __name__ == "__main__":
    serve(_make)
