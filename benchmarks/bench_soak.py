"""Soak: many edits through each renderer, with resident memory and open files printed as
it goes (a benchmark that prints numbers, not a timed test).

    .venv/bin/python benchmarks/bench_soak.py [--edits 2000] [--every 100] [--size 128x128]
                                              [--renderers cpu,gpu,fixed] [--isolate]

Each edit changes a light (colour, position, every 50th its type), the material (colours,
shininess) or the mesh's parameters (segments, rings: a new mesh every time), draws, and
moves on: the edits of a student dragging sliders for a lecture. Every `--every` edits it
prints the process's RSS (from /proc, so native memory counts too), its open file
descriptors, the fixed worker's RSS when the fixed renderer runs in one (`--isolate`), and
the gpu renderer's cached meshes, vertex arrays and programs.
What to look for: after the first hundred (caches filling), both columns stay flat.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from app.core.lesson import load_lesson  # noqa: E402
from app.cpu.pipeline import CpuRenderer  # noqa: E402
from app.fixed.renderer import FixedRenderer  # noqa: E402
from app.gpu.renderer import GpuRenderer  # noqa: E402
from app.resources import lessons_dir  # noqa: E402


def rss_mb(pid: int | str = "self") -> float:
    with open(f"/proc/{pid}/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def open_fds() -> int:
    return len(os.listdir("/proc/self/fd"))


LIGHT_TYPES = ("directional", "point", "spot")


def edited(scene, k: int):
    """The scene after edit k: a light (colour, position, and every 50th its type), the
    material, or the mesh's parameters (each value another mesh)."""
    obj, light = scene.objects[0], scene.lights[0]
    a = k / 37.0
    if k % 3 == 0:
        kind = LIGHT_TYPES[(k // 50) % 3]
        light = replace(light, type=kind, diffuse=(0.5 + 0.5 * math.sin(a), 0.7, 0.4, 1.0),
                        position=(2 * math.cos(a), 2.0, 2 * math.sin(a) + 1.0),
                        direction=(math.cos(a), 0.8, math.sin(a) + 0.5),
                        spot_direction=(-math.cos(a), -1.0, -math.sin(a)), spot_cutoff=40.0,
                        spot_exponent=float(k % 128))
        return replace(scene, lights=(light, *scene.lights[1:]))
    if k % 3 == 1:
        m = replace(obj.material, diffuse=(0.3, 0.5 + 0.4 * math.cos(a), 0.2, 1.0),
                    specular=(0.5, 0.5, 0.5 + 0.4 * math.sin(a), 1.0), shininess=float(k % 128))
        return replace(scene, objects=(replace(obj, material=m), *scene.objects[1:]))
    params = (("rings", 6 + k % 40), ("segments", 8 + (k // 3) % 200))
    return replace(scene, objects=(replace(obj, mesh_params=params), *scene.objects[1:]))


def caches(renderer) -> str:
    """The gpu renderer's cached meshes, vertex arrays and programs (bounded: issue 12)."""
    if isinstance(renderer, GpuRenderer):
        return f"{len(renderer._meshes):7d} {len(renderer._vaos):5d} {len(renderer.programs):8d}"
    return ""


def soak(name: str, renderer, scene, args) -> None:
    start = time.perf_counter()
    print(f"\n{name}: {args.edits} edits at {args.size[0]}x{args.size[1]}")
    print(f"{'edits':>6s} {'RSS MB':>8s} {'fds':>5s} {'worker MB':>10s} {'ms/edit':>8s}"
          + (f" {'meshes':>7s} {'vaos':>5s} {'programs':>8s}" if name == "gpu" else ""))
    last = start
    for i in range(1, args.edits + 1):
        scene = edited(scene, i)
        frame = renderer.render(scene, args.size)
        if i % args.every == 0:
            now = time.perf_counter()
            worker = frame.info.get("pid")
            extra = f"{rss_mb(worker):10.0f}" if worker and worker != os.getpid() else " " * 10
            ms = (now - last) * 1000 / args.every
            print(f"{i:6d} {rss_mb():8.0f} {open_fds():5d} {extra} {ms:8.1f} {caches(renderer)}",
                  flush=True)
            last = now
    renderer.close()
    print(f"{name}: {time.perf_counter() - start:.1f} s; after close: {open_fds()} fds")


def parse_size(text: str) -> tuple[int, int]:
    w, h = text.lower().split("x")
    return int(w), int(h)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--edits", type=int, default=2000)
    ap.add_argument("--every", type=int, default=100)
    ap.add_argument("--size", type=parse_size, default=(128, 128))
    ap.add_argument("--renderers", default="cpu,gpu,fixed")
    ap.add_argument("--isolate", action="store_true", help="the fixed renderer in its worker")
    args = ap.parse_args()
    lesson = next(lessons_dir().glob("07-*.toml"))  # a sphere, one point light, a material
    scene = load_lesson(lesson).scene
    makers = {
        "cpu": CpuRenderer,
        "gpu": GpuRenderer,
        "fixed": lambda: FixedRenderer(isolate=True if args.isolate else None),
    }
    for name in args.renderers.split(","):
        soak(name, makers[name](), scene, args)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
