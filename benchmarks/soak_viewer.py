"""The viewer's memory over a long session of edits: does it stay flat?

    .venv/bin/python benchmarks/soak_viewer.py [--frames 20000] [--every 1000]
                                               [--panels formula,inspector,glcode]
                                               [--burst 30 --pause 30] [--close formula]

A headless 1280x720 viewer goes through `--frames` frames of random edits as a lecturer's
slider dragging makes them: `--burst` frames in a row with one edit each (a light's
ambient, diffuse or position, a material's colours and shininess, blending on and off,
the fog's mode and density), then `--pause` frames without (0: an edit every frame), and
a lesson change every 300 frames, after a first visit of every lesson (--no-tour: without);
the formula, inspector and GL code panels open (and
every panel the lesson opens), the pointer over the gpu view so that the inspector and
the formula show a pixel's numbers. Printed every `--every` frames: the process's
resident memory (RSS, from /proc/self/statm) as sampled, and settled (once the workers have
finished the frame's renders and the heap is trimmed, as the viewer does every 5 s: what it
keeps, without a render's temporaries in flight), Python's own allocations (tracemalloc),
how many formulas have been typeset, how many textures were made for them (the others
reused from a pool) and how many it keeps
(a bounded cache: app/ui/tex_images.py), and how many textures imgui holds (its font atlas
and imgui_md's for the lesson texts' formulas, which it keeps for good). At the end: RSS
after the warm-up (the first 10 % of the frames) against the last sample and the peak, both
ways.
"""

from __future__ import annotations

import argparse
import os
import random
import sys
import time
import tracemalloc
from dataclasses import replace
from pathlib import Path

from app.ui.app import wait_cpu

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def random_edit(scene, rng: random.Random):
    from app.core.model import Blend, Fog  # noqa: PLC0415

    kind = rng.choice(("light", "light", "material", "material", "blend", "fog"))
    if kind == "light" and scene.lights:
        i = rng.randrange(len(scene.lights))
        light = scene.lights[i]
        field = rng.choice(("ambient", "diffuse", "position"))
        if field == "position":
            value = tuple(round(rng.uniform(-3, 3), 3) for _ in range(3))
        else:
            value = tuple(round(rng.uniform(0, 1), 3) for _ in range(3)) + (1.0,)
        lights = list(scene.lights)
        lights[i] = replace(light, **{field: value})
        return replace(scene, lights=tuple(lights))
    if kind == "material" and scene.objects:
        i = rng.randrange(len(scene.objects))
        o = scene.objects[i]
        m = o.material
        field = rng.choice(("ambient", "diffuse", "specular", "shininess"))
        if field == "shininess":
            m = replace(m, shininess=round(rng.uniform(1, 128), 2))
        else:
            m = replace(m, **{field: tuple(round(rng.uniform(0, 1), 3) for _ in range(3))
                              + (1.0,)})
        objects = list(scene.objects)
        objects[i] = replace(o, material=m)
        return replace(scene, objects=tuple(objects))
    if kind == "blend" and scene.objects:
        i = rng.randrange(len(scene.objects))
        o = scene.objects[i]
        blend = None if o.blend is not None else Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")
        objects = list(scene.objects)
        objects[i] = replace(o, blend=blend, color=(*o.color[:3], round(rng.uniform(0.2, 1), 2)))
        return replace(scene, objects=tuple(objects))
    mode = rng.choice(("linear", "exp", "exp2", None))
    if mode is None:
        return replace(scene, fog=None)
    return replace(scene, fog=Fog(mode=mode, density=round(rng.uniform(0.01, 0.5), 3),
                                  start=1.0, end=round(rng.uniform(3, 12), 2),
                                  color=(0.5, 0.5, 0.55, 1.0)))  # (lesson files check fog)


def settled_rss_mb(app) -> float:
    """RSS once the workers have finished the renders this frame asked for and the heap has
    been trimmed, as app/ui/heap.py does every 5 s: what the viewer keeps, without the numpy
    temporaries of a render in flight (they swing a sample by +-15 MB)."""
    wait_cpu(app, 30)
    end = time.perf_counter() + 30
    while not (app.views.exercise.idle and app.views.coarse.worker.idle) \
            and time.perf_counter() < end:
        app.step()
        time.sleep(0.005)
    app.heap.now()
    return rss_mb()


def textures(app) -> int:
    """The textures imgui knows: its font atlas, and one for each formula imgui_md has
    typeset in a lesson text (it never releases those; the formula panel's are ours)."""
    app.imgui.set_current_context(app.gui.imgui_ctx)
    return len(app.imgui.get_platform_io().textures)


def kept_mb(app) -> tuple[int, float]:
    """The gpu programs compiled and kept (llvmpipe's JIT code lives in this process's
    memory), and the MB of formula textures kept and pooled (app/ui/tex_images.py)."""
    programs = len(app.views.gpu.renderer.programs)
    images = app.md.images
    if images is None:
        return programs, 0.0
    return programs, (images.nbytes + images.pooled_nbytes) / 2**20


def atlas(app) -> str:
    """The font atlas's size: imgui bakes glyphs at each size drawn, on demand."""
    app.imgui.set_current_context(app.gui.imgui_ctx)
    tex = app.imgui.get_io().fonts.tex_data
    return f"{tex.width}x{tex.height}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=20000)
    parser.add_argument("--every", type=int, default=1000)
    parser.add_argument("--panels", default="formula,inspector,glcode")
    parser.add_argument("--close", default="", help="panels kept closed, comma separated")
    parser.add_argument("--burst", type=int, default=30,
                        help="frames of edits in a row (a slider dragged)...")
    parser.add_argument("--pause", type=int, default=30,
                        help="...then frames without (the lecturer explains); 0: edit always")
    parser.add_argument("--no-tour", action="store_true",
                        help="no first visit of every lesson before the frames are counted")
    parser.add_argument("--no-lessons", action="store_true",
                        help="stay on the first lesson (no lesson changes)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)

    import pyglet  # noqa: PLC0415

    pyglet.options["headless"] = True
    from app.ui.app import ViewerApp  # noqa: PLC0415  (after pyglet's headless choice)

    app = ViewerApp(None, headless=True, size=(1280, 720), fixed=False)
    rng = random.Random(args.seed)
    panels = {p for p in args.panels.split(",") if p}
    closed = {p for p in args.close.split(",") if p}
    tour = 0.0
    if not args.no_tour:
        # Each lesson's meshes, gpu programs and OBJ files are kept once seen (bounded by
        # the lessons): visit every lesson once first, so that the frames below measure what
        # a session of edits adds, not the deck being seen for the first time.
        start = time.perf_counter()
        for index in range(len(app.session.deck)):
            app.do("goto", index)
            app.ui.open_panels |= panels
            for _ in range(5):
                app.session.scene = random_edit(app.session.scene, rng)
                app.step(force=True)
            wait_cpu(app, 30)
        app.session.forget()
        tour = time.perf_counter() - start
        print(f"(every lesson visited once first: {tour:.0f} s, RSS {rss_mb():.0f} MB)")
    tracemalloc.start()
    print(f"{'frame':>7} {'RSS MB':>8} {'settled':>8} {'python MB':>10} {'typeset':>8} "
          f"{'made':>6} {'kept':>5} {'tex MB':>6} {'progs':>5} {'imgui tex':>9} {'atlas':>9} "
          f"{'lesson':>22}")
    samples = []
    t0 = time.perf_counter()
    for n in range(1, args.frames + 1):
        if n % 300 == 1 and not args.no_lessons:
            app.do("goto", rng.randrange(len(app.session.deck)))
        app.ui.open_panels |= panels
        app.ui.open_panels -= closed
        if args.pause == 0 or (n - 1) % (args.burst + args.pause) < args.burst:
            app.session.scene = random_edit(app.session.scene, rng)
        if "view.gpu" in app.widgets.rects:  # the pointer over the gpu view: a pixel's terms
            x0, y0, x1, y1 = app.widgets.rects["view.gpu"]
            x = rng.uniform(x0 + 1, x1 - 1)
            y = app.window.height - rng.uniform(y0 + 1, y1 - 1)
            app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
        app.step(force=True)
        if n % args.every == 0 or n == args.frames:
            raw = rss_mb()
            samples.append((n, raw, settled_rss_mb(app)))
            current, _ = tracemalloc.get_traced_memory()
            slug = app.session.lesson.slug if app.session.lesson else "-"
            programs, tex_mb = kept_mb(app)
            images = app.md.images
            typeset, made, kept = ((images.typeset, images.made, len(images))
                                   if images is not None else (0, 0, 0))
            print(f"{n:7d} {raw:8.1f} {samples[-1][2]:8.1f} {current / 2**20:10.1f} "
                  f"{typeset:8d} {made:6d} {kept:5d} {tex_mb:6.1f} {programs:5d} "
                  f"{textures(app):9d} {atlas(app):>9} "
                  f"{slug:>22}",
                  flush=True)
    seconds = time.perf_counter() - t0
    trims = sorted(app.heap.seconds)
    app.close()
    warm = [s for s in samples if s[0] >= args.frames * 0.1] or samples
    print(f"\n{args.frames} frames in {seconds:.0f} s ({seconds / args.frames * 1000:.1f} ms "
          f"a frame)")
    for column, what in ((1, "RSS as sampled"), (2, "RSS settled")):
        base, last = warm[0][column], samples[-1][column]
        peak = max(s[column] for s in warm)
        print(f"{what}: after warm-up {base:.0f} MB, last {last:.0f} MB "
              f"({(last - base) / base * 100:+.1f} %), peak {peak:.0f} MB "
              f"({(peak - base) / base * 100:+.1f} %); target: within 10 %")
    if trims:
        print(f"malloc_trim (app/ui/heap.py): the last {len(trims)} took "
              f"{trims[len(trims) // 2] * 1000:.1f} ms median, {trims[-1] * 1000:.1f} ms at most")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
