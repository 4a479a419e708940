"""Small scenes and closed-form helpers for the gpu tests: the triangle (mesh "triangle",
z = 0, normal +z) or a sphere, seen from GL's default-like camera at (0, 0, 4)."""

from __future__ import annotations

import numpy as np

from app.core.model import Camera, Light, LightModel, Material, Object, Scene, Shading

SIZE = (64, 64)
CENTER = (32, 32)  # (x, y), row 0 at the top
TOLERANCE = 1  # 8-bit levels for closed forms (float32 against exact rounding)

SPHERE = (("rings", 12), ("segments", 24))
GOLD_DIFFUSE = (0.780392, 0.568627, 0.113725, 1.0)
BLACK = (0.0, 0.0, 0.0, 1.0)
WHITE = (1.0, 1.0, 1.0, 1.0)
DARK = Material(ambient=BLACK, diffuse=BLACK, specular=BLACK, emission=BLACK)
GL_MATERIAL = Material()  # GL's default material
GL_LIGHTS = (Light(),)  # GL_LIGHT0 alone, GL's defaults


def white_light(**kw) -> Light:
    return Light(**{"ambient": BLACK, "diffuse": WHITE, "specular": WHITE, **kw})


def triangle_scene(material: Material = GL_MATERIAL, lights=GL_LIGHTS, shading="gouraud",
                   specular="blinn", ambient=(0.2, 0.2, 0.2, 1.0), obj=None,
                   **scene_kw) -> Scene:
    """One triangle at z = 0 facing +z, seen from (0, 0, 4)."""
    return Scene(
        shading=scene_kw.pop("shading_", Shading(model=shading, specular=specular)),
        light_model=scene_kw.pop("light_model", LightModel(ambient=ambient)),
        lights=tuple(lights),
        objects=(Object(mesh="triangle", material=material, **(obj or {})),),
        **scene_kw,
    )


def sphere_scene(material: Material = GL_MATERIAL, lights=GL_LIGHTS, params=SPHERE,
                 **scene_kw) -> Scene:
    return Scene(objects=(Object(mesh="sphere", mesh_params=params, material=material),),
                 lights=tuple(lights), **scene_kw)


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def to8(rgba) -> np.ndarray:
    return np.floor(np.clip(np.asarray(rgba, dtype=float), 0, 1) * 255 + 0.5).astype(int)


def assert_pixel(frame, expected, at=CENTER, what="", channels=3, tol=TOLERANCE):
    """Compare the pixel at (x, y) with a closed form (floats in [0, 1]); print both."""
    x, y = at
    got = frame.rgba8[y, x][:channels].astype(int)
    want = to8(expected)[:channels]
    assert np.all(np.abs(got - want) <= tol), (
        f"{what}: pixel {at} is {got.tolist()}, closed form {want.tolist()} "
        f"({np.round(np.asarray(expected, dtype=float), 5).tolist()})"
    )


def surface_point(camera: Camera, size, at, plane_z: float = 0.0) -> np.ndarray:
    """The world point on the plane z = plane_z seen through the centre of pixel (x, y),
    row 0 at the top."""
    from app.core.spaces import clip_from_view, view_from_world  # noqa: PLC0415

    w, h = size
    x, y = at
    nx, ny = (x + 0.5) / w * 2 - 1, 1 - (y + 0.5) / h * 2
    world_from_clip = np.linalg.inv(clip_from_view(camera, w / h) @ view_from_world(camera))
    near = world_from_clip @ np.array([nx, ny, -1.0, 1.0])
    far = world_from_clip @ np.array([nx, ny, 1.0, 1.0])
    near, far = near[:3] / near[3], far[:3] / far[3]
    t = (plane_z - near[2]) / (far[2] - near[2])
    return near + t * (far - near)
