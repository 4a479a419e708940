"""cpu reference renderer timings at 512x512 (a benchmark that prints numbers, not a test).

    .venv/bin/python benchmarks/bench_cpu.py [--repeats N] [--size WxH] [--memory]

First issue 13's cases, with the targets on the 2-core development machine and the ratio
of each time to its target:
- the 20 480-triangle icosphere read from an OBJ file, one point light, Blinn, Phong
  shading: full render (geometry and shading, the mesh already read) <= 100 ms, and
  re-shade after the light moved <= 25 ms; the same at a quarter of the size (128x128,
  what a coarse view while orbiting would cost);
- reading an OBJ file of about 1M triangles (written first, not timed) in about 1 s, and
  the 20 480-triangle one;
- with --memory, peak memory in fresh processes: a lesson at 8192x8192 and a mesh of
  4M triangles at 128x128 (slow: minutes).
Then the sphere lesson and the teapot (about 10 000 triangles), with 1 and with 8 lights:
- full: geometry (transform, clip, rasterize, depth) plus shading, from nothing;
- re-shade: only lights or materials changed, so the geometry pass is reused.
The median of N runs after one warm-up is printed, and the fastest (a busy machine's
median says more about the other load than about the code).
"""

from __future__ import annotations

import argparse
import math
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from app.core.lesson import load_lesson  # noqa: E402
from app.core.materials import classic_materials  # noqa: E402
from app.core.mesh import build_mesh  # noqa: E402
from app.core.model import Camera, Light, Object, Scene, Shading  # noqa: E402
from app.cpu.geometry import build_geometry  # noqa: E402
from app.cpu.pipeline import CpuRenderer  # noqa: E402
from app.cpu.shading import shade  # noqa: E402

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


def timings_ms(fn, repeats: int) -> tuple[float, float]:
    """(median, fastest) of `repeats` runs after one warm-up, in ms."""
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1000 * statistics.median(times), 1000 * min(times)


def write_obj(path: Path, mesh) -> None:
    with open(path, "w") as f:
        np.savetxt(f, mesh.positions, fmt="v %.6f %.6f %.6f")
        np.savetxt(f, mesh.triangles + 1, fmt="f %d %d %d")


def issue_cases(repeats: int) -> None:
    from app.core import mesh as meshes  # noqa: PLC0415
    from app.core.obj import read_obj  # noqa: PLC0415

    print("issue 13 cases (ms; ratio = fastest / target)")
    print(f"{'case':52s} {'median':>8s} {'fastest':>8s} {'target':>7s} {'ratio':>6s}")

    def row(name, times, target):
        med, fast = times
        ratio = f"{fast / target:6.2f}" if target else ""
        print(f"{name:52s} {med:8.1f} {fast:8.1f} {target or '':>7} {ratio:>6s}")

    with tempfile.TemporaryDirectory() as tmp:
        ico = Path(tmp) / "icosphere.obj"
        write_obj(ico, meshes.icosphere(5))
        big = Path(tmp) / "plane-1M.obj"
        write_obj(big, meshes.plane(4.0, 707))  # 999 698 triangles
        scene = Scene(camera=Camera(eye=(0.0, 0.0, 3.0)), objects=(Object(mesh=str(ico)),),
                      lights=(Light(type="point", position=(2.0, 2.0, 3.0)),),
                      shading=Shading(model="phong", specular="blinn"))
        meshes.build_mesh(str(ico))  # read once: the targets are after the mesh is loaded
        moved = replace(scene, lights=(replace(scene.lights[0], position=(-2.0, 1.0, 3.0)),))
        for size, full_target, reshade_target in (((512, 512), 100, 25), ((128, 128), 0, 0)):
            tag = f"icosphere 20480 tris, {size[0]}x{size[1]}"
            row(f"{tag}: cpu full render", timings_ms(
                lambda s=size: CpuRenderer().render(scene, s), repeats), full_target)
            renderer = CpuRenderer()
            renderer.render(scene, size)
            geo = renderer.geometry(scene, size)
            row(f"{tag}: re-shade, light moved", timings_ms(
                lambda g=geo: shade(moved, g), repeats), reshade_target)
        row("read OBJ, 20480 triangles", timings_ms(lambda: read_obj(ico), repeats), 0)
        row("read OBJ, 999698 triangles", timings_ms(lambda: read_obj(big), 3), 1000)
    print()


_PEAK = """
import resource, sys, time
from pathlib import Path
from app.core.lesson import load_lesson
from app.core.model import Camera, Light, Object, Scene
from app.cpu.pipeline import CpuRenderer
what, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
if what == "lesson":
    scene = load_lesson(Path(sys.argv[4])).scene
else:
    scene = Scene(camera=Camera(eye=(0.0, 0.0, 3.0)), lights=(Light(),), objects=(
        Object(mesh="plane", mesh_params=(("divisions", 1414),), rotate=(90.0, 0.0, 0.0)),))
t0 = time.perf_counter()
CpuRenderer().render(scene, (w, h))
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024
print(f"{time.perf_counter() - t0:.1f} {peak}")
"""


def memory_cases() -> None:
    print("peak memory of one cpu render in a fresh process")
    lesson = ROOT / "lessons" / "02-itzaldura-ereduak.toml"
    for label, args in (("lesson 02 at 8192x8192", ["lesson", "8192", "8192", str(lesson)]),
                        ("plane of 3 998 792 triangles at 128x128", ["mesh", "128", "128"])):
        out = subprocess.run([sys.executable, "-c", _PEAK, *args], capture_output=True,
                             text=True, cwd=ROOT, check=True)
        seconds, mb = out.stdout.split()
        print(f"{label:44s} {float(seconds):7.1f} s {int(mb):7d} MB")
    print()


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
    ap.add_argument("--memory", action="store_true", help="also the peak-memory cases (slow)")
    args = ap.parse_args()
    size = tuple(int(v) for v in args.size.split("x"))
    issue_cases(args.repeats)
    if args.memory:
        memory_cases()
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
