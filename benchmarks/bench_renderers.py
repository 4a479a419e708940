"""Frame times of the three renderers at 512x512 (a benchmark that prints numbers).

    .venv/bin/python benchmarks/bench_renderers.py [--repeats N]
    .venv/bin/python benchmarks/bench_renderers.py --soak gpu|cpu|fixed [--edits 2000]

For the sphere lesson and the teapot (about 10 000 triangles), one directional light:
gpu (our GLSL, the program specialized for the scene, and the all-features program on the same
scene), fixed (Mesa's fixed function), cpu (the reference, full render and re-shade).
Each is perf_counter around the draw plus ctx.finish()/glFinish(), median after warm-up
(TECH-NOTES: GL_TIME_ELAPSED is useless on llvmpipe). Targets on the 2-core machine:
gpu <= 8 ms for the sphere lesson; specialized <= 0.8 x all-features on a one-light scene.

--soak: edits of lights (colours, positions, and every 50th the light's type), materials and
mesh_params (each value another mesh) drawn one after another through one renderer at
64x64, printing the process's RSS, open file descriptors and, for gpu, the cached meshes,
vertex arrays and programs every 100 edits (issue 12: they stay flat).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench_cpu import ROOT, teapot_scene, with_lights  # noqa: E402

from app.core.features import Features  # noqa: E402
from app.core.lesson import load_lesson  # noqa: E402
from app.cpu.pipeline import CpuRenderer, shade  # noqa: E402
from app.fixed.renderer import FixedRenderer  # noqa: E402
from app.gpu.renderer import GpuRenderer  # noqa: E402

SIZE = (512, 512)


def median_s(fn, repeats: int) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def rss_mb() -> float:
    with open("/proc/self/status", encoding="ascii") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def open_fds() -> int:
    return len(os.listdir("/proc/self/fd"))


LIGHT_TYPES = ("directional", "point", "spot")


def edited(scene, k: int):
    """The scene after edit k: a light, a material or the mesh's parameters."""
    obj, light = scene.objects[0], scene.lights[0]
    a = k / 37.0
    if k % 3 == 0:
        kind = LIGHT_TYPES[(k // 50) % 3]
        light = replace(light, type=kind, diffuse=(0.5 + 0.5 * np.sin(a), 0.7, 0.4, 1.0),
                        position=(2 * np.cos(a), 2.0, 2 * np.sin(a) + 1.0),
                        direction=(np.cos(a), 0.8, np.sin(a) + 0.5),
                        spot_direction=(-np.cos(a), -1.0, -np.sin(a)), spot_cutoff=40.0)
        return replace(scene, lights=(light,))
    if k % 3 == 1:
        m = replace(obj.material, diffuse=(0.3, 0.5 + 0.4 * np.cos(a), 0.2, 1.0),
                    shininess=float(k % 128))
        return replace(scene, objects=(replace(obj, material=m),))
    params = (("rings", 6 + k % 40), ("segments", 8 + (k // 3) % 200))
    return replace(scene, objects=(replace(obj, mesh_params=params),))


def soak(kind: str, edits: int) -> int:
    sphere = load_lesson(ROOT / "lessons" / "02-itzaldura-ereduak.toml").scene
    scene = replace(with_lights(sphere, 1), objects=(replace(sphere.objects[0], mesh="sphere"),))
    renderer = {"gpu": GpuRenderer, "cpu": CpuRenderer, "fixed": FixedRenderer}[kind]()
    print(f"soak: {edits} edits through the {kind} renderer at 64x64")
    print(f"{'edits':>6s} {'RSS MB':>8s} {'fds':>5s}" + (f" {'meshes':>7s} {'vaos':>5s} "
                                                      f"{'programs':>8s}" if kind == "gpu" else ""))
    t0 = time.perf_counter()
    for k in range(edits + 1):
        scene = edited(scene, k)
        renderer.render(scene, (64, 64))
        if k % 100 == 0:
            line = f"{k:6d} {rss_mb():8.1f} {open_fds():5d}"
            if kind == "gpu":
                line += (f" {len(renderer._meshes):7d} {len(renderer._vaos):5d} "
                         f"{len(renderer.programs):8d}")
            print(line, flush=True)
    print(f"{time.perf_counter() - t0:.1f} s")
    for name in ("release", "close"):
        if hasattr(renderer, name):
            getattr(renderer, name)()
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--soak", choices=("gpu", "cpu", "fixed"))
    ap.add_argument("--edits", type=int, default=2000)
    args = ap.parse_args()
    if args.soak:
        return soak(args.soak, args.edits)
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
