"""What the user did to each lesson's Scene: the edited Scene kept while other lessons are
visited, and undo / redo over Scene values.

    edits = Edits()
    edits.scene_for(path, lesson.scene)     the lesson's edited Scene, or its own
    edits.track(path, lesson.scene, scene, gesture)   once a frame, after the panels
    edits.undo(path) / edits.redo(path)     the Scene before / after, or None

A slider drag changes the Scene in every frame it moves; undo should take it back in one
step. `track` is told whether a gesture is still going on (an imgui item held active): the
changes of one gesture make one step, from the Scene before it to the Scene where it ends.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..core.model import Scene

MAX_STEPS = 200  # undo steps kept per lesson: Scenes are small, but a lecture is long


@dataclass
class History:
    """Undo / redo of one lesson's Scene. `current` is the Scene last seen on screen."""

    current: Scene
    undo_stack: list[Scene] = field(default_factory=list)
    redo_stack: list[Scene] = field(default_factory=list)
    in_gesture: bool = False  # the last change came from a gesture still going on

    def track(self, scene: Scene, gesture: bool) -> None:
        if scene is not self.current and scene != self.current:
            if not self.in_gesture:  # a new step starts from the Scene before it
                self.undo_stack.append(self.current)
                del self.undo_stack[:-MAX_STEPS]
            self.redo_stack.clear()
            self.current = scene
            self.in_gesture = gesture
        elif not gesture:
            self.in_gesture = False

    def undo(self) -> Scene | None:
        if not self.undo_stack:
            return None
        self.redo_stack.append(self.current)
        self.current = self.undo_stack.pop()
        self.in_gesture = False
        return self.current

    def redo(self) -> Scene | None:
        if not self.redo_stack:
            return None
        self.undo_stack.append(self.current)
        self.current = self.redo_stack.pop()
        self.in_gesture = False
        return self.current


class Edits:
    """Each lesson's History, by lesson path (None: a scene opened without a lesson)."""

    def __init__(self) -> None:
        self._by_lesson: dict[Path | None, History] = {}

    def history(self, path: Path | None, original: Scene) -> History:
        h = self._by_lesson.get(path)
        if h is None:
            h = self._by_lesson[path] = History(original)
        return h

    def scene_for(self, path: Path | None, original: Scene) -> Scene:
        """The lesson's Scene as it was left: edited, or `original`."""
        return self.history(path, original).current

    def track(self, path: Path | None, original: Scene, scene: Scene, gesture: bool) -> None:
        self.history(path, original).track(scene, gesture)

    def undo(self, path: Path | None) -> Scene | None:
        h = self._by_lesson.get(path)
        return h.undo() if h is not None else None

    def redo(self, path: Path | None) -> Scene | None:
        h = self._by_lesson.get(path)
        return h.redo() if h is not None else None

    def edited(self, path: Path | None, original: Scene) -> bool:
        h = self._by_lesson.get(path)
        return h is not None and h.current != original

    def items(self) -> list[tuple[Path | None, History]]:
        """Every lesson's (path, History): what the session file keeps (app/ui/hot_exit.py)."""
        return list(self._by_lesson.items())

    def put(self, path: Path | None, history: History) -> None:
        """A History read back from the session file, for the lesson at `path`."""
        self._by_lesson[path] = history

    def forget(self) -> None:
        """Every lesson back to its own Scene, no history (a new session)."""
        self._by_lesson.clear()
