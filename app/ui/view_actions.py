"""What the views' keys and menu items do (their rows are in app/ui/actions.py's table):
the overlays on and off (L, W, N), the big picture (F, or a double-click on a view), the
UI scale (Ctrl+plus, Ctrl+minus, Ctrl+0), "render at screen resolution" and the A/B split
against the lesson's own scene.

    do(ui, name, *args)          from ViewerApp.do, for a name in NAMES
    menu_items(pc, out)          the views menu's items for them
"""

from __future__ import annotations

from imgui_bundle import imgui

from . import actions as table
from .layouts import screen_resolution
from .panels import overlay_menu

UI_SCALES = (0.75, 0.85, 1.0, 1.15, 1.3, 1.5, 1.75, 2.0, 2.5)  # Ctrl+plus / Ctrl+minus steps
NAMES = ("big", "overlay_lights", "overlay_wire", "overlay_normals", "ui_bigger",
         "ui_smaller", "ui_reset", "screen_res", "ab_split")


def step_scale(scale: float, steps: int) -> float:
    """The UI scale `steps` steps up (or down) the ladder from `scale`, within it."""
    near = min(range(len(UI_SCALES)), key=lambda k: abs(UI_SCALES[k] - scale))
    return UI_SCALES[min(max(near + steps, 0), len(UI_SCALES) - 1)]


def do(ui, name: str, *args) -> None:
    if name == "big":
        view = args[0] if args else (ui.hover.view if ui.hover is not None else "gpu")
        ui.big_view = None if ui.big_view is not None else view
    elif name == "overlay_lights":
        overlay_menu.toggle(ui, "lights")
    elif name == "overlay_wire":
        overlay_menu.toggle(ui, "wire")
    elif name == "overlay_normals":
        overlay_menu.toggle(ui, "vertex_normals")
        overlay_menu.toggle(ui, "face_normals")
    elif name == "ui_bigger":
        ui.ui_scale = step_scale(ui.ui_scale, +1)
    elif name == "ui_smaller":
        ui.ui_scale = step_scale(ui.ui_scale, -1)
    elif name == "ui_reset":
        ui.ui_scale = 1.0
    elif name == "screen_res":
        ui.screen_res = not args[0] if args else not bool(ui.screen_res)
    elif name == "ab_split":
        ui.ab_split = not ui.ab_split


def menu_items(pc, out: list) -> None:
    """The views menu's items: the overlays, the big picture, the A/B split, the render
    size; and the UI scale."""
    ui = pc.ui
    screen_res = screen_resolution(ui, tuple(pc.lesson.size) if pc.lesson else None)

    def item(name: str, selected: bool = False) -> None:
        a = table.find(name)
        if imgui.menu_item(pc.tr(a.label), table.shortcut(a), selected)[0]:
            out.append((name,) if name != "screen_res" else (name, screen_res))

    imgui.separator()
    on = ui.overlays.get("gpu", set()) | ui.overlays.get("cpu", set())
    item("overlay_lights", "lights" in on)
    item("overlay_wire", "wire" in on)
    item("overlay_normals", "vertex_normals" in on)
    imgui.separator()
    item("big", ui.big_view is not None)
    item("ab_split", ui.ab_split)
    item("screen_res", screen_res)
    imgui.separator()
    item("ui_bigger")
    item("ui_smaller")
    item("ui_reset")
    imgui.text_disabled(pc.tr("ui_scale_now", scale=f"{ui.ui_scale:.2f}"))
