"""The gpu renderer: a Scene through our own GLSL on moderngl, specialized per scene.

    renderer = GpuRenderer()                 # a context of its own (app/gpu/context.py)
    frame = renderer.render(scene, (512, 512))
    renderer.draw(scene, framebuffer)        # into a window's framebuffer (the viewer)

The lights are transformed to eye space on the CPU (app/core/lighting.py's `eye_lights`, the
same the cpu reference uses) and uploaded in uniform blocks whose layout comes from
app/gpu/layout.py. Meshes are uploaded once and cached, programs compiled once per Features.
A frame makes again only what its scene changed (each part compared with the last frame's,
by identity first: `_Memo`) and writes only the blocks and uniforms whose bytes changed: a
frame of the same scene sets GL state, binds and draws; an orbit makes the matrices and the
eye-space lights; a colour slider repacks one object's MaterialBlock (docs/DESIGN.md, "The
gpu program").
"""

from __future__ import annotations

import contextlib
import operator
import os
import statistics
import time
from collections import Counter, OrderedDict
from dataclasses import fields

import moderngl
import numpy as np

from ..core.features import Features
from ..core.frame import Frame, rows_from_gl
from ..core.lighting import EyeLight, a_glob, eye_lights, i_amb, m_emi, resolve_materials
from ..core.mesh import build_mesh
from ..core.model import Fog, Material, Object, Scene
from ..core.spaces import clip_from_view, normal_matrix, view_from_world, world_from_object
from . import layout
from .context import standalone_context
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

# Vertex layouts: (attribute names, each a vec3), for the mesh cache.
_SMOOTH = ("in_position", "in_normal")
_FACES = ("in_position", "in_normal", "in_centroid", "in_face_normal")  # flat, lecture E8


def uses_face_attributes(features: Features) -> bool:
    return features.lighting and features.shading == "flat" and "E8" in features.lecture_form


# --- Uniform block contents ------------------------------------------------------------------


_KINDS = ("directional", "point", "spot")


def light_slots(scene: Scene, features: Features) -> list[tuple[int, EyeLight]]:
    """(slot, light) for the scene's enabled lights in eye space: each kind's slots in scene
    order, directional first, then point, then spot, as the program's arrays are. A
    Features with more slots than the scene has lights (Features.everything) leaves the
    rest neutral: no products (black) and, in LightsBlock, no attenuation and no cone."""
    counts = {"directional": features.n_directional, "point": features.n_point,
              "spot": features.n_spot}
    first = {"directional": 0, "point": counts["directional"],
             "spot": counts["directional"] + counts["point"]}
    used = dict.fromkeys(_KINDS, 0)
    slots = []
    for el in eye_lights(scene) if scene.lighting else []:
        kind = el.light.type
        if used[kind] >= counts[kind]:
            raise ValueError(f"the program has {counts[kind]} {kind} light slots; "
                             "the scene has more")
        slots.append((first[kind] + used[kind], el))
        used[kind] += 1
    return slots


def pack_lights(scene: Scene, features: Features,
                slots: list[tuple[int, EyeLight]] | None = None) -> np.ndarray:
    """The LightsBlock record: where the scene's enabled lights are, in eye space, by kind.
    `slots`: light_slots(scene, features), when the caller has them already."""
    block = np.zeros(1, layout.lights_block(features.n_directional, features.n_point,
                                            features.n_spot))[0]
    for k in range(features.n_directional):  # neutral slots: no attenuation, no cone
        block["directional"][k]["direction"] = (0.0, 0.0, 1.0)
    for k in range(features.n_point):
        block["point"][k]["attenuation"] = (1.0, 0.0, 0.0)
    for k in range(features.n_spot):
        block["spot"][k]["attenuation"] = (1.0, 0.0, 0.0)
        block["spot"][k]["spot_cos_cutoff"] = -1.0
        block["spot"][k]["spot_direction"] = (0.0, 0.0, -1.0)
    first = {"directional": 0, "point": features.n_directional,
             "spot": features.n_directional + features.n_point}
    for slot, el in light_slots(scene, features) if slots is None else slots:
        light = el.light
        rec = block[light.type][slot - first[light.type]]
        if light.type == "directional":
            rec["direction"] = el.position
            continue
        rec["position"] = el.position
        rec["attenuation"] = light.attenuation
        if light.type == "spot":
            rec["spot_direction"] = el.spot_direction
            rec["spot_exponent"] = light.spot_exponent
            rec["spot_cos_cutoff"] = light.cos_cutoff  # -1: no cone
    return block


def _face_products(rec, m: Material, scene: Scene, slots) -> None:
    """One face's FaceProducts from its material after glColorMaterial: the terms that do
    not depend on the point, made by core/lighting.py's own functions."""
    rec["scene"][:3] = m_emi(m.emission) + a_glob(scene.light_model.ambient, m.ambient)
    rec["scene"][3] = min(max(m.diffuse[3], 0.0), 1.0)  # GL clamps the lit alpha
    rec["m"] = m.shininess
    for slot, el in slots:
        light, products = el.light, rec["light"][slot]
        products["ambient"][:3] = i_amb(m.ambient, light.ambient)
        products["diffuse"][:3] = np.multiply(m.diffuse[:3], light.diffuse[:3])
        products["specular"][:3] = np.multiply(m.specular[:3], light.specular[:3])


def pack_material(obj: Object, scene: Scene, features: Features,
                  slots: list[tuple[int, EyeLight]] | None = None) -> np.ndarray:
    """The MaterialBlock record of one object: glColor and, lit, the FaceProducts of its
    front and back material (after glColorMaterial) with the scene's lights: m_diff (x)
    s_diff and m_spec (x) s_spec as core/lighting.py's i_diff and i_spec group them.
    `slots`: light_slots(scene, features), when the caller has them already."""
    block = np.zeros(1, layout.material_block(features.n_lights, features.lighting))[0]
    block["color"] = obj.color
    if features.lighting:
        slots = light_slots(scene, features) if slots is None else slots
        front, back = resolve_materials(obj)
        _face_products(block["face"][0], front, scene, slots)  # FRONT
        _face_products(block["face"][1], back, scene, slots)  # BACK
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


def pack_object(view: np.ndarray, clip_view: np.ndarray, obj: Object,
                faces: bool) -> np.ndarray:
    """The ObjectBlock record of one object: its transforms, column-major as GLSL's, and
    for the lecture's flat shading whether the view mirrors it (`faces`)."""
    block = np.zeros(1, layout.OBJECT_BLOCK)[0]
    view_obj = view @ world_from_object(obj)
    block["clip_from_object"] = (clip_view @ view_obj).T
    block["view_from_object"] = view_obj.T
    block["normal_from_object"][:, :3] = normal_matrix(view_obj).T
    block["face_normal_sign"] = -1.0 if faces and np.linalg.det(view_obj[:3, :3]) < 0 else 1.0
    return block


# --- The renderer ----------------------------------------------------------------------------


# How many packed uniform block records are kept (a few hundred bytes each).
RECORD_CACHE_SIZE = 256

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


def _same(a: tuple, b: tuple) -> bool:
    """Each of `a` the same as `b`'s: the same object, or equal. A value that cannot say
    (numpy arrays in a scene built by hand compare element-wise) counts as changed."""
    if len(a) != len(b):
        return False
    for x, y in zip(a, b, strict=True):
        if x is not y:
            try:
                if not x == y:
                    return False
            except (TypeError, ValueError):
                return False
    return True


class _Memo:
    """The value last made from some inputs, made again only when one of them is another
    value: each compared by identity first (the parts of a scene that an edit leaves alone
    are the same objects after dataclasses.replace), then by ==. The inputs are frozen
    scene values, so an equal input makes an equal value."""

    __slots__ = ("inputs", "value")

    def __init__(self) -> None:
        self.inputs: tuple | None = None
        self.value = None

    def get(self, inputs: tuple, make):
        if self.inputs is None or not _same(self.inputs, inputs):
            self.value = make()
            self.inputs = inputs  # after make(): one that raised is made again next time
        return self.value


# The scene's fields that Features.from_scene may read: all but the camera and the
# background colour (tests/gpu/test_frame.py checks that these change no Features).
_capability_fields = operator.attrgetter(
    *(f.name for f in fields(Scene) if f.name not in ("camera", "background")))


class _ObjectSlot:
    """What the renderer keeps for the k-th object of the scenes it draws: its ObjectBlock
    and MaterialBlock records as last made. Each has a buffer of the slot's own
    (`_ubos[block, k]`), so that a frame writes only the records that changed."""

    __slots__ = ("transforms", "material")

    def __init__(self) -> None:
        self.transforms = _Memo()  # the ObjectBlock bytes
        self.material = _Memo()  # the MaterialBlock bytes


class GpuRenderer:
    """Draws Scenes with programs specialized by Features.

    `ctx`: a moderngl context to draw with (the viewer's window), or None for a context of
    our own: EGL, else the platform's standalone backend, else a hidden window
    (`context.standalone_context`; NoContextError where none can be had)."""

    def __init__(self, ctx: moderngl.Context | None = None):
        self._standalone = standalone_context() if ctx is None else None
        self.ctx = ctx if ctx is not None else self._standalone.ctx
        # which context it draws with, in words (--verbose, the viewer's About)
        self.gl_context = (self._standalone.describe() if self._standalone is not None
                           else "the caller's context")
        self.programs = ProgramCache(self.ctx, on_release=self._forget_program)
        # Both bounded (least recently drawn first out), so a session of edits to mesh_params
        # or light types holds no more GPU memory at its end than at its start.
        self._meshes: OrderedDict[tuple, _Mesh] = OrderedDict()
        self._vaos: dict[tuple, moderngl.VertexArray] = {}  # (mesh key, program glo)
        # uniform buffers by (block, object slot), each with the bytes last written to it
        self._ubos: dict[tuple[str, int], tuple[moderngl.Buffer, bytes]] = {}
        self._records: OrderedDict[tuple, bytes] = OrderedDict()  # _packed
        # The last frame's inputs and what was made from them (_draw).
        self._features, self._view, self._clip = _Memo(), _Memo(), _Memo()
        self._lights, self._fog = _Memo(), _Memo()
        self._slots: list[_ObjectSlot] = []
        self._fbo: tuple[tuple, tuple] | None = None  # (size, dtype), (fbo, colour, depth)
        self.mesh_uploads = 0  # how many meshes went to the GPU (tests check it stays put)
        # What frames wrote: buffer writes by block name (tests check that a frame of the
        # same scene writes nothing and an edit only what it changed).
        self.writes: Counter[str] = Counter()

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

    def _packed(self, key: tuple, make) -> bytes:
        """The bytes of a uniform block record, `make()`d once per key: a frame that changes
        nothing (the viewer redrawing, an orbit moving only the camera) packs nothing again.
        Keys are the frozen scene values the record is made from."""
        try:
            data = self._records.get(key)
        except TypeError:  # an unhashable value somewhere: pack every time
            return make().tobytes()
        if data is None:
            data = make().tobytes()
            self._records[key] = data
            while len(self._records) > RECORD_CACHE_SIZE:
                self._records.popitem(last=False)
        else:
            self._records.move_to_end(key)
        return data

    def _upload(self, block: str, data: bytes, slot: int = 0) -> None:
        """Bind the buffer of (`block`, `slot`) to the block's binding point, writing `data`
        into it only if it holds other bytes. (The binding is set every time: it is the
        context's, and the viewer's context is shared with imgui.)"""
        entry = self._ubos.get((block, slot))
        if entry is None or entry[0].size < len(data):
            if entry is not None:
                entry[0].release()
            entry = (self.ctx.buffer(reserve=max(len(data), 256)), b"")
        buf = entry[0]
        if entry[1] != data:
            buf.write(data)
            entry = (buf, data)
            self.writes[block] += 1
        self._ubos[block, slot] = entry
        buf.bind_to_uniform_block(layout.BINDINGS[block], size=len(data))

    def _trim_slots(self, n_objects: int) -> None:
        """Forget the object slots (and release their buffers) beyond this scene's objects."""
        while len(self._slots) > n_objects:
            self._slots.pop()
            for block in ("ObjectBlock", "MaterialBlock"):
                entry = self._ubos.pop((block, len(self._slots)), None)
                if entry is not None:
                    entry[0].release()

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
        if self._standalone is None:
            yield
            return
        with self._standalone.current():
            yield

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
        if features is None:  # the camera and the background are no capability: an orbit
            # keeps its Features (and ProgramCache.get its program key) from frame to frame
            features = self._features.get(_capability_fields(scene),
                                          lambda: Features.from_scene(scene))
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

        # Each block made again only when what it is made from changed, and written only
        # when its bytes changed (_Memo, _upload).
        made: list = []  # light_slots, made once if a record is made at all

        def slots() -> list[tuple[int, EyeLight]]:
            if not made:
                made.append(light_slots(scene, features) if features.lighting else [])
            return made[0]

        if features.lighting and "LightsBlock" in program:
            self._upload("LightsBlock", self._lights.get(
                (scene.lighting, scene.lights, scene.camera, features),
                lambda: self._packed(("lights", scene.lighting, scene.lights, scene.camera,
                                      features),
                                     lambda: pack_lights(scene, features, slots()))))
        if features.fog is not None:
            self._upload("FogBlock", self._fog.get((scene.fog,),
                                                   lambda: pack_fog(scene.fog).tobytes()))

        camera, aspect = scene.camera, width / height
        view = self._view.get((camera,), lambda: view_from_world(camera))
        clip_view = self._clip.get((camera, aspect), lambda: clip_from_view(camera, aspect))
        faces = uses_face_attributes(features)
        while len(self._slots) < len(scene.objects):
            self._slots.append(_ObjectSlot())
        in_use = set()
        for k, obj in enumerate(scene.objects):
            slot = self._slots[k]
            self._upload("ObjectBlock", slot.transforms.get(
                (camera, aspect, obj, faces),
                lambda o=obj: pack_object(view, clip_view, o, faces).tobytes()), k)
            self._upload("MaterialBlock", slot.material.get(
                (obj, scene.lighting, scene.lights, scene.light_model, features),
                lambda o=obj: self._packed(
                    ("material", o, scene.lighting, scene.lights, scene.light_model, features),
                    lambda: pack_material(o, scene, features, slots()))), k)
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
            mesh_key = _mesh_key(obj, faces)  # stats an OBJ file: it may change on disk
            in_use.add(mesh_key)
            self._vao(program, mesh_key, obj, faces).render(moderngl.TRIANGLES)

        self._trim_meshes(in_use)
        self._trim_slots(len(scene.objects))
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
            rgba = rows_from_gl(fbo.read(components=4), width, height)
            depth = rows_from_gl(fbo.read(components=1, attachment=-1, dtype="f4"), width,
                                 height, 1, np.float32, np.float64)
        seconds = time.perf_counter() - t0
        return Frame(rgba, depth, seconds,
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
            return rows_from_gl(fbo.read(components=4, dtype="f4"), width, height, 4,
                                np.float32)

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
            for buf, _ in self._ubos.values():
                buf.release()
            self._vaos.clear()
            self._meshes.clear()
            self._ubos.clear()
            self._slots.clear()
            self._release_framebuffer(unbind=True)
            self.programs.release()
        if self._standalone is not None:
            self._standalone.release()  # the context, and the hidden window it may live in
            self._standalone = None

    def close(self) -> None:
        """What every renderer has (app/renderers.py): here moderngl's `release`."""
        self.release()
