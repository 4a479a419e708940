"""The edit column fits its window: at 640x480 and 1280x720, in Basque and English, on
every lesson with every edit panel open (and the errata's tree), no widget reaches past the
column's right edge: long labels wrap above their slider or beside their box, buttons go
to the next line. (Wrapped text is imgui's own wrapping at that edge.)"""

from __future__ import annotations

import pytest

from app.ui.state import EDIT_PANELS
from tests.ui.conftest import click
from tests.ui.test_presentation import sized  # noqa: F401  (the fixture)


def overflowing(app) -> list[tuple[str, float]]:
    """The edit column's widgets whose right edge is past its content's right edge."""
    ex0, _, ex1, _ = app.widgets.rects["window.edit"]
    return [(wid, round(x1 - ex1, 1)) for wid, (x0, _, x1, _) in app.widgets.rects.items()
            if wid != "window.edit" and ex0 <= x0 < ex1 and x1 > ex1 + 0.5]


@pytest.mark.parametrize("size", [(640, 480), (1280, 720)])
@pytest.mark.parametrize("lang", ["eu", "en"])
def test_no_edit_widget_is_cut_on_the_right(sized, size, lang):  # noqa: F811
    app = sized(*size)
    app.ui.lang = lang
    cut = {}
    errata_opened = False
    for index in range(len(app.session.deck)):
        app.do("goto", index)
        if app.session.lesson_error:
            continue
        app.ui.open_panels.update(EDIT_PANELS)
        app.step(force=True)
        if "shading.errata" in app.widgets.rects and "shading.E1" not in app.widgets.rects:
            click(app, "shading.errata")  # its checkboxes have the longest labels
        errata_opened |= "shading.E1" in app.widgets.rects
        app.step(force=True)
        app.step(force=True)
        errata_opened |= "shading.E1" in app.widgets.rects
        assert "window.edit" in app.widgets.rects
        bad = overflowing(app)
        if bad:
            cut[app.session.lesson.slug] = bad
    assert errata_opened
    assert not cut, cut
