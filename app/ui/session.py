"""What a lecturer or student works on, without the window: the deck of lessons, the lesson
on screen and its Scene, each lesson's edits with undo / redo, moving between lessons,
opening files and saving lessons. Nothing here draws or knows the window: each operation
returns the notes to show in the status line (i18n keys with their fields), and the viewer
follows `lesson` (its panels, its caption) when it changes.

    s = LessonSession(LessonDeck.from_dir())
    notes = s.goto(3)            [("open_failed", {"error": ...})] or []
    s.scene = panel(s.scene)     an edit; s.track(gesture) once a frame keeps the history
    s.undo(); s.redo(); s.reset(); s.variant(2)
    s.open_file(path); s.save(folder); s.save_all(folder)
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from ..core.lesson import LessonError
from ..core.model import Object, Scene
from ..core.obj import read_obj
from . import config
from .edits import Edits
from .files import save_lesson
from .screenshot import load as load_screenshot
from .state import LessonDeck

Note = tuple[str, dict]  # an i18n key and its fields: one line of the status line


class TargetError(Exception):
    """The viewer's target cannot be opened: one line, for the command line."""


def note(key: str, **fmt) -> Note:
    return (key, fmt)


class LessonSession:
    def __init__(self, deck: LessonDeck, recent: list[str] | None = None):
        self.deck = deck
        self.lesson = None  # the Lesson on screen (None: none loaded)
        self.lesson_error: str | None = None  # why the lesson chosen last did not load
        self.scene = Scene()  # the Scene on screen: the lesson's, edited
        self.edits = Edits()  # each lesson's edited Scene and its undo / redo
        self.recent: list[str] = list(recent or [])  # files opened, newest first
        self.opened_from_png: Scene | None = None  # the last target was a screenshot's

    # --- moving between lessons -------------------------------------------------------

    def goto(self, index: int) -> list[Note]:
        """Show lesson `index` with its edits. When it does not load, the scene stays and
        the lesson panel shows the error (and so does the status line)."""
        if not len(self.deck):
            return []
        index = min(max(int(index), 0), len(self.deck) - 1)
        lesson = self.deck.load(index)
        self.deck.index = index
        if lesson is None:
            self.lesson_error = self.deck.errors.get(self.deck.paths[index])
            return [note("open_failed", error=self.lesson_error)]
        self.track(False)  # the lesson left keeps its edits (until Reset)
        self.lesson = lesson
        self.lesson_error = None
        self.scene = self.edits.scene_for(lesson.path, lesson.scene)
        return []

    def next(self) -> list[Note]:
        return self.goto(self.deck.step(+1))

    def prev(self) -> list[Note]:
        return self.goto(self.deck.step(-1))

    # --- edits ------------------------------------------------------------------------

    @property
    def key(self) -> Path | None:
        """Whose edits the scene on screen is: the lesson's path (None without one)."""
        return self.lesson.path if self.lesson is not None else None

    def original(self) -> Scene:
        return self.lesson.scene if self.lesson is not None else self.scene

    def track(self, gesture: bool) -> None:
        """Once a frame, after the panels: one undo step per gesture (a slider held keeps
        adding to it)."""
        self.edits.track(self.key, self.original(), self.scene, gesture)

    def undo(self) -> list[Note]:
        self.track(False)
        scene = self.edits.undo(self.key)
        if scene is not None:
            self.scene = scene
        return []

    def redo(self) -> list[Note]:
        self.track(False)
        scene = self.edits.redo(self.key)
        if scene is not None:
            self.scene = scene
        return []

    def reset(self) -> list[Note]:
        """The lesson's own Scene again (one undo step brings the edits back)."""
        if self.lesson is not None:
            self.scene = self.lesson.scene
        return []

    def reset_camera(self) -> list[Note]:
        if self.lesson is not None:
            self.scene = replace(self.scene, camera=self.lesson.scene.camera)
        return []

    def variant(self, k: int) -> list[Note]:
        """The lesson's k-th picture (from 0) in the views: an edit, kept and undoable."""
        if self.lesson is not None and 0 <= k < len(self.lesson.variants):
            self.scene = self.lesson.variants[k].scene
        return []

    def forget(self) -> None:
        """Every lesson back to its own Scene, no undo history: a new session."""
        self.edits.forget()
        if self.lesson is not None:
            self.scene = self.lesson.scene

    def edited(self) -> list[tuple[object, Scene]]:
        """(lesson, its edited Scene) for every loaded lesson whose Scene is not its own."""
        self.track(False)
        out = []
        for path in self.deck.paths:
            lesson = self.deck.lessons.get(path)
            if lesson is not None and self.edits.edited(lesson.path, lesson.scene):
                out.append((lesson, self.edits.scene_for(lesson.path, lesson.scene)))
        return out

    # --- files ------------------------------------------------------------------------

    def open_target(self, target) -> None:
        """The command line's target: None (the first lesson), a lesson file or a
        screenshot PNG (its scene, in its lesson when that is one of the deck's)."""
        self.opened_from_png = None
        if target is None:
            if len(self.deck):
                self.goto(0)
            return
        path = Path(target)
        if not path.exists():
            raise TargetError(f"{path}: no such file")
        if path.suffix.lower() == ".png":
            try:
                scene, lesson_name, _view = load_screenshot(path)
            except (ValueError, LessonError, OSError) as e:
                raise TargetError(str(e)) from e
            index = next((i for i, p in enumerate(self.deck.paths) if p.name == lesson_name),
                         None)
            if index is not None:
                self.goto(index)
            self.scene = self.opened_from_png = scene
            return
        before, known = self.deck.index, self.deck.find(path) is not None
        index = self.deck.add(path)
        if self.goto(index):  # it did not load: the deck as it was (no ghost entry)
            error = self.lesson_error or f"{path}: cannot load"
            if not known:
                self.deck.paths.pop(index)
                self.deck.errors.pop(path, None)
            self.deck.index, self.lesson_error = before, None
            raise TargetError(error)
        self.remember(path)

    def remember(self, path) -> None:
        c = config.Config(recent=self.recent)
        c.remember(path)
        self.recent = c.recent

    def open_file(self, path) -> list[Note]:
        """A dropped, chosen or recent file: a lesson TOML, an OBJ (a new object in this
        scene) or a screenshot PNG. A file that does not open changes nothing (no entry in
        the deck) and is one line."""
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix not in (".toml", ".obj", ".png"):
            return [note("open_unknown", path=str(path))]
        if not path.is_file():
            return [note("open_failed", error=f"{path}: no such file")]
        try:
            if suffix == ".obj":
                read_obj(path)  # a broken OBJ is refused here, not in a renderer
                obj = Object(mesh=str(path.absolute()))
                self.scene = replace(self.scene, objects=(*self.scene.objects, obj))
                said = note("obj_added", path=str(path))
            else:
                self.open_target(path)
                said = note("opened", path=str(path))
        except (TargetError, LessonError, ValueError, OSError) as e:
            first = str(e).splitlines()[0] if str(e) else type(e).__name__
            return [note("open_failed", error=first)]
        self.remember(path)
        return [said]

    def save(self, folder: Path) -> list[Note]:
        """Ctrl+S: the scene on screen as a new lesson file in `folder` (never over
        another file)."""
        try:
            path = save_lesson(self.scene, self.lesson, folder)
        except OSError as e:
            return [note("save_failed", error=str(e))]
        self.remember(path)
        return [note("lesson_saved", path=str(path))]

    def save_all(self, folder: Path) -> list[Note]:
        """Ctrl+Shift+S: every edited lesson as a new lesson file in `folder`."""
        edited = self.edited()
        if not edited:
            return [note("nothing_edited")]
        try:
            for lesson, scene in edited:
                save_lesson(scene, lesson, folder)
        except OSError as e:
            return [note("save_failed", error=str(e))]
        return [note("lessons_saved", n=len(edited), folder=str(folder))]
