"""Closed forms of the predict exercises, written here from the lecture's formulas and the
lesson's numbers, independent of the renderer: the camera's ray through the pixel's centre
meets the floor (or the triangle), and the term follows from there. Each exercise also has
the student's route (`from_givens`: the formula applied to the task's givens as shown, 4
significant digits) and plausible mistakes (which must fail).

    CLOSED[(slug, number)] = Closed(value(ex), from_givens(g), {name: mistake(ex, g)})
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def look_at(camera) -> np.ndarray:
    """gluLookAt's rotation rows (s, u, -f) and the eye: world -> eye."""
    eye = np.asarray(camera.eye, float)
    f = unit(np.asarray(camera.target, float) - eye)
    s = unit(np.cross(f, camera.up))
    u = np.cross(s, f)
    return np.array([s, u, -f]), eye


def to_eye(camera, p) -> np.ndarray:
    r, eye = look_at(camera)
    return r @ (np.asarray(p, float) - eye)


def ray(camera, size, x, y) -> tuple[np.ndarray, np.ndarray]:
    """The eye and the world direction through the centre of pixel (x, y), row 0 on top."""
    w, h = size
    t = math.tan(math.radians(camera.fov_y) / 2)
    nx = (x + 0.5) / w * 2 - 1
    ny = 1 - (y + 0.5) / h * 2
    r, eye = look_at(camera)
    s, u, back = r
    return eye, unit(-back + s * nx * t * w / h + u * ny * t)


def on_floor(scene, size, x, y, height: float) -> np.ndarray:
    """Where the ray through (x, y) meets the plane y = height."""
    eye, d = ray(scene.camera, size, x, y)
    return eye + d * (height - eye[1]) / d[1]


def window(scene, size, p) -> np.ndarray:
    """GL window coordinates of world point p: x right, y up from the bottom edge."""
    w, h = size
    q = to_eye(scene.camera, p)
    t = math.tan(math.radians(scene.camera.fov_y) / 2)
    ndc = np.array([q[0] / (-q[2]) / (t * w / h), q[1] / (-q[2]) / t])
    return (ndc + 1) / 2 * np.array([w, h])


def rot(deg) -> np.ndarray:
    ax, ay, az = np.radians(deg)
    rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]])
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    rz = np.array([[math.cos(az), -math.sin(az), 0], [math.sin(az), math.cos(az), 0], [0, 0, 1]])
    return rx @ ry @ rz


def rgb(c) -> np.ndarray:
    return np.asarray(c[:3], dtype=np.float64)


# --- 03: the scanline of the facing triangle --------------------------------------------------


def triangle_03(ex):
    """Lesson 03's triangle: its corners (window, y up), sorted top first, and their lit
    colours: three point lights, diffuse only, n = +z, no attenuation or ambient."""
    s = ex.scene
    size = 1.15
    corners = np.array([[-size, -size, 0], [size, -0.6 * size, 0], [-0.2 * size, size, 0]])
    colours = []
    for p in corners:
        c = np.zeros(3)
        for light in s.lights:
            n_dot_l = float(np.dot((0, 0, 1), unit(np.asarray(light.position) - p)))
            c += rgb(light.diffuse) * max(n_dot_l, 0.0)
        colours.append(np.clip(c, 0, 1))
    xy = np.array([window(s, ex.size, p) for p in corners])
    order = np.argsort(-xy[:, 1])
    return xy[order], np.array(colours)[order]


def scan_03(ex):
    (x1, y1), (x2, y2), (x3, y3) = triangle_03(ex)[0]
    i1, i2, i3 = triangle_03(ex)[1]
    ys = ex.size[1] - ex.pixel[1] - 0.5
    xp = ex.pixel[0] + 0.5
    assert y2 < ys < y1, "the exercise's pixel is on edge 1-2's part of the triangle"
    ia = (i1 * (ys - y2) + i2 * (y1 - ys)) / (y1 - y2)  # the lecture's I_a
    ib = (i1 * (ys - y3) + i3 * (y1 - ys)) / (y1 - y3)
    xa = (x1 * (ys - y2) + x2 * (y1 - ys)) / (y1 - y2)
    xb = (x1 * (ys - y3) + x3 * (y1 - ys)) / (y1 - y3)
    ip = (ia * (xb - xp) + ib * (xp - xa)) / (xb - xa)
    return {"Ia": ia, "Ib": ib, "Ip": ip, "xa": xa, "xb": xb, "xp": xp}


# --- 04: Phong's interpolated normal on the icosphere -----------------------------------------


def normal_04(ex):
    """N_p at the pixel, linear on the screen (the exercise's interpolation), in eye space."""
    from app.core.mesh import build_mesh  # noqa: PLC0415  (the mesh's data, not a renderer)

    s, obj = ex.scene, ex.scene.objects[0]
    mesh = build_mesh(obj.mesh, obj.mesh_params)
    r_model = rot(obj.rotate)
    r_view, _ = look_at(s.camera)
    world = mesh.positions @ r_model.T * np.asarray(obj.scale) + obj.translate
    xy = np.array([window(s, ex.size, p) for p in world])
    depth = np.array([-to_eye(s.camera, p)[2] for p in world])
    px = np.array([ex.pixel[0] + 0.5, ex.size[1] - ex.pixel[1] - 0.5])
    best = None
    for tri in mesh.triangles:
        a, b, c = xy[tri]
        m = np.array([b - a, c - a]).T
        if abs(np.linalg.det(m)) < 1e-12 or np.linalg.det(m) < 0:
            continue  # degenerate or facing away
        u, v = np.linalg.solve(m, px - a)
        lam = np.array([1 - u - v, u, v])
        if (lam >= 0).all():
            z = lam @ depth[tri]
            if best is None or z < best[0]:
                best = (z, tri, lam)
    _, tri, lam = best
    n_eye = mesh.normals[tri] @ r_model.T @ r_view.T
    return lam @ n_eye


def light_dir_eye(ex, k=0):
    r_view, _ = look_at(ex.scene.camera)
    return unit(r_view @ np.asarray(ex.scene.lights[k].direction, float))


# --- the closed forms --------------------------------------------------------------------------


@dataclass
class Closed:
    value: Callable  # (ex) -> the quantity, from the scene alone
    from_givens: Callable | None = None  # (givens by symbol) -> the student's result
    mistakes: dict[str, Callable] = field(default_factory=dict)  # (ex, givens) -> a wrong one


def g3(v: str) -> np.ndarray:
    return np.array([float(x) for x in v.strip("()").split(",")])


def _05(ex):
    s = ex.scene
    m_amb = rgb(s.objects[1].material.ambient)
    return m_amb * rgb(s.lights[0].ambient) + m_amb * rgb(s.light_model.ambient)


def _08(ex):
    s = ex.scene
    eye, d = ray(s.camera, ex.size, *ex.pixel)
    c = np.asarray(s.objects[0].translate, float)
    radius = s.objects[0].scale[0]
    b = np.dot(d, eye - c)
    t = -b - math.sqrt(b * b - (np.dot(eye - c, eye - c) - radius**2))
    r_view, _ = look_at(s.camera)
    n = r_view @ unit(eye + t * d - c)
    h = unit(light_dir_eye(ex) + np.array([0, 0, 1.0]))
    return float(np.dot(n, h))


def _10(ex):
    s, light = ex.scene, ex.scene.lights[0]
    p = on_floor(s, ex.size, *ex.pixel, s.objects[1].translate[1])
    r = np.linalg.norm(np.asarray(light.position) - p)
    return 1 / (light.constant_attenuation + light.linear_attenuation * r
                + light.quadratic_attenuation * r * r)


def _11_cos(ex):
    s, light = ex.scene, ex.scene.lights[0]
    p = on_floor(s, ex.size, *ex.pixel, s.objects[0].translate[1])
    cos = float(np.dot(-unit(np.asarray(light.position) - p), unit(light.spot_direction)))
    assert cos >= math.cos(math.radians(light.spot_cutoff)), "inside the cone"
    return cos


def _12(ex):
    s, m = ex.scene, ex.scene.objects[2].material
    return rgb(s.light_model.ambient) * rgb(m.ambient) + rgb(m.emission)


def _15_parts(ex):
    s, sq = ex.scene, ex.scene.objects[1]
    # the square faces the light (0, 0, 1) and the camera: n.l = 1, no ambient in m_amb
    src = rgb(sq.material.diffuse) * rgb(s.lights[0].diffuse) + rgb(s.light_model.ambient) * rgb(
        sq.material.ambient)
    dst = np.round(rgb(s.background) * 255) / 255  # the 8-bit buffer
    return src, dst, sq.material.diffuse[3]


def _17_parts(ex):
    s, floor = ex.scene, ex.scene.objects[0]
    p = on_floor(s, ex.size, *ex.pixel, floor.translate[1])
    z = abs(to_eye(s.camera, p)[2])
    light, m = s.lights[0], floor.material
    n_dot_l = max(float(np.dot((0, 1, 0), unit(light.direction))), 0)
    c = rgb(s.light_model.ambient) * rgb(m.ambient) + rgb(m.diffuse) * rgb(light.diffuse) * n_dot_l
    return z, c, rgb(s.fog.color)


def _15(ex):
    src, dst, a = _15_parts(ex)
    return a * src + a * dst  # glBlendFunc(GL_SRC_ALPHA, GL_SRC_ALPHA)


def fogged(f, c, fog):
    return f * c + (1 - f) * fog  # OpenGL: c'_p = f c_p + (1 - f) c_fog


def _17(ex):
    z, c, fog = _17_parts(ex)
    return fogged(math.exp(-ex.scene.fog.density * z), c, fog)


def _17_givens(g, f_of=lambda lam_z: math.exp(-lam_z)):
    return fogged(f_of(float(g["λ"]) * float(g["z"])), g3(g["c_p"]), g3(g["c_fog"]))


def _17_e3(ex, g):
    phi = math.exp(-float(g["λ"]) * float(g["z"]))  # the lecture's phi weights the fog
    return (1 - phi) * g3(g["c_p"]) + phi * g3(g["c_fog"])


CLOSED: dict[tuple[str, int], Closed] = {
    ("03-gouraud-eskaneatzea", 1): Closed(
        lambda ex: scan_03(ex)["Ia"],
        lambda g: (g3(g["I_1"]) * (float(g["y_s"]) - float(g["y_2"]))
                   + g3(g["I_2"]) * (float(g["y_1"]) - float(g["y_s"])))
        / (float(g["y_1"]) - float(g["y_2"])),
        {"weights swapped": lambda ex, g: (g3(g["I_1"]) * (float(g["y_1"]) - float(g["y_s"]))
                                          + g3(g["I_2"]) * (float(g["y_s"]) - float(g["y_2"])))
         / (float(g["y_1"]) - float(g["y_2"])),
         "edge 1-3 (that is I_b)": lambda ex, g: scan_03(ex)["Ib"]}),
    ("03-gouraud-eskaneatzea", 2): Closed(
        lambda ex: scan_03(ex)["Ip"],
        lambda g: (g3(g["I_a"]) * (float(g["x_b"]) - float(g["x_p"]))
                   + g3(g["I_b"]) * (float(g["x_p"]) - float(g["x_a"])))
        / (float(g["x_b"]) - float(g["x_a"])),
        {"weights swapped": lambda ex, g: (g3(g["I_a"]) * (float(g["x_p"]) - float(g["x_a"]))
                                          + g3(g["I_b"]) * (float(g["x_b"]) - float(g["x_p"])))
         / (float(g["x_b"]) - float(g["x_a"])),
         "the mean of I_a and I_b": lambda ex, g: (g3(g["I_a"]) + g3(g["I_b"])) / 2}),
    ("04-phong-normalak", 1): Closed(
        lambda ex: float(np.dot(unit(normal_04(ex)), light_dir_eye(ex))),
        lambda g: float(np.dot(unit(g3(g["N_p"])), g3(g["l"]))),
        {"N_p not normalized": lambda ex, g: float(np.dot(g3(g["N_p"]), g3(g["l"])))}),
    ("05-ingurune-argia", 1): Closed(
        _05,
        lambda g: g3(g["m_amb"]) * g3(g["s_amb"]) + g3(g["m_amb"]) * g3(g["a_glob"]),
        {"m_amb alone": lambda ex, g: g3(g["m_amb"]),
         "m_amb + s_amb": lambda ex, g: np.clip(g3(g["m_amb"]) + g3(g["s_amb"]), 0, 1)}),
    ("08-blinn-erdibidea", 1): Closed(
        _08,
        lambda g: float(np.dot(g3(g["n"]), unit(g3(g["l"]) + [0, 0, 1]))),
        {"h not normalized": lambda ex, g: float(np.dot(g3(g["n"]), g3(g["l"]) + [0, 0, 1])),
         "n.l instead": lambda ex, g: float(np.dot(g3(g["n"]), g3(g["l"])))}),
    ("10-ahuldura", 2): Closed(
        _10,
        lambda g: 1 / (float(g["s_c"]) + float(g["s_l"]) * float(g["r = ‖s_pos − p‖"])
                       + float(g["s_q"]) * float(g["r = ‖s_pos − p‖"]) ** 2),
        {"1/r²": lambda ex, g: 1 / float(g["r = ‖s_pos − p‖"]) ** 2,
         "r not squared": lambda ex, g: 1 / (float(g["s_c"]) + (float(g["s_l"]) + float(
             g["s_q"])) * float(g["r = ‖s_pos − p‖"]))}),
    ("11-argi-fokua", 2): Closed(
        lambda ex: _11_cos(ex) ** ex.scene.lights[0].spot_exponent,
        lambda g: float(g["−l·s_dir"]) ** float(g["s_exp"]),
        {"no exponent": lambda ex, g: float(g["−l·s_dir"]),
         "the edge's": lambda ex, g: math.cos(math.radians(float(g["cutoff"])))
         ** float(g["s_exp"])}),
    ("12-ekuazio-osoa", 1): Closed(
        _12,
        lambda g: g3(g["a_glob"]) * g3(g["m_amb"]) + g3(g["m_emi"]),
        {"m_emi alone": lambda ex, g: g3(g["m_emi"]),
         "a_glob + m_emi": lambda ex, g: np.clip(g3(g["a_glob"]) + g3(g["m_emi"]), 0, 1)}),
    ("15-nahasketa", 2): Closed(
        _15,
        lambda g: float(g["A_s"]) * g3(g["(R_s, G_s, B_s)"]) + float(g["A_s"]) * g3(
            g["(R_d, G_d, B_d)"]),
        {"additive": lambda ex, g: np.clip(g3(g["(R_s, G_s, B_s)"]) + g3(g["(R_d, G_d, B_d)"]),
                                           0, 1),
         "25 % / 75 %": lambda ex, g: 0.75 * g3(g["(R_s, G_s, B_s)"])
         + 0.25 * g3(g["(R_d, G_d, B_d)"])}),
    ("17-lanbroa", 2): Closed(
        _17, _17_givens,
        {"the lecture's E3 (φ weights the fog)": _17_e3,
         "GL_EXP2's f": lambda ex, g: _17_givens(g, lambda lam_z: math.exp(-lam_z**2))}),
}
