"""The formula overlay: the lecture's equation for what is on screen, with the live values
(and, when a pixel is inspected, that pixel's terms) substituted. The text comes from
`app.ui.formulas.formula_markdown`; this panel only shows it, cached until the Scene, the
lesson, the language or the inspected pixel change. With a Gouraud or Phong pixel inspected,
lesson 03's slide follows: the pixel's triangle with the scan line, x_a, x_b and x_p."""

from __future__ import annotations

from imgui_bundle import imgui

from ..formulas import formula_markdown
from ..state import PanelContext
from .inspector import draw_diagram
from .markdown import Markdown


class FormulaText:
    """formula_markdown's text, computed once per (scene, lesson, lang, pixel terms): about a
    millisecond, so a slider drag shows its newest numbers in the frame it makes them (the
    typesetting is as quick: app/ui/tex_images.py)."""

    def __init__(self) -> None:
        self._key: tuple | None = None
        self.text = ""
        self.error: str | None = None
        self.entry = None  # the pixel's FragmentRecord the text was made with, or None
        try:
            self._fn = formula_markdown
        except ImportError as e:
            self._fn = None
            self.error = str(e)

    @property
    def available(self) -> bool:
        return self._fn is not None

    def get(self, scene, lesson, lang: str, pixel_terms=None, pixel_key=None) -> str:
        """pixel_terms: the inspected pixel's FragmentRecord (app/cpu/record.py), or None;
        pixel_key: which pixel it is, the cache's key for the record (with the scene)."""
        key = (scene, id(lesson), lang, pixel_key)
        if key == self._key:
            return self.text
        self._key = key
        self.entry = pixel_terms
        if self._fn is None:
            self.text = ""
        else:
            try:
                self.text = self._fn(scene, lesson, lang, pixel_terms=pixel_terms)
                self.error = None
            except Exception as e:  # noqa: BLE001  (a formula bug must not stop the viewer)
                self.text = ""
                self.error = f"{type(e).__name__}: {e}"
        return self.text


def draw(pc: PanelContext, formula: FormulaText, text: str, md: Markdown) -> None:
    if not formula.available:
        imgui.text_disabled(pc.tr("formula_unavailable"))
        return
    if formula.error:
        imgui.text_colored(imgui.ImVec4(1.0, 0.45, 0.35, 1.0), formula.error)
    if not md.latex:
        imgui.text_disabled(pc.tr("formula_plain"))
    md.render_formula(text)
    scan = getattr(formula.entry, "scanline", None)
    if scan is not None:
        imgui.separator()
        draw_diagram(scan, max(min(imgui.get_content_region_avail().x, 360.0), 120.0))
