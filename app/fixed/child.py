"""The fixed-function worker process itself: `python -m app.fixed.child`, started by
`worker.Worker` (the parent's side), serves `renderer._Local`'s GL work over its pipes
(`app/process_worker.py`). Kept apart from worker.py so that the renderer, which starts the
worker, and the child, which runs the renderer's GL work, import each other in one direction
only."""

from __future__ import annotations

from ..process_worker import serve
from .renderer import _Local  # importing it loads no OpenGL: _Local() binds PyOpenGL here

if __name__ == "__main__":
    serve(_Local)
