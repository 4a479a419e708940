"""Whatever a user hands the command line: one row per kind of bad input (issue 12), each
run as a subprocess of `argitasuna`. A refused input exits 2 with one line on stderr that
names the file and the key or limit, no traceback, nothing written (no output, no hidden
temporary file) and within a time bound: a FIFO must not hang, /dev/zero must not fill
memory, an unwritable -o is refused before the work. A few rows are inputs that must work
(a symlinked OBJ, a screenshot cut short after its scene)."""

from __future__ import annotations

import os
import signal
import struct
import subprocess
import sys
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from app.core.lesson import load_lesson
from app.core.scene_io import SCENE_KEY, png_text, write_scene_png

ROOT = Path(__file__).resolve().parent.parent
PYRAMID = ROOT / "tests" / "core" / "data" / "pyramid.obj"
SECONDS = 30  # each row: startup (~2 s on a busy machine) plus a refusal, never the work
SPHERE = '[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "sphere"\n'


def lesson(tmp: Path, body: str, name: str = "l.toml") -> Path:
    p = tmp / name
    p.write_text(body, encoding="utf-8")
    return p


def chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def ihdr(w: int, h: int) -> bytes:
    return chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))


PNG = b"\x89PNG\r\n\x1a\n"
IEND = chunk(b"IEND", b"")


def screenshot(tmp: Path, body: str = SPHERE, name: str = "shot.png", size=(8, 8)) -> Path:
    """A real screenshot, written by the one writer, of the lesson `body`."""
    scene = load_lesson(lesson(tmp, body, "shot-source.toml")).scene
    return write_scene_png(tmp / name, np.full((size[1], size[0], 4), 200, np.uint8), scene)


def scene_chunk(tmp: Path) -> bytes:
    text, _ = png_text(screenshot(tmp, name="for-chunk.png"))
    return chunk(b"iTXt", SCENE_KEY.encode() + b"\0\0\0\0\0" + text[SCENE_KEY].encode())


# --- the cases: each makes its input in tmp and returns the command line ------------------


def deep_inline_tables(tmp):
    return ["render", str(lesson(tmp, SPHERE + "color = " + "{a=" * 400 + "1" + "}" * 400
                                 + "\n")), "-o", str(tmp / "out.png")]


def deep_arrays(tmp):  # parses (tomllib is fine at 40), refused by depth with its key path
    return ["render", str(lesson(tmp, "background = " + "[" * 40 + "]" * 40 + "\n" + SPHERE)),
            "-o", str(tmp / "out.png")]


def long_integer(tmp):
    body = SPHERE + "\n[camera]\nfov_y = " + "9" * 5000 + "\n"
    return ["render", str(lesson(tmp, body)), "-o", str(tmp / "out.png")]


def bom(tmp):
    p = tmp / "bom.toml"
    p.write_bytes(b"\xef\xbb\xbf" + SPHERE.encode())
    return ["render", str(p), "-o", str(tmp / "out.png")]


def beyond_float32(tmp):
    body = SPHERE + "\n[[lights]]\ndiffuse = [1e300, 1, 1]\n"
    return ["render", str(lesson(tmp, body)), "-o", str(tmp / "out.png")]


def dev_zero(tmp):
    return ["render", "/dev/zero", "-o", str(tmp / "out.png")]


def fifo(tmp):
    p = tmp / "pipe.toml"
    os.mkfifo(p)
    return ["render", str(p), "-o", str(tmp / "out.png")]


def folder_as_lesson(tmp):
    (tmp / "dir.toml").mkdir()
    return ["render", str(tmp / "dir.toml"), "-o", str(tmp / "out.png")]


def huge_lesson(tmp):
    body = SPHERE + "# " + "x" * (2 << 20) + "\n"
    return ["render", str(lesson(tmp, body)), "-o", str(tmp / "out.png")]


def symlinked_obj(tmp):
    (tmp / "suzanne.data").write_bytes(PYRAMID.read_bytes())
    (tmp / "good-link.obj").symlink_to("suzanne.data")
    body = '[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "good-link.obj"\n'
    return ["render", str(lesson(tmp, body)), "-o", str(tmp / "out.png"), "--size", "16x16"]


def obj_is_a_folder(tmp):
    (tmp / "m.obj").mkdir()
    body = '[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "m.obj"\n'
    return ["render", str(lesson(tmp, body)), "-o", str(tmp / "out.png")]


def obj_missing(tmp):
    body = '[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "gone.obj"\n'
    return ["render", str(lesson(tmp, body)), "-o", str(tmp / "out.png")]


def bomb_header_no_scene(tmp):
    p = tmp / "bomb.png"
    p.write_bytes(PNG + ihdr(60000, 60000) + chunk(b"IDAT", zlib.compress(b"\0" * 64)) + IEND)
    return ["render", str(p), "-o", str(tmp / "out.png")]


def bomb_header_with_scene(tmp):
    p = tmp / "bomb.png"
    p.write_bytes(PNG + ihdr(60000, 60000) + scene_chunk(tmp)
                  + chunk(b"IDAT", zlib.compress(b"\0" * 64)) + IEND)
    return ["render", str(p), "-o", str(tmp / "out.png"), "--size", "16x16"]


def text_bomb(tmp):
    p = tmp / "text.png"
    z = chunk(b"zTXt", b"Comment\0\0" + zlib.compress(b"a" * (100 << 20), 9))
    p.write_bytes(PNG + ihdr(4, 4) + z + scene_chunk(tmp) + IEND)
    return ["render", str(p), "-o", str(tmp / "out.png")]


def truncated_before_scene(tmp):
    data = screenshot(tmp).read_bytes()
    p = tmp / "cut.png"
    p.write_bytes(data[:60])  # inside the scene chunk
    return ["render", str(p), "-o", str(tmp / "out.png")]


def truncated_after_scene(tmp):
    data = screenshot(tmp, size=(64, 64)).read_bytes()
    p = tmp / "cut.png"
    p.write_bytes(data[: len(data) - 40])  # the pixels and IEND cut, the scene intact
    return ["render", str(p), "-o", str(tmp / "out.png"), "--size", "16x16"]


def not_a_png(tmp):
    p = tmp / "text.png"
    p.write_text("hello\n")
    return ["render", str(p), "-o", str(tmp / "out.png")]


def moved_without_its_mesh(tmp):
    (tmp / "m").mkdir()
    (tmp / "m" / "pyramid.obj").write_bytes(PYRAMID.read_bytes())
    body = '[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "m/pyramid.obj"\n'
    shot = screenshot(tmp, body)
    (tmp / "m" / "pyramid.obj").unlink()
    return ["render", str(shot), "-o", str(tmp / "out.png")]


def moved_with_its_mesh(tmp):  # the folder moves as a whole: the relative path still holds
    (tmp / "a" / "m").mkdir(parents=True)
    (tmp / "a" / "m" / "pyramid.obj").write_bytes(PYRAMID.read_bytes())
    body = '[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "m/pyramid.obj"\n'
    screenshot(tmp / "a", body)
    (tmp / "a").rename(tmp / "b")
    return ["render", str(tmp / "b" / "shot.png"), "-o", str(tmp / "out.png"), "--size", "16x16"]


def unwritable(command):
    def make(tmp):
        args = {"render": ["render", "02", "-o", "/sys/argitasuna-x.png"],
                "compare": ["compare", "02", "-o", "/sys/argitasuna-x"],
                "report": ["report", "-o", "/sys/argitasuna-x"],
                "stability": ["stability", "-o", "/sys/argitasuna-x"],
                "sweep": ["sweep", "17", "--set", "fog.density=0.02:0.2", "--frames", "2",
                          "-o", "/sys/argitasuna-x.gif"]}
        return args[command]
    return make


def output_under_a_file(tmp):
    (tmp / "file").write_text("x")
    return ["render", "02", "-o", str(tmp / "file" / "out.png")]


def output_is_a_folder(tmp):
    (tmp / "out.png").mkdir()
    return ["render", "02", "-o", str(tmp / "out.png")]


def absolute_from_root(tmp):
    return ["render", str(lesson(tmp, "[lesson]\n")), "-o", str(tmp / "out.png")]


@dataclass(frozen=True)
class Case:
    make: object  # tmp_path -> argv
    words: tuple[str, ...] = ()  # all in the one stderr line ("{tmp}" is the case's folder)
    code: int = 2
    cwd: str | None = None
    output: str = "out.png"  # must not exist after a refusal; must exist after success
    extra: dict = field(default_factory=dict)


CASES = {
    "nested-400-inline-tables": Case(deep_inline_tables, ("{tmp}/l.toml", "nested", "32")),
    "nested-40-arrays": Case(deep_arrays, ("{tmp}/l.toml", "background[0]", "32 levels")),
    "5000-digit-integer": Case(long_integer, ("{tmp}/l.toml", "line 8", "5000 digits",
                                              "4300")),
    "utf8-bom": Case(bom, ("{tmp}/bom.toml", "byte-order mark")),
    "beyond-float32": Case(beyond_float32, ("{tmp}/l.toml", "lights[0].diffuse[0]", "1e+300",
                                            "32-bit")),
    "dev-zero": Case(dev_zero, ("/dev/zero", "not a regular file", "character device")),
    "fifo": Case(fifo, ("{tmp}/pipe.toml", "not a regular file", "FIFO")),
    "folder-as-lesson": Case(folder_as_lesson, ("{tmp}/dir.toml", "not a regular file",
                                                "folder")),
    "lesson-over-1-MiB": Case(huge_lesson, ("{tmp}/l.toml", "at most 1048576 bytes")),
    "symlinked-obj-loads": Case(symlinked_obj, code=0),
    "obj-is-a-folder": Case(obj_is_a_folder, ("{tmp}/l.toml", "objects[0].mesh",
                                              "not a regular file", "{tmp}/m.obj")),
    "obj-missing": Case(obj_missing, ("{tmp}/l.toml", "objects[0].mesh", "no such OBJ file",
                                      "{tmp}/gone.obj")),
    "png-60000x60000-no-scene": Case(bomb_header_no_scene, ("{tmp}/bomb.png",
                                                            "no Argitasuna scene")),
    "png-60000x60000-scene-opens": Case(bomb_header_with_scene, code=0),
    "png-text-chunk-100MB": Case(text_bomb, ("{tmp}/text.png", "zTXt", "Comment",
                                             "inflates to more than 4194304 bytes")),
    "png-truncated-in-scene": Case(truncated_before_scene, ("{tmp}/cut.png", "truncated")),
    "png-truncated-after-scene-opens": Case(truncated_after_scene, code=0),
    "not-a-png": Case(not_a_png, ("{tmp}/text.png", "not a PNG file")),
    "screenshot-moved-without-mesh": Case(moved_without_its_mesh, (
        "{tmp}/shot.png", "objects[0].mesh", "no such OBJ file", "{tmp}/m/pyramid.obj")),
    "screenshot-moved-with-mesh-opens": Case(moved_with_its_mesh, code=0),
    "render-o-unwritable": Case(unwritable("render"), ("/sys/argitasuna-x.png",
                                                       "cannot be written", "/sys")),
    "compare-o-unwritable": Case(unwritable("compare"), ("/sys/argitasuna-x",
                                                         "cannot be written")),
    "report-o-unwritable": Case(unwritable("report"), ("/sys/argitasuna-x", "cannot be written")),
    "stability-o-unwritable": Case(unwritable("stability"), ("/sys/argitasuna-x",
                                                             "cannot be written")),
    "sweep-o-unwritable": Case(unwritable("sweep"), ("/sys/argitasuna-x.gif",
                                                     "cannot be written")),
    "o-under-a-file": Case(output_under_a_file, ("{tmp}/file/out.png", "{tmp}/file is a file")),
    "o-is-a-folder": Case(output_is_a_folder, ("{tmp}/out.png", "is a folder"), output=""),
    "absolute-path-from-root": Case(absolute_from_root, (": {tmp}/l.toml: lesson.title",),
                                    cwd="/"),
}


def run(argv: list[str], cwd: str | Path) -> tuple[subprocess.CompletedProcess, float]:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env["PYTHONPATH"] = str(ROOT)  # run from "/" too
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "app", *argv], cwd=cwd, env=env,
                       capture_output=True, text=True, timeout=SECONDS + 30)
    return r, time.monotonic() - t0


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input(name, tmp_path):
    case = CASES[name]
    if name == "sweep-o-unwritable" and not (ROOT / "app" / "sweep_cmd.py").exists():
        pytest.skip("no sweep command in this checkout")
    argv = case.make(tmp_path)
    before = set(tmp_path.rglob("*"))
    r, seconds = run(argv, case.cwd or ROOT)
    assert "Traceback" not in r.stderr, r.stderr
    assert r.returncode == case.code, r.stderr
    assert seconds < SECONDS, f"{name}: {seconds:.1f} s"
    left = [p for p in set(tmp_path.rglob("*")) - before if p.name.endswith(".tmp")]
    assert not left, left
    out = tmp_path / case.output if case.output else None
    if case.code == 0:
        assert out is not None and out.is_file() and out.stat().st_size > 0
        return
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    line = lines[0]
    assert line.startswith("argitasuna: "), line
    for word in case.words:
        assert word.replace("{tmp}", str(tmp_path)) in line, line
    if out is not None:
        assert not out.exists()


# --- files written --------------------------------------------------------------------------

WRITER = """
import sys, numpy as np
from app.core.frame import write_png_atomic
rng = np.random.default_rng(0)
write_png_atomic(sys.argv[1], rng.integers(0, 256, (6000, 6000, 4), dtype=np.uint8))
"""


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_while_a_png_is_written_leaves_no_temporary_file(tmp_path, sig):
    out = tmp_path / "big.png"
    p = subprocess.Popen([sys.executable, "-c", WRITER, str(out)], cwd=ROOT,
                         stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob(".big.png.*.tmp")):  # the writer has its temporary file
        assert p.poll() is None and time.monotonic() < deadline, "no temporary file seen"
        time.sleep(0.005)
    p.send_signal(sig)
    p.wait(timeout=60)
    p.stderr.close()
    # SIGTERM: SystemExit(128 + 15); SIGINT: KeyboardInterrupt, which Python ends by SIGINT
    assert p.returncode in ((143,) if sig == signal.SIGTERM else (-signal.SIGINT, 1)), p.returncode
    assert os.listdir(tmp_path) == []


def test_exported_pngs_take_the_umask_mode(tmp_path):
    from app.core.frame import write_png_atomic  # noqa: PLC0415

    old = os.umask(0o027)
    try:
        p = write_png_atomic(tmp_path / "x.png", np.zeros((2, 2, 4), np.uint8))
    finally:
        os.umask(old)
    assert p.stat().st_mode & 0o777 == 0o640  # 0666 less the umask, not mkstemp's 0600


def test_help_says_o_creates_missing_folders():
    for command in ("render", "compare", "report", "stability"):
        r = run([command, "--help"], ROOT)[0]
        assert r.returncode == 0 and "missing folders are created" in " ".join(r.stdout.split())
