"""Procedural meshes, the Utah teapot and the OBJ reader: normals, winding, counts, errors."""

from __future__ import annotations

import inspect
from pathlib import Path

import numpy as np
import pytest

from app.core.mesh import (
    MESHES,
    Mesh,
    MeshError,
    build_mesh,
    cube,
    icosphere,
    plane,
    single_triangle,
    torus,
    triangle_count,
    utah_teapot,
    uv_sphere,
    vertex_normals,
)
from app.core.obj import read_obj
from app.core.teapot import PATCHES, TEAPOT_SCALE, TESSELLATION_10K, VERTICES

DATA = Path(__file__).parent / "data"

# One small instance of every procedural mesh, and a few with other parameters.
CASES = {
    "sphere": uv_sphere(),
    "sphere 3x2": uv_sphere(segments=3, rings=2),
    "icosphere 0": icosphere(subdivisions=0),
    "icosphere 3": icosphere(subdivisions=3, radius=2.0),
    "torus": torus(),
    "torus thin": torus(major_radius=2.0, minor_radius=0.1, segments=5, rings=3),
    "plane": plane(),
    "plane 1": plane(size=1.0, divisions=1),
    "cube": cube(),
    "triangle": single_triangle(),
    "teapot 1": utah_teapot(tessellation=1),
    "teapot 2": utah_teapot(tessellation=2),
    "teapot 7": utah_teapot(tessellation=7),
}
CLOSED = ["sphere", "sphere 3x2", "icosphere 0", "icosphere 3", "torus", "torus thin", "cube"]
# Below t = 6 some of the teapot's flat triangles cannot follow its tight curves (the rim's
# lip, the knob) closely enough to lean the same way as the exact normals at their corners.
COARSE = ["teapot 1", "teapot 2"]


def weld(positions: np.ndarray) -> np.ndarray:
    """An id per distinct position (+ 0.0 folds -0.0 into 0.0)."""
    _, ids = np.unique(np.round(positions, 9) + 0.0, axis=0, return_inverse=True)
    return ids.ravel()


def doubled_areas(mesh: Mesh) -> np.ndarray:
    p = mesh.positions[mesh.triangles]
    return np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)


# ---- every mesh --------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(CASES))
def test_arrays_have_the_documented_shapes_and_types(name):
    m = CASES[name]
    assert m.positions.shape[1] == 3 and m.positions.dtype == np.float64
    assert m.normals.shape == m.positions.shape and m.normals.dtype == np.float64
    assert m.triangles.shape[1] == 3 and m.triangles.dtype == np.int32
    assert m.triangles.min() >= 0 and m.triangles.max() < len(m.positions)


@pytest.mark.parametrize("name", sorted(CASES))
def test_normals_are_unit_and_finite(name):
    m = CASES[name]
    assert np.isfinite(m.positions).all() and np.isfinite(m.normals).all()
    length = np.linalg.norm(m.normals, axis=1)
    assert np.abs(length - 1.0).max() < 1e-12, f"{name}: |n| in [{length.min()}, {length.max()}]"


@pytest.mark.parametrize("name", sorted(CASES))
def test_no_degenerate_triangles(name):
    m = CASES[name]
    smallest = doubled_areas(m).min()
    assert smallest > 1e-10, f"{name}: a triangle of area {smallest / 2}"
    t = m.triangles
    assert (t[:, 0] != t[:, 1]).all() and (t[:, 1] != t[:, 2]).all() and (t[:, 0] != t[:, 2]).all()


@pytest.mark.parametrize("name", sorted(set(CASES) - set(COARSE)))
def test_winding_agrees_with_vertex_normals(name):
    # CCW seen from the side the normals point to: face normal . vertex normal > 0 at
    # every corner of every triangle.
    m = CASES[name]
    dots = np.einsum("tkc,tc->tk", m.normals[m.triangles], m.face_normals)
    assert dots.min() > 0.0, f"{name}: face . vertex normal down to {dots.min()}"


@pytest.mark.parametrize("name", CLOSED)
def test_closed_meshes_share_every_edge_between_two_triangles_oppositely(name):
    # By position: each undirected edge bounds exactly two triangles, which run along it
    # in opposite directions (a closed surface, consistently wound).
    m = CASES[name]
    ids = weld(m.positions)[m.triangles]
    directed = np.concatenate([ids[:, [0, 1]], ids[:, [1, 2]], ids[:, [2, 0]]])
    undirected, counts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    assert (counts == 2).all(), f"{name}: edges used {sorted(set(counts.tolist()))} times"
    forward = {tuple(e) for e in directed.tolist()}
    assert len(forward) == len(directed), f"{name}: a directed edge appears twice"
    assert all((b, a) in forward for a, b in forward)
    assert len(undirected) * 2 == len(directed)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_registry_parameters_match_the_builders(name):
    builder, params = MESHES[name]
    signature = inspect.signature(builder).parameters
    assert set(params) == set(signature), name
    for key, kind in params.items():
        assert kind in (int, float)
        assert isinstance(signature[key].default, kind), f"{name}.{key}"


@pytest.mark.parametrize(("name", "params"), [
    ("sphere", {}), ("sphere", {"segments": 7, "rings": 9}), ("icosphere", {}),
    ("icosphere", {"subdivisions": 0}), ("torus", {"segments": 5, "rings": 11}),
    ("plane", {"divisions": 3}), ("cube", {}), ("cube", {"divisions": 4}), ("triangle", {}),
    ("teapot", {"tessellation": 1}), ("teapot", {"tessellation": 3})])
def test_triangle_count_is_what_the_builder_makes(name, params):
    # the accuracy ladder counts its levels with it, without building them
    builder, _ = MESHES[name]
    full = {k: p.default for k, p in inspect.signature(builder).parameters.items()} | params
    assert triangle_count(name, full) == len(build_mesh(name, tuple(params.items())).triangles)


# ---- sphere, icosphere -------------------------------------------------------------------


@pytest.mark.parametrize("name", ["sphere", "sphere 3x2", "icosphere 0", "icosphere 3"])
def test_sphere_faces_point_away_from_the_centre(name):
    m = CASES[name]
    centroids = m.positions[m.triangles].mean(axis=1)
    assert (np.einsum("tc,tc->t", m.face_normals, centroids) > 0).all()
    radius = np.linalg.norm(m.positions, axis=1)
    assert np.allclose(m.normals * radius[:, None], m.positions)  # exact sphere normals


@pytest.mark.parametrize(("segments", "rings"), [(3, 2), (8, 3), (24, 12), (7, 9)])
def test_uv_sphere_triangle_count(segments, rings):
    # the rings next to the poles are fans: 2 s (r - 1) triangles
    assert len(uv_sphere(segments, rings).triangles) == 2 * segments * (rings - 1)


@pytest.mark.parametrize("n", range(5))
def test_icosphere_counts(n):
    m = icosphere(subdivisions=n, radius=0.5)
    assert len(m.triangles) == 20 * 4**n
    assert len(m.positions) == 10 * 4**n + 2  # shared vertices: V - E + F = 2
    assert np.allclose(np.linalg.norm(m.positions, axis=1), 0.5)


# ---- torus -------------------------------------------------------------------------------


def test_torus_normals_point_out_of_the_tube():
    m = torus(major_radius=1.0, minor_radius=0.25, segments=12, rings=8)
    p = m.positions
    ring = p * np.array([1.0, 0.0, 1.0])
    tube_centre = ring / np.linalg.norm(ring, axis=1, keepdims=True)
    assert np.allclose(p - tube_centre, 0.25 * m.normals)
    centroids = p[m.triangles].mean(axis=1)
    ring = centroids * np.array([1.0, 0.0, 1.0])
    away = centroids - ring / np.linalg.norm(ring, axis=1, keepdims=True)
    assert (np.einsum("tc,tc->t", m.face_normals, away) > 0).all()


@pytest.mark.parametrize(("segments", "rings"), [(3, 3), (32, 16), (5, 11)])
def test_torus_triangle_count(segments, rings):
    m = torus(segments=segments, rings=rings)
    assert len(m.triangles) == 2 * segments * rings


def test_torus_rejects_a_tube_through_the_axis():
    with pytest.raises(MeshError, match="minor_radius"):
        torus(major_radius=0.5, minor_radius=0.5)


# ---- plane, cube, triangle ---------------------------------------------------------------


@pytest.mark.parametrize(("size", "divisions"), [(1.0, 1), (4.0, 16), (10.0, 7)])
def test_plane_is_a_grid_at_y0_facing_up(size, divisions):
    m = plane(size=size, divisions=divisions)
    assert len(m.triangles) == 2 * divisions**2
    assert len(m.positions) == (divisions + 1) ** 2
    assert (m.positions[:, 1] == 0.0).all()
    assert np.allclose(m.normals, [0.0, 1.0, 0.0])
    assert np.allclose(m.face_normals, [0.0, 1.0, 0.0])
    assert np.allclose(m.positions.min(axis=0), [-size / 2, 0.0, -size / 2])
    assert np.allclose(m.positions.max(axis=0), [size / 2, 0.0, size / 2])
    # the cells are equal: every triangle has the same area
    assert np.allclose(doubled_areas(m), (size / divisions) ** 2)


def test_cube_has_four_vertices_and_one_normal_per_face():
    m = cube(size=2.0)
    assert len(m.positions) == 24 and len(m.triangles) == 12
    assert np.allclose(np.abs(m.positions), 1.0)
    for k in range(6):
        quad = slice(4 * k, 4 * k + 4)
        n = m.normals[quad]
        assert (n == n[0]).all()
        assert np.allclose(m.positions[quad] @ n[0], 1.0)  # on the face's plane
        assert np.allclose(m.face_normals[2 * k : 2 * k + 2], n[0])
    assert sorted(map(tuple, m.normals[::4].tolist())) == sorted(
        [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    )
    centroids = m.positions[m.triangles].mean(axis=1)
    assert (np.einsum("tc,tc->t", m.face_normals, centroids) > 0).all()


def test_single_triangle_faces_plus_z():
    m = single_triangle(2.0)
    assert np.allclose(m.face_normals, [[0.0, 0.0, 1.0]])


# ---- teapot ------------------------------------------------------------------------------


def test_teapot_data_is_newells_306_points_and_32_patches():
    assert len(VERTICES) == 306 and len(PATCHES) == 32
    assert all(len(p) == 16 for p in PATCHES)
    used = {i for p in PATCHES for i in p}
    assert min(used) == 0 and max(used) == 305
    assert sorted(set(range(306)) - used) == [204, 205, 215, 222]
    v = np.asarray(VERTICES)
    # the teapot is symmetric about Newell's y = 0 plane
    points = {tuple(p) for p in v.tolist()}
    assert all((x, -y if y else y, z) in points for x, y, z in points)


@pytest.mark.parametrize("t", [2, 3, 4, 5, 8, 12, 13])
def test_teapot_triangle_count(t):
    assert len(utah_teapot(t).triangles) == 64 * t * t - 8 * t


def test_teapot_tessellation_1_drops_the_flat_spout_end_patches():
    assert len(utah_teapot(1).triangles) == 52


def test_teapot_for_the_benchmark_has_about_10000_triangles():
    n = len(utah_teapot(TESSELLATION_10K).triangles)
    assert n == 10_712
    assert abs(n - 10_000) < abs(len(utah_teapot(TESSELLATION_10K - 1).triangles) - 10_000)


@pytest.mark.parametrize("t", [1, 2, 3, 6, 13, 31])
def test_teapot_has_no_nan_and_unit_normals(t):
    m = utah_teapot(t)
    assert np.isfinite(m.positions).all() and np.isfinite(m.normals).all()
    assert np.abs(np.linalg.norm(m.normals, axis=1) - 1.0).max() < 1e-12
    assert doubled_areas(m).min() > 1e-12


def test_teapot_sits_on_y0_and_is_one_tall():
    p = utah_teapot(10).positions
    assert p[:, 1].min() == pytest.approx(0.0, abs=1e-12)
    assert p[:, 1].max() == pytest.approx(3.15 * TEAPOT_SCALE)
    assert p[:, 1].max() == pytest.approx(1.0)
    assert p[:, 0].max() > 1.0 > -p[:, 0].min()  # the spout towards +x, the handle -x
    assert np.abs(p[:, 2]).max() < 0.64
    assert np.linalg.norm(p - [0.0, 0.5, 0.0], axis=1).max() < 1.15


@pytest.mark.parametrize("t", [1, 4, 9])
def test_teapot_collapsed_points_have_the_axis_as_normal(t):
    # The lid knob's top and the bottom's centre, where dP/dv = 0.
    m = utah_teapot(t)
    top = np.linalg.norm(m.positions - [0.0, 1.0, 0.0], axis=1) < 1e-12
    bottom = np.linalg.norm(m.positions, axis=1) < 1e-12
    assert top.sum() == 4 * (t + 1) and bottom.sum() == 4 * (t + 1)
    assert np.allclose(m.normals[top], [0.0, 1.0, 0.0], atol=1e-9)
    assert np.allclose(m.normals[bottom], [0.0, -1.0, 0.0], atol=1e-9)


def test_teapot_analytic_normals_match_the_surface():
    # On a fine tessellation the analytic normals agree with the area-weighted face
    # normals (a check on the derivative formulas and on the orientation).
    m = utah_teapot(24)
    approx = vertex_normals(m.positions, m.triangles)
    used = np.zeros(len(m.positions), bool)
    used[m.triangles.ravel()] = True
    cos = np.einsum("vc,vc->v", m.normals[used], approx[used])
    assert np.median(cos) > 0.9999
    assert cos.min() > 0.9


@pytest.mark.parametrize("t", [6, 8, 13, 20])
def test_teapot_winding_agrees_with_its_normals_from_t6(t):
    m = utah_teapot(t)
    dots = np.einsum("tkc,tc->tk", m.normals[m.triangles], m.face_normals)
    assert dots.min() > 0.0, f"t = {t}: face . vertex normal down to {dots.min()}"


@pytest.mark.parametrize(("t", "share"), [(1, 0.65), (2, 0.95), (3, 0.99), (4, 0.99), (5, 0.99)])
def test_coarse_teapot_winding_mostly_agrees(t, share):
    m = utah_teapot(t)
    dots = np.einsum("tkc,tc->tk", m.normals[m.triangles], m.face_normals)
    assert (dots > 0).mean() > share, f"t = {t}: {(dots <= 0).mean():.1%} corners disagree"


def test_teapot_body_faces_point_away_from_the_axis():
    t = 6
    m = utah_teapot(t)
    per_patch = (t + 1) ** 2
    body = (m.triangles[:, 0] >= 4 * per_patch) & (m.triangles[:, 0] < 12 * per_patch)
    assert body.sum() == 8 * 2 * t * t  # patches 4..11: upper and lower body
    centroids = m.positions[m.triangles[body]].mean(axis=1)
    away = centroids * np.array([1.0, 0.0, 1.0])
    assert (np.einsum("tc,tc->t", m.face_normals[body], away) > 0).all()


# ---- parameters and build_mesh -----------------------------------------------------------


@pytest.mark.parametrize(
    ("builder", "kwargs", "reason"),
    [
        (uv_sphere, {"segments": 2}, "segments"),
        (uv_sphere, {"radius": 0.0}, "radius"),
        (icosphere, {"subdivisions": -1}, "subdivisions"),
        (icosphere, {"subdivisions": 2.5}, "subdivisions"),
        (icosphere, {"radius": float("nan")}, "radius"),
        (torus, {"rings": 2}, "rings"),
        (torus, {"major_radius": -1.0}, "major_radius"),
        (plane, {"divisions": 0}, "divisions"),
        (plane, {"size": float("inf")}, "size"),
        (cube, {"size": -2.0}, "size"),
        (utah_teapot, {"tessellation": 0}, "tessellation"),
        (utah_teapot, {"tessellation": True}, "tessellation"),
        (utah_teapot, {"tessellation": 10_000}, "limit"),
        (icosphere, {"subdivisions": 12}, "limit"),
    ],
)
def test_bad_parameters_raise_mesh_error(builder, kwargs, reason):
    with pytest.raises(MeshError, match=reason):
        builder(**kwargs)


def test_build_mesh_builds_every_registered_mesh():
    for name in MESHES:
        m = build_mesh(name)
        assert len(m.triangles) > 0, name


def test_build_mesh_passes_parameters_and_caches_read_only():
    a = build_mesh("teapot", (("tessellation", 3),))
    assert len(a.triangles) == 64 * 9 - 24
    assert build_mesh("teapot", (("tessellation", 3),)) is a
    with pytest.raises(ValueError):
        a.positions[0, 0] = 1.0
    facets = build_mesh("teapot", (("tessellation", 3), ("smooth", False)))
    assert len(facets.positions) == 3 * len(a.triangles)


def test_build_mesh_accepts_an_int_for_a_float_parameter():
    m = build_mesh("plane", (("size", 2), ("divisions", 2)))
    assert np.allclose(m.positions.max(axis=0), [1.0, 0.0, 1.0])


@pytest.mark.parametrize(
    ("name", "params", "reason"),
    [
        ("cube", (("edge", 1.0),), "no parameter 'edge'"),
        ("plane", (("divisions", 2.0),), "divisions must be an integer"),
        ("torus", (("segments", "8"),), "segments must be an integer"),
        ("sphere", (("radius", "big"),), "radius must be a number"),
        ("dodecahedron", (), "unknown mesh"),
    ],
)
def test_build_mesh_rejects_bad_names_and_parameters(name, params, reason):
    with pytest.raises(MeshError, match=reason):
        build_mesh(name, params)


# ---- OBJ ---------------------------------------------------------------------------------


def test_obj_pyramid_without_normals_gets_vertex_normals():
    m = read_obj(DATA / "pyramid.obj")
    assert len(m.positions) == 5 and len(m.triangles) == 6  # a quad base + 4 sides
    assert np.allclose(m.normals, vertex_normals(m.positions, m.triangles))
    apex = np.argmax(m.positions[:, 1])
    assert np.allclose(m.normals[apex], [0.0, 1.0, 0.0])
    # every face is CCW seen from outside the pyramid (centroid (0, 0.375, 0))
    centroids = m.positions[m.triangles].mean(axis=1)
    assert (np.einsum("tc,tc->t", m.face_normals, centroids - [0.0, 0.375, 0.0]) > 0).all()
    base = m.positions[m.triangles].max(axis=1)[:, 1] == 0.0
    assert base.sum() == 2 and np.allclose(m.face_normals[base], [0.0, -1.0, 0.0])


def test_obj_reader_through_build_mesh():
    m = build_mesh(str(DATA / "pyramid.obj"))
    assert len(m.triangles) == 6


def test_obj_roof_keeps_the_files_normals_and_splits_the_ridge():
    m = read_obj(DATA / "roof.obj")
    assert len(m.triangles) == 4 and len(m.positions) == 8
    s = np.sqrt(0.5)
    left = m.positions[:, 0] < 0 - 1e-12
    right = m.positions[:, 0] > 0 + 1e-12
    assert np.allclose(m.normals[left], [-s, s, 0.0])
    assert np.allclose(m.normals[right], [s, s, 0.0])
    ridge = m.positions[:, 0] == 0
    assert ridge.sum() == 4  # 2 ridge positions x 2 normals
    dots = np.einsum("tkc,tc->tk", m.normals[m.triangles], m.face_normals)
    assert np.allclose(dots, 1.0)


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "model.obj"
    path.write_text(text)
    return path


def test_obj_fans_polygons_and_resolves_negative_indices(tmp_path):
    path = write(
        tmp_path,
        "v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 1.5 0\nv -0.5 1 0\nf -5 -4 -3 -2 -1   # a pentagon\n",
    )
    m = read_obj(path)
    assert m.triangles.tolist() == [[0, 1, 2], [0, 2, 3], [0, 3, 4]]
    assert np.allclose(m.normals, [0.0, 0.0, 1.0])


def test_obj_drops_zero_area_triangles_and_unused_vertices(tmp_path):
    path = write(tmp_path, "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 9 9 9\nf 1 2 3\nf 1 2 4\n")
    m = read_obj(path)
    assert len(m.triangles) == 1 and len(m.positions) == 3


@pytest.mark.parametrize(
    ("text", "line", "reason"),
    [
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, "bad vertex index 4"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", 4, "bad vertex index 0"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 2 3\n", 4, "bad vertex index -4"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", 4, "bad vertex index 'x'"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n", 5, "bad normal index 2"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", 4, "bad texture coordinate index 1"),
        ("# header\nv 0 0 0\nv 1 zero 0\n", 3, "bad number 'zero'"),
        ("v 0 0 nan\n", 1, "not finite"),
        ("v 0 0\n", 1, "'v' needs 3 or 4 or 6 or 7 numbers"),
        ("vn 0 0 0\n", 1, "zero-length normal"),
        ("v 0 0 0\nv 1 0 0\nf 1 2\n", 3, "at least 3 corners"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/2/3/4 2 3\n", 4, "bad face corner"),
        ("v 0 0 0\ncurv 0 1 1 2\n", 2, "unknown statement 'curv'"),
        # the number syntax and the index ranges
        ("v 1_0 0 0\n", 1, "bad number '1_0'"),  # Python's float() reads it as 10
        ("v 0 0 0\nv ０ 0 0\n", 2, "bad number"),  # nor non-ASCII digits
        ("v 0 0 inf\n", 1, "not finite"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1_0\n", 4, "bad vertex index '1_0'"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, "3 vertices defined so far"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n", 5, "1 normals defined"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", 4, "0 texture coordinates defined"),
        ("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", 1, "0 vertices defined so far"),
    ],
)
def test_obj_errors_name_file_line_and_reason(tmp_path, text, line, reason):
    path = write(tmp_path, text)
    with pytest.raises(MeshError) as err:
        read_obj(path)
    message = str(err.value)
    assert message.startswith(f"{path}:{line}: "), message
    assert reason in message, message


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("# nothing but vertices\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"),
        ("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "no faces with a non-zero area"),
    ],
)
def test_obj_without_faces_is_an_error(tmp_path, text, reason):
    path = write(tmp_path, text)
    with pytest.raises(MeshError, match=reason) as err:
        read_obj(path)
    assert str(path) in str(err.value)


def test_obj_missing_file_is_a_mesh_error(tmp_path):
    with pytest.raises(MeshError, match="cannot read") as err:
        read_obj(tmp_path / "absent.obj")
    assert "absent.obj" in str(err.value)


def obj_text(mesh, corner: str, comments: bool = False, crlf: bool = False) -> str:
    """An OBJ file of `mesh`: one v (and vn, vt) per vertex, corners formatted by `corner`
    ('{v}', '{v}//{v}', '{v}/{v}/{v}' ...), quads where two triangles share a diagonal."""
    lines = ["# written by the test", "o thing"] if comments else []
    lines += ["v " + " ".join(repr(float(c)) for c in p) for p in mesh.positions]
    lines += ["vn " + " ".join(repr(float(c)) for c in n) for n in mesh.normals]
    lines += [f"vt {i / len(mesh.positions)!r} 0.5" for i in range(len(mesh.positions))]
    for a, b, c in mesh.triangles + 1:
        lines.append("f " + " ".join(corner.format(v=v) for v in (a, b, c))
                     + (" # face" if comments else ""))
    return ("\r\n" if crlf else "\n").join(lines) + "\n"


@pytest.mark.parametrize("corner", ["{v}", "{v}//{v}", "{v}/{v}/{v}", "{v}/{v}"])
@pytest.mark.parametrize("layout", [{}, {"comments": True}, {"crlf": True}])
def test_obj_fast_reader_gives_the_line_readers_mesh(tmp_path, corner, layout):
    import app.core.obj as obj  # noqa: PLC0415

    mesh = build_mesh("torus", (("segments", 9), ("rings", 7)))
    path = write(tmp_path, obj_text(mesh, corner, **layout))
    data = path.read_bytes()
    fast = read_obj(path)
    slow = obj._parse_lines(path, data.decode())
    if not layout:  # the usual layout goes through the numpy path
        assert obj._parse_fast(data) is not None
    for name in ("positions", "normals", "triangles"):
        assert np.array_equal(getattr(fast, name), getattr(slow, name)), name
    assert len(fast.triangles) == len(mesh.triangles)


def test_obj_fast_reader_fans_quads_and_mixed_polygons(tmp_path):
    import app.core.obj as obj  # noqa: PLC0415

    text = ("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
            "f 1 2 3 4\nf 2 5 6\nf 1 2 3 4\n")
    path = write(tmp_path, text)
    assert obj._parse_fast(path.read_bytes()) is not None
    m = read_obj(path)
    slow = obj._parse_lines(path, text)
    assert np.array_equal(m.triangles, slow.triangles) and len(m.triangles) == 5


def test_obj_over_the_triangle_limit_is_refused_with_one_line(tmp_path, monkeypatch):
    import app.core.obj as obj  # noqa: PLC0415

    monkeypatch.setattr(obj, "MAX_TRIANGLES", 10)
    mesh = build_mesh("icosphere", (("subdivisions", 1),))  # 80 triangles
    path = write(tmp_path, obj_text(mesh, "{v}"))
    with pytest.raises(MeshError) as err:
        read_obj(path)
    message = str(err.value)
    assert message.startswith(f"{path}:") and "limit" in message and "10" in message
    assert "\n" not in message


def test_obj_files_are_read_once_until_they_change(tmp_path):
    import os  # noqa: PLC0415

    path = write(tmp_path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    first = build_mesh(str(path))
    assert build_mesh(str(path)) is first  # the cache: one read per file and version
    assert not first.positions.flags.writeable
    path.write_text("v 0 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\n")
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))
    second = build_mesh(str(path))
    assert second is not first and second.positions[:, 0].max() == 2.0


def test_obj_fast_reader_does_not_average_corner_counts(tmp_path):
    # 2 + 4 corners = 3 per line on average: the short face is still an error, in its line
    path = write(tmp_path, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2\nf 1 2 3 4\n")
    with pytest.raises(MeshError, match="at least 3 corners") as err:
        read_obj(path)
    assert str(err.value).startswith(f"{path}:5: ")
