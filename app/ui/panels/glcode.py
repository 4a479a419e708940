"""The GL code panel: the legacy OpenGL calls that make the current scene
(`app.fixed.glcode.gl_calls`, the list the fixed renderer itself executes), copyable."""

from __future__ import annotations

from imgui_bundle import imgui

from ...fixed.glcode import gl_calls
from ..state import PanelContext


class GlCode:
    """gl_calls' text, computed once per (scene, size)."""

    def __init__(self) -> None:
        self._key: tuple | None = None
        self.text = ""
        try:
            self._fn = gl_calls
        except ImportError as e:
            self._fn = None
            self.text = f"// {e}"

    def get(self, scene, size: tuple[int, int] | None) -> str:
        key = (scene, size)
        if self._fn is not None and key != self._key:
            self._key = key
            try:
                self.text = self._fn(scene, size)
            except Exception as e:  # noqa: BLE001
                self.text = f"// {type(e).__name__}: {e}"
        return self.text


def draw(pc: PanelContext, text: str, mono_font=None) -> bool:
    """Returns True when the copy button was pressed."""
    copy = pc.w.button("glcode.copy", pc.tr("copy"))
    if mono_font is not None:
        imgui.push_font(mono_font, 0.0)
    flags = imgui.InputTextFlags_.read_only
    imgui.input_text_multiline("##glcode.text", text, imgui.ImVec2(-1, -1), flags)
    if mono_font is not None:
        imgui.pop_font()
    return copy
