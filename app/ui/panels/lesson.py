"""The lesson: title, text (Markdown with LaTeX), the exercise's hint and answer, moving
between lessons (also PageUp / PageDown and the arrow keys) and reset to the lesson's state.

Returns what the user asked for: None, ("goto", index) or ("reset", None)."""

from __future__ import annotations

from imgui_bundle import imgui

from ..state import PanelContext
from .markdown import Markdown


def lesson_title(lesson, lang: str) -> str:
    return (lesson.title_en or lesson.title) if lang == "en" else lesson.title


def lesson_text(lesson, lang: str) -> str:
    return (lesson.text_en or lesson.text) if lang == "en" else lesson.text


def navigation(pc: PanelContext, titles: list[str], index: int):
    """Previous / n of N / next / reset, and the list as a combo: the action asked for."""
    w, tr = pc.w, pc.tr
    action = None
    total = len(titles)
    if w.button("lesson.prev", "« " + tr("prev_lesson")) and index > 0:
        action = ("goto", index - 1)
    imgui.same_line()
    imgui.text(tr("lesson_n_of", n=index + 1 if total else 0, total=total))
    imgui.same_line()
    if w.button("lesson.next", tr("next_lesson") + " »") and index < total - 1:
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


def draw(pc: PanelContext, lesson, titles: list[str], index: int, error: str | None,
         md: Markdown):
    tr, ui = pc.tr, pc.ui
    action = navigation(pc, titles, index)
    if error:
        imgui.text_colored(imgui.ImVec4(1.0, 0.45, 0.35, 1.0), tr("lesson_error"))
        imgui.text_wrapped(error)
    if lesson is None:
        if not titles:
            imgui.text_wrapped(tr("no_lessons"))
        return action
    imgui.separator()
    md.render(f"## {lesson_title(lesson, ui.lang)}\n\n{lesson_text(lesson, ui.lang)}")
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
