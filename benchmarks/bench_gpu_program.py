"""The project's gpu programs against a minimal hand-written one (a benchmark that prints numbers).

    .venv/bin/python benchmarks/bench_gpu_program.py [--part program|frame|both] [--frames N]
                                                     [--size WxH] [--no-fixed]

One run, one context kind (EGL, here Mesa llvmpipe), the same mesh for every program: an
icosphere of 20 480 triangles (10 242 vertices, indexed). Two parts:

The frame (issue 26): GpuRenderer's whole frame (time_frame's body: `_draw` + finish, the
same scene each frame) against clear + draw + finish of a minimal program that computes
what this scene needs and nothing else: one point light with linear attenuation 0.1 written
into its fragment shader as `1/(1 + 0.1 r)`, an infinite viewer, Blinn with m = 51.2 (gold),
a_glob; its uniforms set once. At 16x16 the difference is the cost per frame before any
pixel (target: within 0.5 ms); at 512 and 1024 the ratio is the cost per fragment (target:
<= 1.1). Also shown: the minimal program with the attenuation as uniforms (what a program a
slider can move needs), and at 16x16 the project's frame when the camera moves every frame
(an orbit: the matrices and the eye-space lights made again). Interleaved frame by frame;
the targets are judged on the process's CPU time (see below).

The program (issue 13), at --size (512x512): one point light, Blinn, no attenuation.

- minimal: a hand-written moderngl program, per-pixel Blinn-Phong with one point light as
  plain uniforms: what a student would write first. It computes GL's equation for this scene
  (a_glob m_amb + m_amb s_amb + (n.l) m_diff s_diff + f (n.h)^m m_spec s_spec, infinite viewer),
  so its image is the project's Phong image; the script checks that before timing.
- project phong / gouraud: GpuRenderer.time_frame on the same scene (its specialized program,
  uniform blocks, the per-frame uploads: what the viewer pays per frame).
- Mesa's fixed function (app/fixed, GL_SMOOTH: Gouraud) on the same scene, for scale.
- project Phong two-sided (GL_LIGHT_MODEL_TWO_SIDE, the back material on back faces; the
  sphere shows none): what choosing the side per fragment costs.
- "program only": the minimal and the project's Phong program drawn again with the uniforms
  they already have (clear + draw + finish, no Python per frame): the shaders alone.

Each frame is timed around clear + draw + ctx.finish(), after warm-up (TECH-NOTES: GL timer
queries are useless on llvmpipe), by the wall clock and by the process's CPU time (llvmpipe's
threads included; on a machine shared with other work the CPU time is the steadier of the
two). The programs take turns frame by frame, in a shuffled order each turn, so a busy
neighbour slows all of them alike; medians over N frames each are printed, and the
quartiles of the wall time. ("program only: Phong" draws with the uniform blocks the last
project frame left bound: the Phong and the Gouraud scene upload the same ones.)
Target (issue 13): project Phong <= 1.1x minimal.
"""

from __future__ import annotations

import argparse
import math
import random
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from app.core.features import Features  # noqa: E402
from app.core.materials import classic_materials  # noqa: E402
from app.core.mesh import build_mesh  # noqa: E402
from app.core.model import (  # noqa: E402
    Camera,
    Light,
    LightModel,
    Material,
    Object,
    Scene,
    Shading,
)
from app.core.spaces import (  # noqa: E402
    clip_from_view,
    normal_matrix,
    view_from_world,
    world_from_object,
)
from app.fixed.renderer import FixedRenderer  # noqa: E402
from app.gpu.renderer import GpuRenderer, _mesh_key  # noqa: E402

MESH = ("icosphere", (("subdivisions", 5),))  # 20 * 4^5 = 20 480 triangles

MINIMAL_VS = """
#version 330 core
uniform mat4 u_mvp;
uniform mat4 u_mv;
uniform mat3 u_nm;
in vec3 in_position;
in vec3 in_normal;
out vec3 v_p;
out vec3 v_n;
void main() {
    v_p = (u_mv * vec4(in_position, 1.0)).xyz;
    v_n = u_nm * in_normal;
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
"""

MINIMAL_FS = """
#version 330 core
uniform vec3 u_light_pos;      // eye space
uniform vec3 u_ambient;        // a_glob m_amb + m_amb s_amb
uniform vec3 u_diffuse;        // m_diff s_diff
uniform vec3 u_specular;       // m_spec s_spec
uniform float u_shininess;
in vec3 v_p;
in vec3 v_n;
out vec4 f_color;
void main() {
    vec3 n = normalize(v_n);
    vec3 l = normalize(u_light_pos - v_p);
    vec3 v = vec3(0.0, 0.0, 1.0);
    float nl = dot(n, l);
    vec3 h = normalize(l + v);
    float spec = nl > 0.0 ? pow(max(dot(n, h), 0.0), u_shininess) : 0.0;
    vec3 c = u_ambient + max(nl, 0.0) * u_diffuse + spec * u_specular;
    f_color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
"""


def scene(model: str, two_side: bool = False) -> Scene:
    material = Material(ambient=(0.2, 0.1, 0.05, 1.0), diffuse=(0.8, 0.5, 0.2, 1.0),
                        specular=(0.9, 0.9, 0.9, 1.0), shininess=32.0)
    light = Light(type="point", position=(2.0, 3.0, 4.0), ambient=(0.1, 0.1, 0.1, 1.0))
    return Scene(camera=Camera(eye=(0.0, 0.0, 3.2)), shading=Shading(model=model),
                 light_model=LightModel(two_side=two_side), lights=(light,),
                 objects=(Object(mesh=MESH[0], mesh_params=MESH[1], material=material),),
                 background=(0.1, 0.1, 0.1, 1.0))


class Minimal:
    """The hand-written program, its mesh and its framebuffer, in the renderer's context."""

    def __init__(self, ctx, s: Scene, size: tuple[int, int]):
        self.ctx, self.scene = ctx, s
        mesh = build_mesh(*MESH)
        self.program = ctx.program(vertex_shader=MINIMAL_VS, fragment_shader=MINIMAL_FS)
        vbo = ctx.buffer(np.concatenate([mesh.positions, mesh.normals], axis=1)
                         .astype("f4").tobytes())
        ibo = ctx.buffer(np.ascontiguousarray(mesh.triangles, dtype="i4").tobytes())
        self.vao = ctx.vertex_array(self.program, [(vbo, "3f 3f", "in_position", "in_normal")],
                                    index_buffer=ibo, index_element_size=4)
        self.fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer(size, 4)],
                                   depth_attachment=ctx.depth_renderbuffer(size))
        self.size = size

    def draw(self) -> None:
        ctx, s, p = self.ctx, self.scene, self.program
        obj, light = s.objects[0], s.lights[0]
        m = obj.material
        view = view_from_world(s.camera)
        mv = view @ world_from_object(obj)
        mvp = clip_from_view(s.camera, self.size[0] / self.size[1]) @ mv
        p["u_mvp"].write(mvp.T.astype("f4").tobytes())
        p["u_mv"].write(mv.T.astype("f4").tobytes())
        p["u_nm"].write(normal_matrix(mv).T.astype("f4").tobytes())
        p["u_light_pos"].value = tuple((view @ np.array([*light.position, 1.0]))[:3])
        amb = (np.array(s.light_model.ambient[:3]) + np.array(light.ambient[:3])) \
            * np.array(m.ambient[:3])
        p["u_ambient"].value = tuple(amb)
        p["u_diffuse"].value = tuple(np.array(m.diffuse[:3]) * np.array(light.diffuse[:3]))
        p["u_specular"].value = tuple(np.array(m.specular[:3]) * np.array(light.specular[:3]))
        p["u_shininess"].value = m.shininess
        self.fbo.use()
        self.fbo.viewport = (0, 0, *self.size)
        self.fbo.clear(*s.background, depth=1.0)
        ctx.enable(ctx.DEPTH_TEST)
        self.vao.render()
        ctx.disable(ctx.DEPTH_TEST)

    def draw_again(self) -> None:
        """The same draw, uniforms as they are."""
        self.fbo.use()
        self.fbo.clear(*self.scene.background, depth=1.0)
        self.ctx.enable(self.ctx.DEPTH_TEST)
        self.vao.render()
        self.ctx.disable(self.ctx.DEPTH_TEST)

    def image(self) -> np.ndarray:
        self.draw()
        rgba = np.frombuffer(self.fbo.read(components=4), np.uint8)
        return rgba.reshape(self.size[1], self.size[0], 4)[::-1]


def timed(draw, finish) -> tuple[float, float]:
    """(wall, CPU) seconds of one frame: draw() then finish()."""
    w0, c0 = time.perf_counter(), time.process_time()
    draw()
    finish()
    return time.perf_counter() - w0, time.process_time() - c0


def project_draw(renderer: GpuRenderer, s: Scene, size):
    """One frame of the project's renderer into its own framebuffer (GpuRenderer.time_frame's
    loop body): its specialized program, uniform blocks and per-frame uploads."""
    fbo = renderer._framebuffer(size, "f1")
    return lambda: renderer._draw(s, fbo, None)


def project_draw_again(renderer: GpuRenderer, s: Scene, size):
    """The project's program for `s` drawn again with the uniform blocks it has (call after
    a project_draw of `s`)."""
    fbo = renderer._framebuffer(size, "f1")
    obj = s.objects[0]
    vao = renderer._vao(renderer.programs.get(Features.from_scene(s)), _mesh_key(obj, False),
                        obj, False)
    ctx = renderer.ctx

    def draw():
        fbo.use()
        fbo.clear(*s.background, depth=1.0)
        ctx.enable(ctx.DEPTH_TEST)
        vao.render()
        ctx.disable(ctx.DEPTH_TEST)
    return draw


# --- The frame (issue 26) ---------------------------------------------------------------------

# The minimal program for frame_scene(): GL's equation for one attenuated point light and an
# infinite viewer, d (i_amb + i_diff + i_spec) + m_emi + a_glob m_amb, with the attenuation
# written in (ATTENUATION is replaced by the scene's `1.0 / (1.0 + 0.1 * r)`) or as uniforms.
FRAME_FS = """
#version 330 core
uniform vec3 u_light_pos;      // eye space
uniform vec3 u_scene;          // m_emi + a_glob m_amb
uniform vec3 u_ambient;        // m_amb s_amb
uniform vec3 u_diffuse;        // m_diff s_diff
uniform vec3 u_specular;       // m_spec s_spec
uniform float u_shininess;
uniform vec3 u_attenuation;    // (s_c, s_l, s_q), where not written in
in vec3 v_p;
in vec3 v_n;
out vec4 f_color;
void main() {
    vec3 n = normalize(v_n);
    vec3 to_light = u_light_pos - v_p;
    float r = length(to_light);
    vec3 l = to_light / r;
    vec3 v = vec3(0.0, 0.0, 1.0);
    float nl = dot(n, l);
    vec3 h = normalize(l + v);
    float spec = nl > 0.0 ? pow(max(dot(n, h), 0.0), u_shininess) : 0.0;
    float d = ATTENUATION;
    vec3 c = u_scene + d * (u_ambient + max(nl, 0.0) * u_diffuse + spec * u_specular);
    f_color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
"""
FRAME_SIZES = (16, 512, 1024)


def frame_scene() -> Scene:
    """The issue's scene: gold (Blinn m = 51.2), one point light with linear attenuation
    0.1, GL's default light colours, a_glob (0.2), infinite viewer, Phong shading."""
    light = Light(type="point", position=(2.0, 3.0, 4.0), linear_attenuation=0.1)
    return Scene(camera=Camera(eye=(0.0, 0.0, 3.2)), shading=Shading(model="phong"),
                 light_model=LightModel(), lights=(light,),
                 objects=(Object(mesh=MESH[0], mesh_params=MESH[1],
                                 material=classic_materials()["gold"]),),
                 background=(0.1, 0.1, 0.1, 1.0))


def attenuation_written_in(light: Light) -> str:
    """d as GLSL with the light's coefficients as literals, only the terms it has."""
    s_c, s_l, s_q = light.attenuation
    terms = [repr(float(s_c))]
    if s_l:
        terms.append(f"{float(s_l)!r} * r")
    if s_q:
        terms.append(f"{float(s_q)!r} * r * r")
    return f"1.0 / ({' + '.join(terms)})"


class FrameMinimal:
    """The minimal program for frame_scene() at one size, its uniforms set once: a frame
    is clear + draw (+ finish)."""

    def __init__(self, ctx, s: Scene, size: tuple[int, int], written_in: bool):
        self.ctx, self.scene, self.size = ctx, s, size
        obj, light = s.objects[0], s.lights[0]
        att = attenuation_written_in(light) if written_in else \
            "1.0 / (u_attenuation.x + u_attenuation.y * r + u_attenuation.z * r * r)"
        p = ctx.program(vertex_shader=MINIMAL_VS,
                        fragment_shader=FRAME_FS.replace("ATTENUATION", att))
        mesh = build_mesh(*MESH)
        vbo = ctx.buffer(np.concatenate([mesh.positions, mesh.normals], axis=1)
                         .astype("f4").tobytes())
        ibo = ctx.buffer(np.ascontiguousarray(mesh.triangles, dtype="i4").tobytes())
        self.vao = ctx.vertex_array(p, [(vbo, "3f 3f", "in_position", "in_normal")],
                                    index_buffer=ibo, index_element_size=4)
        self.fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer(size, 4)],
                                   depth_attachment=ctx.depth_renderbuffer(size))
        m = obj.material
        view = view_from_world(s.camera)
        mv = view @ world_from_object(obj)
        p["u_mvp"].write((clip_from_view(s.camera, size[0] / size[1]) @ mv).T.astype("f4")
                         .tobytes())
        p["u_mv"].write(mv.T.astype("f4").tobytes())
        p["u_nm"].write(normal_matrix(mv).T.astype("f4").tobytes())
        p["u_light_pos"].value = tuple((view @ np.array([*light.position, 1.0]))[:3])
        rgb = lambda c: np.array(c[:3])  # noqa: E731
        p["u_scene"].value = tuple(rgb(m.emission) + rgb(s.light_model.ambient) * rgb(m.ambient))
        p["u_ambient"].value = tuple(rgb(m.ambient) * rgb(light.ambient))
        p["u_diffuse"].value = tuple(rgb(m.diffuse) * rgb(light.diffuse))
        p["u_specular"].value = tuple(rgb(m.specular) * rgb(light.specular))
        p["u_shininess"].value = m.shininess
        if "u_attenuation" in p:
            p["u_attenuation"].value = light.attenuation

    def draw(self) -> None:
        self.fbo.use()
        self.fbo.viewport = (0, 0, *self.size)
        self.fbo.clear(*self.scene.background, depth=1.0)
        self.ctx.enable(self.ctx.DEPTH_TEST)
        self.vao.render()
        self.ctx.disable(self.ctx.DEPTH_TEST)

    def image(self) -> np.ndarray:
        self.draw()
        rgba = np.frombuffer(self.fbo.read(components=4), np.uint8)
        return rgba.reshape(self.size[1], self.size[0], 4)[::-1]


def frame_comparison(frames: int) -> bool:
    """Print the frame table; True when both targets are met."""
    s = frame_scene()
    renderer = GpuRenderer()
    # An orbit: a new camera every frame, around the sphere (a renderer of its own on the
    # same context: each keeps what its last frame made).
    orbit = [replace(s, camera=replace(s.camera, eye=(3.2 * math.sin(k / 200), 0.0,
                                                      3.2 * math.cos(k / 200))))
             for k in range(4 * frames + 10)]
    rows: dict[int, dict[str, tuple[list[float], list[float]]]] = {}
    with renderer.current():
        ctx = renderer.ctx
        orbiter = GpuRenderer(ctx)
        for n in FRAME_SIZES:
            size = (n, n)
            written, uniforms = (FrameMinimal(ctx, s, size, w) for w in (True, False))
            fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer(size, 4)],
                                  depth_attachment=ctx.depth_renderbuffer(size))
            if n == 512:
                ours = renderer.render(s, size).rgba8.astype(int)
                diff = max(int(np.abs(m.image().astype(int) - ours).max())
                           for m in (written, uniforms))
                print(f"minimal vs project image ({n}x{n}): max |difference| {diff}/255")
            runs = {"minimal, attenuation written in": written.draw,
                    "minimal, attenuation as uniforms": uniforms.draw,
                    "project (time_frame's frame)": lambda fbo=fbo: renderer._draw(s, fbo, None)}
            if n == FRAME_SIZES[0]:
                cameras = iter(orbit)
                runs["project, orbit (camera moves)"] = \
                    lambda fbo=fbo, cameras=cameras: orbiter._draw(next(cameras), fbo, None)
            count = frames * (4 if n == FRAME_SIZES[0] else 1)  # small frames are noisy
            for draw in runs.values():  # warm-up: compile, upload, first draws
                for _ in range(3):
                    timed(draw, ctx.finish)
            times = {name: ([], []) for name in runs}
            order, rng = list(runs), random.Random(n)
            for _ in range(count):
                rng.shuffle(order)
                for name in order:
                    w, c = timed(runs[name], ctx.finish)
                    times[name][0].append(w)
                    times[name][1].append(c)
            rows[n] = times
        orbiter.release()
    renderer.release()

    print(f"The frame: icosphere 20 480 triangles, one point light (attenuation "
          f"{s.lights[0].attenuation}), infinite viewer, Blinn m = 51.2, a_glob; medians of "
          f"{frames} frames each ({4 * frames} at {FRAME_SIZES[0]}x{FRAME_SIZES[0]}), "
          "interleaved")
    print(f"{'size':>9s}  {'program':34s} {'wall ms':>8s} {'CPU ms':>8s} {'+CPU ms':>8s}"
          f" {'x CPU':>6s} {'x wall':>6s}")
    met = True
    for n, times in rows.items():
        base_w, base_c = (statistics.median(v) for v in times["minimal, attenuation written in"])
        for name, (wall, cpu) in times.items():
            w, c = statistics.median(wall), statistics.median(cpu)
            print(f"{n:>4d}x{n:<4d}  {name:34s} {1000 * w:8.2f} {1000 * c:8.2f}"
                  f" {1000 * (c - base_c):+8.2f} {c / base_c:6.2f} {w / base_w:6.2f}")
        proj_w, proj_c = (statistics.median(v) for v in times["project (time_frame's frame)"])
        if n == FRAME_SIZES[0]:
            ok = proj_c - base_c <= 0.0005
            print(f"           target: the project's frame within 0.5 ms of the minimal's "
                  f"(CPU): {1000 * (proj_c - base_c):+.2f} ms, {'met' if ok else 'NOT MET'}")
        else:
            ok = proj_c / base_c <= 1.1
            print(f"           target: ratio <= 1.1 (CPU): {proj_c / base_c:.2f}, "
                  f"{'met' if ok else 'NOT MET'}")
        met = met and ok
    print("(CPU: the process's CPU time, llvmpipe's threads included: on a shared machine the "
          "steadier measure; wall for reference)")
    return met


# --- The program (issue 13) --------------------------------------------------------------------


def program_comparison(args) -> None:
    size = tuple(int(v) for v in args.size.lower().split("x"))

    renderer = GpuRenderer()
    phong, gouraud = scene("phong"), scene("gouraud")
    fixed = FixedRenderer() if args.fixed else None
    with renderer.current():
        minimal = Minimal(renderer.ctx, phong, size)
        ours = renderer.render(phong, size).rgba8
        diff = np.abs(minimal.image().astype(int) - ours.astype(int)).max()
        print(f"minimal vs project Phong image: max |difference| {diff}/255 "
              "(the same equation, so the same image)")
        runs = {"minimal (hand-written)": minimal.draw,
                "project gpu, Phong": project_draw(renderer, phong, size),
                "project gpu, Gouraud": project_draw(renderer, gouraud, size),
                "project gpu, Phong two-sided": project_draw(renderer, scene("phong", True),
                                                             size),
                "program only: minimal": minimal.draw_again,
                "program only: Phong": project_draw_again(renderer, phong, size)}
        finish = renderer.ctx.finish
        for draw in runs.values():  # warm-up: compile, upload, first draws
            for _ in range(5):
                timed(draw, finish)
        wall: dict[str, list[float]] = {name: [] for name in runs}
        cpu: dict[str, list[float]] = {name: [] for name in runs}
        fixed_ms: list[float] = []
        order, rng = list(runs), random.Random(1)
        for k in range(args.frames):
            if fixed is not None and k % 20 == 0:
                fixed_ms.append(1000 * fixed.time_frame(gouraud, size, 5))
            rng.shuffle(order)  # no program always drawn right after the same other one
            for name in order:
                w, c = timed(runs[name], finish)
                wall[name].append(w)
                cpu[name].append(c)
    renderer.release()
    if fixed is not None:
        fixed.close()

    base_wall = statistics.median(wall["minimal (hand-written)"])
    base_cpu = statistics.median(cpu["minimal (hand-written)"])
    print(f"{size[0]}x{size[1]}, icosphere 20 480 triangles, one point light, Blinn; medians of "
          f"{args.frames} frames each (draw + finish), taking turns")
    print(f"{'program':28s} {'wall ms':>8s} {'x min':>6s} {'CPU ms':>8s} {'x min':>6s}"
          f" {'wall quartiles':>16s}")
    if fixed_ms:  # FixedRenderer.time_frame: medians of 5 draw + glFinish, wall clock only
        ms = statistics.median(fixed_ms)
        print(f"{'Mesa fixed function, Gouraud':28s} {ms:8.2f} {ms / (1000 * base_wall):6.2f}"
              f" {'':>8s} {'':>6s}   ({len(fixed_ms)} medians of 5, in the same turns)")
    for name in runs:
        if name.startswith("program only: minimal"):  # its own baseline
            base_wall, base_cpu = statistics.median(wall[name]), statistics.median(cpu[name])
        w, c = statistics.median(wall[name]), statistics.median(cpu[name])
        q1, _, q3 = statistics.quantiles(wall[name], n=4)
        print(f"{name:28s} {1000 * w:8.2f} {w / base_wall:6.2f} {1000 * c:8.2f} "
              f"{c / base_cpu:6.2f}   {1000 * q1:6.2f}-{1000 * q3:.2f}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=("program", "frame", "both"), default="both")
    ap.add_argument("--frames", type=int, default=200,
                    help="frames per program (the frame part: half as many at 512 and 1024, "
                         "twice as many at 16x16)")
    ap.add_argument("--size", default="512x512", help="the program part's size")
    ap.add_argument("--no-fixed", dest="fixed", action="store_false",
                    help="leave out Mesa's fixed function (app/fixed)")
    args = ap.parse_args()
    if args.part in ("program", "both"):
        program_comparison(args)
    if args.part in ("frame", "both"):
        if args.part == "both":
            print()
        frame_comparison(max(args.frames // 2, 10))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
