"""Seeded random scenes over the whole parameter space the renderers share: every light
type, materials, attenuation, spots, fog modes, blending, two-sided lighting, local viewer."""

from __future__ import annotations

import math

import numpy as np

from app.core.model import (
    BLEND_FACTORS,
    FOG_MODES,
    Blend,
    Camera,
    ColorMaterial,
    Fog,
    Light,
    LightModel,
    Material,
    Object,
    Scene,
    Shading,
)

MESHES = (
    ("sphere", (("rings", 10), ("segments", 20))),
    ("torus", (("rings", 12), ("segments", 24))),
    ("cube", ()),
    ("teapot", (("tessellation", 4),)),
    ("icosphere", (("subdivisions", 2),)),
)


def _color(rng, lo=0.0, hi=1.0, alpha=1.0):
    return (*(float(v) for v in rng.uniform(lo, hi, 3)), alpha)


def _material(rng, alpha=1.0, min_shininess=0.0) -> Material:
    return Material(ambient=_color(rng, 0, 0.4), diffuse=_color(rng, 0.1, 1.0, alpha),
                    specular=_color(rng, 0, 1), emission=_color(rng, 0, 0.15)
                    if rng.random() < 0.3 else (0.0, 0.0, 0.0, 1.0),
                    shininess=max(float(rng.choice([0.0, rng.uniform(1, 128), 128.0])),
                                  min_shininess))


def _light(rng, kind: str) -> Light:
    strength = float(rng.uniform(0.3, 1.0))
    common = dict(ambient=_color(rng, 0, 0.15), diffuse=(*(strength * rng.uniform(0.5, 1, 3)), 1),
                  specular=_color(rng, 0.3, 1))
    common["diffuse"] = tuple(float(v) for v in common["diffuse"])
    if kind == "directional":
        d = rng.normal(size=3)
        d[2] = abs(d[2]) + 0.3
        return Light(direction=tuple(float(v) for v in d), **common)
    p = rng.uniform(-3, 3, 3)
    p[2] = abs(p[2]) + 1.0
    att = dict(constant_attenuation=float(rng.uniform(0.3, 1.0)),
               linear_attenuation=float(rng.uniform(0, 0.3)),
               quadratic_attenuation=float(rng.uniform(0, 0.1)))
    if kind == "point":
        return Light(type="point", position=tuple(float(v) for v in p), **att, **common)
    aim = -p + rng.normal(scale=0.5, size=3)
    return Light(type="spot", position=tuple(float(v) for v in p),
                 spot_direction=tuple(float(v) for v in aim),
                 spot_cutoff=float(rng.uniform(15, 90)), spot_exponent=float(rng.uniform(0, 40)),
                 **att, **common)


def random_scene(seed: int, shading_models=("flat", "gouraud", "phong"),
                 specular_models=("blinn", "phong"), avoid_mesa_deviations: bool = False) -> Scene:
    """avoid_mesa_deviations keeps out the two places where Mesa's fixed function departs
    from GL 2.1 (tests/fixed/test_mesa_deviations.py pins both): shininess exactly 0, and
    a separate specular colour under fog (Mesa fogs the colour sum unclamped, where GL 2.1,
    3.9 clamps it first)."""
    min_shininess = 0.5 if avoid_mesa_deviations else 0.0
    rng = np.random.default_rng(seed)
    kinds = ["directional", "point", "spot"]
    lights = tuple(_light(rng, kinds[(seed + i) % 3]) for i in range(int(rng.integers(1, 4))))
    objects = []
    for i in range(int(rng.integers(1, 4))):
        mesh, params = MESHES[int(rng.integers(len(MESHES)))]
        blended = i > 0 and rng.random() < 0.4
        blend = None
        if blended:
            src = str(rng.choice(BLEND_FACTORS))
            dst = str(rng.choice([f for f in BLEND_FACTORS if f != "SRC_ALPHA_SATURATE"]))
            blend = Blend(src, dst)
        cm = ColorMaterial("front_and_back", str(rng.choice(["diffuse", "ambient_and_diffuse"]))) \
            if rng.random() < 0.2 else None
        a = 2 * math.pi * i / 3
        objects.append(Object(
            mesh=mesh, mesh_params=params,
            translate=(1.3 * math.cos(a) * (i > 0), 0.9 * math.sin(a) * (i > 0), -0.5 * i),
            rotate=tuple(float(v) for v in rng.uniform(0, 360, 3)),
            scale=(0.8,) * 3,
            material=_material(rng, float(rng.uniform(0.3, 0.9)) if blended else 1.0,
                               min_shininess),
            color=_color(rng), color_material=cm, blend=blend, depth_mask=not blended))
    fog = None
    if rng.random() < 0.5:
        mode = str(rng.choice(FOG_MODES))
        fog = Fog(mode=mode, color=_color(rng), density=float(rng.uniform(0.02, 0.3)),
                  start=float(rng.uniform(1, 4)), end=float(rng.uniform(6, 12)))
    separate_specular = bool(rng.random() < 0.3)
    if avoid_mesa_deviations and fog is not None:
        separate_specular = False
    return Scene(
        camera=Camera(eye=(0.0, 0.8, 5.0), fov_y=50.0, near=1.0, far=20.0),
        shading=Shading(model=str(rng.choice(shading_models)),
                        specular=str(rng.choice(specular_models))),
        light_model=LightModel(ambient=_color(rng, 0, 0.3), local_viewer=bool(rng.random() < 0.5),
                               two_side=bool(rng.random() < 0.3),
                               separate_specular=separate_specular),
        lights=lights, objects=tuple(objects), fog=fog, background=_color(rng, 0, 0.5),
    )
