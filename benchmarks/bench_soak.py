"""Soak: many edits through each renderer, with resident memory and open files printed as
it goes (a benchmark that prints numbers, not a timed test).

    .venv/bin/python benchmarks/bench_soak.py [--edits 2000] [--every 100] [--size 128x128]
                                              [--renderers cpu,gpu,fixed] [--isolate]

Each edit changes a light (position, colour, attenuation, spot), the material (colours,
shininess) or the mesh's parameters (segments, rings: a new mesh every time), draws, and
moves on: the edits of a student dragging sliders for a lecture. Every `--every` edits it
prints the process's RSS (from /proc, so native memory counts too), its open file
descriptors, and the fixed worker's RSS when the fixed renderer runs in one (`--isolate`).
What to look for: after the first hundred (caches filling), both columns stay flat.
"""

from __future__ import annotations

import argparse
import os
import random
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


def edited(scene, rng: random.Random):
    """One random edit of the kind the panels make."""
    obj = scene.objects[0]
    light = scene.lights[0]
    kind = rng.choice(("light", "material", "mesh"))
    if kind == "light":
        light = replace(
            light,
            position=(rng.uniform(-3, 3), rng.uniform(0.5, 4), rng.uniform(-1, 4), 1.0),
            diffuse=(rng.random(), rng.random(), rng.random(), 1.0),
            constant_attenuation=rng.uniform(0.5, 2),
            linear_attenuation=rng.uniform(0, 0.5),
            spot_cutoff=rng.choice((180.0, rng.uniform(5, 90))),
            spot_exponent=rng.uniform(0, 128),
        )
        return replace(scene, lights=(light, *scene.lights[1:]))
    if kind == "material":
        material = replace(
            obj.material,
            diffuse=(rng.random(), rng.random(), rng.random(), 1.0),
            specular=(rng.random(), rng.random(), rng.random(), 1.0),
            shininess=rng.uniform(0, 128),
        )
        obj = replace(obj, material=material)
    else:
        params = dict(obj.mesh_params)
        params.update(segments=rng.randint(8, 64), rings=rng.randint(6, 48))
        obj = replace(obj, mesh_params=tuple(sorted(params.items())))
    return replace(scene, objects=(obj, *scene.objects[1:]))


def soak(name: str, renderer, scene, args) -> None:
    rng = random.Random(1)
    start = time.perf_counter()
    print(f"\n{name}: {args.edits} edits at {args.size[0]}x{args.size[1]}")
    print(f"{'edits':>6s} {'RSS MB':>8s} {'fds':>5s} {'worker MB':>10s} {'ms/edit':>8s}")
    last = start
    for i in range(1, args.edits + 1):
        scene = edited(scene, rng)
        frame = renderer.render(scene, args.size)
        if i % args.every == 0:
            now = time.perf_counter()
            worker = frame.info.get("pid")
            extra = f"{rss_mb(worker):10.0f}" if worker and worker != os.getpid() else " " * 10
            ms = (now - last) * 1000 / args.every
            print(f"{i:6d} {rss_mb():8.0f} {open_fds():5d} {extra} {ms:8.1f}", flush=True)
            last = now
    close = getattr(renderer, "close", None)
    if close:
        close()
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
