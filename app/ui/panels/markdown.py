"""Markdown with LaTeX inside imgui (imgui_md + MicroTeX), and the plain-text fallback.

The markdown context comes from `app.ui.formulas.create_markdown_context`, which arranges
MicroTeX's en_US.UTF-8 locale itself (TECH-NOTES.md). When the locale cannot be made, text
with `$...$` formulas is shown as readable plain text instead of red raw LaTeX.
"""

from __future__ import annotations

from imgui_bundle import imgui


class Markdown:
    """imgui_md's context for the viewer: created after imgui's context and before the
    first frame, destroyed before the renderer goes."""

    def __init__(self) -> None:
        self.available = False
        self.latex = False
        self._ctx = None
        self._md = None

    def setup(self) -> None:
        try:
            from imgui_bundle import imgui_md  # noqa: PLC0415

            from ..formulas import create_markdown_context  # noqa: PLC0415

            self._ctx = create_markdown_context()
            self._md = imgui_md
            self.available = True
            self.latex = bool(imgui_md.has_latex())
        except Exception:  # noqa: BLE001  (no imgui_md: plain text)
            self._ctx = self._md = None
            self.available = self.latex = False

    def make_current(self) -> None:
        if self._md is not None and self._ctx is not None:
            self._md.set_current_context(self._ctx)

    def render(self, text: str) -> None:
        """Lesson text: Markdown, its formulas as LaTeX or, failing that, plain text."""
        if self._md is None:
            imgui.text_wrapped(plain(text))
            return
        self._md.render_unindented(text if self.latex else plain(text))

    def render_formula(self, text: str) -> None:
        """formula_markdown's text (a str with a `.plain` twin for the fallback)."""
        if self._md is not None and self.latex:
            self._md.render_unindented(str(text))
            return
        from ..formulas import plain_ascii  # noqa: PLC0415

        font = imgui.get_font()
        body = getattr(text, "plain", None) or plain(str(text))
        imgui.text_wrapped(plain_ascii(body, lambda ch: font.is_glyph_in_font(ord(ch))))

    def shutdown(self) -> None:
        if self._md is not None:
            try:
                self._md.destroy_context(self._ctx)
            except TypeError:
                self._md.destroy_context()
            self._md = self._ctx = None
            self.available = False


def plain(text: str) -> str:
    """`text` with its LaTeX made readable (the formula module's own reading)."""
    if "$" not in text:
        return text
    try:
        from ..formulas import latex_to_plain  # noqa: PLC0415
    except ImportError:
        return text
    return latex_to_plain(text)
