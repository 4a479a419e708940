"""The one entry point: `argitasuna` (also `python -m app`).

    argitasuna [LESSON | SHOT.png]          the viewer (first lesson by default)
    argitasuna render LESSON -o out.png     one image, no window needed
    argitasuna compare LESSON [-o DIR]      all renderers, a metrics table, difference images
    argitasuna inspect LESSON --pixel X,Y   how the cpu reference made one pixel (--json)
    argitasuna sweep LESSON --set KEY=A:B --frames N -o OUT.gif
                                            a value moving: GIF/WebP/APNG or --sheet CxR
    argitasuna report [-o DIR]              error against run time
    argitasuna accuracy LESSON [-o DIR]     the same for one lesson's scene (--json)
    argitasuna stability [-o DIR]           the stiff and extreme cases
    argitasuna lessons                      the lessons, in order
    argitasuna exercises / exercise LESSON [N] [--set K=V | --answer A] [--reveal]
                                            the exercises: the task, the verdict (exit 0/1)

A thin shell: the parser is the commands' own (each module in COMMANDS registers its
subcommand, app/cli_common.py says how a command is written), and `main` turns what a
command raises into one line and an exit status. -o is checked here, before any command
runs; a command claims the files it will write before its work.
"""

from __future__ import annotations

import argparse
import os
import sys
from importlib import metadata

from . import (
    exercise_cmd,
    exercises_cmd,
    inspect_cmd,
    lessons_cmd,
    render_cmd,
    sweep_cmd,
    view_cmd,
)
from .analysis import accuracy_cmd, compare_cmd, report_cmd, stability_cmd
from .cli_common import (  # noqa: F401  (app.cli's names, which tests and scripts use)
    LESSONS_DIR,
    RENDERERS,
    UsageError,
    check_output_argument,
    lesson_paths,
    resolve_lesson,
)
from .contexts import NoContextError
from .core.lesson import LessonError
from .core.mesh import MeshError
from .core.output import OutputError, readable

# In the order `argitasuna --help` lists them; "view" runs when the first word is no command.
COMMANDS = {"view": view_cmd, "render": render_cmd, "compare": compare_cmd,
            "report": report_cmd, "accuracy": accuracy_cmd, "stability": stability_cmd,
            "lessons": lessons_cmd, "sweep": sweep_cmd, "inspect": inspect_cmd,
            "exercises": exercises_cmd, "exercise": exercise_cmd}


def _version() -> str:
    try:
        return metadata.version("argitasuna")
    except metadata.PackageNotFoundError:  # run from a checkout that was never installed
        return "(not installed)"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="argitasuna", description="Argitasuna: OpenGL-ren "
                                     "argiztatze klasikoa ikasteko / learning classic lighting")
    parser.add_argument("--version", action="version", version=f"argitasuna {_version()}")
    sub = parser.add_subparsers(dest="command")
    for module in COMMANDS.values():
        module.register(sub)
    return parser


def _fail(message: str) -> int:
    print(f"argitasuna: {readable(message)}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or (argv[0] not in COMMANDS and argv[0] not in ("-h", "--help", "--version")):
        argv = ["view", *argv]
    args = build_parser().parse_args(argv)
    try:
        check_output_argument(args)  # every command's -o, before any work
        return int(args.func(args) or 0)
    except (UsageError, LessonError, MeshError, FileExistsError, OutputError,
            NoContextError) as e:  # NoContextError: no OpenGL context for gpu / fixed here
        return _fail(str(e))
    except BrokenPipeError:
        # The reader went away (`argitasuna lessons | head`): end quietly, as Unix tools do.
        # Point stdout at /dev/null so the interpreter's last flush finds no pipe either.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141  # 128 + SIGPIPE, what a shell reports for a tool killed by the signal
    except OSError as e:
        return _fail(f"{e.filename or ''}: {e.strerror or e}")
    except MemoryError:
        return _fail(f"{args.command}: out of memory (a smaller --size or fewer frames)")
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":  # `python -m app.cli`; the commands' UsageError is cli_common's
    raise SystemExit(main())
