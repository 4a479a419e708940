"""The frame (issue 26): a frame makes again only what its scene changed and writes only the
bytes that changed, and what it keeps never shows a stale picture."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from app.core.model import Blend, Fog, Light, Material, Object

from .scenes import SPHERE, sphere_scene


def _scene():
    lights = (Light(type="point", position=(2.0, 3.0, 4.0), linear_attenuation=0.1),
              Light(direction=(-1.0, 0.5, 0.3), diffuse=(0.3, 0.3, 0.5, 1.0)))
    gold = Material(ambient=(0.25, 0.2, 0.07, 1.0), diffuse=(0.75, 0.6, 0.23, 1.0),
                    specular=(0.63, 0.56, 0.37, 1.0), shininess=51.2)
    scene = sphere_scene(gold, lights=lights)
    second = Object(mesh="sphere", mesh_params=SPHERE, material=gold, translate=(1.2, 0.0, -1.0),
                    scale=(0.5, 0.5, 0.5))
    return replace(scene, objects=(*scene.objects, second))


@pytest.fixture
def renderer(ctx):
    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    r = GpuRenderer(ctx)
    yield r
    r.release()


def _writes(renderer, scene, size=(16, 16)) -> dict[str, int]:
    before = renderer.writes.copy()
    renderer.render(scene, size)
    return {k: v for k, v in (renderer.writes - before).items() if v}


def test_a_frame_of_the_same_scene_writes_nothing(renderer):
    scene = _scene()
    first = _writes(renderer, scene)
    assert first == {"LightsBlock": 1, "MaterialBlock": 2, "ObjectBlock": 2}
    assert _writes(renderer, scene) == {}
    assert _writes(renderer, replace(scene)) == {}, "an equal scene is the same scene"


def test_an_edit_writes_only_what_it_changed(renderer):
    scene = _scene()
    renderer.render(scene, (16, 16))
    a, b = scene.objects
    # a colour of the second object: its MaterialBlock alone
    recoloured = replace(scene, objects=(a, replace(b, material=replace(
        b.material, diffuse=(0.1, 0.8, 0.2, 1.0)))))
    assert _writes(renderer, recoloured) == {"MaterialBlock": 1}
    # the camera: the lights in eye space and every object's transforms, no material
    moved = replace(recoloured, camera=replace(scene.camera, eye=(0.5, 0.3, 4.0)))
    assert _writes(renderer, moved) == {"LightsBlock": 1, "ObjectBlock": 2}
    # a light's colour: the products in every MaterialBlock, not where the lights are
    lit = replace(moved, lights=(replace(moved.lights[0], diffuse=(1.0, 0.5, 0.5, 1.0)),
                                 moved.lights[1]))
    assert _writes(renderer, lit) == {"MaterialBlock": 2}
    # one object moved: its transforms
    shifted = replace(lit, objects=(lit.objects[0], replace(lit.objects[1],
                                                            translate=(1.0, 0.2, -1.0))))
    assert _writes(renderer, shifted) == {"ObjectBlock": 1}
    # a new size: the projection, so every object's transforms
    assert _writes(renderer, shifted, (24, 16)) == {"ObjectBlock": 2}


def test_an_orbit_keeps_the_features_and_the_program(renderer):
    """The camera and the background are not capabilities: the renderer keeps its Features
    across them (the same object, so the program cache does not hash it again)."""
    from app.core.features import Features  # noqa: PLC0415

    scene = _scene()
    renderer.render(scene, (16, 16))
    kept = renderer._features.value
    for other in (replace(scene, camera=replace(scene.camera, eye=(3.0, 1.0, 1.0), fov_y=20.0)),
                  replace(scene, background=(0.3, 0.2, 0.1, 1.0))):
        assert Features.from_scene(other) == kept
        renderer.render(other, (16, 16))
        assert renderer._features.value is kept
    renderer.render(replace(scene, fog=Fog()), (16, 16))
    assert renderer._features.value.fog == "exp"


def test_nothing_kept_shows_a_stale_picture(renderer, ctx):
    """Every frame of a walk through edits (the same scene again, an orbit, colours, an
    object added and removed, fog on and off, lights changing type, blending, the size) is
    the picture a new renderer draws of that scene."""
    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    scene = _scene()
    a, b = scene.objects
    walk = [
        scene, scene,
        replace(scene, camera=replace(scene.camera, eye=(1.0, 0.5, 3.5))),
        replace(scene, objects=(a,)),
        scene,
        replace(scene, objects=(b, a)),
        replace(scene, objects=(a, replace(b, blend=Blend("SRC_ALPHA", "ONE"),
                                           color=(0.2, 0.9, 0.4, 0.5)))),
        replace(scene, fog=Fog(mode="linear", start=2.0, end=6.0)),
        replace(scene, fog=Fog(mode="linear", start=2.0, end=5.0)),
        replace(scene, lights=(replace(scene.lights[0], type="spot", spot_cutoff=25.0),
                               scene.lights[1])),
        replace(scene, lights=(replace(scene.lights[0], linear_attenuation=0.0,
                                       quadratic_attenuation=0.2), scene.lights[1])),
        replace(scene, light_model=replace(scene.light_model, ambient=(0.6, 0.1, 0.1, 1.0))),
        replace(scene, lighting=False),
        scene,
    ]
    for k, s in enumerate(walk):
        for size in ((20, 20), (28, 20)):
            got = renderer.render(s, size).rgba8
            fresh = GpuRenderer(ctx)
            want = fresh.render(s, size).rgba8
            fresh.release()
            assert np.array_equal(got, want), f"frame {k} at {size} differs from a new renderer's"
    # lights, fog, and an ObjectBlock and a MaterialBlock for each of the two objects
    assert len(renderer._slots) == 2 and len(renderer._ubos) <= 6
    renderer.render(replace(scene, objects=(a,)), (20, 20))
    assert len(renderer._slots) == 1 and ("MaterialBlock", 1) not in renderer._ubos


def test_a_program_released_from_the_cache_draws_the_same_picture_again(renderer,
                                                                        monkeypatch):
    """The blocks are the renderer's, not the program's: a program compiled again after
    the cache let it go draws from the buffers, and only the records the other program's
    frame replaced are written again (its lights and materials, not the transforms)."""
    from app.core.features import Features  # noqa: PLC0415
    from app.gpu import programs  # noqa: PLC0415

    monkeypatch.setattr(programs, "PROGRAM_CACHE_SIZE", 1)
    scene = _scene()
    first = renderer.render(scene, (16, 16)).rgba8
    renderer.render(scene, (16, 16), features=Features.everything("gouraud"))  # evicts it
    compiles = renderer.programs.compiles
    assert _writes(renderer, scene) == {"LightsBlock": 1, "MaterialBlock": 2}
    assert renderer.programs.compiles == compiles + 1
    assert np.array_equal(renderer.render(scene, (16, 16)).rgba8, first)
