r"""Fog (OpenGL 2.1, 3.10): C' = f C + (1 - f) C_fog, alpha unchanged.

    LINEAR  f = (end - z) / (end - start)
    EXP     f = e^{-density z}
    EXP2    f = e^{-(density z)^2}

f is clamped to [0, 1]; z is the eye-space distance (|z_eye| as Mesa does, or radial).
The lecture writes c' = (1 - phi) c_p + phi c_fog with phi = e^{-lambda z} (E3): phi then
weights the *fog*, so nearby objects are fully fogged. Its LINEAR phi = (z - z0)/(z1 - z0)
is 1 - f and agrees with GL.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .model import FOG_DISTANCES, FOG_MODES, Fog

# density * z is capped here before exp(): e^{-700} is already 0 in float64, and the cap
# keeps 0 * inf (density 0, z = inf) from becoming NaN.
_EXPONENT_CAP = 700.0


def fog_factor(fog: Fog, z: np.ndarray) -> np.ndarray:
    """GL's f: 1 means no fog, 0 means only fog. A float32 or float16 z keeps its type."""
    z = np.asarray(z)
    if z.dtype.kind != "f":
        z = z.astype(np.float64)
    match fog.mode:
        case "linear":
            if fog.end == fog.start:
                # GL leaves it undefined. Our rule: no fog before end, all fog from it (what
                # (end - z) / 0 -> +-inf clamps to). Mesa's fixed function gives
                # clamp(z - end).
                return np.where(z < fog.end, 1.0, 0.0).astype(z.dtype)
            f = (fog.end - z) / (fog.end - fog.start)
        case "exp":
            f = np.exp(-_density_z(fog.density, z))
        case "exp2":
            f = np.exp(-np.minimum(_density_z(fog.density, z), math.sqrt(_EXPONENT_CAP)) ** 2)
        case mode:
            raise ValueError(f"unknown fog mode {mode!r} (one of {', '.join(FOG_MODES)})")
    return np.clip(f, 0.0, 1.0)


def _density_z(density: float, z: np.ndarray) -> np.ndarray:
    if density == 0.0:
        return np.zeros_like(z)
    return np.minimum(density * z, _EXPONENT_CAP)


def _phi(fog: Fog, f: np.ndarray) -> np.ndarray:
    """The lecture's phi from GL's f: LINEAR (z - z0) / (z1 - z0) = 1 - f, EXP and EXP2 the
    same exponential as f (E3)."""
    match fog.mode:
        case "linear":
            return 1.0 - f
        case "exp" | "exp2":
            return f
        case mode:
            raise ValueError(f"unknown fog mode {mode!r} (one of {', '.join(FOG_MODES)})")


def phi_lecture(fog: Fog, z: np.ndarray) -> np.ndarray:
    """The lecture's phi as written (E3): EXP/EXP2 the same exponential as GL's f, LINEAR
    (z - z0) / (z1 - z0); clamped to [0, 1] like f."""
    return _phi(fog, fog_factor(fog, z))


def fog_distance(fog: Fog, p_eye: np.ndarray) -> np.ndarray:
    """z of (N, 3) eye-space points: |z_eye| (GL's eye plane, as Mesa takes it) or the
    radial distance |p|."""
    match fog.distance:
        case "eye_z":
            return np.abs(p_eye[:, 2])
        case "radial":
            return np.sqrt(np.sum(p_eye * p_eye, axis=1))
        case distance:
            raise ValueError(f"unknown fog distance {distance!r} "
                             f"(one of {', '.join(FOG_DISTANCES)})")


@dataclass(frozen=True, eq=False)
class Fogged:
    """(N, 4) colours after fog and the factors they were blended with."""

    rgba: np.ndarray
    z: np.ndarray  # (N,) the distance fogged by
    f: np.ndarray  # (N,) GL's factor
    phi: np.ndarray | None  # (N,) the lecture's phi (E3 only)


def fogged(rgba: np.ndarray, fog: Fog, z: np.ndarray, lecture: bool = False) -> Fogged:
    """Blend (N, 4) fragment colours towards the fog colour, alpha left as it is:
    GL C' = f C + (1 - f) C_fog; the lecture (E3) c' = (1 - phi) c_p + phi c_fog."""
    rgba = np.asarray(rgba)
    c_fog = np.asarray(fog.color[:3], dtype=rgba.dtype if rgba.dtype.kind == "f" else np.float64)
    f = fog_factor(fog, z)
    if lecture:
        phi = _phi(fog, f)
        rgb = (1.0 - phi[:, None]) * rgba[:, :3] + phi[:, None] * c_fog
    else:
        phi = None
        rgb = f[:, None] * rgba[:, :3] + (1.0 - f[:, None]) * c_fog
    return Fogged(np.concatenate([rgb, rgba[:, 3:4]], axis=1), np.asarray(z), f, phi)


def apply_fog(rgba: np.ndarray, fog: Fog, z: np.ndarray, lecture: bool = False) -> np.ndarray:
    """`fogged`'s colours."""
    return fogged(rgba, fog, z, lecture).rgba
