"""Transforms, named destination_from_source (pbrt's habit): `clip_from_view @ view_from_world`
reads as a chain. 4x4 float64 matrices acting on column vectors, as in OpenGL."""

from __future__ import annotations

import math

import numpy as np

from .model import Camera, Object


def normalize(v: np.ndarray, floor: float = 1e-30) -> np.ndarray:
    """Unit vectors along the last axis; a zero vector stays zero instead of NaN."""
    v = np.asarray(v, dtype=np.float64)
    length = np.sqrt(np.sum(v * v, axis=-1, keepdims=True))
    return v / np.maximum(length, floor)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors: the products and differences np.cross makes, in the same
    order (so the same float64 bits), without its ~20 us of array handling per call (an
    orbit makes a view matrix every frame)."""
    a0, a1, a2 = (float(x) for x in a)
    b0, b1, b2 = (float(x) for x in b)
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def view_from_world(camera: Camera) -> np.ndarray:
    """gluLookAt(eye, target, up)."""
    eye = np.asarray(camera.eye, dtype=np.float64)
    f = normalize(np.asarray(camera.target, dtype=np.float64) - eye)
    s = normalize(cross(f, np.asarray(camera.up, dtype=np.float64)))
    u = cross(s, f)
    m = np.identity(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def clip_from_view(camera: Camera, aspect: float) -> np.ndarray:
    """gluPerspective(fov_y, aspect, near, far)."""
    f = 1.0 / math.tan(math.radians(camera.fov_y) / 2.0)
    n, fa = camera.near, camera.far
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (fa + n) / (n - fa)
    m[2, 3] = 2.0 * fa * n / (n - fa)
    m[3, 2] = -1.0
    return m


def rotation(degrees_xyz) -> np.ndarray:
    """glRotate about x, then y, then z as written in code: R = Rx @ Ry @ Rz."""
    ax, ay, az = (math.radians(a) for a in degrees_xyz)
    cx, sx, cy, sy, cz, sz = (
        math.cos(ax), math.sin(ax), math.cos(ay), math.sin(ay), math.cos(az), math.sin(az)
    )
    rx = np.array([[1, 0, 0, 0], [0, cx, -sx, 0], [0, sx, cx, 0], [0, 0, 0, 1]], dtype=float)
    ry = np.array([[cy, 0, sy, 0], [0, 1, 0, 0], [-sy, 0, cy, 0], [0, 0, 0, 1]], dtype=float)
    rz = np.array([[cz, -sz, 0, 0], [sz, cz, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float)
    return rx @ ry @ rz


def world_from_object(obj: Object) -> np.ndarray:
    """glTranslate(t); glRotate(x); glRotate(y); glRotate(z); glScale(s)."""
    t = np.identity(4)
    t[:3, 3] = obj.translate
    s = np.diag([*obj.scale, 1.0])
    return t @ rotation(obj.rotate) @ s


def normal_matrix(m4: np.ndarray) -> np.ndarray:
    """GL's normal transform: the inverse transpose of the upper 3x3."""
    return np.linalg.inv(m4[:3, :3]).T


def window_from_ndc(width: int, height: int) -> np.ndarray:
    """glViewport(0, 0, w, h) and glDepthRange(0, 1), with image rows counted from the top:
    x_w = (x + 1) w / 2, y_w = (1 - y) h / 2, z_w = (z + 1) / 2."""
    m = np.identity(4)
    m[0, 0], m[0, 3] = width / 2.0, width / 2.0
    m[1, 1], m[1, 3] = -height / 2.0, height / 2.0
    m[2, 2], m[2, 3] = 0.5, 0.5
    return m


def transform_points(m4: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(N, 3) points -> (N, 3): m4 @ [p, 1] for an affine m4 (no projective row)."""
    return points @ m4[:3, :3].T + m4[:3, 3]


def homogeneous(m4: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(N, 3) points -> (N, 4): the full m4 @ [p, 1], e.g. clip coordinates."""
    return np.concatenate([points, np.ones((len(points), 1))], axis=1) @ m4.T
