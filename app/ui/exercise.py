"""The lesson panel's exercise box, off the UI thread: what it renders and judges, and the
student's progress.

    box = ExerciseBox(ctx, retired)     one per viewer; textures of its own
    box.current(lesson)                 the exercise shown (its number remembered per lesson)
    box.on_scene(lesson, scene)         a match: judge this scene (the newest only)
    box.poll()                          finished work into textures; True: redraw
    box.match_verdict(lesson, scene)    the Verdict for exactly this scene, or None
    box.answer(ex, text)                a predict's number(s) or a choose's option
    box.record(ex, which, x, y)         a pixel record of the target or the exercise's scene
    box.next_hint(ex), box.reveal(ex)   staged hints; the lecturer's solution
    box.progress                        solved, hints used, revealed: per student, saved

One thread does the work, newest request of each kind first in this order: a pixel record
for the mouse, a picture, a predict's answer, a match's judgement. An answer counts only
for the very scene or text it was computed from, so "Ondo!" never outlives an edit. A
match is judged once the cpu view has caught up with the scene (ViewSet.render): on two
cores the view comes first, and a slider being dragged is judged where it stops.

Progress lives in `$XDG_CONFIG_HOME/argitasuna/exercises.toml` (beside viewer.toml), written
whole or not at all (app/core/output.py) each time it changes; a broken file is reported in
one line and set aside, never fatal.
"""

from __future__ import annotations

import threading
import time
import tomllib
import traceback
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..analysis import exercises as judge
from ..analysis.metrics import colormap
from ..core.exercise import AnswerError, parse_numbers
from ..core.lesson import toml_key
from ..core.model import Scene
from ..core.output import atomic_write_text
from .config import config_path
from .views import ImageTexture

PRIORITY = ("record", "picture", "predict", "match")
KEEP = {"record": 24, "picture": 12, "predict": 8, "match": 1}


# --- progress --------------------------------------------------------------------------------


def progress_path() -> Path:

    return config_path().with_name("exercises.toml")


@dataclass
class Done:
    """One exercise's progress: solved (ever), hints shown, the solution revealed."""

    solved: bool = False
    hints: int = 0
    revealed: bool = False


@dataclass
class Progress:
    """Per lesson slug, per exercise number."""

    path: Path | None = None
    items: dict[str, dict[int, Done]] = field(default_factory=dict)
    problem: str | None = None

    @classmethod
    def load(cls, path: Path | None) -> Progress:
        p = cls(path)
        if path is None or not path.exists():
            return p
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
            for slug, table in data.items():
                for n, d in table.items():
                    p.items.setdefault(slug, {})[int(n)] = Done(
                        solved=bool(d.get("solved", False)), hints=max(int(d.get("hints", 0)), 0),
                        revealed=bool(d.get("revealed", False)))
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError, ValueError, TypeError,
                AttributeError) as e:
            p.items = {}
            p.problem = f"{path}: not read ({type(e).__name__}: {e}); starting afresh"
        return p

    def get(self, slug: str, n: int) -> Done:
        return self.items.get(slug, {}).get(n, Done())

    def update(self, slug: str, n: int, **changes) -> None:
        d = self.items.setdefault(slug, {}).setdefault(n, Done())
        if all(getattr(d, k) == v for k, v in changes.items()):
            return
        for k, v in changes.items():
            setattr(d, k, v)
        self.save()

    def dumps(self) -> str:

        out = ["# Argitasuna: the exercises you solved and the hints you used (the viewer "
               "writes it)"]
        for slug in sorted(self.items):
            out.append(f"\n[{toml_key(slug)}]")
            for n, d in sorted(self.items[slug].items()):
                out.append(f"{n} = {{ solved = {str(d.solved).lower()}, hints = {d.hints}, "
                           f"revealed = {str(d.revealed).lower()} }}")
        return "\n".join(out) + "\n"

    def save(self) -> None:
        if self.path is None:
            return

        try:
            atomic_write_text(self.path, self.dumps())
        except OSError as e:  # the session goes on; the status line says so
            self.problem = f"{self.path}: not saved ({e})"


# --- the worker ------------------------------------------------------------------------------


class Work:
    """One thread: the newest request of each kind, in PRIORITY order; the last results of
    each kind kept (KEEP). `ask(kind, key, fn)` is a no-op when `key` is done or pending."""

    def __init__(self, name: str = "argitasuna-exercise"):
        self._cond = threading.Condition()
        self._want: dict[str, tuple] = {}
        self._done: dict[str, OrderedDict] = {k: OrderedDict() for k in PRIORITY}
        self._busy: tuple | None = None
        self._closed = False
        self._new = False
        self.thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self.thread.start()

    def ask(self, kind: str, key, fn) -> None:
        with self._cond:
            if key in self._done[kind] or (self._want.get(kind) or (None,))[0] == key or (
                    self._busy is not None and self._busy[:2] == (kind, key)):
                return
            self._want[kind] = (key, fn, time.perf_counter())
            self._cond.notify()

    def get(self, kind: str, key):
        """(value, failure) once done, else None."""
        with self._cond:
            return self._done[kind].get(key)

    def latest(self, kind: str):
        with self._cond:
            d = self._done[kind]
            return next(reversed(d.items())) if d else None

    def poll(self) -> bool:
        with self._cond:
            new, self._new = self._new, False
        return new

    @property
    def idle(self) -> bool:
        with self._cond:
            return not self._want and self._busy is None

    def close(self, timeout: float = 5.0) -> None:
        with self._cond:
            self._closed = True
            self._cond.notify()
        self.thread.join(timeout)

    def _loop(self) -> None:
        while True:
            with self._cond:
                while not (self._closed or self._want):
                    self._cond.wait()
                if self._closed:
                    return
                kind = next(k for k in PRIORITY if k in self._want)
                key, fn, _ = self._want.pop(kind)
                self._busy = (kind, key)
            value, failure = None, None
            try:
                value = fn()
            except Exception as e:  # noqa: BLE001  (the box says so; the viewer goes on)
                failure = f"{type(e).__name__}: {e}"
                traceback.print_exc()
            with self._cond:
                done = self._done[kind]
                done[key] = (value, failure)
                while len(done) > KEEP[kind]:
                    done.popitem(last=False)
                self._busy = None
                self._new = True


# --- pictures --------------------------------------------------------------------------------


def difference_picture(target: np.ndarray, attempt: np.ndarray, mask: np.ndarray,
                       worst) -> np.ndarray:
    """Where a match is off: the target dimmed to a third, the pixels over the tolerance in
    the heat map's colours (red to yellow as the error grows), the worst one in cyan."""

    base = (target[..., :3].astype(np.float32) * 0.33).astype(np.uint8)
    diff = np.abs(target[..., :3].astype(np.int32) - attempt[..., :3].astype(np.int32)).max(2)
    heat = colormap(np.clip(0.55 + diff / 255.0 * 2.0, 0.0, 1.0))[..., :3]
    out = np.where(mask[..., None], heat, base)
    if worst is not None:
        x, y = worst
        h, w = mask.shape
        for dx in range(-3, 4):  # a small cross
            for px, py in ((x + dx, y), (x, y + dx)):
                if 0 <= px < w and 0 <= py < h:
                    out[py, px] = (0, 255, 255)
    return np.dstack([out, np.full(mask.shape, 255, np.uint8)])


def _opaque(rgba8: np.ndarray) -> np.ndarray:
    out = np.array(rgba8, dtype=np.uint8, copy=True)
    out[..., 3] = 255
    return out


@dataclass(frozen=True, eq=False)
class MatchCheck:
    """One judged attempt of a match: the verdict and its pictures."""

    ex: object
    scene: Scene
    verdict: object | None
    diff: np.ndarray | None
    failure: str | None = None

    def matches(self, ex, scene: Scene) -> bool:
        return self.ex is ex and (self.scene is scene or self.scene == scene)


# --- the box ---------------------------------------------------------------------------------


class ExerciseBox:
    def __init__(self, ctx=None, retired=None, progress: Path | None | bool = True):

        self.work = Work()
        self.ctx = ctx
        names = ("target", "attempt", "diff", "picture")
        self.tex = {n: ImageTexture(ctx, retired=retired) for n in names} if ctx else {}
        self.shown: dict[str, object] = {n: None for n in names}  # the key each holds
        path = progress_path() if progress is True else (progress or None)
        self.progress = Progress.load(path)
        self.selected: dict[str, int] = {}  # lesson slug -> exercise number
        self.answers: dict[tuple, str] = {}  # (slug, n) -> the text typed
        self.verdicts: dict[tuple, object] = {}  # (slug, n) -> the last Verdict (choose)
        self.pending: dict[tuple, str] = {}  # (slug, n) -> a predict's text being judged
        self.errors: dict[tuple, str | None] = {}  # (slug, n) -> why the text cannot be read
        self.lifted: set[tuple] = set()  # (slug, n): the inspector shown during it anyway
        self._requested: tuple | None = None  # UI thread: the last (ex, scene) judged
        # the box folded away (its header only), per mode: in presentation it starts folded,
        # the lesson's pictures and their buttons in sight in the short strip, and one click
        # on its header brings the task up for the class
        self.folded_in = {False: False, True: True}
        self.presentation = False

    @property
    def folded(self) -> bool:
        return self.folded_in[self.presentation]

    @folded.setter
    def folded(self, value: bool) -> None:
        self.folded_in[self.presentation] = bool(value)

    # --- which exercise

    def use_progress_file(self, path: Path | None = None) -> str | None:
        """Remember progress in the student's config folder (the viewer run by hand; tests
        keep it in memory). The problem with a broken file, or None."""
        self.progress = Progress.load(path or progress_path())
        return self.progress.problem

    def current(self, lesson):
        if lesson is None or not lesson.exercises:
            return None
        n = self.selected.get(lesson.slug, 1)
        return lesson.exercises[min(max(n, 1), len(lesson.exercises)) - 1]

    def select(self, lesson, n: int) -> None:
        self.selected[lesson.slug] = int(n)

    @staticmethod
    def key(lesson, ex) -> tuple:
        return (lesson.slug, ex.number)

    # --- match

    def on_scene(self, lesson, scene: Scene) -> None:
        """Judge `scene` against the current exercise when it is a match (newest only)."""
        ex = self.current(lesson)
        if ex is None or ex.kind != "match" or self.waits_for_start(lesson, ex, scene):
            return
        self.want_target(ex)
        r = self._requested
        if r is not None and r[0] is ex and (r[1] is scene or r[1] == scene):
            return
        self._requested = (ex, scene)
        self.work.ask("match", (id(ex), scene), lambda: self._judge(ex, scene))

    @staticmethod
    def waits_for_start(lesson, ex, scene: Scene) -> bool:
        """A match that starts from a scene of its own, and the views still show the
        lesson's: nothing to judge yet (16's lesson scene is the right drawing order, its
        exercise's start the wrong one: judged, the lesson opened "solved" itself)."""
        return ex.scene != lesson.scene and scene == lesson.scene

    def _judge(self, ex, scene) -> MatchCheck:

        v = judge.judge_match(ex, scene)
        target = judge.target_picture(ex)[0]
        return MatchCheck(ex, scene, v, difference_picture(target, v.attempt, v.mask, v.worst))

    def match_check(self, lesson, scene: Scene) -> MatchCheck | None:
        ex = self.current(lesson)
        got = self.work.get("match", (id(ex), scene)) if ex is not None else None
        if got is None:
            return None
        value, failure = got
        return value if value is not None else MatchCheck(ex, scene, None, None, failure)

    def match_verdict(self, lesson, scene: Scene):
        c = self.match_check(lesson, scene)
        return None if c is None else c.verdict

    # --- pictures and records

    def want_target(self, ex) -> None:
        if getattr(ex, "target", None) is None and getattr(ex, "target_image", None) is None:
            return
        self.work.ask("picture", ("target", id(ex)), lambda: self._target(ex))

    @staticmethod
    def _target(ex):

        return _opaque(judge.target_picture(ex)[0])

    def want_picture(self, ex) -> None:
        self.work.ask("picture", ("scene", id(ex)), lambda: self._picture(ex))

    @staticmethod
    def _picture(ex):

        return judge.picture(ex)

    def picture_failure(self, ex, which: str) -> str | None:
        got = self.work.get("picture", (which, id(ex)))
        return None if got is None else got[1]

    def texture(self, name: str, want_key):
        """The texture `name` if it holds `want_key`'s image, else None."""
        t = self.tex.get(name)
        if t is None or self.shown.get(name) != want_key or not t.has_image:
            return None
        return t

    def target_texture(self, ex):
        return self.texture("target", ("target", id(ex)))

    def picture_texture(self, ex):
        return self.texture("picture", ("scene", id(ex)))

    def record(self, ex, which: str, x: int, y: int):
        """The pixel record of (x, y) (row 0 at the top, the lesson's size) of the target or
        the exercise's scene; None while it is being made."""
        scene = ex.target if which == "target" else ex.scene
        if scene is None:
            return None
        key = (which, id(ex), int(x), int(y))
        got = self.work.get("record", key)
        if got is None:

            self.work.ask("record", key, lambda: judge.record(scene, ex.size, x, y,
                                                        "target" if which == "target"
                                                        else "attempt"))
            return None
        return got[0]

    # --- predict and choose

    def answer(self, lesson, ex, text: str):
        """A predict's text (judged on the thread: its verdict comes with poll) or a
        choose's option (judged now). Returns an error line for text that cannot be read."""

        k = self.key(lesson, ex)
        try:
            if ex.kind == "choose":
                v = judge.judge_choose(ex, text)
                self.verdicts[k] = v
                if v.correct:
                    self.progress.update(*k, solved=True)
                return None
            count = 1 if ex.quantity.shape == "scalar" else 3
            parse_numbers(text, count)
        except AnswerError as e:
            return str(e)
        self.pending[k] = text
        self.work.ask("predict", (id(ex), text), lambda: judge.judge_predict(ex, text))
        return None

    def verdict(self, lesson, ex):
        """The last verdict of a predict or choose (None before any answer)."""
        k = self.key(lesson, ex)
        if ex.kind == "predict":
            text = self.pending.get(k)
            got = self.work.get("predict", (id(ex), text)) if text is not None else None
            if got is not None and got[0] is not None:
                self.verdicts[k] = got[0]
                if got[0].correct:
                    self.progress.update(*k, solved=True)
        return self.verdicts.get(k)

    def judging(self, lesson, ex) -> bool:
        k = self.key(lesson, ex)
        text = self.pending.get(k)
        return text is not None and self.work.get("predict", (id(ex), text)) is None

    # --- hints and the solution

    def hints_shown(self, lesson, ex) -> int:
        return min(self.progress.get(*self.key(lesson, ex)).hints, len(ex.hints))

    def next_hint(self, lesson, ex) -> None:
        k = self.key(lesson, ex)
        self.progress.update(*k, hints=min(self.hints_shown(lesson, ex) + 1, len(ex.hints)))

    def reveal(self, lesson, ex) -> None:
        self.progress.update(*self.key(lesson, ex), revealed=True)

    def solved(self, lesson, ex) -> bool:
        return self.progress.get(*self.key(lesson, ex)).solved

    def withheld(self, lesson):
        """The predict exercise whose answer the inspector and the formula's pixel numbers
        would give away (the box open on it, not solved, its solution not shown, not lifted
        this session with "show it anyway"), or None: the student is asked to compute what
        those rows print, and on lesson 03 every pixel of the scan line prints the same I_a."""
        ex = self.current(lesson)
        if ex is None or ex.kind != "predict" or self.folded:
            return None
        k = self.key(lesson, ex)
        done = self.progress.get(*k)
        return None if done.solved or done.revealed or k in self.lifted else ex

    def lift(self, lesson, ex) -> None:
        """Show the inspector's rows during `ex` anyway (a lecturer explaining them)."""
        self.lifted.add(self.key(lesson, ex))

    def mark_solved(self, lesson, ex) -> None:
        self.progress.update(*self.key(lesson, ex), solved=True)

    # --- each frame

    def poll(self, lesson=None) -> bool:
        """Finished pictures into the textures; True when something new is to be shown."""
        dirty = self.work.poll()
        if not self.tex:
            return dirty
        ex = self.current(lesson)
        if ex is None:
            return dirty
        for name, key in (("target", ("target", id(ex))), ("picture", ("scene", id(ex)))):
            if self.shown[name] != key:
                got = self.work.get("picture", key)
                if got is not None and got[0] is not None:
                    self.tex[name].upload(got[0])
                    self.shown[name] = key
                    dirty = True
        latest = self.work.latest("match")
        if latest is not None:
            _, (check, _) = latest
            if check is not None and check.ex is ex and self.shown["attempt"] is not check:
                self.tex["attempt"].upload(check.verdict.attempt)
                self.tex["diff"].upload(check.diff)
                self.shown["attempt"] = self.shown["diff"] = check
                if check.verdict.correct:
                    self.mark_solved(lesson, ex)
                dirty = True
        return dirty

    def attempt_textures(self, lesson, scene: Scene):
        """(attempt, difference) textures of the check for this very scene, else (None, None)."""
        c = self.match_check(lesson, scene)
        if c is None or self.shown.get("attempt") is not c:
            return None, None
        return self.tex["attempt"], self.tex["diff"]

    @property
    def idle(self) -> bool:
        return self.work.idle

    def close(self) -> None:
        self.work.close()

    def release(self) -> None:
        for t in self.tex.values():
            t.release()


def overview(lessons, progress: Progress) -> list[tuple[str, int, str, Done]]:
    """(slug, number, kind, progress) for every exercise of `lessons`: the Lesson menu's
    overview."""
    return [(le.slug, ex.number, ex.kind, progress.get(le.slug, ex.number))
            for le in lessons if le is not None for ex in le.exercises]


__all__ = ["Done", "ExerciseBox", "MatchCheck", "Progress", "difference_picture", "overview",
           "progress_path"]
