"""The overlays of one view, drawn over its picture with imgui (never into it): the lights'
glyphs (app/ui/overlays.py), the wireframe and normals layer (app/ui/geometry_layer.py),
and the gizmo that grabs the selected light (ImGuizmo, which imgui-bundle ships): its
arrows and centre square move a point light or a spot (GL_POSITION), its rings turn a spot
(GL_SPOT_DIRECTION) or a directional light (GL_POSITION with w = 0).

    ov = Overlays(ctx, retired)                   one per viewer (the view set keeps it)
    ov.begin_frame()                              before the views window
    scene = ov.draw(f, name, dl, pos, (iw, ih))   after the view's picture; a drag edits
    ov.dragging                                   a gizmo is held: one undo step for it

What each view shows is `ui.overlays[view]`: a set of "lights", "wire", "vertex_normals",
"face_normals". The difference view never gets any: it compares rendered pixels.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from imgui_bundle import imgui
from imgui_bundle.imguizmo import im_guizmo as gizmo

from ...core.model import Scene
from ...core.spaces import clip_from_view, normalize, view_from_world
from ..geometry_layer import Composite, GeometryLayer
from ..overlays import Glyph, aimed_at, arrow_tail, light_glyphs
from .ab_split import ABSplit

OVERLAID_VIEWS = ("gpu", "cpu", "fixed")  # never "diff"
KINDS = ("lights", "wire", "vertex_normals", "face_normals")
GEOMETRY = ("wire", "vertex_normals", "face_normals")
PICK_RADIUS = 12.0  # screen pixels from a glyph's anchor that a click selects its light
AIM_RADIUS = 10.0  # screen pixels from a spot's aim point that a press grabs it
GIZMO_SIZE = 0.22  # of the view's height (ImGuizmo's clip-space size)
CONE = (1.0, 0.9, 0.45)
OUTLINE = (0.0, 0.0, 0.0, 0.65)


def _u32(rgb, alpha: float = 1.0) -> int:
    return imgui.get_color_u32(imgui.ImVec4(float(rgb[0]), float(rgb[1]), float(rgb[2]),
                                            alpha))


def _column_major(m: np.ndarray) -> gizmo.Matrix16:
    return gizmo.Matrix16([float(v) for v in np.asarray(m, dtype=np.float64).T.reshape(-1)])


def _matrix(values) -> np.ndarray:
    return np.asarray(list(values), dtype=np.float64).reshape(4, 4).T


def light_frame(scene: Scene, index: int) -> tuple[np.ndarray, int]:
    """The gizmo's matrix for light `index` (its columns: two axes across the light's
    direction, the direction, the place) and the operations it offers (ImGuizmo's bits)."""
    light = scene.lights[index]
    t = gizmo.OPERATION
    if light.type == "directional":
        axis = normalize(np.asarray(light.direction, dtype=np.float64))
        origin, ops = arrow_tail(scene, light), int(t.rotate)
    else:
        axis = normalize(np.asarray(light.spot_direction, dtype=np.float64))
        origin = np.asarray(light.position, dtype=np.float64)
        ops = int(t.translate) | (int(t.rotate) if light.type == "spot" else 0)
    helper = np.array([0.0, 1.0, 0.0]) if abs(axis[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u = normalize(np.cross(helper, axis))
    v = np.cross(axis, u)
    m = np.identity(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = u, v, axis, origin
    if light.type == "point":
        m[:3, :3] = np.identity(3)  # a point light has no direction: the world's axes
    return m, ops


def moved_light(scene: Scene, index: int, before: np.ndarray, after: np.ndarray) -> Scene:
    """`scene` with light `index` as the gizmo left it: the place from the matrix's
    translation when that moved, the direction from its third column when it turned (a
    spot's GL_SPOT_DIRECTION keeps its length, a directional light's direction too)."""
    light = scene.lights[index]
    f32 = np.float32
    moved = not np.array_equal(before[:3, 3].astype(f32), after[:3, 3].astype(f32))
    turned = not np.array_equal(before[:3, :3].astype(f32), after[:3, :3].astype(f32))
    new = light
    if moved and light.type != "directional":
        new = replace(new, position=tuple(float(c) for c in after[:3, 3]))
    if turned and light.type != "point":
        axis = normalize(after[:3, 2])
        if light.type == "spot":
            n = float(np.linalg.norm(light.spot_direction)) or 1.0
            new = replace(new, spot_direction=tuple(float(c) * n for c in axis))
        else:
            n = float(np.linalg.norm(light.direction)) or 1.0
            new = replace(new, direction=tuple(float(c) * n for c in axis))
    if new == light:
        return scene
    lights = list(scene.lights)
    lights[index] = new
    return replace(scene, lights=tuple(lights))


class Overlays:
    def __init__(self, ctx, retired=None):
        self._ctx, self._retired = ctx, retired
        # one layer per view: imgui draws them all at the frame's end, so a view showing
        # other overlays than its neighbour needs a texture of its own
        self.layers: dict[str, GeometryLayer] = {}
        self.composites: dict[str, Composite] = {}  # each view's picture with its lines
        self.composited: set[str] = set()
        self._versions: dict[str, tuple] = {}  # each view's picture, last frame
        self.ab = ABSplit(ctx, retired)  # the gpu view against the lesson's own Scene
        self._glyphs: dict[tuple, list[Glyph]] = {}
        self.gizmo_using = False  # ImGuizmo's gizmo is held
        self.aiming: tuple[str, int] | None = None  # (view, light): a spot's aim point held
        self.over = False  # the mouse was over the gizmo at its last drawing
        self.gizmo_view: str | None = None  # where the gizmo was drawn last
        self.drawn: dict[str, dict] = {}  # per view, what this frame drew (tests read it)
        self.rects: dict[str, tuple] = {}  # each view's picture on screen, last drawn
        self.picked = False  # the press held on a view selected a light (no orbit)
        self.hidden = False  # this frame draws none: a window screenshot is read from it
        self.hide_now = False  # set before a frame whose window screenshot is asked already
        self._hide_next = False

    @property
    def dragging(self) -> bool:
        """A light is being dragged (the gizmo or a spot's aim point): one undo step."""
        return self.gizmo_using or self.aiming is not None

    @property
    def held(self) -> bool:
        """Something over the views is held: a light, or the A/B divider."""
        return self.dragging or self.ab.held

    def ready_for_shot(self, keep: bool) -> bool:
        """At the end of a frame with a window screenshot waiting: True when it may be
        read now (no overlay drawn, or `keep` them); else the next frame draws none and
        the shot waits for it."""
        if keep or not any(d.get("kinds") for d in self.drawn.values()) or self.hidden:
            return True
        self._hide_next = True
        return False

    def begin_frame(self) -> None:
        self.hidden, self._hide_next = self._hide_next or self.hide_now, False
        self.hide_now = False
        gizmo.begin_frame()
        gizmo.set_gizmo_size_clip_space(GIZMO_SIZE)
        self.drawn = {}
        self.composited: set[str] = set()  # the views whose picture came with its lines

    def glyphs(self, scene: Scene, size) -> list[Glyph]:
        """The lights' glyphs of `scene` at `size`; the last few kept (the A/B split draws
        two scenes' every frame)."""
        key = (scene.lights, scene.objects, scene.camera, tuple(size))
        got = self._glyphs.get(key)
        if got is None:
            got = self._glyphs[key] = light_glyphs(scene, size)
            while len(self._glyphs) > 4:
                self._glyphs.pop(next(iter(self._glyphs)))
        return got

    def layer(self, view: str) -> GeometryLayer:
        if view not in self.layers:
            self.layers[view] = GeometryLayer(self._ctx, self._retired)
        return self.layers[view]

    def picture(self, f, name: str, dl, p0, p1, texture, flip: bool, version) -> None:
        """View `name`'s picture (`texture`; `flip`: a framebuffer's, row 0 at the bottom;
        `version` changes when its content does): as it is, or, with the wireframe or
        normals asked for, the copy with the lines over it (Composite), drawn instead."""
        shown = f.pc.ui.overlays.get(name, set()) if name in OVERLAID_VIEWS else set()
        # a picture that changed since the last frame (a drag) is drawn as it is and the
        # lines over it (ov.draw): copying it too would cost llvmpipe a third quad a frame
        changing = self._versions.get(name) != (texture.glo, version)
        self._versions[name] = (texture.glo, version)
        if self.hidden or not self.wants_geometry(shown) or changing:
            uv0, uv1 = (imgui.ImVec2(0, 1), imgui.ImVec2(1, 0)) if flip else \
                (imgui.ImVec2(0, 0), imgui.ImVec2(1, 1))
            dl.add_image(imgui.ImTextureRef(texture.glo), p0, p1, uv0, uv1)
            return
        layer = self.layer(name)
        size = (int(round(p1.x - p0.x)), int(round(p1.y - p0.y)))
        layer.draw(f.scene, size, "wire" in shown, "vertex_normals" in shown,
                   "face_normals" in shown)
        if name not in self.composites:
            self.composites[name] = Composite(self._ctx, self._retired)
        comp = self.composites[name]
        comp.draw(texture, flip, version, layer)
        dl.add_image(imgui.ImTextureRef(comp.texture.glo), p0, p1, imgui.ImVec2(0, 1),
                     imgui.ImVec2(1, 0))
        self.composited.add(name)

    def wants_geometry(self, shown: set[str]) -> bool:
        return any(k in shown for k in GEOMETRY)

    def draw(self, f, name: str, dl, pos, image: tuple[float, float]) -> Scene:
        """The overlays `f.pc.ui.overlays[name]` asks for over view `name`, whose picture is
        at `pos` (its top left, screen pixels) and `image` (width, height) on screen."""
        ui = f.pc.ui
        shown = ui.overlays.get(name, set()) if name in OVERLAID_VIEWS else set()
        if self.hidden:
            shown = set()
        iw, ih = image
        p0, p1 = imgui.ImVec2(pos.x, pos.y), imgui.ImVec2(pos.x + iw, pos.y + ih)
        record: dict = {"kinds": sorted(shown)}
        self.drawn[name] = record
        self.rects[name] = (p0.x, p0.y, p1.x, p1.y)
        if not shown:
            return f.scene
        dl.push_clip_rect(p0, p1, True)
        if self.wants_geometry(shown):
            layer = self.layer(name)
            if name not in self.composited:  # the lines over the picture (a changing one, or
                # none yet), as a layer of their own
                size = (int(round(iw)), int(round(ih)))
                layer.draw(f.scene, size, "wire" in shown, "vertex_normals" in shown,
                           "face_normals" in shown)
                dl.add_image(imgui.ImTextureRef(layer.texture.glo), p0, p1,
                             imgui.ImVec2(0, 1), imgui.ImVec2(1, 0))
            record["layer"] = dict(layer.counts)
        scene = f.scene
        if "lights" in shown and scene.lights:
            rw, rh = f.size
            glyphs = self.glyphs(scene, (rw, rh))
            sx, sy = iw / rw, ih / rh
            selected = ui.selected_light
            split = self.ab.divider_x(f, name, pos, image)
            if split is not None:  # each half its own scene's lights
                dl.push_clip_rect(p0, imgui.ImVec2(split, p1.y), True)
            for g in glyphs:
                draw_glyph(dl, g, pos, sx, sy, g.index == selected, image)
            if split is not None:
                dl.pop_clip_rect()
                dl.push_clip_rect(imgui.ImVec2(split, p0.y), p1, True)
                for g in self.glyphs(self.ab.other(f), (rw, rh)):
                    draw_glyph(dl, g, pos, sx, sy, False, image)
                dl.pop_clip_rect()
            record["glyphs"] = [(g.index, g.kind,
                                 None if g.anchor is None else
                                 (pos.x + g.anchor[0] * sx, pos.y + g.anchor[1] * sy))
                                for g in glyphs]
        dl.pop_clip_rect()
        return scene

    def pick(self, f, name: str, pos, image, mouse) -> int | None:
        """The light whose glyph anchor is within PICK_RADIUS of `mouse` in view `name`."""
        ui = f.pc.ui
        if "lights" not in ui.overlays.get(name, set()) or name not in OVERLAID_VIEWS:
            return None
        return self.nearest(f, "anchor", pos, image, mouse, PICK_RADIUS)

    def nearest(self, f, point: str, pos, image, mouse, radius: float) -> int | None:
        """The light whose glyph's `point` ("anchor": the bulb, "aim": a spot's aim point)
        is nearest `mouse` on screen, within `radius` px; None if none is."""
        rw, rh = f.size
        iw, ih = image
        best, best_d = None, radius
        for g in self.glyphs(f.scene, (rw, rh)):
            xy = getattr(g, point)
            if xy is None:
                continue
            d = math.hypot(pos.x + xy[0] * iw / rw - mouse.x, pos.y + xy[1] * ih / rh - mouse.y)
            if d <= best_d:
                best, best_d = g.index, d
        return best

    def grab(self, f, name: str, dl, pos, image) -> Scene:
        """The gizmo of the selected light over view `name` (the one the mouse is in, or
        where a drag began); a drag edits the light in `f.scene` and returns the Scene."""
        ui = f.pc.ui
        scene = f.scene
        i = ui.selected_light
        if self.hidden or not (0 <= i < len(scene.lights)) or not scene.lights[i].enabled:
            self.gizmo_using = self.over = False
            return scene
        iw, ih = image
        rw, rh = f.size
        gizmo.set_drawlist(dl)
        gizmo.set_rect(pos.x, pos.y, iw, ih)
        gizmo.push_id(name)
        view = _column_major(view_from_world(scene.camera))
        proj = _column_major(clip_from_view(scene.camera, rw / rh))
        # ImGuizmo keeps the drag's start itself: it is given the light's matrix each frame
        # and moves it by what the mouse did since the last one. A spot gets two gizmos,
        # translate and rotate (the binding's OPERATION takes no combination of them).
        m, ops = light_frame(scene, i)
        changed, after = False, m
        using = over = False
        for part in (gizmo.OPERATION.translate, gizmo.OPERATION.rotate):
            if not ops & int(part):
                continue
            gizmo.push_id(int(part))
            matrix = _column_major(after)
            if gizmo.manipulate(view, proj, part, gizmo.MODE.world, matrix):
                changed, after = True, _matrix(matrix.values)
            using |= gizmo.is_using()
            over |= gizmo.is_over()
            gizmo.pop_id()
        self.gizmo_using, self.over = using, over
        gizmo.pop_id()
        self.gizmo_view = name
        if changed:
            scene = moved_light(scene, i, m, after)
        f.pc.w.values[f"gizmo.{name}"] = {"light": i, "using": self.dragging,
                                            "over": self.over}
        return scene

    def aim(self, f, name: str, pos, image) -> bool:
        """A spot's aim point (where its axis meets the scene) dragged in view `name`: the
        axis follows the mouse onto the surface under it. True while this view's press is
        aiming (the view's own orbit stays out of it); the new Scene is in `f.scene`."""
        ui = f.pc.ui
        io = imgui.get_io()
        iw, ih = image
        rw, rh = f.size
        mouse = io.mouse_pos
        if self.aiming is None:
            if not (imgui.is_mouse_clicked(0) and imgui.is_window_hovered()
                    and "lights" in ui.overlays.get(name, set()) and name in OVERLAID_VIEWS):
                return False
            index = self.nearest(f, "aim", pos, image, mouse, AIM_RADIUS)
            if index is None:
                return False
            self.aiming = (name, index)
            ui.selected_light = index
        if self.aiming[0] != name:
            return False
        index = self.aiming[1]
        if not io.mouse_down[0] or index >= len(f.scene.lights):
            self.aiming = None
            return False
        light = f.scene.lights[index]
        xy = ((mouse.x - pos.x) * rw / iw, (mouse.y - pos.y) * rh / ih)
        direction = aimed_at(f.scene, (rw, rh), xy, light)
        if direction is not None and light.type == "spot":
            lights = list(f.scene.lights)
            lights[index] = replace(light, spot_direction=direction)
            f.scene = replace(f.scene, lights=tuple(lights))
        return True

    def release(self) -> None:
        for layer in (*self.layers.values(), *self.composites.values()):
            layer.release()
        self.layers.clear()
        self.composites.clear()
        self.ab.release()


def draw_glyph(dl, g: Glyph, pos, sx: float, sy: float, selected: bool,
               image: tuple[float, float] | None = None) -> None:
    """One light's glyph: the lines and loops (a dark stroke under a bright one, so they
    read on a white floor and on black), then its bulb or arrow head; a light outside the
    picture (`image`: its size on screen) gets a marker at the edge pointing to it."""
    def pt(xy):
        return imgui.ImVec2(pos.x + float(xy[0]) * sx, pos.y + float(xy[1]) * sy)

    bright = _u32(CONE, 0.95)
    dark = _u32(OUTLINE[:3], OUTLINE[3])
    width = 2.0 if selected else 1.4
    for run in g.lines:
        pts = [pt(p) for p in run]
        dl.add_polyline(pts, dark, width + 2.0, 0)
        dl.add_polyline(pts, bright, width, 0)
    for run in g.loops:
        pts = [pt(p) for p in run]
        dl.add_polyline(pts, dark, width + 2.0, 0)
        dl.add_polyline(pts, bright, width, 0)
    if g.aim is not None:  # a spot's aim point: grab it to point the spot elsewhere
        a = pt(g.aim)
        dl.add_circle_filled(a, 6.0, dark, 16)
        dl.add_circle(a, 6.0, bright, 16, 2.0)
        dl.add_circle_filled(a, 2.0, bright, 8)
    for head in g.heads:
        a, b, c = (pt(p) for p in head)
        dl.add_triangle_filled(a, b, c, bright)
        dl.add_triangle(a, b, c, dark, 1.0)
    if g.anchor is None:
        return
    centre = pt(g.anchor)
    if image is not None and not (pos.x <= centre.x <= pos.x + image[0]
                                  and pos.y <= centre.y <= pos.y + image[1]):
        edge_marker(dl, g, pos, image, centre, bright, dark)
        return
    r = 7.0 if g.kind != "directional" else 4.0
    if g.kind != "directional":  # a bulb: rays, then the glass in the light's colour
        for k in range(8):
            a = k * math.pi / 4
            d = imgui.ImVec2(math.cos(a), math.sin(a))
            dl.add_line(imgui.ImVec2(centre.x + d.x * (r + 2), centre.y + d.y * (r + 2)),
                        imgui.ImVec2(centre.x + d.x * (r + 6), centre.y + d.y * (r + 6)),
                        bright, 1.5)
    dl.add_circle_filled(centre, r + 1.5, dark, 20)
    dl.add_circle_filled(centre, r, _u32(_visible(g.color)), 20)
    if selected:
        dl.add_circle(centre, r + 9.0, _u32((1.0, 1.0, 1.0), 0.9), 24, 1.5)
    dl.add_text(imgui.ImVec2(centre.x + r + 6, centre.y - r - 14), bright, str(g.index))


def edge_marker(dl, g: Glyph, pos, image, at, bright, dark) -> None:
    """A light out of the picture: a triangle at the picture's edge, pointing to it, and
    the light's number (its lines already run towards it)."""
    iw, ih = image
    cx, cy = pos.x + iw / 2, pos.y + ih / 2
    dx, dy = at.x - cx, at.y - cy
    n = math.hypot(dx, dy) or 1.0
    ux, uy = dx / n, dy / n
    inset = 12.0
    t = min((iw / 2 - inset) / abs(ux) if ux else math.inf,
            (ih / 2 - inset) / abs(uy) if uy else math.inf)
    x, y = cx + ux * t, cy + uy * t
    size = 9.0
    tip = imgui.ImVec2(x + ux * size, y + uy * size)
    bx, by = x - ux * size * 0.4, y - uy * size * 0.4  # the base's middle
    left = imgui.ImVec2(bx - uy * size * 0.7, by + ux * size * 0.7)
    right = imgui.ImVec2(bx + uy * size * 0.7, by - ux * size * 0.7)
    dl.add_triangle_filled(tip, left, right, bright)
    dl.add_triangle(tip, left, right, dark, 1.5)
    dl.add_text(imgui.ImVec2(x - ux * 22 - 4, y - uy * 22 - 8), bright, str(g.index))


def _visible(rgb) -> tuple[float, float, float]:
    """A light's colour as the bulb shows it: a black or very dark light (GL_LIGHT1..7's
    default) still shows as a grey bulb."""
    m = max(rgb)
    if m < 0.25:
        return (0.45, 0.45, 0.45)
    return tuple(c / m for c in rgb)  # type: ignore[return-value]
