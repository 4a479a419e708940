"""The lesson: title, text (Markdown with LaTeX), the exercise, moving between lessons
(also PageUp / PageDown and the arrow keys) and reset to the lesson's state.

The exercise, at the top where it stays in sight: the student's error against the target
(max abs, in 1/255, judged on a thread: "kalkulatzen..." until the answer is for the scene
on screen), the tolerance, "Ondo!" once within it, and a button that shows the target
picture beside the student's. Its hint and answer follow the lesson's text.

The lesson's pictures, when it compares variants: its reference picture (the variants side
by side, lessons/NN-slug.png), which is what the text's "left" and "right" speak of, each
part numbered, and a button per variant; a click on a part or its button puts that variant
in the views (an edit like any other: kept, undone with Ctrl+Z).

Returns what the user asked for: None, ("goto", index), ("reset", None) or
("variant", index)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from imgui_bundle import imgui

from ...analysis.reference import GAP
from ...core.frame import read_png
from ..state import PanelContext
from ..views import ImageTexture
from .markdown import Markdown

GREEN = (0.45, 0.9, 0.45, 1.0)
AMBER = (1.0, 0.7, 0.35, 1.0)
GREY = (0.65, 0.65, 0.65, 1.0)
BADGE = (0.13, 0.5, 0.22, 1.0)  # behind "Ondo!"
ACTIVE = (0.26, 0.59, 0.98, 1.0)  # the button of the variant in the views
PICTURE_MAX_H = 200.0  # the two pictures side by side, at most this tall
PICTURE_MIN_H = 64.0  # and at least this, the panel scrolling when it is short
BUTTONS_BESIDE_W = 260.0  # room right of the lesson's picture for its variants' buttons


@dataclass
class ExerciseView:
    """What the panel shows of the exercise: the status (app/ui/exercise.py) and the two
    pictures' textures (ImageTexture, None until rendered)."""

    status: object  # ExerciseStatus
    target: object | None = None
    attempt: object | None = None
    target_failure: str | None = None


def exercise_view(vs, lesson, scene) -> ExerciseView | None:
    """What the panel shows of the view set's exercise (app/ui/viewset.py) for `scene`
    (None without an exercise)."""
    status = vs.exercise.status(lesson, scene)
    if status is None:
        return None
    target = vs.target_tex if vs.target_shown is lesson and vs.target_tex.has_image else None
    attempt = vs.attempt_tex if vs.attempt_shown is not None and \
        vs.attempt_shown.lesson is lesson and vs.attempt_tex.has_image else None
    got = vs.exercise.target(lesson)
    return ExerciseView(status, target, attempt, got[1] if got is not None else None)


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


def navigation(pc: PanelContext, titles: list[str], index: int):
    """Previous / n of N / next / reset, and the list as a combo: the action asked for."""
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


def _fmt(x: float) -> str:
    return f"{x:.0f}" if abs(x - round(x)) < 1e-9 else f"{x:.1f}"


def exercise_block(pc: PanelContext, view: ExerciseView) -> None:
    """The exercise's state in two lines and the target button; the pictures when asked."""
    w, tr, ui = pc.w, pc.tr, pc.ui
    st = view.status
    tol = _fmt(st.tolerance)
    if st.failure:
        state, line, colour = "failed", tr("exercise_failed", error=st.failure), AMBER
    elif st.computing:
        state, line, colour = "computing", tr("exercise_judging"), GREY
    elif st.solved:
        state, line, colour = "solved", tr("exercise_solved"), GREEN
    else:
        state, line, colour = "above", tr("exercise_above"), AMBER
    error = tr("computing") if st.error is None else f"{_fmt(st.error)}/255"
    imgui.text(tr("exercise_error", error=error, tolerance=tol))
    w.values["exercise.error"] = st.error
    # the state, coloured (wrapped in a narrow panel), and the button beside it if it fits
    label = tr("hide_target") if ui.show_target else tr("show_target")
    style = imgui.get_style()
    need = imgui.calc_text_size(label).x + 2 * style.frame_padding.x + style.item_spacing.x
    beside = imgui.calc_text_size(line).x + need <= imgui.get_content_region_avail().x
    if state == "solved":  # a badge: the one state that must stand out
        pad = 3.0
        pos = imgui.get_cursor_screen_pos()
        size = imgui.calc_text_size(line, False, -1.0 if beside
                                    else imgui.get_content_region_avail().x)
        imgui.get_window_draw_list().add_rect_filled(
            imgui.ImVec2(pos.x - pad, pos.y - 1), imgui.ImVec2(pos.x + size.x + pad,
                                                               pos.y + size.y + 1),
            imgui.get_color_u32(imgui.ImVec4(*BADGE)), 3.0)
        colour = (1.0, 1.0, 1.0, 1.0)
    imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(*colour))
    if beside:
        imgui.text(line)
        imgui.same_line()
    else:
        imgui.text_wrapped(line)
    imgui.pop_style_color()
    w.values["exercise.state"] = state
    if w.button("exercise.target", label):
        ui.show_target = not ui.show_target
    if ui.show_target:
        _pictures(pc, view)


def _pictures(pc: PanelContext, view: ExerciseView) -> None:
    tr = pc.tr
    pics = [(tr("exercise_target"), view.target), (tr("exercise_yours"), view.attempt)]
    ref = view.target or view.attempt
    aspect = ref.size[0] / ref.size[1] if ref is not None else 1.0
    spacing = imgui.get_style().item_spacing.x
    pw = max((imgui.get_content_region_avail().x - spacing) / 2, 16.0)
    ph = pw / aspect
    # in sight below the buttons: no taller than what the panel has left (and a cap)
    room = imgui.get_content_region_avail().y - imgui.get_text_line_height_with_spacing() \
        - imgui.get_style().item_spacing.y
    top = min(PICTURE_MAX_H, max(room, PICTURE_MIN_H))
    if ph > top:
        ph, pw = top, top * aspect
    for k, (label, tex) in enumerate(pics):
        if k:
            imgui.same_line()
        imgui.begin_group()
        imgui.text_disabled(label)
        if tex is not None:
            imgui.image(imgui.ImTextureRef(tex.glo), imgui.ImVec2(pw, ph))
        else:
            imgui.dummy(imgui.ImVec2(pw, ph))
            mn = imgui.get_item_rect_min()
            dl = imgui.get_window_draw_list()
            dl.add_rect(mn, imgui.get_item_rect_max(), imgui.get_color_u32(
                imgui.ImVec4(*GREY)))
            text = view.target_failure if k == 0 and view.target_failure else tr("computing")
            dl.add_text(imgui.ImVec2(mn.x + 4, mn.y + 4), imgui.get_color_u32(
                imgui.ImVec4(*GREY)), text)
        mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        pc.w.rects[f"exercise.picture.{'target' if k == 0 else 'yours'}"] = (mn.x, mn.y,
                                                                            mx.x, mx.y)
        imgui.end_group()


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
         md: Markdown, exercise: ExerciseView | None = None, picture=None,
         scene=None):
    tr, ui = pc.tr, pc.ui
    action = navigation(pc, titles, index)
    if error:
        imgui.text_colored(imgui.ImVec4(1.0, 0.45, 0.35, 1.0), tr("lesson_error"))
        imgui.text_wrapped(error)
    if lesson is None:
        if not titles:
            imgui.text_wrapped(tr("no_lessons"))
        return action
    if exercise is not None:
        imgui.separator_text(tr("exercise"))
        exercise_block(pc, exercise)
    imgui.separator()
    md.render(f"## {lesson_title(lesson, ui.lang)}")
    if lesson.variants:  # before the text, which speaks of them
        k = variants_block(pc, lesson, picture, scene)
        if k is not None:
            action = ("variant", k)
        imgui.separator()
    md.render(lesson_text(lesson, ui.lang))
    ex = lesson.exercise
    if ex is not None:
        imgui.separator_text(tr("exercise"))
        hint = (ex.hint_en or ex.hint) if ui.lang == "en" else ex.hint
        answer = (ex.answer_en or ex.answer) if ui.lang == "en" else ex.answer
        if hint:
            _, ui.show_hint = pc.w.checkbox("lesson.hint", tr("hint"), ui.show_hint)
            if ui.show_hint:
                md.render(hint)
        if answer:
            _, ui.show_answer = pc.w.checkbox("lesson.answer", tr("answer"), ui.show_answer)
            if ui.show_answer:
                md.render(answer)
    return action
