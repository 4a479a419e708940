"""The panels that explain the Scene, below (or beside) the views: the lesson text, the
formula with its live values, the pixel inspector, the GL code and the statistics, in
columns; beyond three columns the last ones share tabs.

    actions = draw(InfoFrame(...), rect, window)
    actions: ("goto", i), ("reset",), ("variant", i), ("copy", text)
"""

from __future__ import annotations

from dataclasses import dataclass, field

from imgui_bundle import imgui

from ...core.model import Scene
from ..state import INFO_PANELS, PanelContext
from . import formula, glcode, inspector, lesson, stats

WEIGHTS = {"lesson": 1.0, "formula": 1.25, "inspector": 0.9, "glcode": 1.0, "stats": 0.8,
           "accuracy": 1.3}


@dataclass
class InfoFrame:
    pc: PanelContext
    vs: object  # app.ui.viewset.ViewSet
    scene: Scene
    size: tuple[int, int]  # the views' render size
    deck: object  # app.ui.state.LessonDeck
    lesson: object | None
    lesson_error: str | None
    md: object  # panels.markdown.Markdown
    formula: formula.FormulaText
    glcode: glcode.GlCode
    mono: object | None = None  # the monospace font
    picture: lesson.LessonPicture | None = None  # the lesson's reference picture
    accuracy: tuple | None = None  # (AccuracyPanel, its run's Status): the accuracy panel
    actions: list[tuple] = field(default_factory=list)
    # the session's Scene, where `scene` is it fitted to presentation's pictures (another
    # camera): what an exercise judges and a lesson's variant is compared with
    edited: Scene | None = None

    @property
    def session_scene(self) -> Scene:
        return self.edited if self.edited is not None else self.scene

    def inspector_data(self):
        ui = self.pc.ui
        return self.vs.inspector_data(self.scene, self.size, ui.inspected,
                                      ui.pinned is not None)


def column_widths(cols, w: float) -> list[float]:
    ws = [WEIGHTS.get(c, 1.0) if isinstance(c, str) else 1.0 for c in cols]
    total = sum(ws)
    return [w * x / total for x in ws]


MIN_COLUMN = 260.0  # narrower than this (at font size 16), panels share tabs instead


def columns(names: list[str], w: float, font_scale: float = 1.0) -> list:
    """The panels in columns: up to three side by side, then the last ones share tabs;
    in a narrow window the lesson keeps a column (its navigation in sight) and the others
    share one."""
    cols = names if len(names) <= 3 else names[:2] + [names[2:]]
    if len(cols) > 1 and w / len(cols) < MIN_COLUMN * font_scale:
        rest = [n for n in names if n != "lesson"]
        cols = (["lesson"] if "lesson" in names else []) + ([rest] if rest else [])
        if len(cols) > 1 and w / len(cols) < MIN_COLUMN * font_scale * 0.75:
            cols = [names]
    return cols


ROW_WEIGHTS = {"formula": 0.6, "lesson": 0.4}


def draw(f: InfoFrame, rect, window, names: list[str] | None = None,
         vertical: bool = False, font_scale: float = 1.0) -> list[tuple]:
    """The open info panels in `rect` (x, y, w, h); `window(name, rect, title, flags)`
    begins a fixed-place window. `names`: these panels instead of the open ones;
    `vertical`: one above the other (presentation's side column)."""
    ui = f.pc.ui
    if names is None:
        names = [n for n in INFO_PANELS if n in ui.open_panels]
    if not names:
        return f.actions
    x, y, w, h = rect
    if vertical:
        total = sum(ROW_WEIGHTS.get(n, 0.5) for n in names)
        for n in names:
            rh = h * ROW_WEIGHTS.get(n, 0.5) / total
            if window(f"info.{n}", (x, y, w, rh), ui.tr(f"panel_{n}"),
                      imgui.WindowFlags_.horizontal_scrollbar if n != "lesson" else 0):
                panel(f, n)
            imgui.end()
            y += rh
        return f.actions
    cols = columns(names, w, font_scale)
    widths = column_widths(cols, w)
    for k, (col, cw) in enumerate(zip(cols, widths, strict=True)):
        col_rect = (x, y, cw, h)
        x += cw
        if isinstance(col, list):
            if window(f"info{k}", col_rect, " / ".join(ui.tr(f"panel_{n}") for n in col)):
                if imgui.begin_tab_bar(f"tabs{k}"):
                    for n in col:
                        if imgui.begin_tab_item(f"{ui.tr('panel_' + n)}###tab.{n}")[0]:
                            panel(f, n)
                            imgui.end_tab_item()
                    imgui.end_tab_bar()
            imgui.end()
        else:
            # the inspector wraps every value instead (it fits at 1280x720; with a
            # scrollbar its wrapping followed the widest line of the frame before)
            flags = imgui.WindowFlags_.horizontal_scrollbar if col in (
                "formula", "glcode") else 0
            if window(f"info.{col}", col_rect, ui.tr(f"panel_{col}"), flags):
                panel(f, col)
            imgui.end()
    return f.actions


def panel(f: InfoFrame, name: str) -> None:
    pc, ui = f.pc, f.pc.ui
    pos, size = imgui.get_window_pos(), imgui.get_window_size()  # where it is seen (tests)
    pc.w.rects[f"panel.{name}"] = (pos.x, pos.y, pos.x + size.x, pos.y + size.y)
    if name == "lesson":
        titles = []
        for path in f.deck.paths:
            le = f.deck.lessons.get(path)
            number = path.stem.split("-", 1)[0]  # the file's own number, as the menu: 04b, 11
            titles.append(f"{number} " + (lesson.lesson_title(le, ui.lang) if le else
                                          path.stem))
        action = lesson.draw(pc, f.lesson, titles, f.deck.index, f.lesson_error, f.md,
                             lesson.exercise_view(f.vs, f.lesson, f.session_scene),
                             f.picture.get(f.lesson) if f.picture else None,
                             f.session_scene)
        if action is not None:
            f.actions.append(tuple(action))
    elif name == "formula":
        # the pixel's numbers: the fragment that was written last there (the top one)
        data = f.inspector_data()
        entry = data.terms.top if data.terms and not data.pending else None
        if f.vs.exercise.withheld(f.lesson) is not None:
            entry = None  # the pixel's numbers are a predict's answer: the scene's only
        p = data.pixel
        key = (p.x, p.y) if entry is not None else None
        text = f.formula.get(f.scene, f.lesson, ui.lang, entry, key)
        formula.draw(pc, f.formula, text, f.md)
    elif name == "inspector":
        box = f.vs.exercise
        ex = box.withheld(f.lesson)
        if ex is None:
            unpin = inspector.draw(pc, f.inspector_data())
        else:
            unpin, lift = inspector.draw_withheld(pc, f.inspector_data(), ex.number)
            if lift:
                box.lift(f.lesson, ex)
        if unpin:
            ui.pinned = None
    elif name == "glcode":
        text = f.glcode.get(f.scene, f.size)
        if glcode.draw(pc, text, f.mono):
            f.actions.append(("copy", text))
    elif name == "stats":
        stats.draw(pc, stats.numbers(f.vs, f.scene, f.size, ui.views, ui.tr), f.vs.times)
    elif name == "accuracy" and f.accuracy is not None:
        action = f.accuracy[0].draw(pc, f.accuracy[1])
        if action is not None:
            f.actions.append(action)
