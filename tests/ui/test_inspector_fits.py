"""The inspector fits at 1280x720 (issue 22 item 7): every value in sight without scrolling
sideways (they wrap), and where its two y meet it names both: the header's row counts from
the top, the scan line's y goes up as in the lecture."""

from __future__ import annotations

import pytest
from imgui_bundle import imgui

from app.ui.state import INFO_PANELS, Pixel
from tests.ui.conftest import wait_until


def info_windows():
    for name in ("info.inspector", "info0", "info1", "info2", "info3"):
        w = imgui.internal.find_window_by_name(f"###{name}")
        if w is not None and w.active:
            yield name, w


@pytest.mark.parametrize("lang", ["eu", "en"])
@pytest.mark.parametrize("lesson, at", [("03", (0.5, 0.55)), ("11", (0.45, 0.6)),
                                        ("12", (0.5, 0.5))])
def test_every_inspector_value_is_in_sight_at_1280x720(app, lang, lesson, at):
    app.ui.lang = lang
    index = next(i for i, p in enumerate(app.session.deck.paths) if p.name.startswith(lesson))
    app.do("goto", index)
    # the lesson's edit panels and three info panels, the inspector in a column of its own
    # (with more they share tabs, and another tab may be the one shown)
    app.ui.open_panels = {p for p in app.ui.open_panels if p not in INFO_PANELS} | {
        "lesson", "formula", "inspector"}
    for _ in range(2):
        app.step(force=True)
    w, h = app.render_size
    app.ui.pinned = Pixel("gpu", int(w * at[0]), int(h * at[1]))
    assert wait_until(app, lambda: (d := app.views.inspector_data(
        app.shown_scene, app.render_size, app.ui.pinned, True)).terms is not None
        and not d.pending, 60)
    for _ in range(3):  # the tables settle their columns, the window its content size
        app.step(force=True)
    assert "panel.inspector" in app.widgets.rects
    seen = 0
    for name, window in info_windows():
        seen += 1
        inner = window.content_region_rect.max.x - window.content_region_rect.min.x
        # nothing wider than the window shows: nothing cut, nothing to scroll to
        assert window.scroll_max.x == 0 and window.content_size.x <= inner + 0.5, (
            name, window.content_size.x, inner)
    assert seen
    data = app.views.inspector_data(app.shown_scene, app.render_size, app.ui.pinned, True)
    if data.terms.top is not None and data.terms.top.scanline is not None:
        from app.ui.panels.inspector import term_lines  # noqa: PLC0415

        names = [n for n, _ in term_lines(data.terms, app.ui.tr)]
        note = app.ui.tr("insp_y_up", y_s="")
        assert any(n.startswith(note.split("(")[0]) for n in names)
    app.ui.pinned = None
    app.ui.lang = "eu"
