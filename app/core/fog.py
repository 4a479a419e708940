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

import numpy as np

from .model import Fog

# density * z is capped here before exp(): e^{-700} is already 0 in float64, and the cap
# keeps 0 * inf (density 0, z = inf) from becoming NaN.
_EXPONENT_CAP = 700.0


def fog_factor(fog: Fog, z: np.ndarray) -> np.ndarray:
    """GL's f: 1 means no fog, 0 means only fog. A float32 or float16 z keeps its type."""
    z = np.asarray(z)
    if z.dtype.kind != "f":
        z = z.astype(np.float64)
    if fog.mode == "linear":
        if fog.end == fog.start:
            # GL leaves it undefined. Our rule: no fog before end, all fog from it (what
            # (end - z) / 0 -> +-inf clamps to). Mesa's fixed function gives clamp(z - end).
            return np.where(z < fog.end, 1.0, 0.0).astype(z.dtype)
        f = (fog.end - z) / (fog.end - fog.start)
    elif fog.mode == "exp":
        f = np.exp(-_density_z(fog.density, z))
    else:  # exp2
        f = np.exp(-np.minimum(_density_z(fog.density, z), math.sqrt(_EXPONENT_CAP)) ** 2)
    return np.clip(f, 0.0, 1.0)


def _density_z(density: float, z: np.ndarray) -> np.ndarray:
    if density == 0.0:
        return np.zeros_like(z)
    return np.minimum(density * z, _EXPONENT_CAP)


def phi_lecture(fog: Fog, z: np.ndarray) -> np.ndarray:
    """The lecture's phi as written (E3): EXP/EXP2 the same exponential as GL's f, LINEAR
    (z - z0) / (z1 - z0); clamped to [0, 1] like f."""
    if fog.mode == "linear":
        return 1.0 - fog_factor(fog, z)
    return fog_factor(fog, z)


def apply_fog(rgba: np.ndarray, fog: Fog, z: np.ndarray, lecture: bool = False) -> np.ndarray:
    """Blend (N, 4) fragment colours towards the fog colour; alpha is left as it is."""
    rgba = np.asarray(rgba)
    c_fog = np.asarray(fog.color[:3], dtype=rgba.dtype if rgba.dtype.kind == "f" else np.float64)
    if lecture:  # c' = (1 - phi) c_p + phi c_fog
        phi = phi_lecture(fog, z)[:, None]
        rgb = (1.0 - phi) * rgba[:, :3] + phi * c_fog
    else:  # C' = f C + (1 - f) C_fog
        f = fog_factor(fog, z)[:, None]
        rgb = f * rgba[:, :3] + (1.0 - f) * c_fog
    return np.concatenate([rgb, rgba[:, 3:4]], axis=1)
