"""A small Wavefront OBJ reader: positions, normals and polygonal faces.

Read: `v x y z` (a fourth w or trailing r g b colour numbers are ignored), `vn x y z`,
`vt u [v [w]]` (counted so that indices line up, otherwise ignored) and `f` with corners
`v`, `v/vt`, `v//vn` or `v/vt/vn`, 1-based, or negative to count back from the last one
defined so far. A polygon of n corners becomes n - 2 triangles fanned around its first
corner, so a convex polygon keeps its winding. `#` starts a comment; `o`, `g`, `s`,
`usemtl`, `mtllib` and the line and point elements `l`, `p` are ignored. Any other
statement, a bad number or a bad index is an error `path:line: reason`.

Normals: when every face corner names one, the file's normals are used (normalized), and
a position with different normals in different faces becomes several vertices. Otherwise
the whole mesh gets `vertex_normals`, area-weighted from its faces. Zero-area triangles
are dropped, and vertices no face uses are left out.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .mesh import Mesh, MeshError, vertex_normals

_IGNORED = frozenset({"o", "g", "s", "usemtl", "mtllib", "l", "p"})


def _fail(path: Path, lineno: int, reason: str) -> MeshError:
    return MeshError(f"{path}:{lineno}: {reason}")


def _numbers(
    path: Path, lineno: int, keyword: str, args: list[str], counts: tuple[int, ...]
) -> list[float]:
    if len(args) not in counts:
        want = " or ".join(str(c) for c in counts)
        raise _fail(path, lineno, f"'{keyword}' needs {want} numbers, got {len(args)}")
    values = []
    for a in args:
        try:
            x = float(a)
        except ValueError:
            raise _fail(path, lineno, f"bad number {a!r} in '{keyword}'") from None
        if not math.isfinite(x):
            raise _fail(path, lineno, f"bad number {a!r} in '{keyword}' (not finite)")
        values.append(x)
    return values


def _index(path: Path, lineno: int, token: str, kind: str, count: int) -> int:
    """A 1-based or negative (relative) OBJ index -> a 0-based one."""
    try:
        i = int(token)
    except ValueError:
        raise _fail(path, lineno, f"bad {kind} index {token!r}: not an integer") from None
    k = i - 1 if i > 0 else count + i
    if i == 0 or not 0 <= k < count:
        raise _fail(
            path, lineno, f"bad {kind} index {i}: {count} {kind}s defined so far (1..{count})"
        )
    return k


def read_obj(path: Path) -> Mesh:
    """The triangles of an OBJ file as a Mesh; MeshError names the file, line and reason."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as e:
        raise MeshError(f"{path}: cannot read the OBJ file: {e.strerror or e}") from e

    positions: list[list[float]] = []
    normals: list[list[float]] = []
    n_texcoords = 0
    corners: list[tuple[int, int]] = []  # (position, normal or -1) per triangle corner
    faces_seen = 0

    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        keyword, *args = line.split()
        if keyword == "v":
            positions.append(_numbers(path, lineno, "v", args, (3, 4, 6, 7))[:3])
        elif keyword == "vn":
            values = _numbers(path, lineno, "vn", args, (3,))
            length = math.sqrt(sum(c * c for c in values))
            if length == 0.0:
                raise _fail(path, lineno, "zero-length normal in 'vn'")
            normals.append([c / length for c in values])
        elif keyword == "vt":
            _numbers(path, lineno, "vt", args, (1, 2, 3))
            n_texcoords += 1
        elif keyword == "f":
            if len(args) < 3:
                raise _fail(path, lineno, f"a face needs at least 3 corners, got {len(args)}")
            face = []
            for token in args:
                parts = token.split("/")
                if len(parts) > 3 or parts[0] == "":
                    raise _fail(path, lineno, f"bad face corner {token!r}")
                v = _index(path, lineno, parts[0], "vertex", len(positions))
                if len(parts) > 1 and parts[1] != "":
                    _index(path, lineno, parts[1], "texture coordinate", n_texcoords)
                vn = -1
                if len(parts) == 3 and parts[2] != "":
                    vn = _index(path, lineno, parts[2], "normal", len(normals))
                face.append((v, vn))
            for k in range(1, len(face) - 1):  # fan around the first corner
                corners += [face[0], face[k], face[k + 1]]
            faces_seen += 1
        elif keyword in _IGNORED:
            continue
        else:
            raise _fail(path, lineno, f"unknown statement {keyword!r}")

    if not faces_seen:
        raise MeshError(f"{path}: no faces ('f' lines) in the OBJ file")
    return _assemble(path, np.asarray(positions), np.asarray(normals), corners)


def _assemble(path: Path, positions: np.ndarray, normals: np.ndarray, corners: list) -> Mesh:
    c = np.asarray(corners, dtype=np.int64).reshape(-1, 3, 2)
    tp = positions[c[..., 0]]
    area2 = np.linalg.norm(np.cross(tp[:, 1] - tp[:, 0], tp[:, 2] - tp[:, 0]), axis=1)
    extent = float(np.ptp(positions, axis=0).max()) if len(positions) else 0.0
    c = c[area2 > 1e-12 * extent * extent]
    if len(c) == 0:
        raise MeshError(f"{path}: no faces with a non-zero area in the OBJ file")

    if (c[..., 1] >= 0).all():
        # One vertex per distinct (position, normal) pair the faces use.
        pairs, inverse = np.unique(c.reshape(-1, 2), axis=0, return_inverse=True)
        triangles = inverse.reshape(-1, 3).astype(np.int32)
        return Mesh(positions[pairs[:, 0]], normals[pairs[:, 1]], triangles)

    used, inverse = np.unique(c[..., 0].ravel(), return_inverse=True)
    p = positions[used]
    triangles = inverse.reshape(-1, 3).astype(np.int32)
    n = vertex_normals(p, triangles)
    # Where the faces round a vertex cancel out (a sheet folded back on itself) take the
    # normal of one of them rather than leave a zero normal.
    zero = np.linalg.norm(n, axis=1) < 0.5
    if zero.any():
        face_of = np.empty(len(p), dtype=np.int64)  # any triangle at each vertex will do
        face_of[triangles.ravel()] = np.repeat(np.arange(len(triangles)), 3)
        face_normals = Mesh(p, n, triangles).face_normals
        n[zero] = face_normals[face_of[zero]]
    return Mesh(p, n, triangles)
