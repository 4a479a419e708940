"""The formula panel typesets the numbers of every frame of a slider drag, and its memory
stays bounded: the textures are ours (app/ui/tex_images.py), at most MAX_IMAGES of them
between frames, the rest released, and imgui's own texture list (where imgui_md would leave
one for every formula text) does not grow. Real frames of the headless viewer."""

from __future__ import annotations

from dataclasses import replace

import pytest
from imgui_bundle import imgui

from app.ui.tex_images import TexImages
from tests.ui.conftest import imgui_textures, show, spot_scene


def test_every_frame_of_a_drag_is_typeset_with_its_numbers_and_memory_stays_bounded(
        app, monkeypatch):
    if not app.md.latex:
        pytest.skip("MicroTeX cannot run here: formulas are plain text")
    images = app.md.images
    monkeypatch.setattr(images, "MAX_IMAGES", 12)  # a short drag must evict (160 otherwise)
    show(app, spot_scene(), {"lights", "formula"})
    for _ in range(3):
        app.step(force=True)
    before = imgui_textures(app)
    typeset, released, made = images.typeset, images.released, images.made
    light = app.session.scene.lights[0]
    for k in range(40):
        g = 0.2 + 0.015 * k
        app.session.scene = replace(app.session.scene,
                                    lights=(replace(light, diffuse=(g, 0.5, 0.5, 1.0)),))
        app.step(force=True)
        # this frame's formula carries this frame's value, typeset (not plain text)
        assert f"{g:.3f}" in app.formula.text, k
        assert any(f"{g:.3f}" in latex for latex in app.md.rich.drawn), k
        assert not app.md.rich.as_text, app.md.rich.as_text
        # what is kept between frames is bounded (the frame's own images on top)
        assert len(images) <= images.MAX_IMAGES + len(app.md.rich.drawn)
    app.step(force=True)
    assert images.typeset - typeset >= 40  # new numbers: new images, on every frame
    assert images.made - made <= (images.typeset - typeset) // 4  # textures mostly reused
    assert images.released - released >= 40 - images.MAX_IMAGES  # and the old ones went
    assert len(images) <= images.MAX_IMAGES + len(app.md.rich.drawn)
    assert images.nbytes <= images.MAX_BYTES
    assert imgui_textures(app) == before  # imgui holds no texture per formula
    assert not app.gl_errors


def test_the_cache_releases_what_it_evicts_and_keeps_what_a_frame_draws(app):
    """TexImages on its own: an image drawn in the frame being built is never evicted; an
    evicted one's texture is pooled for reuse (or released past the pool's bound), and
    clear() releases every texture (their GL names are no longer textures)."""
    if not app.md.latex:
        pytest.skip("MicroTeX cannot run here")
    images = TexImages(app.ctx)
    images.MAX_IMAGES = 2
    images.begin_frame()
    first = [images.get(rf"x_{{{k}}} = {k}", 18.0, 0xFFFFFFFF, True) for k in range(5)]
    assert all(im is not None and im.width > 0 and im.height > 0 for im in first)
    assert images.get(r"x_{0} = 0", 18.0, 0xFFFFFFFF, True) is first[0]  # a hit
    images.begin_frame()  # all five were drawn last frame: none goes yet
    assert len(images) == 5
    images.get(r"x_{4} = 4", 18.0, 0xFFFFFFFF, True)
    images.begin_frame()
    images.begin_frame()
    assert len(images) == 2 and images.released == 3
    assert [im.alive for im in first] == [True, False, False, False, True]  # LRU went
    again = images.get(r"x_{1} = 1", 18.0, 0xFFFFFFFF, True)  # the same size: a pooled one
    assert again is not first[1] and any(again.texture is im.texture for im in first[1:4])
    assert images.made == 5
    images.MAX_FREE = 0
    images.begin_frame()
    images.begin_frame()  # over the bound again, no pool: released
    assert any(type(im.texture.mglo).__name__ == "InvalidObject" for im in first[:5])
    kept = [im for im in (*first, again) if im.alive]
    images.clear()
    assert len(images) == 0 and images.nbytes == 0
    for im in kept:
        assert type(im.texture.mglo).__name__ == "InvalidObject"


def test_rejected_latex_is_shown_as_its_source_not_dropped(app):
    if not app.md.latex:
        pytest.skip("MicroTeX cannot run here")
    images = TexImages(app.ctx)
    images.begin_frame()
    assert images.get(r"x}", 18.0, 0xFFFFFFFF, True) is None  # MicroTeX raises on it
    assert "closing" in images.failed[r"x}"]
    app.md.begin_frame()
    app.md.rich.images, kept = images, app.md.rich.images
    try:
        imgui.new_frame()  # a frame of our own, outside the viewer's step
        imgui.begin("probe")
        app.md.rich.draw("Text $x}$ and\n\n$$y}$$\n")
        imgui.end()
        imgui.end_frame()
        assert app.md.rich.as_text == [r"x}", r"y}"]
    finally:
        app.md.rich.images = kept
