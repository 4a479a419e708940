"""Where Mesa's fixed function (the outside oracle) departs from what we compute, pinned so a
change on either side is noticed. Each is documented in docs/DESIGN.md."""

from __future__ import annotations

import numpy as np

from app.core.model import Camera, Light, LightModel, Material, Object, Scene
from app.cpu.pipeline import CpuRenderer
from app.fixed.renderer import FixedRenderer

BLACK = (0.0, 0.0, 0.0, 1.0)


def test_shininess_exactly_zero_changes_mesas_specular_but_not_ours():
    # GL: (n (.) h)^0 = 1 wherever n . l > 0, so shininess 0 and 0.001 give almost the same
    # picture. Mesa's fixed function treats exactly 0 apart (it drops the specular term at
    # some vertices: 41/255 on this sphere, seen with Mesa 22.3.6 llvmpipe); with 0.001 it
    # agrees with the cpu reference. We follow GL; the random parity scenes avoid 0.
    from dataclasses import replace  # noqa: PLC0415

    light = Light(type="point", position=(1.44, -0.37, 3.76), ambient=BLACK,
                  diffuse=(0.25, 0.29, 0.38, 1), specular=(0.79, 0.61, 0.64, 1),
                  constant_attenuation=0.52, linear_attenuation=0.034,
                  quadratic_attenuation=0.025)
    material = Material(ambient=(0.05, 0.06, 0.39, 1), diffuse=(0.71, 0.64, 0.41, 1),
                        specular=(0.15, 0.02, 0.8, 1), shininess=0.0)
    scene = Scene(camera=Camera(eye=(0.0, 0.8, 5.0), fov_y=50.0, near=1.0, far=20.0),
                  lights=(light,),
                  objects=(Object(mesh="icosphere", mesh_params=(("subdivisions", 2),),
                                  rotate=(184.0, 353.8, 65.3), scale=(0.8, 0.8, 0.8),
                                  material=material),),
                  background=BLACK)
    tiny = replace(scene, objects=(replace(scene.objects[0],
                                           material=replace(material, shininess=1e-3)),))
    size = (96, 96)
    cpu0, cpu1 = (CpuRenderer().render(s, size).rgba8.astype(int) for s in (scene, tiny))
    fixed = FixedRenderer()
    fix0, fix1 = (fixed.render(s, size).rgba8.astype(int) for s in (scene, tiny))
    assert np.abs(cpu0 - cpu1).max() <= 1
    assert np.abs(fix1 - cpu1).max() <= 2
    assert np.abs(fix0 - fix1).max() > 10


def test_separate_specular_sum_is_not_clamped_before_fog_in_mesa():
    # GL 2.1 (3.9 Color Sum) clamps primary + secondary to [0, 1] before fog; Mesa's fixed
    # function fogs the unclamped sum. Primary 0.9 (emission) + secondary 0.5 (specular),
    # LINEAR fog with f = 0.5 at the triangle (z = 3, start 1, end 5), black fog:
    # GL: 0.5 * min(1.4, 1) = 0.5 -> 128;  Mesa: min(0.5 * 1.4, 1) = 0.7 -> 179.
    from app.core.model import Fog, Shading  # noqa: PLC0415

    scene = Scene(
        camera=Camera(eye=(0.0, 0.0, 3.0), fov_y=60.0),
        shading=Shading(model="gouraud"),
        light_model=LightModel(ambient=BLACK, separate_specular=True),
        lights=(Light(direction=(0.0, 0.0, 1.0), ambient=BLACK, diffuse=BLACK),),
        objects=(Object(mesh="triangle", mesh_params=(("size", 2.0),),
                        material=Material(ambient=BLACK, diffuse=(0, 0, 0, 1),
                                          specular=(0.5, 0.5, 0.5, 1), shininess=1.0,
                                          emission=(0.9, 0.9, 0.9, 1))),),
        fog=Fog(mode="linear", color=(0.0, 0.0, 0.0, 1.0), start=1.0, end=5.0),
        background=BLACK,
    )
    cpu = CpuRenderer().render(scene, (33, 33)).rgba8[16, 16, :3]
    fixed = FixedRenderer().render(scene, (33, 33)).rgba8[16, 16, :3]
    assert cpu.tolist() == [128, 128, 128]
    assert np.abs(fixed.astype(int) - 179).max() <= 1
