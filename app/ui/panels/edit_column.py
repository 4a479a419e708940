"""The edit column at the left: the open edit panels (shading, lights, light model,
material, blending, fog) under collapsing headers, each a function of the Scene.

    scene = draw(pc, scene, rect, owner)

`owner` (the lesson's path) is pushed on imgui's id stack: a widget of one lesson is never
the same imgui item as the same widget of another, so a text field still being typed in when
the page turns cannot put its value into the next lesson.
"""

from __future__ import annotations

from imgui_bundle import imgui

from ...core.model import Scene
from ..state import EDIT_PANELS, PanelContext
from . import blend, fog, light_model, lights, material, shading
from .widgets import fixed_window

MODULES = {"shading": shading, "lights": lights, "light_model": light_model,
           "material": material, "blend": blend, "fog": fog}


def draw(pc: PanelContext, scene: Scene, rect, owner) -> Scene:
    ui = pc.ui
    if fixed_window("edit", rect, ui.tr("scene_title")):
        # where its content may reach (left of the scrollbar): tests hold widgets to it
        pos, avail = imgui.get_cursor_screen_pos(), imgui.get_content_region_avail()
        win = imgui.get_window_pos()
        pc.w.rects["window.edit"] = (win.x, win.y, pos.x + avail.x,
                                     win.y + imgui.get_window_size().y)
        imgui.push_id(f"lesson:{owner}")
        for name in EDIT_PANELS:
            if name not in ui.open_panels:
                continue
            if imgui.collapsing_header(f"{ui.tr('panel_' + name)}###hdr.{name}",
                                       imgui.TreeNodeFlags_.default_open):
                imgui.push_id(name)
                imgui.push_item_width(-imgui.get_content_region_avail().x * 0.45)
                scene = MODULES[name].draw(scene, pc)
                imgui.pop_item_width()
                imgui.pop_id()
        imgui.pop_id()
    imgui.end()
    return scene
