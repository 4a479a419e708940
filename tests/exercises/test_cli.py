"""`argitasuna exercises` and `argitasuna exercise`: the task, the verdict and its exit status
(0 right, 1 not yet, 2 bad input in one line), --reveal, --json, --lang."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from app.cli import main
from app.exercise_cmd import plain
from tests.exercises.test_generated import ALL

ROOT = Path(__file__).resolve().parents[2]


def run(capsys, *args) -> tuple[int, str, str]:
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def test_exercises_lists_every_one(capsys):
    rc, out, _ = run(capsys, "exercises", "--json")
    rows = json.loads(out)
    assert rc == 0 and len(rows) >= 18
    assert {r["kind"] for r in rows} == {"match", "predict", "choose"}
    assert {"lesson", "index", "kind", "title"} <= set(rows[0])
    lessons = {r["lesson"] for r in rows}
    assert len(lessons) == len(list((ROOT / "lessons").glob("*.toml")))
    rc, out, _ = run(capsys, "exercises")
    assert rc == 0 and len(out.strip().splitlines()) == len(rows)


def test_a_match_judged_with_set(capsys):
    rc, out, _ = run(capsys, "exercise", "07", "--set", "objects[0].material.shininess=40")
    assert rc == 0 and "Ondo!" in out
    rc, out, _ = run(capsys, "exercise", "07", "--set", "objects[0].material.shininess=20",
                     "--lang", "en")
    assert rc == 1 and "Not yet" in out and "Where:" in out and "specular" in out
    rc, out, _ = run(capsys, "exercise", "07", "--set", "objects[0].material.shininess=30",
                     "--json")
    data = json.loads(out)
    assert rc == 1 and data["kind"] == "match" and data["index"] == 1
    v = data["verdict"]
    assert v["correct"] is False and v["error"] > v["tolerance"] == 8
    assert v["feedback"] and v["worst_pixel"] and "solution" not in data


def test_a_drawing_order_is_a_set_of_indices(capsys):
    rc, out, _ = run(capsys, "exercise", "16", "--set", "objects=[0,1,3,2]")
    assert rc == 0, out
    rc, out, _ = run(capsys, "exercise", "16", "--set", "objects=[0,1,2,3]", "--lang", "en")
    assert rc == 1 and "Not yet" in out


def test_a_predict_and_its_computation(capsys):
    rc, out, _ = run(capsys, "exercise", "10", "2", "--json", "--reveal")
    data = json.loads(out)
    value = data["solution"]["value"]
    assert rc == 0 and data["verdict"] is None and data["given"][0][0].startswith("r =")
    rc, out, _ = run(capsys, "exercise", "10", "2", "--answer", f"{value:.4f}", "--json")
    data = json.loads(out)
    assert rc == 0 and data["verdict"]["correct"] and data["computation"]
    assert any(row[0].strip().startswith("d0") for row in data["computation"])
    rc, out, _ = run(capsys, "exercise", "10", "2", "--answer", f"{value + 0.05:.4f}")
    assert rc == 1 and "handiegia" in out and "d0" not in out


def test_an_rgb_answer_in_8_bits_is_recognised(capsys):
    rc, out, _ = run(capsys, "exercise", "05", "--answer", "46, 122, 54", "--lang", "en")
    assert rc == 1 and "divide by 255" in out


def test_a_choose_by_number_or_label(capsys):
    rc, out, _ = run(capsys, "exercise", "02", "--answer", "2")
    assert rc == 0 and "Ondo!" in out
    rc, out, _ = run(capsys, "exercise", "02", "--answer", "phong", "--lang", "en")
    assert rc == 1 and "No: Phong" in out and "round" in out
    rc, out, _ = run(capsys, "exercise", "02", "--reveal", "--json")
    assert json.loads(out)["solution"]["options"] == [2]


def test_the_task_in_either_language(capsys):
    rc, out, _ = run(capsys, "exercise", "03", "1")
    assert rc == 0 and "ariketa 1 / 3" in out and "y_s = 19.5" in out and "I_1 = (" in out
    assert "$" not in out and "\\mathbf" not in out  # LaTeX as plain text
    rc, out, _ = run(capsys, "exercise", "03", "1", "--lang", "en")
    assert "exercise 1 of 3" in out and "Given:" in out


@pytest.mark.parametrize("args, words", [
    (["exercise", "07", "--answer", "40"], "not --answer"),
    (["exercise", "02", "--set", "shading.model=flat"], "not --set"),
    (["exercise", "07", "9"], "no such exercise"),
    (["exercise", "99"], "no such lesson"),
    (["exercise", "07", "--set", "objects[0].material.shininess=200"], "[0, 128]"),
    (["exercise", "07", "--set", "objects[5].material.shininess=2"], "out of range"),
    (["exercise", "07", "--set", "shininess"], "KEY=VALUE"),
    (["exercise", "03", "--answer", "0.1, 0.2"], "2 numbers"),
    (["exercise", "02", "--answer", "7"], "no such option"),
    (["exercise", "02", "--answer", "Lambert"], "no option is called"),
    (["exercise", "16", "--set", "objects=[0,0,1,2]"], "each of the 4 objects once"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, args, words):
    rc, out, err = run(capsys, *args)
    assert rc == 2 and out == "", out
    assert err.count("\n") == 1 and words in err, err


def test_exit_status_through_the_installed_command():
    """The real process: 1 for not yet (a grader's script reads it), 0 for right."""
    base = [sys.executable, "-m", "app", "exercise", "15"]
    wrong = subprocess.run([*base, "--set", "objects[1].blend.src=ONE"], cwd=ROOT,
                           capture_output=True, text=True, timeout=120)
    right = subprocess.run([*base, "--set", "objects[1].blend.src=ONE_MINUS_DST_COLOR",
                            "--set", "objects[1].blend.dst=ONE"], cwd=ROOT,
                           capture_output=True, text=True, timeout=120)
    assert (wrong.returncode, right.returncode) == (1, 0), (wrong.stderr, right.stderr)


def test_the_terminal_shows_no_latex_command_of_any_exercise():
    """Every task, hint, explanation and option as `argitasuna exercise` prints it: the
    lecture's symbols (α, σ, ‖n‖), never a backslash command a terminal cannot typeset."""
    left = []
    for slug, ex in ALL:
        texts = [ex.task, ex.task_en, ex.explanation, ex.explanation_en, *ex.hints,
                 *ex.hints_en]
        for o in getattr(ex, "options", ()):
            texts += [o.label, o.label_en, o.explanation, o.explanation_en]
        for text in texts:
            for command in re.findall(r"\\[A-Za-z]+", plain(text)):
                left.append(f"{slug} {ex.number}: {command}")
    assert not left, left
