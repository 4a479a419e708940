"""The viewer's frame time and how soon the cpu view catches up with an edit.

    .venv/bin/python benchmarks/bench_viewer.py [--frames N] [--trials N] [--lesson 02]
                                                [--panels stats,-inspector]
                                                [--size 1920x1080] [--presentation]
                                                [--both]

`--both`: the run as asked, then the same at 1920x1080 in presentation mode (a
full-screen window on a 1080p projector; a headless window has no screen to fill, so
fullscreen is measured as a window of the screen's size) in a process of its own.
`--x11` runs a real X window on $DISPLAY instead of a headless one (`--fullscreen`: F11):

    Xvfb :99 -screen 0 1920x1080x24 &
    DISPLAY=:99 .venv/bin/python benchmarks/bench_viewer.py --x11 --fullscreen \
        --size 1920x1080 --presentation
Memory over a long session: benchmarks/soak_viewer.py.

A headless window of 1280x720 (--size) with the gpu, cpu and difference views on the sphere lesson
(02-itzaldura-ereduak), panels as the lesson opens them. Each frame is `ViewerApp.step()`
(events, GUI, gpu view, imgui drawing, flip, the headless ctx.finish()), timed with
perf_counter, then the rest of the 1/60 s waited as `ViewerApp.run` does; medians after
warm-up frames (TECH-NOTES: GL timer queries are useless on llvmpipe). Measured:

  idle step         nothing changes: the viewer skips the frame (no redraw, no flip)
  full redraw       the same frame forced: the UI and the views drawn again as they are
  drag frame        a light slider moves every frame: the gpu view redraws each frame
                    while the cpu reference renders the newest value on its thread
  slider -> cpu     from the frame that changes a light until the frame that shows the
                    cpu view (and the difference) current for it
  camera -> cpu     the same for an orbit step, which redoes the cpu's geometry pass
  orbit -> coarse   a drag on the cpu view (real mouse events): from the frame that gets
                    the move until the frame that shows the cpu view's coarse
                    (quarter-resolution) image of the moved camera
  open -> exercise  (a lesson with an exercise) from opening the lesson until the lesson
                    panel shows the error against the target: the target's render, then the
                    attempt's, on the exercise thread
  slider -> exercise  from a light change until the panel shows the error for it

`--overlays` adds interleaved rounds (overlays off, then the lights' glyphs and the
wireframe on over the gpu and cpu views, `--rounds` times): the drag frame and the forced
redraw with and without them, medians of each, in one process (a ratio survives a shared
machine's load; absolute numbers do not).

`--panels` opens more panels than the lesson does, or closes one (`-name`): e.g.
`stats,-inspector` shows the statistics panel (its live error and frame-time plot) in a
column of its own, not as a hidden tab, to measure what it costs each frame.

`--accuracy` measures the accuracy panel (issue 25) instead: the panel open in a column of
its own, rounds each of which moves the camera (a new scene: a new run) and then draws
frames that switch the shading model each frame (the gpu view and the cpu view redraw, the
run goes on: the model is not part of what a run depends on), interleaved:

  run in flight     frames while the panel's run measures in its worker process
  run done          the same frames once it has finished (the panel shows its points)
  panel closed      the same frames with the panel closed (no run at all)
  first plot        from the camera move to the panel's first point (the DEBOUNCE rest
                    included; the first round also starts the worker process)

Targets on the 2-core machine: <= 16 ms per frame for the UI and gpu view; the cpu view
current within 100 ms of a slider change; its coarse image within 50 ms of a camera move;
with --accuracy, the frames in flight as fast as the others (the worker runs at SCHED_IDLE).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

from app.ui.app import wait_cpu, wait_for_work

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def ms(x: float) -> str:
    return f"{x * 1000:7.1f} ms"


def frame(app, force: bool = False) -> float:
    """One step as `ViewerApp.run` makes it, timed with the gpu work finished (a headless
    step finishes its frame after the flip, as a window's swap waits for it); then the
    rest of the 1/60 s, as `run` waits it (the cpu reference's thread runs meanwhile; a
    worker's finished render ends the wait, as in `run`)."""
    t0 = time.perf_counter()
    app.views.ready.clear()
    app.step(force=force)
    seconds = time.perf_counter() - t0
    wait_for_work(app, 1.0 / 60.0 - seconds)
    return seconds


def pct(values, q: float) -> float:
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def orbit_latencies(app, trials: int, settle) -> tuple[list[float], list[float]]:
    """Each trial: the camera at rest and the cpu view full, the mouse pressed on the cpu
    view, one drag event; the time until the frame that shows the coarse image of the
    camera it moved to. Also each coarse render's own time (on its worker)."""
    from pyglet.window import mouse  # noqa: PLC0415

    vs = app.views
    latencies, renders = [], []
    for _ in range(trials):
        settle()
        x0, y0, x1, y1 = app.widgets.rects["view.cpu"]
        x, y = (x0 + x1) / 2, app.window.height - (y0 + y1) / 2
        app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
        frame(app)
        app.window.dispatch_event("on_mouse_press", x, y, mouse.LEFT, 0)
        frame(app)
        frame(app)
        before = app.session.scene
        t0 = time.perf_counter()
        app.window.dispatch_event("on_mouse_drag", x + 6, y, 6, 0, mouse.LEFT, 0)
        while time.perf_counter() - t0 < 5.0:
            frame(app)
            c = vs.coarse.shown
            if vs.cpu_coarse and app.session.scene is not before and c.scene is app.session.scene:
                break
        else:
            raise RuntimeError("no coarse cpu image within 5 s of a camera move")
        latencies.append(time.perf_counter() - t0)
        renders.append(vs.coarse.shown.frame.seconds)
        app.window.dispatch_event("on_mouse_release", x + 6, y, mouse.LEFT, 0)
        frame(app)
    return latencies, renders


def overlay_rounds(app, frames: int, rounds: int) -> dict:
    """Drag frames (a light's colour moving: the glyphs follow the light) and forced
    redraws, `rounds` times overlays off then on, `frames` of each."""
    ui = app.ui
    bare = {v: set(s) for v, s in ui.overlays.items()}
    shown = dict(bare, gpu={"lights", "wire"}, cpu={"lights", "wire"})
    out = {(n, on): [] for n in ("drag frame", "full redraw") for on in (False, True)}
    base = app.session.scene
    light = base.lights[0]
    k = 0
    for _ in range(rounds):
        for on in (False, True):
            ui.overlays = {v: set(s) for v, s in (shown if on else bare).items()}
            for _ in range(3):  # the layer drawn once, the frame settled
                frame(app, force=True)
            for _ in range(frames):
                k += 1
                g = 0.5 + 0.5 * ((k % 50) / 50)
                app.session.scene = replace(base, lights=(replace(
                    light, diffuse=(g, g, g, 1.0)), *base.lights[1:]))
                out["drag frame", on].append(frame(app))
            out["full redraw", on] += [frame(app, force=True) for _ in range(frames)]
    ui.overlays = bare
    app.session.scene = base
    return out


def print_rounds(rounds: dict) -> None:
    print()
    print("interleaved rounds (same process): overlays off / lights' glyphs + wireframe on")
    print(f"{'':28s}{'median':>10s}{'p90':>10s}{'max':>10s}")
    for name in ("drag frame", "full redraw"):
        off, on = rounds[name, False], rounds[name, True]
        print(f"{name + ', off':28s}{ms(statistics.median(off)):>10s}"
              f"{ms(pct(off, 0.9)):>10s}{ms(max(off)):>10s}")
        print(f"{name + ', on':28s}{ms(statistics.median(on)):>10s}"
              f"{ms(pct(on, 0.9)):>10s}{ms(max(on)):>10s}"
              f"   on/off {statistics.median(on) / statistics.median(off):.2f}")


def accuracy_rounds(app, rounds: int, frames: int) -> dict[str, list[float]]:
    """The --accuracy measurement: per round a new camera, `frames` frames while the run is
    in flight (every other one switches the shading model, the others are forced redraws of
    the same scene), then as many once the run is done, and as many with the panel closed."""
    from app.ui.views import orbit  # noqa: PLC0415  (after pyglet's headless choice)

    models = ("flat", "gouraud", "phong")
    out: dict[str, list[float]] = {f"{kind} {when}": [] for kind in ("switch", "redraw", "cpu")
                                   for when in ("in flight", "done", "closed")}
    out.update({"first plot": [], "run": [], "points in flight": []})

    def one(k: int, when: str) -> None:
        c0 = time.thread_time()  # the UI thread's own CPU time: what load does not inflate
        if k % 2 == 0:
            s = app.session.scene
            app.session.scene = replace(s, shading=replace(s.shading, model=models[k // 2 % 3]))
            out[f"switch {when}"].append(frame(app))
        else:
            out[f"redraw {when}"].append(frame(app, force=True))
        out[f"cpu {when}"].append(time.thread_time() - c0)

    def status():
        return app.accuracy_status

    app.ui.open_panels.discard("inspector")  # lesson, formula, accuracy: a column each
    for r in range(rounds):
        app.ui.open_panels.add("accuracy")
        s = app.session.scene
        app.session.scene = replace(s, camera=orbit(s.camera, 9.0, 0.0))
        t0 = time.perf_counter()
        frame(app)
        while status() is None or status().done < 3:  # its own column: no new work below
            frame(app)
            if time.perf_counter() - t0 > 120:
                raise RuntimeError("no accuracy point within 120 s")
        wait_cpu(app, 30)  # the cpu view has caught up with the camera in both phases
        start_done = status().done
        k = 0
        while k < frames and status().state in ("measuring", "reference"):
            one(k, "in flight")
            k += 1
        out["points in flight"].append(status().done - start_done)
        while status().state != "done":
            frame(app)
            if time.perf_counter() - t0 > 600:
                raise RuntimeError("the accuracy run did not end within 600 s")
        out["first plot"].append(status().first_plot_s)
        out["run"].append(time.perf_counter() - t0)
        for j in range(k):
            one(j, "done")
        app.ui.open_panels.discard("accuracy")
        for j in range(k):
            one(j, "closed")
        print(f"round {r + 1}: {k} frames in flight ({out['points in flight'][-1]} points "
              f"came meanwhile), first plot {ms(out['first plot'][-1])}, run "
              f"{out['run'][-1]:.1f} s", flush=True)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--trials", type=int, default=15)
    parser.add_argument("--lesson", default="02")
    parser.add_argument("--panels", default="",
                        help="panels to open (name) or close (-name), comma separated")
    parser.add_argument("--size", default="1280x720", help="the window, WIDTHxHEIGHT")
    parser.add_argument("--presentation", action="store_true",
                        help="presentation mode (F5): large fonts, the views large")
    parser.add_argument("--x11", action="store_true",
                        help="a real X window on $DISPLAY (e.g. Xvfb -screen 0 1920x1080x24), "
                             "not a headless one: its swap copies the frame to the screen")
    parser.add_argument("--fullscreen", action="store_true",
                        help="with --x11: F11, the window fills the screen")
    parser.add_argument("--overlays", action="store_true",
                        help="also: drag frames and redraws with the lights' glyphs and the "
                             "wireframe on, interleaved with rounds without them")
    parser.add_argument("--rounds", type=int, default=6, help="with --overlays")
    parser.add_argument("--lesson-size", action="store_true",
                        help="render the views at the lesson's size, not at screen "
                             "resolution (presentation's default)")
    parser.add_argument("--overlays-only", action="store_true",
                        help="with --overlays: only the interleaved rounds (no latencies)")
    parser.add_argument("--accuracy", type=int, metavar="ROUNDS", default=0,
                        help="measure the accuracy panel instead (see above): ROUNDS rounds")
    parser.add_argument("--accuracy-priority", choices=("idle", "normal"), default="idle",
                        help="with --accuracy: the viewer's worker (idle priority, a point "
                             "asked for only between frames) or a naive one (normal priority, "
                             "measuring whatever the frames do), to see what the first spares")
    parser.add_argument("--both", action="store_true",
                        help="this run, then 1920x1080 in presentation mode in a process of "
                             "its own (one headless viewer per process)")
    args = parser.parse_args(argv)
    if args.both:
        import subprocess  # noqa: PLC0415

        rest = [a for a in (argv if argv is not None else sys.argv[1:]) if a != "--both"]
        code = main(rest)
        print("\n--- 1920x1080, presentation (a full-screen window on a 1080p projector)")
        return code or subprocess.call([sys.executable, __file__, *rest, "--size",
                                        "1920x1080", "--presentation"])
    size = tuple(int(v) for v in args.size.lower().split("x"))
    if args.accuracy_priority == "normal":  # read by the worker process when it starts
        os.environ["ARGITASUNA_ACCURACY_PRIORITY"] = "normal"

    from app.cli import resolve_lesson  # noqa: PLC0415
    from app.ui.app import ViewerApp  # noqa: PLC0415  (after pyglet's headless choice)
    from app.ui.views import orbit  # noqa: PLC0415

    app = ViewerApp(str(resolve_lesson(args.lesson)), headless=not args.x11, size=size,
                    fixed=False, presentation=args.presentation)
    if args.accuracy_priority == "normal":
        app.accuracy.quiet = 0.0  # the naive worker: no wait for a pause between frames
    if args.x11 and args.fullscreen:
        app.do("fullscreen")
        for _ in range(20):
            frame(app)
    app.ui.views.update(gpu=True, cpu=True, diff=True, fixed=False)
    if args.lesson_size:
        app.ui.screen_res = False
    for name in filter(None, args.panels.split(",")):
        if name.startswith("-"):
            app.ui.open_panels.discard(name[1:])
        else:
            app.ui.open_panels.add(name)
    exercise = getattr(app, "exercise_status", None)
    open_to_exercise = None
    if exercise is not None and exercise() is not None:
        t0 = time.perf_counter()
        while exercise().computing and time.perf_counter() - t0 < 30:
            frame(app)
        open_to_exercise = time.perf_counter() - t0
    try:
        for _ in range(10):
            frame(app)
        assert wait_cpu(app, 30), "the cpu view never became current"
        w, h = app.render_size
        mode = (", presentation" if args.presentation else "") + (
            ", X window" + (" fullscreen" if app.window.fullscreen else "") if args.x11
            else ", headless")
        size = tuple(app.window.get_size())
        print(f"lesson {app.session.lesson.slug}, window {size[0]}x{size[1]}{mode}, views "
              f"gpu+cpu+diff at {w}x{h}, {app.views.gl_renderer()}")
        from app.ui.state import INFO_PANELS  # noqa: PLC0415

        # the first two info panels have columns, the rest share tabs (the first one shown)
        info = [n for n in INFO_PANELS if n in app.ui.open_panels]
        drawn = "stats" in info and info.index("stats") <= 2
        print("panels: " + ", ".join(sorted(app.ui.open_panels))
              + ("" if "stats" not in app.ui.open_panels else
                 f" (statistics panel {'drawn' if drawn else 'a hidden tab'})"))

        if args.overlays_only:
            rounds = overlay_rounds(app, args.frames // 2, args.rounds)
            print_rounds(rounds)
            return 0
        if args.accuracy:
            acc = accuracy_rounds(app, args.accuracy, args.frames)
            print(f"\naccuracy worker priority: {args.accuracy_priority}")
            print(f"{'':30s}{'median':>10s}{'p90':>10s}{'max':>10s}{'frames':>8s}")
            for kind in ("switch", "redraw", "cpu"):
                for when in ("in flight", "done", "closed"):
                    xs = acc[f"{kind} {when}"]
                    what = "UI thread CPU" if kind == "cpu" else kind
                    name = (f"{what}, run {when}" if when != "closed" else
                            f"{what}, panel closed")
                    print(f"{name:30s}{ms(statistics.median(xs)):>10s}"
                          f"{ms(pct(xs, 0.9)):>10s}{ms(max(xs)):>10s}{len(xs):8d}")
            first = acc["first plot"]
            print(f"{'first plot (round 1)':30s}{ms(first[0]):>10s}")
            if len(first) > 1:
                print(f"{'first plot (later rounds)':30s}"
                      f"{ms(statistics.median(first[1:])):>10s}"
                      f"{ms(pct(first[1:], 0.9)):>10s}{ms(max(first[1:])):>10s}")
            print(f"{'whole run (median)':30s}{statistics.median(acc['run']) * 1000:7.0f} ms")
            print(f"points measured during the in-flight frames: {sum(acc['points in flight'])}")
            for kind in ("switch", "redraw", "cpu"):
                ratio = (statistics.median(acc[f"{kind} in flight"])
                         / statistics.median(acc[f"{kind} done"]))
                print(f"{kind}: frame in flight / frame done (medians) {ratio:.2f}")
            inflight = statistics.median(acc["switch in flight"])
            print(f"target frame <= 16 ms while a run is in flight: "
                  f"{'met' if inflight <= 0.016 else 'NOT met'} ({ms(inflight).strip()})")
            return 0

        # Idle: nothing changes; the viewer skips such frames, so also force full redraws
        idle = [frame(app) for _ in range(args.frames)]
        redraw = [frame(app, force=True) for _ in range(args.frames)]

        # A light slider dragged: a new diffuse colour every frame
        base = app.session.scene
        light = base.lights[0]
        drag = []
        for k in range(args.frames):
            g = 0.5 + 0.5 * ((k % 50) / 50)
            app.session.scene = (replace(base, lights=(replace(light, diffuse=(g, g, g, 1.0)),
                                                *base.lights[1:])))
            drag.append(frame(app))
        gpu_draw = app.views.gpu.renderer.time_frame(app.session.scene, app.render_size, repeats=30)
        wait_cpu(app, 30)

        # From a slider change to the cpu view being current
        def settle() -> None:
            """The cpu view current and the exercise's judge idle: each trial on its own."""
            wait_cpu(app, 30)
            checker = getattr(app, "exercise", None)
            while checker is not None and not checker.idle:
                frame(app)

        def latency(change) -> float:
            settle()
            app.session.scene = change(app.session.scene)
            t0 = time.perf_counter()
            while True:
                frame(app)
                now = (app.session.scene, app.render_size)
                if app.views.cpu.current(*now) and app.views.diff_current(*now):
                    return time.perf_counter() - t0

        slider = [latency(lambda s, k=k: replace(s, lights=(replace(
            s.lights[0], diffuse=(0.3 + 0.04 * k, 0.8, 0.8, 1.0)), *s.lights[1:])))
                  for k in range(args.trials)]
        camera = [latency(lambda s: replace(s, camera=orbit(s.camera, 3.0, 0.0)))
                  for _ in range(args.trials)]
        orbit_coarse, coarse_render = orbit_latencies(app, args.trials, settle)
        judged = []
        if open_to_exercise is not None:
            for k in range(args.trials):
                settle()
                s = app.session.scene
                app.session.scene = (replace(s, lights=(replace(
                    s.lights[0], diffuse=(0.3 + 0.04 * k, 0.8, 0.8, 1.0)), *s.lights[1:])))
                t0 = time.perf_counter()
                frame(app)
                while exercise().computing:
                    frame(app)
                judged.append(time.perf_counter() - t0)
        cpu_shade = app.views.cpu.shown.frame.seconds
        rounds = overlay_rounds(app, args.frames // 2, args.rounds) if args.overlays else None
    finally:
        app.close()

    print()
    print(f"{'':28s}{'median':>10s}{'p90':>10s}{'max':>10s}")
    for name, xs in (("idle step (frame skipped)", idle), ("full redraw, nothing new", redraw),
                     ("drag frame (gpu redraws)", drag),
                     ("slider -> cpu current", slider), ("camera -> cpu current", camera)):
        print(f"{name:28s}{ms(statistics.median(xs)):>10s}{ms(pct(xs, 0.9)):>10s}"
              f"{ms(max(xs)):>10s}")
    if judged:
        print(f"{'slider -> exercise error':28s}{ms(statistics.median(judged)):>10s}"
              f"{ms(pct(judged, 0.9)):>10s}{ms(max(judged)):>10s}")
        print(f"{'open -> exercise error':28s}{ms(open_to_exercise):>10s}")
    print(f"{'orbit -> coarse cpu shown':28s}{ms(statistics.median(orbit_coarse)):>10s}"
          f"{ms(pct(orbit_coarse, 0.9)):>10s}{ms(max(orbit_coarse)):>10s}")
    print(f"{'coarse cpu render (worker)':28s}{ms(statistics.median(coarse_render)):>10s}")
    print(f"{'gpu view draw alone':28s}{ms(gpu_draw):>10s}")
    print(f"{'cpu render (last, worker)':28s}{ms(cpu_shade):>10s}")
    if rounds is not None:
        print_rounds(rounds)
    ok_frame = statistics.median(drag) <= 0.016
    ok_cpu = statistics.median(slider) <= 0.100
    print()
    ok_orbit = statistics.median(orbit_coarse) <= 0.050
    print(f"target: frame <= 16 ms while dragging: {'met' if ok_frame else 'NOT met'}; "
          f"cpu current <= 100 ms after a slider change: {'met' if ok_cpu else 'NOT met'}; "
          f"coarse cpu <= 50 ms after a camera move: {'met' if ok_orbit else 'NOT met'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
