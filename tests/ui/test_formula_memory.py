"""The formula panel does not typeset a new formula (a texture imgui_md keeps for good)
for every frame of a slider drag: the moving numbers show as plain text, the formula is
typeset once where the drag stops. Real frames of the headless viewer."""

from __future__ import annotations

import time
from dataclasses import replace

import pytest

from app.ui.panels.formula import FormulaText
from tests.ui.conftest import show, spot_scene


def textures(app) -> int:
    app.imgui.set_current_context(app.imgui_ctx)
    return len(app.imgui.get_platform_io().textures)


def test_moving_numbers_are_typeset_where_they_stop_not_on_every_frame(app):
    """A light's colour changed on every frame, as a slider drag does (slower than the
    formula panel's own 0.1 s throttle, faster than SETTLE_SECONDS)."""
    if not app.md.latex:
        pytest.skip("imgui_md without LaTeX here: nothing is typeset")
    show(app, spot_scene(), {"lights", "formula"})
    time.sleep(app.md.SETTLE_SECONDS + 0.05)
    for _ in range(3):
        app.step(force=True)
    typeset, texs, plain = app.md.typeset, textures(app), app.md.shown_plain
    texts = set()
    light = app.scene.lights[0]
    for k in range(12):
        g = 0.3 + 0.05 * k
        app.set_scene(replace(app.scene, lights=(replace(light, diffuse=(g, g, g, 1.0)),)))
        time.sleep(FormulaText.MIN_INTERVAL + 0.02)
        app.step(force=True)
        texts.add(str(app.formula.text))
    assert len(texts) >= 8  # the formula's numbers changed on most frames...
    assert app.md.shown_plain - plain >= 6  # ...shown as plain text meanwhile
    assert app.md.typeset - typeset <= 1
    time.sleep(app.md.SETTLE_SECONDS + 0.05)
    assert app.md.pending
    for _ in range(3):
        app.step()  # the viewer draws the settled formula by itself (pending)
    assert not app.md.pending
    assert 1 <= app.md.typeset - typeset <= 2  # typeset where the numbers stopped
    assert textures(app) - texs <= 2 * 12  # not a set of textures per frame
