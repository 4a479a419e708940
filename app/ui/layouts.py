"""Where the views go besides the normal layout (app/ui/views.py `layout`): presentation,
whose two or three views fill the width of a projector's 16:9 or 16:10 picture, and the big
picture, one view filling the window (a double-click on it, or F). And the render size:
"render at screen resolution", a view rendered at its size on screen (sharp on a projector)
rather than at the lesson's size enlarged.

    views = shown_views(visible, ui)            the views on screen, in order
    lay = arrange(w, h, top, views, lesson_size, ui, text_line, frame_height)
    lay.fit                                      the aspect the views' pictures have now
    shown = fitted(scene, lesson_aspect, lay.fit) the Scene the views draw at that aspect

In presentation and the big picture a view's picture takes the shape of its place, not the
lesson's: its camera keeps the lesson's horizontal field of view where the place is
narrower than the lesson's picture (`fitted` widens fov_y), so everything the lesson's
picture shows stays in sight, with more above and below it.

Presentation (F5): the views in one row across the whole width, their captions and status
written over the pictures, no toolbar (Tab, F12 and the menus remain); under them a strip
with the formula and the lesson. The strip is what is left once the pictures cover
PRESENTATION_COVER of the window, and no less than MIN_STRIP lines of text.
"""

from __future__ import annotations

import math
from dataclasses import replace

from imgui_bundle import imgui

from ..core.model import Scene
from .panels.widgets import fixed_window
from .views import Layout, layout

PRESENTATION_COVER = 0.80  # the pictures' share of the window in presentation
MIN_STRIP_LINES = 2.3  # the formula and lesson strip: at least this many lines of text
OPEN_STRIP_LINES = 9.0  # ...and this many while the lesson's exercise box is open in it
MAX_VIEWS_PRESENTED = 3  # presentation shows the first three views on (fixed steps aside)
MAX_SCREEN_RENDER = 2048  # "render at screen resolution": at most this many pixels a side
PIXEL_LESSON = 64  # a lesson this small (03's 32x32) is about its pixels: shown enlarged
PAD = 8.0


def pixel_lesson(lesson_size) -> bool:
    """A lesson whose picture is a few dozen pixels a side is about its pixels (lesson 03's
    scanline): it is shown enlarged, never rendered at screen resolution."""
    return lesson_size is not None and max(lesson_size) <= PIXEL_LESSON


def screen_resolution(ui, lesson_size) -> bool:
    """Whether the views render at their size on screen: as the user chose
    (`ui.screen_res`), else in presentation and the big picture, except a pixel lesson."""
    if pixel_lesson(lesson_size):
        return False
    if ui.screen_res is not None:
        return bool(ui.screen_res)
    return bool(ui.presentation or ui.big_view)


def shown_views(visible: list[str], ui) -> list[str]:
    """The views on screen: the big picture's one, presentation's first three, or all."""
    if ui.big_view is not None:
        return [ui.big_view if ui.big_view in visible else visible[0]]
    if ui.presentation:
        return visible[:MAX_VIEWS_PRESENTED]
    return visible


def _render_size(image, lesson_size, screen: bool) -> tuple[int, int]:
    iw, ih = image
    if screen:
        s = min(1.0, MAX_SCREEN_RENDER / max(iw, ih, 1.0))
        return max(1, int(round(iw * s))), max(1, int(round(ih * s)))
    if lesson_size is None:
        return max(1, int(round(iw))), max(1, int(round(ih)))
    # the lesson's own size (a 32x32 lesson shows its 32x32 pixels, enlarged)
    s = min(lesson_size[0] / iw, lesson_size[1] / ih)
    return max(1, int(round(iw * s))), max(1, int(round(ih * s)))


def arrange(width: float, height: float, top: float, views: list[str], lesson_size,
            ui, text_line: float = 17.0, frame_height: float = 19.0,
            strip_lines: float = MIN_STRIP_LINES) -> Layout:
    """The layout for the window, the views on screen and the UI's mode. `strip_lines`:
    what presentation's strip keeps for the formula and the lesson (OPEN_STRIP_LINES while
    an exercise box is open there: the pictures give up some of their 80 %)."""
    aspect = lesson_size[0] / lesson_size[1] if lesson_size and lesson_size[1] else 1.0
    screen = screen_resolution(ui, lesson_size)
    n = max(len(views), 1)
    if ui.big_view is not None:
        return big_picture(width, height, top, aspect, lesson_size, screen, text_line)
    if ui.presentation and screen:
        return presentation(width, height, top, n, aspect, lesson_size, screen, text_line,
                            frame_height, folded=ui.panels_folded, strip_lines=strip_lines)
    if ui.presentation:  # a pixel lesson, or screen resolution turned off: the pictures
        # keep the lesson's shape, arranged as large as they go (views.layout)
        return layout(width, height, top, n, aspect, True, text_line, frame_height,
                      lesson_size, folded=ui.panels_folded)
    lay = layout(width, height, top, n, aspect, False, text_line, frame_height, lesson_size,
                 folded=ui.panels_folded)
    if screen:  # the same places, rendered at their size on screen
        lay = replace(lay, render=_render_size(lay.image, None, True))
    return lay


def big_picture(width, height, top, aspect, lesson_size, screen, text_line) -> Layout:
    """One view filling the window under the menu bar: its caption and status over it.
    At screen resolution it takes the window's shape; else the lesson's, centred."""
    area_w, area_h = max(width - 2 * PAD, 32.0), max(height - top - 2 * PAD, 32.0)
    if screen:
        image = (float(int(area_w)), float(int(area_h)))
        fit = image[0] / image[1]
    else:
        s = min(area_w / aspect, area_h)
        image, fit = (float(int(s * aspect)), float(int(s))), None
    return Layout(left=(0.0, top, 0.0, height - top), views=(0.0, top, width, height - top),
                  bottom=(0.0, height, width, 0.0), image=image,
                  render=_render_size(image, lesson_size, screen), overlaid=True, fit=fit)


def presentation(width, height, top, n, aspect, lesson_size, screen, text_line,
                 frame_height, folded: bool = True,
                 strip_lines: float = MIN_STRIP_LINES) -> Layout:
    """The views in one row across the width (less the edit column when Tab unfolds it),
    the formula and the lesson in a strip under them. At screen resolution each picture
    takes its place's shape and the row is as tall as PRESENTATION_COVER of the window
    leaves for the strip; else the pictures keep the lesson's shape (a pixel lesson)."""
    left_w = 0.0 if folded else min(max(width * 0.24, 260.0), 520.0)
    area_w = max(width - left_w, 100.0)
    area_h = max(height - top, 50.0)
    strip_min = strip_lines * text_line + 2 * PAD
    row_w = area_w - PAD * (n + 1)
    img_w = float(int(max(row_w / n, 32.0)))
    if screen:
        need = math.ceil(PRESENTATION_COVER * width * height / max(img_w * n, 1.0))
        img_h = min(need, area_h - strip_min - 2 * PAD)
        img_h = max(img_h, 32.0)
        image = (float(int(img_w)), float(int(img_h)))
        fit = image[0] / image[1]
    else:
        img_h = min(img_w / aspect, area_h - strip_min - 2 * PAD)
        img_h = max(img_h, 32.0)
        image, fit = (float(int(img_h * aspect)), float(int(img_h))), None
    views_h = image[1] + 2 * PAD
    strip_h = max(area_h - views_h, 0.0)
    return Layout(left=(0.0, top, left_w, area_h), views=(left_w, top, area_w, views_h),
                  bottom=(left_w, top + views_h, area_w, strip_h), image=image,
                  render=_render_size(image, lesson_size, screen), overlaid=True, fit=fit)


def strip_window(name: str, rect, title: str | None = None, flags: int = 0) -> bool:
    """Presentation's strip: the formula and the lesson without their title bars (every
    line is for the text; what they are is plain from it)."""
    return fixed_window(name, rect, title, flags | imgui.WindowFlags_.no_title_bar)


def coverage(lay: Layout, n_views: int, width: float, height: float) -> float:
    """The pictures' share of the window's area."""
    return n_views * lay.image[0] * lay.image[1] / max(width * height, 1.0)


def fitted(scene: Scene, lesson_aspect: float, view_aspect: float | None) -> Scene:
    """`scene` as a view of `view_aspect` draws it: narrower than the lesson's picture, the
    camera's fov_y widens so that its horizontal field stays the lesson's (everything the
    lesson's picture shows stays in sight); as wide or wider, the scene as it is."""
    if view_aspect is None or view_aspect >= lesson_aspect - 1e-9:
        return scene
    half = math.radians(scene.camera.fov_y) / 2.0
    fov = math.degrees(2.0 * math.atan(math.tan(half) * lesson_aspect / view_aspect))
    return replace(scene, camera=replace(scene.camera, fov_y=min(fov, 170.0)))


class Fitter:
    """`fitted`, the same Scene object again for the same input (the view set and the
    renderers' caches compare Scenes by identity first), and the edit a view made to a
    fitted Scene carried back to the Scene it came from (its fov_y put back)."""

    def __init__(self) -> None:
        self._key: tuple | None = None
        self._out: Scene | None = None

    def shown(self, scene: Scene, lesson_aspect: float, view_aspect: float | None) -> Scene:
        key = (id(scene), lesson_aspect, view_aspect)
        if self._key != key or self._out is None:
            self._key, self._out, self._src = key, fitted(scene, lesson_aspect,
                                                          view_aspect), scene
        return self._out

    @staticmethod
    def back(edited: Scene, shown: Scene, scene: Scene) -> Scene:
        """What the views returned (`edited`, from `shown`) as an edit of `scene`."""
        if edited is shown:
            return scene
        if shown is scene:
            return edited
        return replace(edited, camera=replace(edited.camera, fov_y=scene.camera.fov_y))
