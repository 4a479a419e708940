"""The main menu bar: file, lessons, panels, views, display, screenshot, help; the status
line at its right. Panel and view toggles change the UiState directly; what the viewer must
do comes back as actions, named as in app/ui/actions.py's table (which gives each item its
label and its shortcut):

    height, actions = draw(pc, deck, fullscreen, recent)
    actions: ("goto", i), ("open", path), ("lang", "eu"), ("next",), ("save",), ...
"""

from __future__ import annotations

from pathlib import Path

from imgui_bundle import imgui

from .. import actions as table
from .. import view_actions
from ..state import EDIT_PANELS, INFO_PANELS, VIEWS, PanelContext
from .exercise_box import overview_menu
from .lesson import lesson_title


def item(pc: PanelContext, out: list, name: str, selected: bool = False) -> None:
    """The action `name`'s menu item: its label and shortcut from the table."""
    a = table.find(name)
    if imgui.menu_item(pc.tr(a.label), table.shortcut(a), selected)[0]:
        out.append((name,))


def draw(pc: PanelContext, deck, fullscreen: bool = False, recent: list[str] | None = None,
         exercises=None) -> tuple[float, list[tuple]]:
    ui = pc.ui
    actions: list[tuple] = []
    if not imgui.begin_main_menu_bar():
        return 0.0, actions
    if imgui.begin_menu(ui.tr("menu_file")):
        item(pc, actions, "open_dialog")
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
        item(pc, actions, "save")
        item(pc, actions, "save_all")
        imgui.separator()
        imgui.text_disabled(ui.tr("output_folder", path=str(ui.shot_dir)))
        if imgui.menu_item(ui.tr("choose_output"), "", False)[0]:
            actions.append(("choose_output",))
        if imgui.menu_item(ui.tr("open_output"), "", False)[0]:
            actions.append(("open_output",))
        imgui.separator()
        item(pc, actions, "quit")
        imgui.end_menu()
    lesson_menu = imgui.begin_menu(ui.tr("menu_lesson"))
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    pc.w.rects["menu.lesson"] = (mn.x, mn.y, mx.x, mx.y)
    if lesson_menu:
        for i, path in enumerate(deck.paths):
            lesson = deck.lessons.get(path)
            name = lesson_title(lesson, ui.lang) if lesson is not None else path.stem
            number = path.stem.split("-", 1)[0]  # the file's own number: 04b sits after 04
            if imgui.menu_item(f"{number}  {name}##lesson{i}", "", i == deck.index)[0]:
                actions.append(("goto", i))
        if exercises is not None:  # every exercise: solved, hints used (the exercise box)
            actions += overview_menu(pc, deck, exercises)
        imgui.separator()
        for name in ("prev", "next", "reset", "undo", "redo"):
            item(pc, actions, name)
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
        view_actions.menu_items(pc, actions)  # overlays, big picture, A/B, UI scale
        imgui.end_menu()
    if imgui.begin_menu(ui.tr("menu_display")):
        item(pc, actions, "presentation", ui.presentation)
        item(pc, actions, "fullscreen", fullscreen)
        imgui.separator()
        for lang in ("eu", "en"):
            if imgui.menu_item(ui.tr(f"lang_{lang}"), "", ui.lang == lang)[0]:
                actions.append(("lang", lang))
        imgui.end_menu()
    if imgui.begin_menu(ui.tr("menu_screenshot")):
        item(pc, actions, "screenshot")
        item(pc, actions, "copy_picture")
        imgui.end_menu()
    if imgui.begin_menu(ui.tr("menu_help")):
        item(pc, actions, "help", ui.show_help)
        imgui.end_menu()
    if ui.status:
        imgui.same_line(0, 30)
        imgui.text_disabled(ui.status)
    height = imgui.get_window_height()
    imgui.end_main_menu_bar()
    return height, actions
