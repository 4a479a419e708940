"""The accuracy panel's measurements, in the background: a process of its own that measures
(app/analysis/accuracy.py's Measurer: the exact reference, the gpu and cpu renderers, the
timings) and, in the viewer, a thread that feeds it one point at a time.

    runner = AccuracyRunner(ready=views.ready)
    status = runner.update(scene, size, active)   every frame: cheap, never waits
    runner.poll()                                 True once after something new arrived
    runner.close()

Why a process: the measurements are numpy and llvmpipe work of seconds; on a thread of the
viewer they would hold the GIL against the UI thread (the coarse cpu frame's lesson,
DESIGN.md), and their timings would count the UI's work. The child runs at idle priority
(SCHED_IDLE, else nice 19): it has the cores only while the viewer leaves them free, so a
frame is never slowed by it. And the thread asks for the next point only once no frame has
been drawn for QUIET seconds: while the viewer draws frame after frame (a drag, an
animation, the mouse over a panel) the run waits, so that neither the frames nor the
timings share the cores with the other (llvmpipe's threads use both).

Cancelling: the thread asks for one point at a time, so a scene change takes effect after
the point in flight (its result is kept: it belongs to the old scene's cache). A change
replaces the job at once; the new one starts DEBOUNCE seconds after the last change (a
slider dragged asks for nothing until it rests). Points are cached per family (the scene
without its shading model and tessellations, accuracy.family) and size: a click on a point,
which changes only those, measures nothing new; coming back to a scene shows its points
at once and measures only what was missing.
"""

from __future__ import annotations

import collections
import os
import threading
import time
from dataclasses import dataclass, field

from ..analysis import accuracy
from ..core.model import Scene
from ..process_worker import Worker, WorkerError, serve

DEBOUNCE = 0.4  # seconds of rest after the last scene change before a run starts
QUIET = 0.05  # a point is asked for only when no frame was drawn for this long
CACHED_FAMILIES = 16


@dataclass
class Entry:
    """The points of one family of scenes at one size, as they arrive."""

    family: Scene
    size: tuple[int, int]
    reference: accuracy.ReferenceInfo | None = None
    points: dict = field(default_factory=dict)  # Key -> Point
    error: str | None = None  # the worker failed on this scene: what it said
    seconds: float = 0.0  # measuring time spent on it so far
    first_plot_s: float | None = None  # from the scene on screen to its first point


@dataclass
class Job:
    entry: Entry
    scene: Scene  # a member of the family (what the worker re-tessellates)
    keys: list  # the points still to measure, in order
    start_at: float  # perf_counter: not before (the debounce)
    asked_at: float  # when the scene it is for was put on screen
    current: tuple | None = None  # the point in flight


@dataclass(frozen=True)
class Status:
    """What the panel shows: `state` is "off", "waiting" (the debounce), "starting" (the
    worker process), "reference", "measuring", "done" or "failed"."""

    state: str
    keys: tuple = ()  # the plan of the scene on screen
    own: tuple | None = None  # its own point's key
    points: tuple = ()  # the Points of `keys` measured so far, in plan order
    reference: accuracy.ReferenceInfo | None = None
    current: tuple | None = None  # the point being measured
    error: str | None = None
    first_plot_s: float | None = None  # from the scene on screen to its first point
    labels: dict = field(default_factory=dict)  # resolution -> its label ("48×24")

    @property
    def done(self) -> int:
        return len(self.points)

    @property
    def total(self) -> int:
        return len(self.keys)


OFF = Status("off")


class AccuracyRunner:
    def __init__(self, ready: threading.Event | None = None, debounce: float = DEBOUNCE,
                 quiet: float = QUIET, worker_module: str = "app.ui.accuracy_worker"):
        self.debounce = debounce
        self.quiet = quiet  # (0: whatever the frames do, for tests that drive it alone)
        self._frame_at = 0.0  # perf_counter of the last update(): a frame being drawn
        self.ready = ready  # set when something new arrives: the frame loop draws it
        self._module = worker_module
        self._cond = threading.Condition()
        self._cache: collections.OrderedDict = collections.OrderedDict()
        self._job: Job | None = None
        self._worker: Worker | None = None
        self._thread: threading.Thread | None = None
        self._closed = False
        self._version = 0  # bumped by the thread when a result arrives
        self._polled = 0
        self._shown: tuple | None = None  # (scene, size, active) of the last update
        self._status = OFF
        self._status_version = -1
        self._entry: Entry | None = None  # the scene on screen's
        self._keys: list = []  # its plan
        self._labels: dict = {}  # its tessellations' labels

    # --- the UI thread ---

    def update(self, scene: Scene, size, active: bool, now: float | None = None) -> Status:
        """Once a frame: the scene on screen (and whether the panel is open). A new scene
        replaces the job; nothing here waits for the worker."""
        size = (int(size[0]), int(size[1]))
        self._frame_at = time.perf_counter() if now is None else now
        shown = (scene, size, active)
        if self._shown is None or not (self._shown[0] is scene and self._shown[1:] == shown[1:]):
            self._shown = shown
            self._change(scene, size, active, time.perf_counter() if now is None else now)
            self._status_version = -1
        if self._status_version != self._version:
            self._status_version = self._version
            self._status = self._make_status() if active else OFF
        return self._status

    def _change(self, scene: Scene, size, active: bool, now: float) -> None:
        if not active:
            with self._cond:
                self._job = None
                self._entry = None
            return
        key = (accuracy.family(scene), size)
        keys = accuracy.plan(scene)
        with self._cond:
            entry = self._cache.get(key)
            if entry is None:
                entry = Entry(key[0], size)
                self._cache[key] = entry
                while len(self._cache) > CACHED_FAMILIES:
                    self._cache.popitem(last=False)
            self._cache.move_to_end(key)
            self._entry, self._keys = entry, keys
            self._labels = {res: accuracy.label(scene, res) for res in dict.fromkeys(
                r for _, r in keys)}
            missing = [k for k in keys if k not in entry.points]
            job = self._job
            if job is not None and job.entry is entry:
                job.keys = [k for k in missing if k != job.current]  # the same family: go on
                job.scene = scene
            elif (missing or entry.reference is None) and entry.error is None:
                self._job = Job(entry, scene, missing, now + self.debounce, now)
            else:
                self._job = None  # all cached (or it failed): nothing to measure
            self._cond.notify_all()
        self._start_thread()

    def _make_status(self) -> Status:
        with self._cond:
            entry, keys, job = self._entry, list(self._keys), self._job
            if entry is None:
                return OFF
            points = tuple(entry.points[k] for k in keys if k in entry.points)
            if entry.error is not None:
                state = "failed"
            elif len(points) == len(keys) and entry.reference is not None:
                state = "done"
            elif job is None or job.entry is not entry:
                state = "waiting"
            elif time.perf_counter() < job.start_at:
                state = "waiting"
            elif self._worker is None:
                state = "starting"
            elif entry.reference is None:
                state = "reference"
            else:
                state = "measuring"
            current = job.current if job is not None and job.entry is entry else None
            return Status(state, tuple(keys), keys[0] if keys else None, points,
                          entry.reference, current, entry.error, entry.first_plot_s,
                          self._labels)

    def poll(self) -> bool:
        """True once after the thread brought something new (a redraw is due)."""
        if self._polled != self._version:
            self._polled = self._version
            return True
        return False

    def wait(self, scene: Scene, size, timeout: float = 60.0) -> Status:
        """update() until the run for `scene` is done or failed (tests, scripts)."""
        end = time.perf_counter() + timeout
        while True:
            status = self.update(scene, size, True)
            if status.state in ("done", "failed") or time.perf_counter() > end:
                return status
            time.sleep(0.02)

    @property
    def busy(self) -> bool:
        """A job is waiting or running (for tests and benchmarks)."""
        with self._cond:
            return self._job is not None

    def close(self) -> None:
        """Ends the thread and the worker at once: the point in flight is dropped."""
        with self._cond:
            self._closed = True
            self._job = None
            self._cond.notify_all()
            worker = self._worker
        if worker is not None:
            worker.process.kill()  # our own child: its point is not worth waiting for
            worker.close()
        if self._thread is not None:
            self._thread.join(timeout=10)
        self._worker = None

    # --- the thread ---

    def _start_thread(self) -> None:
        if self._thread is None:
            self._thread = threading.Thread(target=self._loop, daemon=True,
                                            name="argitasuna-accuracy")
            self._thread.start()

    def _bump(self) -> None:
        self._version += 1
        if self.ready is not None:
            self.ready.set()

    def _next(self) -> tuple[Job, object] | None:
        """The job and its next step ("reference" or a point's key), waiting for one."""
        with self._cond:
            while not self._closed:
                job = self._job
                if job is not None:
                    now = time.perf_counter()
                    # the scene at rest, and the viewer drawing no frame: the cores are free
                    wait = max(job.start_at - now, self._frame_at + self.quiet - now)
                    if wait <= 0:
                        if job.entry.reference is None:
                            return job, "reference"
                        if job.keys:
                            job.current = job.keys.pop(0)
                            return job, job.current
                        self._job = None
                        continue
                    self._cond.wait(min(wait, 1.0))
                else:
                    self._cond.wait(1.0)
            return None

    def _loop(self) -> None:
        while True:
            step = self._next()
            if step is None:
                return
            job, what = step
            entry = job.entry
            t0 = time.perf_counter()
            try:
                worker = self._ensure_worker()
                self._bump()  # "starting" becomes "reference" / "measuring"
                if what == "reference":
                    value = worker.call("reference", job.scene, entry.size)
                else:
                    value = worker.call("point", job.scene, entry.size, what)
            except WorkerError as e:
                with self._cond:
                    if self._closed:
                        return
                    entry.error = str(e)
                    if self._job is job:
                        self._job = None
                    if self._worker is not None and not self._worker.alive:
                        self._worker = None  # a new one for the next scene
                self._bump()
                continue
            with self._cond:
                entry.seconds += time.perf_counter() - t0
                if what == "reference":
                    entry.reference = value
                else:
                    entry.points[what] = value  # kept even if the job was replaced meanwhile
                    if job.current == what:
                        job.current = None
                    if entry.first_plot_s is None:
                        entry.first_plot_s = time.perf_counter() - job.asked_at
                if self._job is job and not job.keys and entry.reference is not None \
                        and job.current is None:
                    self._job = None
            self._bump()

    def _ensure_worker(self) -> Worker:
        if self._worker is None or not self._worker.alive:
            worker = Worker(self._module, "the accuracy worker")
            worker.call("start")  # imports, the EGL context: before the first step's time
            self._worker = worker
        return self._worker


# --- the child process --------------------------------------------------------------------------


def idle_priority() -> str:
    """This process (and the threads it makes from now on: llvmpipe's) at idle priority:
    SCHED_IDLE where Linux has it, else nice 19. Returns which. ARGITASUNA_ACCURACY_PRIORITY
    =normal leaves it as it is (benchmarks/bench_viewer.py, to measure what idle spares)."""
    if os.environ.get("ARGITASUNA_ACCURACY_PRIORITY") == "normal":
        return "normal"
    try:
        os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
        return "SCHED_IDLE"
    except (AttributeError, OSError):
        try:
            os.nice(19)
            return "nice 19"
        except OSError:
            return "normal"


class Child:
    """What the worker process serves: one Measurer, its reference and passes kept."""

    def __init__(self) -> None:
        self.priority = idle_priority()  # before llvmpipe starts its threads
        self.measurer = accuracy.Measurer(timing=accuracy.PANEL_TIMING)

    def reference(self, scene: Scene, size) -> accuracy.ReferenceInfo:
        return self.measurer.reference_info(scene, tuple(size))

    def point(self, scene: Scene, size, key) -> accuracy.Point:
        size = tuple(size)
        ref = self.measurer.reference(scene, size)
        return self.measurer.measure(accuracy.with_point(scene, key), size, ref)

    def close(self) -> None:
        self.measurer.close()


if __name__ == "__main__":
    serve(Child)
