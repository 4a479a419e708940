"""Markdown with LaTeX inside imgui (imgui_md + MicroTeX), and the plain-text fallback.

The markdown context comes from `app.ui.formulas.create_markdown_context`, which arranges
MicroTeX's en_US.UTF-8 locale itself (TECH-NOTES.md). When the locale cannot be made, text
with `$...$` formulas is shown as readable plain text instead of red raw LaTeX.
"""

from __future__ import annotations

from imgui_bundle import imgui


class Markdown:
    """imgui_md's context for the viewer: created after imgui's context and before the
    first frame, destroyed before the renderer goes.

    imgui_md typesets each new formula text into a texture of its own (an ImTextureData
    registered with imgui) and never lets it go, not even when its context is destroyed;
    the formula panel shows a new text for every new set of live values, so a slider
    drag typeset one texture per frame (the viewer grew by about 50 MB per 1 000 frames
    of edits). So a formula whose numbers are still moving is shown as plain text, and
    typeset only once it has stayed the same for SETTLE_SECONDS: a drag costs one texture
    where it stops, not one per frame. A formula not seen before (not only new numbers)
    is typeset at once. And the memory stays bounded: after MAX_TYPESET formula texts, a
    text not typeset yet stays plain text for the rest of the session (the lesson texts,
    typeset once per lesson, are not counted). Only the text last typeset is shown
    typeset again: imgui_md's own cache drops old entries and leaks their textures, so
    going back to an older text makes new textures (tried: showing every text typeset so
    far typeset again made twice as many textures in the soak)."""

    SETTLE_SECONDS = 0.3
    MAX_TYPESET = 150  # each a few textures of ~100 KB (llvmpipe): some 100 MB at most

    def __init__(self) -> None:
        self.available = False
        self.latex = False
        self._ctx = None
        self._md = None
        self._moving: str | None = None  # the newest formula text, not typeset yet
        self._moving_since = 0.0
        self._typeset_shape: str | None = None  # the last typeset text, digits masked
        self._shapes: set[str] = set()  # every formula typeset, its digits masked
        self.typeset = 0  # formula texts typeset so far
        self.shown_plain = 0  # frames that showed a moving formula as plain text

    @property
    def pending(self) -> bool:
        """A moving formula waits to be typeset: draw another frame soon."""
        return self._moving is not None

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
        if self._md is not None and self.latex and self._settled(str(text)):
            self._md.render_unindented(str(text))
            return
        from ..formulas import plain_ascii  # noqa: PLC0415

        font = imgui.get_font()
        body = getattr(text, "plain", None) or plain(str(text))
        imgui.text_wrapped(plain_ascii(body, lambda ch: font.is_glyph_in_font(ord(ch))))

    def _settled(self, text: str) -> bool:
        """Typeset `text` now? Yes when it is the text last typeset or a new formula;
        a new set of numbers in the same formula only once it stops changing."""
        import re  # noqa: PLC0415
        import time  # noqa: PLC0415

        now = time.perf_counter()
        shape = re.sub(r"[-+]?\d[\d.]*", "#", text)
        if text == self._last_typeset:
            self._moving = None
            return True
        if self.typeset >= self.MAX_TYPESET:  # the bound: plain text from now on
            self._moving = None
            self.shown_plain += 1
            return False
        if shape not in self._shapes:  # a formula new here: at once
            self._moving = None
            self._shapes.add(shape)
            return self._typeset(text, shape)
        if text != self._moving:
            self._moving, self._moving_since = text, now
        if now - self._moving_since >= self.SETTLE_SECONDS:
            self._moving = None
            return self._typeset(text, shape)
        self.shown_plain += 1
        return False

    def _typeset(self, text: str, shape: str) -> bool:
        if text != self._last_typeset:
            self.typeset += 1
        self._last_typeset, self._typeset_shape = text, shape
        return True

    _last_typeset: str | None = None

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
