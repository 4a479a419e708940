"""Screenshots: PNG files that carry the Scene they show.

Each file gets an iTXt chunk 'argitasuna-scene' with `scene_to_toml(scene)`, so
`argitasuna SHOT.png` opens the same scene again, plus 'argitasuna-view' (window, gpu, cpu,
diff or fixed) and 'argitasuna-lesson' (the lesson file's name, for its text and panels).
Files are written and read by `scene_io.write_scene_png` / `read_scene_png` (the one
PNG-with-scene format: OBJ paths relative to the PNG, the text chunks read without the
pixels). Writes are atomic and never replace a file: the name is the first free
`<stem>-NNN.png`, and a name taken meanwhile by another writer moves on to the next one.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..core.lesson import LessonError
from ..core.model import Scene
from ..core.scene_io import (
    SCENE_KEY,
    read_scene_png,
    scene_from_toml,
    scene_to_toml,
    write_scene_png,
)

VIEW_KEY = "argitasuna-view"
LESSON_KEY = "argitasuna-lesson"
MAX_TRIES = 10000


def slug(text: str) -> str:
    s = re.sub(r"[^A-Za-z0-9_-]+", "-", text).strip("-")
    return s or "argitasuna"


def numbered_path(folder: Path, stem: str, start: int = 1) -> Path:
    """The first `<stem>-NNN.png` in `folder` that does not exist yet."""
    folder = Path(folder)
    for n in range(start, start + MAX_TRIES):
        p = folder / f"{stem}-{n:03d}.png"
        if not p.exists():
            return p
    raise FileExistsError(f"{folder}: no free name for {stem}-NNN.png")


def metadata(scene: Scene, view: str, lesson_path: Path | str | None = None) -> dict[str, str]:
    text = {SCENE_KEY: scene_to_toml(scene), VIEW_KEY: view, "Software": "Argitasuna"}
    if lesson_path is not None:
        text[LESSON_KEY] = Path(lesson_path).name
    return text


def reload_problem(text: dict[str, str]) -> str | None:
    """Why the embedded scene would not open again (the lesson validator refuses some
    states the sliders can reach, e.g. every attenuation 0), or None."""

    try:
        scene_from_toml(text[SCENE_KEY])
    except LessonError as e:
        return str(e)
    return None


def save(folder: Path, stem: str, rgba8: np.ndarray, text: dict[str, str]) -> Path:
    """Write `rgba8` with `text` under the first free numbered name; never overwrite."""
    start = 1
    for _ in range(MAX_TRIES):
        path = numbered_path(folder, stem, start)
        try:
            return write_scene_png(path, rgba8, text=text, overwrite=False)
        except FileExistsError:  # someone took the name between the check and the link
            start = int(path.stem.rsplit("-", 1)[1]) + 1
    raise FileExistsError(f"{folder}: no free name for {stem}-NNN.png")


def load(path: Path | str) -> tuple[Scene, str | None, str | None]:
    """(scene, lesson file name or None, view or None) of a screenshot; a file that is no
    PNG, has no embedded scene or a bad one is a LessonError naming it."""
    scene, text = read_scene_png(path)
    return scene, text.get(LESSON_KEY), text.get(VIEW_KEY)
