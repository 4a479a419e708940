"""Depth test LESS in draw order, the depth mask, and transparent objects in both orders."""

from __future__ import annotations

import numpy as np

from app.core.model import Blend, Camera, LightModel, Material, Object, Scene
from app.cpu.pipeline import CpuRenderer

BLACK = (0.0, 0.0, 0.0, 1.0)


def emissive(rgb, alpha=1.0):
    return Material(ambient=BLACK, diffuse=(0, 0, 0, alpha), specular=BLACK, emission=(*rgb, 1))


def quad(z, rgb, alpha=1.0, blend=None, depth_mask=True):
    return Object(mesh="triangle", mesh_params=(("size", 3.0),), translate=(0, 0, z),
                  material=emissive(rgb, alpha), blend=blend, depth_mask=depth_mask)


def scene(*objects):
    return Scene(camera=Camera(eye=(0, 0, 3)), light_model=LightModel(ambient=BLACK), lights=(),
                 objects=objects, background=BLACK)


def centre(s):
    return CpuRenderer().render(s, (9, 9)).rgba8[4, 4, :3].tolist()


def test_nearer_object_wins_whatever_the_draw_order():
    near, far = quad(0.5, (1, 0, 0)), quad(-0.5, (0, 0, 1))
    assert centre(scene(near, far)) == [255, 0, 0]
    assert centre(scene(far, near)) == [255, 0, 0]


def test_equal_depth_keeps_the_first_drawn_under_less():
    assert centre(scene(quad(0, (1, 0, 0)), quad(0, (0, 1, 0)))) == [255, 0, 0]


def test_without_depth_writes_a_later_far_object_paints_over():
    near = quad(0.5, (1, 0, 0), depth_mask=False)
    assert centre(scene(near, quad(-0.5, (0, 0, 1)))) == [0, 0, 255]


ALPHA = Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")


def test_transparent_back_to_front_blends_both_layers():
    opaque = quad(-1.0, (0, 0, 1))
    a = quad(0.0, (1, 0, 0), 0.5, ALPHA, depth_mask=False)
    b = quad(0.5, (0, 1, 0), 0.5, ALPHA, depth_mask=False)
    got = np.array(centre(scene(opaque, a, b)))
    # blue, then red at 50 %, then green at 50 %: (0.25, 0.5, 0.25)
    assert np.abs(got - [64, 128, 64]).max() <= 1


def test_transparent_drawn_front_to_back_with_depth_writes_hides_the_farther_one():
    opaque = quad(-1.0, (0, 0, 1))
    near = quad(0.5, (0, 1, 0), 0.5, ALPHA, depth_mask=True)
    far = quad(0.0, (1, 0, 0), 0.5, ALPHA, depth_mask=True)
    got = np.array(centre(scene(opaque, near, far)))
    # the wrong order of the lecture's slide: the red layer fails the depth test
    assert np.abs(got - [0, 128, 128]).max() <= 1


def test_the_opaque_fast_path_equals_the_general_in_order_path():
    # All-opaque scenes resolve depth with one scatter-min; adding a blended object that
    # lands outside the view sends the same scene through the general path.
    from dataclasses import replace  # noqa: PLC0415

    from tests.parity.random_scenes import random_scene  # noqa: PLC0415

    for seed in range(6):
        base = random_scene(seed)
        opaque = replace(base, objects=tuple(replace(o, blend=None, depth_mask=True)
                                             for o in base.objects))
        away = quad(0.0, (1, 1, 1), 0.5, ALPHA)
        general = replace(opaque, objects=(*opaque.objects,
                                           replace(away, translate=(100.0, 0.0, 0.0))))
        a = CpuRenderer().render(opaque, (64, 64))
        b = CpuRenderer().render(general, (64, 64))
        assert np.array_equal(a.rgba8, b.rgba8), f"seed {seed}"
        assert np.array_equal(a.depth, b.depth)


def test_a_reused_geometry_pass_shades_with_the_new_scenes_materials():
    # Same geometry, new emission: the re-shade must see the new material.
    from dataclasses import replace  # noqa: PLC0415

    r = CpuRenderer()
    first = scene(quad(0.0, (0.2, 0.2, 0.2)))
    r.render(first, (9, 9))
    glowing = replace(first, objects=(replace(first.objects[0], material=emissive((1, 0, 0))),))
    assert r.render(glowing, (9, 9)).rgba8[4, 4, :3].tolist() == [255, 0, 0]


def test_a_scene_with_nothing_in_view_or_no_objects_is_the_background():
    from dataclasses import replace  # noqa: PLC0415

    empty = replace(scene(quad(0.0, (1, 0, 0))), objects=(), background=(0.2, 0.4, 0.6, 1.0))
    assert CpuRenderer().render(empty, (4, 4)).rgba8[0, 0].tolist() == [51, 102, 153, 255]
    away = replace(empty, objects=(replace(quad(0.0, (1, 0, 0), 0.5, ALPHA),
                                           translate=(100.0, 0.0, 0.0)),))
    assert CpuRenderer().render(away, (4, 4)).rgba8[0, 0].tolist() == [51, 102, 153, 255]


def test_equal_depths_at_some_pixels_keep_the_first_drawn_in_the_opaque_fast_path():
    # Coplanar quads of two sizes: where both cover a pixel (a depth tie) the first drawn
    # stays, elsewhere each is alone; the same as the general in-order path, both orders.
    from dataclasses import replace  # noqa: PLC0415

    big, small = quad(0.0, (1, 0, 0)), replace(quad(0.0, (0, 1, 0)), scale=(0.5, 0.5, 1.0))
    away = replace(quad(0.0, (1, 1, 1), 0.5, ALPHA), translate=(100.0, 0.0, 0.0))
    for objects in ((big, small), (small, big)):
        fast = CpuRenderer().render(scene(*objects), (32, 32))
        general = CpuRenderer().render(scene(*objects, away), (32, 32))
        assert np.array_equal(fast.rgba8, general.rgba8)
        first = objects[0].material.emission[:3]
        assert fast.rgba8[16, 16, :3].tolist() == [255 * c for c in first]
