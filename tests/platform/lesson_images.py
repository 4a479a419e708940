"""Every lesson's reference picture (its variants side by side) by each renderer.

    python -m tests.platform.lesson_images DIR     # NN-slug-RENDERER.png + contexts.json

.ci/run writes them on the machine as it is (EGL), before its no-EGL pass draws them again
(through GLX, a hidden window) and compares them with these (tests/platform/test_no_egl.py).
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from app.analysis.reference import kept_renderer, reference_image
from app.core.frame import write_png_atomic
from app.core.lesson import load_lesson
from app.resources import lessons_dir

RENDERERS = ("cpu", "gpu", "fixed")


def pictures(renderers=RENDERERS) -> Iterator[tuple[str, str, np.ndarray]]:
    """(lesson stem, renderer, RGBA8) for every lesson and renderer."""
    for path in sorted(lessons_dir().glob("*.toml")):
        lesson = load_lesson(path)
        for renderer in renderers:
            yield path.stem, renderer, reference_image(lesson, renderer)


def contexts(renderers=RENDERERS) -> dict[str, str]:
    """Which context drew each renderer's pictures (--verbose's words)."""
    return {r: getattr(kept_renderer(r), "gl_context", "no OpenGL context (numpy)")
            for r in renderers}


def main(folder: str) -> int:
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    n = 0
    for stem, renderer, rgba8 in pictures():
        write_png_atomic(out / f"{stem}-{renderer}.png", rgba8)
        n += 1
    (out / "contexts.json").write_text(json.dumps(contexts(), indent=1) + "\n")
    print(f"{out}: {n} pictures; " + "; ".join(f"{k}: {v}" for k, v in contexts().items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1]))
