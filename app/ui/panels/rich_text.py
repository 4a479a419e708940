"""The formula panel's Markdown drawn by us: text and LaTeX laid out in lines, the LaTeX from
a bounded cache of textures (app/ui/tex_images.py) instead of imgui_md's, which never frees.

It reads the Markdown that `app.ui.formulas` writes, nothing more general: blocks separated by
a blank line, each a heading (`### `), a displayed equation (`$$...$$`), a note (`> `) or a
paragraph; inside a paragraph `$...$` (inline LaTeX), `` `code` ``, `**bold**`, `*italic*`
and backslash escapes. Words wrap at the column's edge; an inline formula sits on the text's
baseline; an equation too wide for the column is typeset a little smaller, then broken before a
top-level `=` or `+`; only what still does not fit scrolls sideways.

The fonts are imgui_md's (bold, italic, headings and code), so this text looks like the lesson
text beside it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from imgui_bundle import imgui

from ..tex_images import TexImages

FIT_SCALE = 0.8  # an equation is typeset down to this size to fit, then broken into lines
MIN_SCALE = 0.6  # a line that cannot break is typeset down to this size, then scrolls
MATH_SCALE = 1.05  # inline LaTeX against the text's size (MicroTeX's glyphs run small)
DISPLAY_SCALE = 1.15


@dataclass(frozen=True)
class Run:
    """A piece of a paragraph: text (bold and/or italic), code, or LaTeX."""

    kind: str  # "text", "code" or "math"
    text: str
    bold: bool = False
    italic: bool = False


@dataclass(frozen=True)
class Block:
    kind: str  # "h", "eq", "note" or "p"
    text: str  # the block's Markdown without its marker


def blocks(markdown: str) -> list[Block]:
    out = []
    for part in re.split(r"\n\s*\n", markdown.strip()):
        part = part.strip()
        if not part:
            continue
        if part.startswith("### "):
            out.append(Block("h", part[4:]))
        elif part.startswith("$$") and part.endswith("$$") and len(part) >= 4:
            out.append(Block("eq", part[2:-2].strip()))
        elif part.startswith("> "):
            out.append(Block("note", part[2:]))
        else:
            out.append(Block("p", part))
    return out


def runs(text: str) -> list[Run]:
    """The inline pieces of a paragraph's Markdown."""
    out: list[Run] = []
    buf: list[str] = []
    bold = italic = False
    i, n = 0, len(text)

    def flush() -> None:
        if buf:
            out.append(Run("text", "".join(buf), bold, italic))
            buf.clear()

    while i < n:
        ch = text[i]
        if ch == "\\" and i + 1 < n:
            buf.append(text[i + 1])
            i += 2
        elif ch in "$`":
            end = text.find(ch, i + 1)
            if end < 0:
                buf.append(ch)
                i += 1
                continue
            flush()
            out.append(Run("math" if ch == "$" else "code", text[i + 1:end], bold, italic))
            i = end + 1
        elif text.startswith("**", i):
            flush()
            bold = not bold
            i += 2
        elif ch == "*":
            flush()
            italic = not italic
            i += 1
        else:
            buf.append(ch)
            i += 1
    flush()
    return out


# --- Layout ----------------------------------------------------------------------------------


@dataclass
class _Piece:
    """One measured piece of a line: a word's text in a font, or a formula's image."""

    width: float
    ascent: float
    descent: float
    text: str = ""
    font: object = None  # (ImFont, size) for text
    color: int = 0
    image: object = None  # TexImage for LaTeX


class RichText:
    """Draws formula Markdown in the current imgui window. `drawn` lists the LaTeX of the
    formulas the last `draw` showed typeset (what the tests read); `as_text` the LaTeX
    MicroTeX refused, shown as its source instead."""

    def __init__(self, images: TexImages) -> None:
        self.images = images
        self.drawn: list[str] = []
        self.as_text: list[str] = []

    def begin_frame(self) -> None:
        self.images.begin_frame()
        self.drawn = []
        self.as_text = []

    def draw(self, markdown: str) -> None:
        spacing = imgui.get_style().item_spacing.y
        for k, b in enumerate(blocks(markdown)):
            if k:
                imgui.dummy(imgui.ImVec2(0, spacing))
            if b.kind == "eq":
                self._equation(b.text)
            elif b.kind == "h":
                self._paragraph(runs(b.text), heading=True)
            elif b.kind == "note":
                self._note(runs(b.text))
            else:
                self._paragraph(runs(b.text))

    # --- fonts ---

    def _font(self, bold=False, italic=False, heading=False, code=False):
        """(ImFont, size) of imgui_md's fonts, or the current font when there are none."""
        size = imgui.get_font_size()
        try:
            from imgui_bundle import imgui_md  # noqa: PLC0415

            if code:
                sf = imgui_md.get_code_font()
            else:
                spec = imgui_md.MarkdownFontSpec()
                spec.bold, spec.italic = bold or heading, italic
                spec.header_level = 3 if heading else 0
                sf = imgui_md.get_font(spec)
            if sf.font is not None:
                return sf.font, (sf.size if sf.size > 0 else size)
        except Exception:  # noqa: BLE001  (no imgui_md context: the current font)
            pass
        return imgui.get_font(), size

    @staticmethod
    def _measure(font, text: str) -> tuple[float, float, float]:
        f, size = font
        imgui.push_font(f, size)
        try:
            w = imgui.calc_text_size(text).x
            baked = imgui.get_font_baked()
            ascent, descent = baked.ascent, -baked.descent
        finally:
            imgui.pop_font()
        return w, ascent, descent

    # --- blocks ---

    def _pieces(self, rs: list[Run], heading: bool) -> list[list[_Piece] | None]:
        """Words (lists of pieces with no space between them) and None for each space."""
        text_color = imgui.get_color_u32(imgui.Col_.text)
        code_color = imgui.get_color_u32(imgui.ImVec4(0.62, 0.82, 1.0, 1.0))
        size = imgui.get_font_size()
        words: list[list[_Piece] | None] = []
        word: list[_Piece] = []

        def end_word() -> None:
            nonlocal word
            if word:
                words.append(word)
                word = []

        for r in rs:
            if r.kind == "math":
                image = self.images.get(r.text, size * MATH_SCALE, text_color, False)
                if image is not None:
                    self.drawn.append(r.text)
                    word.append(_Piece(image.width, image.baseline,
                                       image.height - image.baseline, image=image))
                    continue
                self.as_text.append(r.text)
                r = Run("code", r.text)
            font = self._font(r.bold, r.italic, heading, code=r.kind == "code")
            color = code_color if r.kind == "code" else text_color
            parts = re.split(r"(\s+)", r.text) if r.kind == "text" else [r.text]
            for part in parts:
                if not part:
                    continue
                if part.isspace():
                    end_word()
                    if words and words[-1] is not None:
                        words.append(None)
                    continue
                w, a, d = self._measure(font, part)
                word.append(_Piece(w, a, d, text=part, font=font, color=color))
        end_word()
        return words

    def _paragraph(self, rs: list[Run], heading: bool = False, indent: float = 0.0) -> None:
        words = self._pieces(rs, heading)
        space = self._measure(self._font(heading=heading), " ")[0]
        avail = max(imgui.get_content_region_avail().x - indent, 40.0)
        lines: list[list[_Piece]] = [[]]
        x = 0.0
        pending_space = False
        for word in words:
            if word is None:
                pending_space = bool(lines[-1])
                continue
            w = sum(p.width for p in word)
            gap = space if pending_space else 0.0
            if lines[-1] and x + gap + w > avail:
                lines.append([])
                x, gap = 0.0, 0.0
            if gap:
                lines[-1].append(_Piece(gap, 0.0, 0.0))
            lines[-1].extend(word)
            x += gap + w
            pending_space = False
        self._draw_lines(lines, indent)

    def _draw_lines(self, lines: list[list[_Piece]], indent: float) -> None:
        dl = imgui.get_window_draw_list()
        origin = imgui.get_cursor_screen_pos()
        _, line_a, line_d = self._measure(self._font(), "Ag")
        y = origin.y
        width = 0.0
        for line in lines:
            ascent = max([line_a] + [p.ascent for p in line])
            descent = max([line_d] + [p.descent for p in line])
            x = origin.x + indent
            for p in line:
                top = y + ascent - p.ascent
                if p.image is not None:
                    dl.add_image(imgui.ImTextureRef(p.image.glo), imgui.ImVec2(x, top),
                                 imgui.ImVec2(x + p.width, top + p.image.height))
                elif p.text:
                    f, size = p.font
                    dl.add_text(f, size, imgui.ImVec2(x, top), p.color, p.text)
                x += p.width
            width = max(width, x - origin.x)
            y += ascent + descent + 1.0
        imgui.dummy(imgui.ImVec2(max(width, 1.0), max(y - origin.y, 1.0)))

    def _note(self, rs: list[Run]) -> None:
        indent = imgui.get_font_size() * 0.9
        top = imgui.get_cursor_screen_pos()
        self._paragraph(rs, indent=indent)
        bottom = imgui.get_item_rect_max().y
        dl = imgui.get_window_draw_list()
        x = top.x + indent * 0.3
        dl.add_rect_filled(imgui.ImVec2(x, top.y), imgui.ImVec2(x + 3.0, bottom),
                           imgui.get_color_u32(imgui.Col_.text_disabled))

    def _equation(self, latex: str) -> None:
        """A displayed equation, centred; one too wide for the column is typeset a little
        smaller (down to FIT_SCALE), then broken before a top-level `=` or `+` into lines
        (the continuations indented), and only what still does not fit scrolls sideways."""
        size = imgui.get_font_size() * DISPLAY_SCALE
        color = imgui.get_color_u32(imgui.Col_.text)
        avail = max(imgui.get_content_region_avail().x, 40.0)
        image = self.images.get(latex, size, color, True)
        if image is None:
            self.as_text.append(latex)
            imgui.text_wrapped(latex)
            return
        if image.width > avail:
            scale = avail / image.width
            if scale >= FIT_SCALE:  # a quarter-pixel grid of sizes, so a resize reuses them
                image = self.images.get(latex, int(size * scale * 4) / 4, color, True) or image
            else:
                self._broken(latex, size * FIT_SCALE, color, avail)
                return
        self.drawn.append(latex)
        self._image_line(image, avail, centre=True)

    def _broken(self, latex: str, size: float, color: int, avail: float) -> None:
        indent = imgui.get_font_size() * 1.5
        pieces = break_points(latex)
        if any(self._too_wide(p, size, color, avail - indent) for p in pieces):
            # a sum inside \left( \right) (a light's terms): plain brackets may break
            pieces = break_points(re.sub(r"\\(?:left|right)(?=[()\[\]])", "", latex))
        lines: list[str] = []
        for piece in pieces:
            if lines:
                joined = self.images.get(lines[-1] + piece, size, color, True)
                room = avail - (indent if len(lines) > 1 else 0.0)
                if joined is not None and joined.width <= room:
                    lines[-1] += piece
                    continue
            lines.append(piece)
        for k, line in enumerate(lines):
            if k:
                line = "{}" + line  # so that TeX spaces the leading = or + as an operator
            image = self.images.get(line, size, color, True)
            room = avail - (indent if k else 0.0)
            if image is not None and image.width > room:  # a piece with no place to break
                scale = max(room / image.width, MIN_SCALE / FIT_SCALE)
                image = self.images.get(line, int(size * scale * 4) / 4, color, True) or image
            if image is None:
                self.as_text.append(line)
                imgui.text_wrapped(line)
                continue
            self.drawn.append(line)
            self._image_line(image, avail, indent=indent if k else 0.0)

    def _too_wide(self, latex: str, size: float, color: int, room: float) -> bool:
        image = self.images.get(latex, size, color, True)
        return image is not None and image.width > room

    @staticmethod
    def _image_line(image, avail: float, centre: bool = False, indent: float = 0.0) -> None:
        pos = imgui.get_cursor_screen_pos()
        x = pos.x + (max((avail - image.width) / 2.0, 0.0) if centre else indent)
        imgui.get_window_draw_list().add_image(
            imgui.ImTextureRef(image.glo), imgui.ImVec2(x, pos.y),
            imgui.ImVec2(x + image.width, pos.y + image.height))
        imgui.dummy(imgui.ImVec2(max(avail, x - pos.x + image.width), image.height))


_COMMAND = re.compile(r"\\([A-Za-z]+|.)", re.S)


def break_points(latex: str) -> list[str]:
    r"""`latex` cut before each top-level `=`, `+` and `\approx` (outside braces, \left..
    \right and environments, which MicroTeX needs whole): the places a displayed equation
    may break. Joined back, the pieces are `latex`."""
    pieces: list[str] = []
    depth = 0
    start = i = 0
    while i < len(latex):
        ch = latex[i]
        if ch == "\\":
            m = _COMMAND.match(latex, i)
            name = m.group(1)
            if name in ("left", "begin"):
                depth += 1
            elif name in ("right", "end"):
                depth -= 1
            elif name == "approx" and depth == 0 and latex[start:i].strip():
                pieces.append(latex[start:i])
                start = i
            i = m.end()
            continue
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch in "=+" and depth == 0 and latex[start:i].strip():
            pieces.append(latex[start:i])
            start = i
        i += 1
    pieces.append(latex[start:])
    return [p for p in pieces if p]


__all__ = ["Block", "RichText", "Run", "blocks", "break_points", "runs"]
