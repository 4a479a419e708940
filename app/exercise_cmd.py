"""`argitasuna exercise`: one of the lessons' exercises without the viewer (for tests,
graders and a student at a terminal; `argitasuna exercises` lists them, app/exercises_cmd.py).

    argitasuna exercise LESSON [N]                exercise N (1 for the first) of a lesson: the task
    argitasuna exercise 07 --set objects[0].material.shininess=40     a match: the edits
    argitasuna exercise 03 2 --answer 0.42,0.1,0.33                   a predict: the value
    argitasuna exercise 02 --answer 2                                 a choose: the option
    ... [--reveal] [--json] [--lang eu|en]

Exit status 0 when the answer is right (or there was none to judge), 1 when it is not yet,
2 on bad input (one line: a lesson, an N, a key path, a value, an answer that cannot be
read). `--set` takes the key paths of `argitasuna sweep`, applied to the exercise's start
scene left to right (`objects=[0,1,3,2]` draws the objects in that order). `--reveal`
prints the solution and the explanation.

The JSON: {"lesson", "index", "kind", "title", "task", "given", "options", "verdict":
{"correct", "error", "tolerance", "feedback": [lines]} or null, "solution": {...} (only
with --reveal), "computation": [[name, value], ...] (a predict answered right or revealed:
the inspector's rows of the pixel)}.
"""

from __future__ import annotations

import json
import re
import sys

from .analysis import exercises as judge
from .cli_common import UsageError, resolve_lesson
from .core import exercise as exm
from .core.lesson import LessonError, load_lesson
from .sweep import SweepError

LATEX = [  # the lessons' LaTeX as a terminal shows it
    (r"\\mathbf\{([^}]*)\}", r"\1"), (r"\\text\{([^}]*)\}", r"\1"),
    (r"\\mathrm\{([^}]*)\}", r"\1"), (r"\\otimes", "⊗"), (r"\\cdot", "·"),
    (r"\\approx", "≈"), (r"\\leq", "≤"), (r"\\geq", "≥"), (r"\\lVert|\\rVert|\\\|", "‖"),
    (r"\\lambda", "λ"), (r"\\phi", "φ"), (r"\\sigma", "σ"), (r"\\delta", "δ"),
    (r"\\alpha", "α"), (r"\\theta", "θ"), (r"\\gamma", "γ"), (r"\\pi", "π"),
    (r"\\Delta", "Δ"), (r"\\times", "×"), (r"\\pm", "±"), (r"\\circ", "°"),
    (r"\\infty", "∞"), (r"\\ldots", "…"), (r"\\arccos", "arccos"), (r"\\ln", "ln"),
    (r"\\cos", "cos"), (r"\\max", "max"), (r"\\sqrt\{([^{}]*)\}", r"√(\1)"), (r"\\to", "→"),
    (r"\\min", "min"), (r"\\frac\{([^{}]*)\}\{([^{}]*)\}", r"(\1)/(\2)"),
    (r"\\left|\\right|\\,|\\;|\\!|\\quad", " "), (r"_\{([^{}]*)\}", r"_\1"),
    (r"\^\{([^{}]*)\}", r"^\1"), (r"\$\$?", ""), (r"\*\*([^*]+)\*\*", r"\1"),
    (r"(?<![\w*])\*([^*\n]+)\*(?!\w)", r"\1"), (r"`([^`]*)`", r"\1"), (r"\\\\", ""),
    (r"[ \t]+", " "),
]


def _frac(m: re.Match) -> str:
    """\\frac{a}{b} as a/b, with parentheses only around a sum or product: 1/(y_1 - y_2)."""
    def group(x: str) -> str:
        return x if re.fullmatch(r"[\w.]+", x.strip()) else f"({x})"
    return f"{group(m[1])}/{group(m[2])}"


def plain(text: str) -> str:
    """A lesson's Markdown and LaTeX as plain text for a terminal (inline maths kept in the
    lecture's symbols: $\\mathbf{m}_{diff}$ -> m_diff)."""
    out = text.strip()
    for pattern, repl in LATEX:
        out = re.sub(pattern, _frac if pattern.startswith(r"\\frac") else repl, out)
    # Markdown's paragraphs: lines joined, a blank line between; items and code kept apart
    paragraphs = []
    for para in re.split(r"\n\s*\n", out):
        lines = [line.strip() for line in para.split("\n") if line.strip()]
        joined: list[str] = []
        for line in lines:
            if joined and not re.match(r"([-*|]|\d+\.)\s", line) and not line.startswith("gl"):
                joined[-1] += " " + line
            else:
                joined.append(line)
        paragraphs.append("\n".join(joined))
    return "\n\n".join(paragraphs)


def _load(name: str):
    path = resolve_lesson(name)
    if path.suffix.lower() != ".toml":
        raise UsageError(f"{name}: exercises live in lesson files (.toml), not in {path.suffix}")
    return path, load_lesson(path)


def _pick(path, lesson, n: str | None):
    exercises = lesson.exercises
    if not exercises:
        raise UsageError(f"{path}: this lesson has no [[exercises]]")
    if n is None:
        return exercises[0]
    if not n.strip().isdigit() or not 1 <= int(n) <= len(exercises):
        raise UsageError(f"{path}: exercise {n}: no such exercise; the lesson has "
                         f"{len(exercises)} (1..{len(exercises)})")
    return exercises[int(n) - 1]


def task_data(ex, lang: str) -> dict:
    """What the task shows: its text, the givens (predict), the options (choose)."""

    out = {"title": ex.text("title", lang), "task": ex.text("task", lang),
           "hints": list(ex.hint_list(lang))}
    if isinstance(ex, exm.PredictExercise):
        out["given"] = [[s, v] for s, v in judge.given_values(ex)]
        out["pixel"] = list(ex.pixel)
        out["quantity"] = ex.quantity.text
        out["tolerance"] = ex.tolerance
    elif isinstance(ex, exm.ChooseExercise):
        out["options"] = [o.text(lang) for o in ex.options]
    else:
        out["tolerance"] = ex.tolerance
    return out


WORDS = {
    "eu": {"exercise": "ariketa", "of": "/", "given": "Datuak", "options": "Aukerak",
           "hints": "Pistak", "pixel": "pixela (x, y), 0. errenkada goian",
           "answer_match": "Erantzun: --set GAKOA=BALIOA (sweep-en gako-bideak), "
                           "tolerantzia {tol}/255.",
           "answer_predict": "Erantzun: --answer {what} (tolerantzia ±{tol}).",
           "answer_choose": "Erantzun: --answer ZENBAKIA (edo etiketa).",
           "one": "zenbaki bat", "three": "r,g,b",
           "computation": "Pixel horren kalkulua (ikuskatzailearen errenkadak):",
           "kinds": {"match": "helburua lortu", "predict": "aurreikusi",
                     "choose": "aukeratu"}},
    "en": {"exercise": "exercise", "of": "of", "given": "Given", "options": "Options",
           "hints": "Hints", "pixel": "pixel (x, y), row 0 at the top",
           "answer_match": "Answer with --set KEY=VALUE (sweep's key paths), "
                           "tolerance {tol}/255.",
           "answer_predict": "Answer with --answer {what} (tolerance ±{tol}).",
           "answer_choose": "Answer with --answer NUMBER (or the label).",
           "one": "a number", "three": "r,g,b",
           "computation": "That pixel's computation (the inspector's rows):",
           "kinds": {"match": "match", "predict": "predict", "choose": "choose"}},
}


def computation_rows(record, lang: str) -> list[tuple[str, str]]:
    """The inspector's rows of a pixel record (app/ui/panels/inspector.py), in `lang`."""
    from .ui.panels.inspector import term_lines  # noqa: PLC0415  (imgui only when asked)
    from .ui.state import tr  # noqa: PLC0415

    return term_lines(record, lambda key, **fmt: tr(key, lang, **fmt))


def cmd_exercise(args) -> int:
    lang = args.lang
    path, lesson = _load(args.lesson)
    ex = _pick(path, lesson, args.n)
    if args.set and ex.kind != "match":
        raise UsageError(f"{path}: exercise {ex.number} is a {ex.kind} exercise: answer it "
                         "with --answer, not --set")
    if args.answer is not None and ex.kind == "match":
        raise UsageError(f"{path}: exercise {ex.number} is a match: give the edits with --set "
                         "KEY=VALUE, not --answer")
    verdict = None
    try:
        task = task_data(ex, lang)
        if args.set:
            sets = [exm.parse_assignment(s) for s in args.set]
            scene = judge.apply_sets(ex.scene, sets, f"{path.as_posix()}: --set")
            verdict = judge.judge_match(ex, scene)
        elif args.answer is not None:
            verdict = judge.judge(ex, answer=args.answer)
        solution = judge.solution(ex, lang) if args.reveal else None
    except (exm.AnswerError, judge.JudgeError, SweepError) as e:
        raise UsageError(f"{path}: exercise {ex.number}: {e}") from None
    except LessonError:
        raise
    record = None
    if ex.kind == "predict" and (args.reveal or (verdict is not None and verdict.correct)):
        x, y = ex.pixel
        record = judge.record(ex.scene, ex.size, x, y)
    if args.json:
        out = {"lesson": path.stem, "index": ex.number, "kind": ex.kind, **task,
               "verdict": None if verdict is None else {
                   "correct": verdict.correct, "error": verdict.error,
                   "tolerance": verdict.tolerance, "feedback": verdict.lines(lang)}}
        if verdict is not None and ex.kind == "match":
            out["verdict"]["worst_pixel"] = list(verdict.worst) if verdict.worst else None
            out["verdict"]["objects"] = [[n, c] for n, c in verdict.objects]
        if verdict is not None and ex.kind == "choose":
            out["verdict"]["option"] = verdict.option
        if solution is not None:
            out["solution"] = solution
        if record is not None:
            out["computation"] = [list(r) for r in computation_rows(record, lang)]
        json.dump(out, sys.stdout, indent=1, ensure_ascii=False)
        sys.stdout.write("\n")
    else:
        print("\n".join(task_lines(path, lesson, ex, task, lang)))
        if verdict is not None:
            print()
            print("\n".join(plain(line) for line in verdict.lines(lang)))
        if solution is not None:
            print()
            told = verdict is not None and verdict.correct  # the explanation is said above
            print("\n".join(line if line.startswith("  --set") else plain(line)
                            for line in judge.solution_lines(ex, lang, not told)))
        if record is not None:
            print()
            print(WORDS[lang]["computation"])
            for name, value in computation_rows(record, lang):
                print(f"  {name:22s} {value}" if value else f"  {name}")
    if verdict is None:
        return 0
    return 0 if verdict.correct else 1


def task_lines(path, lesson, ex, task: dict, lang: str) -> list[str]:
    w = WORDS[lang]
    n = len(lesson.exercises)
    tol_text = judge.tol_text
    out = [f"{path.stem}, {w['exercise']} {ex.number} {w['of']} {n} "
           f"({w['kinds'][ex.kind]}): {plain(task['title'])}", "", plain(task["task"])]
    if ex.kind == "predict":
        out += ["", f"{w['pixel']}: {tuple(ex.pixel)}"]
        if task["given"]:
            out.append(f"{w['given']}:")
            out += [f"  {s} = {v}" for s, v in task["given"]]
        what = w["one"] if ex.quantity.shape == "scalar" else w["three"]
        out += ["", w["answer_predict"].format(what=what, tol=tol_text(ex.tolerance))]
    elif ex.kind == "choose":
        out += ["", f"{w['options']}:"]
        out += [f"  {k + 1}. {plain(o)}" for k, o in enumerate(task["options"])]
        out += ["", w["answer_choose"]]
    else:
        out += ["", w["answer_match"].format(tol=tol_text(ex.tolerance))]
    if task["hints"]:
        out += ["", f"{w['hints']}:"]
        out += [f"  {k + 1}. {plain(h)}" for k, h in enumerate(task["hints"])]
    return out


def register(sub) -> None:
    p = sub.add_parser("exercise", help="one exercise: its task, or the verdict on an answer")
    p.add_argument("lesson", help="lesson path, name or number")
    p.add_argument("n", nargs="?", metavar="N", help="the exercise's number (1 for the first, "
                   "the default)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a match's edit of the start scene (the key paths of `sweep`), e.g. "
                        "objects[0].material.shininess=40; several, applied left to right")
    p.add_argument("--answer", metavar="TEXT",
                   help="a predict's value (a number, or r,g,b) or a choose's option (its "
                        "number or label)")
    p.add_argument("--reveal", action="store_true", help="print the solution and the "
                   "explanation")
    p.add_argument("--json", action="store_true", help="the task and the verdict as JSON")
    p.add_argument("--lang", choices=("eu", "en"), default="eu", help="the language (default eu)")
    p.set_defaults(func=cmd_exercise)
