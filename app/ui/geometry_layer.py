"""The wireframe and the normals of a Scene, drawn with GL into a texture of their own that
the views window lays over a view's picture (transparent where nothing is drawn): never
into the gpu view's framebuffer, so no rendered pixel, difference or comparison sees them.

    layer = GeometryLayer(ctx, retired)
    layer.draw(scene, (w, h), wire=True, vertex_normals=False, face_normals=False)
    layer.texture.glo, layer.counts         the lines alone (transparent); what was drawn
    shown = Composite(ctx, retired)
    shown.draw(picture_texture, flip, version, layer)   the view's picture with the lines
    shown.texture.glo                       what imgui draws instead of the picture

The wires are the triangles the rasterizer gets: every object's `build_mesh` triangles (the
ones the gpu renderer uploads), transformed by the same gluLookAt and gluPerspective, each
drawn as its three edges. Lines behind the scene's surfaces are hidden by a depth pass of
those triangles pushed slightly back (glPolygonOffset), so a line on a surface shows and a
line behind it does not. The layer is drawn at the view's size on screen, not its render
size: 1-pixel lines stay sharp over an enlarged 32x32 picture.
"""

from __future__ import annotations

import moderngl
import numpy as np

from ..core.spaces import clip_from_view, view_from_world
from .overlays import normal_segments, object_triangles, scene_bounds

VERTEX_SHADER = """
#version 330
uniform mat4 u_clip_from_world;
in vec3 in_pos;
void main() { gl_Position = u_clip_from_world * vec4(in_pos, 1.0); }
"""
FRAGMENT_SHADER = """
#version 330
uniform vec4 u_color;
out vec4 f_color;
void main() { f_color = u_color; }
"""

QUAD_VERTEX = """
#version 330
uniform int u_flip;
out vec2 v_uv;
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);  // a triangle over the target
    v_uv = u_flip == 1 ? p : vec2(p.x, 1.0 - p.y);  // (0, 0) .. (1, 1) over the target
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
"""
QUAD_FRAGMENT = """
#version 330
uniform sampler2D u_image;
in vec2 v_uv;
out vec4 f_color;
void main() { f_color = texture(u_image, v_uv); }
"""

WIRE_COLOR = (0.35, 0.95, 1.0, 0.85)
VERTEX_NORMAL_COLOR = (1.0, 0.85, 0.25, 0.95)
FACE_NORMAL_COLOR = (1.0, 0.35, 0.85, 0.95)
NORMAL_LENGTH = 0.07  # of the scene's radius


def edges(triangles: np.ndarray) -> np.ndarray:
    """(T, 3, 3) triangles -> (3T, 2, 3) their edges 01, 12, 20 (a shared edge twice: it
    is two triangles' edge, and drawn twice it looks the same)."""
    return np.stack([triangles, np.roll(triangles, -1, axis=1)], axis=2).reshape(-1, 2, 3)


class GeometryLayer:
    def __init__(self, ctx, retired=None):
        self._mgl = moderngl
        self.ctx = ctx
        self.retired = retired
        self.program = ctx.program(vertex_shader=VERTEX_SHADER,
                                   fragment_shader=FRAGMENT_SHADER)
        self.size: tuple[int, int] | None = None
        self.texture = self.depth = self.fbo = None
        self.key: tuple | None = None  # what the texture holds
        self.counts: dict[str, int] = {}
        self.draws = 0
        self._buffers: list = []

    def _ensure(self, size: tuple[int, int]) -> None:
        size = (max(1, int(size[0])), max(1, int(size[1])))
        if size == self.size:
            return
        self._release_targets()
        self.size = size
        self.texture = self.ctx.texture(size, 4)
        self.texture.filter = (self._mgl.NEAREST, self._mgl.NEAREST)
        self.depth = self.ctx.depth_renderbuffer(size)
        self.fbo = self.ctx.framebuffer(color_attachments=[self.texture],
                                        depth_attachment=self.depth)
        self.key = None

    def draw(self, scene, size, wire: bool, vertex_normals: bool = False,
             face_normals: bool = False) -> bool:
        """Draw what is asked unless the texture holds it already; True when it drew."""
        key = (scene.objects, scene.camera, tuple(size), wire, vertex_normals, face_normals)
        if self.key is not None and self.key == key:
            return False
        self._ensure(size)
        mgl, ctx = self._mgl, self.ctx
        w, h = self.size
        m = (clip_from_view(scene.camera, w / h) @ view_from_world(scene.camera))
        self.program["u_clip_from_world"].write(np.asarray(m.T, dtype="f4").tobytes())
        self.fbo.use()
        self.fbo.viewport = (0, 0, w, h)
        self.fbo.depth_mask = True
        self.fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.enable(mgl.DEPTH_TEST)
        ctx.depth_func = "<="
        ctx.disable(mgl.BLEND)
        ctx.disable(mgl.CULL_FACE)
        # the surfaces, depth only, pushed back a little so that their own edges pass
        self.fbo.color_mask = (False, False, False, False)
        self.fbo.use()  # moderngl sets a framebuffer's colour mask when it binds it
        ctx.polygon_offset = (1.0, 2.0)
        opaque = [object_triangles(o) for o in scene.objects if o.blend is None]
        if opaque:
            self._lines_or_triangles(np.concatenate(opaque).reshape(-1, 3), mgl.TRIANGLES)
        ctx.polygon_offset = (0.0, 0.0)
        self.fbo.color_mask = (True, True, True, True)
        self.fbo.use()
        self.counts = {"triangles": 0, "edges": 0, "vertex_normals": 0, "face_normals": 0}
        if wire:
            tris = [object_triangles(o) for o in scene.objects]
            t = np.concatenate(tris) if tris else np.zeros((0, 3, 3))
            e = edges(t)
            self.counts["triangles"], self.counts["edges"] = len(t), len(e)
            self._color(WIRE_COLOR)
            self._lines_or_triangles(e.reshape(-1, 3), mgl.LINES)
        length = NORMAL_LENGTH * scene_bounds(scene)[1]
        for asked, which, color in ((vertex_normals, "vertex", VERTEX_NORMAL_COLOR),
                                    (face_normals, "face", FACE_NORMAL_COLOR)):
            if asked:
                seg = normal_segments(scene, which, length)
                self.counts[f"{which}_normals"] = len(seg)
                self._color(color)
                self._lines_or_triangles(seg.reshape(-1, 3), mgl.LINES)
        ctx.disable(mgl.DEPTH_TEST)
        ctx.depth_func = "<"
        ctx.screen.use()
        self.key = key
        self.draws += 1
        return True

    def _color(self, rgba) -> None:
        self.program["u_color"].value = tuple(float(c) for c in rgba)

    def _lines_or_triangles(self, points: np.ndarray, mode) -> None:
        if not len(points):
            return
        buf = self.ctx.buffer(np.ascontiguousarray(points, dtype="f4").tobytes())
        vao = self.ctx.vertex_array(self.program, [(buf, "3f", "in_pos")])
        vao.render(mode)
        vao.release()
        buf.release()

    def read(self) -> np.ndarray:
        """The layer as RGBA8, row 0 at the top (for tests)."""
        w, h = self.size
        data = self.fbo.read(components=4, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(h, w, 4)[::-1].copy()

    def _release_targets(self) -> None:
        for obj in (self.fbo, self.texture, self.depth):
            if obj is not None:
                if self.retired is not None:
                    self.retired.later(obj)
                else:
                    obj.release()
        self.fbo = self.texture = self.depth = None
        self.size = None

    def release(self) -> None:
        self.retired = None
        self._release_targets()
        self.program.release()


class Composite:
    """A view's picture with its layer's lines over it, in a texture of its own that imgui
    draws instead of the picture: the lines cost llvmpipe nothing on a frame that changes
    nothing (a second, mostly transparent quad over each picture cost 13 ms a redraw at
    1920x1080 in presentation). Drawn again only when the picture or the layer changes;
    the picture's own texture is only read."""

    def __init__(self, ctx, retired=None):
        self.ctx = ctx
        self.retired = retired
        self.program = ctx.program(vertex_shader=QUAD_VERTEX, fragment_shader=QUAD_FRAGMENT)
        self.vao = ctx.vertex_array(self.program, [])
        self.size: tuple[int, int] | None = None
        self.texture = self.fbo = None
        self.key: tuple | None = None
        self.draws = 0

    def _ensure(self, size) -> None:
        if size == self.size:
            return
        for obj in (self.fbo, self.texture):
            if obj is not None:
                (self.retired.later if self.retired is not None else type(obj).release)(obj)
        self.size = size
        self.texture = self.ctx.texture(size, 4)
        self.texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.texture.swizzle = "RGB1"  # shown opaque, as the picture is
        self.fbo = self.ctx.framebuffer(color_attachments=[self.texture])
        self.key = None

    def draw(self, picture, flip: bool, version, layer: GeometryLayer) -> bool:
        """`picture` (a moderngl texture; `flip`: its row 0 is the bottom, a framebuffer's)
        scaled to the layer's size, nearest, then the layer's lines blended over it."""
        key = (picture.glo, version, flip, layer.key, layer.draws)
        if key == self.key:
            return False
        self._ensure(layer.size)
        ctx = self.ctx
        self.fbo.use()
        self.fbo.viewport = (0, 0, *layer.size)
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.BLEND)
        picture.use(location=0)
        self.program["u_image"].value = 0
        self.program["u_flip"].value = 1 if flip else 0
        self.vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.enable(moderngl.BLEND)  # the lines, transparent around them, over the picture
        ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA)
        layer.texture.use(location=0)
        self.program["u_flip"].value = 1
        self.vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.disable(moderngl.BLEND)
        ctx.screen.use()
        self.key = key
        self.draws += 1
        return True

    def release(self) -> None:
        for obj in (self.fbo, self.texture):
            if obj is not None:
                obj.release()
        self.fbo = self.texture = None
        self.vao.release()
        self.program.release()
