"""How long the pixel record takes (CpuRenderer.inspect), the call the viewer makes each
time the pointer moves onto a new pixel: per lesson, at 512x512, geometry pass cached.

    .venv/bin/python benchmarks/bench_inspect.py [LESSON ...] [--size 512x512] [--pixels 50]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("lessons", nargs="*", default=["03", "04", "12", "16", "17"])
    parser.add_argument("--size", default="512x512")
    parser.add_argument("--pixels", type=int, default=50)
    args = parser.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))

    import numpy as np  # noqa: PLC0415

    from app.cli import resolve_lesson  # noqa: PLC0415
    from app.core.lesson import load_lesson  # noqa: PLC0415
    from app.cpu.pipeline import CpuRenderer  # noqa: PLC0415

    print(f"{'lesson':28s} {'fragments':>9s} {'median ms':>9s} {'max ms':>7s}  (render ms)")
    for name in args.lessons:
        le = load_lesson(resolve_lesson(name))
        r = CpuRenderer()
        t0 = time.perf_counter()
        frame = r.render(le.scene, (w, h))
        render_ms = 1000 * (time.perf_counter() - t0)
        ys, xs = np.nonzero(frame.info["object_ids"] >= 0)
        rng = np.random.default_rng(0)
        pick = rng.choice(len(xs), size=min(args.pixels, len(xs)), replace=False)
        times, frags = [], 0
        for k in pick:
            t0 = time.perf_counter()
            record = r.inspect(le.scene, (w, h), int(xs[k]), int(ys[k]))
            times.append(1000 * (time.perf_counter() - t0))
            frags += len(record.fragments)
        print(f"{le.slug:28s} {frags / len(pick):9.2f} {statistics.median(times):9.2f} "
              f"{max(times):7.2f}  ({render_ms:.0f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
