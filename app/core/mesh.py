"""Procedural meshes and an OBJ reader, with face and vertex normals.

A mesh is indexed triangles, counter-clockwise seen from the front (GL_CCW). Flat shading
takes each triangle's *last* vertex (GL's provoking vertex), so a triangle's vertex order
matters as much as its winding.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


class MeshError(ValueError):
    """An unknown mesh, a bad parameter or an unreadable OBJ file."""


@dataclass(frozen=True, eq=False)
class Mesh:
    positions: np.ndarray  # (V, 3) float64, object space
    normals: np.ndarray  # (V, 3) float64, unit
    triangles: np.ndarray  # (T, 3) int32 indices, CCW from the front

    @property
    def face_normals(self) -> np.ndarray:
        """(T, 3) unit normals of the triangles' planes, from the winding."""
        p = self.positions[self.triangles]
        n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return n / np.maximum(length, 1e-300)

    def faceted(self) -> Mesh:
        """Every triangle with its own three vertices and its face normal (a faceted look
        even under Gouraud)."""
        p = self.positions[self.triangles].reshape(-1, 3)
        n = np.repeat(self.face_normals, 3, axis=0)
        t = np.arange(len(p), dtype=np.int32).reshape(-1, 3)
        return Mesh(p, n, t)


def vertex_normals(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted average of the adjacent faces' normals."""
    p = positions[triangles]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])  # length = 2 * area
    acc = np.zeros_like(positions)
    for k in range(3):
        np.add.at(acc, triangles[:, k], n)
    length = np.linalg.norm(acc, axis=1, keepdims=True)
    return acc / np.maximum(length, 1e-300)


def uv_sphere(segments: int = 24, rings: int = 12, radius: float = 1.0) -> Mesh:
    """Latitude-longitude sphere; the normals are the exact sphere normals."""
    if segments < 3 or rings < 2:
        raise MeshError("sphere needs segments >= 3 and rings >= 2")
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


def single_triangle(size: float = 1.0) -> Mesh:
    """One triangle in the z = 0 plane facing +z, vertices in CCW order."""
    p = np.array([[-size, -size, 0.0], [size, -0.6 * size, 0.0], [-0.2 * size, size, 0.0]])
    n = np.tile([0.0, 0.0, 1.0], (3, 1))
    return Mesh(p, n, np.array([[0, 1, 2]], dtype=np.int32))


# name -> (builder, {parameter: type}); the lesson loader checks parameters against this.
MESHES: dict[str, tuple] = {
    "sphere": (uv_sphere, {"segments": int, "rings": int, "radius": float}),
    "triangle": (single_triangle, {"size": float}),
}


@functools.lru_cache(maxsize=64)
def _build_cached(name: str, params: tuple) -> Mesh:
    builder, _ = MESHES[name]
    return builder(**dict(params))


def build_mesh(name: str, params: tuple = (), smooth: bool = True) -> Mesh:
    """The mesh an Object names: a procedural one from MESHES, or an OBJ file path.
    `params` is a sorted tuple of (key, value) pairs; `smooth = False` gives facets."""
    params = tuple(sorted(params))
    p = dict(params)
    smooth = bool(p.pop("smooth", smooth))
    params = tuple(sorted(p.items()))
    if name in MESHES:
        mesh = _build_cached(name, params)
    elif name.lower().endswith(".obj"):
        from .obj import read_obj  # noqa: PLC0415  (only scenes with OBJ files need it)

        mesh = read_obj(Path(name))
    else:
        raise MeshError(f"unknown mesh {name!r}; known: {', '.join(sorted(MESHES))} or a .obj path")
    return mesh if smooth else mesh.faceted()
