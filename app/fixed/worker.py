"""A process of its own for the fixed-function oracle, for hosts that cannot make our
context current (a PyOpenGL bound to GLX only, a GLX context current on the thread, a
thread other than the main one where only a hidden window would do).

    worker = Worker()                  # starts `python -m app.fixed.child`
    worker.call("render", scene, size) # -> what _Local.render returns there
    worker.close()

The process, its protocol and its lifetime: `app/process_worker.py`.
"""

from __future__ import annotations

from ..process_worker import Worker as _Process
from ..process_worker import WorkerError

__all__ = ["Worker", "WorkerError"]


class Worker(_Process):
    """One child process with one fixed-function context for its lifetime."""

    def __init__(self) -> None:
        # PyOpenGL's platform is the child's to choose (binding.choose_platform): EGL where
        # libEGL loads, else the window system's, whatever this process was bound to
        super().__init__("app.fixed.child", "the fixed-function worker",
                         {"PYOPENGL_PLATFORM": None})
