"""The difference view's honest colour scale (issue 22 item 6): 0 and 1/255, the rounding
between two correct renderers, are neutral greys; colour starts at the tolerance, 2/255;
the legend is drawn from the same rule and says so."""

from __future__ import annotations

import numpy as np
import pytest

from app.ui.views import SEEN_FROM, diff_colors, diff_heatmap, heat_color, legend_colors


def neutral(rgb) -> bool:
    return int(rgb[0]) == int(rgb[1]) == int(rgb[2])


@pytest.mark.parametrize("scale", [4, 16, 128])
def test_zero_and_one_are_greys_and_colour_starts_at_two(scale):
    base = np.full((1, 256, 3), 120, np.uint8)
    d = np.arange(256, dtype=np.int16)[None]
    rgb = diff_colors(d, base, scale)[0]
    assert neutral(rgb[0]) and neutral(rgb[1]) and rgb[1, 0] > rgb[0, 0]
    assert SEEN_FROM == 2
    for v in range(2, scale + 1):  # every difference worth seeing is a colour, not a grey
        assert not neutral(rgb[v]), (v, rgb[v])
    # a difference of 2 is already a clear colour: away from black and from the greys
    assert int(rgb[2].max()) - int(rgb[2].min()) >= 40
    # the ramp brightens towards the top of the scale, and stays there beyond it
    lum = rgb[2:scale + 1].astype(int).sum(axis=1)
    assert (np.diff(lum) >= -1).all() and tuple(rgb[scale]) == tuple(rgb[255])


def test_a_difference_of_one_everywhere_reads_as_grey_not_as_an_error():
    """Lessons 15 and 16: the gpu and the cpu differ by 1/255 over the blended square; that
    area was solid magenta next to exact grey."""
    a = np.full((8, 8, 4), 100, np.uint8)
    b = a.copy()
    b[:, 4:, 0] += 1
    heat = diff_heatmap(a, b)
    assert heat.max == 1 and heat.share_over_2 == 0.0
    assert all(neutral(p) for p in heat.rgba8[..., :3].reshape(-1, 3))
    assert not np.array_equal(heat.rgba8[0, 0], heat.rgba8[0, 7])  # but visible


def test_the_legend_is_drawn_from_the_same_rule():
    scale = 8
    g0, g1, stops = legend_colors(scale)
    black = np.zeros((1, 3, 3), np.uint8)
    rgb = diff_colors(np.array([[0, 1, 2]]), black, scale)[0] / 255.0
    assert np.allclose(g0, rgb[0], atol=1 / 255) and np.allclose(g1, rgb[1], atol=1 / 255)
    assert np.allclose(stops[0][1], rgb[2], atol=1 / 255)
    top = diff_colors(np.array([[scale]]), black, scale)[0, 0] / 255.0
    assert np.allclose(stops[-1][1], top, atol=1 / 255) and np.allclose(top, heat_color(1.0))

