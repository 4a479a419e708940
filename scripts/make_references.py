"""Write lessons/NN-slug.png, the cpu reference picture of every lesson (or of those named).

    python scripts/make_references.py            every lesson
    python scripts/make_references.py 03 15      only these (number, stem or path)

Each PNG is app.analysis.reference.reference_image(lesson, opaque=True): the lesson's scene,
or its variants side by side, rendered by the cpu reference at the lesson's size, with alpha
set to 255 (the picture as a window shows it; blending leaves alpha < 1 in the framebuffer,
which a PNG viewer would composite). The lesson's own
scene is embedded (text chunk "argitasuna-scene"), so the file opens again as a scene;
tests/lessons/test_lessons.py renders each one again and compares.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from app.analysis.reference import panels, reference_image  # noqa: E402
from app.cli import lesson_paths, resolve_lesson  # noqa: E402
from app.core.frame import write_png_atomic  # noqa: E402
from app.core.lesson import load_lesson  # noqa: E402
from app.core.scene_io import scene_to_toml  # noqa: E402


def reference_path(lesson_path: Path) -> Path:
    return lesson_path.with_suffix(".png")


def main(argv: list[str]) -> int:
    paths = [resolve_lesson(a) for a in argv] if argv else lesson_paths()
    for path in paths:
        t0 = time.perf_counter()
        lesson = load_lesson(path)
        rgba = reference_image(lesson, "cpu", opaque=True)
        labels = " | ".join(label for label, _, _ in panels(lesson))
        out = write_png_atomic(reference_path(path), rgba, {
            "argitasuna-scene": scene_to_toml(lesson.scene),
            "argitasuna-renderer": "cpu",
            "argitasuna-panels": labels,
        })
        h, w = rgba.shape[:2]
        print(f"{out.relative_to(ROOT)}: {w}x{h}, {len(panels(lesson))} panel(s), "
              f"{time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
