"""`argitasuna accuracy LESSON [--variant N] [-o DIR] [--json]`: error against run time for
one lesson's scene, as the viewer's accuracy panel measures it (app/analysis/accuracy.py):
flat, Gouraud and Phong at the ladder's tessellations against the exact reference. Writes
DIR/accuracy.csv (every point, gpu and cpu) and DIR/accuracy.png (the plot with the Pareto
fronts) and prints the scene's own point and the fronts; --json prints every point as JSON
instead."""

from __future__ import annotations

from pathlib import Path

from ..cli_common import (
    add_output_arguments,
    add_variant_argument,
    claim_outputs,
    load_target,
    parse_size,
    pick_variant,
    resolve_lesson,
    say,
    shown,
)
from . import accuracy

DEFAULT_SIZE = (320, 320)  # a screenshot's scene has no lesson size


def accuracy_files(out_dir: str | Path) -> list[Path]:
    out = Path(out_dir)
    return [out / "accuracy.csv", out / "accuracy.png"]


def cmd_accuracy(args) -> int:
    path = resolve_lesson(args.lesson)
    scene, lesson = load_target(path)
    scene, variant = pick_variant(path, scene, lesson, args.variant)
    size = args.size or (tuple(lesson.size) if lesson is not None else DEFAULT_SIZE)
    paths = claim_outputs(accuracy_files(args.output), args.force)  # before the work
    title = (lesson.slug if lesson is not None else path.name) + (
        f" [{variant}]" if variant else "")
    keys = accuracy.plan(scene)

    def progress(k: int, n: int, point: accuracy.Point) -> None:
        if not args.quiet:
            say(f"[{k:2d}/{n}] {point.shading} {point.label}", err=True)

    if not args.quiet:
        say(f"{title}: {len(keys)} points at {size[0]}x{size[1]}", err=True)
    result = accuracy.run(scene, size, progress=progress)
    Path(args.output).mkdir(parents=True, exist_ok=True)
    accuracy.write_csv(result, paths[0])
    accuracy.plot(result, paths[1], title)
    for note in result.notes:
        say(f"note: {note}", err=True)
    if args.json:
        say(accuracy.as_json(result, title))
    else:
        for line in accuracy.front_lines(result):
            say(line)
        say(f"{len(result.points)} points in {result.seconds:.0f} s: "
            + ", ".join(shown(p) for p in paths))
    return 0


def register(sub) -> None:
    p = sub.add_parser("accuracy", help="error against run time of flat, Gouraud and Phong at "
                       "several tessellations, for one lesson's scene")
    p.add_argument("lesson", help="a lesson (number, name or file) or a screenshot PNG")
    add_variant_argument(p)
    add_output_arguments(p, folder=True, default="accuracy", help="folder for accuracy.csv and "
                         "accuracy.png (default: ./accuracy; missing folders are created)")
    p.add_argument("--size", type=parse_size, help="WIDTHxHEIGHT (default: the lesson's)")
    p.add_argument("--json", action="store_true", help="every point as JSON on stdout")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=cmd_accuracy)
