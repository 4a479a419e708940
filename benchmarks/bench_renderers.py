"""Frame times of the three renderers at 512x512 (a benchmark that prints numbers).

    .venv/bin/python benchmarks/bench_renderers.py [--repeats N]

For the sphere lesson and the teapot (about 10 000 triangles), one directional light:
gpu (our GLSL, the program specialized for the scene, and the all-features program on the same
scene), fixed (Mesa's fixed function), cpu (the reference, full render and re-shade).
Each is perf_counter around the draw plus ctx.finish()/glFinish(), median after warm-up
(TECH-NOTES: GL_TIME_ELAPSED is useless on llvmpipe). Targets on the 2-core machine:
gpu <= 8 ms for the sphere lesson; specialized <= 0.8 x all-features on a one-light scene.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench_cpu import ROOT, teapot_scene, timings_ms, with_lights  # noqa: E402

from app.core.features import Features  # noqa: E402
from app.core.lesson import load_lesson  # noqa: E402
from app.cpu.pipeline import CpuRenderer  # noqa: E402
from app.cpu.shading import shade  # noqa: E402
from app.fixed.renderer import FixedRenderer  # noqa: E402
from app.gpu.renderer import GpuRenderer  # noqa: E402

SIZE = (512, 512)


def median_s(fn, repeats: int) -> float:
    return timings_ms(fn, repeats)[0] / 1000


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=30)
    args = ap.parse_args()
    sphere = load_lesson(ROOT / "lessons" / "02-itzaldura-ereduak.toml").scene
    scenes = [("sphere lesson (gouraud)", with_lights(sphere, 1)),
              ("teapot ~10k tris (gouraud)", with_lights(teapot_scene("gouraud"), 1)),
              ("sphere lesson (phong)", with_lights(replace(sphere, shading=replace(
                  sphere.shading, model="phong")), 1)),
              ("teapot ~10k tris (phong)", with_lights(teapot_scene("phong"), 1))]
    gpu = GpuRenderer()
    fixed = FixedRenderer()
    print(f"{SIZE[0]}x{SIZE[1]}, one directional light, median (ms); gpu/fixed: {args.repeats} "
          "frames after warm-up; cpu: 5 runs")
    print(f"{'scene':28s} {'gpu':>7s} {'gpu all':>8s} {'spec/all':>8s} {'fixed':>7s} "
          f"{'cpu':>8s} {'cpu re-shade':>12s} {'cpu/gpu':>8s}")
    for name, scene in scenes:
        g = gpu.time_frame(scene, SIZE, args.repeats)
        g_all = gpu.time_frame(scene, SIZE, args.repeats,
                               features=Features.everything(scene.shading.model))
        f = fixed.time_frame(scene, SIZE, args.repeats) if scene.shading.model != "phong" \
            else float("nan")
        cpu = median_s(lambda s=scene: CpuRenderer().render(s, SIZE), 5)
        renderer = CpuRenderer()
        renderer.render(scene, SIZE)
        geo = renderer.geometry(scene, SIZE)
        reshade = median_s(lambda s=scene, gp=geo: shade(s, gp), 5)
        fixed_text = "   n/a " if f != f else f"{1000 * f:7.2f}"
        print(f"{name:28s} {1000 * g:7.2f} {1000 * g_all:8.2f} {g / g_all:8.2f} {fixed_text} "
              f"{1000 * cpu:8.1f} {1000 * reshade:12.1f} {cpu / g:8.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
