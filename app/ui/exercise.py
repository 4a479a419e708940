"""Exercise mode: the student's error against the lesson's target, judged off the UI thread.

    checker = ExerciseChecker()
    checker.prepare(lesson)             the target picture rendered now, once
    checker.request(lesson, scene)      judge scene; nothing happens when nothing changed
    checker.poll()                      True when an answer (or a target picture) came in
    checker.status(lesson, scene)       what the lesson panel says: the error, or None
                                        (being computed) when no answer is for this scene
    checker.target(lesson)              the target picture, once it is rendered

One thread of its own. For a lesson it first renders the target picture (once, with the cpu
reference: app/analysis/reference.py keeps it), then judges the newest attempt only with
`exercise_attempt` (the same max abs error as `exercise_error`, plus the picture it judged):
a slider dragged faster than the cpu renders skips the values in between. An answer counts
only for the very scene it was computed from, so "Ondo!" never outlives an edit.

The viewer asks only once its cpu view has caught up with the scene (ViewerApp._render_views):
on two cores the reference view comes first, and a slider being dragged is judged where it
stops rather than at every value on the way.
"""

from __future__ import annotations

import threading
import time
import traceback
from dataclasses import dataclass

import numpy as np

from ..core.model import Scene


def _opaque(rgba8: np.ndarray) -> np.ndarray:
    """A copy with alpha 255: imgui blends an image with its alpha, and the framebuffer's
    alpha after blending (e.g. 0.75) is not what the screen shows (reference.py)."""
    out = np.array(rgba8, dtype=np.uint8, copy=True)
    out[..., 3] = 255
    return out


@dataclass(frozen=True, eq=False)
class Check:
    """One judged attempt: `error` in 1/255 (None when it failed, `failure` says why)."""

    lesson: object
    scene: Scene
    error: float | None
    attempt: np.ndarray | None  # the attempt's picture, opaque RGBA8, the target's size
    failure: str | None
    requested_at: float
    done_at: float

    def matches(self, lesson, scene: Scene) -> bool:
        return self.lesson is lesson and (self.scene is scene or self.scene == scene)


@dataclass(frozen=True)
class ExerciseStatus:
    """What the lesson panel shows for the scene on screen now."""

    tolerance: float
    error: float | None  # None: being computed (no answer for this scene yet)
    failure: str | None = None

    @property
    def computing(self) -> bool:
        return self.error is None and self.failure is None

    @property
    def solved(self) -> bool:
        return self.error is not None and self.error <= self.tolerance


class ExerciseChecker:
    def __init__(self, name: str = "argitasuna-exercise"):
        self._cond = threading.Condition()
        self._want: tuple | None = None  # (lesson, scene, requested_at), newest only
        self._want_target = None  # a lesson whose target picture is wanted
        self._busy = False
        self._closed = False
        self._new = False  # something finished since the last poll
        self._check: Check | None = None  # the newest finished judgement
        self._targets: dict[int, tuple[object, np.ndarray | None, str | None]] = {}
        self._requested: tuple | None = None  # UI thread only: the last (lesson, scene)
        self._prepared = None  # UI thread only: the last lesson prepared
        self.thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self.thread.start()

    # --- the UI thread ---

    def request(self, lesson, scene: Scene) -> None:
        """Judge `scene` against `lesson`'s exercise (no-op without one, or when this pair
        is the last one asked for)."""
        if lesson is None or getattr(lesson, "exercise", None) is None:
            return
        r = self._requested
        if r is not None and r[0] is lesson and (r[1] is scene or r[1] == scene):
            return
        self._requested = (lesson, scene)
        with self._cond:
            if id(lesson) not in self._targets:
                self._want_target = lesson
            self._want = (lesson, scene, time.perf_counter())
            self._cond.notify()

    def prepare(self, lesson) -> None:
        """Render the lesson's target picture now (once), before any attempt is judged."""
        if lesson is None or getattr(lesson, "exercise", None) is None:
            return
        if self._prepared is lesson:
            return
        self._prepared = lesson
        with self._cond:
            if id(lesson) not in self._targets:
                self._want_target = lesson
                self._cond.notify()

    def poll(self) -> bool:
        with self._cond:
            new, self._new = self._new, False
        return new

    @property
    def latest(self) -> Check | None:
        with self._cond:
            return self._check

    def status(self, lesson, scene: Scene) -> ExerciseStatus | None:
        """None without an exercise; else the error for this scene, or None while the
        newest answer is for another one."""
        ex = getattr(lesson, "exercise", None)
        if ex is None:
            return None
        c = self.latest
        if c is not None and c.matches(lesson, scene):
            return ExerciseStatus(float(ex.tolerance), c.error, c.failure)
        return ExerciseStatus(float(ex.tolerance), None)

    def target(self, lesson) -> tuple[np.ndarray | None, str | None] | None:
        """(picture, failure) of the lesson's target once rendered, else None."""
        with self._cond:
            t = self._targets.get(id(lesson))
        if t is None or t[0] is not lesson:
            return None
        return t[1], t[2]

    @property
    def idle(self) -> bool:
        with self._cond:
            return not (self._busy or self._want or self._want_target)

    def close(self, timeout: float = 5.0) -> None:
        with self._cond:
            self._closed = True
            self._cond.notify()
        self.thread.join(timeout)

    # --- the worker thread ---

    def _loop(self) -> None:
        while True:
            with self._cond:
                while not (self._closed or self._want or self._want_target):
                    self._cond.wait()
                if self._closed:
                    return
                self._busy = True
                lesson, want = self._want_target, None
                self._want_target = None
                if lesson is None:
                    want, self._want = self._want, None
            try:
                if lesson is not None:
                    self._render_target(lesson)
                else:
                    self._judge(*want)
            finally:
                with self._cond:
                    self._busy = False

    def _render_target(self, lesson) -> None:
        from ..analysis.reference import exercise_target  # noqa: PLC0415

        picture, failure = None, None
        try:
            picture = _opaque(exercise_target(lesson)[0])
        except Exception as e:  # noqa: BLE001  (the panel says so; the viewer goes on)
            failure = f"{type(e).__name__}: {e}"
            traceback.print_exc()
        with self._cond:
            self._targets[id(lesson)] = (lesson, picture, failure)
            self._new = True

    def _judge(self, lesson, scene: Scene, requested_at: float) -> None:
        from ..analysis.reference import exercise_attempt  # noqa: PLC0415

        error, attempt, failure = None, None, None
        try:
            error, picture = exercise_attempt(lesson, scene)
            error, attempt = float(error), _opaque(picture)
        except Exception as e:  # noqa: BLE001
            failure = f"{type(e).__name__}: {e}"
            traceback.print_exc()
        check = Check(lesson, scene, error, attempt, failure, requested_at, time.perf_counter())
        with self._cond:
            self._check = check
            self._new = True
