"""A triangle mesh: its type, its limits and its normals, what the procedural meshes
(mesh.py) and the OBJ reader (obj.py) both make.

Indexed triangles, counter-clockwise seen from the front (GL_CCW). Flat shading takes each
triangle's *last* vertex (GL's provoking vertex), so a triangle's vertex order matters as
much as its winding.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class MeshError(ValueError):
    """An unknown mesh, a bad parameter or an unreadable OBJ file."""


# A guard against a typo in a lesson (tessellation = 10000) eating all memory: per mesh
# (procedural or OBJ file); over a whole scene: mesh.MAX_SCENE_TRIANGLES.
MAX_TRIANGLES = 4_000_000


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
    idx = triangles.ravel()
    for c in range(3):  # bincount sums per vertex far faster than np.add.at
        acc[:, c] = np.bincount(idx, weights=np.repeat(n[:, c], 3), minlength=len(positions))
    length = np.linalg.norm(acc, axis=1, keepdims=True)
    return acc / np.maximum(length, 1e-300)
