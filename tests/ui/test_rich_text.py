"""The viewer's own Markdown: what md_parse reads, where an equation may break, and, in real
frames of the headless viewer, every lesson text typeset in both languages with no formula
refused and no texture left behind in imgui (imgui_md kept one for every formula)."""

from __future__ import annotations

import pytest
from imgui_bundle import imgui

from app.ui.md_parse import Block, Run, blocks, runs
from app.ui.panels.lesson import lesson_text
from app.ui.panels.rich_text import break_points
from tests.ui.conftest import imgui_textures

LESSON = """## Title

A paragraph over
two lines with $x_{a}$ and `GL_ONE`.

$$c = \\max(a,
0)$$

- an item
  that goes on
- **bold** and *italic*
1. numbered

| Name | Value |
|---|---|
| `GL_ZERO` | (0, 0) |

> **Note.** careful
"""


def test_blocks_reads_the_lessons_markdown():
    got = blocks(LESSON)
    assert [b.kind for b in got] == ["h", "p", "eq", "li", "li", "li", "table", "note"]
    assert got[0] == Block("h", "Title", level=2)
    assert got[1].text == "A paragraph over two lines with $x_{a}$ and `GL_ONE`."
    assert got[2].text == r"c = \max(a, 0)"
    assert got[3].text == "an item that goes on" and got[3].marker == "•"
    assert got[5].marker == "1."
    assert got[6].rows == (("Name", "Value"), ("`GL_ZERO`", "(0, 0)"))
    assert got[7].text == "**Note.** careful"


def test_runs_reads_inline_markdown():
    assert runs(r"a $x_{1}$ `c_d` **b *bi* b** \*not\* $$y$$") == (
        Run("text", "a "), Run("math", "x_{1}"), Run("text", " "), Run("code", "c_d"),
        Run("text", " "), Run("text", "b ", bold=True), Run("text", "bi", True, True),
        Run("text", " b", bold=True), Run("text", " *not* "), Run("math", "y"))
    assert runs("a $5 left alone") == (Run("text", "a $5 left alone"),)
    assert runs(r"\mathbf stays") == (Run("text", r"\mathbf stays"),)  # not an escape


@pytest.mark.parametrize("latex", [
    r"\mathbf{i} = a + \frac{b + c}{d} \approx 3",
    r"c \left(x + y\right) = \begin{cases} 1 + 2 & x = 1 \end{cases} + \{ 3 \}",
])
def test_break_points_rejoin_and_never_cut_a_group(latex):
    pieces = break_points(latex)
    assert "".join(pieces) == latex and len(pieces) >= 3
    for p in pieces:  # every piece typesets alone: its groups are whole
        assert p.count("{") - p.count(r"\{") == p.count("}") - p.count(r"\}")
        assert p.count(r"\left") == p.count(r"\right")
        assert p.count(r"\begin") == p.count(r"\end")


@pytest.mark.parametrize("lang", ["eu", "en"])
def test_every_lesson_text_is_typeset_and_seeing_it_again_costs_no_texture(app, lang):
    if not app.md.latex:
        pytest.skip("MicroTeX cannot run here: lesson formulas are plain text")
    app.ui.lang = lang
    counts = []
    seen: set[str] = set()
    for _ in range(2):
        for index in range(len(app.session.deck)):
            app.do("goto", index)
            if app.session.lesson_error:
                continue
            app.ui.open_panels |= {"lesson", "formula"}
            app.step(force=True)
            app.step(force=True)
            assert not app.md.rich.as_text, (app.session.lesson.slug, app.md.rich.as_text)
            text = lesson_text(app.session.lesson, lang)
            inline = {r.text for b in blocks(text) if b.kind in ("p", "li", "note")
                      for r in runs(b.text) if r.kind == "math"}
            assert inline <= set(app.md.rich.drawn), (app.session.lesson.slug, inline)  # typeset
            seen |= inline
        counts.append(imgui_textures(app))
    assert len(seen) > 50  # the lessons' inline formulas
    assert counts[1] == counts[0]  # imgui keeps no texture per formula seen
    images = app.md.images
    assert images.nbytes <= images.MAX_BYTES
    assert len(images) <= images.MAX_IMAGES + len(app.md.rich.drawn)


def test_presentation_text_is_drawn_at_the_size_it_was_measured_at(app):
    """F5 scales the style's fonts; a draw list's add_text does not apply that scale, so the
    text must be drawn at the size push_font gives (it was drawn small once, its words
    spaced for the large size)."""
    if not app.md.latex:
        pytest.skip("MicroTeX cannot run here")
    app.ui.presentation = True
    try:
        app.ui.open_panels |= {"lesson", "formula"}
        app.md.rich._layouts.clear()  # only this mode's layouts (the widths stay cached)
        for _ in range(3):
            app.step(force=True)
        scale = app.imgui.get_style().font_scale_main
        assert scale > 1.2
        ops = [op for key, layout in app.md.rich._layouts.items() if key[0] != "eq"
               for _, _, op in layout.ops if op.image is None]
        assert len(ops) > 20
        for op in ops:
            _, pushed, drawn = op.font
            assert drawn == pytest.approx(pushed * scale, rel=0.02), op.text
        # and spaced for that size: each run's width is its text's width at this scale (the
        # widths measured before F5 were once reused, and the words overlapped)
        imgui.new_frame()  # a frame of our own, after the viewer's, at the same style
        try:
            for op in ops[:60]:
                f, pushed, _ = op.font
                imgui.push_font(f, pushed)
                width = imgui.calc_text_size(op.text).x
                imgui.pop_font()
                assert op.width == pytest.approx(width, rel=0.02, abs=0.5), op.text
        finally:
            imgui.end_frame()
    finally:
        app.ui.presentation = False
        app.step(force=True)
