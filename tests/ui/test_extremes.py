"""Extreme slider values (shininess 0 and 128, spot cutoff 0 and 90, every attenuation 0,
fog start = end) through the viewer's own widgets: nothing crashes, and no NaN reaches the
views, the inspector, the formula, the GL code or the statistics."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import replace

import numpy as np
import pytest

from app.core.model import Fog, Light
from tests.ui.conftest import (
    center,
    inspector_of,
    show,
    sphere_scene,
    spot_scene,
    stats_of,
    wait_cpu,
    wait_until,
)


def point_scene():
    return replace(sphere_scene(model="phong"),
                   lights=(Light(type="point", position=(1.0, 1.5, 2.5), linear_attenuation=0.2),))


def fog_scene():
    return replace(sphere_scene(), fog=Fog(mode="linear", start=2.0, end=6.0,
                                           color=(0.5, 0.5, 0.6, 1.0)))


EXTREMES = [
    ("shininess 0", sphere_scene, "material", [("material.specular", (1.0, 1.0, 1.0, 1.0)),
                                              ("material.shininess", 0.0)]),
    ("shininess 128", sphere_scene, "material", [("material.specular", (1.0, 1.0, 1.0, 1.0)),
                                                ("material.shininess", 128.0)]),
    ("cutoff 0", spot_scene, "lights", [("light0.spot_cutoff", 0.0)]),
    ("cutoff 90", spot_scene, "lights", [("light0.spot_cutoff", 90.0),
                                         ("light0.spot_exponent", 128.0)]),
    ("attenuation all 0", point_scene, "lights", [("light0.constant_attenuation", 0.0),
                                                  ("light0.linear_attenuation", 0.0),
                                                  ("light0.quadratic_attenuation", 0.0)]),
    ("spot attenuation all 0", spot_scene, "lights", [("light0.constant_attenuation", 0.0)]),
    ("fog start = end", fog_scene, "fog", [("fog.start", 4.0), ("fog.end", 4.0)]),
    ("fog start = end = 0", fog_scene, "fog", [("fog.end", 0.0), ("fog.start", 0.0)]),
]


def _numbers(o):
    if dataclasses.is_dataclass(o) and not isinstance(o, type):  # the pixel record
        o = {f.name: getattr(o, f.name) for f in dataclasses.fields(o)}
    if isinstance(o, dict):
        for v in o.values():
            yield from _numbers(v)
    elif isinstance(o, list | tuple):
        for v in o:
            yield from _numbers(v)
    elif isinstance(o, np.ndarray) and o.dtype.kind in "fc":
        yield from o.reshape(-1).tolist()
    elif isinstance(o, float):
        yield o


@pytest.mark.parametrize("name, make, panel, edits", EXTREMES, ids=[e[0] for e in EXTREMES])
def test_extreme_values_never_crash_and_never_show_nan(app, name, make, panel, edits):
    show(app, make(), {panel, "inspector", "formula", "glcode", "stats"})
    for wid, value in edits:
        app.widgets.inject[wid] = value
        app.step()
    for wid, value in edits:
        got = app.widgets.values[wid]
        assert got == pytest.approx(value), wid
    assert wait_cpu(app)
    # the inspector at the centre of the gpu view
    x, y = center(app, "view.gpu")
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    assert wait_until(app, lambda: inspector_of(app).terms is not None)
    assert wait_until(app, lambda: app.formula.entry is not None)  # made with the pixel
    data = inspector_of(app)
    assert not any(math.isnan(v) for v in _numbers(data.terms)), name
    texts = [app.formula.text, getattr(app.formula.text, "plain", ""), app.glcode.text,
             " ".join(stats_of(app).values()), app.ui.status]
    for text in texts:
        assert "nan" not in text.lower().replace("nahasketa", ""), (name, text[:300])
    # the views agree: no renderer drew garbage where the other drew a picture
    assert app.views.diff.max <= 8 or app.views.diff.share_over_2 < 1.0, (name, app.views.diff.max,
                                                              app.views.diff.share_over_2)

