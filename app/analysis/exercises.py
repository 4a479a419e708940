"""Judging a lesson's exercises (app/core/exercise.py) with the cpu reference and its record
of every pixel (app/cpu/record.py). For the viewer, the command line and the tests alike:

    judge_match(ex, scene)              the student's scene against the target picture
    judge_predict(ex, "0.2, 0.5, 0.8")  a number or a triple against the record's value
    judge_choose(ex, "2")               an option (its number or label)
    apply_sets(ex.scene, [(key, value), ...])   --set's edits, the key paths of `sweep`
    expected(ex)                        a predict exercise's value, read from the record now
    given_values(ex)                    what its task gives: (symbol, value text) pairs
    solution(ex, lang)                  what a lecturer reveals

Each returns a `Verdict`: correct, the error and the tolerance (1/255 for match; the
quantity's own units for predict), and feedback lines in Basque and English that say what
is wrong and where. For match: the pixels over the tolerance (away from silhouettes) as a
mask, which objects they lie on and in which part of the picture, and at the worst pixel
the term that differs most between the two records ("your specular is 0.31, the target's
0.12"). Only RGB is compared: the framebuffer's alpha after blending is not on screen.

Renders and records are cached (a slider judged again and again re-shades one kept
geometry pass); a lock keeps the kept renderers to one thread at a time.
"""

from __future__ import annotations

import math
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..core import exercise as exm
from ..core.frame import read_png
from ..core.model import Scene
from ..core.scene_io import scene_from_dict, scene_to_dict
from ..sweep import SweepError, SweepSet, _walk, parse_key_path  # its key-path walk, reused
from .metrics import silhouette_band
from .reference import kept_renderer

_lock = threading.RLock()
_CACHE = 12
_frames: OrderedDict = OrderedDict()
_records: OrderedDict = OrderedDict()


class JudgeError(ValueError):
    """An exercise that cannot be judged as written (a quantity the record lacks at the
    pixel, a --set that does not apply): one line."""


# --- renders and records, cached ----------------------------------------------------------


def _cached(cache: OrderedDict, key, make):
    with _lock:
        try:
            value = cache[key]
            cache.move_to_end(key)
            return value
        except KeyError:
            pass
        value = make()
        cache[key] = value
        while len(cache) > _CACHE:
            cache.popitem(last=False)
        return value


def frame(scene: Scene, size, slot: str = "target"):
    """The cpu Frame of `scene` at `size` (cached; `slot` keeps attempts from evicting the
    target's geometry pass)."""
    size = tuple(int(v) for v in size)
    return _cached(_frames, (scene, size), lambda: kept_renderer("cpu", slot).render(scene, size))


def record(scene: Scene, size, x: int, y: int, slot: str = "target"):
    """The cpu reference's PixelRecord of pixel (x, y), row 0 at the top (cached)."""
    size = tuple(int(v) for v in size)
    return _cached(_records, (scene, size, int(x), int(y)),
                   lambda: kept_renderer("cpu", slot).inspect(scene, size, int(x), int(y)))


def picture(ex: exm.Exercise) -> np.ndarray:
    """The exercise's own picture (its scene at the lesson's size), opaque RGBA8: what a
    choose exercise asks about, where a predict exercise's pixel is."""
    out = np.array(frame(ex.scene, ex.size).rgba8, copy=True)
    out[..., 3] = 255
    return out


def target_picture(ex: exm.MatchExercise) -> tuple[np.ndarray, np.ndarray | None]:
    """A match exercise's target (H, W, 4 uint8) and, for a target scene, its silhouette
    band (None for a target image)."""

    if ex.target is not None:
        f = frame(ex.target, ex.size)
        return f.rgba8, silhouette_band(f.info["object_ids"], f.depth)
    rgba, _ = read_png(Path(ex.target_image))
    return rgba, None


# --- --set ----------------------------------------------------------------------------------


def apply_sets(scene: Scene, sets, source: str = "--set") -> Scene:
    """`scene` with each (key, value) put at its key path, left to right, read back by the
    lesson loader (LessonError on a bad value, SweepError on a path that leads nowhere).
    `objects = [2, 0, 1]` (a list of indices) draws the objects in that order."""

    data = scene_to_dict(scene)
    for key, value in sets:
        steps = parse_key_path(key)
        if steps == ("objects",) and isinstance(value, list) and all(
                isinstance(i, int) and not isinstance(i, bool) for i in value):
            n = len(data["objects"])
            if sorted(value) != list(range(n)):
                raise SweepError(f"{source} objects={exm.value_text(value)}: a drawing order "
                                 f"names each of the {n} objects once (0..{n - 1})")
            data["objects"] = [data["objects"][i] for i in value]
            continue
        container, step = _walk(data, SweepSet(key, steps, 0, 0), source)
        if isinstance(container, list) and not (isinstance(step, int)
                                                and step < len(container)):
            raise SweepError(f"{source} {key}: out of range; the array has {len(container)} "
                             "entries")
        container[step] = value
    return scene_from_dict(data, source)


def scene_value(scene: Scene, key: str) -> Any:
    """The value at a key path of `scene` (as scene_to_dict writes it)."""

    data = scene_to_dict(scene)
    steps = parse_key_path(key)
    container, step = _walk(data, SweepSet(key, steps, 0, 0), "given_keys")
    try:
        return container[step]
    except (KeyError, IndexError, TypeError):
        raise JudgeError(f"given_keys {key}: the scene has no such value") from None


# --- verdicts --------------------------------------------------------------------------------


@dataclass(eq=False)
class Verdict:
    """How an answer fared. `error` and `tolerance` in 1/255 (match) or the quantity's units
    (predict); None for choose. `feedback[lang]`: lines that teach (what is off, where)."""

    kind: str
    correct: bool
    error: float | None
    tolerance: float | None
    feedback: dict[str, list[str]] = field(default_factory=dict)
    # match: where the error is
    mask: np.ndarray | None = None  # (H, W) bool: over the tolerance, off the silhouettes
    worst: tuple[int, int] | None = None  # (x, y), row 0 at the top
    attempt: np.ndarray | None = None  # the attempt's picture, opaque RGBA8
    objects: list[tuple[str, int]] = field(default_factory=list)  # (name, pixels over)
    # predict
    expected: np.ndarray | float | None = None
    answer: tuple[float, ...] | None = None
    record: object | None = None  # the PixelRecord (the computation, shown after answering)
    # choose
    option: int | None = None  # the number chosen (1 for the first)

    def lines(self, lang: str) -> list[str]:
        return self.feedback.get(lang) or self.feedback.get("eu", [])


def _both(key: str, **fmt) -> dict[str, str]:
    return {lang: T[lang][key].format(**{k: (v[lang] if isinstance(v, dict) else v)
                                         for k, v in fmt.items()}) for lang in exm.LANGS}


def _add(fb: dict[str, list[str]], line: dict[str, str]) -> None:
    for lang in exm.LANGS:
        fb.setdefault(lang, []).append(line[lang])


def num(x: float) -> str:
    x = float(x)
    if math.isnan(x):
        return "NaN"
    if abs(x) < 5e-6:
        return "0"
    return f"{x:.4g}"


def vec(v) -> str:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    return num(a[0]) if a.size == 1 else "(" + ", ".join(num(c) for c in a) + ")"


def tol_text(t: float) -> str:
    return f"{t:.0f}" if abs(t - round(t)) < 1e-9 else f"{t:g}"


# --- match -------------------------------------------------------------------------------------


PARTS = {"eu": [["irudiaren goiko ezkerraldean", "irudiaren goialdean",
                 "irudiaren goiko eskuinaldean"],
                ["irudiaren ezkerraldean", "irudiaren erdian", "irudiaren eskuinaldean"],
                ["irudiaren beheko ezkerraldean", "irudiaren behealdean",
                 "irudiaren beheko eskuinaldean"]],
         "en": [["in the top left of the picture", "at the top of the picture",
                 "in the top right of the picture"],
                ["on the left of the picture", "in the middle of the picture",
                 "on the right of the picture"],
                ["in the bottom left of the picture", "at the bottom of the picture",
                 "in the bottom right of the picture"]]}


def _part(mask: np.ndarray) -> dict[str, str]:
    ys, xs = np.nonzero(mask)
    h, w = mask.shape
    row = min(int(ys.mean() * 3 // h), 2)
    col = min(int(xs.mean() * 3 // w), 2)
    return {lang: PARTS[lang][row][col] for lang in exm.LANGS}


def _name(scene: Scene, i: int, lang: str) -> str:
    if i < 0:
        return T[lang]["background"]
    o = scene.objects[i]
    return o.name or Path(o.mesh).stem


def judge_match(ex: exm.MatchExercise, scene: Scene) -> Verdict:
    """The cpu render of `scene` against the target, RGB, away from silhouettes."""

    target, target_band = target_picture(ex)
    h, w = target.shape[:2]
    f = frame(scene, (w, h), "attempt")
    band = silhouette_band(f.info["object_ids"], f.depth)
    if target_band is not None:
        band = band | target_band
    diff = np.abs(target[..., :3].astype(np.int32) - f.rgba8[..., :3].astype(np.int32)).max(2)
    diff = np.where(band, 0, diff)
    error = float(diff.max())
    mask = diff > ex.tolerance
    attempt = np.array(f.rgba8, copy=True)
    attempt[..., 3] = 255
    v = Verdict("match", error <= ex.tolerance, error, ex.tolerance, mask=mask,
                attempt=attempt)
    fb: dict[str, list[str]] = {}
    if v.correct:
        _add(fb, _both("match_solved", error=tol_text(error), tol=tol_text(ex.tolerance)))
        _explanation(fb, ex)
        v.feedback = fb
        return v
    _add(fb, _both("match_not_yet", error=tol_text(error), tol=tol_text(ex.tolerance),
                   n=int(mask.sum())))
    # where: the objects under the pixels over the tolerance (the target's, and the
    # attempt's where another object shows there), and the part of the picture
    counts: dict[tuple[str, int], int] = {}
    ids_t = frame(ex.target, (w, h)).info["object_ids"] if ex.target is not None else None
    ids_a = f.info["object_ids"]
    for ids, sc in ((ids_t, ex.target), (ids_a, scene)):
        if ids is None:
            continue
        for i, n in zip(*np.unique(ids[mask], return_counts=True), strict=True):
            counts[("t" if sc is ex.target else "a", int(i))] = int(n)
    names: dict[str, dict[str, int]] = {lang: {} for lang in exm.LANGS}
    for (which, i), n in sorted(counts.items(), key=lambda kv: -kv[1]):
        sc = ex.target if which == "t" else scene
        for lang in exm.LANGS:
            nm = _name(sc, i, lang)
            names[lang][nm] = max(names[lang].get(nm, 0), n)
    v.objects = list(names["eu"].items())
    where = {lang: ", ".join(f"{nm} ({n} px)" for nm, n in list(names[lang].items())[:4])
             for lang in exm.LANGS}
    _add(fb, _both("match_where", objects=where, part=_part(mask)))
    # the worst pixel: which term differs, from both records
    yx = np.unravel_index(int(np.argmax(diff)), diff.shape)
    v.worst = (int(yx[1]), int(yx[0]))
    if ex.target is not None:
        for line in _term_difference(ex, scene, v.worst):
            _add(fb, line)
    v.feedback = fb
    return v


TERMS = ("a_glob", "m_emi", "ambient", "diffuse", "specular", "gl_color")
FACTORS = ("n_dot_l", "spec_dot", "d", "c_spot", "fog_f", "sigma", "delta")


def pixel_terms(rec) -> dict[str, Any]:
    """The pieces of the pixel's colour in the lecture's terms, from its record: a_glob (x)
    m_amb, m_emi, and summed over the lights (their d and c_spot applied, as GL adds them)
    the ambient, diffuse and specular terms; each light's factors; fog's f; the object and
    the blended result. Under Gouraud the vertices' terms are weighted as the colours are
    (the pipeline's weights): the pixel is not lit itself."""
    out: dict[str, Any] = {"object": -1, "result": None}
    f = rec.top
    if f is None:
        return out
    out["object"] = f.object
    out["result"] = np.asarray(f.blend.result[:3], dtype=np.float64)
    if f.fog is not None:
        out["fog_f"] = np.array([f.fog.f])
    if f.blend.sigma is not None:  # glBlendFunc's factors, what a blend exercise is about
        out["sigma"] = np.asarray(f.blend.sigma[:3], dtype=np.float64)
        out["delta"] = np.asarray(f.blend.delta[:3], dtype=np.float64)
    if not f.lit:
        out["gl_color"] = np.asarray(f.gl_color[:3], dtype=np.float64)
        return out
    if f.lighting is not None:
        points = [(1.0, f.lighting)]
    elif f.vertex_lighting is not None:
        points = list(zip(np.asarray(f.weights, dtype=np.float64), f.vertex_lighting,
                          strict=True))
    else:
        return out
    acc: dict[str, np.ndarray] = {}

    def add(name, value, wgt):
        acc[name] = acc.get(name, 0.0) + wgt * np.asarray(value, dtype=np.float64)

    for wgt, li in points:
        add("a_glob", li.a_glob, wgt)
        add("m_emi", li.m_emi, wgt)
        for t in li.lights:
            amb = t.c_spot * (t.i_amb if li.lecture_e5 else t.d * t.i_amb)
            add("ambient", amb, wgt)
            add("diffuse", t.c_spot * t.d * t.i_diff, wgt)
            add("specular", t.c_spot * t.d * t.i_spec, wgt)
            for name in ("n_dot_l", "spec_dot", "d", "c_spot"):
                add(f"{name}{t.index}", [getattr(t, name)], wgt)
    out.update(acc)
    return out


def _term_difference(ex: exm.MatchExercise, scene: Scene, xy) -> list[dict[str, str]]:
    x, y = xy
    rec_mine = record(scene, ex.size, x, y, "attempt")
    rec_theirs = record(ex.target, ex.size, x, y, "target")
    mine, theirs = pixel_terms(rec_mine), pixel_terms(rec_theirs)
    at = {"x": x, "y": y}
    # what reaches the pixel, in drawing order, by name (an order changed keeps no index)
    drawn_mine = [f.name for f in rec_mine.fragments]
    drawn_theirs = [f.name for f in rec_theirs.fragments]
    if drawn_mine != drawn_theirs:
        def shown(names, lang):
            return " → ".join(names) if names else T[lang]["background"]
        key = "match_object" if len(drawn_mine) <= 1 and len(drawn_theirs) <= 1 \
            else "match_layers"
        return [_both(key, **at,
                      yours={lang: shown(drawn_mine, lang) for lang in exm.LANGS},
                      target={lang: shown(drawn_theirs, lang) for lang in exm.LANGS})]
    lines = []

    def biggest(names):
        best, gap = None, 0.0
        for name in names:
            if name in mine and name in theirs:
                g = float(np.abs(np.asarray(mine[name]) - np.asarray(theirs[name])).max())
                if g > gap:
                    best, gap = name, g
        return best, gap

    colour_keys = [k for k in TERMS]
    term, gap = biggest(colour_keys)
    if term is not None and gap > 0.5 / 255:
        lines.append(_both("match_term", **at, term=TERM_NAMES[term],
                           yours=vec(mine[term]), target=vec(theirs[term])))
    factor_keys = [k for k in mine if k.rstrip("0123456789") in FACTORS]
    factor, gap = biggest(factor_keys)
    if factor is not None and gap > 1e-3:
        base = factor.rstrip("0123456789")
        light = factor[len(base):]
        symbol = FACTOR_SYMBOLS[base] + (f" (GL_LIGHT{light})" if light not in ("", "0")
                                          else "")
        lines.append(_both("match_factor", symbol=symbol, yours=vec(mine[factor]),
                           target=vec(theirs[factor])))
    if (not lines or "sigma" in mine) and mine["result"] is not None \
            and theirs["result"] is not None:  # blended: the pixel first, then σ or δ
        lines.insert(0, _both("match_term", **at, term=TERM_NAMES["result"],
                              yours=vec(mine["result"]), target=vec(theirs["result"])))
    return lines


# --- predict ---------------------------------------------------------------------------------


def quantity_value(rec, q: exm.QuantityRef, fragment: int = -1):
    """The value of `q` in pixel record `rec`: a float, or a (3,) array for a triple.
    JudgeError when the record has no such thing at the pixel (no fragment, no fog, no
    scanline, lit at the vertices only, no such light)."""
    frags = rec.fragments
    if not frags:
        raise JudgeError(f"pixel ({rec.x}, {rec.y}): only the background is there, no "
                         f"fragment has a {q.base}")
    try:
        f = frags[fragment]
    except IndexError:
        raise JudgeError(f"pixel ({rec.x}, {rec.y}): {len(frags)} fragment(s) there, no "
                         f"fragment {fragment}") from None
    root, _, leaf = q.base.partition(".")
    if q.base == "rgb":
        value = f.blend.result
    elif q.base == "color":
        value = f.color
    elif root == "lighting" or root == "light":
        if f.lighting is None:
            why = "lit at its vertices (Gouraud): the pixel has no lighting of its own" \
                if f.shading == "gouraud" else "not lit"
            raise JudgeError(f"pixel ({rec.x}, {rec.y}): {f.name} is {why}; {q.text} needs "
                             "Phong or flat shading")
        li = f.lighting
        if root == "lighting":
            value = {"n": li.n, "v": li.v, "a_glob": li.a_glob, "m_emi": li.m_emi,
                     "total": li.total, "color": li.color}[leaf]
        else:
            match = [t for t in li.lights if t.index == q.light]
            if not match:
                raise JudgeError(f"pixel ({rec.x}, {rec.y}): no GL_LIGHT{q.light} lights it "
                                 f"(lights there: {[t.index for t in li.lights]})")
            value = getattr(match[0], leaf)
            if value is None:
                raise JudgeError(f"{q.text}: GL_LIGHT{q.light} has no {leaf} here")
    elif root == "scanline":
        s = f.scanline
        if s is None:
            raise JudgeError(f"pixel ({rec.x}, {rec.y}): no scanline there "
                             f"({f.scanline_note})")
        scalars = {"x1": s.x[0], "x2": s.x[1], "x3": s.x[2], "y1": s.y[0], "y2": s.y[1],
                   "y3": s.y[2], "ys": s.y_s, "xa": s.x_a, "xb": s.x_b, "xp": s.x_p}
        triples = {"I1": s.values[0], "I2": s.values[1], "I3": s.values[2], "Ia": s.i_a,
                   "Ib": s.i_b, "Ip": s.i_p, "dI": s.d_i}
        value = scalars[leaf] if leaf in scalars else triples[leaf]
    elif root == "fog":
        if f.fog is None:
            raise JudgeError(f"pixel ({rec.x}, {rec.y}): the scene has no fog")
        value = {"z": f.fog.z, "f": f.fog.f, "phi": f.fog.phi, "after": f.fog.after}[leaf]
        if value is None:
            raise JudgeError(f"{q.text}: the lecture's φ is recorded only under E3")
    else:  # blend
        b = f.blend
        value = {"src": b.src, "dst": b.dst, "sigma": b.sigma, "delta": b.delta,
                 "result": b.result}[leaf]
        if value is None:
            raise JudgeError(f"pixel ({rec.x}, {rec.y}): {f.name} is not blended")
    a = np.asarray(value, dtype=np.float64).reshape(-1)
    if q.info.shape == "scalar":
        return float(a[0])
    a = a[:3]
    if q.length:
        return float(np.linalg.norm(a))
    if q.component is not None:
        return float(a[q.component])
    return a


def expected(ex: exm.PredictExercise):
    """The value the student is to predict, read from the record now."""
    x, y = ex.pixel
    return quantity_value(record(ex.scene, ex.size, x, y), ex.quantity, ex.fragment)


def given_values(ex: exm.PredictExercise) -> list[tuple[str, str]]:
    """(symbol, value) for each given of the task, from the record at the pixel or from the
    scene, as the student reads them (4 significant digits)."""
    out = []
    x, y = ex.pixel
    for g in ex.given:
        if g.source == "record":
            value = quantity_value(record(ex.scene, ex.size, x, y), exm.parse_quantity(g.name),
                                   ex.fragment)
            out.append((g.symbol, vec(value)))
        else:
            value = scene_value(ex.scene, g.name)
            if isinstance(value, list) and len(value) == 4 and g.name.split(".")[-1] in (
                    "ambient", "diffuse", "specular", "emission", "color", "background"):
                value = value[:3]  # a colour's alpha is not what these tasks are about
            out.append((g.symbol, vec(value) if not isinstance(value, str) else value))
    return out


def judge_predict(ex: exm.PredictExercise, answer) -> Verdict:
    """`answer`: the text the student typed (a number, or r,g,b) or the numbers. Raises
    AnswerError for text that is not the right count of numbers."""
    q = ex.quantity
    count = 1 if q.shape == "scalar" else 3
    numbers = exm.parse_numbers(answer, count) if isinstance(answer, str) else tuple(
        float(v) for v in np.asarray(answer, dtype=np.float64).reshape(-1))
    if len(numbers) != count:
        raise exm.AnswerError(f"expected {count} number(s), got {len(numbers)}")
    want = expected(ex)
    got = np.asarray(numbers, dtype=np.float64)
    w = np.asarray(want, dtype=np.float64).reshape(-1)
    gaps = got - w
    error = float(np.abs(gaps).max())
    x, y = ex.pixel
    v = Verdict("predict", error <= ex.tolerance, error, ex.tolerance, expected=want,
                answer=numbers, record=record(ex.scene, ex.size, x, y))
    fb: dict[str, list[str]] = {}
    tol = tol_text(ex.tolerance)
    if v.correct:
        _add(fb, _both("predict_right", symbol=q.symbol, value=vec(want), tol=tol))
        _explanation(fb, ex)
    else:
        if count == 1:
            _add(fb, _both("predict_high" if gaps[0] > 0 else "predict_low", tol=tol,
                           symbol=q.symbol))
        else:
            names = "RGB" if q.colour else "xyz"
            parts = {lang: ", ".join(
                f"{names[k]} " + T[lang]["high" if g > ex.tolerance else "low"
                                      if g < -ex.tolerance else "ok"]
                for k, g in enumerate(gaps)) for lang in exm.LANGS}
            _add(fb, _both("predict_parts", parts=parts, tol=tol, symbol=q.symbol))
        if q.colour and all(n > 1.0 for n in numbers) and max(numbers) <= 255:
            _add(fb, _both("predict_8bit"))
    v.feedback = fb
    return v


# --- choose ----------------------------------------------------------------------------------


def option_number(ex: exm.ChooseExercise, answer) -> int:
    """The option `answer` names: its number (1 for the first) or its label (Basque or
    English, case ignored, or the one label it begins). AnswerError otherwise."""
    n = len(ex.options)
    known = "; ".join(f"{k + 1} {o.label}" for k, o in enumerate(ex.options))
    if isinstance(answer, int) and not isinstance(answer, bool):
        k = answer
    else:
        text = str(answer).strip()
        if text.isdigit():
            k = int(text)
        else:
            want = text.casefold()
            hits = [j + 1 for j, o in enumerate(ex.options)
                    if want in (o.label.casefold(), o.label_en.casefold())]
            if not hits:
                hits = [j + 1 for j, o in enumerate(ex.options) if want and (
                    o.label.casefold().startswith(want)
                    or o.label_en.casefold().startswith(want))]
            if len(hits) != 1:
                raise exm.AnswerError(f"{text!r}: no option is called that (options: {known})")
            k = hits[0]
    if not 1 <= k <= n:
        raise exm.AnswerError(f"{answer}: no such option; give 1..{n} ({known})")
    return k


def judge_choose(ex: exm.ChooseExercise, answer) -> Verdict:
    k = option_number(ex, answer)
    o = ex.options[k - 1]
    v = Verdict("choose", o.correct, None, None, option=k)
    fb: dict[str, list[str]] = {}
    label = {lang: o.text(lang) for lang in exm.LANGS}
    _add(fb, _both("choose_right" if o.correct else "choose_wrong", label=label))
    if o.explanation:
        _add(fb, {lang: o.why(lang) for lang in exm.LANGS})
    if o.correct:
        _explanation(fb, ex)
    v.feedback = fb
    return v


def judge(ex: exm.Exercise, *, scene: Scene | None = None, answer=None) -> Verdict:
    """The one entry: a match takes `scene`, the others `answer`."""
    if isinstance(ex, exm.MatchExercise):
        return judge_match(ex, ex.scene if scene is None else scene)
    if isinstance(ex, exm.PredictExercise):
        return judge_predict(ex, answer)
    return judge_choose(ex, answer)


def _explanation(fb, ex: exm.Exercise) -> None:
    if ex.explanation:
        _add(fb, {lang: ex.text("explanation", lang) for lang in exm.LANGS})


# --- what a lecturer reveals -----------------------------------------------------------------


def solution(ex: exm.Exercise, lang: str = "eu") -> dict[str, Any]:
    """The answer, as data (the command line's --reveal, the viewer's "show the solution"):
    match: the KEY=VALUE edits; predict: the record's value and the tolerance; choose: the
    right option(s). Each with the explanation in `lang`."""
    out: dict[str, Any] = {"explanation": ex.text("explanation", lang)}
    if isinstance(ex, exm.MatchExercise):
        out["set"] = [s.set_text for s in ex.solution]
        out["tolerance"] = ex.tolerance
    elif isinstance(ex, exm.PredictExercise):
        value = expected(ex)
        out["value"] = value if isinstance(value, float) else [float(c) for c in value]
        out["text"] = vec(value)
        out["tolerance"] = ex.tolerance
    else:
        out["options"] = list(ex.right)
        out["labels"] = [ex.options[k - 1].text(lang) for k in ex.right]
    return out


def solution_lines(ex: exm.Exercise, lang: str = "eu", explanation: bool = True) -> list[str]:
    s = solution(ex, lang)
    t = T[lang]
    if isinstance(ex, exm.MatchExercise):
        lines = [t["solution_match"]] + [f"  --set {x}" for x in s["set"]]
    elif isinstance(ex, exm.PredictExercise):
        lines = [t["solution_predict"].format(symbol=ex.quantity.symbol, value=s["text"],
                                              tol=tol_text(s["tolerance"]))]
    else:
        lines = [t["solution_choose"].format(options=", ".join(
            f"{k} ({label})" for k, label in zip(s["options"], s["labels"], strict=True)))]
    if explanation and s["explanation"]:
        lines.append(s["explanation"])
    return lines


# --- the words ---------------------------------------------------------------------------------

T: dict[str, dict[str, str]] = {
    "eu": {
        "background": "hondoa",
        "match_solved": "Ondo! Helburua lortu duzu: errore handiena {error}/255 da "
                        "(tolerantzia {tol}/255).",
        "match_not_yet": "Oraindik ez: errore handiena {error}/255 da (tolerantzia {tol}/255), "
                         "{n} pixeletan tolerantziaz gainetik.",
        "match_where": "Non: {objects}; {part}.",
        "match_object": "Pixel okerrenean ({x}, {y}) zure irudiak {yours} erakusten du, eta "
                        "helburuak {target}: marrazteko ordena edo sakonera ez dator bat.",
        "match_term": "Pixel okerrenean ({x}, {y}), {term}: zurea {yours}, helburuarena "
                      "{target}.",
        "match_layers": "Pixel okerrenean ({x}, {y}) zure irudiak hauek marrazten ditu, ordena "
                        "honetan: {yours}; helburuak: {target}.",
        "match_factor": "Bertan {symbol}: zurea {yours}, helburuarena {target}.",
        "predict_right": "Ondo! Erregistroan {symbol} = {value} da (tolerantzia ±{tol}).",
        "predict_high": "Oraindik ez: zure {symbol} handiegia da (tolerantzia ±{tol}).",
        "predict_low": "Oraindik ez: zure {symbol} txikiegia da (tolerantzia ±{tol}).",
        "predict_parts": "Oraindik ez ({symbol}, tolerantzia ±{tol}): {parts}.",
        "predict_8bit": "Koloreak [0, 1] tartean daude hemen, ez 0..255 tartean: zatitu "
                        "255ez.",
        "high": "handiegia", "low": "txikiegia", "ok": "ondo",
        "choose_right": "Ondo! {label}.",
        "choose_wrong": "Ez: {label}.",
        "solution_match": "Ebazpena (helburura iristen diren aldaketak):",
        "solution_predict": "Ebazpena: {symbol} = {value} (tolerantzia ±{tol}).",
        "solution_choose": "Ebazpena: {options}.",
        "given": "Datuak",
    },
    "en": {
        "background": "the background",
        "match_solved": "Well done! You have matched the target: the largest error is "
                        "{error}/255 (tolerance {tol}/255).",
        "match_not_yet": "Not yet: the largest error is {error}/255 (tolerance {tol}/255), "
                         "{n} pixels over the tolerance.",
        "match_where": "Where: {objects}; {part}.",
        "match_object": "At the worst pixel ({x}, {y}) your picture shows {yours} and the "
                        "target {target}: the drawing order or the depth differs.",
        "match_term": "At the worst pixel ({x}, {y}), {term}: yours {yours}, the target's "
                      "{target}.",
        "match_layers": "At the worst pixel ({x}, {y}) your picture draws, in this order: "
                        "{yours}; the target: {target}.",
        "match_factor": "There {symbol}: yours {yours}, the target's {target}.",
        "predict_right": "Right! The record has {symbol} = {value} (tolerance ±{tol}).",
        "predict_high": "Not yet: your {symbol} is too high (tolerance ±{tol}).",
        "predict_low": "Not yet: your {symbol} is too low (tolerance ±{tol}).",
        "predict_parts": "Not yet ({symbol}, tolerance ±{tol}): {parts}.",
        "predict_8bit": "The colours here are in [0, 1], not 0..255: divide by 255.",
        "high": "too high", "low": "too low", "ok": "right",
        "choose_right": "Right! {label}.",
        "choose_wrong": "No: {label}.",
        "solution_match": "Solution (the edits that reach the target):",
        "solution_predict": "Solution: {symbol} = {value} (tolerance ±{tol}).",
        "solution_choose": "Solution: {options}.",
        "given": "Given",
    },
}

TERM_NAMES = {
    "a_glob": {"eu": "ingurune argi orokorra (a_glob ⊗ m_amb)",
               "en": "global ambient (a_glob ⊗ m_amb)"},
    "m_emi": {"eu": "igorpena (m_emi)", "en": "emission (m_emi)"},
    "ambient": {"eu": "ingurune argia (i_amb)", "en": "ambient term (i_amb)"},
    "diffuse": {"eu": "isla barreiatua (i_diff)", "en": "diffuse term (i_diff)"},
    "specular": {"eu": "ispilu-isla (i_spec)", "en": "specular term (i_spec)"},
    "gl_color": {"eu": "glColor kolorea", "en": "glColor colour"},
    "result": {"eu": "pixelaren kolorea", "en": "the pixel's colour"},
}
FACTOR_SYMBOLS = {"n_dot_l": "n·l", "spec_dot": "n·h / r·v", "d": "d", "c_spot": "c_spot",
                  "fog_f": "f", "sigma": "σ", "delta": "δ"}


__all__ = [
    "JudgeError",
    "Verdict",
    "apply_sets",
    "expected",
    "frame",
    "given_values",
    "judge",
    "judge_choose",
    "judge_match",
    "judge_predict",
    "option_number",
    "picture",
    "pixel_terms",
    "quantity_value",
    "record",
    "solution",
    "solution_lines",
    "target_picture",
]
