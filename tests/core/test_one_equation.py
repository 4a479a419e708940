"""One implementation of each term of the lighting equation (issue 23, item 1).

What renders (`lighting.light`, fast path and breakdown) is the slide functions
(`i_amb`, `i_diff`, `i_spec_blinn`, `i_spec_phong`, `c_spot`, `d`, `light_share`, ...):
- each term `light` hands back equals, bit for bit, the slide function of its name called
  on the record's own inputs (l, n, v, the distance), on random scenes and on every lesson;
- those inputs are what the lecture says they are (independent numpy, 1e-12);
- each slide function, made to give another number, changes what `light` and the cpu
  renderer give: a copy of a term written into the loop again would leave them unchanged.
"""

from __future__ import annotations

import itertools
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from app.core import lighting as lt
from app.core.lesson import load_lesson
from app.core.model import Camera, Light, LightModel, Material, Scene
from app.cpu.pipeline import CpuRenderer

ROOT = Path(__file__).resolve().parents[2]
LESSONS = sorted((ROOT / "lessons").glob("*.toml"))
ERRATA_OF_LIGHT = ("E1", "E2", "E5", "E6", "E7")  # the ones `light` computes

LIGHTS = (
    Light(type="point", position=(1.0, 2.0, 2.0), quadratic_attenuation=0.2,
          ambient=(0.1, 0.2, 0.3, 1.0)),
    Light(type="spot", position=(0.0, 3.0, 0.0), spot_direction=(0.0, -1.0, -0.5),
          spot_cutoff=30.0, spot_exponent=8.0, linear_attenuation=0.3,
          ambient=(0.2, 0.1, 0.0, 1.0)),
    Light(type="spot", position=(0.5, 0.0, 3.0), spot_direction=(0.0, 0.0, -1.0),
          spot_exponent=2.5),  # no cone
    Light(type="point", position=(0.0, 0.0, 3.0), diffuse=(0.3, 0.6, 0.9, 1.0)),
    Light(direction=(0.2, 1.0, 0.4), specular=(0.5, 0.4, 0.3, 1.0)),
    Light(direction=(0.0, 0.0, -1.0)),  # behind everything: l = -v for the infinite viewer
)
CAMERA = Camera(eye=(0.0, 0.0, 3.0))


def _points(count: int, seed: int):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(count, 3)) + (0.0, 0.0, -1.0)
    n = rng.normal(size=(count, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    n[::17] = 0.0  # normals that cancelled
    return p, n


def _options():
    for specular, local, separate in itertools.product(("blinn", "phong"), (False, True),
                                                       (False, True)):
        for k in range(len(ERRATA_OF_LIGHT) + 1):
            lecture = frozenset(ERRATA_OF_LIGHT[:k]) if k < 3 else frozenset(
                ERRATA_OF_LIGHT[k - 3:k])
            yield lt.LightingOptions(specular, local, separate, lecture)


def _same(a, b) -> bool:
    return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)


def check_by_the_slides(lit: lt.Lit, p, material: Material, eye: list[lt.EyeLight],
                        light_model: LightModel, options: lt.LightingOptions) -> None:
    """Every term of a breakdown is its slide function of the breakdown's own inputs, and
    the sums are the slides' sums."""
    terms, lecture = lit.terms, options.lecture_form
    n, v = terms.n, terms.v
    v_want = (-p / np.linalg.norm(p, axis=1, keepdims=True) if options.local_viewer
              else np.broadcast_to([0.0, 0.0, 1.0], p.shape))
    assert np.allclose(v, v_want, rtol=0, atol=1e-12)
    assert _same(terms.a_glob, lt.a_glob(light_model.ambient, material.ambient))
    assert _same(terms.m_emi, lt.m_emi(material.emission))
    i_spec = lt.i_spec_phong if options.specular == "phong" else lt.i_spec_blinn
    primary = np.broadcast_to(terms.a_glob + terms.m_emi, p.shape).copy()
    secondary = np.zeros(p.shape)
    for el, t in zip(eye, terms.lights, strict=True):
        li = el.light
        if li.type == "directional":
            assert np.allclose(t.l, el.position, rtol=0, atol=1e-12) and np.all(
                np.isinf(t.distance))
        else:
            to_light = el.position - p
            dist = np.linalg.norm(to_light, axis=1)
            assert np.allclose(t.distance, dist, rtol=1e-12, atol=0)
            assert np.allclose(t.l, to_light / dist[:, None], rtol=0, atol=1e-12)
        assert _same(t.n_dot_l, lt.dot(n, t.l))
        d = lt.d(*li.attenuation, t.distance) if li.has_attenuation else np.ones(len(p))
        assert _same(t.d, d)
        if li.type == "spot":
            keep = {}
            assert _same(t.c_spot, lt.c_spot(t.l, el.spot_direction, li.spot_exponent,
                                             li.spot_cutoff, "E6" in lecture, keep))
            assert _same(t.spot_cos, keep["spot_cos"])
        else:
            assert np.all(t.c_spot == 1.0) and t.spot_cos is None
        assert _same(t.i_amb, np.broadcast_to(lt.i_amb(material.ambient, li.ambient), p.shape))
        assert _same(t.i_diff, lt.i_diff(n, t.l, material.diffuse, li.diffuse, "E7" in lecture))
        e_spec = "E2" if options.specular == "phong" else "E1"
        keep = {}
        want = i_spec(n, t.l, v, material.shininess, material.specular, li.specular,
                      e_spec in lecture, keep=keep)
        assert _same(t.i_spec, want)
        assert _same(t.spec_dot, keep["spec_dot"])
        got_dir = t.r if options.specular == "phong" else t.h
        assert _same(got_dir, np.stack(keep["r" if options.specular == "phong" else "h"],
                                       axis=-1))
        share = lt.light_share(lt.i_amb(material.ambient, li.ambient), t.i_diff, t.i_spec,
                               d if li.has_attenuation else None,
                               t.c_spot if li.type == "spot" else None, "E5" in lecture)
        assert _same(t.primary, share[0]) and _same(t.secondary, share[1])
        primary += share[0]
        secondary += share[1]
    assert _same(lit.primary, primary) and _same(lit.secondary, secondary)
    assert _same(lit.i_tot, primary + secondary)


def test_every_term_is_its_slide_function_on_random_points():
    p, n = _points(301, 1)
    scene = Scene(camera=CAMERA, lights=LIGHTS)
    eye = lt.eye_lights(scene)
    light_model = LightModel(ambient=(0.3, 0.2, 0.1, 1.0))
    checked = 0
    for shininess in (0.0, 2.5, 40.0):
        material = Material(ambient=(0.3, 0.4, 0.5, 1.0), diffuse=(0.7, 0.5, 0.3, 0.6),
                            specular=(0.9, 0.8, 0.7, 1.0), emission=(0.05, 0.0, 0.1, 1.0),
                            shininess=shininess)
        for options in _options():
            with np.errstate(invalid="ignore"):
                lit = lt.light(p, n, material, eye, light_model, options, breakdown=True)
                check_by_the_slides(lit, p, material, eye, light_model, options)
                fast = lt.light(p, n, material, eye, light_model, options)
            # the fast path (no breakdown, planes reused light after light) is the same sum
            assert _same(fast.primary, lit.primary) and _same(fast.secondary, lit.secondary)
            assert _same(fast.i_tot, lit.i_tot)
            checked += 1
    assert checked == 3 * 8 * 6


# --- Each slide function is the one that renders -----------------------------------------

# name, and a wrapper that makes the function give another number
_COLOUR_TERMS = ("a_glob", "m_emi", "i_amb", "i_diff", "i_spec_blinn", "i_spec_phong")
_SCALAR_TERMS = ("d", "c_spot")


def _nudged(name):
    original = getattr(lt, name)

    if name in ("light_vector",):
        def wrapper(*args, **kwargs):
            l, dist = original(*args, **kwargs)
            return tuple(c * 0.5 for c in l), dist
    elif name == "view_vector":
        def wrapper(*args, **kwargs):
            v = original(*args, **kwargs)
            return tuple(c * 0.5 for c in v)
    elif name == "light_share":
        def wrapper(*args, **kwargs):
            p, s = original(*args, **kwargs)
            return p * 1.5, s * 1.5
    else:
        def wrapper(*args, **kwargs):
            return original(*args, **kwargs) * 1.5 + 0.125
    return wrapper


NAMES = _COLOUR_TERMS + _SCALAR_TERMS + ("light_vector", "view_vector", "light_share")


@pytest.mark.parametrize("name", NAMES)
def test_changing_a_slide_function_changes_what_renders(name, monkeypatch):
    p, n = _points(200, 2)
    specular = "phong" if name == "i_spec_phong" else "blinn"
    options = lt.LightingOptions(specular=specular, local_viewer=True)
    scene = Scene(camera=CAMERA, lights=LIGHTS)
    material = Material(specular=(1.0, 1.0, 1.0, 1.0), shininess=10.0,
                        emission=(0.1, 0.1, 0.1, 1.0))
    args = (p, n, material, lt.eye_lights(scene), LightModel(), options)
    before = [lt.light(*args).i_tot, lt.light(*args, breakdown=True).i_tot]
    monkeypatch.setattr(lt, name, _nudged(name))
    after = [lt.light(*args).i_tot, lt.light(*args, breakdown=True).i_tot]
    for b, a in zip(before, after, strict=True):
        assert not _same(a, b), f"lighting.light does not go through lighting.{name}"


def test_the_cpu_renderer_lights_with_the_slide_functions(monkeypatch):
    scene = load_lesson(ROOT / "lessons" / "02-itzaldura-ereduak.toml").scene
    before = CpuRenderer().render(scene, (48, 36)).rgba8
    monkeypatch.setattr(lt, "i_diff", _nudged("i_diff"))
    after = CpuRenderer().render(scene, (48, 36)).rgba8
    assert not np.array_equal(before, after)


# --- Every lesson --------------------------------------------------------------------------

SIZE = (40, 30)


def _lesson_scenes(path):
    le = load_lesson(path)
    for scene in [le.scene] + [v.scene for v in le.variants]:
        yield scene
        for e in ERRATA_OF_LIGHT:
            yield replace(scene, lecture_form=scene.lecture_form ^ {e})


def _check_record(li, scene: Scene, eye: dict[int, lt.EyeLight]) -> None:
    """A record's lighting (app/cpu/record.py) at one point against the slide functions of
    its own inputs."""
    options = lt.LightingOptions.from_scene(scene)
    lecture = options.lecture_form
    m = li.material
    n, v = li.n[None], li.v[None]
    primary, secondary = li.a_glob + li.m_emi, np.zeros(3)
    assert _same(li.a_glob, lt.a_glob(scene.light_model.ambient, m.ambient))
    for t in li.lights:
        el = eye[t.index]
        src = el.light
        l = t.l[None]
        if src.has_attenuation:
            assert _same(t.d, lt.d(*src.attenuation, np.array([t.distance]))[0])
        if src.type == "spot":
            assert _same(t.c_spot, lt.c_spot(l, el.spot_direction, src.spot_exponent,
                                             src.spot_cutoff, "E6" in lecture)[0])
        assert _same(t.i_diff, lt.i_diff(n, l, m.diffuse, src.diffuse, "E7" in lecture)[0])
        i_spec = lt.i_spec_phong if options.specular == "phong" else lt.i_spec_blinn
        e_spec = "E2" if options.specular == "phong" else "E1"
        with np.errstate(invalid="ignore"):
            want = i_spec(n, l, v, m.shininess, m.specular, src.specular, e_spec in lecture)[0]
        assert _same(t.i_spec, want)
        p_j, s_j = lt.light_share(lt.i_amb(m.ambient, src.ambient), t.i_diff[None],
                                  t.i_spec[None], np.array([t.d]) if src.has_attenuation
                                  else None, np.array([t.c_spot]) if src.type == "spot"
                                  else None, "E5" in lecture)
        primary, secondary = primary + p_j[0], secondary + s_j[0]
    assert _same(li.primary, primary) and _same(li.secondary, secondary)


@pytest.mark.parametrize("path", LESSONS, ids=[p.stem[:3] for p in LESSONS])
def test_every_lesson_is_lit_by_the_slide_functions(path):
    rng = np.random.default_rng(int(path.stem[:2]))
    renderer = CpuRenderer()
    checked = 0
    for scene in _lesson_scenes(path):
        if not scene.lighting:
            continue
        eye = {el.index: el for el in lt.eye_lights(scene)}
        frame = renderer.render(scene, SIZE)
        ys, xs = np.nonzero(frame.info["object_ids"] >= 0)
        for k in rng.choice(len(xs), size=min(4, len(xs)), replace=False):
            for f in renderer.inspect(scene, SIZE, int(xs[k]), int(ys[k])).fragments:
                for li in ([f.lighting] if f.lighting else []) + list(f.vertex_lighting or ()):
                    _check_record(li, scene, eye)
                    checked += 1
    assert checked
