"""Procedural meshes and an OBJ reader, with face and vertex normals.

A mesh is indexed triangles, counter-clockwise seen from the front (GL_CCW). Flat shading
takes each triangle's *last* vertex (GL's provoking vertex), so a triangle's vertex order
matters as much as its winding.

Every builder here gives unit vertex normals, no NaN and no zero-area triangle; closed
meshes are wound CCW seen from outside. `MESHES` lists them with their parameters:

    sphere     segments, rings, radius          2 s (r - 1) triangles (no pole slivers)
    icosphere  subdivisions, radius             20 * 4^n triangles, 10 * 4^n + 2 vertices
    torus      major_radius, minor_radius,      2 s r triangles
               segments, rings
    plane      size, divisions                  2 d^2 triangles, y = 0, facing +y
    cube       size, divisions                  12 d^2 triangles, 6 (d + 1)^2 vertices (face
                                                normals; d = 1: 12 and 24)
    triangle   size                             1 triangle, z = 0, facing +z
    teapot     tessellation                     64 t^2 - 8 t triangles (t >= 2; 52 at t = 1),
                                                t = 13 gives 10 712 (see teapot.py)
"""

from __future__ import annotations

import collections
import math
from pathlib import Path

import numpy as np

from .obj import read_obj
from .teapot import teapot_geometry
from .trimesh import (  # noqa: F401  (the mesh type's module; callers import it from here)
    MAX_TRIANGLES,
    Mesh,
    MeshError,
    vertex_normals,
)

# over a whole scene (the cpu renderer's transient memory is about 700 bytes a triangle, so
# 8M stay within a few GB); per mesh: trimesh.MAX_TRIANGLES
MAX_SCENE_TRIANGLES = 8_000_000


def _count(mesh: str, name: str, value: object, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise MeshError(f"{mesh}: {name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _length(mesh: str, name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.number):
        raise MeshError(f"{mesh}: {name} must be a number, got {value!r}")
    x = float(value)
    if not (math.isfinite(x) and x > 0.0):
        raise MeshError(f"{mesh}: {name} must be finite and > 0, got {value!r}")
    return x


def _budget(mesh: str, triangles: int) -> None:
    if triangles > MAX_TRIANGLES:
        raise MeshError(f"{mesh}: {triangles} triangles is over the limit of {MAX_TRIANGLES}")


def uv_sphere(segments: int = 24, rings: int = 12, radius: float = 1.0) -> Mesh:
    """Latitude-longitude sphere; the normals are the exact sphere normals."""
    segments = _count("sphere", "segments", segments, 3)
    rings = _count("sphere", "rings", rings, 2)
    radius = _length("sphere", "radius", radius)
    _budget("sphere", 2 * segments * (rings - 1))
    theta = np.linspace(0.0, math.pi, rings + 1)  # from the north pole (+y)
    phi = np.linspace(0.0, 2.0 * math.pi, segments + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    n = np.stack([np.sin(t) * np.sin(p), np.cos(t), np.sin(t) * np.cos(p)], axis=-1)
    n = n.reshape(-1, 3)
    tris = []
    row = segments + 1
    for i in range(rings):
        for j in range(segments):
            a, b = i * row + j, i * row + j + 1
            c, d = (i + 1) * row + j, (i + 1) * row + j + 1
            if i != 0:
                tris.append((a, c, b))
            if i != rings - 1:
                tris.append((b, c, d))
    return Mesh(n * radius, n.copy(), np.asarray(tris, dtype=np.int32))


# The icosahedron: 12 vertices (0, +-1, +-g) and cyclic, g the golden ratio; 20 faces CCW
# seen from outside.
_G = (1.0 + math.sqrt(5.0)) / 2.0
_ICOSAHEDRON_VERTICES = np.array(
    [[-1, _G, 0], [1, _G, 0], [-1, -_G, 0], [1, -_G, 0],
     [0, -1, _G], [0, 1, _G], [0, -1, -_G], [0, 1, -_G],
     [_G, 0, -1], [_G, 0, 1], [-_G, 0, -1], [-_G, 0, 1]],
    dtype=np.float64,
)  # fmt: skip
_ICOSAHEDRON_FACES = np.array(
    [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
     [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
     [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
     [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]],
    dtype=np.int64,
)  # fmt: skip


def icosphere(subdivisions: int = 3, radius: float = 1.0) -> Mesh:
    """Geodesic sphere: an icosahedron whose triangles are each cut into 4, `subdivisions`
    times, the new vertices pushed out onto the sphere. Shared vertices, exact normals; no
    poles, so the triangles are nearly equal everywhere (unlike the uv sphere)."""
    subdivisions = _count("icosphere", "subdivisions", subdivisions, 0)
    radius = _length("icosphere", "radius", radius)
    _budget("icosphere", 20 * 4**subdivisions)
    v = _ICOSAHEDRON_VERTICES / np.linalg.norm(_ICOSAHEDRON_VERTICES, axis=1, keepdims=True)
    tris = _ICOSAHEDRON_FACES
    for _ in range(subdivisions):
        # One midpoint per edge, shared by the edge's two triangles.
        a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
        edges = np.sort(np.concatenate([np.stack([a, b], 1), np.stack([b, c], 1),
                                        np.stack([c, a], 1)]), axis=1)  # fmt: skip
        unique, inverse = np.unique(edges, axis=0, return_inverse=True)
        mid = v[unique[:, 0]] + v[unique[:, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        m = len(v) + inverse.reshape(3, -1)  # m[0]: ab, m[1]: bc, m[2]: ca
        v = np.concatenate([v, mid])
        tris = np.concatenate([
            np.stack([a, m[0], m[2]], 1),
            np.stack([m[0], b, m[1]], 1),
            np.stack([m[2], m[1], c], 1),
            np.stack([m[0], m[1], m[2]], 1),
        ])  # fmt: skip
    return Mesh(v * radius, v.copy(), tris.astype(np.int32))


def torus(
    major_radius: float = 0.7,
    minor_radius: float = 0.3,
    segments: int = 32,
    rings: int = 16,
) -> Mesh:
    """Ring torus around the y axis: a tube of radius `minor_radius` whose centre runs on
    the circle of radius `major_radius` in the y = 0 plane. `segments` divide the way
    around the y axis, `rings` the way around the tube. Exact normals."""
    major = _length("torus", "major_radius", major_radius)
    minor = _length("torus", "minor_radius", minor_radius)
    if minor >= major:
        raise MeshError(
            f"torus: minor_radius ({minor}) must be < major_radius ({major}), "
            "else the tube passes through the axis"
        )
    segments = _count("torus", "segments", segments, 3)
    rings = _count("torus", "rings", rings, 3)
    _budget("torus", 2 * segments * rings)
    phi = np.linspace(0.0, 2.0 * math.pi, segments + 1)  # around the y axis
    theta = np.linspace(0.0, 2.0 * math.pi, rings + 1)  # around the tube, 0 = outermost
    f, t = np.meshgrid(phi, theta, indexing="ij")
    radial = np.stack([np.sin(f), np.zeros_like(f), np.cos(f)], axis=-1)
    n = np.cos(t)[..., None] * radial + np.sin(t)[..., None] * np.array([0.0, 1.0, 0.0])
    p = major * radial + minor * n
    return Mesh(p.reshape(-1, 3), n.reshape(-1, 3), _grid_triangles(segments, rings))


def plane(size: float = 4.0, divisions: int = 16) -> Mesh:
    """A floor: the square [-size/2, size/2]^2 in the y = 0 plane, facing +y, cut into
    divisions x divisions cells of two triangles. The cells matter: Gouraud shading only
    sees a spotlight's cone where it falls on vertices."""
    size = _length("plane", "size", size)
    divisions = _count("plane", "divisions", divisions, 1)
    _budget("plane", 2 * divisions**2)
    s = np.linspace(-size / 2.0, size / 2.0, divisions + 1)
    # rows run along z, columns along x; the grid's (u, v) = (z, x) makes its triangles
    # CCW seen from +y, since z x x = +y.
    z, x = np.meshgrid(s, s, indexing="ij")
    p = np.stack([x, np.zeros_like(x), z], axis=-1).reshape(-1, 3)
    n = np.tile([0.0, 1.0, 0.0], (len(p), 1))
    return Mesh(p, n, _grid_triangles(divisions, divisions))


# The cube's faces: (normal, u, v) with u x v = normal, so the corners -u-v, +u-v, +u+v,
# -u+v run CCW seen from outside.
_CUBE_FACES = (
    ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
    ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
    ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
    ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
)


def cube(size: float = 1.0, divisions: int = 1) -> Mesh:
    """Axis-aligned cube of edge `size` centred on the origin. Each face has its own
    vertices with the face's normal, so even Gouraud shading shows sharp edges; each face
    is cut into divisions x divisions cells of two triangles (as the plane's: Gouraud
    shading sees a point light or a spotlight only at vertices)."""
    half = _length("cube", "size", size) / 2.0
    divisions = _count("cube", "divisions", divisions, 1)
    _budget("cube", 12 * divisions**2)
    if divisions > 1:
        return _divided_cube(half, divisions)
    positions, normals, tris = [], [], []
    for k, (normal, u, v) in enumerate(_CUBE_FACES):
        n, u, v = np.array(normal, float), np.array(u, float), np.array(v, float)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            positions.append(half * (n + su * u + sv * v))
            normals.append(n)
        tris += [(4 * k, 4 * k + 1, 4 * k + 2), (4 * k, 4 * k + 2, 4 * k + 3)]
    return Mesh(np.array(positions), np.array(normals), np.array(tris, dtype=np.int32))


def _divided_cube(half: float, divisions: int) -> Mesh:
    """The cube's faces as (divisions + 1)^2-vertex grids, CCW seen from outside."""
    s = np.linspace(-1.0, 1.0, divisions + 1)
    # rows along v, columns along u: the grid's row x column direction is v x u = -n, so
    # each cell's triangles are taken with the columns as rows (u x v = n, CCW outside)
    su, sv = np.meshgrid(s, s, indexing="ij")  # row: u, column: v
    grid = _grid_triangles(divisions, divisions)
    positions, normals, tris = [], [], []
    for k, (normal, u, v) in enumerate(_CUBE_FACES):
        n, u, v = np.array(normal, float), np.array(u, float), np.array(v, float)
        p = half * (n + su[..., None] * u + sv[..., None] * v)
        positions.append(p.reshape(-1, 3))
        normals.append(np.tile(n, (p.shape[0] * p.shape[1], 1)))
        tris.append(grid + k * (divisions + 1) ** 2)
    return Mesh(np.concatenate(positions), np.concatenate(normals),
                np.concatenate(tris).astype(np.int32))


def utah_teapot(tessellation: int = 8) -> Mesh:
    """Newell's teapot, `tessellation` quads along each patch edge: 64 t^2 - 8 t triangles
    (t >= 2), t = 13 for about 10 000. y up, on y = 0, 1 tall (see app.core.teapot)."""
    t = _count("teapot", "tessellation", tessellation, 1)
    _budget("teapot", 64 * t * t)
    positions, normals, triangles = teapot_geometry(t)
    return Mesh(positions, normals, triangles)


def _grid_triangles(rows: int, cols: int) -> np.ndarray:
    """Two triangles per cell of a (rows + 1) x (cols + 1) vertex grid, row-major, CCW
    when rows x cols (the directions of growing row and column) points to the front."""
    row = cols + 1
    i, j = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = (i * row + j).ravel()
    b, c, d = a + row, a + 1, a + row + 1
    return np.concatenate([np.stack([a, b, c], 1), np.stack([c, b, d], 1)]).astype(np.int32)


def single_triangle(size: float = 1.0) -> Mesh:
    """One triangle in the z = 0 plane facing +z, vertices in CCW order."""
    size = _length("triangle", "size", size)
    p = np.array([[-size, -size, 0.0], [size, -0.6 * size, 0.0], [-0.2 * size, size, 0.0]])
    n = np.tile([0.0, 0.0, 1.0], (3, 1))
    return Mesh(p, n, np.array([[0, 1, 2]], dtype=np.int32))


# name -> (builder, {parameter: type}); the lesson loader checks parameters against this.
MESHES: dict[str, tuple] = {
    "sphere": (uv_sphere, {"segments": int, "rings": int, "radius": float}),
    "icosphere": (icosphere, {"subdivisions": int, "radius": float}),
    "torus": (
        torus,
        {"major_radius": float, "minor_radius": float, "segments": int, "rings": int},
    ),
    "plane": (plane, {"size": float, "divisions": int}),
    "cube": (cube, {"size": float, "divisions": int}),
    "triangle": (single_triangle, {"size": float}),
    "teapot": (utah_teapot, {"tessellation": int}),
}


def _build_cached(name: str, params: tuple) -> Mesh:
    key = ("mesh", name, params)
    mesh = _CACHE.get(key)
    if mesh is not None:
        _CACHE.move_to_end(key)
        return mesh
    builder, _ = MESHES[name]
    return _keep(key, builder(**dict(params)))


def _check_params(name: str, params: dict) -> None:
    _, known = MESHES[name]
    for key, value in params.items():
        if key not in known:
            raise MeshError(
                f"mesh {name!r} has no parameter {key!r}; known: {', '.join(known) or 'none'}"
            )
        want = known[key]
        ok = isinstance(value, int | np.integer) if want is int else isinstance(value, int | float)
        if isinstance(value, bool) or not ok:
            raise MeshError(
                f"mesh {name!r}: {key} must be {'an integer' if want is int else 'a number'}, "
                f"got {value!r}"
            )


# Meshes made or read this process, newest last: {("mesh", name, params) or ("obj", path,
# mtime_ns, size): Mesh}, shared by every renderer, so a command builds each mesh and reads
# each file once. Bounded by count and by bytes, so a sweep of a mesh parameter (24 spheres
# of 40 000 segments are 1.7 GB) or many OBJ files keep memory flat; the newest always stays.
# 512 MiB holds a scene at MAX_SCENE_TRIANGLES (8M triangles of shared vertices, ~300 MB),
# so a big scene's meshes are not read again every frame.
_CACHE: collections.OrderedDict = collections.OrderedDict()
CACHE_ENTRIES = 64
CACHE_BYTES = 512 << 20


def mesh_nbytes(mesh: Mesh) -> int:
    return mesh.positions.nbytes + mesh.normals.nbytes + mesh.triangles.nbytes


def cached_nbytes() -> int:
    """What the mesh cache holds now, in bytes."""
    return sum(mesh_nbytes(m) for m in _CACHE.values())


def _keep(key: tuple, mesh: Mesh) -> Mesh:
    for array in (mesh.positions, mesh.normals, mesh.triangles):
        array.flags.writeable = False  # shared by every caller of the cache
    _CACHE[key] = mesh
    total = cached_nbytes()
    while len(_CACHE) > 1 and (len(_CACHE) > CACHE_ENTRIES or total > CACHE_BYTES):
        _, old = _CACHE.popitem(last=False)
        total -= mesh_nbytes(old)
    return mesh


def _read_obj_cached(path: Path) -> Mesh:
    try:
        st = path.stat()
        key = ("obj", str(path.resolve()), st.st_mtime_ns, st.st_size)
    except OSError:
        return read_obj(path)  # it names the file and the reason
    mesh = _CACHE.get(key)
    if mesh is not None:
        _CACHE.move_to_end(key)
        return mesh
    mesh = read_obj(path)
    for old in [k for k in _CACHE if k[:2] == key[:2]]:
        del _CACHE[old]  # an older version of the same file
    return _keep(key, mesh)


def build_mesh(name: str, params: tuple = (), smooth: bool = True) -> Mesh:
    """The mesh an Object names: a procedural one from MESHES, or an OBJ file path.
    `params` is a sorted tuple of (key, value) pairs; `smooth = False` gives facets.
    Meshes are cached (OBJ files by path, modification time and size) and read-only."""
    params = tuple(sorted(params))
    p = dict(params)
    smooth = bool(p.pop("smooth", smooth))
    params = tuple(sorted(p.items()))
    if name in MESHES:
        _check_params(name, p)
        mesh = _build_cached(name, params)
    elif name.lower().endswith(".obj"):
        mesh = _read_obj_cached(Path(name))
    else:
        raise MeshError(f"unknown mesh {name!r}; known: {', '.join(sorted(MESHES))} or a .obj path")
    return mesh if smooth else mesh.faceted()
