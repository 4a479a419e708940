"""The one entry point: `argitasuna` (also `python -m app`).

    argitasuna [LESSON | SHOT.png]          the viewer (first lesson by default)
    argitasuna render LESSON -o out.png     one image, no window needed
    argitasuna compare LESSON [-o DIR]      all renderers, a metrics table, difference images
    argitasuna inspect LESSON --pixel X,Y   how the cpu reference made one pixel (--json)
    argitasuna sweep LESSON --set KEY=A:B --frames N -o OUT.gif
                                            a value moving: GIF/WebP/APNG or --sheet CxR
    argitasuna report [-o DIR]              error against run time
    argitasuna stability [-o DIR]           the stiff and extreme cases
    argitasuna lessons                      the lessons, in order
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from .resources import lessons_dir

LESSONS_DIR = lessons_dir()  # the repository's lessons/, or the copy a wheel carries
RENDERERS = ("cpu", "gpu", "fixed")
FOLDER_OUTPUTS = ("compare", "report", "stability")  # -o is a folder; elsewhere a file name
COMMANDS = ("render", "compare", "report", "stability", "lessons", "view", "sweep", "inspect")


class UsageError(Exception):
    """Bad input from the command line: printed as one line, exit status 2."""


def lesson_paths() -> list[Path]:
    return sorted(LESSONS_DIR.glob("*.toml"))


def resolve_lesson(name: str) -> Path:
    """A path, a file stem ('02-itzaldura') or its number ('02', '2')."""
    p = Path(name)
    if p.suffix in (".toml", ".png") or os.sep in name:
        if not p.exists():
            raise UsageError(f"{name}: no such file")
        return p
    for path in lesson_paths():
        number = path.stem.split("-", 1)[0]
        if name in (path.stem, number) or (name.isdigit() and number.isdigit()
                                          and int(name) == int(number)):
            return path
    known = ", ".join(p.stem for p in lesson_paths())
    raise UsageError(f"{name}: no such lesson (known: {known})")


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected WIDTHxHEIGHT, e.g. 512x512") from None
    if not (1 <= w <= 8192 and 1 <= h <= 8192):
        raise argparse.ArgumentTypeError(f"{text!r}: width and height must be in 1..8192")
    return w, h


def load_target(path: Path):
    """A lesson file, or a screenshot PNG with its embedded scene: (scene, lesson or None)."""
    from .core.lesson import load_lesson  # noqa: PLC0415

    if path.suffix.lower() == ".png":
        from .core.scene_io import read_scene_png  # noqa: PLC0415

        return read_scene_png(path)[0], None
    lesson = load_lesson(path)
    return lesson.scene, lesson


def add_variant_argument(parser) -> None:
    parser.add_argument("--variant", help="one of the lesson's variants, by index (0 is the "
                        "first) or label (default: the lesson's own scene)")


def pick_variant(path: Path, scene, lesson, variant: str | None):
    """(scene, label): the lesson's scene, or the variant `variant` names by index, by
    label (Basque or English, case ignored) or by the one label it begins."""
    if variant is None:
        return scene, None
    variants = lesson.variants if lesson is not None else ()
    if not variants:
        raise UsageError(f"{path}: --variant {variant}: this file has no [[variants]]")
    known = ", ".join(f"{k} {v.label!r}" for k, v in enumerate(variants))
    if variant.strip().isdigit():
        k = int(variant)
        if k >= len(variants):
            raise UsageError(f"{path}: --variant {variant}: no such variant (0..{len(variants) - 1}"
                             f": {known})")
        return variants[k].scene, variants[k].label
    want = variant.strip().casefold()
    for v in variants:
        if want in (v.label.casefold(), v.label_en.casefold()):
            return v.scene, v.label
    starts = [v for v in variants if want and (v.label.casefold().startswith(want)
                                               or v.label_en.casefold().startswith(want))]
    if len(starts) == 1:  # "Phong" for "Phong (pixel bakoitzean)"
        return starts[0].scene, starts[0].label
    raise UsageError(f"{path}: --variant {variant!r}: no such variant (known: {known})")


def cmd_render(args) -> int:
    from .core.scene_io import write_scene_png  # noqa: PLC0415

    path = resolve_lesson(args.lesson)
    scene, lesson = load_target(path)
    if args.variant is not None and args.variants:
        raise UsageError("--variant and --variants: pick one variant or all of them")
    scene, _ = pick_variant(path, scene, lesson, args.variant)
    size = args.size or (lesson.size if lesson is not None else (512, 512))
    out = Path(args.output)
    if out.suffix.lower() != ".png":
        raise UsageError(f"{out}: the output must be a .png file")
    if out.exists() and not args.force:  # say so before rendering, not after
        raise UsageError(f"{out} exists; not overwriting it (use --force)")
    if args.variants and lesson is not None and lesson.variants:
        from .analysis.reference import _renderer, reference_image  # noqa: PLC0415

        t0 = time.perf_counter()
        rgba8 = reference_image(lesson, args.renderer, size)
        seconds, shown = time.perf_counter() - t0, f"{len(lesson.variants)} variants"
        renderer = _renderer(args.renderer)  # the one reference_image drew with
    else:
        from .renderers import make_renderer  # noqa: PLC0415

        renderer = make_renderer(args.renderer)
        frame = renderer.render(scene, size)
        rgba8, seconds, shown = frame.rgba8, frame.seconds, "the lesson's scene"
    if args.verbose:  # which OpenGL context drew it (app/gpu/context.py, app/fixed/context.py)
        used = getattr(renderer, "gl_context", "no OpenGL context (numpy)")
        print(f"argitasuna: {args.renderer} renderer: {used}", file=sys.stderr)
    write_scene_png(out, rgba8, scene, {"argitasuna-renderer": args.renderer},
                    overwrite=args.force)
    w, h = size
    print(f"{out}: {shown}, {w}x{h} each, {args.renderer}, {seconds * 1000:.1f} ms")
    return 0


def cmd_lessons(args) -> int:
    from .core.lesson import load_lesson  # noqa: PLC0415

    for path in lesson_paths():
        lesson = load_lesson(path)
        print(f"{path.stem:28s} {lesson.title}")
    return 0


def cmd_view(args) -> int:
    from .ui.app import run_viewer  # noqa: PLC0415

    target = None
    if args.target:
        target = str(resolve_lesson(args.target))
    return run_viewer(target, presentation=args.presentation, lang=args.lang)


def _version() -> str:
    from importlib import metadata  # noqa: PLC0415

    try:
        return metadata.version("argitasuna")
    except metadata.PackageNotFoundError:  # run from a checkout that was never installed
        return "(not installed)"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="argitasuna", description="Argitasuna: OpenGL-ren "
                                     "argiztatze klasikoa ikasteko / learning classic lighting")
    parser.add_argument("--version", action="version", version=f"argitasuna {_version()}")
    sub = parser.add_subparsers(dest="command")

    view = sub.add_parser("view", help="the viewer (the default command)")
    view.add_argument("target", nargs="?", help="lesson (path, name or number) or SHOT.png")
    view.add_argument("--presentation", action="store_true", help="large fonts for a projector")
    view.add_argument("--lang", choices=("eu", "en"),
                      help="the viewer's language (default: the last one used, else eu)")
    view.set_defaults(func=cmd_view)

    render = sub.add_parser("render", help="render a lesson to PNG without a window")
    render.add_argument("lesson", help="lesson path, name or number, or a screenshot PNG")
    render.add_argument("-o", "--output", required=True,
                        help="output .png (missing folders are created)")
    render.add_argument("--renderer", choices=RENDERERS, default="cpu")
    render.add_argument("--size", type=parse_size, help="WIDTHxHEIGHT (default: the lesson's)")
    render.add_argument("--force", action="store_true", help="overwrite an existing file")
    render.add_argument("--variants", action="store_true",
                        help="all the lesson's variants side by side (its reference picture)")
    add_variant_argument(render)
    render.add_argument("--verbose", action="store_true",
                        help="say which OpenGL context drew it (EGL, GLX, WGL, CGL, a hidden "
                        "window), on stderr")
    render.set_defaults(func=cmd_render)

    lessons = sub.add_parser("lessons", help="list the lessons")
    lessons.set_defaults(func=cmd_lessons)
    _add_optional_commands(sub)
    from .sweep_cmd import register as register_sweep  # noqa: PLC0415

    register_sweep(sub)
    from .inspect_cmd import register as register_inspect  # noqa: PLC0415

    register_inspect(sub)
    return parser


def _add_optional_commands(sub) -> None:
    """compare / report / stability live in app.analysis; each registers its own arguments."""
    for name in ("compare", "report", "stability"):
        try:
            module = __import__(f"app.analysis.{name}_cmd", fromlist=["register"])
        except ImportError:
            continue
        module.register(sub)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or (argv[0] not in COMMANDS and argv[0] not in ("-h", "--help", "--version")):
        argv = ["view", *argv]
    parser = build_parser()
    args = parser.parse_args(argv)
    from .contexts import NoContextError  # noqa: PLC0415
    from .core.lesson import LessonError  # noqa: PLC0415
    from .core.mesh import MeshError  # noqa: PLC0415
    from .core.output import OutputError, check_output  # noqa: PLC0415

    try:
        if getattr(args, "output", None):  # every command's -o, before any work
            folder = args.command in FOLDER_OUTPUTS or not Path(args.output).suffix
            check_output(args.output, folder=folder)
        return int(args.func(args) or 0)
    except (UsageError, LessonError, MeshError, FileExistsError, OutputError,
            NoContextError) as e:  # NoContextError: no OpenGL context for gpu / fixed here
        print(f"argitasuna: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader went away (`argitasuna lessons | head`): end quietly, as Unix tools do.
        # Point stdout at /dev/null so the interpreter's last flush finds no pipe either.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141  # 128 + SIGPIPE, what a shell reports for a tool killed by the signal
    except OSError as e:
        print(f"argitasuna: {e.filename or ''}: {e.strerror or e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    # `python -m app.cli`: run app.cli's main, not __main__'s copy, whose UsageError is another
    # class than the app.cli.UsageError the commands raise (a traceback instead of one line)
    from app.cli import main as _main

    raise SystemExit(_main())
