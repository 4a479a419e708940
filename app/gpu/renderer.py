"""The gpu renderer: a Scene through our own GLSL on moderngl, specialized per scene.

    renderer = GpuRenderer()                 # standalone EGL context (headless)
    frame = renderer.render(scene, (512, 512))
    renderer.draw(scene, framebuffer)        # into a window's framebuffer (the viewer)

Per frame the lights are transformed to eye space once on the CPU (app/core/lighting.py's
`eye_lights`, the same the cpu reference uses) and uploaded in uniform blocks whose layout
comes from app/gpu/layout.py. Meshes are uploaded once and cached, programs compiled once
per Features: moving a slider uploads a few hundred bytes of uniforms and nothing else.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import os
import statistics
import time
from collections import OrderedDict

import moderngl
import numpy as np

from ..core.features import Features
from ..core.frame import Frame
from ..core.lighting import eye_lights
from ..core.mesh import build_mesh
from ..core.model import Fog, Material, Object, Scene
from ..core.spaces import clip_from_view, normal_matrix, view_from_world, world_from_object
from . import layout
from .programs import ProgramCache

# glBlendFunc constants (GL 2.1 table 4.2); moderngl has no name for SRC_ALPHA_SATURATE.
BLEND_FACTORS: dict[str, int] = {
    "ZERO": 0x0000,
    "ONE": 0x0001,
    "SRC_COLOR": 0x0300,
    "ONE_MINUS_SRC_COLOR": 0x0301,
    "SRC_ALPHA": 0x0302,
    "ONE_MINUS_SRC_ALPHA": 0x0303,
    "DST_ALPHA": 0x0304,
    "ONE_MINUS_DST_ALPHA": 0x0305,
    "DST_COLOR": 0x0306,
    "ONE_MINUS_DST_COLOR": 0x0307,
    "SRC_ALPHA_SATURATE": 0x0308,
}

# glColorMaterial mode -> which of (ambient, diffuse, specular, emission) track the colour
_COLOR_MASKS: dict[str, tuple[float, float, float, float]] = {
    "ambient": (1.0, 0.0, 0.0, 0.0),
    "diffuse": (0.0, 1.0, 0.0, 0.0),
    "specular": (0.0, 0.0, 1.0, 0.0),
    "emission": (0.0, 0.0, 0.0, 1.0),
    "ambient_and_diffuse": (1.0, 1.0, 0.0, 0.0),
}

# Vertex layouts: (attribute names, each a vec3), for the mesh cache.
_SMOOTH = ("in_position", "in_normal")
_FACES = ("in_position", "in_normal", "in_centroid", "in_face_normal")  # flat, lecture E8


def _mat4(m: np.ndarray) -> bytes:
    return np.asarray(m, dtype="f4").T.tobytes()  # GLSL matrices are column-major


def _set(program: moderngl.Program, name: str, data: bytes | float) -> None:
    """Set a uniform the program uses (the compiler drops the ones a Features leaves out)."""
    if name in program:
        if isinstance(data, bytes):
            program[name].write(data)
        else:
            program[name].value = data


class _Egl:
    """Which EGL context is current on this thread, and putting one back (libEGL through
    ctypes): a renderer with a context of its own leaves the caller's context current."""

    EGL_DRAW, EGL_READ = 0x3059, 0x305A

    def __init__(self) -> None:
        lib = ctypes.CDLL("libEGL.so.1")
        for name in ("eglGetCurrentDisplay", "eglGetCurrentContext"):
            getattr(lib, name).restype = ctypes.c_void_p
        lib.eglGetCurrentSurface.restype = ctypes.c_void_p
        lib.eglGetCurrentSurface.argtypes = [ctypes.c_int]
        lib.eglMakeCurrent.restype = ctypes.c_uint
        lib.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
        self.lib = lib

    def current(self) -> tuple:
        lib = self.lib
        return (lib.eglGetCurrentDisplay(), lib.eglGetCurrentSurface(self.EGL_DRAW),
                lib.eglGetCurrentSurface(self.EGL_READ), lib.eglGetCurrentContext())

    def restore(self, previous: tuple, ours: int | None) -> None:
        """Make `previous` current again if it was a context other than `ours`; with none
        before, ours stays current (moderngl's own habit)."""
        if previous[0] and previous[3] and previous[3] != ours:
            self.lib.eglMakeCurrent(*previous)


@functools.cache
def _egl() -> _Egl | None:
    try:
        return _Egl()
    except (OSError, AttributeError):
        return None


def _standalone_context() -> moderngl.Context:
    """A headless EGL context of our own. moderngl records the first context a process
    creates as its default, and a later plain `moderngl.create_context()` (the viewer's,
    detecting pyglet's context) then takes another path that fails under EGL; so ours is
    not left as the default, nor left current in place of the caller's."""
    store = getattr(moderngl, "_store", None)
    previous_default = getattr(store, "default_context", None)
    egl = _egl()
    previous = egl.current() if egl else None
    ctx = moderngl.create_context(standalone=True, backend="egl")
    if store is not None and hasattr(store, "default_context"):
        store.default_context = previous_default
    if egl and previous:
        egl.restore(previous, egl.lib.eglGetCurrentContext())
    return ctx


def uses_face_attributes(features: Features) -> bool:
    return features.lighting and features.shading == "flat" and "E8" in features.lecture_form


# --- Uniform block contents ------------------------------------------------------------------


def pack_lights(scene: Scene, features: Features) -> np.ndarray:
    """The LightsBlock record: the scene's enabled lights in eye space, by kind, in scene
    order. Slots the program has beyond the scene's lights (a Features with more lights,
    e.g. Features.everything) hold black lights, which add nothing."""
    block = np.zeros(1, layout.lights_block(features.n_directional, features.n_point,
                                            features.n_spot))[0]
    slots = {"directional": features.n_directional, "point": features.n_point,
             "spot": features.n_spot}
    for kind, n in slots.items():
        for k in range(n):  # neutral: black, no attenuation, no cone
            rec = block[kind][k]
            if kind == "directional":
                rec["direction"] = (0.0, 0.0, 1.0)
            else:
                rec["attenuation"] = (1.0, 0.0, 0.0)
            if kind == "spot":
                rec["spot_cos_cutoff"] = -1.0
                rec["spot_direction"] = (0.0, 0.0, -1.0)
    used = dict.fromkeys(slots, 0)
    for el in eye_lights(scene) if scene.lighting else []:
        light = el.light
        kind = light.type
        if used[kind] >= slots[kind]:
            raise ValueError(f"the program has {slots[kind]} {kind} light slots; "
                             "the scene has more")
        rec = block[kind][used[kind]]
        used[kind] += 1
        rec["ambient"], rec["diffuse"] = light.ambient, light.diffuse
        rec["specular"] = light.specular
        if kind == "directional":
            rec["direction"] = el.position
            continue
        rec["position"] = el.position
        rec["attenuation"] = light.attenuation
        if kind == "spot":
            rec["spot_direction"] = el.spot_direction
            rec["spot_exponent"] = light.spot_exponent
            rec["spot_cos_cutoff"] = light.cos_cutoff  # -1: no cone
    return block


def _material_record(rec, material: Material, mask) -> None:
    rec["ambient"], rec["diffuse"] = material.ambient, material.diffuse
    rec["specular"], rec["emission"] = material.specular, material.emission
    rec["shininess"] = material.shininess
    rec["color_mask"] = mask


def pack_material(obj: Object) -> np.ndarray:
    """The MaterialBlock record of one object: front and back material, glColor, and which
    channels glColorMaterial replaces on each face."""
    block = np.zeros(1, layout.MATERIAL_BLOCK)[0]
    none = (0.0, 0.0, 0.0, 0.0)
    front_mask = back_mask = none
    cm = obj.color_material
    if cm is not None:
        mask = _COLOR_MASKS[cm.mode]
        front_mask = mask if cm.face in ("front", "front_and_back") else none
        back_mask = mask if cm.face in ("back", "front_and_back") else none
    _material_record(block["front"], obj.material, front_mask)
    _material_record(block["back"], obj.back, back_mask)
    block["color"] = obj.color
    return block


def pack_fog(fog: Fog | None) -> np.ndarray:
    """The FogBlock record; no fog (a Features with fog on a scene without) is density 0
    and an end at 1e30, where every mode gives f = 1."""
    block = np.zeros(1, layout.FOG_BLOCK)[0]
    if fog is None:
        block["density"], block["start"], block["end"] = 0.0, 0.0, 1e30
        return block
    block["color"] = fog.color
    block["density"], block["start"], block["end"] = fog.density, fog.start, fog.end
    return block


def pack_light_model(scene: Scene) -> np.ndarray:
    block = np.zeros(1, layout.LIGHT_MODEL_BLOCK)[0]
    block["ambient"] = scene.light_model.ambient
    return block


# --- The renderer ----------------------------------------------------------------------------


# How many meshes stay uploaded once no object draws them (each mesh_params value is one).
MESH_CACHE_SIZE = 32


def _mesh_key(obj: Object, faces: bool) -> tuple:
    """What a mesh upload depends on: the mesh, its parameters, the vertex layout, and for
    an OBJ file its modification time and size (an edited file is read again)."""
    stamp = None
    if obj.mesh.lower().endswith(".obj"):
        with contextlib.suppress(OSError):  # a missing file: build_mesh says so
            st = os.stat(obj.mesh)
            stamp = (st.st_mtime_ns, st.st_size)
    return (obj.mesh, obj.mesh_params, faces, stamp)


class _Mesh:
    def __init__(self, vbo: moderngl.Buffer, ibo: moderngl.Buffer | None, attributes, count):
        self.vbo, self.ibo, self.attributes, self.count = vbo, ibo, attributes, count

    def release(self) -> None:
        self.vbo.release()
        if self.ibo is not None:
            self.ibo.release()


class GpuRenderer:
    """Draws Scenes with programs specialized by Features.

    `ctx`: a moderngl context to draw with (the viewer's window), or None for a standalone
    headless EGL context of our own."""

    def __init__(self, ctx: moderngl.Context | None = None):
        self._own_ctx = ctx is None
        self.ctx = ctx if ctx is not None else _standalone_context()
        self.programs = ProgramCache(self.ctx, on_release=self._forget_program)
        # Both bounded (least recently drawn first out), so a session of edits to mesh_params
        # or light types holds no more GPU memory at its end than at its start.
        self._meshes: OrderedDict[tuple, _Mesh] = OrderedDict()
        self._vaos: dict[tuple, moderngl.VertexArray] = {}  # (mesh key, program glo)
        self._ubos: dict[str, moderngl.Buffer] = {}
        self._fbo: tuple[tuple, tuple] | None = None  # (size, dtype), (fbo, colour, depth)
        self.mesh_uploads = 0  # how many meshes went to the GPU (tests check it stays put)

    # -- resources --

    def _mesh(self, key: tuple, obj: Object, faces: bool) -> _Mesh:
        mesh = self._meshes.get(key)
        if mesh is not None:
            self._meshes.move_to_end(key)
            return mesh
        m = build_mesh(obj.mesh, obj.mesh_params)
        if faces:
            tri = m.triangles
            p = m.positions[tri]  # (T, 3, 3)
            centroid = np.repeat(p.mean(axis=1), 3, axis=0)
            face_normal = np.repeat(m.face_normals, 3, axis=0)
            data = np.concatenate([p.reshape(-1, 3), m.normals[tri].reshape(-1, 3), centroid,
                                   face_normal], axis=1)
            mesh = _Mesh(self.ctx.buffer(data.astype("f4").tobytes()), None, _FACES, len(data))
        else:
            data = np.concatenate([m.positions, m.normals], axis=1)
            ibo = self.ctx.buffer(np.ascontiguousarray(m.triangles, dtype="i4").tobytes())
            mesh = _Mesh(self.ctx.buffer(data.astype("f4").tobytes()), ibo, _SMOOTH,
                         m.triangles.size)
        self._meshes[key] = mesh
        self.mesh_uploads += 1
        return mesh

    def _vao(self, program: moderngl.Program, mesh_key: tuple, obj: Object,
             faces: bool) -> moderngl.VertexArray:
        mesh = self._mesh(mesh_key, obj, faces)
        key = (mesh_key, program.glo)
        vao = self._vaos.get(key)
        if vao is None:
            used = [a for a in mesh.attributes if a in program]
            fmt = " ".join("3f" if a in program else "12x" for a in mesh.attributes)
            content = [(mesh.vbo, fmt, *used)]
            if mesh.ibo is not None:
                vao = self.ctx.vertex_array(program, content, index_buffer=mesh.ibo,
                                            index_element_size=4)
            else:
                vao = self.ctx.vertex_array(program, content)
            self._vaos[key] = vao
        return vao

    def _trim_meshes(self, in_use: set[tuple]) -> None:
        """Release the least recently drawn meshes (and their vertex arrays) beyond
        MESH_CACHE_SIZE; the ones the frame just drew stay whatever their number."""
        while len(self._meshes) > MESH_CACHE_SIZE:
            key = next(iter(self._meshes))
            if key in in_use:
                break
            mesh = self._meshes.pop(key)
            for vao_key in [k for k in self._vaos if k[0] == key]:
                self._vaos.pop(vao_key).release()
            mesh.release()

    def _forget_program(self, program: moderngl.Program) -> None:
        """The program cache is about to release `program`: its vertex arrays go first."""
        for vao_key in [k for k in self._vaos if k[1] == program.glo]:
            self._vaos.pop(vao_key).release()

    def _upload(self, block: str, record: np.ndarray) -> None:
        data = record.tobytes()
        buf = self._ubos.get(block)
        if buf is None or buf.size < len(data):
            if buf is not None:
                buf.release()
            buf = self.ctx.buffer(reserve=max(len(data), 256))
            self._ubos[block] = buf
        buf.write(data)
        buf.bind_to_uniform_block(layout.BINDINGS[block], size=len(data))

    def _framebuffer(self, size: tuple[int, int], dtype: str) -> moderngl.Framebuffer:
        key = (tuple(size), dtype)
        if self._fbo is not None and self._fbo[0] == key:
            return self._fbo[1][0]
        color = self.ctx.renderbuffer(size, 4, dtype=dtype)
        depth = self.ctx.depth_renderbuffer(size)
        fbo = self.ctx.framebuffer(color_attachments=[color], depth_attachment=depth)
        # Bind the new one before deleting the old: moderngl re-binds the framebuffer that
        # was bound when it creates one, and binding a deleted name is GL_INVALID_OPERATION.
        fbo.use()
        self._release_framebuffer()
        self._fbo = (key, (fbo, color, depth))
        return fbo

    def _release_framebuffer(self, unbind: bool = False) -> None:
        if self._fbo is not None:
            if unbind:  # ours may be the bound one: bind the default framebuffer first
                self.ctx.detect_framebuffer(0).use()
            for obj in self._fbo[1]:
                obj.release()
            self._fbo = None

    @contextlib.contextmanager
    def current(self):
        """Our own standalone context current for the block, and the one that was current
        before (pyglet's, another renderer's) put back after it. A context given to us is
        the caller's to manage: nothing happens then."""
        if not self._own_ctx:
            yield
            return
        egl = _egl()
        previous = egl.current() if egl else None
        self.ctx.__enter__()  # eglMakeCurrent (its __exit__ would unbind every context)
        ours = egl.lib.eglGetCurrentContext() if egl else None
        try:
            yield
        finally:
            if egl and previous:
                egl.restore(previous, ours)

    # -- drawing --

    def draw(self, scene: Scene, framebuffer: moderngl.Framebuffer,
             features: Features | None = None) -> Features:
        """Clear `framebuffer` to the background and draw the scene's objects in order.
        `features` overrides the scene's own (a program with more capabilities draws the
        same scene; Features.everything is what time_frame compares against). Returns the
        Features drawn with."""
        with self.current():
            return self._draw(scene, framebuffer, features)

    def _draw(self, scene: Scene, framebuffer: moderngl.Framebuffer,
              features: Features | None) -> Features:
        ctx = self.ctx
        features = features if features is not None else Features.from_scene(scene)
        program = self.programs.get(features)
        width, height = framebuffer.size
        framebuffer.use()
        framebuffer.viewport = (0, 0, width, height)
        framebuffer.depth_mask = True  # glClear leaves the depth buffer alone without it
        framebuffer.clear(*scene.background, depth=1.0)
        ctx.front_face = "ccw"
        ctx.disable(moderngl.CULL_FACE)
        ctx.provoking_vertex = moderngl.LAST_VERTEX_CONVENTION
        ctx.depth_func = "<"

        # Per frame: lights in eye space, the light model, fog.
        if features.lighting:
            if "LightsBlock" in program:
                self._upload("LightsBlock", pack_lights(scene, features))
            self._upload("LightModelBlock", pack_light_model(scene))
        if features.fog is not None:
            self._upload("FogBlock", pack_fog(scene.fog))

        view = view_from_world(scene.camera)
        clip_view = clip_from_view(scene.camera, width / height)
        faces = uses_face_attributes(features)
        in_use = set()
        for obj in scene.objects:
            view_obj = view @ world_from_object(obj)
            _set(program, "u_clip_from_object", _mat4(clip_view @ view_obj))
            _set(program, "u_view_from_object", _mat4(view_obj))
            _set(program, "u_normal_from_object",
                 np.asarray(normal_matrix(view_obj), dtype="f4").T.tobytes())
            if faces:
                _set(program, "u_face_normal_sign",
                     -1.0 if np.linalg.det(view_obj[:3, :3]) < 0 else 1.0)
            self._upload("MaterialBlock", pack_material(obj))
            if obj.depth_test:
                ctx.enable(moderngl.DEPTH_TEST)
            else:  # and, as in GL, nothing is written to the depth buffer
                ctx.disable(moderngl.DEPTH_TEST)
            framebuffer.depth_mask = obj.depth_mask
            if obj.blend is not None:
                ctx.enable(moderngl.BLEND)
                ctx.blend_equation = moderngl.FUNC_ADD
                ctx.blend_func = (BLEND_FACTORS[obj.blend.src], BLEND_FACTORS[obj.blend.dst])
            else:
                ctx.disable(moderngl.BLEND)
            mesh_key = _mesh_key(obj, faces)
            in_use.add(mesh_key)
            self._vao(program, mesh_key, obj, faces).render(moderngl.TRIANGLES)

        self._trim_meshes(in_use)
        framebuffer.depth_mask = True
        ctx.disable(moderngl.BLEND)
        ctx.disable(moderngl.DEPTH_TEST)
        return features

    def render(self, scene: Scene, size: tuple[int, int] = (512, 512),
               features: Features | None = None) -> Frame:
        """Draw offscreen (RGBA8 + depth24) and read back, top row first."""
        t0 = time.perf_counter()
        width, height = size
        with self.current():
            fbo = self._framebuffer((width, height), "f1")
            used = self._draw(scene, fbo, features)
            rgba = np.frombuffer(fbo.read(components=4), dtype=np.uint8)
            depth = np.frombuffer(fbo.read(components=1, attachment=-1, dtype="f4"),
                                  dtype=np.float32)
        rgba = rgba.reshape(height, width, 4)
        depth = depth.reshape(height, width)
        seconds = time.perf_counter() - t0
        return Frame(rgba[::-1].copy(), depth[::-1].astype(np.float64), seconds,
                     {"renderer": "gpu", "features": used.describe(),
                      "programs": len(self.programs)})

    def render_float(self, scene: Scene, size: tuple[int, int] = (64, 64),
                     features: Features | None = None) -> np.ndarray:
        """The colour the shaders write, into an RGBA32F target (no 8-bit rounding, NaN
        kept), top row first: for the stability suite. Blending does not clamp here."""
        width, height = size
        with self.current():
            fbo = self._framebuffer((width, height), "f4")
            self._draw(scene, fbo, features)
            rgba = np.frombuffer(fbo.read(components=4, dtype="f4"), dtype=np.float32)
        return rgba.reshape(height, width, 4)[::-1].copy()

    def time_frame(self, scene: Scene, size: tuple[int, int] = (512, 512), repeats: int = 30,
                   features: Features | None = None, warmup: int = 3) -> float:
        """Median seconds of one draw + ctx.finish(), after warm-up draws (the first
        includes compiling the program). `features`: time another program on the same
        scene, e.g. Features.everything(scene.shading.model)."""
        times = []
        with self.current():
            fbo = self._framebuffer(tuple(size), "f1")
            for _ in range(warmup):
                self._draw(scene, fbo, features)
                self.ctx.finish()
            for _ in range(repeats):
                t0 = time.perf_counter()
                self._draw(scene, fbo, features)
                self.ctx.finish()
                times.append(time.perf_counter() - t0)
        return statistics.median(times)

    def release(self) -> None:
        with self.current():
            for vao in self._vaos.values():
                vao.release()
            for mesh in self._meshes.values():
                mesh.release()
            for buf in self._ubos.values():
                buf.release()
            self._vaos.clear()
            self._meshes.clear()
            self._ubos.clear()
            self._release_framebuffer(unbind=True)
            self.programs.release()
            if self._own_ctx:
                self.ctx.release()
