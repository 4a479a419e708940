"""What the viewer remembers besides the Scene: open panels, language, selections, the
lessons in order. Renderers never read any of this; the Scene stays the whole truth about
what is drawn (DESIGN.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..core.features import Features
from ..core.lesson import LessonError, load_lesson
from ..core.model import Scene
from ..resources import lessons_dir
from .i18n import strings
from .panels.widgets import Widgets

LESSONS_DIR = lessons_dir()  # the repository's lessons/, or the copy a wheel carries

# Panels that edit the scene (the left column) and those that explain it (below the views).
EDIT_PANELS: tuple[str, ...] = ("shading", "lights", "light_model", "material", "blend", "fog")
INFO_PANELS: tuple[str, ...] = ("lesson", "formula", "inspector", "glcode", "stats",
                                "accuracy")
VIEWS: tuple[str, ...] = ("gpu", "cpu", "diff", "fixed")


def tr(key: str, lang: str = "eu", **fmt: object) -> str:
    """The viewer's text for `key` in `lang` (i18n/ui_eu.py, ui_en.py; Basque when the
    language is unknown), with {fields} filled from `fmt`. An unknown key shows as itself:
    a missing string is visible, never fatal."""
    text = strings("ui", lang).get(key)
    if text is None:  # the views' own strings (overlays, layouts: i18n/view_*.py)
        text = strings("view", lang).get(key)
    if text is None:
        return key
    return text.format(**fmt) if fmt else text


def both(key: str, **fmt: object) -> str:
    """Basque, then English: for what is printed before anyone could choose."""
    return tr(key, "eu", **fmt) + "\n" + tr(key, "en", **fmt)


def panels_for(scene: Scene, lesson_panels: tuple[str, ...] = ()) -> set[str]:
    """The panels a lesson opens: the ones it names, or else the ones its Features need;
    the lesson text, the formula and the inspector always."""
    if lesson_panels:
        wanted = set(lesson_panels)
    else:
        f = Features.from_scene(scene)
        wanted = {"shading", "lights", "material"}
        if f.two_side or f.local_viewer or f.separate_specular:
            wanted.add("light_model")
        if f.blending:
            wanted.add("blend")
        if f.fog is not None:
            wanted.add("fog")
    return wanted | {"lesson", "formula", "inspector"}


@dataclass
class Pixel:
    """A pixel of a view (row 0 at the top, in the view's render size)."""

    view: str
    x: int
    y: int


@dataclass
class UiState:
    lang: str = "eu"
    presentation: bool = False
    open_panels: set[str] = field(default_factory=lambda: panels_for(Scene()))
    views: dict[str, bool] = field(
        default_factory=lambda: {"gpu": True, "cpu": True, "diff": True, "fixed": True}
    )
    selected_light: int = 0
    selected_object: int = 0
    edit_back: bool = False  # the material panel edits the back material (two-sided)
    hover: Pixel | None = None
    pinned: Pixel | None = None
    shot_target: str = "window"  # window | gpu | cpu | diff | fixed
    shot_size: tuple[int, int] = (1920, 1080)
    shot_dir: Path = field(default_factory=lambda: Path.cwd() / "screenshots")
    status: str = ""
    show_hint: bool = False
    show_answer: bool = False
    show_target: bool = False  # the exercise's target picture beside the student's
    drag_start: tuple[float, float] | None = None  # where a press on a view began
    panels_folded: bool = True  # presentation: the edit panels folded away (Tab)
    show_help: bool = False  # F1
    # over each view's picture, never in it (app/ui/panels/overlay_view.py): "lights",
    # "wire", "vertex_normals", "face_normals"
    overlays: dict[str, set[str]] = field(default_factory=lambda: {
        "gpu": {"lights"}, "cpu": {"lights"}, "fixed": set()})
    shot_overlays: bool = False  # a window screenshot keeps the overlays (else: left out)
    big_view: str | None = None  # the view filling the window (F, a double-click)
    ui_scale: float = 1.0  # Ctrl+plus / Ctrl+minus, times presentation's larger text
    screen_res: bool | None = None  # render at screen resolution (None: in presentation)
    ab_split: bool = False  # the gpu view split against the lesson's own scene
    ab_divider: float = 0.5  # where the split is, across the view (0 left, 1 right)

    def tr(self, key: str, **fmt: object) -> str:
        return tr(key, self.lang, **fmt)

    @property
    def inspected(self) -> Pixel | None:
        return self.pinned or self.hover


@dataclass
class PanelContext:
    """What a panel draws with: the widget layer, the UI state and the lesson (may be None)."""

    w: Widgets
    ui: UiState
    lesson: object | None = None

    def tr(self, key: str, **fmt: object) -> str:
        return self.ui.tr(key, **fmt)


class LessonDeck:
    """The lessons in order (file names sorted), the one shown, and how to move between
    them. A lesson that fails to load keeps its place in the deck and reports its error."""

    def __init__(self, paths: list[Path]):
        self.paths = list(paths)
        self.index = 0
        self.lessons: dict[Path, object] = {}
        self.errors: dict[Path, str] = {}

    @classmethod
    def from_dir(cls, folder: Path = LESSONS_DIR) -> LessonDeck:
        return cls(sorted(Path(folder).glob("*.toml")))

    def __len__(self) -> int:
        return len(self.paths)

    def load(self, index: int):
        """The Lesson at `index` (cached), or None with `errors[path]` set."""

        path = self.paths[index]
        if path not in self.lessons:
            try:
                self.lessons[path] = load_lesson(path)
                self.errors.pop(path, None)
            except (LessonError, OSError, ValueError) as e:
                self.errors[path] = str(e)
                return None
        return self.lessons[path]

    def find(self, path: Path) -> int | None:
        path = Path(path).resolve()
        for i, p in enumerate(self.paths):
            if p.resolve() == path:
                return i
        return None

    def add(self, path: Path) -> int:
        """The index of `path`, appending it when it is not one of the deck's."""
        i = self.find(path)
        if i is None:
            self.paths.append(Path(path))
            i = len(self.paths) - 1
        return i

    def step(self, delta: int) -> int:
        """The index `delta` lessons on, kept within the deck (no wrap: a clicker pressed
        once too often stays on the last slide)."""
        if not self.paths:
            return 0
        return min(max(self.index + delta, 0), len(self.paths) - 1)


def rescaled(p: Pixel | None, old: tuple[int, int], new: tuple[int, int]) -> Pixel | None:
    """The pixel `p` of a view rendered at `old` at the same place in one rendered at `new`
    (the window was resized): the inspector's ring stays on the same spot, inside the view."""
    if p is None or not old[0] or not old[1]:
        return p
    x = min(int((p.x + 0.5) * new[0] / old[0]), new[0] - 1)
    y = min(int((p.y + 0.5) * new[1] / old[1]), new[1] - 1)
    return Pixel(p.view, max(x, 0), max(y, 0))
