"""Markdown drawn by us: text and LaTeX laid out in lines, the LaTeX from a bounded cache of
textures of ours (app/ui/tex_images.py) instead of imgui_md's, which it never frees.

What it draws is what app/ui/md_parse.py reads (the lesson texts, the formula panel):
headings, paragraphs, notes, list items, tables and displayed equations. Words wrap at the
column's edge; an inline formula sits on the text's baseline; an equation too wide for the
column is typeset a little smaller, then broken before a top-level `=` or `+`; only what
still does not fit scrolls sideways.

The fonts are imgui_md's (bold, italic, headings and code): imgui_md still gives those.
"""

from __future__ import annotations

import re
from collections import OrderedDict
from dataclasses import dataclass, field

from imgui_bundle import imgui, imgui_md

from ..md_parse import Block, Run, blocks, runs
from ..tex_images import TexImages

FIT_SCALE = 0.8  # an equation is typeset down to this size to fit, then broken into lines
MIN_SCALE = 0.6  # a line that cannot break is typeset down to this size, then scrolls
MATH_SCALE = 1.05  # inline LaTeX against the text's size (MicroTeX's glyphs run small)
DISPLAY_SCALE = 1.15


@dataclass
class _Piece:
    """One measured piece of a line: a word's text in a font, or a formula's image."""

    width: float
    ascent: float
    descent: float
    text: str = ""
    font: object = None  # for text: RichText._font's (ImFont, pushed size, drawn size)
    color: int = 0
    image: object = None  # TexImage for LaTeX


@dataclass
class _Layout:
    """A paragraph laid out: draw operations (x, y from its top left, piece), its size, and
    the formula images it names (kept alive while the layout is reused)."""

    ops: list = field(default_factory=list)
    width: float = 0.0
    height: float = 0.0
    images: list = field(default_factory=list)
    latex: list = field(default_factory=list)
    refused: list = field(default_factory=list)


class RichText:
    """Draws Markdown in the current imgui window. `drawn` lists the LaTeX of the formulas
    laid out typeset since `begin_frame` (scrolled out of sight or not); `as_text` the LaTeX
    MicroTeX refused, shown as its source instead."""

    def __init__(self, images: TexImages) -> None:
        self.images = images
        self.drawn: list[str] = []
        self.as_text: list[str] = []
        self._layouts: OrderedDict[tuple, _Layout] = OrderedDict()
        self._widths: dict[tuple, tuple[float, float, float]] = {}
        self._fonts: dict[tuple, tuple] = {}
        self._plans: dict[tuple, tuple] = {}  # how an equation of a shape is cut and sized

    def begin_frame(self) -> None:
        self.images.begin_frame()
        self.drawn = []
        self.as_text = []

    def draw(self, markdown: str) -> None:
        spacing = imgui.get_style().item_spacing.y
        imgui.push_id(str(hash(markdown)))
        for k, b in enumerate(blocks(markdown)):
            if k:
                imgui.dummy(imgui.ImVec2(0, spacing))
            if b.kind == "eq":
                self._equation(b.text)
            elif b.kind == "h":
                self._paragraph(runs(b.text), heading=b.level)
                if b.level <= 2:
                    imgui.separator()
            elif b.kind == "note":
                self._note(runs(b.text))
            elif b.kind == "li":
                self._item(b)
            elif b.kind == "table":
                self._table(b, k)
            else:
                self._paragraph(runs(b.text))
        imgui.pop_id()

    # --- fonts ---

    def _font(self, bold=False, italic=False, heading=0, code=False):
        """(ImFont, size to push it at, size it is drawn at: the style's font scale, F5's,
        applies to the first, not to a draw list's add_text) of imgui_md's fonts, or the
        current font when there are none; the same tuple for the same font (a layout joins
        pieces in one font into one string)."""
        key = (bold, italic, heading, code, imgui.get_font_size())
        font = self._fonts.get(key)
        if font is None:
            font = self._fonts[key] = self._find_font(bold, italic, heading, code)
        return font

    @staticmethod
    def _find_font(bold: bool, italic: bool, heading: int, code: bool):
        size = imgui.get_font_size()
        try:
            if code:
                sf = imgui_md.get_code_font()
            else:
                spec = imgui_md.MarkdownFontSpec()
                spec.bold, spec.italic = bold or heading > 0, italic
                spec.header_level = heading
                sf = imgui_md.get_font(spec)
            font = (sf.font, sf.size if sf.size > 0 else size) if sf.font is not None else None
        except Exception:  # noqa: BLE001  (no imgui_md context: the current font)
            font = None
        f, push = font or (imgui.get_font(), size)
        imgui.push_font(f, push)  # what push_font gives, after the style's font scale
        drawn = imgui.get_font_size()
        imgui.pop_font()
        return f, push, drawn

    def _measure(self, font, text: str) -> tuple[float, float, float]:
        """Width, ascent and descent of `text` in `font` (see _font), remembered."""
        key = (id(font[0]), font[1], font[2], text)  # the drawn size: F5 changes only it
        got = self._widths.get(key)
        if got is None:
            if len(self._widths) > 20000:
                self._widths.clear()
            f, size, _ = font
            imgui.push_font(f, size)
            try:
                w = imgui.calc_text_size(text).x
                baked = imgui.get_font_baked()
                got = (w, baked.ascent, -baked.descent)
            finally:
                imgui.pop_font()
            self._widths[key] = got
        return got

    # --- paragraphs: words in lines ---

    def _paragraph(self, rs: tuple[Run, ...], heading: int = 0, indent: float = 0.0) -> None:
        """Runs laid out in lines at the cursor. The layout is kept (for a width, a font
        size, a colour) while its formula images are in the cache: a frame that shows the
        same text again only draws it."""
        avail = max(imgui.get_content_region_avail().x - indent, 40.0)
        color = imgui.get_color_u32(imgui.Col_.text)
        key = (rs, heading, round(indent, 1), round(avail, 1), imgui.get_font_size(), color)
        layout = self._layouts.get(key)
        if layout is not None and all(self.images.touch(im) for im in layout.images):
            self._layouts.move_to_end(key)
        else:
            layout = self._keep(key, self._layout(rs, heading, avail, color))
        self.drawn.extend(layout.latex)
        self.as_text.extend(layout.refused)
        box = imgui.ImVec2(max(layout.width + indent, 1.0), max(layout.height, 1.0))
        if not imgui.is_rect_visible(box):  # scrolled away: its place only
            imgui.dummy(box)
            return
        dl = imgui.get_window_draw_list()
        origin = imgui.get_cursor_screen_pos()
        x0, y0 = origin.x + indent, origin.y
        for dx, dy, op in layout.ops:
            if op.image is not None:
                dl.add_image(imgui.ImTextureRef(op.image.glo), imgui.ImVec2(x0 + dx, y0 + dy),
                             imgui.ImVec2(x0 + dx + op.width, y0 + dy + op.image.height),
                             imgui.ImVec2(0, 0), imgui.ImVec2(*op.image.uv))
            else:
                f, _, size = op.font
                dl.add_text(f, size, imgui.ImVec2(x0 + dx, y0 + dy), op.color, op.text)
        imgui.dummy(box)

    MAX_LAYOUTS = 400  # paragraphs and equations laid out, kept for the next frames

    def _keep(self, key: tuple, layout):
        self._layouts[key] = layout
        while len(self._layouts) > self.MAX_LAYOUTS:
            self._layouts.popitem(last=False)
        return layout

    def _layout(self, rs, heading: int, avail: float, color: int) -> _Layout:
        layout = _Layout()
        words = self._words(rs, heading, color, layout)
        space = self._measure(self._font(heading=heading), " ")[0]
        lines: list[list[_Piece]] = [[]]
        x = 0.0
        pending_space = False
        for word in self._fit_words(words, avail):
            if word is None:
                pending_space = bool(lines[-1])
                continue
            w = sum(p.width for p in word)
            gap = space if pending_space else 0.0
            if lines[-1] and x + gap + w > avail:
                lines.append([])
                x, gap = 0.0, 0.0
            if gap:
                prev = lines[-1][-1]
                if prev.image is None and prev.font is not None:  # joins the text before
                    lines[-1].append(_Piece(self._measure(prev.font, " ")[0], prev.ascent,
                                            prev.descent, " ", prev.font, prev.color))
                else:
                    lines[-1].append(_Piece(gap, 0.0, 0.0))
            lines[-1].extend(word)
            x += gap + w
            pending_space = False
        _, line_a, line_d = self._measure(self._font(), "Ag")
        y = 0.0
        for line in lines:
            ascent = max([line_a] + [p.ascent for p in line])
            descent = max([line_d] + [p.descent for p in line])
            x = 0.0
            for p in line:
                if p.image is None and p.font is None:  # a space between different fonts
                    x += p.width
                    continue
                last = layout.ops[-1][2] if layout.ops else None
                if p.image is None and last is not None and last.image is None \
                        and last.font is p.font and last.color == p.color \
                        and layout.ops[-1][1] == y + ascent - p.ascent \
                        and abs(layout.ops[-1][0] + last.width - x) < 0.01:
                    # the same font on, in the same line: one string, one draw call
                    layout.ops[-1] = (layout.ops[-1][0], layout.ops[-1][1],
                                      _Piece(last.width + p.width, last.ascent, last.descent,
                                             last.text + p.text, last.font, last.color))
                else:
                    layout.ops.append((x, y + ascent - p.ascent, p))
                x += p.width
            layout.width = max(layout.width, x)
            y += ascent + descent + 1.0
        layout.height = y
        return layout

    def _words(self, rs, heading: int, text_color: int, layout: _Layout):
        """Words (lists of pieces with no space between them) and None for each space."""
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
                    layout.images.append(image)
                    layout.latex.append(r.text)
                    word.append(_Piece(image.width, image.baseline,
                                       image.height - image.baseline, image=image))
                    continue
                layout.refused.append(r.text)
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

    def _fit_words(self, words, avail: float):
        """The words, a text longer than the column (GL_ONE_MINUS_CONSTANT_ALPHA in a table
        cell) cut after `_`, `-`, `,`, `/` or `(` (or, failing those, anywhere) into parts
        that fit; the parts follow each other with no space, each may start a line."""
        for word in words:
            if word is None or sum(p.width for p in word) <= avail:
                yield word
                continue
            part: list[_Piece] = []
            width = 0.0
            for p in word:
                for chunk in self._chunks(p, avail) if p.image is None else [p]:
                    if part and width + chunk.width > avail:
                        yield part
                        part, width = [], 0.0
                    part.append(chunk)
                    width += chunk.width
            if part:
                yield part

    def _chunks(self, p: _Piece, avail: float) -> list[_Piece]:
        if p.width <= avail:
            return [p]
        pieces = re.findall(r"[^-_,(/]*[-_,(/]|[^-_,(/]+$", p.text)
        if len(pieces) <= 1:
            pieces = list(p.text)
        out = []
        for t in pieces:
            w, a, d = self._measure(p.font, t)
            out.append(_Piece(w, a, d, text=t, font=p.font, color=p.color))
        return out

    def _item(self, b: Block) -> None:
        """A list item: its marker, then its text indented (wrapped under itself)."""
        indent = imgui.get_font_size() * (1.2 if b.marker == "•" else 1.6)
        pos = imgui.get_cursor_screen_pos()
        f, _, size = self._font()
        imgui.get_window_draw_list().add_text(f, size, imgui.ImVec2(pos.x + indent * 0.2, pos.y),
                                              imgui.get_color_u32(imgui.Col_.text), b.marker)
        self._paragraph(runs(b.text), indent=indent)

    def _table(self, b: Block, k: int) -> None:
        """A table: the header row bold, each cell wrapped in its column."""
        columns = max((len(r) for r in b.rows), default=0)
        if columns == 0:
            return
        flags = (imgui.TableFlags_.borders | imgui.TableFlags_.row_bg
                 | imgui.TableFlags_.sizing_stretch_prop)
        if not imgui.begin_table(f"table{k}", columns, flags):
            return
        for c in range(columns):  # wider where the longest words are
            cells = [r[c] for r in b.rows if c < len(r)]
            longest = max((len(w) for cell in cells for w in cell.split()), default=1)
            mean = sum(len(cell) for cell in cells) / max(len(cells), 1)
            imgui.table_setup_column(f"c{c}", imgui.TableColumnFlags_.width_stretch,
                                     longest + 0.3 * mean)
        for r, row in enumerate(b.rows):
            imgui.table_next_row()
            for c in range(columns):
                imgui.table_set_column_index(c)
                cell = runs(row[c]) if c < len(row) else ()
                if r == 0:
                    cell = tuple(Run(x.kind, x.text, True, x.italic) for x in cell)
                self._paragraph(cell)
        imgui.end_table()

    def _note(self, rs: tuple[Run, ...]) -> None:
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
        (the continuations indented), and only what still does not fit scrolls sideways.
        The lines are kept, as a paragraph's layout is."""
        size = imgui.get_font_size() * DISPLAY_SCALE
        color = imgui.get_color_u32(imgui.Col_.text)
        avail = max(imgui.get_content_region_avail().x, 40.0)
        key = ("eq", latex, size, color, round(avail, 1))
        lines = self._layouts.get(key)
        if lines is not None and all(im is None or self.images.touch(im) for _, im, _ in lines):
            self._layouts.move_to_end(key)
        else:
            lines = self._keep(key, self._equation_lines(latex, size, color, avail))
        for line, image, indent in lines:
            if image is None:
                self.as_text.append(line)
                imgui.text_wrapped(line)
                continue
            self.drawn.append(line)
            self._image_line(image, avail, centre=indent is None, indent=indent or 0.0)

    def _equation_lines(self, latex: str, size: float, color: int, avail: float) -> list:
        """[(LaTeX, image or None, indent or None for centred)] for one equation. How it is
        cut and sized depends on its shape, not on its digits (Latin Modern's are all as
        wide): the plan made for one set of live numbers serves the next ones, so a slider
        drag typesets only the lines it shows."""
        shape = (_DIGIT.sub("0", latex), size, color, round(avail, 1))
        plan = self._plans.get(shape)
        if plan is None:
            plan = self._plan_equation(latex, size, color, avail)
            if len(self._plans) > self.MAX_LAYOUTS:
                self._plans.clear()
            self._plans[shape] = plan
        strip, groups, sizes, indent = plan
        if groups is None:  # one line, the equation as it is
            return [(latex, self.images.get(latex, sizes[0], color, True), None)]
        pieces = break_points(_strip_left_right(latex) if strip else latex)
        out = []
        for k, ((i, j), line_size) in enumerate(zip(groups, sizes, strict=True)):
            line = ("{}" if k else "") + "".join(pieces[i:j])  # {}: = or + spaced as operators
            image = self.images.get(line, line_size, color, True)
            out.append((line, image, None if len(groups) == 1 else (indent if k else 0.0)))
        return out

    def _plan_equation(self, latex: str, size: float, color: int, avail: float):
        """(strip \\left \\right?, [(first piece, end piece)] per line or None for one line
        left whole and centred, size per line, indent of the continuation lines)."""
        image = self.images.get(latex, size, color, True)
        if image is None or image.width <= avail:
            return False, None, [size], 0.0
        scale = avail / image.width
        if scale >= FIT_SCALE:  # a quarter-pixel grid of sizes, so a resize reuses them
            return False, None, [int(size * scale * 4) / 4], 0.0
        size *= FIT_SCALE
        indent = imgui.get_font_size() * 1.5
        strip = False
        pieces = break_points(latex)
        if any(self._too_wide(p, size, color, avail - indent) for p in pieces):
            # a sum inside \left( \right) (a light's terms): plain brackets may break
            strip = True
            pieces = break_points(_strip_left_right(latex))
        groups: list[list[int]] = []
        for n in range(len(pieces)):
            if groups:
                joined = self.images.get("".join(pieces[groups[-1][0]:n + 1]), size, color, True)
                room = avail - (indent if len(groups) > 1 else 0.0)
                if joined is not None and joined.width <= room:
                    groups[-1][1] = n + 1
                    continue
            groups.append([n, n + 1])
        sizes = []
        for k, (i, j) in enumerate(groups):
            line = ("{}" if k else "") + "".join(pieces[i:j])
            image = self.images.get(line, size, color, True)
            room = avail - (indent if k else 0.0)
            line_size = size
            if image is not None and image.width > room:  # a piece with no place to break
                line_size = int(size * max(room / image.width, MIN_SCALE / FIT_SCALE) * 4) / 4
            sizes.append(line_size)
        return strip, [tuple(g) for g in groups], sizes, indent

    def _too_wide(self, latex: str, size: float, color: int, room: float) -> bool:
        image = self.images.get(latex, size, color, True)
        return image is not None and image.width > room

    @staticmethod
    def _image_line(image, avail: float, centre: bool = False, indent: float = 0.0) -> None:
        pos = imgui.get_cursor_screen_pos()
        x = pos.x + (max((avail - image.width) / 2.0, 0.0) if centre else indent)
        imgui.get_window_draw_list().add_image(
            imgui.ImTextureRef(image.glo), imgui.ImVec2(x, pos.y),
            imgui.ImVec2(x + image.width, pos.y + image.height), imgui.ImVec2(0, 0),
            imgui.ImVec2(*image.uv))
        imgui.dummy(imgui.ImVec2(max(avail, x - pos.x + image.width), image.height))


_COMMAND = re.compile(r"\\([A-Za-z]+|.)", re.S)
_DIGIT = re.compile(r"\d")


def _strip_left_right(latex: str) -> str:
    """\\left( and \\right) as plain brackets, which may be broken between."""
    return re.sub(r"\\(?:left|right)(?=[()\[\]])", "", latex)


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


__all__ = ["RichText", "break_points"]
