"""`argitasuna render LESSON -o out.png [--variant N | --variants]`: one picture, no window
needed; the PNG carries its scene, so `render out.png` and the viewer open it again."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from .analysis.reference import kept_renderer, reference_image
from .cli_common import (
    RENDERERS,
    UsageError,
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
from .core.scene_io import write_scene_png
from .renderers import make_renderer


def cmd_render(args) -> int:
    path = resolve_lesson(args.lesson)
    scene, lesson = load_target(path)
    if args.variant is not None and args.variants:
        raise UsageError("--variant and --variants: pick one variant or all of them")
    scene, _ = pick_variant(path, scene, lesson, args.variant)
    size = args.size or (lesson.size if lesson is not None else (512, 512))
    out = Path(args.output)
    if out.suffix.lower() != ".png":
        raise UsageError(f"{shown(out)}: the output must be a .png file")
    claim_outputs([out], args.force)  # say so before rendering, not after
    if args.variants and lesson is not None and lesson.variants:
        t0 = time.perf_counter()
        rgba8 = reference_image(lesson, args.renderer, size)
        seconds, what = time.perf_counter() - t0, f"{len(lesson.variants)} variants"
        used = _used(kept_renderer(args.renderer)) if args.verbose else None  # what drew it
    else:
        renderer = make_renderer(args.renderer)
        try:
            frame = renderer.render(scene, size)
            used = _used(renderer) if args.verbose else None
        finally:
            renderer.close()
        rgba8, seconds, what = frame.rgba8, frame.seconds, "the lesson's scene"
    if used is not None:  # which OpenGL context drew it (app/gpu/context.py, fixed/context.py)
        print(f"argitasuna: {args.renderer} renderer: {used}", file=sys.stderr)
    write_scene_png(out, rgba8, scene, {"argitasuna-renderer": args.renderer},
                    overwrite=args.force)
    w, h = size
    say(f"{shown(out)}: {what}, {w}x{h} each, {args.renderer}, {seconds * 1000:.1f} ms")
    return 0


def _used(renderer) -> str:
    return getattr(renderer, "gl_context", "no OpenGL context (numpy)")


def register(sub) -> None:
    p = sub.add_parser("render", help="render a lesson to PNG without a window")
    p.add_argument("lesson", help="lesson path, name or number, or a screenshot PNG")
    add_output_arguments(p, folder=False, required=True,
                         help="output .png (missing folders are created)")
    p.add_argument("--renderer", choices=RENDERERS, default="cpu")
    p.add_argument("--size", type=parse_size, help="WIDTHxHEIGHT (default: the lesson's)")
    p.add_argument("--variants", action="store_true",
                   help="all the lesson's variants side by side (its reference picture)")
    add_variant_argument(p)
    p.add_argument("--verbose", action="store_true",
                   help="say which OpenGL context drew it (EGL, GLX, WGL, CGL, a hidden "
                   "window), on stderr")
    p.set_defaults(func=cmd_render)
