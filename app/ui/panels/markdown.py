"""Markdown with LaTeX inside imgui, and the plain-text fallback.

The lesson texts and the formula panel are drawn by `panels.rich_text.RichText`, their
formulas typeset by MicroTeX into textures of ours in a bounded cache (app/ui/tex_images.py).
imgui_md (imgui_bundle's rich markdown) only lends its fonts (bold, italic, headings, code)
and draws the text when MicroTeX cannot run: it typesets each formula text into a texture
that it never frees, and the formula panel shows a new text for every new set of live values
(the viewer grew by gigabytes over a lecture of slider drags; a lesson seen again made its
formulas anew). Its context comes from `app.ui.formulas.create_markdown_context`, which
arranges MicroTeX's en_US.UTF-8 locale (TECH-NOTES.md).

When MicroTeX cannot run, text with `$...$` formulas is shown as readable plain text
instead of red raw LaTeX.
"""

from __future__ import annotations

from imgui_bundle import imgui, imgui_md

from ..formulas import create_markdown_context, latex_to_plain, plain_ascii
from ..tex_images import TexImages
from .rich_text import RichText


class Markdown:
    """imgui_md's context (fonts) and the typesetter for the viewer: `setup(ctx)` after
    imgui's context and renderer backend, `begin_frame()` once a frame before any panel,
    `shutdown()` before the renderer goes."""

    def __init__(self) -> None:
        self._ctx = None
        self._md = None
        self.rich = None  # panels.rich_text.RichText, when MicroTeX runs

    def setup(self, gl_ctx=None) -> None:
        """imgui_md's context for its fonts, and with `gl_ctx` (moderngl) the typesetter,
        when MicroTeX runs here; else everything is shown as plain text."""
        try:
            self._ctx = create_markdown_context()
            self._md = imgui_md
        except Exception:  # noqa: BLE001  (no imgui_md: imgui's own font, plain text)
            self._ctx = self._md = None
        if gl_ctx is not None:
            images = TexImages(gl_ctx)
            self.rich = RichText(images) if images.available else None

    @property
    def latex(self) -> bool:
        """Formulas are typeset (else shown as plain text)."""
        return self.rich is not None

    @property
    def images(self):
        """The formula textures (tex_images.TexImages), or None."""
        return self.rich.images if self.rich is not None else None

    def make_current(self) -> None:
        if self._md is not None and self._ctx is not None:
            self._md.set_current_context(self._ctx)

    def begin_frame(self) -> None:
        if self.rich is not None:
            self.rich.begin_frame()

    def render(self, text: str) -> None:
        """Lesson text: Markdown, its formulas as LaTeX or, failing that, plain text."""
        if self.rich is not None:
            self.rich.draw(text)
            return
        if self._md is None:
            imgui.text_wrapped(plain(text))
            return
        self._md.render_unindented(plain(text))  # never imgui_md's own typesetting

    def render_formula(self, text: str) -> None:
        """formula_markdown's text (a str with a `.plain` twin for the fallback)."""
        if self.rich is not None:
            self.rich.draw(str(text))
            return

        font = imgui.get_font()
        body = getattr(text, "plain", None) or plain(str(text))
        imgui.text_wrapped(plain_ascii(body, lambda ch: font.is_glyph_in_font(ord(ch))))

    def shutdown(self) -> None:
        if self.rich is not None:
            self.rich.images.clear()
            self.rich = None
        if self._md is not None:
            try:
                self._md.destroy_context(self._ctx)
            except TypeError:
                self._md.destroy_context()
            self._md = self._ctx = None


def plain(text: str) -> str:
    """`text` with its LaTeX made readable (the formula module's own reading)."""
    if "$" not in text:
        return text
    return latex_to_plain(text)
