"""The viewer's frame time and how soon the cpu view catches up with an edit.

    .venv/bin/python benchmarks/bench_viewer.py [--frames N] [--trials N] [--lesson 02]

A headless window of 1280x720 with the gpu, cpu and difference views on the sphere lesson
(02-itzaldura-ereduak), panels as the lesson opens them. Each frame is `ViewerApp.step()`
(events, GUI, gpu view, imgui drawing, flip) followed by ctx.finish(), timed with
perf_counter, then the rest of the 1/60 s slept as `ViewerApp.run` does; medians after
warm-up frames (TECH-NOTES: GL timer queries are useless on llvmpipe). Measured:

  idle step         nothing changes: the viewer skips the frame (no redraw, no flip)
  full redraw       the same frame forced: the UI and the views drawn again as they are
  drag frame        a light slider moves every frame: the gpu view redraws each frame
                    while the cpu reference renders the newest value on its thread
  slider -> cpu     from the frame that changes a light until the frame that shows the
                    cpu view (and the difference) current for it
  camera -> cpu     the same for an orbit step, which redoes the cpu's geometry pass

Targets on the 2-core machine: <= 16 ms per frame for the UI and gpu view; the cpu view
current within 100 ms of a slider change.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def ms(x: float) -> str:
    return f"{x * 1000:7.1f} ms"


def frame(app, force: bool = False) -> float:
    """One step as `ViewerApp.run` makes it, timed with the gpu work finished; then the
    rest of the 1/60 s, as `run` sleeps it (the cpu reference's thread runs meanwhile)."""
    t0 = time.perf_counter()
    app.step(force=force)
    app.ctx.finish()
    seconds = time.perf_counter() - t0
    spare = 1.0 / 60.0 - seconds
    if spare > 0:
        time.sleep(spare)
    return seconds


def pct(values, q: float) -> float:
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--trials", type=int, default=15)
    parser.add_argument("--lesson", default="02")
    args = parser.parse_args(argv)

    from app.cli import resolve_lesson  # noqa: PLC0415
    from app.ui.app import ViewerApp  # noqa: PLC0415
    from app.ui.views import orbit  # noqa: PLC0415

    app = ViewerApp(str(resolve_lesson(args.lesson)), headless=True, size=(1280, 720),
                    fixed=False)
    app.ui.views.update(gpu=True, cpu=True, diff=True, fixed=False)
    try:
        for _ in range(10):
            frame(app)
        assert app.wait_cpu(30), "the cpu view never became current"
        w, h = app.render_size
        print(f"lesson {app.lesson.slug}, window 1280x720, views gpu+cpu+diff at {w}x{h}, "
              f"{app.gl_renderer()}")

        # Idle: nothing changes; the viewer skips such frames, so also force full redraws
        idle = [frame(app) for _ in range(args.frames)]
        redraw = [frame(app, force=True) for _ in range(args.frames)]

        # A light slider dragged: a new diffuse colour every frame
        base = app.scene
        light = base.lights[0]
        drag = []
        for k in range(args.frames):
            g = 0.5 + 0.5 * ((k % 50) / 50)
            app.set_scene(replace(base, lights=(replace(light, diffuse=(g, g, g, 1.0)),
                                                *base.lights[1:])))
            drag.append(frame(app))
        gpu_draw = app.gpu.renderer.time_frame(app.scene, app.render_size, repeats=30)
        app.wait_cpu(30)

        # From a slider change to the cpu view being current
        def latency(change) -> float:
            app.wait_cpu(30)
            app.set_scene(change(app.scene))
            t0 = time.perf_counter()
            while True:
                frame(app)
                if app.cpu_current() and app.diff_current():
                    return time.perf_counter() - t0

        slider = [latency(lambda s, k=k: replace(s, lights=(replace(
            s.lights[0], diffuse=(0.3 + 0.04 * k, 0.8, 0.8, 1.0)), *s.lights[1:])))
                  for k in range(args.trials)]
        camera = [latency(lambda s: replace(s, camera=orbit(s.camera, 3.0, 0.0)))
                  for _ in range(args.trials)]
        cpu_shade = app.cpu_shown.frame.seconds
    finally:
        app.close()

    print()
    print(f"{'':28s}{'median':>10s}{'p90':>10s}{'max':>10s}")
    for name, xs in (("idle step (frame skipped)", idle), ("full redraw, nothing new", redraw),
                     ("drag frame (gpu redraws)", drag),
                     ("slider -> cpu current", slider), ("camera -> cpu current", camera)):
        print(f"{name:28s}{ms(statistics.median(xs)):>10s}{ms(pct(xs, 0.9)):>10s}"
              f"{ms(max(xs)):>10s}")
    print(f"{'gpu view draw alone':28s}{ms(gpu_draw):>10s}")
    print(f"{'cpu render (last, worker)':28s}{ms(cpu_shade):>10s}")
    ok_frame = statistics.median(drag) <= 0.016
    ok_cpu = statistics.median(slider) <= 0.100
    print()
    print(f"target: frame <= 16 ms while dragging: {'met' if ok_frame else 'NOT met'}; "
          f"cpu current <= 100 ms after a slider change: {'met' if ok_cpu else 'NOT met'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
