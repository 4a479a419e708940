"""`argitasuna sweep`: a lesson value moving, as an animation or a contact sheet.

    argitasuna sweep 07 --set objects[0].material.shininess=1:128:log --frames 24 -o m.gif
    argitasuna sweep 17 --variant 1 --set fog.density=0:0.3 --frames 12 --sheet 4x3 -o f.png

Everything is checked before the first frame is rendered (the keys and every frame's value
by the lesson loader, the output's name and format), and the output is written whole or
not at all.
"""

from __future__ import annotations

import argparse
import re
import time
from pathlib import Path

from .cli_common import (
    RENDERERS,
    UsageError,
    add_output_arguments,
    add_target_arguments,
    claim_outputs,
    open_target,
    say,
    shown,
)
from .sweep import SweepError, make_sweep, parse_set
from .sweep_write import ANIMATIONS, export_sweep

_GRID = re.compile(r"(\d+)[xX](\d+)")
# All frames together: 512 MiB of RGBA8. Peaks measured at this limit (32 frames of 2048x2048,
# cpu, benchmarks/bench_sweep_memory.py): a --label sheet 856 MiB (written band by band; one
# render alone is 524 MiB), an APNG, GIF or WebP 1.2 GiB (each frame held once, plus Pillow's).
MAX_PIXELS = 1 << 27


def _source(path: Path) -> str:
    """The path as the loader's errors name it: relative to the working folder if inside."""
    try:
        return path.absolute().relative_to(Path.cwd()).as_posix()
    except ValueError:
        return path.as_posix()


def parse_fps(text: str) -> float:
    try:
        fps = float(text)
    except ValueError:
        fps = float("nan")
    if not 0.1 <= fps <= 100:  # GIF counts in 1/100 s
        raise argparse.ArgumentTypeError(f"{text!r}: frames per second must be in [0.1, 100]")
    return fps


def parse_grid(text: str) -> tuple[int, int]:
    m = _GRID.fullmatch(text.strip())
    if not m or not (1 <= int(m.group(1)) <= 64 and 1 <= int(m.group(2)) <= 64):
        raise argparse.ArgumentTypeError(f"{text!r}: expected COLSxROWS, e.g. 4x3 (1..64 each)")
    return int(m.group(1)), int(m.group(2))


def _check_output(out: Path, sheet, force: bool) -> None:
    ext = out.suffix.lower()
    if sheet is not None and ext != ".png":
        raise UsageError(f"{shown(out)}: a contact sheet (--sheet) is written as a .png file")
    if ext not in ANIMATIONS:
        raise UsageError(f"{shown(out)}: the output must end in .gif, .webp or .png (animated "
                         "PNG), or be a .png with --sheet")
    claim_outputs([out], force)  # a folder, a file kept without --force, a name too long


def cmd_sweep(args) -> int:
    target = open_target(args)  # the scene to start from, as render's
    path, base, lesson, variant, size = (target.path, target.scene, target.lesson,
                                         target.variant, target.size)
    out = Path(args.output)
    _check_output(out, args.sheet, args.force)
    try:
        sets = [parse_set(text) for text in args.set]
        frames = args.frames
        if frames is None:
            if args.sheet is None:
                raise SweepError("--frames N is needed (or --sheet COLSxROWS, which fills it)")
            frames = args.sheet[0] * args.sheet[1]
        if args.sheet is not None and frames > args.sheet[0] * args.sheet[1]:
            cols, rows = args.sheet
            raise SweepError(f"--frames {frames} do not fit --sheet {cols}x{rows} "
                             f"({cols * rows} cells)")
        cells = args.sheet[0] * args.sheet[1] if args.sheet is not None else frames
        w, h = size
        if max(frames, cells) * w * h > MAX_PIXELS:  # every frame is held until it is written
            raise SweepError(f"--frames {frames} of {w}x{h} is {frames * w * h / 1e6:.0f} "
                             f"million pixels; at most {MAX_PIXELS / 1e6:.0f} million (fewer "
                             "frames or a smaller --size)")
        source = _source(path)
        sweep = make_sweep(base, sets, frames, source)
    except SweepError as e:
        raise UsageError(str(e)) from None
    if len(set(sweep.values)) < sweep.frames:
        say(f"sweep: only {len(set(sweep.values))} different values in {sweep.frames} frames "
            "(rounded to integers); an animation merges repeated frames", err=True)

    def progress(k: int, values, seconds: float) -> None:
        moving = ", ".join(f"{s.key} = {v}" for s, v in zip(sweep.sets, values, strict=True))
        say(f"sweep: frame {k + 1}/{sweep.frames}  {moving}  {seconds * 1000:.0f} ms", err=True)

    about = {"lesson": shown(lesson.path.name if lesson is not None else path),
             "variant": variant}
    t0 = time.perf_counter()
    shape = export_sweep(sweep, out, renderer=args.renderer, size=size, label=args.label,
                         lang=args.lang, fps=args.fps, sheet=args.sheet, about=about,
                         overwrite=args.force, progress=progress)
    seconds = time.perf_counter() - t0
    w, h = size
    say(f"{shown(out)}: {sweep.frames} frames, {w}x{h} each, {shape}, {args.renderer}, "
        f"{seconds:.1f} s")
    return 0


def register(sub) -> None:
    p = sub.add_parser("sweep", help="a value moving: an animation or a contact sheet")
    # the scene to start from: a variant by index (from 0) or label
    add_target_arguments(p, size_help="WIDTHxHEIGHT of a frame (default: the lesson's)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=FROM:TO[:lin|log]",
                   help="a key path as in the lesson file, e.g. "
                        "objects[0].material.shininess=1:128:log; several move together")
    p.add_argument("--frames", type=int, help="how many frames (default: the sheet's cells)")
    add_output_arguments(p, folder=False, required=True,
                         help=".gif, .webp, .png (animated PNG), or .png with --sheet")
    p.add_argument("--renderer", choices=RENDERERS, default="cpu")
    p.add_argument("--label", action="store_true", help="write the moving value(s) on each frame")
    p.add_argument("--lang", choices=("eu", "en"), default="eu", help="the label's language")
    p.add_argument("--sheet", type=parse_grid, metavar="COLSxROWS",
                   help="one PNG contact sheet instead of an animation")
    p.add_argument("--fps", type=parse_fps, default=8.0, help="frames per second (default 8)")
    p.set_defaults(func=cmd_sweep)
