"""The lesson's pictures in the lesson panel: the reference picture (the variants side by
side) that the texts' "left" and "right" speak of, and a button per variant that puts it in
the views as an undoable edit. Real pyglet events on the headless viewer."""

from __future__ import annotations

import re

import pytest
from pyglet.window import key

from app.analysis.reference import GAP
from app.cli import lesson_paths
from app.core.lesson import load_lesson
from tests.ui.conftest import click, click_at, press_key

LESSONS = [load_lesson(p) for p in lesson_paths()]
# a text that speaks of pictures by their place
PLACES = re.compile(r"\b(ezker|eskuin|left|right)", re.IGNORECASE)


def _open(app, lesson) -> None:
    app.do("goto", app.session.deck.find(lesson.path))
    app.ui.open_panels.add("lesson")
    for _ in range(3):
        app.step(force=True)
    if lesson.exercises and not app.views.exercise.folded:
        click(app, "exercise.header")  # the exercise box folded: the pictures in sight
        for _ in range(2):
            app.step(force=True)


@pytest.mark.parametrize("lesson", [le for le in LESSONS if le.variants],
                         ids=lambda le: le.slug)
def test_every_lesson_with_variants_shows_its_picture_and_a_button_per_variant(app, lesson):
    _open(app, lesson)
    x0, y0, x1, y1 = app.widgets.rects["lesson.picture"]
    n, (w, h) = len(lesson.variants), lesson.size
    assert (x1 - x0) / (y1 - y0) == pytest.approx((n * w + (n - 1) * GAP) / h, rel=0.02)
    for k in range(n):
        assert f"lesson.variant.{k}" in app.widgets.rects
    shown = [k for k in range(n) if app.widgets.values[f"lesson.variant.{k}.shown"]]
    assert shown == [k for k, v in enumerate(lesson.variants) if v.scene == app.session.scene]


def test_a_text_that_speaks_of_left_and_right_has_the_pictures_to_point_at():
    for lesson in LESSONS:
        for text in (lesson.text, lesson.text_en):
            if PLACES.search(text or ""):
                assert len(lesson.variants) >= 2, lesson.slug
                assert lesson.path.with_suffix(".png").is_file(), lesson.slug


def test_a_variant_button_and_a_click_on_the_picture_put_it_in_the_views_undoably(app):
    lesson = next(le for le in LESSONS if le.slug.startswith("01-"))
    _open(app, lesson)
    before = app.session.scene
    assert before == lesson.variants[1].scene  # the lesson opens on its lit variant
    click(app, "lesson.variant.0")
    assert app.session.scene == lesson.variants[0].scene and not app.session.scene.lighting
    app.step()
    assert app.widgets.values["lesson.variant.0.shown"]
    assert not app.widgets.values["lesson.variant.1.shown"]
    assert app.views.gpu.scene is app.session.scene  # drawn
    press_key(app, key.Z, key.MOD_CTRL)
    assert app.session.scene == before
    # the left half of the picture is the first variant
    x0, y0, x1, y1 = app.widgets.rects["lesson.picture"]
    click_at(app, x0 + (x1 - x0) * 0.25, app.window.height - (y0 + y1) / 2)
    assert app.session.scene == lesson.variants[0].scene


def test_every_label_the_panels_write_has_its_glyphs_in_the_ui_font(app):
    """Roboto lacks ⊗, ≤, Σ...: the math font merged into it must have them (a variant's
    label and the inspector's rows showed a missing-glyph box)."""
    from app.ui.formulas import ASCII_FALLBACK  # noqa: PLC0415

    font = app.gui.font
    labels = [v.label for le in LESSONS for v in le.variants] + \
             [v.label_en for le in LESSONS for v in le.variants] + list(ASCII_FALLBACK)
    missing = {ch for text in labels for ch in text if not font.is_glyph_in_font(ord(ch))}
    assert not missing, missing
