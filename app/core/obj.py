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

Speed: the common lines are parsed with numpy over the whole file at once (`_parse_fast`);
whenever that path meets anything it does not vouch for (another statement, a byte that
is not plain ASCII number syntax, an index out of range, mixed corner formats), the file
is read again line by line (`_parse_lines`), which gives the line-precise error. A mesh
over MAX_TRIANGLES triangles is refused.
"""

from __future__ import annotations

import math
import re
import warnings
from pathlib import Path

import numpy as np

from .trimesh import MAX_TRIANGLES, Mesh, MeshError, vertex_normals

# Plain decimal numbers only: Python's float() and int() also take '1_0' (10), 'nan',
# 'infinity' and non-ASCII digits, none of which an OBJ file means.
_NUMBER = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?")
_INTEGER = re.compile(r"[+-]?[0-9]+")
_PLURAL = {"vertex": "vertices", "normal": "normals",
           "texture coordinate": "texture coordinates"}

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
        if a.lower().lstrip("+-") in ("nan", "inf", "infinity"):
            raise _fail(path, lineno, f"bad number {a!r} in '{keyword}' (not finite)")
        if not _NUMBER.fullmatch(a):
            raise _fail(path, lineno, f"bad number {a!r} in '{keyword}'")
        x = float(a)
        if not math.isfinite(x):
            raise _fail(path, lineno, f"bad number {a!r} in '{keyword}' (not finite)")
        values.append(x)
    return values


def _index(path: Path, lineno: int, token: str, kind: str, count: int) -> int:
    """A 1-based or negative (relative) OBJ index -> a 0-based one."""
    if not _INTEGER.fullmatch(token):
        raise _fail(path, lineno, f"bad {kind} index {token!r}: not an integer")
    i = int(token)
    k = i - 1 if i > 0 else count + i
    if i == 0 or not 0 <= k < count:
        raise _fail(path, lineno,
                    f"bad {kind} index {i}: {count} {_PLURAL[kind]} defined so far (1..{count})")
    return k


def read_obj(path: Path) -> Mesh:
    """The triangles of an OBJ file as a Mesh; MeshError names the file, line and reason."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise MeshError(f"{path}: cannot read the OBJ file: {e.strerror or e}") from e
    fast = _parse_fast(data)
    if fast is None:
        return _parse_lines(path, data.decode("utf-8", errors="replace"))
    positions, normals, corners = fast
    if not len(corners):
        raise MeshError(f"{path}: no faces ('f' lines) in the OBJ file")
    return _assemble(path, positions, normals, corners)


def _parse_lines(path: Path, text: str) -> Mesh:
    """The line-by-line reader: every statement checked, errors with their line."""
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
            if len(corners) > 3 * MAX_TRIANGLES:
                raise _fail(path, lineno, f"more than {MAX_TRIANGLES} triangles, the limit")
        elif keyword in _IGNORED:
            continue
        else:
            raise _fail(path, lineno, f"unknown statement {keyword!r}")

    if not faces_seen:
        raise MeshError(f"{path}: no faces ('f' lines) in the OBJ file")
    return _assemble(path, np.asarray(positions), np.asarray(normals), corners)


def _assemble(path: Path, positions: np.ndarray, normals: np.ndarray, corners) -> Mesh:
    c = np.asarray(corners, dtype=np.int64).reshape(-1, 3, 2)
    if len(c) > MAX_TRIANGLES:
        raise MeshError(f"{path}: {len(c)} triangles is over the limit of {MAX_TRIANGLES}")
    positions = positions.reshape(-1, 3)
    normals = normals.reshape(-1, 3)
    area2 = _double_areas(positions, c[..., 0])
    extent = max((float(np.ptp(positions[:, k])) for k in range(3)), default=0.0) \
        if len(positions) else 0.0
    keep = area2 > 1e-12 * extent * extent
    if not keep.all():
        c = c[keep]
    if len(c) == 0:
        raise MeshError(f"{path}: no faces with a non-zero area in the OBJ file")

    if (c[..., 1] >= 0).all():
        # One vertex per distinct (position, normal) pair the faces use, in pair order.
        key = c[..., 0].ravel() * max(len(normals), 1) + c[..., 1].ravel()
        used, inverse = _compact(key, len(positions) * max(len(normals), 1))
        triangles = inverse.reshape(-1, 3).astype(np.int32)
        pos_i, nrm_i = np.divmod(used, max(len(normals), 1))
        return Mesh(positions[pos_i], normals[nrm_i], triangles)

    used, inverse = _compact(c[..., 0].ravel(), len(positions))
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


def _double_areas(positions: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """|(p_1 - p_0) x (p_2 - p_0)| of (T, 3) vertex indices: np.cross and np.linalg.norm's
    arithmetic, term for term, on contiguous coordinate columns (faster than on (T, 3, 3))."""
    x, y, z = (np.take(np.ascontiguousarray(positions[:, k]), tri) for k in range(3))
    ux, uy, uz = x[:, 1] - x[:, 0], y[:, 1] - y[:, 0], z[:, 1] - z[:, 0]
    vx, vy, vz = x[:, 2] - x[:, 0], y[:, 2] - y[:, 0], z[:, 2] - z[:, 0]
    cx, cy, cz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    return np.sqrt((cx * cx + cy * cy) + cz * cz)


def _compact(keys: np.ndarray, bound: int) -> tuple[np.ndarray, np.ndarray]:
    """np.unique(keys, return_inverse=True) for keys in [0, bound): the used keys in
    increasing order and each key's index among them; by a table, not a sort, when the
    bound is small enough."""
    if bound > 4 * len(keys) + 1024:
        return np.unique(keys, return_inverse=True)
    used = np.zeros(bound, dtype=bool)
    used[keys] = True
    index = np.cumsum(used) - 1
    return np.flatnonzero(used), index[keys]


# --- The fast path ---------------------------------------------------------------------

_LINES = {kw: re.compile(rb"^" + kw + rb"[ \t]+(.*)$", re.M) for kw in (b"v", b"vn", b"vt", b"f")}
_NUMBER_CHARS = b"0123456789.+-eE \t\r"
_INDEX_CHARS = b"0123456789/ \t\r"


# Line kinds of the fast path, told apart by their first bytes.
_OTHER_LINE, _V, _VN, _VT, _F = range(5)
_KEYWORDS = {_V: b"v", _VN: b"vn", _VT: b"vt", _F: b"f"}
# A file whose lines of one kind come in more runs than this is split by the regexes.
_MAX_RUNS = 64


def _line_kinds(data: bytes):
    """(kind, start, end) of every line, in numpy: the kind from its first three bytes
    (`v`, `vn`, `vt` or `f` followed by a space or tab, as `_LINES` matches them)."""
    arr = np.frombuffer(data, dtype=np.uint8)
    ends = np.flatnonzero(arr == 10)
    if not data.endswith(b"\n") and data:
        ends = np.append(ends, len(data))
    starts = np.concatenate([[0], ends[:-1] + 1]) if len(ends) else ends
    # past the end of the file reads its last byte: one of the same (too short) line,
    # which then cannot pass for a keyword and its blank
    last = max(len(data) - 1, 0)
    b0, b1, b2 = (arr[np.minimum(starts + k, last)] for k in range(3))
    blank1, blank2 = (b1 == 32) | (b1 == 9), (b2 == 32) | (b2 == 9)
    kind = np.full(len(starts), _OTHER_LINE, dtype=np.int8)
    v = b0 == ord("v")
    kind[v & blank1] = _V
    kind[v & (b1 == ord("n")) & blank2] = _VN
    kind[v & (b1 == ord("t")) & blank2] = _VT
    kind[(b0 == ord("f")) & blank1] = _F
    return kind, starts, ends


def _bodies(data: bytes, kind, starts, ends, k: int):
    """The lines of kind k with each keyword blanked out (a -1 in place of `f`: the start
    of a face), one bytes object, and their count; None where a keyword's letters appear
    elsewhere in them (not a number line then: the line reader says why). Cut from the
    file in the runs the lines come in, or gathered by a regex when there are many."""
    at = np.flatnonzero(kind == k)
    keyword = _KEYWORDS[k]
    if not len(at):
        return b"", 0
    run_start = at[np.concatenate([[True], np.diff(at) != 1])]
    if len(run_start) <= _MAX_RUNS:
        run_end = at[np.concatenate([np.diff(at) != 1, [True]])]
        text = b"\n".join(data[starts[a]:ends[b]]
                          for a, b in zip(run_start, run_end, strict=True))
    else:
        text = b"\n".join(keyword + b" " + line for line in _LINES[keyword].findall(data))
    if sum(text.count(c) for c in (keyword[:1], keyword[1:]) if c) != len(keyword) * len(at):
        return None
    return text.replace(keyword, b"-1" if k == _F else b" " * len(keyword)), len(at)


def _parse_fast(data: bytes):
    """(positions (V, 3), unit normals (N, 3), corners (3 T, 2)) of a file in the common
    shape: v, vn, vt, f, comment, blank and ignored lines; 3 numbers per v and vn line;
    one corner format and positive indices; every index to a vertex defined before the
    first face. None for anything else (the line reader then reads it, and finds what is
    wrong if anything is)."""
    kind, starts, ends = _line_kinds(data)
    for i in np.flatnonzero(kind == _OTHER_LINE):  # blank, comment, ignored: few
        words = data[starts[i]:ends[i]].split(b"#", 1)[0].split()
        if words and words[0].decode("ascii", "replace") not in _IGNORED:
            return None
    bodies = {k: _bodies(data, kind, starts, ends, k) for k in _KEYWORDS}
    if any(b is None for b in bodies.values()):
        return None
    try:
        v = _numbers_of(*bodies[_V], 3)
        vn = _numbers_of(*bodies[_VN], 3)
    except ValueError:
        return None
    if v is None or vn is None or not (np.isfinite(v).all() and np.isfinite(vn).all()):
        return None
    if bodies[_VT][0].translate(None, _NUMBER_CHARS + b"\n"):
        return None
    if len(vn):
        length = np.linalg.norm(vn, axis=1)
        if (length == 0).any():
            return None
        vn = vn / length[:, None]
    faces, n_faces = bodies[_F]
    if not n_faces:
        return v, vn, np.zeros((0, 2), dtype=np.int64)
    head = kind[:np.flatnonzero(kind == _F)[0]]
    defined = tuple(int(np.count_nonzero(head == k)) for k in (_V, _VT, _VN))
    corners = _faces_of(faces, n_faces, defined)
    return None if corners is None else (v, vn, corners)


def _numbers_of(text: bytes, lines: int, count: int):
    """(L, count) numbers of a body of `lines` lines, or None unless they are plain
    numbers, `count` per line on average."""
    if text.translate(None, _NUMBER_CHARS + b"\n"):
        return None
    values = _fromstring(text, np.float64)
    if values is None or len(values) != count * lines:
        return None
    return values.reshape(-1, count)


def _faces_of(text: bytes, n_faces: int, defined: tuple[int, int, int]):
    """(3 T, 2) corners (position, normal or -1) of the f lines (`_bodies`: each begins
    with -1), fanned round each face's first corner; None unless every corner has one
    format and a positive index in range.

    The lines are parsed in one `np.fromstring`; no index can be negative here ('-' sends
    the file to the line reader), so the -1s mark where each face starts and their
    spacing gives its corner count: no Python work per line."""
    if text.count(b"-") != n_faces or text.translate(None, _INDEX_CHARS + b"\n-"):
        return None  # comments, negative indices, anything else: the line reader
    head = text[:text.find(b"\n")].split()
    if len(head) < 2:
        return None
    slashes, double = head[1].count(b"/"), b"//" in head[1]
    if slashes > 2:
        return None
    flat = text.replace(b"//", b"/0/") if double else text
    values = _fromstring(flat.replace(b"/", b" "), np.int64)
    if values is None:
        return None
    starts = np.flatnonzero(values == -1)
    per_corner = slashes + 1
    counts = np.diff(np.append(starts, len(values))) - 1  # numbers per face line
    n_corners = (len(values) - n_faces) // per_corner
    if len(starts) != n_faces or (counts % per_corner).any() or \
            text.count(b"/") != slashes * n_corners or \
            text.count(b"//") != (n_corners if double else 0):
        return None
    sizes = counts // per_corner
    if (sizes < 3).any():
        return None
    triangles = (counts == 3 * per_corner).all()  # the usual file: no fan to make
    if triangles:
        values = values.reshape(n_faces, -1)[:, 1:].reshape(n_corners, per_corner)
    else:
        values = np.delete(values, starts).reshape(n_corners, per_corner)
    n_v, n_vt, n_vn = defined
    if not ((values[:, 0] >= 1) & (values[:, 0] <= n_v)).all():
        return None
    if values.shape[1] >= 2 and not double and \
            not ((values[:, 1] >= 1) & (values[:, 1] <= n_vt)).all():
        return None
    if values.shape[1] == 3:
        if not ((values[:, 2] >= 1) & (values[:, 2] <= n_vn)).all():
            return None
        pn = values[:, 2] - 1
    else:
        pn = np.full(len(values), -1)
    pv = values[:, 0] - 1
    if (sizes - 2).sum() > MAX_TRIANGLES:
        return None  # the line reader says where the limit is passed
    if triangles:
        return np.stack([pv, pn], axis=1)
    face_start = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    tri_face = np.repeat(np.arange(len(sizes)), sizes - 2)
    k = np.arange(len(tri_face)) - np.repeat(np.cumsum(sizes - 2) - (sizes - 2), sizes - 2) + 1
    f0 = face_start[tri_face]
    idx = np.stack([f0, f0 + k, f0 + k + 1], axis=1).ravel()
    return np.stack([pv[idx], pn[idx]], axis=1)


def _fromstring(text: bytes, dtype):
    """Whitespace-separated numbers parsed in C (no Python object per number); None if
    the text does not parse to its end."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return np.fromstring(text, dtype=dtype, sep=" ")
        except (ValueError, DeprecationWarning):
            return None
