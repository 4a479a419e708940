"""The views' overlays (issue 22): the lights' glyphs, the wireframe and the normals are
drawn over the pictures, never into them; the wires are the triangles the rasterizer gets;
dragging a light's gizmo or a spot's aim point moves the light by what the mouse did, and
one Ctrl+Z takes the drag back. Real pyglet events on the headless viewer."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from pyglet.window import key, mouse

from app.core.mesh import build_mesh
from app.core.model import Camera, Light, Object, Scene, Shading
from app.ui.overlays import Projector, light_glyphs, scene_triangles
from app.ui.panels.overlay_view import light_frame, moved_light
from tests.ui.conftest import press_key, show, spot_scene, wait_cpu

ALL = {"lights", "wire", "vertex_normals", "face_normals"}


@pytest.fixture
def ov(app):
    """The viewer with the overlays as they start, put back after the test."""
    before = {k: set(v) for k, v in app.ui.overlays.items()}
    yield app
    app.ui.overlays = before
    app.ui.shot_overlays = False


def frames(app):
    """The gpu view's framebuffer, the cpu view's frame and the difference, once current."""
    assert wait_cpu(app, 60)
    app.step(force=True)
    return (app.views.gpu.read(), app.views.cpu.shown.frame.rgba8.copy(),
            app.views.diff.rgba8.copy())


def point_scene() -> Scene:
    base = spot_scene()
    return replace(base, lights=(Light(type="point", position=(0.6, 1.4, 0.8)),))


@pytest.mark.parametrize("make", [spot_scene, point_scene])
def test_overlays_never_change_a_rendered_pixel(ov, make):
    app = ov
    show(app, make(), {"lights"})
    for v in ("gpu", "cpu", "fixed"):
        app.ui.overlays[v] = set()
    bare = frames(app)
    for v in ("gpu", "cpu"):
        app.ui.overlays[v] = set(ALL)
    app.session.scene = replace(app.session.scene)  # an equal Scene: nothing to render
    app.step(force=True)
    drawn = app.views.overlays.drawn
    # the overlays were drawn over both views...
    for v in ("gpu", "cpu"):
        assert drawn[v]["glyphs"] and drawn[v]["layer"]["edges"] > 0, drawn[v]
        assert drawn[v]["layer"]["vertex_normals"] > 0 and drawn[v]["layer"]["face_normals"] > 0
    assert not drawn["diff"]["kinds"]  # never over the difference
    # ...and the frames are the same bits
    with_them = frames(app)
    for a, b in zip(bare, with_them, strict=True):
        assert np.array_equal(a, b)
    # a view screenshot is the renderer's frame: no overlay in it either
    shot = app.views.gpu_frame(app.session.scene, app.render_size).rgba8
    assert np.array_equal(shot, bare[0])


def view_region(rgba, app, view):
    x0, y0, x1, y1 = (int(round(v)) for v in app.widgets.rects[f"view.{view}"])
    return rgba[y0:y1, x0:x1, :3].astype(int)


def test_a_window_screenshot_leaves_the_overlays_out_unless_asked(ov, tmp_path):
    from app.core.frame import read_png  # noqa: PLC0415  (only this test reads PNGs)

    app = ov
    app.ui.shot_dir = tmp_path
    show(app, spot_scene(), {"lights"})
    assert wait_cpu(app, 60)

    def window_shot():
        future = app.screenshot("window")
        for _ in range(4):
            app.step(force=True)
        return read_png(future.result(timeout=30))[0]

    for v in ("gpu", "cpu"):
        app.ui.overlays[v] = set()
    bare = window_shot()
    for v in ("gpu", "cpu"):
        app.ui.overlays[v] = {"lights", "wire"}
    left_out = window_shot()
    app.ui.shot_overlays = True
    kept = window_shot()
    for v in ("gpu", "cpu"):
        assert np.array_equal(view_region(bare, app, v), view_region(left_out, app, v))
        changed = np.abs(view_region(kept, app, v) - view_region(bare, app, v)).max(axis=2)
        assert (changed > 30).sum() > 500  # the wires and the cone are in this one


def test_the_wireframe_is_the_rasterizers_triangles(ov):
    app = ov
    plane = Object(mesh="plane", mesh_params=(("divisions", 3), ("size", 3.0)),
                   rotate=(60.0, 20.0, 0.0))
    sphere = Object(mesh="sphere", mesh_params=(("rings", 6), ("segments", 8)),
                    translate=(0.0, 0.0, 0.6), scale=(0.4, 0.4, 0.4))
    scene = Scene(camera=Camera(eye=(0.0, 0.0, 5.0)), shading=Shading(model="flat"),
                  objects=(plane, sphere), background=(0.0, 0.0, 0.0, 1.0))
    show(app, scene, {"lights"})
    app.ui.overlays.update(gpu={"wire"}, cpu={"lights"})
    app.step(force=True)
    layer = app.views.overlays.layers["gpu"]
    counts = app.views.overlays.drawn["gpu"]["layer"]
    # as many triangles as the gpu renderer draws (its index buffers), three edges each
    meshes = [build_mesh(o.mesh, o.mesh_params) for o in scene.objects]
    triangles = sum(len(m.triangles) for m in meshes)
    drawn = app.views.gpu.renderer._meshes
    uploaded = sum(m.count for k, m in drawn.items()
                   if any(k[:2] == (o.mesh, o.mesh_params) for o in scene.objects))
    assert counts["triangles"] == triangles == uploaded // 3
    assert counts["edges"] == 3 * triangles

    # every wire pixel lies on a projected edge of those triangles, and the plane's edges
    # in front of the sphere's silhouette are all drawn
    rgba = layer.read()
    h, w = rgba.shape[:2]
    p = Projector(scene.camera, (w, h))
    tris = scene_triangles(scene)
    px = p.pixels(tris.reshape(-1, 3)).reshape(-1, 3, 2)
    segs = np.concatenate([np.stack([px[:, k], px[:, (k + 1) % 3]], axis=1)
                           for k in range(3)])
    lit = np.argwhere(rgba[..., 3] > 0)[:, ::-1] + 0.5  # (x, y) pixel centres
    assert len(lit) > 300

    def distance(points, segs):
        a, b = segs[:, 0][None], segs[:, 1][None]
        ab = b - a
        t = np.clip(((points[:, None] - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1),
                                                                      1e-9), 0, 1)
        return np.linalg.norm(points[:, None] - (a + t[..., None] * ab), axis=-1).min(axis=1)

    assert np.percentile(distance(lit, segs), 99.5) <= 1.5
    plane_segs = segs[np.r_[0:18, triangles:triangles + 18, 2 * triangles:2 * triangles + 18]]
    for s in plane_segs:  # the plane lies behind the sphere: outside its disc, all shown
        mid = (s[0] + s[1]) / 2
        c = p.pixels(np.array([[0.0, 0.0, 0.6]]))[0]
        if np.linalg.norm(mid - c) < 0.5 * w * 0.4:
            continue
        near = np.abs(lit - mid).max(axis=1) <= 1.5
        assert near.any(), (s, mid)


def glyph_at(app, view: str, index: int = 0, what: str = "anchor"):
    """Where light `index`'s glyph anchor (or a spot's aim point) is on screen, in
    pyglet's coordinates (y up)."""
    rw, rh = app.render_size
    g = next(g for g in light_glyphs(app.session.scene, (rw, rh)) if g.index == index)
    x0, y0, x1, y1 = app.widgets.rects[f"view.{view}"]
    xy = getattr(g, what)
    x, y = x0 + xy[0] * (x1 - x0) / rw, y0 + xy[1] * (y1 - y0) / rh
    return x, app.window.height - y


def drag_mouse(app, x, y, dx, dy, steps: int = 5):
    ev = app.window.dispatch_event
    ev("on_mouse_motion", x, y, 0, 0)
    for _ in range(3):  # imgui settles what is hovered (ImGuizmo waits for it)
        app.step(force=True)
    ev("on_mouse_press", x, y, mouse.LEFT, 0)
    app.step(force=True)
    for k in range(1, steps + 1):
        ev("on_mouse_drag", x + dx * k / steps, y + dy * k / steps, dx / steps, dy / steps,
           mouse.LEFT, 0)
        app.step(force=True)
    ev("on_mouse_release", x + dx, y + dy, mouse.LEFT, 0)
    app.step(force=True)
    app.step(force=True)


def eye_depth(scene, point):
    return float((Projector(scene.camera, (1, 1)).view @ np.r_[point, 1.0])[2])


def test_dragging_a_lights_gizmo_moves_it_by_the_dragged_amount_and_undoes_in_one_step(ov):
    app = ov
    show(app, point_scene(), {"lights", "shading", "material", "formula", "inspector"})
    app.session.track(False)
    before = app.session.scene
    x, y = glyph_at(app, "gpu")
    drag_mouse(app, x, y, 40.0, -25.0)
    after = app.session.scene
    moved = np.array(after.lights[0].position)
    assert not np.allclose(moved, before.lights[0].position)
    assert after.camera == before.camera  # the press went to the gizmo, not the orbit
    # the light is now under the mouse, at the depth it had (ImGuizmo's screen plane)
    nx, ny = glyph_at(app, "gpu")
    assert abs(nx - (x + 40.0)) < 0.6 and abs(ny - (y - 25.0)) < 0.6
    assert abs(eye_depth(after, moved) - eye_depth(before, before.lights[0].position)) < 1e-4
    # the cpu view follows, as for a slider
    assert wait_cpu(app, 60)
    assert app.views.cpu.shown.scene is after or app.views.cpu.shown.scene == after
    press_key(app, key.Z, key.MOD_CTRL)
    assert app.session.scene == before


def test_dragging_a_spots_aim_point_points_its_axis_there_and_undoes_in_one_step(ov):
    app = ov
    show(app, spot_scene(), {"lights"})
    app.session.track(False)
    before = app.session.scene
    x, y = glyph_at(app, "cpu", what="aim")
    drag_mouse(app, x, y, 30.0, 20.0)
    after = app.session.scene
    assert after.lights[0].position == before.lights[0].position
    assert after.lights[0].spot_direction != before.lights[0].spot_direction
    assert after.camera == before.camera
    nx, ny = glyph_at(app, "cpu", what="aim")
    assert abs(nx - (x + 30.0)) < 1.0 and abs(ny - (y + 20.0)) < 1.0
    # its length is kept: only the direction changed
    assert np.isclose(np.linalg.norm(after.lights[0].spot_direction),
                      np.linalg.norm(before.lights[0].spot_direction))
    press_key(app, key.Z, key.MOD_CTRL)
    assert app.session.scene == before


def test_the_gizmos_rotation_turns_a_spots_direction_and_keeps_its_length():
    scene = spot_scene()
    m, _ = light_frame(scene, 0)
    turn = np.identity(4)
    a = np.radians(20.0)
    turn[:3, :3] = [[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]]
    after = m.copy()
    after[:3, :3] = turn[:3, :3] @ m[:3, :3]
    out = moved_light(scene, 0, m, after).lights[0]
    old = np.array(scene.lights[0].spot_direction)
    new = np.array(out.spot_direction)
    assert out.position == scene.lights[0].position
    assert np.isclose(np.linalg.norm(new), np.linalg.norm(old))
    assert np.allclose(new, turn[:3, :3] @ old)


@pytest.mark.parametrize("view", ["gpu", "cpu"])
def test_a_view_with_its_wires_shows_its_own_picture_under_them(ov, view):
    """The picture and its lines are drawn together into a copy (Composite): off the lines
    it is the view's picture, enlarged with nearest filtering, the right way up."""
    app = ov
    show(app, spot_scene(), {"lights"})
    app.ui.overlays.update(gpu=set(), cpu=set())
    app.ui.overlays[view] = {"wire"}
    assert wait_cpu(app, 60)
    for _ in range(2):
        app.step(force=True)
    comp = app.views.overlays.composites[view]
    layer = app.views.overlays.layers[view]
    w, h = comp.size
    got = np.frombuffer(comp.fbo.read(components=4, alignment=1), np.uint8).reshape(h, w, 4)
    got = got[::-1, :, :3]  # row 0 at the top
    lines = layer.read()[..., 3] > 0
    picture = app.views.gpu.read() if view == "gpu" else app.views.cpu.shown.frame.rgba8
    ph, pw = picture.shape[:2]
    rows = ((np.arange(h) + 0.5) * ph / h).astype(int)
    cols = ((np.arange(w) + 0.5) * pw / w).astype(int)
    expected = picture[rows][:, cols, :3]
    off = ~lines
    assert lines.sum() > 500 and off.sum() > 0.5 * w * h
    same = (np.abs(got.astype(int) - expected.astype(int)).max(axis=2) <= 1)[off]
    assert same.mean() > 0.99, same.mean()
    on = got[lines].astype(int) - expected[lines].astype(int)
    assert np.abs(on).max(axis=1).mean() > 40  # and the lines are over it
