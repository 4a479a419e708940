"""cpu reference renderer timings at 512x512 (a benchmark that prints numbers, not a test).

    .venv/bin/python benchmarks/bench_cpu.py [--repeats N] [--size WxH]

For the sphere lesson and the teapot (about 10 000 triangles), with 1 and with 8 lights:
- full: geometry (transform, clip, rasterize, depth) plus shading, from nothing;
- re-shade: only lights or materials changed, so the geometry pass is reused.
Targets on the 2-core development machine: re-shade <= 30 ms with one light, full <= 150 ms.
The median of N runs after one warm-up is printed.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from app.core.lesson import load_lesson  # noqa: E402
from app.core.materials import classic_materials  # noqa: E402
from app.core.mesh import build_mesh  # noqa: E402
from app.core.model import Camera, Light, Object, Scene  # noqa: E402
from app.cpu.pipeline import CpuRenderer, build_geometry, shade  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
TEAPOT_TESSELLATION = 13  # 10 712 triangles


def with_lights(scene: Scene, count: int) -> Scene:
    lights = []
    for i in range(count):
        a = 2 * math.pi * i / max(count, 1)
        kind = ("directional", "point", "spot")[i % 3] if count > 1 else "directional"
        common = dict(diffuse=(0.5, 0.5, 0.5, 1.0), specular=(0.5, 0.5, 0.5, 1.0))
        if kind == "directional":
            lights.append(Light(direction=(math.cos(a), 0.8, math.sin(a) + 0.5), **common))
        elif kind == "point":
            lights.append(Light(type="point", position=(3 * math.cos(a), 2.0, 3 * math.sin(a)),
                                linear_attenuation=0.1, **common))
        else:
            p = (3 * math.cos(a), 3.0, 3 * math.sin(a))
            lights.append(Light(type="spot", position=p, spot_direction=tuple(-c for c in p),
                                spot_cutoff=40.0, spot_exponent=4.0, **common))
    return replace(scene, lights=tuple(lights))


def teapot_scene(shading: str) -> Scene:
    lesson = load_lesson(ROOT / "lessons" / "02-itzaldura-ereduak.toml")
    teapot = Object(mesh="teapot", mesh_params=(("tessellation", TEAPOT_TESSELLATION),),
                    translate=(0.0, -0.5, 0.0), scale=(1.6, 1.6, 1.6),
                    material=classic_materials()["brass"])
    return replace(lesson.scene, camera=Camera(eye=(0.0, 1.2, 3.6), target=(0.0, 0.2, 0.0)),
                   objects=(teapot,), shading=replace(lesson.scene.shading, model=shading))


def median_ms(fn, repeats: int) -> float:
    fn()  # warm-up (mesh caches, allocator)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1000 * statistics.median(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--size", default="512x512")
    args = ap.parse_args()
    size = tuple(int(v) for v in args.size.split("x"))
    sphere = load_lesson(ROOT / "lessons" / "02-itzaldura-ereduak.toml").scene
    cases = []
    for shading in ("gouraud", "phong"):
        cases.append((f"sphere lesson ({shading})",
                      replace(sphere, shading=replace(sphere.shading, model=shading))))
        teapot_tris = len(build_mesh("teapot", (("tessellation", TEAPOT_TESSELLATION),)).triangles)
        cases.append((f"teapot {teapot_tris}"
                      f" tris ({shading})", teapot_scene(shading)))
    print(f"cpu renderer, {size[0]}x{size[1]}, median of {args.repeats} (ms)")
    print(f"{'scene':34s} {'lights':>6s} {'full':>8s} {'geometry':>9s} {'re-shade':>9s}")
    for name, base in cases:
        for count in (1, 8):
            scene = with_lights(base, count)
            full = median_ms(lambda s=scene: CpuRenderer().render(s, size), args.repeats)
            geo_ms = median_ms(lambda s=scene: build_geometry(s, size), args.repeats)
            renderer = CpuRenderer()
            renderer.render(scene, size)
            geo = renderer.geometry(scene, size)
            # a light moved: same geometry, new lighting
            moved = replace(scene, lights=(replace(scene.lights[0], diffuse=(0.9, 0.2, 0.2, 1.0)),
                                           *scene.lights[1:]))
            reshade = median_ms(lambda g=geo, m=moved: shade(m, g), args.repeats)
            print(f"{name:34s} {count:6d} {full:8.1f} {geo_ms:9.1f} {reshade:9.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
