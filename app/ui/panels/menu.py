"""The main menu bar: lessons, panels, views, display, screenshot; the status line at its
right. Panel, view and language toggles change the UiState directly; what the viewer must
do (change lesson, reset, quit, take a screenshot...) comes back as actions:

    height, actions = draw(pc, deck, fixed_available)
    actions: ("goto", i), ("prev",), ("next",), ("reset",), ("quit",), ("reset_camera",),
             ("screenshot",), ("fullscreen",), ("lang", "eu"), ("undo",), ("redo",),
             ("save",), ("open", path)
"""

from __future__ import annotations

from pathlib import Path

from imgui_bundle import imgui

from ..state import EDIT_PANELS, INFO_PANELS, VIEWS, PanelContext
from .lesson import lesson_title


def draw(pc: PanelContext, deck, fullscreen: bool = False, recent: list[str] | None = None,
         exercises=None) -> tuple[float, list[tuple]]:
    ui = pc.ui
    actions: list[tuple] = []
    if not imgui.begin_main_menu_bar():
        return 0.0, actions
    if imgui.begin_menu(ui.tr("menu_lesson")):
        for i, path in enumerate(deck.paths):
            lesson = deck.lessons.get(path)
            name = lesson_title(lesson, ui.lang) if lesson is not None else path.stem
            number = path.stem.split("-", 1)[0]  # the file's own number: 04b sits after 04
            if imgui.menu_item(f"{number}  {name}##lesson{i}", "", i == deck.index)[0]:
                actions.append(("goto", i))
        if exercises is not None:
            from .exercise_box import overview_menu  # noqa: PLC0415

            actions += overview_menu(pc, deck, exercises)
        imgui.separator()
        if imgui.menu_item(ui.tr("prev_lesson"), "PgUp", False)[0]:
            actions.append(("prev",))
        if imgui.menu_item(ui.tr("next_lesson"), "PgDn", False)[0]:
            actions.append(("next",))
        if imgui.menu_item(ui.tr("reset_lesson"), "Ctrl+Home", False)[0]:
            actions.append(("reset",))
        if imgui.menu_item(ui.tr("undo"), "Ctrl+Z", False)[0]:
            actions.append(("undo",))
        if imgui.menu_item(ui.tr("redo"), "Ctrl+Y", False)[0]:
            actions.append(("redo",))
        imgui.separator()
        if imgui.menu_item(ui.tr("save_lesson"), "Ctrl+S", False)[0]:
            actions.append(("save",))
        if imgui.begin_menu(ui.tr("menu_recent")):
            for k, path in enumerate(recent or []):
                if imgui.menu_item(f"{Path(path).name}##recent{k}", "", False)[0]:
                    actions.append(("open", path))
                if imgui.is_item_hovered():
                    imgui.set_tooltip(path)
            if not recent:
                imgui.text_disabled(ui.tr("no_recent"))
            imgui.end_menu()
        imgui.separator()
        if imgui.menu_item(ui.tr("quit"), "Ctrl+Q", False)[0]:
            actions.append(("quit",))
        imgui.end_menu()
    if imgui.begin_menu(ui.tr("menu_panels")):
        for name in EDIT_PANELS + INFO_PANELS:
            on = name in ui.open_panels
            if imgui.menu_item(ui.tr(f"panel_{name}"), "", on)[0]:
                (ui.open_panels.discard if on else ui.open_panels.add)(name)
        imgui.end_menu()
    if imgui.begin_menu(ui.tr("menu_views")):
        for name in VIEWS:
            if imgui.menu_item(ui.tr(f"view_{name}"), "", bool(ui.views.get(name)))[0]:
                ui.views[name] = not ui.views.get(name)
        imgui.separator()
        if imgui.menu_item(ui.tr("reset_camera"), "", False)[0]:
            actions.append(("reset_camera",))
        imgui.end_menu()
    if imgui.begin_menu(ui.tr("menu_display")):
        if imgui.menu_item(ui.tr("presentation"), "F5", ui.presentation)[0]:
            ui.presentation = not ui.presentation
        if imgui.menu_item(ui.tr("fullscreen"), "F11", fullscreen)[0]:
            actions.append(("fullscreen",))
        imgui.separator()
        for lang in ("eu", "en"):
            if imgui.menu_item(ui.tr(f"lang_{lang}"), "", ui.lang == lang)[0]:
                actions.append(("lang", lang))
        imgui.end_menu()
    if imgui.begin_menu(ui.tr("menu_screenshot")):
        if imgui.menu_item(ui.tr("screenshot"), "F12", False)[0]:
            actions.append(("screenshot",))
        imgui.end_menu()
    if imgui.begin_menu(ui.tr("menu_help")):
        if imgui.menu_item(ui.tr("help_title"), "F1", ui.show_help)[0]:
            ui.show_help = not ui.show_help
        imgui.end_menu()
    if ui.status:
        imgui.same_line(0, 30)
        imgui.text_disabled(ui.status)
    height = imgui.get_window_height()
    imgui.end_main_menu_bar()
    return height, actions
