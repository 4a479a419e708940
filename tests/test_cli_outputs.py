"""Nothing a lecturer or student makes is lost (issue 21, the command line): every command
that writes files refuses to overwrite without --force before any work; any name the OS
takes works (bytes that are not UTF-8 shown with U+FFFD); suffixes in any case; our own GIF
and WebP refused with what to use instead; the -o name checked whole, its length included;
errors name the user's file, never the temporary one. Each refusal: exit 2, one line naming
the user's file, nothing left behind, an existing file's bytes unchanged."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from app.core.frame import read_png
from app.core.lesson import parse_scene
from app.core.output import atomic_write, name_max, temp_prefix
from app.core.scene_io import read_scene_png, write_scene_png

ROOT = Path(__file__).resolve().parent.parent
PYRAMID = ROOT / "tests" / "core" / "data" / "pyramid.obj"
SHININESS = "objects[0].material.shininess=1:9"
REPLACEMENT = "\ufffd"


def run(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env["PYTHONPATH"] = str(ROOT)
    env["PYTHONIOENCODING"] = "utf-8"  # strict, as on a terminal in an en_US.UTF-8 locale
    return subprocess.run([sys.executable, "-m", "app", *args], cwd=cwd, env=env,
                          capture_output=True, timeout=300)


def err(r: subprocess.CompletedProcess) -> str:
    return r.stderr.decode("utf-8", "replace")


def files(folder: Path) -> dict[str, bytes]:
    """Every file under `folder` (hidden ones too) and its bytes."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def refused(r: subprocess.CompletedProcess, *words: str) -> str:
    """The one line of a refusal before any work: exit 2, nothing on stdout (no table, no
    'written'), no progress on stderr, no traceback, never the temporary name."""
    text = err(r)
    assert r.returncode == 2, text
    assert "Traceback" not in text, text
    lines = text.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("argitasuna: "), text
    assert r.stdout == b"", r.stdout
    assert ".tmp" not in lines[0], lines[0]
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def latin1(folder: Path, name: bytes = b"a\xf1o") -> Path:
    """A path under `folder` whose last name is not UTF-8 (Latin-1 'año')."""
    return Path(os.fsdecode(os.fsencode(folder) + b"/" + name))


def readable(path: Path) -> str:
    return os.fsencode(path).decode("utf-8", "replace")


# --- refusing to overwrite, before any work ------------------------------------------------------

WRITERS = {  # command line ({d}: the output folder), the file that exists there
    "render": (["render", "02", "--size", "16x16", "-o", "{d}/keep.png"], "keep.png"),
    "sweep": (["sweep", "07", "--set", SHININESS, "--frames", "2", "--size", "16x16",
               "-o", "{d}/keep.gif"], "keep.gif"),
    "compare": (["compare", "02", "--size", "16x16", "-o", "{d}"], "02-itzaldura-ereduak-cpu.png"),
    "report": (["report", "--quick", "-o", "{d}"], "report.md"),
    "stability": (["stability", "--case", "pow-negative", "-o", "{d}"], "pow-negative.png"),
}


@pytest.mark.parametrize("command", list(WRITERS))
def test_a_users_file_is_never_overwritten_without_force(tmp_path, command):
    argv, name = WRITERS[command]
    (tmp_path / name).write_bytes(b"precious: the lecturer's own")
    before = files(tmp_path)
    r = run(*[a.replace("{d}", str(tmp_path)) for a in argv])
    refused(r, str(tmp_path / name), "exists", "--force")
    assert files(tmp_path) == before  # its bytes, and nothing else written or left


def test_compare_with_force_replaces_its_own_files(tmp_path):
    out = tmp_path / "cmp"
    assert run("compare", "02", "--size", "16x16", "-o", str(out)).returncode == 0
    first = files(out)
    assert "02-itzaldura-ereduak-cpu.png" in first and "02-itzaldura-ereduak-band.png" in first
    refused(run("compare", "02", "--size", "16x16", "-o", str(out)), "exists")
    r = run("compare", "02", "--size", "16x16", "-o", str(out), "--force")
    assert r.returncode == 0, err(r)
    assert set(files(out)) == set(first)  # the same files again, no temporary one


# --- names the OS takes -------------------------------------------------------------------------


def test_a_folder_name_that_is_not_utf8_works_for_render_and_sweep(tmp_path):
    folder = latin1(tmp_path)
    folder.mkdir()
    (folder / "pyramid.obj").write_bytes(PYRAMID.read_bytes())
    lesson = folder / "l.toml"
    lesson.write_text('[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "pyramid.obj"\n')
    for out in (tmp_path / "o.png", folder / "o.png"):  # the OBJ's path goes into the PNG
        r = run("render", str(lesson), "--size", "16x16", "-o", str(out))
        assert r.returncode == 0, err(r)
        assert readable(out) in r.stdout.decode("utf-8")  # shown with U+FFFD
        again = run("render", str(out), "--size", "16x16", "-o", str(out.with_suffix(".2.png")))
        assert again.returncode == 0, err(again)
        assert np.array_equal(read_png(out)[0], read_png(out.with_suffix(".2.png"))[0])
    for name in ("m.gif", "m.webp", "m.png", "sheet.png"):
        extra = ["--sheet", "2x1"] if name == "sheet.png" else []
        r = run("sweep", str(lesson), "--set", SHININESS, "--frames", "2", "--size", "16x16",
                "-o", str(folder / name), *extra)
        assert r.returncode == 0 and "Traceback" not in err(r), err(r)
        assert (folder / name).stat().st_size > 0
    # the sweep's PNGs open as screenshots, the OBJ found through the bytes they keep
    scene, _ = read_scene_png(folder / "m.png")
    assert os.fsencode(scene.objects[0].mesh) == os.fsencode(folder / "pyramid.obj")
    assert not [p for p in folder.iterdir() if p.name.endswith(".tmp")]


def test_an_obj_name_that_is_not_utf8_survives_a_screenshot_moved_alone(tmp_path):
    obj = latin1(tmp_path, b"pir\xe1mide.obj")
    obj.write_bytes(PYRAMID.read_bytes())
    scene = parse_scene({"objects": [{"mesh": str(obj)}]})
    shot = write_scene_png(tmp_path / "shot.png", np.zeros((4, 4, 4), np.uint8), scene)
    r = run("render", str(shot), "--size", "16x16", "-o", str(tmp_path / "a.png"))
    assert r.returncode == 0, err(r)
    (tmp_path / "away").mkdir()
    moved = shot.rename(tmp_path / "away" / "shot.png")  # the relative path no longer holds
    r = run("render", str(moved), "--size", "16x16", "-o", str(tmp_path / "b.png"))
    assert r.returncode == 0, err(r)  # the absolute path, kept as bytes
    assert np.array_equal(read_png(tmp_path / "a.png")[0], read_png(tmp_path / "b.png")[0])
    obj.unlink()
    line = refused(run("render", str(moved), "-o", str(tmp_path / "c.png")), "no such OBJ file")
    assert f"pir{REPLACEMENT}mide.obj" in line


def test_an_error_naming_a_file_that_is_not_utf8_is_one_readable_line(tmp_path):
    folder = latin1(tmp_path)
    folder.mkdir()
    refused(run("render", str(folder / "nope.toml"), "-o", str(tmp_path / "x.png")),
            readable(folder / "nope.toml"), "no such file")
    (folder / "keep.png").write_bytes(b"mine")
    refused(run("render", "02", "-o", str(folder / "keep.png")), readable(folder / "keep.png"),
            "exists")
    assert (folder / "keep.png").read_bytes() == b"mine"


def test_suffixes_are_read_in_any_case(tmp_path):
    r = run("render", "02", "--size", "24x24", "-o", "SHOT.PNG", cwd=tmp_path)
    assert r.returncode == 0, err(r)
    r = run("render", "SHOT.PNG", "--size", "24x24", "-o", "again.png", cwd=tmp_path)
    assert r.returncode == 0, err(r)  # was "SHOT.PNG: no such lesson"
    assert np.array_equal(read_png(tmp_path / "SHOT.PNG")[0], read_png(tmp_path / "again.png")[0])
    (tmp_path / "MINE.TOML").write_text('[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "cube"\n')
    r = run("render", "MINE.TOML", "--size", "8x8", "-o", "mine.png", cwd=tmp_path)
    assert r.returncode == 0, err(r)


@pytest.mark.parametrize("ext", ["gif", "webp", "GIF"])
def test_a_sweeps_gif_or_webp_is_refused_with_what_to_open_instead(tmp_path, ext):
    r = run("sweep", "07", "--set", SHININESS, "--frames", "2", "--size", "16x16",
            "-o", f"m.{ext}", cwd=tmp_path)
    assert r.returncode == 0, err(r)
    before = files(tmp_path)
    kind = ext.upper()
    for name in (f"m.{ext}", str(tmp_path / f"m.{ext}")):  # was "no such lesson" / "not UTF-8"
        line = refused(run("render", name, "-o", "x.png", cwd=tmp_path),
                       f"a {kind} has no scene", "animated PNG", "--sheet")
        assert name in line
    refused(run("sweep", f"m.{ext}", "--set", SHININESS, "--frames", "2", "-o", "y.png",
                cwd=tmp_path), "has no scene")
    assert files(tmp_path) == before


def test_a_gif_that_is_not_ours_is_no_lesson(tmp_path):
    Image.new("RGB", (4, 4)).save(tmp_path / "cat.gif")
    refused(run("render", str(tmp_path / "cat.gif"), "-o", str(tmp_path / "x.png")),
            "a GIF is not a lesson (.toml) or a screenshot (.png)")


# --- the whole -o name, up front -----------------------------------------------------------------


def test_a_legal_248_byte_name_is_written_by_every_writer(tmp_path):
    stem = "x" * 244  # + ".png": 248 bytes; the old temporary name added 14 (262 > 255)
    for argv in (["render", "02", "--size", "8x8"],
                 ["sweep", "07", "--set", SHININESS, "--frames", "2", "--size", "8x8"],
                 ["sweep", "07", "--set", SHININESS, "--frames", "2", "--size", "8x8",
                  "--sheet", "2x1"]):
        ext = ".gif" if argv[0] == "sweep" and "--sheet" not in argv else ".png"
        out = tmp_path / (stem[: 248 - len(ext)] + ext)
        r = run(*argv, "-o", str(out))
        assert r.returncode == 0, err(r)
        assert out.stat().st_size > 0
        out.unlink()
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("command", ["render", "sweep", "compare"])
def test_a_name_too_long_is_refused_before_any_work(tmp_path, command):
    limit = name_max(tmp_path)
    long = "y" * (limit + 1 - 4)
    argv = {"render": ["render", "02", "-o", str(tmp_path / f"{long}.png")],
            "sweep": ["sweep", "07", "--set", SHININESS, "--frames", "4",
                      "-o", str(tmp_path / f"{long}.gif")],
            "compare": ["compare", "02", "-o", str(tmp_path / f"{long}.dir" / "cmp")]}[command]
    refused(run(*argv), f"is {limit + 1} bytes long", f"at most {limit} bytes")
    assert os.listdir(tmp_path) == []


def test_the_temporary_name_never_exceeds_name_max_when_the_name_does_not():
    for name in ["a.png", "x" * 241 + ".png", "x" * 251 + ".png", "ñ" * 125 + ".png",
                 os.fsdecode(b"\xf1" * 251 + b".png")]:
        assert len(os.fsencode(name)) <= 255
        prefix = os.fsencode(temp_prefix(name, 255))
        assert prefix.startswith(b".") and len(prefix) + 8 + len(b".tmp") <= 255, name


def test_a_dangling_symlink_is_a_file_kept_and_the_error_names_it(tmp_path):
    link = tmp_path / "same.png"
    link.symlink_to(tmp_path / "gone" / "missing.png")
    line = refused(run("render", "02", "--size", "8x8", "-o", str(link)),
                   str(link), "a symbolic link to a missing file", "--force")
    assert "Errno" not in line
    assert os.readlink(link) == str(tmp_path / "gone" / "missing.png")
    assert sorted(os.listdir(tmp_path)) == ["same.png"]
    r = run("render", "02", "--size", "8x8", "-o", str(link), "--force")
    assert r.returncode == 0, err(r)
    assert not link.is_symlink() and read_png(link)[0].shape == (8, 8, 4)


def test_two_renders_to_one_file_one_wins_and_the_other_names_the_file(tmp_path):
    out = tmp_path / "same.png"
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    argv = [sys.executable, "-m", "app", "render", "02", "--size", "1024x1024", "-o", str(out)]
    procs = [subprocess.Popen(argv, cwd=ROOT, env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE) for _ in range(2)]
    results = [(p.wait(timeout=300), p.stderr.read().decode(), p.stdout.read()) for p in procs]
    for p in procs:
        p.stdout.close()
        p.stderr.close()
    codes = sorted(code for code, _, _ in results)
    assert codes == [0, 2], results
    lost = next(text for code, text, _ in results if code == 2)
    assert lost.strip() == f"argitasuna: {out} exists; not overwriting it (use --force)", lost
    assert os.listdir(tmp_path) == ["same.png"]  # no temporary file of the loser
    assert read_png(out)[0].shape == (1024, 1024, 4)


def test_a_name_taken_while_writing_is_kept_and_named(tmp_path):
    out = tmp_path / "taken.png"

    def write(fh):
        fh.write(b"mine")
        out.write_bytes(b"the other writer's")  # appears between the check and the link

    with pytest.raises(FileExistsError) as e:
        atomic_write(out, write, overwrite=False)
    assert str(e.value) == f"{out} exists; not overwriting it (use --force)"
    assert out.read_bytes() == b"the other writer's"
    assert os.listdir(tmp_path) == ["taken.png"]


def test_the_readme_and_every_writers_help_offer_force():
    readme = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    assert "never overwrites without `--force`" in readme
    for command in ("render", "sweep", "compare", "report", "stability"):
        r = run(command, "--help")
        assert r.returncode == 0 and b"--force" in r.stdout, command
