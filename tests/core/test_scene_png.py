"""PNG files that carry their scene (scene_io.write_scene_png / read_scene_png): the scene
comes back equal, OBJ paths travel with the PNG's folder, and whatever bytes the file
holds, only a one-line LessonError naming it escapes (a hypothesis fuzz, like the TOML one
in test_lesson.py)."""

from __future__ import annotations

import shutil
import struct
import tempfile
import zlib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.core.frame import read_png
from app.core.lesson import LessonError, load_lesson
from app.core.model import Scene
from app.core.scene_io import (
    MESHES_KEY,
    SCENE_KEY,
    png_text,
    read_scene_png,
    scene_to_toml,
    write_scene_png,
)

DATA = Path(__file__).resolve().parent / "data"
PIXELS = np.arange(6 * 5 * 4, dtype=np.uint8).reshape(5, 6, 4)


def obj_lesson(folder: Path) -> Path:
    (folder / "meshes").mkdir(parents=True)
    shutil.copy(DATA / "pyramid.obj", folder / "meshes" / "pyramid.obj")
    p = folder / "l.toml"
    p.write_text('[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "meshes/pyramid.obj"\n')
    return p


def test_a_scene_comes_back_equal_with_the_pixels_and_the_other_chunks(tmp_path):
    scene = load_lesson(DATA / "lessons" / "good.toml").scene
    p = write_scene_png(tmp_path / "s.png", PIXELS, scene, {"argitasuna-view": "gpu"})
    back, text = read_scene_png(p)
    assert back == scene and text["argitasuna-view"] == "gpu"
    assert text[SCENE_KEY] == scene_to_toml(scene)  # no OBJ: the text is scene_to_toml's
    assert MESHES_KEY not in text
    assert np.array_equal(read_png(p)[0], PIXELS)


def test_obj_paths_are_stored_relative_to_the_png_and_the_folder_moves(tmp_path):
    scene = load_lesson(obj_lesson(tmp_path / "a")).scene
    p = write_scene_png(tmp_path / "a" / "shots" / "s.png", PIXELS, scene)
    text, _ = png_text(p)
    assert 'mesh = "../meshes/pyramid.obj"' in text[SCENE_KEY]
    assert str(tmp_path / "a" / "meshes" / "pyramid.obj") in text[MESHES_KEY]
    (tmp_path / "a").rename(tmp_path / "b")
    back, _ = read_scene_png(tmp_path / "b" / "shots" / "s.png")
    assert back.objects[0].mesh == (tmp_path / "b" / "meshes" / "pyramid.obj").as_posix()


def test_a_png_moved_alone_falls_back_to_the_absolute_path_then_names_both(tmp_path):
    scene = load_lesson(obj_lesson(tmp_path / "a")).scene
    p = write_scene_png(tmp_path / "a" / "s.png", PIXELS, scene)
    (tmp_path / "elsewhere").mkdir()
    moved = p.rename(tmp_path / "elsewhere" / "s.png")
    back, _ = read_scene_png(moved)
    assert back.objects[0].mesh == (tmp_path / "a" / "meshes" / "pyramid.obj").as_posix()
    (tmp_path / "a" / "meshes" / "pyramid.obj").unlink()
    err = pytest.raises(LessonError, read_scene_png, moved).value
    assert str(err).startswith(f"{moved} [{SCENE_KEY}]: objects[0].mesh = ")
    assert str(tmp_path / "elsewhere" / "meshes" / "pyramid.obj") in str(err)
    assert str(tmp_path / "a" / "meshes" / "pyramid.obj") in str(err)


def test_read_png_refuses_too_many_pixels_and_names_the_file(tmp_path):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I",
                                                                         zlib.crc32(kind + data))
    p = tmp_path / "big.png"
    p.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 9000, 9000, 8,
                                                                     6, 0, 0, 0))
                  + chunk(b"IDAT", zlib.compress(b"")) + chunk(b"IEND", b""))
    err = pytest.raises(LessonError, read_png, p).value
    assert str(err) == f"{p}: 9000x9000 pixels: at most 67108864 pixels (8192x8192) are read"


# --- fuzz: nothing but LessonError escapes ----------------------------------------------------

def _good_png() -> bytes:
    scene = load_lesson(DATA / "lessons" / "good.toml").scene
    with tempfile.TemporaryDirectory() as folder:
        return write_scene_png(Path(folder) / "good.png", PIXELS, scene, {"k": "v"}).read_bytes()


GOOD_PNG = _good_png()

edits = st.lists(
    st.one_of(
        st.tuples(st.just("cut"), st.integers(0, len(GOOD_PNG))),
        st.tuples(st.just("flip"), st.integers(0, len(GOOD_PNG) - 1), st.integers(1, 255)),
        st.tuples(st.just("insert"), st.integers(0, len(GOOD_PNG)), st.binary(max_size=40)),
        st.tuples(st.just("chunk"), st.sampled_from([b"tEXt", b"zTXt", b"iTXt", b"IDAT",
                                                     b"IHDR", b"IEND"]),
                  st.binary(max_size=200), st.booleans()),
    ),
    min_size=1,
    max_size=4,
)


def _apply(data: bytes, edit) -> bytes:
    kind = edit[0]
    if kind == "cut":
        return data[: edit[1]]
    if kind == "flip":
        i = min(edit[1], len(data) - 1)
        return data[:i] + bytes([data[i] ^ edit[2]]) + data[i + 1:] if data else data
    if kind == "insert":
        return data[: edit[1]] + edit[2] + data[edit[1]:]
    _, ctype, body, good_crc = edit  # a whole chunk after the signature and IHDR
    crc = zlib.crc32(ctype + body) if good_crc else 0
    c = struct.pack(">I", len(body)) + ctype + body + struct.pack(">I", crc)
    return data[:33] + c + data[33:]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(edits=edits)
def test_damaged_screenshots_raise_only_lesson_errors(tmp_path, edits):
    data = GOOD_PNG
    for edit in edits:
        data = _apply(data, edit)
    p = tmp_path / "fuzz.png"
    p.write_bytes(data)
    for read in (read_scene_png, read_png):
        try:
            out = read(p)
        except LessonError as e:
            assert str(e).startswith(f"{p}") and "\n" not in str(e)
        else:
            assert isinstance(out[0], Scene) if read is read_scene_png else out[0].ndim == 3


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(scene_text=st.one_of(st.text(max_size=200),
                            st.sampled_from([scene_to_toml(Scene())]).map(
                                lambda t: t.replace("1.0", "1e999"))),
       key=st.sampled_from([SCENE_KEY, MESHES_KEY]))
def test_any_embedded_text_raises_only_lesson_errors(tmp_path, scene_text, key):
    text = {SCENE_KEY: scene_to_toml(Scene()), key: scene_text}
    from app.core.frame import write_png_atomic  # noqa: PLC0415  (bytes as given, unchanged)

    p = write_png_atomic(tmp_path / "t.png", PIXELS, text)
    try:
        scene, _ = read_scene_png(p)
    except LessonError as e:
        assert str(e).startswith(f"{p}") and "\n" not in str(e)
    else:
        assert isinstance(scene, Scene)
