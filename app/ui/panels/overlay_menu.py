"""The views toolbar's "Overlays" button: a popup with a checkbox per overlay and view
(lights, wireframe, vertex and face normals over the gpu, cpu and fixed-function views; the
difference view never takes one) and whether window screenshots keep them.

    draw(pc, views)           `views`: the views on screen, in order
    toggle(ui, kind)          what the keys L, W and N do: `kind` on or off in every view
"""

from __future__ import annotations

from imgui_bundle import imgui

from ..state import PanelContext
from .overlay_view import KINDS, OVERLAID_VIEWS

LABELS = {"lights": "ov_lights", "wire": "ov_wire", "vertex_normals": "ov_vertex_normals",
          "face_normals": "ov_face_normals"}


def toggle(ui, kind: str, views=OVERLAID_VIEWS[:2]) -> None:
    """`kind` off in every view of `views` where one shows it, else on in all of them."""
    on = any(kind in ui.overlays.get(v, set()) for v in views)
    for v in views:
        shown = set(ui.overlays.get(v, set()))
        if on:
            shown.discard(kind)
        else:
            shown.add(kind)
        ui.overlays[v] = shown


def draw(pc: PanelContext, views: list[str]) -> None:
    ui, w = pc.ui, pc.w
    if w.button("overlays.open", ui.tr("overlays")):
        imgui.open_popup("overlays.popup")
    if imgui.is_item_hovered():
        imgui.set_tooltip(ui.tr("overlays_help"))
    if not imgui.begin_popup("overlays.popup"):
        return
    shown_views = [v for v in OVERLAID_VIEWS if v in views]
    flags = imgui.TableFlags_.sizing_fixed_fit | imgui.TableFlags_.row_bg
    if shown_views and imgui.begin_table("overlays.table", 1 + len(shown_views), flags):
        imgui.table_setup_column("")
        for v in shown_views:
            imgui.table_setup_column(ui.tr(f"view_{v}"))
        imgui.table_headers_row()
        for kind in KINDS:
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text(ui.tr(LABELS[kind]))
            for v in shown_views:
                imgui.table_next_column()
                current = kind in ui.overlays.get(v, set())
                changed, on = w.checkbox(f"overlays.{v}.{kind}", "", current)
                if changed:
                    shown = set(ui.overlays.get(v, set()))
                    (shown.add if on else shown.discard)(kind)
                    ui.overlays[v] = shown
        imgui.end_table()
    _, ui.shot_overlays = w.checkbox("overlays.in_shots", ui.tr("ov_in_shots"),
                                     ui.shot_overlays)
    imgui.push_text_wrap_pos(imgui.get_font_size() * 26)
    imgui.text_disabled(ui.tr("overlays_help"))
    imgui.text_disabled(ui.tr("ov_drag_hint"))
    imgui.pop_text_wrap_pos()
    imgui.end_popup()
