"""Markdown with LaTeX inside imgui, and the plain-text fallback.

Two paths, for two kinds of text:

- the lesson texts (written once, shown as the lesson opens) go to imgui_md, which knows
  all of Markdown and typesets their `$...$` with MicroTeX; its context comes from
  `app.ui.formulas.create_markdown_context`, which arranges MicroTeX's en_US.UTF-8 locale
  (TECH-NOTES.md);
- the formula panel's text, which changes with every new set of live values, is drawn by
  `panels.rich_text.RichText` with textures of our own in a bounded cache
  (app/ui/tex_images.py): imgui_md keeps a texture for every formula text it has typeset
  and never frees it (the viewer grew by gigabytes over a lecture of slider drags).

When MicroTeX cannot run, text with `$...$` formulas is shown as readable plain text
instead of red raw LaTeX.
"""

from __future__ import annotations

from imgui_bundle import imgui


class Markdown:
    """imgui_md's context and the formula typesetter for the viewer: `setup(ctx)` after
    imgui's context and renderer backend, `begin_frame()` once a frame before any panel,
    `shutdown()` before the renderer goes."""

    def __init__(self) -> None:
        self.available = False
        self.latex = False  # formulas are typeset (else shown as plain text)
        self._ctx = None
        self._md = None
        self.rich = None  # panels.rich_text.RichText, when MicroTeX runs

    pending = False  # nothing waits to be typeset: every formula is typeset in its frame

    def setup(self, gl_ctx=None) -> None:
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
        if gl_ctx is not None and self.latex:
            from ..tex_images import TexImages  # noqa: PLC0415
            from .rich_text import RichText  # noqa: PLC0415

            images = TexImages(gl_ctx)
            self.rich = RichText(images) if images.available else None
        self.latex = self.latex and self.rich is not None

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
        if self._md is None:
            imgui.text_wrapped(plain(text))
            return
        self._md.render_unindented(text if self._md.has_latex() else plain(text))

    def render_formula(self, text: str) -> None:
        """formula_markdown's text (a str with a `.plain` twin for the fallback)."""
        if self.rich is not None and self.latex:
            self.rich.draw(str(text))
            return
        from ..formulas import plain_ascii  # noqa: PLC0415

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
