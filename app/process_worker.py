"""A renderer in a process of its own: the fixed-function oracle where our EGL context
cannot be made current here (`fixed/worker.py`), and the viewer's coarse cpu frames, whose
numpy work would otherwise contend with the UI thread for the GIL (`cpu/worker.py`).

    worker = Worker("app.fixed.child", "the fixed-function worker")
    worker.call("start")               # optional: the renderer made (imports done) now
    worker.call("render", scene, size) # -> what the child's renderer returns
    worker.close()                     # the child exits; also done when `worker` is collected

and in the child's module:

    if __name__ == "__main__":
        serve(make_renderer)           # made on the first call, used for every call after

Why not `multiprocessing`: its spawn start re-imports the host's main module in the child,
so a script without an `if __name__ == "__main__"` guard renders again in the child and
dies, and an exception class the child cannot import fails to pickle. Here the child runs
its module and nothing else, and errors come back as (class name, message).

The protocol is pickle over the child's stdin and stdout: one `(method, args)` in, one
`("ok", value)` or `("error", class name, message)` out. The child moves its own stdout to
stderr first, so whatever Mesa or Python prints there cannot corrupt the stream. It exits
when its stdin closes, so it never outlives this process either.
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import weakref
from pathlib import Path


class WorkerError(RuntimeError):
    """The worker process failed, or an exception was raised in it (its class name first).
    `name` and `detail`: the child's exception's class name and message ("" if it died)."""

    def __init__(self, message: str, name: str = "", detail: str = ""):
        super().__init__(message)
        self.name = name
        self.detail = detail


def _package_root() -> str:
    """The folder holding the `app` package, so the child imports this very copy."""
    return str(Path(__file__).resolve().parents[1])


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        try:
            process.stdin.close()  # EOF: the child's loop ends and it exits
            process.wait(timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            process.kill()
            process.wait()
    for stream in (process.stdin, process.stdout):
        if stream is not None and not stream.closed:
            stream.close()


class Worker:
    """One child process (`python -m module`) with one renderer for its lifetime. Calls
    come from one thread at a time."""

    def __init__(self, module: str, what: str, env: dict[str, str | None] | None = None
                 ) -> None:
        self.what = what  # for messages: "the fixed-function worker"
        child_env = dict(os.environ)
        for key, value in (env or {}).items():  # None: not passed on (the child chooses)
            if value is None:
                child_env.pop(key, None)
            else:
                child_env[key] = value
        child_env["PYTHONPATH"] = os.pathsep.join(
            p for p in (_package_root(), child_env.get("PYTHONPATH")) if p
        )
        self.process = subprocess.Popen(
            [sys.executable, "-m", module],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=child_env,
            close_fds=True,
        )
        # Closed when the renderer that owns it is collected, or at interpreter exit.
        self._finalizer = weakref.finalize(self, _stop, self.process)
        self.pid = self.call("pid")

    def call(self, method: str, *args):
        if self.process.poll() is not None:
            raise WorkerError(f"{self.what} has exited ({self.process.returncode})")
        try:
            pickle.dump((method, args), self.process.stdin, protocol=pickle.HIGHEST_PROTOCOL)
            self.process.stdin.flush()
            reply = pickle.load(self.process.stdout)
        except (OSError, EOFError, pickle.UnpicklingError) as error:
            self.close()
            raise WorkerError(f"{self.what} died: {error}") from error
        if reply[0] == "ok":
            return reply[1]
        raise WorkerError(f"{reply[1]}: {reply[2]}", reply[1], reply[2])

    def close(self) -> None:
        self._finalizer()

    @property
    def alive(self) -> bool:
        return self.process.poll() is None


def serve(make) -> None:
    """The child's loop: `make()` builds the renderer on "start" or on the first call other
    than "pid" (after stdout has moved, so that what its imports print goes to stderr)."""
    requests = sys.stdin.buffer
    replies = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # stray prints go to stderr

    renderer = None
    while True:
        try:
            method, args = pickle.load(requests)
        except EOFError:
            return
        try:
            if method == "pid":
                value = os.getpid()
            else:
                if renderer is None:
                    renderer = make()
                # "start": the renderer made now, not in the first frame's time
                value = None if method == "start" else getattr(renderer, method)(*args)
            reply = ("ok", value)
        except Exception as error:  # sent back whole; the worker keeps serving
            reply = ("error", type(error).__name__, str(error))
        pickle.dump(reply, replies, protocol=pickle.HIGHEST_PROTOCOL)
        replies.flush()
