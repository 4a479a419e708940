"""F1: the shortcuts and mouse gestures, in the UI's language, in a window over the others.

    draw(pc, (width, height), about)   while ui.show_help; Close, F1 or Escape hides it

`about`: (what, which) lines under the shortcuts: the version, and which OpenGL context
each view draws with (EGL, GLX, WGL, CGL, a hidden window), or why it has none.
"""

from __future__ import annotations

from imgui_bundle import imgui

from .. import actions
from ..state import PanelContext

# the keys' lines come from the action table (app/ui/actions.py), in its order
KEYS: tuple = tuple(a for a in actions.ACTIONS if a.help)
MOUSE: tuple[tuple[str, str], ...] = (
    ("help_m_drag", "help_m_drag_d"),
    ("help_m_wheel", "help_m_wheel_d"),
    ("help_m_hover", "help_m_hover_d"),
    ("help_m_click", "help_m_click_d"),
    ("help_m_type", "help_m_type_d"),
    ("help_m_right", "help_m_right_d"),
    ("help_m_drop", "help_m_drop_d"),
)


def rows(tr) -> list[tuple[str, str]]:
    """Every line of the help, in words: (keys or gesture, what it does)."""
    return actions.help_rows(tr) + [(tr(g), tr(d)) for g, d in MOUSE]


def _table(pc: PanelContext, wid: str, lines: list[tuple[str, str]],
           wrap_first: bool = False) -> None:
    """Two columns; `wrap_first`: the first one wraps too, in 40 % of the width (a long
    gesture would push what it does to a narrow strip at the right)."""
    flags = imgui.TableFlags_.row_bg | imgui.TableFlags_.borders_inner_v
    if imgui.begin_table(wid, 2, flags):
        if wrap_first:
            imgui.table_setup_column("a", imgui.TableColumnFlags_.width_stretch, 0.4)
            imgui.table_setup_column("b", imgui.TableColumnFlags_.width_stretch, 0.6)
        else:
            imgui.table_setup_column("a", imgui.TableColumnFlags_.width_fixed)
            imgui.table_setup_column("b", imgui.TableColumnFlags_.width_stretch)
        for a, b in lines:
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(1.0, 0.85, 0.4, 1.0))
            (imgui.text_wrapped if wrap_first else imgui.text)(a)  # a fixed column: no wrap
            imgui.pop_style_color()
            imgui.table_next_column()
            imgui.text_wrapped(b)
        imgui.end_table()


def draw(pc: PanelContext, window_size: tuple[float, float],
         about: list[tuple[str, str]] | None = None) -> None:
    ui, tr = pc.ui, pc.tr
    if not ui.show_help:
        return
    w, h = window_size
    imgui.set_next_window_size(imgui.ImVec2(min(w - 40, 760 * (1.5 if ui.presentation else 1)),
                                            min(h - 60, 640 * (1.5 if ui.presentation else 1))),
                               imgui.Cond_.always)
    imgui.set_next_window_pos(imgui.ImVec2(w / 2, h / 2), imgui.Cond_.always,
                              imgui.ImVec2(0.5, 0.5))
    imgui.set_next_window_focus()
    flags = imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_saved_settings \
        | imgui.WindowFlags_.no_move
    # opaque: the viewer's windows have no background of their own (see _setup_imgui)
    imgui.push_style_color(imgui.Col_.window_bg, imgui.ImVec4(0.09, 0.09, 0.11, 1.0))
    expanded, still_open = imgui.begin(f"{tr('help_title')}###help", True, flags)
    imgui.pop_style_color()
    if expanded:
        pos, size = imgui.get_window_pos(), imgui.get_window_size()
        pc.w.rects["window.help"] = (pos.x, pos.y, pos.x + size.x, pos.y + size.y)
        lines = rows(tr)
        pc.w.values["help.rows"] = lines
        if pc.w.button("help.close", tr("help_close")):  # first: in sight, however long
            ui.show_help = False
        imgui.separator_text(tr("help_keys"))
        _table(pc, "help.keys", lines[:len(KEYS)])
        imgui.separator_text(tr("help_mouse"))
        _table(pc, "help.mouse", lines[len(KEYS):], wrap_first=True)
        if about:
            imgui.separator_text(tr("help_about"))
            _table(pc, "help.about", about)
            pc.w.values["help.about"] = list(about)
    imgui.end()
    if not still_open:
        ui.show_help = False
