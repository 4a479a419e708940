"""The command line as a user meets it: a subprocess, its exit status, what it prints and
the files it leaves."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from app.core.frame import read_png
from app.core.lesson import load_lesson
from app.core.scene_io import scene_from_toml

ROOT = Path(__file__).resolve().parent.parent
BAD = ROOT / "tests" / "core" / "data" / "lessons"


def run(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    return subprocess.run([sys.executable, "-m", "app", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


def test_lessons_lists_every_lesson_with_its_title():
    r = run("lessons")
    assert r.returncode == 0, r.stderr
    for path in sorted((ROOT / "lessons").glob("*.toml")):
        assert path.stem in r.stdout
        assert load_lesson(path).title in r.stdout


def test_render_writes_a_png_with_the_scene_embedded_and_it_reloads(tmp_path):
    out = tmp_path / "sphere.png"
    r = run("render", "02", "-o", str(out), "--size", "64x48")
    assert r.returncode == 0, r.stderr
    rgba, text = read_png(out)
    assert rgba.shape == (48, 64, 4)
    lesson = load_lesson(ROOT / "lessons" / "02-itzaldura-ereduak.toml")
    assert scene_from_toml(text["argitasuna-scene"]) == lesson.scene
    # the screenshot is itself a valid input, and renders the same picture
    again = tmp_path / "again.png"
    r = run("render", str(out), "-o", str(again), "--size", "64x48")
    assert r.returncode == 0, r.stderr
    assert np.array_equal(read_png(again)[0], rgba)


def test_render_never_overwrites_silently(tmp_path):
    out = tmp_path / "keep.png"
    out.write_bytes(b"precious")
    r = run("render", "02", "-o", str(out), "--size", "16x16")
    assert r.returncode == 2
    assert "exists" in r.stderr and "Traceback" not in r.stderr
    assert out.read_bytes() == b"precious"
    assert run("render", "02", "-o", str(out), "--size", "16x16", "--force").returncode == 0
    assert out.read_bytes() != b"precious"


@pytest.mark.parametrize("name", ["bad-nan.toml", "bad-mesh.toml", "bad-factor.toml"])
def test_a_bad_lesson_is_one_line_naming_the_file_and_no_traceback(tmp_path, name):
    out = tmp_path / "x.png"
    r = run("render", str(BAD / name), "-o", str(out))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], r.stderr
    assert "Traceback" not in r.stderr
    assert not out.exists()  # nothing half-drawn is written


def test_unknown_lesson_and_bad_size_are_clear_errors(tmp_path):
    r = run("render", "99", "-o", str(tmp_path / "x.png"))
    assert r.returncode == 2 and "no such lesson" in r.stderr and "Traceback" not in r.stderr
    r = run("render", "02", "-o", str(tmp_path / "x.png"), "--size", "big")
    assert r.returncode == 2 and "WIDTHxHEIGHT" in r.stderr


def test_a_png_without_a_scene_is_refused(tmp_path):
    from app.core.frame import write_png_atomic  # noqa: PLC0415

    plain = write_png_atomic(tmp_path / "plain.png", np.zeros((4, 4, 4), np.uint8))
    r = run("render", str(plain), "-o", str(tmp_path / "x.png"))
    assert r.returncode == 2 and "no Argitasuna scene" in r.stderr


def test_the_viewer_without_a_display_says_so_and_points_to_render():
    r = run()
    assert r.returncode != 0
    assert "argitasuna render" in (r.stdout + r.stderr)
    assert "Traceback" not in r.stderr


def test_render_variants_puts_them_side_by_side(tmp_path):
    out = tmp_path / "v.png"
    r = run("render", "02", "-o", str(out), "--size", "40x40", "--variants")
    assert r.returncode == 0, r.stderr
    rgba, _ = read_png(out)
    count = len(load_lesson(ROOT / "lessons" / "02-itzaldura-ereduak.toml").variants)
    assert count >= 2 and rgba.shape[:2] == (40, 40 * count + 4 * (count - 1))


def test_render_creates_missing_folders_and_the_file_takes_the_umask(tmp_path):
    out = tmp_path / "new" / "deeper" / "x.png"
    r = run("render", "02", "-o", str(out), "--size", "16x16")
    assert r.returncode == 0, r.stderr
    assert out.is_file() and out.stat().st_mode & 0o777 == 0o666 & ~current_umask()
    assert sorted(p.name for p in out.parent.iterdir()) == ["x.png"]  # no temporary file


def current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# --- the shell's layering (issue 23, item 4) ---------------------------------------------------


def _imports(path: Path) -> set[str]:
    """The app modules `path` imports, anywhere in it (module level or in a function)."""
    import ast  # noqa: PLC0415  (only this test parses source)

    module = ".".join(path.relative_to(ROOT).with_suffix("").parts)
    package = module.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")[: len(package.split(".")) - node.level + 1]
            name = ".".join(base + [node.module] if node.module else base) if node.level \
                else node.module
            out.add(name)
            out |= {f"{name}.{a.name}" for a in node.names}
    return {m for m in out if m.startswith("app")}


def command_modules() -> list[Path]:
    return sorted([*(ROOT / "app").glob("*_cmd.py"), *(ROOT / "app" / "analysis").glob("*_cmd.py")])


def test_every_command_module_is_in_the_shell_and_imports_neither_it_nor_another_command():
    from app.cli import COMMANDS  # noqa: PLC0415

    commands = command_modules()
    assert len(commands) >= 8
    registered = {m.__file__ for m in COMMANDS.values()}
    names = {".".join(p.relative_to(ROOT).with_suffix("").parts) for p in commands}
    for path in commands:
        assert str(path) in registered, f"{path.name} is not in app.cli.COMMANDS"
        wrong = {m for m in _imports(path) if m == "app.cli" or m in names}
        assert not wrong, f"{path.name} imports {sorted(wrong)}"
    assert not _imports(ROOT / "app" / "cli_common.py") & (names | {"app.cli"})


def test_the_viewer_imports_no_command_module():
    names = {".".join(p.relative_to(ROOT).with_suffix("").parts) for p in command_modules()}
    for path in (ROOT / "app" / "ui").rglob("*.py"):
        wrong = _imports(path) & (names | {"app.cli"})
        assert not wrong, f"{path.relative_to(ROOT)} imports {sorted(wrong)}"
