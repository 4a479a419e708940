"""The lesson: title, text (Markdown with LaTeX), the exercises, moving between lessons
(also PageUp / PageDown and the arrow keys) and reset to the lesson's state.

The exercises, at the top where they stay in sight (presentation too): the box of
panels/exercise_box.py, with the task, what the student answers with, the feedback and the
staged hints; the lecture's text below. In presentation the navigation is on one line (the
lessons' list is in the Lesson menu) and the box starts folded to its header, so that the
lesson's pictures and their buttons are in the short strip; one click opens it.

The lesson's pictures, when it compares variants: its reference picture (the variants side
by side, lessons/NN-slug.png), which is what the text's "left" and "right" speak of, each
part numbered, and a button per variant; a click on a part or its button puts that variant
in the views (an edit like any other: kept, undone with Ctrl+Z).

Returns what the user asked for: None, ("goto", index), ("reset", None), ("variant", index)
or ("scene", Scene) (the exercise box: a starting scene, a solution)."""

from __future__ import annotations

from pathlib import Path

from imgui_bundle import imgui

from ...analysis.reference import GAP
from ...core.frame import read_png
from ..state import PanelContext
from ..views import ImageTexture
from . import exercise_box
from .markdown import Markdown

ACTIVE = (0.26, 0.59, 0.98, 1.0)  # the button of the variant in the views
PICTURE_MAX_H = 200.0  # the two pictures side by side, at most this tall
PICTURE_MIN_H = 64.0  # and at least this, the panel scrolling when it is short
BUTTONS_BESIDE_W = 260.0  # room right of the lesson's picture for its variants' buttons
_SHOWN: dict[int, object] = {}  # the lesson each panel window last showed (its scroll)


def exercise_view(vs, lesson, scene):
    """What the lesson panel's exercise box shows of the view set's box (app/ui/exercise.py)
    for `scene`; None without exercises."""
    if lesson is None or not lesson.exercises:
        return None
    return exercise_box.ExerciseFrame(vs.exercise, lesson, scene)


class LessonPicture:
    """The lesson's reference picture (lessons/NN-slug.png: its variants side by side,
    scripts/make_references.py) in a texture, read once per lesson."""

    def __init__(self, ctx, retired=None):
        self.tex = ImageTexture(ctx, retired=retired)
        self._of = None  # the lesson whose picture is in tex

    def get(self, lesson) -> ImageTexture | None:
        """The texture, or None when the lesson has no variants or no such picture beside
        it (a PNG of another size there is not taken for one)."""
        if lesson is None or not lesson.variants or lesson.path is None:
            return None
        if self._of is not lesson:
            self._of = lesson
            self.tex.has_image = False
            n, (w, h) = len(lesson.variants), lesson.size
            try:
                rgba, _ = read_png(Path(lesson.path).with_suffix(".png"))
            except (OSError, ValueError):
                return None
            if rgba.shape[:2] == (h, n * w + (n - 1) * GAP):
                self.tex.upload(rgba)
        return self.tex if self.tex.has_image else None

    def release(self) -> None:
        self.tex.release()


def lesson_title(lesson, lang: str) -> str:
    return (lesson.title_en or lesson.title) if lang == "en" else lesson.title


def lesson_text(lesson, lang: str) -> str:
    return (lesson.text_en or lesson.text) if lang == "en" else lesson.text


def navigation(pc: PanelContext, titles: list[str], index: int, compact: bool = False):
    """Previous / n of N / next / reset, and the list as a combo (not when `compact`: one
    line): the action asked for."""
    w, tr = pc.w, pc.tr
    action = None
    total = len(titles)
    prev, next_ = "« " + tr("prev_lesson"), tr("next_lesson") + " »"
    counter = tr("lesson_n_of", n=index + 1 if total else 0, total=total)
    # on one line when it fits, else one under the other: never cut off (640x480)
    style = imgui.get_style()
    pad, gap = 2 * style.frame_padding.x, style.item_spacing.x
    need = sum(imgui.calc_text_size(t).x for t in (prev, counter, next_)) + 2 * pad + 2 * gap
    one_line = need <= imgui.get_content_region_avail().x
    if w.button("lesson.prev", prev) and index > 0:
        action = ("goto", index - 1)
    if one_line:
        imgui.same_line()
    imgui.text(counter)
    if one_line:
        imgui.same_line()
    if w.button("lesson.next", next_) and index < total - 1:
        action = ("goto", index + 1)
    reset = tr("reset_lesson")
    if compact:  # reset beside the others when it fits
        need = imgui.calc_text_size(reset).x + 2 * style.frame_padding.x + style.item_spacing.x
        if one_line and imgui.get_content_region_avail().x >= need:
            imgui.same_line()
        if w.button("lesson.reset", reset):
            action = ("reset", None)
        return action
    if total:
        style = imgui.get_style()
        button_w = imgui.calc_text_size(reset).x + 2 * style.frame_padding.x
        imgui.set_next_item_width(-(button_w + style.item_spacing.x))
        changed, i = imgui.combo("##lesson.list", index, titles)
        if changed and i != index:
            action = ("goto", i)
        imgui.same_line()
    if w.button("lesson.reset", reset):
        action = ("reset", None)
    return action


def variants_block(pc: PanelContext, lesson, picture, scene) -> int | None:
    """The reference picture (`picture`: its texture, or None where the lesson has none)
    with its parts numbered, and a button per variant, the one equal to `scene` marked.
    The variant clicked, or None."""
    w, tr, ui = pc.w, pc.tr, pc.ui
    n = len(lesson.variants)
    imgui.separator_text(tr("lesson_pictures"))
    clicked = None
    if picture is not None:
        avail = imgui.get_content_region_avail().x
        pw, ph = picture.size
        # no taller than the panel has left in sight (presentation's strip is short)
        room = imgui.get_content_region_avail().y - imgui.get_style().item_spacing.y
        top = max(min(PICTURE_MAX_H, room), PICTURE_MIN_H)
        scale = min(avail / pw, top / ph)
        if avail - pw * scale < BUTTONS_BESIDE_W <= avail / 3:
            # a wide panel and a very wide picture (lesson 12's eight parts): narrower, so
            # that the buttons still fit beside it
            scale = (avail - BUTTONS_BESIDE_W - 1.0) / pw
        size = imgui.ImVec2(pw * scale, ph * scale)
        pos = imgui.get_cursor_screen_pos()
        imgui.image(imgui.ImTextureRef(picture.glo), size)
        hovered, pressed = imgui.is_item_hovered(), imgui.is_item_clicked()
        w.rects["lesson.picture"] = (pos.x, pos.y, pos.x + size.x, pos.y + size.y)
        part = size.x / n  # the gap between parts is a few pixels: close enough to click
        dl = imgui.get_window_draw_list()
        for k in range(n):
            x = pos.x + k * part + 3.0
            dl.add_rect_filled(imgui.ImVec2(x, pos.y + 3.0),
                               imgui.ImVec2(x + imgui.calc_text_size(str(k + 1)).x + 6.0,
                                            pos.y + imgui.get_text_line_height() + 5.0),
                               imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 0.6)), 3.0)
            dl.add_text(imgui.ImVec2(x + 3.0, pos.y + 4.0),
                        imgui.get_color_u32(imgui.ImVec4(1.0, 1.0, 1.0, 1.0)), str(k + 1))
        if hovered:
            imgui.set_tooltip(tr("lesson_pictures_help"))
        if pressed:
            k = int((imgui.get_mouse_pos().x - pos.x) // part)
            clicked = min(max(k, 0), n - 1)
    style = imgui.get_style()
    # the buttons beside the picture when the panel is wide (presentation), else under it
    beside = picture is not None and avail - size.x >= BUTTONS_BESIDE_W
    if beside:
        imgui.same_line()
        imgui.begin_group()
    left = imgui.get_cursor_screen_pos().x
    right = left + imgui.get_content_region_avail().x
    names = [(v.label_en or v.label) if ui.lang == "en" else v.label for v in lesson.variants]
    labels = [f"{k + 1} {name}" for k, name in enumerate(names)]
    if beside and _flow_rows(labels, right - left) * imgui.get_frame_height_with_spacing() \
            > size.y + style.item_spacing.y:
        labels = [str(k + 1) for k in range(n)]  # beside a short picture: the numbers only
    w.values["lesson.variant.numbers_only"] = labels[0] == "1"
    for k, v in enumerate(lesson.variants):
        label = labels[k]
        shown = scene is v.scene or scene == v.scene
        w.values[f"lesson.variant.{k}.shown"] = shown
        if k:  # beside the last one when it fits, else on a line of its own
            last = imgui.get_item_rect_max().x
            need = imgui.calc_text_size(label).x + 2 * style.frame_padding.x
            if last + style.item_spacing.x + need <= right:
                imgui.same_line()
        if shown:
            imgui.push_style_color(imgui.Col_.button, imgui.ImVec4(*ACTIVE))
        if w.button(f"lesson.variant.{k}", label):
            clicked = k
        if shown:
            imgui.pop_style_color()
        if label != f"{k + 1} {names[k]}" and imgui.is_item_hovered():
            imgui.set_tooltip(names[k])
    if beside:
        imgui.end_group()
    return clicked


def _flow_rows(labels: list[str], width: float) -> int:
    """How many rows `labels`' buttons take, placed side by side while they fit in `width`
    (as variants_block places them; a label wider than `width` is wrapped, in rows of its
    own)."""
    style = imgui.get_style()
    rows, x = 0, None
    for label in labels:
        need = imgui.calc_text_size(label).x + 2 * style.frame_padding.x
        if need > width:  # wrapped over several lines (Widgets.button), alone in its row
            rows, x = rows + -(-need // max(width, 1.0)), width
        elif x is None or x + style.item_spacing.x + need > width:
            rows, x = rows + 1, need
        else:
            x += style.item_spacing.x + need
    return rows


def draw(pc: PanelContext, lesson, titles: list[str], index: int, error: str | None,
         md: Markdown, exercise=None, picture=None, scene=None):
    tr, ui = pc.tr, pc.ui
    if lesson is not _SHOWN.get(imgui.get_id("lesson")):  # a new lesson: from its top
        imgui.set_scroll_y(0.0)
        _SHOWN[imgui.get_id("lesson")] = lesson
    # presentation's lesson strip is short: the navigation on one line (the lessons' list
    # is in the Lesson menu), so that the exercise box below it is in sight
    action = navigation(pc, titles, index, compact=ui.presentation)
    if error:
        imgui.text_colored(imgui.ImVec4(1.0, 0.45, 0.35, 1.0), tr("lesson_error"))
        imgui.text_wrapped(error)
    if lesson is None:
        if not titles:
            imgui.text_wrapped(tr("no_lessons"))
        return action
    if exercise is not None:  # at the top, in sight: the task, the answer, the hints
        action = exercise_box.draw(pc, exercise, md) or action
    imgui.separator()
    md.render(f"## {lesson_title(lesson, ui.lang)}")
    if lesson.variants:  # before the text, which speaks of them
        k = variants_block(pc, lesson, picture, scene)
        if k is not None:
            action = ("variant", k)
        imgui.separator()
    md.render(lesson_text(lesson, ui.lang))
    return action
