"""Screenshots: PNG files that carry the Scene they show.

Each file gets an iTXt chunk 'argitasuna-scene' with `scene_to_toml(scene)`, so
`argitasuna SHOT.png` opens the same scene again, plus 'argitasuna-view' (window, gpu, cpu,
diff or fixed) and 'argitasuna-lesson' (the lesson file's name, for its text and panels).
Writes are atomic (`write_png_atomic`) and never replace a file: the name is the first free
`<stem>-NNN.png`, and a name taken meanwhile by another writer moves on to the next one.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np

from ..core.frame import read_png, write_png_atomic
from ..core.model import Scene

SCENE_KEY = "argitasuna-scene"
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
    from ..core.scene_io import scene_to_toml  # noqa: PLC0415

    text = {SCENE_KEY: scene_to_toml(scene), VIEW_KEY: view, "Software": "Argitasuna"}
    if lesson_path is not None:
        text[LESSON_KEY] = Path(lesson_path).name
    return text


def reload_problem(text: dict[str, str]) -> str | None:
    """Why the embedded scene would not open again (the lesson validator refuses some
    states the sliders can reach, e.g. every attenuation 0), or None."""
    from ..core.lesson import LessonError  # noqa: PLC0415
    from ..core.scene_io import scene_from_toml  # noqa: PLC0415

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
            written = write_png_atomic(path, rgba8, text=text, overwrite=False)
        except FileExistsError:  # someone took the name between the check and the link
            start = int(path.stem.rsplit("-", 1)[1]) + 1
            continue
        os.chmod(written, 0o644)  # a picture to share, not a private temporary file
        return written
    raise FileExistsError(f"{folder}: no free name for {stem}-NNN.png")


def load(path: Path | str) -> tuple[Scene, str | None, str | None]:
    """(scene, lesson file name or None, view or None) of a screenshot; a PNG without an
    embedded scene is a ValueError, a bad scene a LessonError."""
    from ..core.scene_io import scene_from_toml  # noqa: PLC0415

    _, text = read_png(path)
    if SCENE_KEY not in text:
        raise ValueError(f"{path}: no '{SCENE_KEY}' text chunk: not an Argitasuna screenshot")
    scene = scene_from_toml(text[SCENE_KEY], source=f"{path} [{SCENE_KEY}]")
    return scene, text.get(LESSON_KEY), text.get(VIEW_KEY)
