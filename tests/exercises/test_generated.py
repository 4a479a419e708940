"""Every exercise of every lesson, generated from the lessons' [[exercises]] (a new one is
covered without a line here, but for a predict's closed form in closed_forms.py):

- match: the start fails; the solution (its --set edits on the start scene) passes; each
  solution value moved by its step (each component on its own) fails, moved by `close`
  (an honest estimate) passes; every `wrong` value fails;
- predict: the value is the record's, it equals the closed form written in closed_forms.py,
  the student's route from the givens as shown passes, the plausible mistakes fail;
- choose: the right option(s) pass and every other fails, each with its own explanation;
- every lesson has an exercise, the set uses all three kinds, both languages everywhere.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from app.analysis import exercises as judge
from app.cli import LESSONS_DIR
from app.core import exercise as exm
from app.core.lesson import load_lesson
from tests.exercises.closed_forms import CLOSED

LESSONS = {p.stem: load_lesson(p) for p in sorted(LESSONS_DIR.glob("*.toml"))}
ALL = [(slug, ex) for slug, le in LESSONS.items() for ex in le.exercises]
IDS = [f"{slug}-{ex.number}" for slug, ex in ALL]


def of_kind(kind):
    pairs = [(s, e) for s, e in ALL if e.kind == kind]
    return pytest.mark.parametrize("slug, ex", pairs, ids=[f"{s}-{e.number}" for s, e in pairs])


def test_every_lesson_has_an_exercise_and_all_three_kinds_are_used():
    assert len(LESSONS) >= 18
    without = [slug for slug, le in LESSONS.items() if not le.exercises]
    assert without == [], f"lessons without an exercise: {without}"
    assert {ex.kind for _, ex in ALL} == set(exm.KINDS)


# the ones the lecture's slides suggest first (issue 19)
FIRST = {
    "02-itzaldura-ereduak": ("choose", "shading"),
    "03-gouraud-eskaneatzea": ("predict", "scanline.Ip"),
    "07-ispilu-isla-phong": ("match", "objects[0].material.shininess"),
    "11-argi-fokua": ("match", "lights[0].spot_cutoff"),
    "16-objektu-gardenak": ("match", "objects"),
    "17-lanbroa": ("match", "fog.mode"),
    "14-materialak": ("choose", "copper"),
}


@pytest.mark.parametrize("slug", sorted(FIRST))
def test_the_exercises_the_slides_suggest_exist(slug):
    kind, what = FIRST[slug]
    found = []
    for ex in LESSONS[slug].exercises:
        if ex.kind != kind:
            continue
        if kind == "match":
            found += [s.key for s in ex.solution]
        elif kind == "predict":
            found.append(ex.quantity.text)
        else:
            found += [o.label for o in ex.options if o.correct]
            found.append("shading" if any("Gouraud" in o.label for o in ex.options) else "")
    assert any(what in f for f in found), (slug, kind, found)


@pytest.mark.parametrize("slug, ex", ALL, ids=IDS)
def test_texts_in_both_languages(slug, ex):
    for name in ("title", "task", "explanation"):
        assert ex.text(name, "eu").strip() and getattr(ex, f"{name}_en").strip(), (slug, name)
    assert ex.hints and len(ex.hints) == len(ex.hints_en), "staged hints, in both languages"
    for o in getattr(ex, "options", ()):
        assert o.label and o.label_en and o.explanation and o.explanation_en, o


# --- match --------------------------------------------------------------------------------


def _sets(ex, k=None, value=None):
    sets = [(s.key, s.value) for s in ex.solution]
    if k is not None:
        sets[k] = (ex.solution[k].key, value)
    return judge.apply_sets(ex.scene, sets, f"{ex.title}")


def _moved(step, delta, component):
    v = copy.deepcopy(step.value)
    if isinstance(v, list):
        v[component] += delta
    else:
        v += delta
    return v


@of_kind("match")
def test_match_start_fails_and_solution_passes(slug, ex):
    start = judge.judge_match(ex, ex.scene)
    assert not start.correct, f"{slug}: the starting scene already meets the target"
    assert start.mask.any() and start.worst is not None and start.objects
    done = judge.judge_match(ex, _sets(ex))
    assert done.correct and done.error == 0, f"{slug}: the solution is {done.error}/255 off"


def _numeric_moves():
    out = []
    for slug, ex in ALL:
        if ex.kind != "match":
            continue
        for k, s in enumerate(ex.solution):
            if not s.step:
                continue
            comps = range(len(s.value)) if isinstance(s.value, list) else [None]
            for c in comps:
                for sign in (-1, 1):
                    out.append(pytest.param(ex, k, c, sign,
                                            id=f"{slug}-{ex.number}-{s.key}-{c}-{sign:+d}"))
    return out


@pytest.mark.parametrize("ex, k, component, sign", _numeric_moves())
def test_match_a_step_off_fails_and_an_honest_estimate_passes(ex, k, component, sign):
    s = ex.solution[k]
    off = judge.judge_match(ex, _sets(ex, k, _moved(s, sign * s.step, component)))
    assert not off.correct, f"{s.key} moved by {sign * s.step}: {off.error}/255 still passes"
    if s.closeness:
        near = judge.judge_match(ex, _sets(ex, k, _moved(s, sign * s.closeness, component)))
        assert near.correct, (f"{s.key} off by {sign * s.closeness} (an honest estimate) fails "
                              f"at {near.error}/255 > {ex.tolerance}")


def _wrong_values():
    return [pytest.param(ex, k, w, id=f"{slug}-{ex.number}-{s.key}={w}")
            for slug, ex in ALL if ex.kind == "match"
            for k, s in enumerate(ex.solution) for w in s.wrong]


@pytest.mark.parametrize("ex, k, wrong", _wrong_values())
def test_match_a_wrong_value_fails(ex, k, wrong):
    v = judge.judge_match(ex, _sets(ex, k, wrong))
    assert not v.correct, f"{ex.solution[k].key} = {wrong} passes ({v.error}/255)"


@of_kind("match")
def test_match_feedback_names_where_and_which_term(slug, ex):
    v = judge.judge_match(ex, ex.scene)
    for lang in exm.LANGS:
        lines = v.lines(lang)
        assert len(lines) >= 3 and all("\n" not in line for line in lines)
        assert any(name in " ".join(lines) for name, _ in v.objects)
    x, y = v.worst
    assert v.mask.shape == tuple(reversed(ex.size)) and v.mask[y, x]


# --- predict --------------------------------------------------------------------------------


@of_kind("predict")
def test_predict_has_a_closed_form(slug, ex):
    assert (slug, ex.number) in CLOSED, (
        f"{slug} exercise {ex.number}: write its closed form in tests/exercises/closed_forms.py")


@of_kind("predict")
def test_predict_value_is_the_records_and_the_closed_forms(slug, ex):
    x, y = ex.pixel
    rec = judge.record(ex.scene, ex.size, x, y)
    want = judge.quantity_value(rec, ex.quantity, ex.fragment)  # the record's own value
    assert np.allclose(judge.expected(ex), want, rtol=0, atol=0)
    closed = CLOSED[(slug, ex.number)]
    cf = np.asarray(closed.value(ex), dtype=float)
    assert np.abs(np.asarray(want) - cf).max() <= ex.tolerance / 2, (want, cf)
    assert judge.judge_predict(ex, np.asarray(want)).correct
    # a clear step off fails, component by component
    w = np.atleast_1d(np.asarray(want, dtype=float))
    for k in range(w.size):
        for sign in (-1, 1):
            off = w.copy()
            off[k] += sign * 2.5 * ex.tolerance
            assert not judge.judge_predict(ex, off).correct


@of_kind("predict")
def test_predict_the_students_route_passes_and_mistakes_fail(slug, ex):
    givens = dict(judge.given_values(ex))
    closed = CLOSED[(slug, ex.number)]
    honest = np.atleast_1d(np.asarray(closed.from_givens(givens), dtype=float))
    text = ", ".join(f"{v:.4g}" for v in honest)
    v = judge.judge_predict(ex, text)
    assert v.correct, f"from the givens as shown: {text} is {v.error} off (±{ex.tolerance})"
    assert closed.mistakes, "name a plausible mistake"
    for name, mistake in closed.mistakes.items():
        wrong = np.atleast_1d(np.asarray(mistake(ex, givens), dtype=float))
        verdict = judge.judge_predict(ex, wrong)
        assert not verdict.correct, f"the mistake '{name}' ({wrong}) passes"
        assert verdict.lines("eu") and verdict.lines("en")


# --- choose ---------------------------------------------------------------------------------


@of_kind("choose")
def test_choose_right_passes_every_other_fails(slug, ex):
    assert ex.right
    for k, o in enumerate(ex.options, start=1):
        v = judge.judge_choose(ex, k)
        assert v.correct == o.correct
        assert o.why("eu") in v.lines("eu") and o.why("en") in v.lines("en")
        by_label = judge.judge_choose(ex, o.label_en)
        assert by_label.option == k
    assert judge.picture(ex).shape == (ex.size[1], ex.size[0], 4)


def test_docs_list_every_exercise():
    text = (LESSONS_DIR.parent / "docs" / "EXERCISES.md").read_text(encoding="utf-8")
    missing = [f"{slug} {ex.number}" for slug, ex in ALL
               if f"| {slug} | {ex.number} | {ex.kind} | {ex.title_en}" not in text]
    assert not missing, f"docs/EXERCISES.md lacks {missing}"
