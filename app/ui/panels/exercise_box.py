"""The exercise box at the top of the lesson panel (and so in presentation too): the task,
what the student answers with, the feedback and the staged hints in one place, the
lecture's text below it.

    action = draw(pc, ExerciseFrame(box, lesson, scene), md)
    action: None, or ("scene", Scene): put this scene in the views (an undoable edit: a
    match's starting scene, or the solution a lecturer shows)

Per kind:
- match: the error against the target and its state, then what is off (app/analysis/
  exercises.py's feedback) and, when asked, the target, the student's picture and where the
  error is, side by side. Hovering the target shows the pixel's value and, from the target
  scene's own record, the inspector's rows.
- predict: the exercise's picture with its pixel marked, the givens, a field for the number
  (or r, g, b) and a button; after a right answer the pixel's whole computation.
- choose: the picture, a button per option; the option chosen says why it is (not) right.
  Hovering its picture shows only the pixel's value: the inspector's rows would name what
  is to be guessed.
Every kind: the hints one at a time, a lecturer's "show the solution", and once solved the
explanation. Widget ids start with "exercise." (tests drive them with real events).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from imgui_bundle import imgui

from ...analysis import exercises as judge
from ..i18n import strings
from ..state import PanelContext
from .inspector import draw_rows, rgba8, term_lines

GREEN = (0.45, 0.9, 0.45, 1.0)
AMBER = (1.0, 0.7, 0.35, 1.0)
GREY = (0.65, 0.65, 0.65, 1.0)
BADGE = (0.13, 0.5, 0.22, 1.0)
ACTIVE = (0.26, 0.59, 0.98, 1.0)
WRONG = (0.6, 0.3, 0.1, 1.0)
PICTURE_MAX_H = 220.0
PICTURE_MIN_H = 96.0


@dataclass
class ExerciseFrame:
    """What one frame's box shows: the ExerciseBox (app/ui/exercise.py), the lesson and the
    scene in the views."""

    box: object
    lesson: object
    scene: object


def t(pc: PanelContext, key: str, **fmt) -> str:
    text = strings("exercise", pc.ui.lang).get(key, key)
    return text.format(**fmt) if fmt else text


def coloured(text: str, colour) -> None:
    imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(*colour))
    imgui.text_wrapped(text)
    imgui.pop_style_color()


def badge(text: str) -> None:
    """White on green: the one state that must stand out."""
    pad = 3.0
    pos = imgui.get_cursor_screen_pos()
    width = imgui.get_content_region_avail().x
    size = imgui.calc_text_size(text, False, width)
    imgui.get_window_draw_list().add_rect_filled(
        imgui.ImVec2(pos.x - pad, pos.y - 1), imgui.ImVec2(pos.x + size.x + pad,
                                                           pos.y + size.y + 1),
        imgui.get_color_u32(imgui.ImVec4(*BADGE)), 3.0)
    coloured(text, (1.0, 1.0, 1.0, 1.0))


def draw(pc: PanelContext, f: ExerciseFrame, md) -> tuple | None:
    box, lesson = f.box, f.lesson
    ex = box.current(lesson)
    if ex is None:
        return None
    w, ui = pc.w, pc.ui
    action = None
    box.presentation = ui.presentation  # its folding is per mode
    pos = imgui.get_cursor_screen_pos()
    done = box.progress.get(lesson.slug, ex.number)
    n = len(lesson.exercises)
    head = (t(pc, "exercise_n", n=ex.number, total=n) if n > 1 else t(pc, "exercise"))
    head += f": {ex.text('title', ui.lang)} ({t(pc, 'kind_' + ex.kind)})"
    head += f"  ✓ {t(pc, 'solved_mark')}" if done.solved else ""
    # one click folds it away (a lecturer showing the lesson's pictures in presentation)
    imgui.set_next_item_open(not box.folded, imgui.Cond_.always)
    is_open = imgui.collapsing_header(f"{head}###exercise.header")
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    w.rects["exercise.header"] = (mn.x, mn.y, mx.x, mx.y)
    if imgui.is_item_toggled_open() or is_open == box.folded:
        box.folded = not is_open
    w.values["exercise.shown"] = (lesson.slug, ex.number, ex.kind)
    w.values["exercise.folded"] = box.folded
    if box.folded:
        return None
    _selector(pc, box, lesson, ex)
    md.render(ex.text("task", ui.lang))
    if ex.kind == "match":
        action = _match(pc, f, ex, md)
    elif ex.kind == "predict":
        _predict(pc, f, ex, md)
    else:
        _choose(pc, f, ex, md)
    _hints(pc, f, ex, md)
    action = _solution(pc, f, ex, md) or action
    end = imgui.get_cursor_screen_pos()
    w.rects["exercise.box"] = (pos.x, pos.y, pos.x + imgui.get_content_region_avail().x, end.y)
    problem = box.progress.problem
    if problem:
        coloured(problem, AMBER)
    return action


def _selector(pc, box, lesson, ex) -> None:
    n = len(lesson.exercises)
    if n < 2:
        return
    for k, other in enumerate(lesson.exercises, start=1):
        if k > 1:
            imgui.same_line()
        label = f"{k}{' ✓' if box.solved(lesson, other) else ''}"
        on = other is ex
        if on:
            imgui.push_style_color(imgui.Col_.button, imgui.ImVec4(*ACTIVE))
        if pc.w.small_button(f"exercise.select.{k}", label):
            box.select(lesson, k)
        if on:
            imgui.pop_style_color()
        if imgui.is_item_hovered():
            imgui.set_tooltip(f"{other.text('title', pc.ui.lang)} "
                              f"({t(pc, 'kind_' + other.kind)})")


# --- pictures --------------------------------------------------------------------------------


def _fit(size, count: int) -> tuple[float, float]:
    """A picture's size on screen, `count` of them side by side in the panel's width."""
    spacing = imgui.get_style().item_spacing.x
    pw = max((imgui.get_content_region_avail().x - spacing * (count - 1)) / count, 16.0)
    ph = pw * size[1] / size[0]
    # at most PICTURE_MAX_H, and half of the panel's height: the feedback above the pictures
    # stays in sight with them in a short panel (the panel scrolls for the rest)
    top = min(PICTURE_MAX_H, max(imgui.get_window_height() * 0.5, PICTURE_MIN_H))
    if ph > top:
        ph, pw = top, top * size[0] / size[1]
    return pw, ph


def _image(pc, wid: str, tex, size_on_screen, label: str, failure: str | None = None):
    """One captioned picture (a placeholder while it is rendered); its rect is recorded.
    Returns the lesson-size pixel under the mouse, or None."""
    pw, ph = size_on_screen
    imgui.begin_group()
    imgui.text_disabled(label)
    if tex is not None:
        imgui.image(imgui.ImTextureRef(tex.glo), imgui.ImVec2(pw, ph))
    else:
        imgui.dummy(imgui.ImVec2(pw, ph))
        mn = imgui.get_item_rect_min()
        dl = imgui.get_window_draw_list()
        dl.add_rect(mn, imgui.get_item_rect_max(), imgui.get_color_u32(imgui.ImVec4(*GREY)))
        dl.add_text(imgui.ImVec2(mn.x + 4, mn.y + 4), imgui.get_color_u32(imgui.ImVec4(*GREY)),
                    failure or t(pc, "computing"))
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    pc.w.rects[wid] = (mn.x, mn.y, mx.x, mx.y)
    hovered = imgui.is_item_hovered()
    imgui.end_group()
    if not hovered or tex is None:
        return None
    m = imgui.get_mouse_pos()
    w, h = tex.size
    x = int((m.x - mn.x) / max(mx.x - mn.x, 1.0) * w)
    y = int((m.y - mn.y) / max(mx.y - mn.y, 1.0) * h)
    return (min(max(x, 0), w - 1), min(max(y, 0), h - 1))


def _mark(rect, size, pixel, colour=(1.0, 0.9, 0.2, 1.0)) -> None:
    """A ring and a cross on the picture where `pixel` (lesson size) is."""
    x0, y0, x1, y1 = rect
    cx = x0 + (pixel[0] + 0.5) / size[0] * (x1 - x0)
    cy = y0 + (pixel[1] + 0.5) / size[1] * (y1 - y0)
    dl = imgui.get_window_draw_list()
    c = imgui.get_color_u32(imgui.ImVec4(*colour))
    dark = imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 0.8))
    r = max(4.0, (x1 - x0) / size[0] * 1.5)
    dl.add_circle(imgui.ImVec2(cx, cy), r + 1, dark, 0, 3.0)
    dl.add_circle(imgui.ImVec2(cx, cy), r, c, 0, 1.5)
    for d in ((-r - 5, 0, -r, 0), (r, 0, r + 5, 0), (0, -r - 5, 0, -r), (0, r, 0, r + 5)):
        dl.add_line(imgui.ImVec2(cx + d[0], cy + d[1]), imgui.ImVec2(cx + d[2], cy + d[3]), c,
                    1.5)


def _pixel_tooltip(pc, which: str, f, ex, pixel, picture: np.ndarray | None,
                   rows: bool) -> None:
    """The hovered pixel's value and (rows) the record's rows, in a tooltip; recorded in
    w.values["exercise.hover.<which>"] for the tests."""

    x, y = pixel
    value = picture[y, x] if picture is not None else None
    shown = {"pixel": (x, y), "rgba8": None if value is None else tuple(int(c) for c in value)}
    imgui.begin_tooltip()
    imgui.text(t(pc, "hover_pixel", x=x, y=y, rgba="…" if value is None else rgba8(value)))
    if rows:
        rec = f.box.record(ex, which, x, y)
        if rec is None:
            imgui.text_disabled(t(pc, "computing"))
        else:
            lines = term_lines(rec, pc.tr)
            shown["rows"] = lines
            shown["record_rgba8"] = tuple(int(c) for c in rec.rgba8)
            draw_rows(lines, f"exercise.hover.{which}", wrap=False)
    imgui.end_tooltip()
    pc.w.values[f"exercise.hover.{which}"] = shown


def _picture_array(box, ex, which: str):
    got = box.work.get("picture", (which, id(ex)))
    return None if got is None else got[0]


# --- match -------------------------------------------------------------------------------------


def _match(pc, f: ExerciseFrame, ex, md) -> tuple | None:
    w, ui, box, lesson, scene = pc.w, pc.ui, f.box, f.lesson, f.scene
    action = None
    if ex.scene != lesson.scene:  # it starts elsewhere: one click puts its scene in the views
        if w.button("exercise.start", t(pc, "start_scene")):
            action = ("scene", ex.scene)
        if imgui.is_item_hovered():
            imgui.set_tooltip(t(pc, "start_scene_help"))
    check = box.match_check(lesson, scene)
    v = check.verdict if check is not None else None
    if box.waits_for_start(lesson, ex, scene):
        check = v = None
        state = "not_started"
        coloured(t(pc, "not_started"), GREY)
    elif check is not None and check.failure:
        state = "failed"
        coloured(t(pc, "failed", error=check.failure), AMBER)
    elif v is None:
        state = "computing"
        coloured(t(pc, "judging") + "  " + t(pc, "error_line", error="…",
                                               tol=_tol(ex.tolerance)), GREY)
    else:
        state = _verdict(pc, v, md)
    w.values["exercise.state"] = state
    w.values["exercise.error"] = None if v is None else v.error
    label = t(pc, "hide_target") if ui.show_target else t(pc, "show_target")
    if w.button("exercise.target", label):
        ui.show_target = not ui.show_target
    if ui.show_target:
        box.want_target(ex)
        attempt, diff = box.attempt_textures(lesson, scene)
        show_diff = v is not None and not v.correct
        pics = [("target", box.target_texture(ex), t(pc, "target")),
                ("yours", attempt, t(pc, "yours"))]
        if show_diff:
            pics.append(("diff", diff, t(pc, "difference")))
        # three across where each gets 160 px, else the difference under the other two
        across = len(pics) if imgui.get_content_region_avail().x / len(pics) >= 160 else 2
        size = _fit(ex.size, across)
        for k, (name, tex, caption) in enumerate(pics):
            if k % across:
                imgui.same_line()
            failure = box.picture_failure(ex, "target") if name == "target" else None
            hovered = _image(pc, f"exercise.picture.{name}", tex, size, caption, failure)
            if name == "diff" and v.worst is not None:
                _mark(w.rects["exercise.picture.diff"], ex.size, v.worst, (0.0, 1.0, 1.0, 1.0))
            if hovered is not None and name == "target":
                _pixel_tooltip(pc, "target", f, ex, hovered, _picture_array(box, ex, "target"),
                               rows=ex.target is not None)
            elif hovered is not None and name == "diff":
                imgui.set_tooltip(t(pc, "difference_help"))
        coloured(t(pc, "hover_target"), GREY)
    return action


def _verdict(pc, v, md) -> str:
    """A verdict's lines: the first (the error and the tolerance, or the option) as a badge
    when right, amber when not; then where, which term and, once solved, the explanation.
    Its state for the tests."""
    lines = v.lines(pc.ui.lang)
    (badge if v.correct else lambda s: coloured(s, AMBER))(lines[0])
    _record(pc.w, "exercise.verdict")
    for line in lines[1:]:
        md.render(line)
    return "solved" if v.correct else "above"


def _record(w, wid: str) -> None:
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    w.rects[wid] = (mn.x, mn.y, mx.x, mx.y)


def _tol(x: float) -> str:
    return f"{x:.0f}" if abs(x - round(x)) < 1e-9 else f"{x:.1f}"


# --- predict -----------------------------------------------------------------------------------


def _predict(pc, f: ExerciseFrame, ex, md) -> None:

    w, box, lesson = pc.w, f.box, f.lesson
    box.want_picture(ex)
    x, y = ex.pixel
    imgui.text_disabled(t(pc, "pixel_is", x=x, y=y))
    size = _fit(ex.size, 1)
    hovered = _image(pc, "exercise.picture.scene", box.picture_texture(ex), size,
                     t(pc, "the_picture"))
    _mark(w.rects["exercise.picture.scene"], ex.size, ex.pixel)
    if hovered is not None:
        _pixel_tooltip(pc, "scene", f, ex, hovered, _picture_array(box, ex, "scene"), rows=False)
    rec = box.record(ex, "scene", x, y)  # the givens and, after the answer, the computation
    if ex.given:
        imgui.text(t(pc, "given") + ":")
        if rec is None:
            imgui.text_disabled(t(pc, "computing"))
        else:
            try:
                given = judge.given_values(ex)
            except ValueError as e:
                given = [("?", str(e))]
            draw_rows([(f"  {s}", v) for s, v in given], "exercise.given", wrap=False)
            w.values["exercise.given"] = given
    k = box.key(lesson, ex)
    what = t(pc, "one_number") if ex.quantity.shape == "scalar" else t(pc, "three_numbers")
    imgui.text(t(pc, "your_answer", what=f"{ex.quantity.symbol}: {what}"))
    text = box.answers.get(k, "")
    forced = w.inject.pop("exercise.answer", None)
    submit = False
    if forced is not None:
        text, submit = str(forced), True
    imgui.set_next_item_width(max(imgui.get_content_region_avail().x
                                  - imgui.calc_text_size(t(pc, "check")).x - 24, 80.0))
    entered, text = imgui.input_text("##exercise.answer", text,
                                     imgui.InputTextFlags_.enter_returns_true)
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    w.rects["exercise.answer"] = (mn.x, mn.y, mx.x, mx.y)
    w.values["exercise.answer"] = text
    box.answers[k] = text
    imgui.same_line()
    if w.button("exercise.check", t(pc, "check")) or entered or submit:
        box.errors[k] = box.answer(lesson, ex, text)
    bad = box.errors.get(k)
    v = box.verdict(lesson, ex)
    state = "none"
    if bad:
        coloured(bad, AMBER)
        state = "bad"
    elif box.judging(lesson, ex):
        coloured(t(pc, "computing"), GREY)
        state = "computing"
    elif v is not None:
        state = _verdict(pc, v, md)
    w.values["exercise.state"] = state
    done = box.progress.get(lesson.slug, ex.number)
    if (v is not None and v.correct) or done.revealed:
        if rec is not None and imgui.collapsing_header(f"{t(pc, 'computation')}"
                                                       "###exercise.computation",
                                                       imgui.TreeNodeFlags_.default_open):
            rows = term_lines(rec, pc.tr)
            top = imgui.get_cursor_screen_pos()
            draw_rows(rows, "exercise.computation", wrap=False)
            end = imgui.get_cursor_screen_pos()
            w.rects["exercise.computation.rows"] = (top.x, top.y, top.x + 10, end.y)
            w.values["exercise.computation"] = rows


# --- choose ------------------------------------------------------------------------------------


def _choose(pc, f: ExerciseFrame, ex, md) -> None:
    w, ui, box, lesson = pc.w, pc.ui, f.box, f.lesson
    box.want_picture(ex)
    size = _fit(ex.size, 1)
    hovered = _image(pc, "exercise.picture.scene", box.picture_texture(ex), size,
                     t(pc, "the_picture"))
    if hovered is not None:
        _pixel_tooltip(pc, "scene", f, ex, hovered, _picture_array(box, ex, "scene"), rows=False)
    v = box.verdict(lesson, ex)
    style = imgui.get_style()
    right = imgui.get_cursor_screen_pos().x + imgui.get_content_region_avail().x
    for k, o in enumerate(ex.options, start=1):
        label = f"{k}. {o.text(ui.lang)}"
        chosen = v is not None and v.option == k
        if k > 1:
            last = imgui.get_item_rect_max().x
            need = imgui.calc_text_size(label).x + 2 * style.frame_padding.x
            if last + style.item_spacing.x + need <= right:
                imgui.same_line()
        if chosen:
            imgui.push_style_color(imgui.Col_.button,
                                   imgui.ImVec4(*(BADGE if o.correct else WRONG)))
        if w.button(f"exercise.option.{k}", label):
            box.answer(lesson, ex, str(k))
        if chosen:
            imgui.pop_style_color()
    state = "none"
    v = box.verdict(lesson, ex)
    if v is not None:
        state = _verdict(pc, v, md)
    w.values["exercise.state"] = state


# --- hints and the solution --------------------------------------------------------------------


def _hints(pc, f: ExerciseFrame, ex, md) -> None:
    box, lesson, ui = f.box, f.lesson, pc.ui
    hints = ex.hint_list(ui.lang)
    if not hints:
        return
    shown = box.hints_shown(lesson, ex)
    for k in range(shown):
        imgui.text_disabled(t(pc, "hint", n=k + 1, total=len(hints)))
        md.render(hints[k])
    if shown < len(hints):
        label = t(pc, "hint" if shown == 0 else "hint_next", n=shown + 1, total=len(hints))
        if pc.w.button("exercise.hint", label):
            box.next_hint(lesson, ex)
    pc.w.values["exercise.hints"] = shown


def _solution(pc, f: ExerciseFrame, ex, md) -> tuple | None:

    box, lesson, ui, w = f.box, f.lesson, pc.ui, pc.w
    done = box.progress.get(lesson.slug, ex.number)
    action = None
    if not done.revealed:
        if w.small_button("exercise.reveal", t(pc, "show_solution")):
            box.reveal(lesson, ex)
        return None
    imgui.separator_text(t(pc, "solution"))
    if ex.kind == "predict":
        x, y = ex.pixel
        rec = box.record(ex, "scene", x, y)
        if rec is None:
            imgui.text_disabled(t(pc, "computing"))
            return None
        lines = judge.solution_lines(ex, ui.lang, explanation=False)
    else:
        lines = judge.solution_lines(ex, ui.lang, explanation=False)
    for line in lines:
        imgui.text_wrapped(line)
    w.values["exercise.solution"] = lines
    if ex.kind == "match" and ex.target is not None and w.button(
            "exercise.apply_solution", t(pc, "apply_solution")):
        action = ("scene", judge.apply_sets(ex.scene, [(s.key, s.value) for s in ex.solution]))
    if ex.explanation:
        md.render(ex.text("explanation", ui.lang))
    return action


# --- the Lesson menu's overview ------------------------------------------------------------


def overview_menu(pc: PanelContext, deck, box) -> list[tuple]:
    """A submenu of every exercise of the lessons read so far: solved or not, the hints
    used; a click goes to the lesson with that exercise shown."""
    actions: list[tuple] = []
    opened = imgui.begin_menu(f"{t(pc, 'overview')}###menu.exercises")
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    pc.w.rects["menu.exercises"] = (mn.x, mn.y, mx.x, mx.y)
    if not opened:
        return actions
    solved = total = 0
    for i, path in enumerate(deck.paths):
        lesson = deck.lessons.get(path)
        if lesson is None:
            continue
        number = path.stem.split("-", 1)[0]
        for ex in lesson.exercises:
            done = box.progress.get(lesson.slug, ex.number)
            total += 1
            solved += done.solved
            mark = "✓" if done.solved else "  "
            label = (f"{mark} {number}.{ex.number}  {ex.text('title', pc.ui.lang)}  "
                     f"({t(pc, 'kind_' + ex.kind)})")
            state = t(pc, "overview_state", solved=t(pc, "yes" if done.solved else "no"),
                      hints=done.hints)
            wid = f"exercise.menu.{lesson.slug}.{ex.number}"
            if imgui.menu_item(f"{label}##{wid}", state, False)[0]:
                box.select(lesson, ex.number)
                actions.append(("goto", i))
            mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            pc.w.rects[wid] = (mn.x, mn.y, mx.x, mx.y)
    imgui.separator()
    imgui.text_disabled(f"{solved} / {total} {t(pc, 'yes')}")
    pc.w.values["exercise.overview"] = (solved, total)
    imgui.end_menu()
    return actions
