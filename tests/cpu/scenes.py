"""Small scenes built in code for analytic tests: a camera on +z looking at the origin."""

from __future__ import annotations

from app.core.model import Camera, Light, LightModel, Material, Object, Scene, Shading

BLACK = (0.0, 0.0, 0.0, 1.0)
NO_LIGHT_MATERIAL = Material(ambient=BLACK, diffuse=(0.0, 0.0, 0.0, 1.0), specular=BLACK)
SIZE = (33, 33)  # odd: the centre pixel's centre is exactly on the optical axis
CENTRE = (16, 16)


def facing_triangle_scene(material: Material, lights=(), ambient=BLACK, shading="gouraud",
                          specular="blinn", fog=None, lecture=(), local_viewer=False,
                          mesh_size: float = 2.0) -> Scene:
    """A large triangle in the z = 0 plane, normal +z, seen from (0, 0, 3)."""
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 3.0), fov_y=60.0, near=0.5, far=20.0),
        shading=Shading(model=shading, specular=specular),
        light_model=LightModel(ambient=ambient, local_viewer=local_viewer),
        lights=tuple(lights),
        objects=(Object(mesh="triangle", mesh_params=(("size", mesh_size),), material=material),),
        fog=fog,
        background=BLACK,
        lecture_form=frozenset(lecture),
    )


def white_light(**kw) -> Light:
    return Light(ambient=BLACK, diffuse=(1.0, 1.0, 1.0, 1.0), specular=(1.0, 1.0, 1.0, 1.0), **kw)
