"""Programs: every Features a scene can produce compiles; a scene compiles only the code it
uses; the cache compiles each Features once and a slider never recompiles."""

from __future__ import annotations

import itertools
import re
from dataclasses import fields, replace

import moderngl
import pytest

from app.core.features import Features
from app.core.model import (
    ERRATA,
    INTERPOLATIONS,
    SHADING_MODELS,
    SPECULAR_MODELS,
    Blend,
    ColorMaterial,
    Fog,
    Light,
    LightModel,
    Material,
    Object,
    Scene,
    Shading,
)
from app.gpu import programs
from app.gpu.layout import lights_block
from app.gpu.programs import (
    ProgramCache,
    all_defines,
    define_block,
    glsl_symbols,
    preprocess,
    preprocessed_source,
    program_key,
    stage_source,
)

from .scenes import SPHERE


def make_scene(shading="gouraud", specular="blinn", interpolation="perspective",
               lights=(1, 0, 0), attenuation=False, fog=None, fog_radial=False, blending=False,
               two_side=False, local_viewer=False, color_material=False, emission=False,
               separate_specular=False, lighting=True, lecture=()) -> Scene:
    """A scene that uses exactly the capabilities named: what Features.from_scene sees."""
    n_dir, n_point, n_spot = lights
    att = {"linear_attenuation": 0.1} if attenuation else {}
    ls = (
        [Light(direction=(0.3, 0.4, 1.0))] * n_dir
        + [Light(type="point", position=(1.0, 2.0, 3.0), **att)] * n_point
        + [Light(type="spot", position=(0.0, 0.0, 3.0), spot_cutoff=30.0, spot_exponent=4.0,
                 **att)] * n_spot
    )
    material = Material(specular=(1.0, 1.0, 1.0, 1.0), shininess=20.0,
                        emission=(0.1, 0.0, 0.0, 1.0) if emission else (0.0, 0.0, 0.0, 1.0))
    obj = Object(mesh="sphere", mesh_params=SPHERE, material=material,
                 color=(0.2, 0.6, 0.3, 0.7),
                 color_material=ColorMaterial() if color_material else None,
                 blend=Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA") if blending else None)
    return Scene(
        shading=Shading(model=shading, specular=specular, interpolation=interpolation),
        light_model=LightModel(two_side=two_side, local_viewer=local_viewer,
                               separate_specular=separate_specular),
        lights=tuple(ls),
        objects=(obj,),
        fog=Fog(mode=fog, distance="radial" if fog_radial else "eye_z", start=2.0, end=6.0,
                density=0.2) if fog else None,
        lighting=lighting,
        lecture_form=frozenset(lecture),
    )


BASES = list(itertools.product(SHADING_MODELS, SPECULAR_MODELS, INTERPOLATIONS))
LIGHT_PATTERNS = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (2, 3, 3), (8, 0, 0)]
FLAGS = [
    {"lights": (1, 1, 1), "attenuation": True},
    {"fog": "linear"},
    {"fog": "exp"},
    {"fog": "exp2"},
    {"fog": "exp", "fog_radial": True},
    {"blending": True},
    {"two_side": True},
    {"local_viewer": True},
    {"color_material": True},
    {"emission": True},
    {"separate_specular": True},
    {"lighting": False},
    {"lighting": False, "fog": "linear", "fog_radial": True},
]
ERRATUM_SETUP = {"lights": (1, 1, 1), "attenuation": True, "fog": "exp"}
EVERYTHING = {"lights": (1, 1, 1), "attenuation": True, "fog": "exp2", "fog_radial": True,
              "blending": True, "two_side": True, "local_viewer": True, "color_material": True,
              "emission": True, "separate_specular": True}


def _check_all(gpu, cases) -> int:
    """Compile and draw (8x8) each case; report every failure at once."""
    failures = []
    for kw in cases:
        scene = make_scene(**kw)
        features = Features.from_scene(scene)
        try:
            program = gpu.programs.get(features)
            gpu.render(scene, (8, 8))
        except Exception as exc:  # noqa: BLE001  (collect, then fail with all of them)
            failures.append(f"{features.describe()}: {str(exc).strip()[:400]}")
            continue
        if ("FogBlock" in program) != (features.fog is not None):
            failures.append(f"{features.describe()}: FogBlock present = {'FogBlock' in program}")
        if ("LightsBlock" in program) != (features.n_lights > 0):
            failures.append(f"{features.describe()}: LightsBlock present = "
                            f"{'LightsBlock' in program}")
    assert not failures, "\n".join(failures)
    return len(cases)


@pytest.mark.slow
def test_every_light_pattern_compiles(gpu):
    cases = [dict(shading=s, specular=sp, lights=pattern)
             for s, sp, pattern in itertools.product(SHADING_MODELS, SPECULAR_MODELS,
                                                     LIGHT_PATTERNS)]
    # interpolation changes only the varyings' qualifiers
    cases += [dict(shading=s, specular=sp, interpolation="screen", lights=pattern)
              for s, sp in itertools.product(SHADING_MODELS, SPECULAR_MODELS)
              for pattern in ((1, 0, 0), (0, 0, 0))]
    assert _check_all(gpu, cases) == 48


@pytest.mark.slow
def test_each_flag_alone_compiles(gpu):
    cases = [dict(shading=s, specular=sp, **flag)
             for s, sp in itertools.product(SHADING_MODELS, SPECULAR_MODELS) for flag in FLAGS]
    _check_all(gpu, cases)


# Where each erratum changes code: (shading models, specular models) to compile it with.
ERRATUM_USE = {
    "E1": (SHADING_MODELS, ("blinn",)),
    "E2": (SHADING_MODELS, ("phong",)),
    "E3": (("gouraud",), SPECULAR_MODELS),
    "E4": (("gouraud",), ("blinn",)),
    "E5": (SHADING_MODELS, ("blinn",)),
    "E6": (SHADING_MODELS, ("phong",)),
    "E7": (SHADING_MODELS, ("blinn",)),
    "E8": (("flat",), SPECULAR_MODELS),
}


@pytest.mark.slow
def test_each_erratum_compiles(gpu):
    assert set(ERRATUM_USE) == set(ERRATA)
    cases = [dict(shading=s, specular=sp, lecture=(e,), **ERRATUM_SETUP)
             for e, (shadings, speculars) in ERRATUM_USE.items()
             for s, sp in itertools.product(shadings, speculars)]
    cases += [dict(lecture=(e,), lighting=False, fog=mode) for e in ERRATA
              for mode in ("linear", "exp")]
    _check_all(gpu, cases)


@pytest.mark.slow
def test_combinations_compile(gpu):
    cases = [dict(shading=s, specular=sp, interpolation=i, **EVERYTHING) for s, sp, i in BASES]
    cases += [dict(shading=s, specular=sp, interpolation=i, lecture=tuple(ERRATA), **EVERYTHING)
              for s, sp, i in BASES]
    cases += [dict(shading="flat", lecture=("E8", "E3"), lights=(0, 0, 3), attenuation=True,
                   fog="linear", two_side=True, separate_specular=True)]
    _check_all(gpu, cases)


def test_everything_features_compile(gpu):
    for shading in SHADING_MODELS:
        program = gpu.programs.get(Features.everything(shading))
        assert program["LightsBlock"].size == lights_block(8, 8, 8).itemsize


def test_feature_sets_are_reachable():
    """The combinations above are what from_scene makes of those scenes, not hand-made
    Features: e.g. asking for fog on an unlit scene keeps the fog, drops the lights."""
    f = Features.from_scene(make_scene(lighting=False, fog="linear", fog_radial=True))
    assert (f.lighting, f.n_lights, f.fog, f.fog_radial) == (False, 0, "linear", True)
    f = Features.from_scene(make_scene(**EVERYTHING))
    assert f.n_spot == 1 and f.attenuation and f.two_side and f.color_material


# --- Specialization -------------------------------------------------------------------------

# Calls and declarations that only spotlights, attenuation and fog need.
_SPOT_ATT_FOG = re.compile(
    r"\b(c_spot|d|fog_factor|apply_fog|fog_distance)\s*\(|\b(SpotLight|PointLight|FogBlock|"
    r"u_fog|spot_exponent|attenuation)\b"
)


def test_one_directional_light_compiles_no_spot_attenuation_or_fog(gpu):
    scene = make_scene(lights=(1, 0, 0))
    features = Features.from_scene(scene)
    assert features.n_lights == 1 and features.fog is None and not features.attenuation
    for stage in ("VERTEX_SHADER", "FRAGMENT_SHADER"):
        code = preprocessed_source(features, stage)
        found = sorted({m.group(0) for m in _SPOT_ATT_FOG.finditer(code)})
        assert not found, f"{stage} of a one-directional-light scene contains {found}"
        assert "i_diff(" in code and "DirectionalLight" in code
    # ... and the linked program agrees: no fog block, a lights block of one directional light
    program = gpu.programs.get(features)
    assert "FogBlock" not in program
    assert program["LightsBlock"].size == lights_block(1, 0, 0).itemsize == 16


def test_one_attenuated_point_light_compiles_only_what_it_uses():
    """Issue 26's scene (one point light, linear attenuation 0.1, infinite viewer, Blinn,
    Phong shading): no spot, two-sided, separate specular or local viewer code, and of d
    only the linear term (each uniform a fragment reads is a gather on llvmpipe)."""
    scene = make_scene(shading="phong", lights=(0, 1, 0), attenuation=True)
    features = Features.from_scene(scene)
    assert features.attenuation_terms == frozenset({"linear"})
    code = preprocessed_source(features, "FRAGMENT_SHADER")
    for name in ("c_spot", "SpotLight", "gl_FrontFacing", "BACK", "v_back", "normalize_floor(-p",
                 "s_att.x", "s_att.z", "fog"):
        assert name not in code, f"{name} in the program of {features.describe()}"
    assert "k += s_att.y * dist;" in code and "float k = 1.0;" in code
    # the terms each light has off (1, 0, 0), gathered over the scene's lights
    lights = (Light(type="point", constant_attenuation=0.5),
              Light(type="spot", quadratic_attenuation=0.2), Light(type="point"),
              Light(linear_attenuation=3.0))  # a directional light has no d
    f = Features.from_scene(replace(scene, lights=lights))
    assert f.attenuation_terms == frozenset({"constant", "quadratic"})
    code = preprocessed_source(f, "FRAGMENT_SHADER")
    assert "float k = s_att.x;" in code and "s_att.y" not in code and "s_att.z" in code
    # a Features made by hand with attenuation and no terms reads all three
    code = preprocessed_source(Features(n_point=1, attenuation=True), "FRAGMENT_SHADER")
    assert all(f"s_att.{c}" in code for c in "xyz")


@pytest.mark.parametrize("shading", SHADING_MODELS)
def test_attenuation_terms_left_out_give_the_same_picture(gpu, shading):
    """Reading only the coefficients some light has off GL's default makes the same d: the
    float image equals the one of the program that reads all three."""
    lights = (Light(type="point", position=(1.0, 2.0, 3.0), linear_attenuation=0.3),
              Light(type="spot", position=(0.0, 0.5, 3.0), spot_cutoff=40.0,
                    quadratic_attenuation=0.05, ambient=(0.2, 0.1, 0.0, 1.0)),
              Light(type="point", position=(-2.0, 0.0, 2.0), diffuse=(0.2, 0.3, 0.9, 1.0)))
    scene = replace(make_scene(shading=shading, lights=(0, 1, 0), attenuation=True),
                    lights=lights)
    features = Features.from_scene(scene)
    assert features.attenuation_terms == frozenset({"linear", "quadratic"})
    every_term = replace(features, attenuation_terms=frozenset({"constant", "linear",
                                                                "quadratic"}))
    assert program_key(every_term) != program_key(features)
    a = gpu.render_float(scene, (48, 48))
    b = gpu.render_float(scene, (48, 48), features=every_term)
    assert a[..., :3].any() and (a == b).all()


def test_the_everything_program_contains_what_the_specialized_one_leaves_out():
    code = preprocessed_source(Features.everything(), "FRAGMENT_SHADER")
    found = {m.group(1) or m.group(2) for m in _SPOT_ATT_FOG.finditer(code)}
    assert {"c_spot", "d", "fog_factor", "apply_fog", "SpotLight", "FogBlock"} <= found


def test_phong_shading_lights_in_the_fragment_stage_only():
    f = Features.from_scene(make_scene(shading="phong"))
    assert "lit_color(" in preprocessed_source(f, "FRAGMENT_SHADER")
    assert "lit_color(" not in preprocessed_source(f, "VERTEX_SHADER").split("void main")[-1]
    g = Features.from_scene(make_scene(shading="gouraud"))
    assert "lit_color(" not in preprocessed_source(g, "FRAGMENT_SHADER").split("void main")[-1]


def test_unlit_scene_has_no_lighting_code():
    f = Features.from_scene(make_scene(lighting=False))
    code = preprocessed_source(f, "FRAGMENT_SHADER") + preprocessed_source(f, "VERTEX_SHADER")
    for name in ("i_diff", "i_amb", "i_spec_blinn", "a_glob", "LightsBlock", "lit_color"):
        assert name not in code


def test_defines_follow_the_version_line():
    f = Features(n_directional=1)
    src = stage_source(f, "VERTEX_SHADER")
    lines = src.splitlines()
    assert lines[0] == "#version 330 core"
    block = define_block(f, "VERTEX_SHADER").splitlines()
    assert lines[1 : 1 + len(block)] == block
    assert "#define N_DIRECTIONAL 1" in block and "#define VERTEX_SHADER 1" in block
    assert "#include" not in src


def test_preprocess_resolves_conditions():
    src = "\n".join([
        "#define A 2", "#define B (A + 1)",
        "#if B > 2 && defined A", "yes1", "#else", "no1", "#endif",
        "#ifdef C", "no2", "#elif !defined(C) || 0", "yes2", "#else", "no3", "#endif",
        "#if 0", "#if 1", "no4", "#endif", "#else", "yes3", "#endif",
    ])
    assert preprocess(src).split() == ["yes1", "yes2", "yes3"]


# --- The cache ---------------------------------------------------------------------------------


def test_cache_compiles_each_features_once(ctx):
    cache = ProgramCache(ctx)
    f = Features(n_directional=1)
    p1 = cache.get(f)
    p2 = cache.get(Features(n_directional=1))
    assert p1 is p2 and cache.compiles == 1 and len(cache) == 1
    cache.get(replace(f, n_point=1))
    assert cache.compiles == 2
    cache.release()


def test_slider_changes_do_not_recompile_or_reupload_meshes(ctx):
    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    renderer = GpuRenderer(ctx)
    scene = make_scene(lights=(1, 1, 1), attenuation=True, fog="linear")
    before = renderer.render(scene, (16, 16))
    compiles, uploads = renderer.programs.compiles, renderer.mesh_uploads
    assert (compiles, uploads) == (1, 1)
    obj = scene.objects[0]
    moved = replace(
        scene,
        lights=tuple(replace(li, diffuse=(0.3, 0.9, 0.1, 1.0), linear_attenuation=0.4)
                     for li in scene.lights),
        objects=(replace(obj, material=replace(obj.material, diffuse=(0.1, 0.2, 0.9, 1.0),
                                               shininess=80.0)),),
        light_model=replace(scene.light_model, ambient=(0.5, 0.1, 0.1, 1.0)),
        fog=replace(scene.fog, color=(0.5, 0.5, 0.5, 1.0), end=9.0),
    )
    after = renderer.render(moved, (16, 16))
    assert renderer.programs.compiles == compiles, "a colour change recompiled"
    assert renderer.mesh_uploads == uploads, "a colour change re-uploaded the mesh"
    assert (before.rgba8 != after.rgba8).any(), "the new uniforms did not reach the shaders"
    # A term switching on is a new Features: one more program, still the same mesh.
    renderer.render(replace(moved, fog=None), (16, 16))
    assert renderer.programs.compiles == compiles + 1 and renderer.mesh_uploads == uploads
    renderer.render(moved, (16, 16))
    assert renderer.programs.compiles == compiles + 1  # back to a cached one
    renderer.release()


# --- The program key ----------------------------------------------------------------------------


def test_every_features_field_makes_a_define():
    """The define list is made from the fields: changing any field of a Features value
    changes the symbols it stands for (a new field cannot be forgotten)."""
    base = Features()
    changed = {"shading": "phong", "specular": "phong", "interpolation": "screen",
               "lighting": False, "n_directional": 1, "n_point": 2, "n_spot": 3,
               "fog": "exp", "lecture_form": frozenset({"E1"}),
               "attenuation_terms": frozenset({"linear"})}
    for f in fields(Features):
        value = changed.get(f.name, True)
        other = replace(base, **{f.name: value})
        assert all_defines(other) != all_defines(base), f"{f.name} makes no define"
    assert all_defines(replace(base, fog="exp2"))["FOG_EXP2"] == 1
    assert all_defines(replace(base, n_point=2))["N_POINT"] == 2
    assert all_defines(replace(base, attenuation_terms=frozenset({"linear"}))) == {
        **all_defines(base), "ATTENUATION_LINEAR": 1}


def test_the_key_holds_only_what_some_glsl_reads():
    """BLENDING (blending is GL state, set by the renderer) and LECTURE_E4 (a rule on the
    CPU side) are read by no .glsl: toggling them compiles nothing new."""
    f = Features(n_point=1, attenuation=True)
    for other in (replace(f, blending=True), replace(f, lecture_form=frozenset({"E4"}))):
        assert program_key(other) == program_key(f)
    assert program_key(replace(f, lecture_form=frozenset({"E5"}))) != program_key(f)
    for name, _ in program_key(Features.everything("phong")):
        assert name in glsl_symbols()
    assert "BLENDING" not in dict(program_key(Features.everything()))


def test_features_that_compile_the_same_text_share_one_program(ctx):
    cache = ProgramCache(ctx)
    f = Features(n_directional=1)
    p = cache.get(f)
    assert cache.get(replace(f, blending=True)) is p
    assert cache.get(replace(f, lecture_form=frozenset({"E4"}))) is p
    assert cache.compiles == 1 and replace(f, blending=True) in cache
    cache.release()


def test_the_program_cache_is_bounded(ctx, monkeypatch):
    monkeypatch.setattr(programs, "PROGRAM_CACHE_SIZE", 3)
    released = []
    cache = ProgramCache(ctx, on_release=released.append)
    first = cache.get(Features(n_directional=1))
    for n in range(2, 7):
        cache.get(Features(n_directional=n))
    assert len(cache) == 3 and cache.compiles == 6
    assert first in released and len(released) == 3
    assert Features(n_directional=6) in cache and Features(n_directional=1) not in cache
    cache.release()
    assert len(released) == 6


def test_the_guards_come_from_the_cpu_reference():
    """HALFWAY_EPS, ATTENUATION_FLOOR, ... are core/lighting.py's and core/fog.py's values,
    defined in every program; no .glsl writes a guard as a literal of its own."""
    from app.core import fog, lighting  # noqa: PLC0415

    assert programs.GUARDS == {
        "HALFWAY_EPS": lighting.HALFWAY_EPS, "ATTENUATION_FLOOR": lighting.ATTENUATION_FLOOR,
        "NORMAL_FLOOR": lighting.NORMAL_FLOOR, "DIRECTION_FLOOR": lighting.DIRECTION_FLOOR,
        "FOG_EXPONENT_CAP": fog._EXPONENT_CAP}
    for name in programs.GUARDS:
        assert name in glsl_symbols(), f"{name} is defined and no .glsl reads it"
    src = stage_source(Features(n_point=1, attenuation=True), "FRAGMENT_SHADER")
    assert f"#define HALFWAY_EPS {lighting.HALFWAY_EPS!r}" in src
    for path in programs.GLSL_DIR.glob("*.glsl"):
        code = programs.strip_comments(path.read_text(encoding="utf-8"))
        literals = re.findall(r"\b\d+(?:\.\d*)?[eE][-+]?\d+\b|\b700\.0\b", code)
        assert not literals, f"{path.name} writes guard literals {literals}"


# --- The mesh cache ------------------------------------------------------------------------------


def test_mesh_params_edits_keep_meshes_and_vertex_arrays_bounded(ctx):
    """Each mesh_params value is another mesh; a slider over them must not pile up
    uploads (issue 12: 2000 edits left 749 meshes and 875 vertex arrays)."""
    from app.gpu.renderer import MESH_CACHE_SIZE, GpuRenderer  # noqa: PLC0415

    renderer = GpuRenderer(ctx)
    scene = make_scene()
    obj = scene.objects[0]
    first = None
    for k in range(MESH_CACHE_SIZE + 20):
        params = (("rings", 4 + k % 50), ("segments", 6 + k))
        renderer.render(replace(scene, objects=(replace(obj, mesh_params=params),)), (8, 8))
        if first is None:
            first = next(iter(renderer._meshes.values()))
        assert len(renderer._meshes) <= MESH_CACHE_SIZE
        assert len(renderer._vaos) <= MESH_CACHE_SIZE
    assert renderer.mesh_uploads == MESH_CACHE_SIZE + 20
    assert isinstance(first.vbo.mglo, moderngl.InvalidObject), "an evicted mesh was not released"
    # every mesh of one frame stays, however many it has
    many = tuple(replace(obj, mesh_params=(("rings", 4), ("segments", 100 + k)))
                 for k in range(MESH_CACHE_SIZE + 2))
    frame = renderer.render(replace(scene, objects=many), (8, 8))
    assert len(renderer._meshes) == MESH_CACHE_SIZE + 2 and frame.rgba8.any()
    renderer.release()


def test_an_edited_obj_file_is_uploaded_again(ctx, tmp_path):
    """OBJ meshes are keyed by path, modification time and size: the same file is read
    once per renderer, an edited one again."""
    import os  # noqa: PLC0415

    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    path = tmp_path / "tri.obj"
    path.write_text("v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n", encoding="ascii")
    scene = make_scene()
    scene = replace(scene, objects=(replace(scene.objects[0], mesh=str(path), mesh_params=()),))
    renderer = GpuRenderer(ctx)
    a = renderer.render(scene, (16, 16)).rgba8
    renderer.render(scene, (16, 16))
    assert renderer.mesh_uploads == 1
    path.write_text("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n", encoding="ascii")
    os.utime(path, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns + 10**9))
    b = renderer.render(scene, (16, 16)).rgba8
    assert renderer.mesh_uploads == 2 and (a != b).any(), "the edited OBJ was not read again"
    renderer.release()


def test_a_released_program_takes_its_vertex_arrays_along(ctx, monkeypatch):
    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    monkeypatch.setattr(programs, "PROGRAM_CACHE_SIZE", 2)
    renderer = GpuRenderer(ctx)
    for lights in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (2, 0, 0), (1, 0, 0)]:
        frame = renderer.render(make_scene(lights=lights), (8, 8))
        assert frame.rgba8.any()
        assert len(renderer.programs) <= 2 and len(renderer._vaos) <= 2
    renderer.release()


@pytest.mark.parametrize("shading", SHADING_MODELS)
def test_everything_program_draws_the_same_scene(gpu, shading):
    """Features.everything on a one-light scene (the extra slots black, fog neutral) gives
    the specialized program's picture when the scene has the booleans everything turns on."""
    scene = make_scene(shading=shading, lights=(1, 0, 0), two_side=True, local_viewer=True,
                       separate_specular=True)
    a = gpu.render(scene, (32, 32)).rgba8.astype(int)
    b = gpu.render(scene, (32, 32), features=Features.everything(shading)).rgba8.astype(int)
    assert abs(a - b).max() <= 1
