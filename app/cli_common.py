"""What the commands share: naming a lesson, loading it, picking a variant, the argument
types, and the files a command will write, claimed before any work.

A command is one module (`app/<name>_cmd.py`, or `app/analysis/<name>_cmd.py`) with

    register(sub)    its subparser: arguments, help, set_defaults(func=cmd_<name>)
    cmd_<name>(args) the work; bad input is a UsageError (one line, exit status 2)

It imports from here and from below (app.core, app.renderers, app.analysis, app.sweep*),
never app.cli and never another command; app/cli.py lists the modules in COMMANDS, and
tests/test_cli.py checks both rules. A command that writes files takes
`add_output_arguments` (-o and --force) and calls `claim_outputs` with every file it will
write once it knows their names (after reading the lesson, before rendering). A command
that draws a lesson's scene takes LESSON, --variant and --size (`add_target_arguments`)
and reads them with `open_target`.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from .core.lesson import DEFAULT_SIZE, Lesson, load_lesson
from .core.model import Scene
from .core.output import OutputError, check_output, readable, shown
from .core.scene_io import read_scene_png
from .renderers import RENDERERS
from .resources import lessons_dir
from .sweep_write import SWEEP_FORMATS, sweep_text

LESSONS_DIR = lessons_dir()  # the repository's lessons/, or the copy a wheel carries
INPUT_SUFFIXES = (".toml", ".png", *SWEEP_FORMATS)  # a name with one of these is a file

__all__ = [
    "LESSONS_DIR",
    "RENDERERS",
    "OutputError",
    "Target",
    "UsageError",
    "add_output_arguments",
    "add_target_arguments",
    "check_output_argument",
    "claim_outputs",
    "lesson_paths",
    "load_target",
    "open_target",
    "parse_size",
    "pick_variant",
    "resolve_lesson",
    "say",
    "shown",
]


class UsageError(Exception):
    """Bad input from the command line: printed as one line, exit status 2."""


def say(line: str = "", err: bool = False) -> None:
    """Print one line of a command's report; a file name that is not UTF-8 is shown with
    U+FFFD (a terminal whose encoding is strict would raise UnicodeEncodeError)."""
    print(readable(line), file=sys.stderr if err else sys.stdout, flush=err)


def lesson_paths() -> list[Path]:
    return sorted(LESSONS_DIR.glob("*.toml"))


def resolve_lesson(name: str) -> Path:
    """A path, a file stem ('02-itzaldura') or its number ('02', '2'). A name ending in
    .toml, .png, .gif or .webp (any case) or holding a folder is a file."""
    p = Path(name)
    folder = any(sep in name for sep in (os.sep, os.altsep) if sep)
    if p.suffix.lower() in INPUT_SUFFIXES or folder:
        if not os.path.lexists(p):
            raise UsageError(f"{shown(name)}: no such file")
        return p
    for path in lesson_paths():
        number = path.stem.split("-", 1)[0]
        if name in (path.stem, number) or (name.isdigit() and number.isdigit()
                                          and int(name) == int(number)):
            return path
    if p.is_file():
        raise UsageError(f"{shown(name)}: not a lesson (.toml) or a screenshot (.png)")
    known = ", ".join(p.stem for p in lesson_paths())
    raise UsageError(f"{shown(name)}: no such lesson (known: {known})")


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected WIDTHxHEIGHT, e.g. 512x512") from None
    if not (1 <= w <= 8192 and 1 <= h <= 8192):
        raise argparse.ArgumentTypeError(f"{text!r}: width and height must be in 1..8192")
    return w, h


def load_target(path: Path):
    """A lesson file, or a screenshot PNG with its embedded scene: (scene, lesson or None).
    A sweep's GIF or WebP is refused with what to open instead (they carry no scene)."""
    ext = path.suffix.lower()
    if ext == ".png":
        return read_scene_png(path)[0], None
    if ext in SWEEP_FORMATS:
        kind = ext[1:].upper()
        if sweep_text(path) is not None:
            raise UsageError(f"{shown(path)}: a {kind} has no scene (only the sweep's "
                             "values): use the sweep's animated PNG (-o NAME.png) or its "
                             "sheet (--sheet), which carry it")
        raise UsageError(f"{shown(path)}: a {kind} is not a lesson (.toml) or a screenshot "
                         "(.png)")
    lesson = load_lesson(path)
    return lesson.scene, lesson


def add_target_arguments(parser, size_help: str = "WIDTHxHEIGHT (default: the lesson's)"
                         ) -> None:
    """LESSON, --size and --variant: what `open_target` reads."""
    parser.add_argument("lesson", help="lesson path, name or number, or a screenshot PNG")
    parser.add_argument("--size", type=parse_size, help=size_help)
    parser.add_argument("--variant", help="one of the lesson's variants, by index (0 is the "
                        "first) or label (default: the lesson's own scene)")


def pick_variant(path: Path, scene, lesson, variant: str | None):
    """(scene, label): the lesson's scene, or the variant `variant` names by index, by
    label (Basque or English, case ignored) or by the one label it begins."""
    if variant is None:
        return scene, None
    variants = lesson.variants if lesson is not None else ()
    where = shown(path)
    if not variants:
        raise UsageError(f"{where}: --variant {variant}: this file has no [[variants]]")
    known = ", ".join(f"{k} {v.label!r}" for k, v in enumerate(variants))
    if variant.strip().isdigit():
        k = int(variant)
        if k >= len(variants):
            raise UsageError(f"{where}: --variant {variant}: no such variant "
                             f"(0..{len(variants) - 1}: {known})")
        return variants[k].scene, variants[k].label
    want = variant.strip().casefold()
    for v in variants:
        if want in (v.label.casefold(), v.label_en.casefold()):
            return v.scene, v.label
    starts = [v for v in variants if want and (v.label.casefold().startswith(want)
                                               or v.label_en.casefold().startswith(want))]
    if len(starts) == 1:  # "Phong" for "Phong (pixel bakoitzean)"
        return starts[0].scene, starts[0].label
    raise UsageError(f"{where}: --variant {variant!r}: no such variant (known: {known})")


@dataclass(frozen=True)
class Target:
    """What a command's LESSON, --variant and --size name: the file, the scene to draw (the
    lesson's own or the variant's), the lesson (None for a screenshot), the variant's label
    (None for the lesson's own scene) and the size to draw at."""

    path: Path
    scene: Scene
    lesson: Lesson | None
    variant: str | None
    size: tuple[int, int]


def open_target(args, default_size: tuple[int, int] = DEFAULT_SIZE) -> Target:
    """`args.lesson` resolved and loaded, `args.variant` picked, and the size: `args.size`,
    else the lesson's, else `default_size` (a screenshot's scene has no lesson size)."""
    path = resolve_lesson(args.lesson)
    scene, lesson = load_target(path)
    scene, variant = pick_variant(path, scene, lesson, args.variant)
    size = args.size or (lesson.size if lesson is not None else default_size)
    return Target(path, scene, lesson, variant, tuple(size))


# --- the files a command writes ----------------------------------------------------------------


def add_output_arguments(parser, *, folder: bool, help: str, default: str | None = None,
                         required: bool = False) -> None:
    """-o (a file, or with folder=True a folder of files) and --force. The shell checks -o
    before the command runs (`check_output`: writable, names not too long, a file kept
    without --force)."""
    parser.add_argument("-o", "--output", default=default, required=required, help=help)
    parser.add_argument("--force", action="store_true",
                        help="replace files that exist (without it nothing is overwritten)")
    parser.set_defaults(output_is_folder=folder)


def check_output_argument(args) -> None:
    """The shell's check of -o, before the command's own work."""
    output = getattr(args, "output", None)
    if output:
        check_output(output, folder=getattr(args, "output_is_folder", False),
                     overwrite=getattr(args, "force", False))


def claim_outputs(paths: Iterable[Path], force: bool) -> list[Path]:
    """Every file a command will write, checked before its work: an OutputError naming the
    first that exists (without --force), is a folder, or has a name the file system
    refuses."""
    paths = list(paths)
    for p in paths:
        check_output(p, overwrite=force)
    return paths
