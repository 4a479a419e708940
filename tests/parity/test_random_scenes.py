"""gpu and fixed against the cpu reference on seeded random scenes: within 3/255 per channel
away from silhouettes (SEMANTICS.md, "Tolerances")."""

from __future__ import annotations

from dataclasses import replace

import pytest

from app.analysis.compare_cmd import fixed_applies, run_compare

from .random_scenes import random_scene

SIZE = (96, 96)
TOLERANCE = 3  # 1/255 units


@pytest.mark.parametrize("seed", range(12))
def test_gpu_matches_cpu_on_random_scenes(seed):
    scene = random_scene(seed)
    result = run_compare(scene, SIZE, renderers=("cpu", "gpu"))
    m = result["metrics"]["gpu"]
    assert m.max_abs <= TOLERANCE, f"seed {seed}: {m}\n{scene}"


@pytest.mark.parametrize("seed", range(12))
def test_fixed_matches_cpu_on_random_scenes(seed):
    scene = random_scene(100 + seed, shading_models=("flat", "gouraud"),
                         specular_models=("blinn",), avoid_mesa_deviations=True)
    assert fixed_applies(scene)[0]
    result = run_compare(scene, SIZE, renderers=("cpu", "fixed"))
    m = result["metrics"]["fixed"]
    assert m.max_abs <= TOLERANCE, f"seed {100 + seed}: {m}\n{scene}"


def test_random_scenes_cover_every_light_type_fog_mode_and_blending():
    scenes = [random_scene(s) for s in range(12)] + [random_scene(100 + s) for s in range(12)]
    kinds = {light.type for s in scenes for light in s.lights}
    fogs = {s.fog.mode for s in scenes if s.fog is not None}
    blends = [o.blend for s in scenes for o in s.objects if o.blend is not None]
    assert kinds == {"directional", "point", "spot"}
    assert fogs == {"linear", "exp", "exp2"}
    assert len(blends) >= 3
    assert replace(scenes[0]) == scenes[0]  # frozen values: equal copies
