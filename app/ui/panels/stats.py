"""Statistics: frame time, each renderer's time, the view size and the scene's Features
(which program the gpu compiled, which terms the cpu evaluated)."""

from __future__ import annotations

from imgui_bundle import imgui

from ..state import PanelContext


def draw(pc: PanelContext, stats: dict[str, str]) -> None:
    flags = imgui.TableFlags_.row_bg
    if imgui.begin_table("stats.table", 2, flags):
        for key, value in stats.items():
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text(pc.tr(key))
            imgui.table_next_column()
            imgui.text_wrapped(value)
        imgui.end_table()
